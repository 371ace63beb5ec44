"""Plotting helpers (matplotlib, imported only when used)."""

from __future__ import annotations

from typing import Dict, Iterable


def _plt():
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt  # type: ignore
    except ImportError as e:
        raise ImportError("plotting needs `pip install matplotlib`") from e
    return plt


def plot_presses(path: str, presses: Iterable[Dict], labels: Iterable[str], f_d: float) -> None:
    """Force and velocity over time for simulated presses (the style of Fig. 9), saved to `path`."""
    plt = _plt()
    fig, (ax_f, ax_v) = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    for run, label in zip(presses, labels):
        ax_f.plot(run["t"], run["f_true"], label=label)
        ax_v.plot(run["t"], run["v"] * 1e3)
    ax_f.axhline(f_d, color="k", ls="--", lw=0.8)
    ax_f.set_ylabel("contact force [N]")
    ax_v.set_ylabel("velocity [mm/s]")
    ax_v.set_xlabel("time [s]")
    ax_f.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_mortar_fit(path: str, data: Dict, fit) -> None:
    """Force against penetration per velocity with the fitted plane F = (a v + b) p (Fig. 7)."""
    import numpy as np

    plt = _plt()
    fig, ax = plt.subplots(figsize=(8, 5))
    for vel in np.unique(np.round(data["velocity_m_s"], 6)):
        sel = np.isclose(data["velocity_m_s"], vel)
        p = data["penetration_m"][sel]
        ax.plot(p * 1e3, data["force_n"][sel], ".", ms=2, label=f"{vel * 1e3:.0f} mm/s")
        ax.plot(p * 1e3, (fit.a * vel + fit.b) * p, "k-", lw=0.8)
    ax.set_xlabel("penetration [mm]")
    ax.set_ylabel("force [N]")
    ax.set_title(f"F = (a v + b) p: a = {fit.a * 1e-6:.4f} N·s/mm², b = {fit.b * 1e-3:.4f} N/mm, R² = {fit.r2 * 100:.2f} %")
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
