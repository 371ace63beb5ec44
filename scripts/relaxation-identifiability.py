#!/usr/bin/env python3
"""How much one press tells about its brick's relaxation time τ: an independent check, in numpy
and none of trowel's code, of why the adaptive strategy takes τ from the batch's hold test.

A standard linear solid (the `relaxing` plant, `crates/mortar/src/plant.rs`) is pressed along a
fixed 9 N-like velocity profile, read by the twin's load cell (100 Hz, 0.02 N noise, 0.08 N
quantisation; no filter or delay, as the twin's), and fitted to the estimator's regressors [1, Ψ₁, Δp, Ψ₂] with a Gaussian prior on
c₀, a, b_e and b_m. For each τ on a grid the fit is linear and its marginal likelihood is exact,
so the posterior over τ (uniform prior 1-3 s, the envelope's τ 2 s ± 50 %) follows, and with it
the peak the data predict:
  - told: the brick's own τ assumed (the floor, no τ error);
  - batch: τ = 2 s assumed, as the estimator does with the hold test's τ;
  - learned: each τ's predicted peak weighted by τ's posterior, as an estimator that learns τ
    with this prior would predict it.
The prior's range is the envelope's, so a brick at τ 1.0 s sits on its edge, where the posterior
is cut off; the 1.4 s brick is inside it.
Simplified against the simulator, and said here: the press starts at activation with the Maxwell
arm empty, along a fixed velocity (the controller's own reacts to its estimate), and the law is
the paper's F = (a v + b) p in its rate form from there.
Usage: scripts/relaxation-identifiability.py [--check]   (about 2 s; prints one table; --check
fails unless the table still says what docs/ENVELOPE.md says of it, as scripts/test.sh runs it)
"""

import sys

import numpy as np

DT = 1e-3
SAMPLE = 10  # control ticks per load-cell sample (100 Hz)
NOISE_N, QUANTUM_N = 0.02, 0.08
# Noise plus uniform quantisation error, the likelihood's σ.
SIGMA_N = np.hypot(NOISE_N, QUANTUM_N / np.sqrt(12))
SETTLE = 50  # ticks after activation before samples are used
TAUS = np.linspace(1.0, 3.0, 41)
BATCH_TAU = 2.0
# The velocity after activation, m/s: a 9 N press of the relaxing envelope (speeds up, cruises,
# speeds up, brakes to x_d), 0.82 s.
T = np.arange(0.0, 0.82, DT)
V = np.interp(T, [0, 0.1, 0.2, 0.33, 0.5, 0.82], [1, 3, 2.6, 2.6, 3.9, 0]) * 1e-3
DP = np.cumsum(V) * DT
# Prior: the adaptive strategy's (`crates/fpc/src/adaptive.rs`, prior_spread 0.3): the batch's
# a and b, b split by the hold test's ρ 0.65, b_e as uncertain as the whole b and b_m half as
# much; c₀ at the activation force, 0.5 N, with 3 σ of noise plus half of it.
A0, B0, C0 = 160e3, 3700.0, 0.5
SPREAD = 0.3
PRIOR_MEAN = np.array([C0, A0, 0.65 * B0, 0.35 * B0])
PRIOR_COV = np.diag([3 * NOISE_N + 0.5 * C0, SPREAD * A0, SPREAD * B0, 0.5 * SPREAD * B0]) ** 2


def regressors(tau):
    """[1, Ψ₁, Δp, Ψ₂] per tick: dΨ₁ = v² dt − Ψ₁/τ dt, dΨ₂ = v dt − Ψ₂/τ dt, exact per tick."""
    keep = np.exp(-DT / tau)
    gain = tau * (1 - keep)
    psi = np.zeros((len(V), 2))
    x = np.zeros(2)
    for i, v in enumerate(V):
        x = x * keep + np.array([v * v, v]) * gain
        psi[i] = x
    return np.column_stack([np.ones_like(V), psi[:, 0], DP, psi[:, 1]])


def plant_force(tau, rho, a, b):
    """The relaxing plant's force: ρ b Δp plus a Maxwell arm driven by ((1 − ρ) b + a v) v."""
    x = regressors(tau)
    return C0 + a * x[:, 1] + rho * b * DP + (1 - rho) * b * x[:, 3]


REGRESSORS = {tau: regressors(tau) for tau in TAUS}


def fit(x, idx, y):
    """The Gaussian posterior mean of θ for regressors x at samples idx, and the log marginal
    likelihood of y."""
    phi = x[idx]
    cov = phi @ PRIOR_COV @ phi.T + SIGMA_N**2 * np.eye(len(idx))
    r = y - phi @ PRIOR_MEAN
    chol = np.linalg.cholesky(cov)
    z = np.linalg.solve(chol, r)
    theta = PRIOR_MEAN + PRIOR_COV @ phi.T @ np.linalg.solve(cov, r)
    return theta, -0.5 * z @ z - np.log(np.diag(chol)).sum()


BRICKS = [(1.0, 0.45, 167e3, 4150.0), (1.4, 0.45, 167e3, 4150.0),
          (2.0, 0.65, 160e3, 3700.0), (2.8, 0.80, 150e3, 3500.0)]
SHARES = (0.5, 0.7, 0.9)


def experiment():
    """{(τ, share): (posterior τ mean, its spread, peak errors told, batch, learned)}, each
    over 20 noise draws."""
    rng = np.random.default_rng(19)
    out = {}
    for tau, rho, a, b in BRICKS:
        force = plant_force(tau, rho, a, b)
        peak = force.max()
        told_x = regressors(tau)
        for share in SHARES:
            idx = np.arange(SETTLE, int(share * len(T)), SAMPLE)
            post_mean, post_std, told, batch, learned = [], [], [], [], []
            for _ in range(20):
                y = np.round((force[idx] + rng.normal(0, NOISE_N, len(idx))) / QUANTUM_N) * QUANTUM_N
                fits = [fit(REGRESSORS[t], idx, y) for t in TAUS]
                log_ml = np.array([f[1] for f in fits])
                w = np.exp(log_ml - log_ml.max())
                w /= w.sum()
                peaks = np.array([(REGRESSORS[t] @ f[0]).max() for t, f in zip(TAUS, fits)])
                m = (w * TAUS).sum()
                post_mean.append(m)
                post_std.append(np.sqrt((w * (TAUS - m) ** 2).sum()))
                told.append((told_x @ fit(told_x, idx, y)[0]).max() - peak)
                batch.append(peaks[np.argmin(abs(TAUS - BATCH_TAU))] - peak)
                learned.append((w * peaks).sum() - peak)
            out[(tau, share)] = (np.mean(post_mean), np.mean(post_std), told, batch, learned)
    return out


def main():
    """Prints the table; with --check, fails unless it says what docs/ENVELOPE.md says of it."""
    out = experiment()
    print(f"prior τ: uniform 1-3 s (std {TAUS.std():.2f} s); σ {SIGMA_N:.3f} N at 100 Hz")
    print("brick τ, ρ | data | posterior τ: mean (spread) | peak error, mean ± std over 20 draws: "
          "told | batch τ 2 s | learned")
    for tau, rho, _, _ in BRICKS:
        for share in SHARES:
            m, sd, told, batch, learned = out[(tau, share)]
            cells = " | ".join(f"{np.mean(e):+.3f} ± {np.std(e):.3f} N" for e in (told, batch, learned))
            print(f"{tau:.1f} s, {rho:.2f} | {share:.0%} | {m:.2f} ({sd:.2f}) s | {cells}")
    if "--check" in sys.argv[1:]:
        prior = TAUS.std()
        slow, inner, edge = out[(2.0, 0.7)], out[(1.4, 0.7)], out[(1.0, 0.7)]
        claims = {
            "a τ 2 s press says almost nothing of τ (posterior spread > 0.8 of the prior's)":
                slow[1] > 0.8 * prior,
            "a τ 1.4 s press narrows τ (posterior spread < 0.5 of the prior's)":
                inner[1] < 0.5 * prior,
            "learning τ takes > 0.05 N off the τ 1.4 s brick's batch-τ peak error":
                np.mean(inner[3]) - np.mean(inner[4]) > 0.05,
        }
        # The figures docs/ENVELOPE.md quotes, as printed: it says them in words, so a change here
        # must be carried there.
        quoted = {
            "prior spread 0.59 s": round(prior, 2) == 0.59,
            "τ 2 s: posterior spread 0.52 s": round(slow[1], 2) == 0.52,
            "τ 1.4 s: posterior spread 0.26 s": round(inner[1], 2) == 0.26,
            "τ 1.4 s: peak error 0.126 / 0.050 / 0.058 N (batch / learned / told)":
                [round(np.mean(inner[k]), 3) for k in (3, 4, 2)] == [0.126, 0.050, 0.058],
            "τ 1.0 s: posterior spread 0.14 s, peak error 0.182 / 0.069 N":
                [round(edge[1], 2), round(np.mean(edge[3]), 3), round(np.mean(edge[4]), 3)]
                == [0.14, 0.182, 0.069],
        }
        claims.update({f"docs/ENVELOPE.md quotes {k}": v for k, v in quoted.items()})
        failed = [c for c, ok in claims.items() if not ok]
        for c in failed:
            print(f"docs/ENVELOPE.md claim no longer holds: {c}", file=sys.stderr)
        sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
