"""Per-call overhead of the bindings and throughput of the vectorised paths.
Run: python bindings/python/bench.py (after installing the wheel). Not a test."""

import timeit

import numpy as np

import trowel

c = trowel.PressController("feedback", 8.0)
m = trowel.IdentifiedMortar.paper()
r = trowel.Robot.arm()
q = np.zeros(6)
p = np.random.default_rng(1).uniform(0, 2e-3, 1_000_000)
v = np.full_like(p, 2e-3)
cases = {
    "PressController.step (scalar call)": (lambda: c.step(-1.9e-3, 0.0, 1e-3), 200_000),
    "IdentifiedMortar.force, 1 element": (lambda: m.force(p[:1], v[:1]), 200_000),
    "trowel.force, 10^6 elements": (lambda: trowel.force(m, p, v), 20),
    "numpy (a v + b) p, 10^6 elements": (lambda: (3.05e5 * v + 3.25e3) * p, 20),
    "Robot.rnea": (lambda: r.rnea(q, q, q), 100_000),
}
for name, (fn, n) in cases.items():
    best = min(timeit.repeat(fn, number=n, repeat=5)) / n
    print(f"{name:40s} {best * 1e6:10.3f} µs")
