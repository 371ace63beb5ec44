//! The profile crate's error type.

use core::fmt;

/// Why a profile, a reachability range or a feedforward solve could not be produced.
/// All numbers are in SI units (m, m/s, m/s², N).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ProfileError {
    /// An input was NaN or infinite.
    NonFinite(&'static str),
    /// An input that must be positive was not.
    NonPositive {
        /// The input's name.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// An input that must be non-negative was negative.
    Negative {
        /// The input's name.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// v_min must be below v_max.
    VminNotBelowVmax {
        /// Minimum cruise speed, m/s.
        v_min: f64,
        /// Maximum cruise speed, m/s.
        v_max: f64,
    },
    /// The contact velocity exceeds the maximum pressing velocity.
    V0AboveVmax {
        /// Contact velocity, m/s.
        v0: f64,
        /// Maximum velocity, m/s.
        v_max: f64,
    },
    /// Braking from v0 at A_m needs more travel than there is to the target.
    CannotStop {
        /// Braking distance v0²/(2 A_m), m.
        braking_distance: f64,
        /// Travel left to the target, m.
        distance: f64,
    },
    /// The desired peak force lies outside the reachable range (Eq. 7).
    Unreachable {
        /// Desired peak force F_d, N.
        desired: f64,
        /// Lowest reachable peak force, N.
        low: f64,
        /// Highest reachable peak force, N.
        high: f64,
    },
    /// The root-find hit its iteration cap before the tolerance.
    NotConverged {
        /// Iterations made.
        iterations: u32,
        /// |F_hat − F_d| at the last iterate, N.
        residual: f64,
    },
}

impl fmt::Display for ProfileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::NonFinite(field) => write!(f, "`{field}` is not finite"),
            Self::NonPositive { field, value } => write!(f, "`{field}` must be > 0, got {value}"),
            Self::Negative { field, value } => write!(f, "`{field}` must be >= 0, got {value}"),
            Self::VminNotBelowVmax { v_min, v_max } => write!(
                f,
                "v_min ({:.4} mm/s) must be below v_max ({:.4} mm/s)",
                v_min * 1e3,
                v_max * 1e3
            ),
            Self::V0AboveVmax { v0, v_max } => write!(
                f,
                "contact velocity v0 ({:.4} mm/s) exceeds v_max ({:.4} mm/s)",
                v0 * 1e3,
                v_max * 1e3
            ),
            Self::CannotStop { braking_distance, distance } => write!(
                f,
                "braking from v0 needs {:.4} mm but only {:.4} mm remain to the target: lower v0 or raise the acceleration",
                braking_distance * 1e3,
                distance * 1e3
            ),
            Self::Unreachable { desired, low, high } => write!(
                f,
                "desired peak force {desired:.4} N is outside the reachable range [{low:.4}, {high:.4}] N"
            ),
            Self::NotConverged { iterations, residual } => write!(
                f,
                "feedforward solve did not converge in {iterations} iterations (residual {residual:.3e} N)"
            ),
        }
    }
}

impl core::error::Error for ProfileError {}

pub(crate) fn check_finite<T: crate::Real>(field: &'static str, x: T) -> Result<T, ProfileError> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(ProfileError::NonFinite(field))
    }
}

pub(crate) fn check_positive<T: crate::Real>(field: &'static str, x: T) -> Result<T, ProfileError> {
    check_finite(field, x)?;
    if x > T::zero() {
        Ok(x)
    } else {
        Err(ProfileError::NonPositive {
            field,
            value: x.to_f64_lossless(),
        })
    }
}

pub(crate) fn check_non_negative<T: crate::Real>(
    field: &'static str,
    x: T,
) -> Result<T, ProfileError> {
    check_finite(field, x)?;
    if x >= T::zero() {
        Ok(x)
    } else {
        Err(ProfileError::Negative {
            field,
            value: x.to_f64_lossless(),
        })
    }
}
