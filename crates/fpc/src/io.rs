//! What goes into and comes out of a control tick.

use crate::Real;
use core::fmt;

/// One control tick's input. Positions along the press axis in m (growing toward the wall),
/// force in N, time in s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement<T> {
    /// Current end-effector position x_c on the press axis, m.
    pub x: T,
    /// Current contact force F_c = F_e − F_i (Eq. 14), N; positive pressing into the mortar.
    pub f_c: T,
    /// Time since the previous tick δt, s.
    pub dt: T,
}

/// The reshaped reference for the joint controller (Eq. 15, 16, 22).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Command<T> {
    /// Position reference x̃ = x_c + v_r δt, m (Eq. 22).
    pub x_ref: T,
    /// Velocity reference v_r = v_c + A_n δt, m/s (Eq. 15, 16).
    pub v_ref: T,
    /// Acceleration actually commanded (v_r − v_c)/δt after clamping, m/s².
    pub a_ref: T,
}

/// The two motion profiles of Fig. 3 / Table 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Case {
    /// Case 1 (x_b <= Δx, latch set): cruise at v_c, then brake at A_r.
    Case1,
    /// Case 2: brake at A_0 = −v_c²/(2Δx) (Eq. 21); latched once entered.
    Case2,
}

/// Where a press is.
/// Serialised as its [`Stage::name`] (`"case1"`), see `record.rs`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// Moving toward the mortar at v0; force-position control not yet active.
    Approach,
    /// Following a planned profile (constant velocity or feedforward).
    Playback,
    /// The force-position regulator in one of its cases.
    Regulating(Case),
    /// Stopped at the target; the reference holds.
    Done,
    /// A fault was detected: braking at A_m to rest, then holding.
    SafeStop,
}

impl Stage {
    /// Every stage, in the order of [`Stage::code`].
    pub const ALL: [Stage; 6] = [
        Stage::Approach,
        Stage::Playback,
        Stage::Regulating(Case::Case1),
        Stage::Regulating(Case::Case2),
        Stage::Done,
        Stage::SafeStop,
    ];

    /// The stage's name as logs, Python, the C example and the firmware's report write it.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Approach => "approach",
            Self::Playback => "playback",
            Self::Regulating(Case::Case1) => "case1",
            Self::Regulating(Case::Case2) => "case2",
            Self::Done => "done",
            Self::SafeStop => "safe_stop",
        }
    }

    /// The stage called `name`, if there is one.
    pub fn from_name(name: &str) -> Option<Stage> {
        Stage::ALL.into_iter().find(|s| s.name() == name)
    }

    /// The stage's number, as the C ABI's `TrowelStage` and the firmware's report give it.
    pub fn code(self) -> u8 {
        match self {
            Self::Approach => 0,
            Self::Playback => 1,
            Self::Regulating(Case::Case1) => 2,
            Self::Regulating(Case::Case2) => 3,
            Self::Done => 4,
            Self::SafeStop => 5,
        }
    }
}

/// Which reading of a [`Measurement`] a fault is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Signal {
    /// The position x_c.
    Position,
    /// The contact force F_c.
    Force,
}

impl Signal {
    /// The field's name in [`Measurement`].
    pub fn field(self) -> &'static str {
        match self {
            Signal::Position => "x",
            Signal::Force => "f_c",
        }
    }
}

/// A fault that stops the press. Serialised tagged by its [`Fault::name`]
/// (`{"kind": "over_force", "force": 9.2, "limit": 9.0}`), see `record.rs`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Fault {
    /// A measurement was NaN or infinite.
    NonFinite(Signal),
    /// δt outside (0, 10·dt]: the value received, s.
    BadDt(f64),
    /// The contact force exceeded the abort limit.
    OverForce {
        /// Force read, N.
        force: f64,
        /// Abort limit, N.
        limit: f64,
    },
    /// The position read is further from the last reference than the arm can be: an encoder
    /// glitch, a zeroed or foreign frame (`tracking_tolerance`).
    TrackingError {
        /// Position read, m.
        measured: f64,
        /// Where the last reference put the arm, m.
        expected: f64,
    },
    /// No reading passed the activation force by `contact_margin` past the planned contact:
    /// no mortar, or a dead load cell.
    NoContact {
        /// Distance travelled past the planned contact, m.
        depth: f64,
    },
    /// The load cell read at or above 98 % of its range for longer than the debounce (a cell
    /// too small for F_d, or overloaded).
    SensorSaturated {
        /// Force read, N.
        force: f64,
        /// 98 % of `sensor_range`, N.
        limit: f64,
    },
    /// Before contact the reading left the zero by more than `zero_tolerance` for longer than
    /// the debounce: the cell was not zeroed, or drifted.
    BadZero {
        /// Force read, N.
        force: f64,
        /// The zero it was expected at, N.
        zero: f64,
    },
    /// After contact the reading fell back to the zero for longer than the debounce while the
    /// brick was still pressing: the load cell died or came loose.
    ForceLost {
        /// Force read, N.
        force: f64,
        /// Highest reading of the press, N.
        peak: f64,
    },
}

impl Fault {
    /// The fault's number, as the C ABI's `TrowelFault` and the firmware's report give it
    /// (0 is no fault there).
    pub fn code(&self) -> u8 {
        match self {
            Self::NonFinite(Signal::Position) => 1,
            Self::NonFinite(Signal::Force) => 2,
            Self::BadDt(_) => 3,
            Self::OverForce { .. } => 4,
            Self::TrackingError { .. } => 5,
            Self::NoContact { .. } => 6,
            Self::SensorSaturated { .. } => 7,
            Self::BadZero { .. } => 8,
            Self::ForceLost { .. } => 9,
        }
    }

    /// The fault's name as logs, Python and reports write it (`tracking_error`, `no_contact`, …).
    pub fn name(&self) -> &'static str {
        match self {
            Self::NonFinite(Signal::Position) => "non_finite_x",
            Self::NonFinite(Signal::Force) => "non_finite_force",
            Self::BadDt(_) => "bad_dt",
            Self::OverForce { .. } => "over_force",
            Self::TrackingError { .. } => "tracking_error",
            Self::NoContact { .. } => "no_contact",
            Self::SensorSaturated { .. } => "sensor_saturated",
            Self::BadZero { .. } => "bad_zero",
            Self::ForceLost { .. } => "force_lost",
        }
    }
}

impl fmt::Display for Fault {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::NonFinite(signal) => {
                write!(f, "measurement `{}` is not finite", signal.field())
            }
            Self::BadDt(dt) => write!(f, "tick period {dt} s is outside (0, 10 dt]"),
            Self::OverForce { force, limit } => {
                write!(
                    f,
                    "contact force {force:.3} N exceeded the abort limit {limit:.3} N"
                )
            }
            Self::TrackingError { measured, expected } => write!(
                f,
                "position {:.4} mm read where the reference put the arm at {:.4} mm",
                measured * 1e3,
                expected * 1e3
            ),
            Self::NoContact { depth } => write!(
                f,
                "no contact {:.3} mm past the planned contact: no mortar, or a dead load cell",
                depth * 1e3
            ),
            Self::SensorSaturated { force, limit } => write!(
                f,
                "load cell saturated: {force:.3} N at or above {limit:.3} N (98 % of its range)"
            ),
            Self::BadZero { force, zero } => write!(
                f,
                "load cell reads {force:.3} N before contact where its zero is {zero:.3} N"
            ),
            Self::ForceLost { force, peak } => write!(
                f,
                "contact force fell to {force:.3} N after a peak of {peak:.3} N while pressing"
            ),
        }
    }
}

impl core::error::Error for Fault {}

/// F_d lies outside what is reachable for the penetration left at activation (Eq. 7).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(bound(
        serialize = "T: serde::Serialize + Real",
        deserialize = "T: serde::Deserialize<'de> + Real"
    ))
)]
pub struct Unreachable<T> {
    /// Desired peak force F_d, N.
    pub desired: T,
    /// Lowest reachable peak force from the activation state, N (NaN if the press could not
    /// even stop within the travel left).
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_nan"))]
    pub low: T,
    /// Highest reachable peak force from the activation state, N (NaN likewise).
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_nan"))]
    pub high: T,
}

impl<T: Real> Unreachable<T> {
    /// The verdict on F_d = `desired` from a reachable range (Eq. 10): `None` inside it, the
    /// range outside it, and NaN ends when no range exists (the press cannot stop in time).
    pub fn verdict<E>(desired: T, reach: Result<trowel_profile::Reach<T>, E>) -> Option<Self> {
        match reach {
            Ok(r) if r.contains(desired) => None,
            Ok(r) => Some(Self {
                desired,
                low: r.low,
                high: r.high,
            }),
            Err(_) => Some(Self {
                desired,
                low: T::nan(),
                high: T::nan(),
            }),
        }
    }
}

/// Everything one tick decided, for the joint controller and for the log.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Output<T> {
    /// The reference to track.
    pub command: Command<T>,
    /// Where the press is after this tick.
    pub stage: Stage,
    /// Estimated peak force F_hat (Eq. 18), N, while regulating.
    pub f_hat: Option<T>,
    /// Braking distance x_b = v_c²/(2 A_r) (Eq. 20), m, while regulating.
    pub x_b: Option<T>,
    /// Distance left Δx = x_d − x_c, m.
    pub delta_x: T,
    /// The fault that put the press into [`Stage::SafeStop`], if any.
    pub fault: Option<Fault>,
    /// Set on the activation tick when F_d is outside the reachable range.
    pub unreachable: Option<Unreachable<T>>,
}

/// The small `Copy` state a strategy advances each tick.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(bound(
        serialize = "T: serde::Serialize + Real",
        deserialize = "T: serde::Deserialize<'de> + Real"
    ))
)]
pub struct PressState<T> {
    /// Current stage.
    pub stage: Stage,
    /// Last commanded velocity, m/s: the regulator's v_c (equal to the measured velocity under
    /// perfect tracking, and free of sensor noise); 0 before the first command.
    pub v: T,
    /// Last position read that passed every check, m: where a safe stop starts from (NaN
    /// before the first).
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_nan"))]
    pub x_last: T,
    /// Last commanded reference x̃, m (NaN before the first command): what the next reading
    /// is checked against and the next reference may move from by one tick's motion only.
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_nan"))]
    pub x_ref: T,
    /// Time since the first tick, s.
    pub elapsed: T,
    /// Highest force read while pressing, N: above the activation force, the brick is in
    /// contact.
    pub f_peak: T,
    /// How long the reading has been saturated, off its zero before contact, and lost after
    /// contact, s (the load-cell checks' debounce clocks).
    pub t_saturated: T,
    /// See `t_saturated`.
    pub t_off_zero: T,
    /// See `t_saturated`.
    pub t_lost: T,
    /// Time into a playback profile, s.
    pub t: T,
    /// Table 1's flag: Case 1 is still allowed.
    pub case1_latch: bool,
    /// Position at activation, m.
    pub x_act: T,
    /// Penetration estimated at activation from the force reading, m.
    pub p_act: T,
    /// The fault that stopped the press, kept for the report.
    pub fault: Option<Fault>,
    /// The reachability report made at activation, kept for the report.
    pub unreachable: Option<Unreachable<T>>,
    /// The reference held once the press is done; in a safe stop, the stop's own reference,
    /// integrated from the held position, m (NaN before).
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_nan"))]
    pub x_hold: T,
}

impl<T> AsRef<PressState<T>> for PressState<T> {
    fn as_ref(&self) -> &PressState<T> {
        self
    }
}

impl<T> AsMut<PressState<T>> for PressState<T> {
    fn as_mut(&mut self) -> &mut PressState<T> {
        self
    }
}

impl<T: Real> PressState<T> {
    /// At rest at an unknown position, approach not begun: nothing commanded yet, so the first
    /// ticks ramp to v0 at A_m and a fault before them holds still.
    pub fn at_rest() -> Self {
        Self {
            stage: Stage::Approach,
            v: T::zero(),
            x_last: T::nan(),
            x_ref: T::nan(),
            elapsed: T::zero(),
            f_peak: T::zero(),
            t_saturated: T::zero(),
            t_off_zero: T::zero(),
            t_lost: T::zero(),
            t: T::zero(),
            case1_latch: true,
            x_act: T::zero(),
            p_act: T::zero(),
            fault: None,
            unreachable: None,
            x_hold: T::nan(),
        }
    }
}
