//! The velocity and acceleration limits of a press (Sec. 3.4.2), validated once.

use crate::error::{check_positive, ProfileError};
use crate::Real;

/// Contact velocity and limits of the multi-stage trapezoid, in SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PressLimits<T> {
    /// Velocity at first contact v0, m/s (paper: 1 mm/s).
    pub v0: T,
    /// Lowest cruise speed v_min, m/s (paper: 0.2 mm/s).
    pub v_min: T,
    /// Highest cruise speed v_max, m/s (paper: 8 mm/s).
    pub v_max: T,
    /// Maximum acceleration and deceleration A_m, m/s² (paper: 100 mm/s²).
    pub a_m: T,
}

impl<T: Real> PressLimits<T> {
    /// Validates 0 < v_min < v_max, 0 < v0 <= v_max and A_m > 0.
    pub fn new(v0: T, v_min: T, v_max: T, a_m: T) -> Result<Self, ProfileError> {
        let v0 = check_positive("v0", v0)?;
        let v_min = check_positive("v_min", v_min)?;
        let v_max = check_positive("v_max", v_max)?;
        let a_m = check_positive("a_m", a_m)?;
        if v_min >= v_max {
            return Err(ProfileError::VminNotBelowVmax {
                v_min: v_min.to_f64_lossless(),
                v_max: v_max.to_f64_lossless(),
            });
        }
        if v0 > v_max {
            return Err(ProfileError::V0AboveVmax {
                v0: v0.to_f64_lossless(),
                v_max: v_max.to_f64_lossless(),
            });
        }
        Ok(Self {
            v0,
            v_min,
            v_max,
            a_m,
        })
    }

    /// The paper's simulation settings (Sec. 3.4.2): v0 1 mm/s, v_min 0.2 mm/s, v_max 8 mm/s,
    /// A_m 100 mm/s².
    pub fn paper() -> Self {
        Self {
            v0: T::lit(1e-3),
            v_min: T::lit(0.2e-3),
            v_max: T::lit(8e-3),
            a_m: T::lit(0.1),
        }
    }

    /// The paper's experiment settings (Sec. 3.5): as [`Self::paper`] but A_m 20 mm/s².
    pub fn paper_experiment() -> Self {
        Self {
            a_m: T::lit(0.02),
            ..Self::paper()
        }
    }
}
