"""The shapes of trowel's results, as ``TypedDict``s, and the names it accepts, as ``Literal``s.

At run time the results are plain dicts (they pickle, they go into pandas); these types tell a
type checker and a reader exactly which keys they have. Units are in the key names.
"""

from __future__ import annotations

from typing import List, Literal, Optional, Tuple, TypedDict

import numpy as np
import numpy.typing as npt

__all__ = [
    "Method", "Plant", "Stage", "FaultKind", "IdentificationMethod", "PlantMortar", "PressFault", "PressRow", "PressSummary", "PressRun", "StepOutput",
    "CellStats", "ReachBound", "CampaignPress", "BondModel", "BondPrediction", "BondStrength", "TargetCell", "FittedKey",
    "Residual", "FitReport", "Relaxation", "Calibration", "CampaignResult", "BaseParameters", "Excitation", "Identification",
]

Array = npt.NDArray[np.float64]

#: A press strategy.
Method = Literal["constant", "feedforward", "feedback", "adaptive"]
#: A simulated plant: the 1-D axis of Fig. 9, or the 6-DOF arm.
Plant = Literal["axis", "arm"]
#: Where a press is after a tick.
Stage = Literal["approach", "playback", "case1", "case2", "done", "safe_stop"]
#: The fault that stopped a press (`StepOutput.fault_kind`; `fault` says it in words).
FaultKind = Literal[
    "non_finite_x", "non_finite_force", "bad_dt", "over_force", "tracking_error", "no_contact",
    "sensor_saturated", "bad_zero", "force_lost",
]
#: How `Robot.identify` fits.
IdentificationMethod = Literal["least_squares", "physically_consistent"]


class PressFault(TypedDict, total=False):
    """Why a press stopped short: ``source`` is ``"core"`` (the controller's guard; ``kind`` is a
    `FaultKind` and the other keys its numbers, SI) or ``"timeout"`` (``max_time_s``)."""

    source: Literal["core", "timeout"]
    kind: FaultKind
    dt: float
    force: float
    limit: float
    measured: float
    expected: float
    depth: float
    zero: float
    peak: float
    max_time_s: float


class PlantMortar(TypedDict, total=False):
    """The law a brick's plant mortar follows (``law``) and its parameters, SI: ``a``, ``b`` of
    the identified, relaxing and Papanastasiou laws, ``tau``, ``ratio`` of the relaxing ones,
    ``tau2``, ``weight2`` of the two-arm one, ``k``, ``c``, ``n`` of Hunt-Crossley, ``v_y`` of
    Papanastasiou."""

    law: Literal["identified", "hunt_crossley", "relaxing", "relaxing2", "papanastasiou"]
    a: float
    b: float
    tau: float
    ratio: float
    k: float
    c: float
    n: float
    v_y: float
    tau2: float
    weight2: float


class PressSummary(TypedDict):
    """What one press achieved."""

    method: Method
    f_d_n: float
    thickness_mm: float
    mortar: PlantMortar
    f_max_n: float
    position_error_mm: float
    final_velocity_mm_s: float
    duration_s: float
    faults: List[PressFault]
    unreachable: Optional[Tuple[float, float]]
    completed: bool


class Relaxation(TypedDict):
    """What the hold test found: relaxation time ``tau`` (s) and the equilibrium share of b."""

    tau: float
    equilibrium: float


class Loading(TypedDict):
    """What the loading test found: F = k (x - x0)^exponent at ``speed`` (m/s), with the fit's
    standard error of the exponent."""

    exponent: float
    exponent_sigma: float
    k: float
    speed: float


class _CalibrationRequired(TypedDict):
    relaxation: Optional[Relaxation]


class Calibration(_CalibrationRequired, total=False):
    """The results of the cell's calibration experiments a controller may be given (``loading``
    may be left out: no loading test, no stiffening)."""

    loading: Optional[Loading]


class PressRun(TypedDict):
    """A simulated press: its summary and one array entry per control tick (SI units)."""

    summary: PressSummary
    t: Array
    x: Array
    v: Array
    x_ref: Array
    v_ref: Array
    f_true: Array
    f_measured: Array
    f_hat: Array


class StepOutput(TypedDict):
    """One control tick of a `PressController` (Eq. 15, 16, 22; SI units)."""

    x_ref: float
    v_ref: float
    a_ref: float
    stage: Stage
    f_hat: Optional[float]
    x_b: Optional[float]
    delta_x: float
    fault: Optional[str]
    fault_kind: Optional[FaultKind]
    unreachable: Optional[Tuple[float, float]]


class ReachBound(TypedDict):
    """A cell's statistics had every brick landed at the force nearest F_d that its method
    reaches with an ideal cell (the oracle's reach), and floors under any forces within those
    reaches: ``bias_floor_pct``, the least bias, and ``std_floor_n``, a lower bound on the least
    spread (None off its grid or below two bricks). ``gap_max_n`` is how far the method landed
    from the nearest reachable force on its worst brick, N."""

    f_max_mean_n: float
    f_max_std_n: float
    bias_pct: float
    mae_pct: float
    bias_floor_pct: float
    std_floor_n: Optional[float]
    gap_max_n: float


class CellStats(TypedDict):
    """One (method, force) row of a campaign: the Table 3 statistics over every brick pressed.
    ``unreach`` counts the presses whose controller reported F_d out of its reach (its verdict
    after the press: adaptive's by the law the press identified, the others' at activation);
    ``oracle_unreach`` is a diagnostic from the bricks' true mortar that filters nothing, None
    unless the campaign ran with ``oracle_reach=True`` (and for open-loop methods), and so is
    ``oracle_bound``, what the cell would be with each brick at its nearest reachable force.
    ``bias_pct`` is |mean - F_d| / F_d (Table 3's metric), ``mae_pct`` mean |F - F_d| / F_d."""

    method: Method
    f_d_n: float
    runs: int
    unreach: int
    oracle_unreach: Optional[int]
    oracle_bound: Optional[ReachBound]
    faults: int
    f_max_mean_n: float
    f_max_std_n: float
    bias_pct: float
    mae_pct: float
    position_error_mean_mm: float
    position_error_max_mm: float
    f_max_p50_n: float
    f_max_p95_n: float
    f_max_p99_n: float


class BrickReach(TypedDict):
    """The peak forces a method gives on one brick when it aims as low and as high as it can, N."""

    low: float
    high: float


class CampaignPress(TypedDict):
    """One press of a campaign; ``oracle_reach`` (a diagnostic from the brick's true mortar) is
    ``None`` for methods that do not aim at a force."""

    brick: int
    seed: int
    oracle_reach: Optional[BrickReach]
    summary: PressSummary


class CampaignResult(TypedDict):
    """A campaign: the scenario it ran on (a shipped name, a path, or ``default``), its table
    and every press."""

    scenario: str
    cells: List[CellStats]
    presses: List[CampaignPress]


class PressRow(TypedDict):
    """One press as a row of the per-press table (`trowel.table`, the CLI's Parquet file)."""

    brick: int
    seed: int
    method: Method
    f_d_n: float
    thickness_mm: float
    mortar_law: str
    mortar_a_n_s_per_m2: Optional[float]
    mortar_b_n_per_m: Optional[float]
    mortar_tau_s: Optional[float]
    mortar_ratio: Optional[float]
    mortar_k: Optional[float]
    mortar_c: Optional[float]
    mortar_n: Optional[float]
    mortar_v_y_m_s: Optional[float]
    mortar_tau2_s: Optional[float]
    mortar_weight2: Optional[float]
    f_max_n: float
    position_error_mm: float
    duration_s: float
    unreach: bool
    unreach_low_n: Optional[float]
    unreach_high_n: Optional[float]
    oracle_reach_low_n: Optional[float]
    oracle_reach_high_n: Optional[float]
    completed: bool
    faults: str
    fault_messages: str


class BondModel(TypedDict):
    """The shear-bond-strength model fitted to Sec. 3.5 and Tables 3-4:
    tau_s = tau_0 + k (F_max - f_ref) with scatter sigma_e, each with its standard error."""

    tau_0_mpa: float
    tau_0_se_mpa: float
    f_ref_n: float
    slope_mpa_per_n: float
    slope_se_mpa_per_n: float
    scatter_mpa: float
    scatter_se_mpa: float
    n_assumed: int
    chi2: float
    dof: int


class BondPrediction(TypedDict):
    """Predicted shear bond strength of presses with a given peak-force mean and spread, MPa."""

    tau_s_mean_mpa: float
    tau_s_std_mpa: float


class BondStrength(BondPrediction):
    """`trowel.bond_strength`: the prediction with the model it came from."""

    model: BondModel


class TargetCell(TypedDict):
    """A measured cell a plant is fitted to: presses of `method` at `f_d_n`."""

    method: Method
    f_d_n: float
    mean_n: float
    std_n: float
    n: int


class FittedKey(TypedDict):
    """One fitted scenario key: its start, fitted value and standard error."""

    key: str
    start: float
    value: float
    se: float


class Residual(TypedDict):
    """How one target is met: (predicted - target) / sigma as `z`."""

    method: Method
    f_d_n: float
    statistic: str
    target_n: float
    predicted_n: float
    sigma_n: float
    z: float


class FitReport(TypedDict):
    """`trowel.calibrate`: the fitted keys, every residual, chi2, and the fitted scenario's TOML."""

    keys: List[FittedKey]
    residuals: List[Residual]
    chi2: float
    dof: int
    evaluations: int
    validation: List[Residual]
    validation_chi2: float
    scenario_toml: str


class BaseParameters(TypedDict):
    """Numerical base parameters: β = π[independent] + K π[dependent]."""

    independent: List[int]
    dependent: List[int]
    rank: int
    condition: float
    k: Array


class Excitation(TypedDict):
    """A Fourier excitation (Eq. 26) sampled over one period (rows per instant)."""

    t: Array
    q: Array
    v: Array
    a: Array
    condition: float
    a_coeffs: Array
    b_coeffs: Array


class _IdentificationBase(TypedDict):
    independent: List[int]
    beta: Array
    rmse: List[float]


class Identification(_IdentificationBase, total=False):
    """An identification: base parameters ``beta`` on ``independent`` columns, per-joint RMSE
    (N·m), and for the physically consistent fit the full parameters ``pi``."""

    pi: Array
