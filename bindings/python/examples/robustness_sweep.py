"""A robustness study on a Dask cluster: a mortar-mismatch x mean-thickness grid on the realistic
scenario, for the paper's feedback controller and the adaptive one, drawn as heatmaps of the
mean absolute error and the peak-force spread.

    python robustness_sweep.py [--runs 20] [--force-n 8] [--plant arm|axis] [--scheduler tcp://HOST:8786] [--out DIR]

Without --scheduler it starts a LocalCluster on this machine (trowel.distributed).
"""

import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import trowel.distributed as td  # noqa: E402

MISMATCH = (0.0, 0.1, 0.2, 0.3)
THICKNESS_MM = (2.5, 2.75, 3.0, 3.25)
METHODS = ("feedback", "adaptive")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=20, help="bricks per grid point")
    ap.add_argument("--force-n", type=float, default=8.0)
    ap.add_argument("--plant", choices=("arm", "axis"), default="arm")
    ap.add_argument("--scheduler", default=None, help="address of a running dask scheduler")
    ap.add_argument("--out", default=".")
    args = ap.parse_args()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    client = None
    if args.scheduler:
        from distributed import Client

        client = Client(args.scheduler)
    grid = [{"mortar_mismatch": m, "thickness_mean_mm": t} for m in MISMATCH for t in THICKNESS_MM]
    results = td.sweep(grid, methods=METHODS, forces=[args.force_n], runs=args.runs, client=client,
                       config="realistic", plant=args.plant)
    shape = (len(MISMATCH), len(THICKNESS_MM))
    maps = {(m, k): np.full(shape, np.nan) for m in METHODS for k in ("mae_pct", "f_max_std_n")}
    print("mismatch_%  thickness_mm  method      mae_%      F_max_std_N  unreach")
    for n, (point, result) in enumerate(zip(grid, results)):
        i, j = divmod(n, len(THICKNESS_MM))
        for cell in result["cells"]:
            for k in ("mae_pct", "f_max_std_n"):
                maps[(cell["method"], k)][i, j] = cell[k]
            print(f"{100 * point['mortar_mismatch']:10.0f}  {point['thickness_mean_mm']:12.2f}  {cell['method']:<10} "
                  f"{cell['mae_pct']:9.3f}  {cell['f_max_std_n']:11.4f}  {cell['unreach']:7d}")
    fig, axes = plt.subplots(2, len(METHODS), figsize=(5 * len(METHODS), 8), constrained_layout=True)
    for col, method in enumerate(METHODS):
        for row, (k, label) in enumerate((("mae_pct", "mean absolute error [%]"),
                                          ("f_max_std_n", "F_max standard deviation [N]"))):
            ax = axes[row][col]
            # One colour scale per row, so the two controllers compare at a glance.
            vmax = np.nanmax([maps[(m, k)] for m in METHODS])
            im = ax.imshow(maps[(method, k)], origin="lower", cmap="viridis", vmin=0, vmax=vmax, aspect="auto")
            ax.set_xticks(range(len(THICKNESS_MM)), [f"{t:.2f}" for t in THICKNESS_MM])
            ax.set_yticks(range(len(MISMATCH)), [f"{100 * m:.0f}" for m in MISMATCH])
            ax.set_xlabel("mean mortar thickness [mm]")
            ax.set_ylabel("mortar mismatch [%]")
            ax.set_title(f"{method}: {label}")
            for (y, x), v in np.ndenumerate(maps[(method, k)]):
                ax.text(x, y, f"{v:.2f}" if k == "mae_pct" else f"{v:.3f}", ha="center", va="center",
                        color="white", fontsize=8)
            fig.colorbar(im, ax=ax)
    fig.suptitle(f"realistic scenario, {args.plant} plant, F_d = {args.force_n} N, {args.runs} bricks per point")
    path = out / "robustness_sweep.png"
    fig.savefig(path, dpi=110)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
