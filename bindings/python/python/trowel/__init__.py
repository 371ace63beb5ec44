"""trowel: force-position control of robotic bricklaying with wet mortar (Zhou et al. 2025).

Thin wrappers over the Rust crates, numpy arrays in and out, SI units throughout (m, s, N,
rad): mortar models and identification, press profiles and reachability, the press strategies,
robot dynamics and identification, and simulated presses and campaigns. Scenario keywords
(``plant="axis"``, ``sensor_noise_n=0.05``, ``config="scenarios/realistic.toml"``) are the flat
names of the scenario files' keys (``[sensor] noise_n`` is ``sensor_noise_n``; a dotted
``**{"sensor.noise_n": 0.05}`` works too), in the paper's units with the unit in the name.

>>> import trowel
>>> low, high = trowel.reachability()
>>> round(low, 2), round(high, 2)
(5.96, 9.73)
"""

from __future__ import annotations

from typing import Callable, NamedTuple, Optional, Sequence, Union

import numpy as np

from . import _trowel
from ._trowel import (
    MAIN_JOB,
    PAPER,
    ConvergenceError,
    HuntCrossleyMortar,
    IdentifiedMortar,
    MortarRls,
    PressController,
    Profile,
    Robot,
    TrowelError,
)
from .types import BondStrength, Calibration, CampaignResult, FitReport, Method, PressRun, TargetCell

__version__ = _trowel.__version__
#: Whether this wheel includes physically consistent identification (the ``sdp`` feature).
HAS_SDP: bool = _trowel.HAS_SDP
__all__ = [
    "ConvergenceError", "Fit", "HuntCrossleyMortar", "calibrate_cell", "IdentifiedMortar", "MAIN_JOB", "MortarRls", "PAPER",
    "PressController", "Profile", "Robot", "TrowelError", "campaign", "feedforward", "fit_mortar",
    "force", "reachability", "run_press", "sample_profile", "simulate_press", "calibrate", "bond_strength",
]

ArrayLike = Union[float, Sequence[float], np.ndarray]


def _broadcast(method: Callable, p: ArrayLike, v: ArrayLike):
    """Evaluates a Rust per-sample method over broadcast float arrays; scalars give a float."""
    pa, va = np.broadcast_arrays(np.asarray(p, dtype=float), np.asarray(v, dtype=float))
    out = np.asarray(method(pa.ravel(), va.ravel())).reshape(pa.shape)
    return float(out) if out.ndim == 0 else out


def force(model, p: ArrayLike, v: ArrayLike):
    """Contact force F = g(p, v) in N of `model` at penetration `p` (m) and velocity `v` (m/s),
    broadcast like numpy (Eq. 28 for `IdentifiedMortar`)."""
    return _broadcast(model.force, p, v)


class Fit(NamedTuple):
    """A least-squares fit of F = (a v + b) p (Sec. 3.3)."""

    a: float
    """Viscous coefficient, N·s/m²."""
    b: float
    """Stiffness coefficient, N/m."""
    r2: float
    """Coefficient of determination (the paper reports 0.9951)."""

    def model(self) -> IdentifiedMortar:
        """The fitted model."""
        return IdentifiedMortar(self.a, self.b)


def fit_mortar(p: ArrayLike, v: ArrayLike, f: ArrayLike) -> Fit:
    """Fits F = (a v + b) p to samples of penetration `p` (m), velocity `v` (m/s) and force `f`
    (N) by least squares; needs presses at two or more velocities."""
    return Fit(*_trowel.fit_mortar_arrays(np.ravel(p), np.ravel(v), np.ravel(f)))


def reachability(thickness: float = PAPER["thickness"], gap: float = PAPER["gap"], v0: float = PAPER["v0"],
                 v_min: float = PAPER["v_min"], v_max: float = PAPER["v_max"], accel: float = PAPER["accel"],
                 mortar: Optional[IdentifiedMortar] = None) -> tuple:
    """(F_low, F_high) in N, the reachable peak-force range (Eq. 7, 10) for mortar `thickness`
    and final `gap` (m), contact speed `v0`, cruise speeds in [`v_min`, `v_max`] (m/s) and
    acceleration `accel` (m/s²). Defaults: the paper's settings (`PAPER`)."""
    return _trowel.reachability(thickness, gap, v0, v_min, v_max, accel, mortar)


def feedforward(force: float, thickness: float = PAPER["thickness"], gap: float = PAPER["gap"],
                v0: float = PAPER["v0"], v_min: float = PAPER["v_min"], v_max: float = PAPER["v_max"],
                accel: float = PAPER["accel"], mortar: Optional[IdentifiedMortar] = None) -> Profile:
    """The multi-stage trapezoid whose estimated peak force equals `force` (N) (Eq. 11, 12);
    raises `TrowelError` naming the reachable range when it is outside."""
    return _trowel.feedforward(force, thickness, gap, v0, v_min, v_max, accel, mortar)


def sample_profile(profile: Profile, t: ArrayLike):
    """Penetration (m), velocity (m/s) and acceleration (m/s²) of `profile` at times `t` (s)."""
    ta = np.asarray(t, dtype=float)
    p, v, a = profile.sample_arrays(ta.ravel())
    return tuple(np.asarray(x).reshape(ta.shape) for x in (p, v, a))


def simulate_press(method: Method = "feedback", force: float = PAPER["f_d"], thickness: Optional[float] = None,
                   brick: int = 0, config: Optional[str] = None, calibration: Optional[Calibration] = None,
                   **scenario) -> PressRun:
    """One simulated press of brick `brick` of the scenario (its drawn mortar; `thickness` in m
    overrides its thickness) with `method` toward the desired peak `force` (N). Scenario keys
    override the paper's settings (or the TOML file `config`). `calibration` is what
    `calibrate_cell` found; when omitted, the experiments `method` uses are run first (the
    adaptive strategy's hold test). Returns the summary and per-tick arrays t, x, v, x_ref,
    v_ref, f_true, f_measured, f_hat."""
    return _trowel.simulate_press(method, force, thickness, brick, config, calibration, **scenario)


def calibrate_cell(config: Optional[str] = None, **scenario) -> Calibration:
    """The cell's calibration experiments on the scenario (the mortar batch's hold test, 30
    simulated seconds, and the loading test of the same press), to pass to `simulate_press` or
    `PressController` so they run once."""
    return _trowel.calibrate_cell(config, **scenario)


def calibrate(targets: Union[str, Sequence[TargetCell]], fit: Sequence[str], config: Optional[str] = None,
              runs: int = 40, max_iterations: int = 20, out: Optional[str] = None, client=None,
              **scenario) -> FitReport:
    """`trowel calibrate`: fits the scenario keys `fit` (``"thickness.mean_mm"``) so simulated
    presses match `targets` (a targets TOML path, or cells with method, f_d_n, mean_n, std_n and
    n), by least squares on z-scores with one seed for every evaluation. Returns every fitted key
    with its standard error, every target's residual, chi2 and the fitted scenario as TOML
    (`scenario_toml`, also written to `out`). Each step's candidate points are evaluated in
    parallel: on this process's threads, or on a Dask cluster's workers with ``client=`` (the
    same fit bit for bit, see :func:`trowel.distributed.calibrate`)."""
    if client is not None:
        from .distributed import calibrate as on_cluster

        return on_cluster(targets, fit, config, runs, max_iterations, out, client=client, **scenario)
    return _trowel.calibrate(targets, list(fit), config, runs, max_iterations, out, **scenario)


def bond_strength(f_max_mean_n: float, f_max_std_n: float, n: int = 10) -> BondStrength:
    """Shear bond strength (MPa, Eq. 34) predicted for presses of peak-force mean and spread (N),
    from the model fitted to Sec. 3.5 and Tables 3-4 at `n` presses per figure.

    >>> round(bond_strength(8.1333, 0.0)["tau_s_mean_mpa"], 3)
    0.124
    """
    return _trowel.bond_strength(f_max_mean_n, f_max_std_n, n)


def run_press(method: Method = "feedback", force: float = PAPER["f_d"], thickness: Optional[float] = 2.3e-3, **scenario) -> PressRun:
    """`simulate_press` on the axis plant (perfect velocity tracking), as in the paper's Fig. 9."""
    scenario.setdefault("plant", "axis")
    return simulate_press(method, force, thickness, **scenario)


def _notebook_progress() -> Callable[[int, int], None]:
    """A progress callback: tqdm when available (works in notebooks), else a line on stderr."""
    try:
        from tqdm.auto import tqdm  # type: ignore
    except ImportError:
        import sys

        def report(done: int, total: int) -> None:
            print(f"\rcampaign: {done}/{total} presses", end="\n" if done == total else "", file=sys.stderr, flush=True)

        return report
    bar = {}

    def update(done: int, total: int) -> None:
        if "bar" not in bar:
            bar["bar"] = tqdm(total=total, desc="campaign", unit="press")
        bar["bar"].update(done - bar["bar"].n)
        if done == total:
            bar["bar"].close()

    return update


def campaign(methods: Sequence[Method] = tuple(MAIN_JOB["methods"]), forces: Sequence[float] = tuple(MAIN_JOB["forces_n"]),
             runs: int = MAIN_JOB["runs"], progress: Union[bool, Callable[[int, int], None]] = False,
             config: Optional[str] = MAIN_JOB["scenario"], oracle_reach: bool = False,
             **scenario) -> CampaignResult:
    """A campaign (Table 3): every method and desired force on `runs` bricks drawn from the
    scenario (defaults: the main job, `MAIN_JOB`, on the twin, scenarios/twin.toml; ``config=None``
    for the paper's simulation settings); returns ``cells`` (per method and force: mean and std of the peak force, relative
    error, position error) and ``presses``. Runs in parallel with the GIL released; Ctrl-C or
    an exception from `progress` stops it. ``progress=True`` shows a bar (tqdm if installed).
    ``oracle_reach=True`` also measures each brick's reach on its true mortar, a diagnostic
    (``oracle_unreach``, ``oracle_bound``, ``oracle_reach``) that costs two presses per brick and
    closed-loop method."""
    callback = _notebook_progress() if progress is True else (progress or None)
    return _trowel.campaign(list(methods), [float(f) for f in forces], int(runs), callback, config,
                            bool(oracle_reach), **scenario)
