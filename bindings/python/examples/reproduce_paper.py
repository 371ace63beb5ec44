"""Reproduce the paper's simulations: reachability (Sec. 3.4.2), the Fig. 9 sweeps on the axis
plant, and the Table 3 campaign on the arm plant; writes plots and a markdown table.

    python reproduce_paper.py [--runs 20] [--out DIR]
"""

import argparse
import pathlib

import trowel


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=20, help="bricks per method and force")
    ap.add_argument("--out", default=".")
    args = ap.parse_args()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    low, high = trowel.reachability()
    print(f"reachability: [{low:.2f}, {high:.2f}] N (paper: 5.96, 9.73)")
    sweeps = {
        "fig9a": [(8.0, l) for l in (2.3e-3, 2.4e-3, 2.5e-3, 2.6e-3, 2.7e-3)],
        "fig9b": [(f, 2.3e-3) for f in (6.0, 7.0, 8.0, 9.0)],
    }
    lines = ["| sweep | F_d (N) | mortar (mm) | F_max (N) | position error (µm) |", "|---|---|---|---|---|"]
    for name, family in sweeps.items():
        runs = [trowel.run_press("feedback", f, l) for f, l in family]
        for (f, l), r in zip(family, runs):
            s = r["summary"]
            lines.append(f"| {name} | {f:.1f} | {l * 1e3:.1f} | {s['f_max_n']:.4f} | {s['position_error_mm'] * 1e3:.3f} |")
        try:
            from trowel.plotting import plot_presses

            plot_presses(str(out / f"{name}.png"), runs, [f"F_d {f} N, {l * 1e3:.1f} mm" for f, l in family], 8.0 if name == "fig9a" else 9.0)
        except ImportError as e:
            print(f"(no plot: {e})")
    res = trowel.campaign(runs=args.runs, progress=True)
    lines += ["", "Every brick counted; bias = |mean - F_d| / F_d, Table 3's metric.", "",
              "| method | F_d (N) | mean F_max (N) | std F_max (N) | bias (%) | unreach | max position error (mm) |",
              "|---|---|---|---|---|---|---|"]
    for c in res["cells"]:
        lines.append(f"| {c['method']} | {c['f_d_n']:.1f} | {c['f_max_mean_n']:.4f} | {c['f_max_std_n']:.4f} | {c['bias_pct']:.3f} | {c['unreach']} | {c['position_error_max_mm']:.5f} |")
    table = "\n".join(lines)
    (out / "reproduction.md").write_text(table + "\n")
    print(table)


if __name__ == "__main__":
    main()
