//! The `#[repr(C)]` data C reads and writes field by field: the configuration, the mortar,
//! profile limits and results, and one tick's measurement and output. SI units throughout.

// For the doc links only: the entry points that fill these structs with defaults.
#[cfg(doc)]
use crate::{trowel_adaptive_config_for_period, trowel_mortar_paper, trowel_press_config_paper};

/// The press configuration before validation (Sec. 3.4.2 defaults from
/// [`trowel_press_config_paper`]). SI units.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct TrowelPressConfig {
    /// Target position x_d on the press axis, m (x grows toward the wall).
    pub x_d: f64,
    /// Desired peak contact force F_d, N (paper: 8 N).
    pub f_d: f64,
    /// Approach and contact velocity v0, m/s (1 mm/s).
    pub v0: f64,
    /// Lowest cruise speed v_min, m/s (0.2 mm/s).
    pub v_min: f64,
    /// Highest pressing speed v_max, m/s (8 mm/s).
    pub v_max: f64,
    /// Maximum acceleration A_m, m/s² (100 mm/s²).
    pub a_m: f64,
    /// Rated acceleration A_r of Case 1, m/s² (80 mm/s²).
    pub a_r: f64,
    /// Force-regulating coefficient k_f of the tanh law (Table 1), N (1 N).
    pub k_f: f64,
    /// Contact force that activates force-position control, N (0.5 N).
    pub f_activation: f64,
    /// Lowest Case 2 speed so a press always ends, m/s (0.05 mm/s).
    pub v_creep: f64,
    /// Contact force that aborts the press, N (20 N).
    pub f_abort: f64,
    /// Control period δt, s (1 ms).
    pub dt: f64,
    /// Never command a position past x_d (true; false reproduces Table 1 as printed).
    pub overshoot_guard: bool,
    /// Where the press starts, x_0, m: held if a fault comes before any position was read
    /// (−2.0 mm).
    pub x_start: f64,
    /// Planned first contact x_d − (thickness − gap), m (−1.8 mm).
    pub x_contact: f64,
    /// Travel past `x_contact` with no reading above `f_activation` before `NO_CONTACT`, m
    /// (0.5 mm; at most x_d − x_contact).
    pub contact_margin: f64,
    /// Largest plausible distance of a position read from the last reference, m (0.05 mm).
    pub tracking_tolerance: f64,
    /// Check positions against the last reference and move it one tick's motion at most (true;
    /// false runs Eq. (22) as printed).
    pub tracking_guard: bool,
    /// Load-cell range, N; 98 % of it counts as saturated (200 N, assumed).
    pub sensor_range: f64,
    /// The reading at rest before contact, N (0: a zeroed cell).
    pub f_zero: f64,
    /// Largest plausible distance of a reading from `f_zero` before contact, N (0.32 N).
    pub zero_tolerance: f64,
    /// How long a load-cell fault must last before the press stops, s (30 ms).
    pub sensor_debounce: f64,
    /// Check the load cell for no contact, saturation, a bad zero and a lost force (true).
    pub sensor_guard: bool,
}

/// The identified mortar model F = (a v + b) p, Eq. (28); paper: a = 3.05e5 N·s/m²,
/// b = 3.25e3 N/m ([`trowel_mortar_paper`]).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct TrowelMortar {
    /// Viscous coefficient a, N·s/m² (>= 0).
    pub a: f64,
    /// Stiffness coefficient b, N/m (> 0).
    pub b: f64,
}

/// Contact velocity and limits of the multi-stage trapezoid (Eq. 8), SI units.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct TrowelLimits {
    /// Velocity at first contact v0, m/s.
    pub v0: f64,
    /// Lowest cruise speed v_min, m/s.
    pub v_min: f64,
    /// Highest cruise speed v_max, m/s.
    pub v_max: f64,
    /// Maximum acceleration and deceleration A_m, m/s².
    pub a_m: f64,
}

/// Where a profile starts and how far it goes.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct TrowelTravel {
    /// Penetration at the start, m (0 at first contact).
    pub p_start: f64,
    /// Distance left to the target, m (thickness − gap from first contact).
    pub distance: f64,
    /// Contact force already on the brick, N.
    pub f_start: f64,
}

/// The reachable range of peak force, Eq. (7), (10).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct TrowelReach {
    /// Lowest reachable peak force F_low = h_f(v_min), N.
    pub low: f64,
    /// Highest reachable peak force F_high = h_f(v_s,max), N.
    pub high: f64,
    /// Cruise speed at the low end, m/s.
    pub v_s_low: f64,
    /// Cruise speed at the high end, m/s.
    pub v_s_high: f64,
}

/// A solved feedforward profile, Eq. (11)-(12).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct TrowelFeedforward {
    /// Cruise speed v_s of the trapezoid, m/s.
    pub v_s: f64,
    /// Cruise duration Δt, s.
    pub cruise_time: f64,
    /// Whole profile duration, s.
    pub duration: f64,
    /// F_hat of the profile, Eq. (31), N (equals F_d to the solve's tolerance).
    pub f_hat: f64,
    /// Root-find iterations used (capped).
    pub iterations: u32,
    /// The range the solve bracketed in.
    pub reach: TrowelReach,
}

/// One control tick's input (Eq. 14).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct TrowelMeasurement {
    /// Current position x_c on the press axis, m.
    pub x: f64,
    /// Contact force F_c = F_e − F_i (Eq. 14), N, positive into the mortar.
    pub f_c: f64,
    /// Time since the previous tick δt, s.
    pub dt: f64,
}

/// Where a press is.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrowelStage {
    /// Moving toward the mortar at v0.
    Approach = 0,
    /// Following a planned profile (constant velocity, feedforward).
    Playback,
    /// Regulating in Case 1 (Fig. 3a): cruise, then brake at A_r.
    Case1,
    /// Regulating in Case 2 (Fig. 3b): brake at A_0 = −v_c²/(2Δx), Eq. (21).
    Case2,
    /// Stopped at the target; the reference holds.
    Done,
    /// A fault was detected: braking at A_m to rest, then holding.
    SafeStop,
}

/// The fault that stopped a press.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrowelFault {
    /// No fault.
    None = 0,
    /// The position was NaN or infinite.
    NonFiniteX,
    /// The contact force was NaN or infinite.
    NonFiniteForce,
    /// δt outside (0, 10 dt] (`fault_value` = δt, s).
    BadDt,
    /// The force exceeded the abort limit (`fault_value` = force, `fault_limit` = limit, N).
    OverForce,
    /// A position read too far from the last reference (`fault_value` = measured,
    /// `fault_limit` = expected, m).
    TrackingError,
    /// No reading above the activation force by `contact_margin` past the planned contact
    /// (`fault_value` = depth past it, m).
    NoContact,
    /// The load cell read at or above 98 % of its range (`fault_value` = force,
    /// `fault_limit` = that level, N).
    SensorSaturated,
    /// Before contact the reading left its zero (`fault_value` = force, `fault_limit` = zero, N).
    BadZero,
    /// After contact the reading fell back to its zero while pressing (`fault_value` = force,
    /// `fault_limit` = the press's peak reading, N).
    ForceLost,
}

/// Everything one tick decided (Eq. 15, 16, 18, 20, 22), SI units; NaN where a value does not
/// apply in the tick's stage.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct TrowelOutput {
    /// Position reference x̃ = x_c + v_r δt, Eq. (22), m.
    pub x_ref: f64,
    /// Velocity reference v_r = v_c + A_n δt, Eq. (15), (16), m/s.
    pub v_ref: f64,
    /// Acceleration commanded after clamping, m/s².
    pub a_ref: f64,
    /// Stage after this tick.
    pub stage: TrowelStage,
    /// Estimated peak force F_hat, Eq. (18), N (NaN unless regulating).
    pub f_hat: f64,
    /// Braking distance x_b = v_c²/(2 A_r), Eq. (20), m (NaN unless regulating).
    pub x_b: f64,
    /// Distance left Δx = x_d − x_c, m.
    pub delta_x: f64,
    /// The fault that put the press into `TROWEL_STAGE_SAFE_STOP`.
    pub fault: TrowelFault,
    /// The fault's value (see [`TrowelFault`]: δt in s, a force in N or a position in m), NaN
    /// otherwise.
    pub fault_value: f64,
    /// The fault's limit or expectation (see [`TrowelFault`]), NaN otherwise.
    pub fault_limit: f64,
    /// Set on the activation tick when F_d is outside the reachable range, Eq. (7), by the
    /// strategy's judgement then; after the press, ask [`trowel_controller_verdict`].
    pub unreachable: bool,
    /// Lowest reachable peak force from the activation state, N (NaN unless `unreachable`).
    pub unreachable_low: f64,
    /// Highest reachable peak force from the activation state, N (NaN unless `unreachable`).
    pub unreachable_high: f64,
}

/// Whether F_d was out of reach, from [`trowel_controller_verdict`].
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct TrowelVerdict {
    /// F_d lies outside the reachable range, Eq. (7).
    pub unreachable: bool,
    /// Lowest reachable peak force, N (NaN unless `unreachable`, and NaN too when no range
    /// exists: the press could not stop in the travel left).
    pub low: f64,
    /// Highest reachable peak force, N (NaN as `low` is).
    pub high: f64,
}

/// How the adaptive strategy learns and what it is told about its load cell (SI units);
/// defaults from [`trowel_adaptive_config_for_period`].
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct TrowelAdaptiveConfig {
    /// Memory of the estimator, s (10 s).
    pub memory: f64,
    /// Relative standard deviation of the prior a and b (0.3; b's shares: see `AdaptiveConfig`).
    pub prior_spread: f64,
    /// a stays within [prior / bound, prior · bound], each share of b below the whole prior b
    /// · bound, and the stiffening below q₀ · bound (3).
    pub bound: f64,
    /// Relaxation time τ of the mortar batch from a hold test, s (0: none).
    pub relaxation_time: f64,
    /// Share ρ of the elastic stiffness that never relaxes (1).
    pub relaxation_equilibrium: f64,
    /// Width k_f of its tanh law, N (0: the press configuration's).
    pub k_f: f64,
    /// Standard deviation of a reading, N (0.05 N).
    pub noise: f64,
    /// Outlier gate, in standard deviations of the prediction (6).
    pub outlier_gate: f64,
    /// Least motion between two updates, m (1 µm).
    pub min_excitation: f64,
    /// Transport delay of the reading, s (0), at most 15 control periods.
    pub sensor_delay: f64,
    /// Cut-off of the load cell's anti-aliasing filter, Hz (0: none).
    pub sensor_filter_hz: f64,
    /// Sample rate of the load cell, Hz (the control rate).
    pub sensor_rate_hz: f64,
    /// Time after activation before samples are learned from, s (20 ms).
    pub settle: f64,
    /// How long a reading must stay past the activation or abort threshold, s (2 ms).
    pub debounce: f64,
    /// The prior stiffening q₀ from a loading test of the batch, N/m² (0: a straight stiffness,
    /// not estimated).
    pub stiffening: f64,
    /// Relative standard deviation of q₀ (0.5).
    pub stiffening_spread: f64,
    /// Exponent n of the loading test's power law F = K pⁿ, 1 < n ≤ 3 (2); used with an origin.
    pub stiffening_exponent: f64,
    /// Penetration at activation by that law, m (0: no power shape, the stiffening is q Δp²).
    pub stiffening_origin: f64,
    /// Prior correlation of b_e and q under the power shape, in (−1, 1) (0.9).
    pub stiffening_correlation: f64,
}
