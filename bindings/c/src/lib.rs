//! The C ABI of the press controller (Zhou et al. 2025), for existing C and C++ real-time loops
//! such as a ros2_control hardware interface or a vendor's controller.
//!
//! It exists because those loops cannot call Rust generics: this crate fixes the float type to
//! `double` and the mortar model to the identified one (Eq. 28), and is otherwise only
//! conversion and delegation to `trowel-fpc` and `trowel-profile`. The rules it keeps:
//! * **Caller-allocated, opaque state.** Parameters, controllers and controller state live in
//!   storage the caller owns, sized by the `TROWEL_*_WORDS` constants of `trowel.h`; a
//!   compile-time assertion below checks that each Rust type fits and is aligned. Each slot
//!   carries a tag, so storage that no constructor filled is refused with
//!   `TROWEL_STATUS_UNINITIALIZED` rather than read.
//! * **No allocation.** Nothing here or in the core allocates.
//! * **No panic across the boundary.** Every entry point checks its pointers (null gives
//!   `TROWEL_STATUS_NULL_ARGUMENT`) and maps every core error to a status code; the code has
//!   no indexing, no unwrap and no arithmetic that can trap. The guarantee is checked at link
//!   time: with the `no-panic` feature, an optimised build wraps every entry point in
//!   `no_panic`, whose guard references an undefined symbol unless the optimiser proves the
//!   function cannot unwind (`scripts/test-firmware.sh` links the C example against that
//!   build). The same core code links panic-free on the Cortex-M4F firmware.
//! * **SI units**: m, m/s, m/s², N, s.
//!
//! Pointers must be valid and aligned for their type (C's own rules); that is the caller's
//! side of the contract and the reason the functions are `unsafe extern "C"`.
// FFI is pointer work; every unsafe block below dereferences a pointer the caller handed in.
#![allow(unsafe_code)]
#![warn(missing_docs)]

use core::ffi::c_char;
use core::mem::{align_of, size_of};
use trowel_fpc::{
    Adaptive, AdaptiveConfig, AdaptiveState, Case, ConstantVelocity, Fault, Feedback,
    FeedforwardPlayback, Measurement, Output, ParamError, PressConfig, PressParams, PressState,
    PressStrategy, Signal, Stage,
};
use trowel_mortar::{Identified, ModelError};
use trowel_profile::{PressLimits, ProfileError, Travel};

#[cfg(feature = "no-panic")]
use no_panic::no_panic;

/// Size of [`TrowelParams`] in 64-bit words.
pub const TROWEL_PARAMS_WORDS: usize = 32;
/// Size of [`TrowelController`] in 64-bit words.
pub const TROWEL_CONTROLLER_WORDS: usize = 128;
/// Size of [`TrowelState`] in 64-bit words (the adaptive strategy's estimator included).
pub const TROWEL_STATE_WORDS: usize = 160;
/// Bytes of a field name in [`TrowelError`], including the terminating NUL.
pub const TROWEL_FIELD_LEN: usize = 32;

/// What a call did: `TROWEL_STATUS_OK`, or why it did nothing. Details are in [`TrowelError`].
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrowelStatus {
    /// Success.
    Ok = 0,
    /// A required pointer was NULL.
    NullArgument,
    /// Opaque storage that no constructor has filled (or of another kind), or a state made by
    /// a controller of another strategy.
    Uninitialized,
    /// An input was NaN or infinite (`field`).
    NonFinite,
    /// An input that must be positive was not (`field`, `value`).
    NonPositive,
    /// An input that must be non-negative was negative (`field`, `value`).
    Negative,
    /// An input exceeded another (`field` names both, `value` and `limit` are theirs).
    MustBeBelow,
    /// v_min >= v_max (`value` = v_min, `limit` = v_max).
    VminNotBelowVmax,
    /// v0 > v_max (`value` = v0, `limit` = v_max).
    V0AboveVmax,
    /// Braking from v0 at A_m needs more travel than there is (`value` = braking distance,
    /// `limit` = travel).
    CannotStop,
    /// F_d outside the reachable range, Eq. (7) (`value` = F_d, `low`, `high`).
    Unreachable,
    /// The feedforward root-find hit its cap (`value` = residual in N, `limit` = iterations).
    NotConverged,
    /// A mortar parameter outside its admissible interval (`field`, `value`, `low`, `high`).
    OutOfRange,
}

/// The details of a failed call; every number in SI units, NaN where it does not apply.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct TrowelError {
    /// The same code the call returned.
    pub status: TrowelStatus,
    /// The offending field, NUL-terminated (e.g. `"a_r"`, `"v_min < v_max"`).
    pub field: [c_char; TROWEL_FIELD_LEN],
    /// The offending value.
    pub value: f64,
    /// The limit it broke.
    pub limit: f64,
    /// Lowest reachable peak force for `TROWEL_STATUS_UNREACHABLE`, N.
    pub low: f64,
    /// Highest reachable peak force for `TROWEL_STATUS_UNREACHABLE`, N.
    pub high: f64,
}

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
    /// Set on the activation tick when F_d is outside the reachable range, Eq. (7).
    pub unreachable: bool,
    /// Lowest reachable peak force from the activation state, N (NaN unless `unreachable`).
    pub unreachable_low: f64,
    /// Highest reachable peak force from the activation state, N (NaN unless `unreachable`).
    pub unreachable_high: f64,
}

/// Validated press parameters, opaque (caller-allocated; fill with [`trowel_params_new`]).
#[repr(C)]
pub struct TrowelParams {
    /// Storage only: never read or written from C.
    pub opaque: [u64; TROWEL_PARAMS_WORDS],
}

/// A press strategy with its parameters, opaque (caller-allocated; fill with one of the
/// `trowel_controller_*` constructors).
#[repr(C)]
pub struct TrowelController {
    /// Storage only: never read or written from C.
    pub opaque: [u64; TROWEL_CONTROLLER_WORDS],
}

/// The small state a controller advances each tick, opaque (caller-allocated; fill with
/// [`trowel_controller_initial_state`]). Plain data: copying the bytes copies the state.
#[repr(C)]
pub struct TrowelState {
    /// Storage only: never read or written from C.
    pub opaque: [u64; TROWEL_STATE_WORDS],
}

/// The strategies behind [`TrowelController`]; a new strategy is one more variant.
#[derive(Clone, Copy)]
enum Controller {
    Constant(ConstantVelocity<f64>),
    Feedforward(FeedforwardPlayback<f64>),
    Feedback(Feedback<f64, Identified<f64>>),
    Adaptive(Adaptive<f64>),
}

/// What [`TrowelState`] holds: the press state every strategy has, or the adaptive strategy's,
/// which carries its estimator too.
// It lives in the caller's fixed-size storage, sized for the larger variant: boxing is neither
// possible (no allocation) nor wanted.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Copy)]
enum ControllerState {
    Press(PressState<f64>),
    Adaptive(AdaptiveState<f64>),
}

impl Controller {
    // A `match` per call rather than `dyn`: static calls let the optimiser see (and the
    // `no-panic` build prove) that no path unwinds. `None` when the state is another
    // strategy's.
    fn step(&self, state: &mut ControllerState, m: &Measurement<f64>) -> Option<Output<f64>> {
        match (self, state) {
            (Controller::Constant(s), ControllerState::Press(st)) => Some(s.step(st, m)),
            (Controller::Feedforward(s), ControllerState::Press(st)) => Some(s.step(st, m)),
            (Controller::Feedback(s), ControllerState::Press(st)) => Some(s.step(st, m)),
            (Controller::Adaptive(s), ControllerState::Adaptive(st)) => Some(s.step(st, m)),
            _ => None,
        }
    }

    fn initial_state(&self) -> ControllerState {
        match self {
            Controller::Constant(s) => ControllerState::Press(s.initial_state()),
            Controller::Feedforward(s) => ControllerState::Press(s.initial_state()),
            Controller::Feedback(s) => ControllerState::Press(s.initial_state()),
            Controller::Adaptive(s) => ControllerState::Adaptive(s.initial_state()),
        }
    }
}

/// A tagged value in opaque storage: the tag tells filled storage of this kind from anything
/// else.
#[repr(C)]
#[derive(Clone, Copy)]
struct Slot<T> {
    tag: u64,
    value: T,
}

/// Opaque storage of one Rust type: its tag, and the compile-time proof that it fits.
trait Opaque: Sized {
    type Value: Copy;
    const TAG: u64;
    const FITS: () = assert!(
        size_of::<Slot<Self::Value>>() <= size_of::<Self>()
            && align_of::<Slot<Self::Value>>() <= align_of::<Self>(),
        "an opaque TROWEL_*_WORDS constant is too small for its Rust type"
    );
}

impl Opaque for TrowelParams {
    type Value = PressParams<f64>;
    const TAG: u64 = 0x7472_6f77_5041_5231; // "trowPAR1"
}
impl Opaque for TrowelController {
    type Value = Controller;
    const TAG: u64 = 0x7472_6f77_4354_4c31; // "trowCTL1"
}
impl Opaque for TrowelState {
    type Value = ControllerState;
    const TAG: u64 = 0x7472_6f77_5354_4131; // "trowSTA1"
}

/// Writes `value` into the caller's storage `out` (which may hold anything before).
///
/// # Safety
/// `out` is null or valid for writes of `O` and aligned.
unsafe fn store<O: Opaque>(out: *mut O, value: O::Value) -> TrowelStatus {
    #[allow(clippy::let_unit_value)]
    let () = O::FITS;
    if out.is_null() {
        return TrowelStatus::NullArgument;
    }
    // SAFETY: non-null, valid and aligned for `O` (caller), and `O` holds a `Slot` (FITS).
    unsafe { (out as *mut Slot<O::Value>).write(Slot { tag: O::TAG, value }) };
    TrowelStatus::Ok
}

/// The value a constructor stored in `p`, if it did.
///
/// # Safety
/// `p` is null or valid for reads of `O` and aligned.
unsafe fn load<'a, O: Opaque>(p: *const O) -> Result<&'a O::Value, TrowelStatus> {
    #[allow(clippy::let_unit_value)]
    let () = O::FITS;
    if p.is_null() {
        return Err(TrowelStatus::NullArgument);
    }
    // SAFETY: readable and aligned (caller); the tag is a plain u64 at offset 0.
    if unsafe { (p as *const u64).read() } != O::TAG {
        return Err(TrowelStatus::Uninitialized);
    }
    // SAFETY: the tag says a constructor wrote a `Slot<O::Value>` here.
    Ok(unsafe { &(*(p as *const Slot<O::Value>)).value })
}

/// Like [`load`], for a value the call advances in place.
///
/// # Safety
/// `p` is null or valid for reads and writes of `O` and aligned.
unsafe fn load_mut<'a, O: Opaque>(p: *mut O) -> Result<&'a mut O::Value, TrowelStatus> {
    // SAFETY: as `load`, and the caller hands us exclusive access for the call.
    unsafe { load::<O>(p) }?;
    Ok(unsafe { &mut (*(p as *mut Slot<O::Value>)).value })
}

/// A plain input struct, or `NullArgument`.
///
/// # Safety
/// `p` is null or valid for reads and aligned.
unsafe fn read<T: Copy>(p: *const T) -> Result<T, TrowelStatus> {
    if p.is_null() {
        Err(TrowelStatus::NullArgument)
    } else {
        // SAFETY: non-null, valid and aligned (caller).
        Ok(unsafe { p.read() })
    }
}

/// Writes a plain output struct, or returns `NullArgument`.
///
/// # Safety
/// `p` is null or valid for writes and aligned.
unsafe fn write<T>(p: *mut T, value: T) -> TrowelStatus {
    if p.is_null() {
        TrowelStatus::NullArgument
    } else {
        // SAFETY: non-null, valid and aligned (caller).
        unsafe { p.write(value) };
        TrowelStatus::Ok
    }
}

/// An error with only its status set.
fn bare(status: TrowelStatus) -> TrowelError {
    TrowelError {
        status,
        field: [0; TROWEL_FIELD_LEN],
        value: f64::NAN,
        limit: f64::NAN,
        low: f64::NAN,
        high: f64::NAN,
    }
}

/// Copies `parts` into a NUL-terminated field name, truncating if needed.
fn field(parts: &[&str]) -> [c_char; TROWEL_FIELD_LEN] {
    let mut out = [0 as c_char; TROWEL_FIELD_LEN];
    let bytes = parts.iter().flat_map(|p| p.bytes());
    // The last byte stays NUL.
    for (slot, b) in out.iter_mut().take(TROWEL_FIELD_LEN - 1).zip(bytes) {
        *slot = b as c_char;
    }
    out
}

fn from_model(e: ModelError) -> TrowelError {
    match e {
        ModelError::NonFinite(f) => TrowelError {
            field: field(&[f]),
            ..bare(TrowelStatus::NonFinite)
        },
        ModelError::NonPositive { field: f, value } => TrowelError {
            field: field(&[f]),
            value,
            ..bare(TrowelStatus::NonPositive)
        },
        ModelError::Negative { field: f, value } => TrowelError {
            field: field(&[f]),
            value,
            ..bare(TrowelStatus::Negative)
        },
        ModelError::OutOfRange {
            field: f,
            value,
            low,
            high,
        } => TrowelError {
            field: field(&[f]),
            value,
            low,
            high,
            ..bare(TrowelStatus::OutOfRange)
        },
    }
}

fn from_profile(e: ProfileError) -> TrowelError {
    use ProfileError as P;
    match e {
        P::NonFinite(f) => TrowelError {
            field: field(&[f]),
            ..bare(TrowelStatus::NonFinite)
        },
        P::NonPositive { field: f, value } => TrowelError {
            field: field(&[f]),
            value,
            ..bare(TrowelStatus::NonPositive)
        },
        P::Negative { field: f, value } => TrowelError {
            field: field(&[f]),
            value,
            ..bare(TrowelStatus::Negative)
        },
        P::VminNotBelowVmax { v_min, v_max } => TrowelError {
            field: field(&["v_min < v_max"]),
            value: v_min,
            limit: v_max,
            ..bare(TrowelStatus::VminNotBelowVmax)
        },
        P::V0AboveVmax { v0, v_max } => TrowelError {
            field: field(&["v0 <= v_max"]),
            value: v0,
            limit: v_max,
            ..bare(TrowelStatus::V0AboveVmax)
        },
        P::CannotStop {
            braking_distance,
            distance,
        } => TrowelError {
            field: field(&["braking distance"]),
            value: braking_distance,
            limit: distance,
            ..bare(TrowelStatus::CannotStop)
        },
        P::Unreachable { desired, low, high } => TrowelError {
            field: field(&["f_d"]),
            value: desired,
            low,
            high,
            ..bare(TrowelStatus::Unreachable)
        },
        P::NotConverged {
            iterations,
            residual,
        } => TrowelError {
            field: field(&["feedforward"]),
            value: residual,
            limit: f64::from(iterations),
            ..bare(TrowelStatus::NotConverged)
        },
    }
}

fn from_param(e: ParamError) -> TrowelError {
    match e {
        ParamError::NonFinite(f) => TrowelError {
            field: field(&[f]),
            ..bare(TrowelStatus::NonFinite)
        },
        ParamError::NonPositive { field: f, value } => TrowelError {
            field: field(&[f]),
            value,
            ..bare(TrowelStatus::NonPositive)
        },
        ParamError::MustBeBelow {
            field: f,
            value,
            limit_field,
            limit,
        } => TrowelError {
            field: field(&[f, " < ", limit_field]),
            value,
            limit,
            ..bare(TrowelStatus::MustBeBelow)
        },
        ParamError::Profile(p) => from_profile(p),
        ParamError::Model(m) => from_model(m),
    }
}

/// Returns `e`'s status after writing `e` to `err` (if `err` is not NULL).
///
/// # Safety
/// `err` is null or valid for writes and aligned.
unsafe fn fail(err: *mut TrowelError, e: TrowelError) -> TrowelStatus {
    // SAFETY: forwarded contract; a NULL `err` just means the caller wants the code only.
    unsafe { write(err, e) };
    e.status
}

/// Ends a call: `Ok` or the error's status, with the details written to `err`.
///
/// # Safety
/// `err` is null or valid for writes and aligned.
unsafe fn finish(err: *mut TrowelError, r: Result<(), TrowelError>) -> TrowelStatus {
    match r {
        Ok(()) => TrowelStatus::Ok,
        // SAFETY: forwarded contract.
        Err(e) => unsafe { fail(err, e) },
    }
}

fn config_from_c(c: &TrowelPressConfig) -> PressConfig<f64> {
    PressConfig {
        x_d: c.x_d,
        f_d: c.f_d,
        v0: c.v0,
        v_min: c.v_min,
        v_max: c.v_max,
        a_m: c.a_m,
        a_r: c.a_r,
        k_f: c.k_f,
        f_activation: c.f_activation,
        v_creep: c.v_creep,
        f_abort: c.f_abort,
        dt: c.dt,
        overshoot_guard: c.overshoot_guard,
        x_start: c.x_start,
        x_contact: c.x_contact,
        contact_margin: c.contact_margin,
        tracking_tolerance: c.tracking_tolerance,
        tracking_guard: c.tracking_guard,
        sensor_range: c.sensor_range,
        f_zero: c.f_zero,
        zero_tolerance: c.zero_tolerance,
        sensor_debounce: c.sensor_debounce,
        sensor_guard: c.sensor_guard,
    }
}

fn config_to_c(c: &PressConfig<f64>) -> TrowelPressConfig {
    TrowelPressConfig {
        x_d: c.x_d,
        f_d: c.f_d,
        v0: c.v0,
        v_min: c.v_min,
        v_max: c.v_max,
        a_m: c.a_m,
        a_r: c.a_r,
        k_f: c.k_f,
        f_activation: c.f_activation,
        v_creep: c.v_creep,
        f_abort: c.f_abort,
        dt: c.dt,
        overshoot_guard: c.overshoot_guard,
        x_start: c.x_start,
        x_contact: c.x_contact,
        contact_margin: c.contact_margin,
        tracking_tolerance: c.tracking_tolerance,
        tracking_guard: c.tracking_guard,
        sensor_range: c.sensor_range,
        f_zero: c.f_zero,
        zero_tolerance: c.zero_tolerance,
        sensor_debounce: c.sensor_debounce,
        sensor_guard: c.sensor_guard,
    }
}

fn mortar_from_c(m: &TrowelMortar) -> Result<Identified<f64>, TrowelError> {
    Identified::new(m.a, m.b).map_err(from_model)
}

fn limits_from_c(l: &TrowelLimits) -> Result<PressLimits<f64>, TrowelError> {
    PressLimits::new(l.v0, l.v_min, l.v_max, l.a_m).map_err(from_profile)
}

fn travel_from_c(t: &TrowelTravel) -> Result<Travel<f64>, TrowelError> {
    Travel::mid_press(t.p_start, t.distance, t.f_start).map_err(from_profile)
}

fn stage_to_c(s: Stage) -> TrowelStage {
    match s {
        Stage::Approach => TrowelStage::Approach,
        Stage::Playback => TrowelStage::Playback,
        Stage::Regulating(Case::Case1) => TrowelStage::Case1,
        Stage::Regulating(Case::Case2) => TrowelStage::Case2,
        Stage::Done => TrowelStage::Done,
        Stage::SafeStop => TrowelStage::SafeStop,
    }
}

fn output_to_c(o: &Output<f64>) -> TrowelOutput {
    let (fault, fault_value, fault_limit) = match o.fault {
        None => (TrowelFault::None, f64::NAN, f64::NAN),
        Some(Fault::NonFinite(Signal::Position)) => (TrowelFault::NonFiniteX, f64::NAN, f64::NAN),
        Some(Fault::NonFinite(Signal::Force)) => (TrowelFault::NonFiniteForce, f64::NAN, f64::NAN),
        Some(Fault::BadDt(dt)) => (TrowelFault::BadDt, dt, f64::NAN),
        Some(Fault::OverForce { force, limit }) => (TrowelFault::OverForce, force, limit),
        Some(Fault::TrackingError { measured, expected }) => {
            (TrowelFault::TrackingError, measured, expected)
        }
        Some(Fault::NoContact { depth }) => (TrowelFault::NoContact, depth, f64::NAN),
        Some(Fault::SensorSaturated { force, limit }) => {
            (TrowelFault::SensorSaturated, force, limit)
        }
        Some(Fault::BadZero { force, zero }) => (TrowelFault::BadZero, force, zero),
        Some(Fault::ForceLost { force, peak }) => (TrowelFault::ForceLost, force, peak),
    };
    TrowelOutput {
        x_ref: o.command.x_ref,
        v_ref: o.command.v_ref,
        a_ref: o.command.a_ref,
        stage: stage_to_c(o.stage),
        f_hat: o.f_hat.unwrap_or(f64::NAN),
        x_b: o.x_b.unwrap_or(f64::NAN),
        delta_x: o.delta_x,
        fault,
        fault_value,
        fault_limit,
        unreachable: o.unreachable.is_some(),
        unreachable_low: o.unreachable.map_or(f64::NAN, |u| u.low),
        unreachable_high: o.unreachable.map_or(f64::NAN, |u| u.high),
    }
}

/// Writes the paper's simulation settings (Sec. 3.4.2: F_d 8 N, v0 1 mm/s, v_min 0.2 mm/s,
/// v_max 8 mm/s, A_m 100 mm/s², A_r 80 mm/s², k_f 1 N, activation 0.5 N, δt 1 ms) to `out`.
///
/// # Safety
/// `out` is NULL or valid for writes and aligned.
#[no_mangle]
#[cfg_attr(feature = "no-panic", no_panic)]
pub unsafe extern "C" fn trowel_press_config_paper(out: *mut TrowelPressConfig) -> TrowelStatus {
    // SAFETY: forwarded contract.
    unsafe { write(out, config_to_c(&PressConfig::paper())) }
}

/// Writes the paper's experiment settings (Sec. 3.5: A_m 20 mm/s², A_r 10 mm/s², k_f 2 N) to
/// `out`.
///
/// # Safety
/// `out` is NULL or valid for writes and aligned.
#[no_mangle]
#[cfg_attr(feature = "no-panic", no_panic)]
pub unsafe extern "C" fn trowel_press_config_paper_experiment(
    out: *mut TrowelPressConfig,
) -> TrowelStatus {
    // SAFETY: forwarded contract.
    unsafe { write(out, config_to_c(&PressConfig::paper_experiment())) }
}

/// Writes the paper's identified mortar, Eq. (28): a = 3.05e5 N·s/m², b = 3.25e3 N/m.
///
/// # Safety
/// `out` is NULL or valid for writes and aligned.
#[no_mangle]
#[cfg_attr(feature = "no-panic", no_panic)]
pub unsafe extern "C" fn trowel_mortar_paper(out: *mut TrowelMortar) -> TrowelStatus {
    let m = Identified::<f64>::PAPER;
    // SAFETY: forwarded contract.
    unsafe { write(out, TrowelMortar { a: m.a(), b: m.b() }) }
}

/// Writes the paper's profile limits (Sec. 3.4.2: v0 1 mm/s, v_min 0.2 mm/s, v_max 8 mm/s,
/// A_m 100 mm/s²) to `out`.
///
/// # Safety
/// `out` is NULL or valid for writes and aligned.
#[no_mangle]
#[cfg_attr(feature = "no-panic", no_panic)]
pub unsafe extern "C" fn trowel_limits_paper(out: *mut TrowelLimits) -> TrowelStatus {
    let l = PressLimits::<f64>::paper();
    // SAFETY: forwarded contract.
    unsafe {
        write(
            out,
            TrowelLimits {
                v0: l.v0,
                v_min: l.v_min,
                v_max: l.v_max,
                a_m: l.a_m,
            },
        )
    }
}

/// The travel from first contact with `thickness` m of mortar down to a joint `gap` m:
/// distance = thickness − gap. Fails unless thickness > 0 and 0 <= gap < thickness.
///
/// # Safety
/// `out` and `err` are NULL or valid for writes and aligned.
#[no_mangle]
#[cfg_attr(feature = "no-panic", no_panic)]
pub unsafe extern "C" fn trowel_travel_from_contact(
    thickness: f64,
    gap: f64,
    out: *mut TrowelTravel,
    err: *mut TrowelError,
) -> TrowelStatus {
    let r = Travel::from_contact(thickness, gap)
        .map_err(from_profile)
        .and_then(|t| {
            let t = TrowelTravel {
                p_start: t.p_start,
                distance: t.distance,
                f_start: t.f_start,
            };
            // SAFETY: forwarded contract.
            match unsafe { write(out, t) } {
                TrowelStatus::Ok => Ok(()),
                s => Err(bare(s)),
            }
        });
    // SAFETY: forwarded contract.
    unsafe { finish(err, r) }
}

/// Validates `cfg` once (positive speeds, accelerations, forces and period; v_creep <= v_min <
/// v_max; v0 <= v_max; A_r <= A_m; f_activation < F_d < f_abort; v_creep <= A_m δt) into the
/// opaque `out`. On failure `err` (if not NULL) names the field and its value.
///
/// # Safety
/// `cfg` is NULL or valid for reads; `out` and `err` are NULL or valid for writes; all aligned.
#[no_mangle]
#[cfg_attr(feature = "no-panic", no_panic)]
pub unsafe extern "C" fn trowel_params_new(
    cfg: *const TrowelPressConfig,
    out: *mut TrowelParams,
    err: *mut TrowelError,
) -> TrowelStatus {
    // SAFETY: forwarded contract for every pointer.
    let r = unsafe { read(cfg) }.map_err(bare).and_then(|c| {
        let p = PressParams::new(config_from_c(&c)).map_err(from_param)?;
        match unsafe { store(out, p) } {
            TrowelStatus::Ok => Ok(()),
            s => Err(bare(s)),
        }
    });
    // SAFETY: forwarded contract.
    unsafe { finish(err, r) }
}

/// Stores `c` in the opaque `out`, or reports why it cannot.
///
/// # Safety
/// `out` and `err` are NULL or valid for writes and aligned.
unsafe fn store_controller(
    r: Result<Controller, TrowelError>,
    out: *mut TrowelController,
    err: *mut TrowelError,
) -> TrowelStatus {
    let r = r.and_then(|c| match unsafe { store(out, c) } {
        TrowelStatus::Ok => Ok(()),
        s => Err(bare(s)),
    });
    // SAFETY: forwarded contract.
    unsafe { finish(err, r) }
}

/// How the adaptive strategy learns and what it is told about its load cell (SI units);
/// defaults from [`trowel_adaptive_config_for_period`].
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct TrowelAdaptiveConfig {
    /// Memory of the estimator, s (10 s).
    pub memory: f64,
    /// Relative standard deviation of the prior a and b (0.3).
    pub prior_spread: f64,
    /// a and b stay within [prior / bound, prior · bound] (3).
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
}

fn adaptive_from_c(c: &TrowelAdaptiveConfig) -> AdaptiveConfig<f64> {
    AdaptiveConfig {
        memory: c.memory,
        prior_spread: c.prior_spread,
        bound: c.bound,
        relaxation_time: c.relaxation_time,
        relaxation_equilibrium: c.relaxation_equilibrium,
        k_f: c.k_f,
        noise: c.noise,
        outlier_gate: c.outlier_gate,
        min_excitation: c.min_excitation,
        sensor_delay: c.sensor_delay,
        sensor_filter_hz: c.sensor_filter_hz,
        sensor_rate_hz: c.sensor_rate_hz,
        settle: c.settle,
        debounce: c.debounce,
    }
}

fn adaptive_to_c(c: &AdaptiveConfig<f64>) -> TrowelAdaptiveConfig {
    TrowelAdaptiveConfig {
        memory: c.memory,
        prior_spread: c.prior_spread,
        bound: c.bound,
        relaxation_time: c.relaxation_time,
        relaxation_equilibrium: c.relaxation_equilibrium,
        k_f: c.k_f,
        noise: c.noise,
        outlier_gate: c.outlier_gate,
        min_excitation: c.min_excitation,
        sensor_delay: c.sensor_delay,
        sensor_filter_hz: c.sensor_filter_hz,
        sensor_rate_hz: c.sensor_rate_hz,
        settle: c.settle,
        debounce: c.debounce,
    }
}

/// Writes the adaptive strategy's defaults for a load cell read every control period `dt` (s)
/// with no filter or delay to `out`.
///
/// # Safety
/// `out` is NULL or valid for writes and aligned.
#[no_mangle]
#[cfg_attr(feature = "no-panic", no_panic)]
pub unsafe extern "C" fn trowel_adaptive_config_for_period(
    dt: f64,
    out: *mut TrowelAdaptiveConfig,
) -> TrowelStatus {
    let v = adaptive_to_c(&AdaptiveConfig::for_period(dt));
    // SAFETY: forwarded contract.
    unsafe { write(out, v) }
}

/// The adaptive controller: the regulator of Table 1 on an online estimate of the mortar under
/// this brick, started from `mortar` (the identified prior) and told of its load cell by
/// `cfg`. Its state ([`trowel_controller_initial_state`]) carries the estimator.
///
/// # Safety
/// `params`, `mortar` and `cfg` are NULL or valid for reads; `out` and `err` NULL or valid for
/// writes; all aligned.
#[no_mangle]
#[cfg_attr(feature = "no-panic", no_panic)]
pub unsafe extern "C" fn trowel_controller_adaptive(
    params: *const TrowelParams,
    mortar: *const TrowelMortar,
    cfg: *const TrowelAdaptiveConfig,
    out: *mut TrowelController,
    err: *mut TrowelError,
) -> TrowelStatus {
    // SAFETY: forwarded contract for every pointer.
    let r = unsafe { load(params) }.map_err(bare).and_then(|p| {
        let m = mortar_from_c(&unsafe { read(mortar) }.map_err(bare)?)?;
        let c = adaptive_from_c(&unsafe { read(cfg) }.map_err(bare)?);
        Adaptive::new(*p, m, c)
            .map(Controller::Adaptive)
            .map_err(from_param)
    });
    // SAFETY: forwarded contract.
    unsafe { store_controller(r, out, err) }
}

/// The force-position feedback controller (Sec. 2.3, Table 1, Eq. 13-22): approach at v0;
/// above the activation force, every tick estimates F_hat (Eq. 18) over Case 1 (cruise, brake
/// at A_r) or Case 2 (brake at A_0, Eq. 21) and regulates with the tanh law.
///
/// # Safety
/// `params` and `mortar` are NULL or valid for reads; `out` and `err` NULL or valid for writes;
/// all aligned.
#[no_mangle]
#[cfg_attr(feature = "no-panic", no_panic)]
pub unsafe extern "C" fn trowel_controller_feedback(
    params: *const TrowelParams,
    mortar: *const TrowelMortar,
    out: *mut TrowelController,
    err: *mut TrowelError,
) -> TrowelStatus {
    // SAFETY: forwarded contract for every pointer.
    let r = unsafe { load(params) }.map_err(bare).and_then(|p| {
        let m = mortar_from_c(&unsafe { read(mortar) }.map_err(bare)?)?;
        Ok(Controller::Feedback(Feedback::new(*p, m)))
    });
    // SAFETY: forwarded contract.
    unsafe { store_controller(r, out, err) }
}

/// Feedforward playback (Sec. 2.2, Eq. 11-12): approaches at v0 to the nominal contact point
/// x_0 = x_d − (thickness − gap), then plays the trapezoid solved for F_d over `mortar`.
/// Fails with the reachable range (`TROWEL_STATUS_UNREACHABLE`) when F_d is outside it.
///
/// # Safety
/// `params` and `mortar` are NULL or valid for reads; `out` and `err` NULL or valid for writes;
/// all aligned.
#[no_mangle]
#[cfg_attr(feature = "no-panic", no_panic)]
pub unsafe extern "C" fn trowel_controller_feedforward(
    params: *const TrowelParams,
    mortar: *const TrowelMortar,
    thickness: f64,
    gap: f64,
    out: *mut TrowelController,
    err: *mut TrowelError,
) -> TrowelStatus {
    // SAFETY: forwarded contract for every pointer.
    let r = unsafe { load(params) }.map_err(bare).and_then(|p| {
        let m = mortar_from_c(&unsafe { read(mortar) }.map_err(bare)?)?;
        FeedforwardPlayback::new(*p, &m, thickness, gap)
            .map(Controller::Feedforward)
            .map_err(from_param)
    });
    // SAFETY: forwarded contract.
    unsafe { store_controller(r, out, err) }
}

/// Constant-velocity pressing at `v_press` m/s in (0, v_max] (the paper's 1 mm/s baseline),
/// braking at the last moment at A_0 = −v²/(2Δx), Eq. (21), to stop at x_d.
///
/// # Safety
/// `params` is NULL or valid for reads; `out` and `err` NULL or valid for writes; all aligned.
#[no_mangle]
#[cfg_attr(feature = "no-panic", no_panic)]
pub unsafe extern "C" fn trowel_controller_constant(
    params: *const TrowelParams,
    v_press: f64,
    out: *mut TrowelController,
    err: *mut TrowelError,
) -> TrowelStatus {
    // SAFETY: forwarded contract for every pointer.
    let r = unsafe { load(params) }.map_err(bare).and_then(|p| {
        ConstantVelocity::new(*p, v_press)
            .map(Controller::Constant)
            .map_err(from_param)
    });
    // SAFETY: forwarded contract.
    unsafe { store_controller(r, out, err) }
}

/// Writes the state before the first tick (at rest, nothing commanded, not in contact) to
/// `out`: the state of the strategy `ctrl` was built as.
///
/// # Safety
/// `ctrl` is NULL or valid for reads; `out` NULL or valid for writes; both aligned.
#[no_mangle]
#[cfg_attr(feature = "no-panic", no_panic)]
pub unsafe extern "C" fn trowel_controller_initial_state(
    ctrl: *const TrowelController,
    out: *mut TrowelState,
) -> TrowelStatus {
    // SAFETY: forwarded contract for both pointers.
    match unsafe { load(ctrl) } {
        Ok(c) => unsafe { store(out, c.initial_state()) },
        Err(s) => s,
    }
}

/// One control tick, O(1), no allocation, no panic: reads `m` (Eq. 14), advances `state` and
/// writes the reshaped reference x̃, v_r, A_n (Eq. 15, 16, 22) with F_hat (Eq. 18) and x_b
/// (Eq. 20) to `out`. NaN or infinite readings, a bad δt or an over-force are not errors: the
/// press brakes to a safe stop and `out->fault` says why.
///
/// # Safety
/// `ctrl` and `m` are NULL or valid for reads, `state` NULL or valid for reads and writes,
/// `out` NULL or valid for writes; all aligned, `state` not aliased during the call.
#[no_mangle]
#[cfg_attr(feature = "no-panic", no_panic)]
pub unsafe extern "C" fn trowel_controller_step(
    ctrl: *const TrowelController,
    state: *mut TrowelState,
    m: *const TrowelMeasurement,
    out: *mut TrowelOutput,
) -> TrowelStatus {
    if out.is_null() {
        return TrowelStatus::NullArgument;
    }
    // SAFETY: forwarded contract for every pointer.
    let (c, s, m) = match unsafe { (load(ctrl), load_mut(state), read(m)) } {
        (Ok(c), Ok(s), Ok(m)) => (c, s, m),
        (Err(e), _, _) | (_, Err(e), _) | (_, _, Err(e)) => return e,
    };
    let o = c.step(
        s,
        &Measurement {
            x: m.x,
            f_c: m.f_c,
            dt: m.dt,
        },
    );
    match o {
        // SAFETY: non-null (checked), valid and aligned (caller).
        Some(o) => unsafe { write(out, output_to_c(&o)) },
        None => TrowelStatus::Uninitialized,
    }
}

/// The reachable range of peak force F_R = [F_low, F_high] (Eq. 6, 7, 10) for `travel` under
/// `limits` with the identified `mortar`: h_f is non-decreasing in v_s, so the ends are the
/// slowest and fastest admissible cruise speeds.
///
/// # Safety
/// `mortar`, `limits`, `travel` NULL or valid for reads; `out`, `err` NULL or valid for writes;
/// all aligned.
#[no_mangle]
#[cfg_attr(feature = "no-panic", no_panic)]
pub unsafe extern "C" fn trowel_reachability(
    mortar: *const TrowelMortar,
    limits: *const TrowelLimits,
    travel: *const TrowelTravel,
    out: *mut TrowelReach,
    err: *mut TrowelError,
) -> TrowelStatus {
    // SAFETY: forwarded contract for every pointer.
    let r = (|| {
        let m = mortar_from_c(&unsafe { read(mortar) }.map_err(bare)?)?;
        let l = limits_from_c(&unsafe { read(limits) }.map_err(bare)?)?;
        let t = travel_from_c(&unsafe { read(travel) }.map_err(bare)?)?;
        let reach = trowel_profile::reachability(&m, &l, &t).map_err(from_profile)?;
        match unsafe { write(out, reach_to_c(&reach)) } {
            TrowelStatus::Ok => Ok(()),
            s => Err(bare(s)),
        }
    })();
    // SAFETY: forwarded contract.
    unsafe { finish(err, r) }
}

fn reach_to_c(r: &trowel_profile::Reach<f64>) -> TrowelReach {
    TrowelReach {
        low: r.low,
        high: r.high,
        v_s_low: r.v_s_low,
        v_s_high: r.v_s_high,
    }
}

/// The feedforward solve, Eq. (11)-(12): the multi-stage trapezoid over `travel` whose F_hat
/// (Eq. 31) equals `f_d`, by a bracketed Anderson-Björck root-find capped at 64 iterations
/// (relative tolerance 1e-11). Fails with the range when `f_d` is not reachable (Eq. 7).
///
/// # Safety
/// `mortar`, `limits`, `travel` NULL or valid for reads; `out`, `err` NULL or valid for writes;
/// all aligned.
#[no_mangle]
#[cfg_attr(feature = "no-panic", no_panic)]
pub unsafe extern "C" fn trowel_feedforward(
    mortar: *const TrowelMortar,
    limits: *const TrowelLimits,
    travel: *const TrowelTravel,
    f_d: f64,
    out: *mut TrowelFeedforward,
    err: *mut TrowelError,
) -> TrowelStatus {
    // SAFETY: forwarded contract for every pointer.
    let r = (|| {
        let m = mortar_from_c(&unsafe { read(mortar) }.map_err(bare)?)?;
        let l = limits_from_c(&unsafe { read(limits) }.map_err(bare)?)?;
        let t = travel_from_c(&unsafe { read(travel) }.map_err(bare)?)?;
        let ff = trowel_profile::feedforward(&m, &l, &t, f_d).map_err(from_profile)?;
        let c = TrowelFeedforward {
            v_s: ff.profile.v_s(),
            cruise_time: ff.profile.cruise_time(),
            duration: ff.profile.duration(),
            f_hat: ff.f_hat,
            iterations: ff.iterations,
            reach: reach_to_c(&ff.reach),
        };
        match unsafe { write(out, c) } {
            TrowelStatus::Ok => Ok(()),
            s => Err(bare(s)),
        }
    })();
    // SAFETY: forwarded contract.
    unsafe { finish(err, r) }
}

/// A static, NUL-terminated name for `status` (e.g. `"unreachable"`), for logs.
#[no_mangle]
#[cfg_attr(feature = "no-panic", no_panic)]
pub extern "C" fn trowel_status_name(status: TrowelStatus) -> *const c_char {
    let s: &'static core::ffi::CStr = match status {
        TrowelStatus::Ok => c"ok",
        TrowelStatus::NullArgument => c"null argument",
        TrowelStatus::Uninitialized => c"uninitialized storage",
        TrowelStatus::NonFinite => c"not finite",
        TrowelStatus::NonPositive => c"not positive",
        TrowelStatus::Negative => c"negative",
        TrowelStatus::MustBeBelow => c"must be below",
        TrowelStatus::VminNotBelowVmax => c"v_min not below v_max",
        TrowelStatus::V0AboveVmax => c"v0 above v_max",
        TrowelStatus::CannotStop => c"cannot stop within the travel",
        TrowelStatus::Unreachable => c"unreachable",
        TrowelStatus::NotConverged => c"not converged",
        TrowelStatus::OutOfRange => c"out of range",
    };
    s.as_ptr()
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::ptr::{null, null_mut};

    fn field_name(e: &TrowelError) -> String {
        e.field
            .iter()
            .take_while(|&&c| c != 0)
            .map(|&c| c as u8 as char)
            .collect()
    }

    #[test]
    fn a_bad_config_names_its_field_and_value() {
        let mut cfg = unsafe { core::mem::zeroed::<TrowelPressConfig>() };
        unsafe { trowel_press_config_paper(&mut cfg) };
        cfg.a_r = 0.2; // above A_m = 0.1
        let mut params = TrowelParams {
            opaque: [0; TROWEL_PARAMS_WORDS],
        };
        let mut err = bare(TrowelStatus::Ok);
        let s = unsafe { trowel_params_new(&cfg, &mut params, &mut err) };
        assert_eq!(s, TrowelStatus::MustBeBelow);
        assert_eq!(err.status, s);
        assert_eq!(field_name(&err), "a_r < a_m");
        assert_eq!((err.value, err.limit), (0.2, 0.1));
    }

    #[test]
    fn null_and_unfilled_storage_are_refused_not_read() {
        let params = TrowelParams {
            opaque: [0; TROWEL_PARAMS_WORDS],
        };
        let mortar = TrowelMortar {
            a: 3.05e5,
            b: 3.25e3,
        };
        let mut ctrl = TrowelController {
            opaque: [0; TROWEL_CONTROLLER_WORDS],
        };
        let s = unsafe { trowel_controller_feedback(&params, &mortar, &mut ctrl, null_mut()) };
        assert_eq!(s, TrowelStatus::Uninitialized);
        let s = unsafe { trowel_controller_feedback(null(), &mortar, &mut ctrl, null_mut()) };
        assert_eq!(s, TrowelStatus::NullArgument);
        let mut state = TrowelState {
            opaque: [0; TROWEL_STATE_WORDS],
        };
        let m = TrowelMeasurement {
            x: 0.0,
            f_c: 0.0,
            dt: 1e-3,
        };
        let mut out = unsafe { core::mem::zeroed::<TrowelOutput>() };
        let s = unsafe { trowel_controller_step(&ctrl, &mut state, &m, &mut out) };
        assert_eq!(s, TrowelStatus::Uninitialized);
    }

    #[test]
    fn the_fault_and_stage_numbers_are_the_cores() {
        // C sees `TrowelFault` and `TrowelStage`; the firmware's report and the Rust reference
        // of the C test print `Fault::code` and `Stage::code`: the same numbers.
        let faults = [
            Fault::NonFinite(Signal::Position),
            Fault::NonFinite(Signal::Force),
            Fault::BadDt(0.0),
            Fault::OverForce {
                force: 0.0,
                limit: 0.0,
            },
            Fault::TrackingError {
                measured: 0.0,
                expected: 0.0,
            },
            Fault::NoContact { depth: 0.0 },
            Fault::SensorSaturated {
                force: 0.0,
                limit: 0.0,
            },
            Fault::BadZero {
                force: 0.0,
                zero: 0.0,
            },
            Fault::ForceLost {
                force: 0.0,
                peak: 0.0,
            },
        ];
        for f in faults {
            let o = Output {
                command: Default::default(),
                stage: Stage::SafeStop,
                f_hat: None,
                x_b: None,
                delta_x: 0.0,
                fault: Some(f),
                unreachable: None,
            };
            assert_eq!(output_to_c(&o).fault as u8, f.code(), "{f:?}");
        }
        for stage in [
            Stage::Approach,
            Stage::Playback,
            Stage::Regulating(Case::Case1),
            Stage::Regulating(Case::Case2),
            Stage::Done,
            Stage::SafeStop,
        ] {
            assert_eq!(stage_to_c(stage) as u8, stage.code(), "{stage:?}");
        }
    }

    #[test]
    fn a_state_of_another_strategy_is_refused() {
        let mut cfg = unsafe { core::mem::zeroed::<TrowelPressConfig>() };
        let mut params = TrowelParams {
            opaque: [0; TROWEL_PARAMS_WORDS],
        };
        let mut mortar = unsafe { core::mem::zeroed::<TrowelMortar>() };
        let mut adaptive = unsafe { core::mem::zeroed::<TrowelAdaptiveConfig>() };
        let mut fb = TrowelController {
            opaque: [0; TROWEL_CONTROLLER_WORDS],
        };
        let mut ad = TrowelController {
            opaque: [0; TROWEL_CONTROLLER_WORDS],
        };
        let mut state = TrowelState {
            opaque: [0; TROWEL_STATE_WORDS],
        };
        unsafe {
            trowel_press_config_paper(&mut cfg);
            trowel_mortar_paper(&mut mortar);
            trowel_adaptive_config_for_period(cfg.dt, &mut adaptive);
            assert_eq!(
                trowel_params_new(&cfg, &mut params, null_mut()),
                TrowelStatus::Ok
            );
            assert_eq!(
                trowel_controller_feedback(&params, &mortar, &mut fb, null_mut()),
                TrowelStatus::Ok
            );
            assert_eq!(
                trowel_controller_adaptive(&params, &mortar, &adaptive, &mut ad, null_mut()),
                TrowelStatus::Ok
            );
            assert_eq!(
                trowel_controller_initial_state(&fb, &mut state),
                TrowelStatus::Ok
            );
        }
        let m = TrowelMeasurement {
            x: -2e-3,
            f_c: 0.0,
            dt: 1e-3,
        };
        let mut out = unsafe { core::mem::zeroed::<TrowelOutput>() };
        let s = unsafe { trowel_controller_step(&ad, &mut state, &m, &mut out) };
        assert_eq!(s, TrowelStatus::Uninitialized);
        let s = unsafe { trowel_controller_step(&fb, &mut state, &m, &mut out) };
        assert_eq!(s, TrowelStatus::Ok);
    }

    #[test]
    fn unreachable_force_reports_the_range_of_eq_7() {
        let (mut m, mut l, mut t) = unsafe {
            (
                core::mem::zeroed::<TrowelMortar>(),
                core::mem::zeroed::<TrowelLimits>(),
                core::mem::zeroed::<TrowelTravel>(),
            )
        };
        let mut err = bare(TrowelStatus::Ok);
        unsafe {
            trowel_mortar_paper(&mut m);
            trowel_limits_paper(&mut l);
            assert_eq!(
                trowel_travel_from_contact(2.3e-3, 0.5e-3, &mut t, &mut err),
                TrowelStatus::Ok
            );
        }
        let mut ff = unsafe { core::mem::zeroed::<TrowelFeedforward>() };
        let s = unsafe { trowel_feedforward(&m, &l, &t, 10.0, &mut ff, &mut err) };
        assert_eq!(s, TrowelStatus::Unreachable);
        // Sec. 3.4.2: the paper's settings reach [5.96, 9.73] N.
        assert_eq!(format!("{:.2} {:.2}", err.low, err.high), "5.96 9.73");
    }
}
