"""Identify the mortar model F = (a v + b) p (Sec. 3.3, Fig. 7).

Runs constant-velocity presses at 1-5 mm/s on the simulator (noisy load cell), or loads them
from a CSV (columns penetration_m, velocity_m_s, force_n) or a trowel MCAP log, keeps the
samples before each press starts braking, fits a and b by least squares and prints them with
R² (the paper reports a = 0.305 N·s/mm², b = 3.25 N/mm, R² = 99.51 %). Saves the data as CSV
and, with matplotlib, a Fig. 7-style plot.

    python identify_mortar.py [--csv FILE | --mcap FILE --thickness-mm 2.5] [--out DIR]
"""

import argparse
import csv
import pathlib

import numpy as np

import trowel
from trowel.io import load_press_csv, load_press_mcap


def simulated_presses(samples: int) -> dict:
    p, v, f = [], [], []
    for speed in [1, 2, 3, 4, 5]:
        run = trowel.simulate_press("constant", 8.0, 2.8e-3, plant="axis", constant_speed_mm_s=float(speed),
                                    vmax_mm_s=8.0, sensor_noise_n=0.05, thickness_mm=2.8, thickness_max_mm=2.8, seed=speed)
        # Constant-speed part in contact: drop the approach and the braking (Sec. 3.3).
        keep = (run["f_measured"] > 0.2) & np.isclose(run["v"], speed * 1e-3, rtol=1e-3)
        pen = run["x"][keep] + (2.8e-3 - 0.5e-3)
        idx = np.linspace(0, pen.size - 1, min(samples, pen.size)).astype(int)
        p.append(pen[idx])
        v.append(run["v"][keep][idx])
        f.append(run["f_measured"][keep][idx])
    return {"penetration_m": np.concatenate(p), "velocity_m_s": np.concatenate(v), "force_n": np.concatenate(f)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--csv")
    ap.add_argument("--mcap")
    ap.add_argument("--thickness-mm", type=float, default=2.5)
    ap.add_argument("--samples", type=int, default=2000, help="samples kept per velocity")
    ap.add_argument("--out", default=".")
    args = ap.parse_args()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    if args.csv:
        data = load_press_csv(args.csv)
    elif args.mcap:
        data = load_press_mcap(args.mcap, args.thickness_mm * 1e-3)
    else:
        data = simulated_presses(args.samples)
    ok = np.isfinite(data["force_n"]) & (data["penetration_m"] > 0)
    data = {k: x[ok] for k, x in data.items()}
    fit = trowel.fit_mortar(data["penetration_m"], data["velocity_m_s"], data["force_n"])
    print(f"samples: {data['force_n'].size}")
    print(f"a = {fit.a * 1e-6:.4f} N·s/mm²   (paper 0.305)")
    print(f"b = {fit.b * 1e-3:.4f} N/mm      (paper 3.25)")
    print(f"R² = {fit.r2 * 100:.2f} %        (paper 99.51 %)")
    with open(out / "mortar_samples.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["penetration_m", "velocity_m_s", "force_n"])
        w.writerows(zip(data["penetration_m"], data["velocity_m_s"], data["force_n"]))
    try:
        from trowel.plotting import plot_mortar_fit

        plot_mortar_fit(str(out / "mortar_fit.png"), data, fit)
        print(f"plot: {out / 'mortar_fit.png'}")
    except ImportError as e:
        print(f"(no plot: {e})")


if __name__ == "__main__":
    main()
