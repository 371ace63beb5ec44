"""trowel: force-position control of robotic bricklaying with wet mortar (Zhou et al. 2025).

Thin wrappers over the Rust crates, numpy arrays in and out, SI units throughout (m, s, N,
rad): mortar models and identification, press profiles and reachability, the press strategies,
the 6-DOF arm's dynamics and identification, and simulated presses and campaigns.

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
    HuntCrossleyMortar,
    IdentifiedMortar,
    MortarRls,
    PressController,
    Profile,
    TrowelError,
)
from ._trowel import Robot as _RustRobot

__version__ = _trowel.__version__
#: Whether this wheel includes physically consistent identification (the ``sdp`` feature).
HAS_SDP: bool = _trowel.HAS_SDP
__all__ = [
    "Fit", "HuntCrossleyMortar", "IdentifiedMortar", "MortarRls", "PressController", "Profile",
    "Robot", "TrowelError", "campaign", "feedforward", "fit_mortar", "force", "reachability",
    "run_press", "simulate_press", "sample_profile", "PAPER",
]

ArrayLike = Union[float, Sequence[float], np.ndarray]

#: The paper's simulation settings in SI (Sec. 3.4.2): thickness 2.3 mm, gap 0.5 mm,
#: v0 1 mm/s, v_min 0.2 mm/s, v_max 8 mm/s, A_m 100 mm/s².
PAPER = dict(thickness=2.3e-3, gap=0.5e-3, v0=1e-3, v_min=0.2e-3, v_max=8e-3, accel=0.1)


def _broadcast(method: Callable, p: ArrayLike, v: ArrayLike):
    """Evaluates a Rust per-sample method over broadcast float arrays; scalars give a float."""
    pa, va = np.broadcast_arrays(np.asarray(p, dtype=float), np.asarray(v, dtype=float))
    out = np.asarray(method(np.ascontiguousarray(pa.ravel()), np.ascontiguousarray(va.ravel()))).reshape(pa.shape)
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
    pa, va, fa = (np.ascontiguousarray(np.ravel(np.asarray(x, dtype=float))) for x in (p, v, f))
    return Fit(*_trowel.fit_mortar_arrays(pa, va, fa))


def reachability(thickness: float = PAPER["thickness"], gap: float = PAPER["gap"], v0: float = PAPER["v0"],
                 v_min: float = PAPER["v_min"], v_max: float = PAPER["v_max"], accel: float = PAPER["accel"],
                 mortar: Optional[IdentifiedMortar] = None) -> tuple:
    """(F_low, F_high) in N, the reachable peak-force range (Eq. 7, 10) for mortar `thickness`
    and final `gap` (m), contact speed `v0`, cruise speeds in [`v_min`, `v_max`] (m/s) and
    acceleration `accel` (m/s²)."""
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
    p, v, a = profile.sample_arrays(np.ascontiguousarray(ta.ravel()))
    return tuple(np.asarray(x).reshape(ta.shape) for x in (p, v, a))


def simulate_press(method: str = "feedback", force: float = 8.0, thickness: float = 2.3e-3, **scenario) -> dict:
    """One simulated press (`method` constant, feedforward or feedback; desired peak `force`
    in N; mortar `thickness` in m). Scenario keys (paper units, as in scenarios/paper.toml, e.g.
    ``plant="arm"``, ``sensor_noise_n=0.05``) override the paper's settings. Returns the
    summary and per-tick arrays t, x, v, x_ref, v_ref, f_true, f_measured, f_hat."""
    return _trowel.simulate_press(method, force, thickness, **scenario)


def run_press(method: str = "feedback", force: float = 8.0, thickness: float = 2.3e-3, **scenario) -> dict:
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


def campaign(methods: Sequence[str] = ("constant", "feedforward", "feedback"), forces: Sequence[float] = (7.5, 8.0, 8.5, 9.0),
             runs: int = 20, progress: Union[bool, Callable[[int, int], None]] = False, **scenario) -> dict:
    """A campaign (Table 3): every method and desired force on `runs` bricks with thickness
    drawn per brick; returns ``cells`` (per method and force: mean and std of the peak force,
    relative error, position error) and ``presses``. Runs in parallel with the GIL released;
    ``progress=True`` shows a bar (tqdm if installed). Scenario keys as for `simulate_press`;
    the default plant is the arm."""
    scenario.setdefault("plant", "arm")
    callback = _notebook_progress() if progress is True else (progress or None)
    return _trowel.campaign(list(methods), [float(f) for f in forces], int(runs), callback, **scenario)


def _vec(x) -> np.ndarray:
    return np.ascontiguousarray(np.asarray(x, dtype=float).ravel())


def _rows(x) -> np.ndarray:
    a = np.asarray(x, dtype=float)
    if a.ndim != 2:
        raise TrowelError(f"expected a 2-D array (samples x joints), got shape {a.shape}")
    return np.ascontiguousarray(a)


class Robot:
    """A robot arm model (URDF or the shipped 6-DOF arm) with rigid-body dynamics and
    identification. Joint vectors are length-nv array-likes in SI units (rad, rad/s, N·m)."""

    def __init__(self, inner: _RustRobot):
        self._r = inner

    @classmethod
    def from_urdf(cls, path: str) -> "Robot":
        """Loads a URDF file (fixed joints are merged into their parent body)."""
        return cls(_RustRobot.from_urdf(str(path)))

    @classmethod
    def arm(cls, with_brick: bool = True) -> "Robot":
        """The shipped 6-DOF arm of the paper's robot class, with the paper's brick gripped."""
        return cls(_RustRobot.arm(with_brick))

    nv = property(lambda self: self._r.nv, doc="Degrees of freedom.")
    joint_names = property(lambda self: self._r.joint_names, doc="Joint names in model order.")
    frame_names = property(lambda self: self._r.frame_names, doc="Named frames (links, joints, tools).")
    total_mass = property(lambda self: self._r.total_mass, doc="Mass of the moving bodies, kg.")

    def rnea(self, q, v, a) -> np.ndarray:
        """Inverse dynamics τ = M(q) q̈ + C(q, q̇) q̇ + g(q) (Eq. 23), N·m."""
        return self._r.rnea(_vec(q), _vec(v), _vec(a))

    def crba(self, q) -> np.ndarray:
        """Joint-space inertia matrix M(q), nv × nv."""
        return self._r.crba(_vec(q))

    def aba(self, q, v, tau) -> np.ndarray:
        """Forward dynamics q̈ for torques `tau`, rad/s²."""
        return self._r.aba(_vec(q), _vec(v), _vec(tau))

    def forward_kinematics(self, q, frame: str = "gripper_tip") -> np.ndarray:
        """The 4 × 4 placement of `frame` in the base at q."""
        return self._r.forward_kinematics(_vec(q), frame)

    def frame_jacobian(self, q, frame: str = "gripper_tip", local: bool = False) -> np.ndarray:
        """The 6 × nv Jacobian of `frame`, rows [linear; angular], in base (or frame) axes."""
        return self._r.frame_jacobian(_vec(q), frame, local)

    def joint_torque_regressor(self, q, v, a) -> np.ndarray:
        """W(q, q̇, q̈) with τ = W π (Eq. 25): 10 inertial parameters per body, then (f_c, f_v) per joint."""
        return self._r.joint_torque_regressor(_vec(q), _vec(v), _vec(a))

    def parameters(self) -> np.ndarray:
        """The model's own parameter vector π in regressor order."""
        return self._r.parameters()

    def base_parameters(self, states: int = 40, seed: int = 1) -> dict:
        """Numerical base parameters by pivoted QR: ``independent``, ``dependent``, ``rank``,
        ``condition`` and ``k`` (β = π[independent] + K π[dependent])."""
        return self._r.base_parameters(states, seed)

    def excitation_trajectory(self, harmonics: int = 5, fundamental_hz: float = 0.1, iterations: int = 200, seed: int = 1, rate_hz: float = 100.0) -> dict:
        """A Fourier excitation (Eq. 26) optimised for the base regressor's condition number
        within the joint limits, sampled over one period: ``t``, ``q``, ``v``, ``a``, ``condition``."""
        return self._r.excitation_trajectory(harmonics, fundamental_hz, iterations, seed, rate_hz)

    def identify(self, q, v, a, tau, method: str = "least_squares", seed: int = 1, prior=None, weight: float = 1e-4) -> dict:
        """Identifies the dynamics from samples (rows per instant). ``method="least_squares"``
        gives ``beta`` on the base parameters ``independent`` and the per-joint ``rmse`` (N·m);
        ``"physically_consistent"`` (wheel built with the ``sdp`` feature, see ``HAS_SDP``) also
        gives the full parameters ``pi`` with every body realisable, pulled toward ``prior``
        (default: the model's own parameters) with relative ``weight``."""
        p = None if prior is None else _vec(prior)
        return self._r.identify(_rows(q), _rows(v), _rows(a), _rows(tau), method, seed, p, weight)

    def predict(self, q, v, a, fit: dict) -> np.ndarray:
        """Torques predicted by an `identify` result at samples (rows per instant), N·m."""
        return self._r.predict(_rows(q), _rows(v), _rows(a), _vec(fit["beta"]), list(fit["independent"]))

    def __repr__(self) -> str:
        return f"Robot(nv={self.nv}, mass={self.total_mass:.3f} kg)"
