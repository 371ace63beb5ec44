//! One constant-acceleration phase of a press, the building block of every profile.

use crate::Real;

/// A phase of constant acceleration starting at penetration `p0` with velocity `v0`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Phase<T> {
    /// Penetration at the start of the phase, m.
    pub p0: T,
    /// Velocity at the start of the phase, m/s.
    pub v0: T,
    /// Constant acceleration, m/s².
    pub accel: T,
    /// Duration, s (>= 0).
    pub duration: T,
}

/// Penetration, velocity and acceleration at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sample<T> {
    /// Penetration, m.
    pub p: T,
    /// Velocity, m/s.
    pub v: T,
    /// Acceleration, m/s².
    pub a: T,
}

impl<T: Real> Phase<T> {
    /// Velocity at the end of the phase.
    #[inline]
    pub fn v_end(&self) -> T {
        self.v0 + self.accel * self.duration
    }

    /// Distance covered, exact for a linear velocity ramp.
    #[inline]
    pub fn distance(&self) -> T {
        self.duration * (self.v0 + self.v_end()) * T::lit(0.5)
    }

    /// State at time `t` into the phase (0 <= t <= duration).
    #[inline]
    pub fn sample(&self, t: T) -> Sample<T> {
        Sample {
            p: self.p0 + self.v0 * t + self.accel * t * t * T::lit(0.5),
            v: self.v0 + self.accel * t,
            a: self.accel,
        }
    }
}
