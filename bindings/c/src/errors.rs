//! Status codes and error details, and the core's errors converted to them: every failure
//! crosses the boundary as a `TrowelStatus` and, if the caller asks, a `TrowelError`.

use core::ffi::c_char;
use trowel_fpc::ParamError;
use trowel_mortar::ModelError;
use trowel_profile::ProfileError;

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

/// An error with only its status set.
pub(crate) fn bare(status: TrowelStatus) -> TrowelError {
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

/// A mortar model's error, as the C ABI reports it.
pub(crate) fn from_model(e: ModelError) -> TrowelError {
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

/// A profile planner's error, as the C ABI reports it.
pub(crate) fn from_profile(e: ProfileError) -> TrowelError {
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

/// A press parameter's error (or the profile's or mortar's under it), as the C ABI reports it.
pub(crate) fn from_param(e: ParamError) -> TrowelError {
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
