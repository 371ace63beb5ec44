//! The multi-stage trapezoidal velocity profile of Eq. (8).

use crate::error::{check_finite, check_non_negative, check_positive, ProfileError};
use crate::{Phase, Real, Sample};

/// Which form the profile took.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    /// v0 -> v_s, cruise, v_s -> 0 (Eq. 8).
    Trapezoid,
    /// The travel is too short to reach v_s: v0 -> v_peak -> 0 with no cruise.
    Triangle,
}

/// v0 -> v_s at ±A_m, cruise Δt at v_s, v_s -> 0 at A_m, ending exactly `distance` after the
/// start (Eq. 8). Penetrations are measured from first contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrapezoidProfile<T> {
    phases: [Phase<T>; 3],
    p_start: T,
    distance: T,
    v_s: T,
    shape: Shape,
}

impl<T: Real> TrapezoidProfile<T> {
    /// Builds the profile from contact velocity `v0`, cruise speed `v_s` > 0, acceleration
    /// `a_m` > 0, start penetration `p_start` and travel `distance` to the target (m, m/s, m/s²).
    /// Fails with [`ProfileError::CannotStop`] when v0²/(2 A_m) exceeds the travel.
    pub fn new(v0: T, v_s: T, a_m: T, p_start: T, distance: T) -> Result<Self, ProfileError> {
        let v0 = check_non_negative("v0", v0)?;
        let v_s = check_positive("v_s", v_s)?;
        let a_m = check_positive("a_m", a_m)?;
        let p_start = check_finite("p_start", p_start)?;
        let distance = check_non_negative("distance", distance)?;
        Self::build(v0, v_s, a_m, p_start, distance)
    }

    /// [`Self::new`] without re-validating: for the root-find, whose inputs are checked once.
    #[inline]
    pub(crate) fn build(
        v0: T,
        v_s: T,
        a_m: T,
        p_start: T,
        distance: T,
    ) -> Result<Self, ProfileError> {
        // One division for the whole profile: the root-find calls this in its inner loop.
        let inv_a = T::one() / a_m;
        let half_inv_a = inv_a * T::lit(0.5);
        let braking = v0 * v0 * half_inv_a;
        // A relative slack of a few ulps so a profile planned to stop exactly is not refused.
        if braking > distance * (T::one() + T::epsilon() * T::lit(8.0)) {
            return Err(ProfileError::CannotStop {
                braking_distance: braking.to_f64_lossless(),
                distance: distance.to_f64_lossless(),
            });
        }
        let d1 = (v_s * v_s - v0 * v0).abs() * half_inv_a;
        let d3 = v_s * v_s * half_inv_a;
        let (v_top, cruise, shape) = if d1 + d3 <= distance {
            (v_s, (distance - d1 - d3) / v_s, Shape::Trapezoid)
        } else {
            // Only reachable when v_s > v0: the peak where the up- and down-ramps meet.
            let v_peak = ((a_m * distance + v0 * v0 * T::lit(0.5)).square_root()).at_least(v0);
            (v_peak, T::zero(), Shape::Triangle)
        };
        let acc1 = if v_top >= v0 { a_m } else { -a_m };
        let first = Phase {
            p0: p_start,
            v0,
            accel: acc1,
            duration: (v_top - v0).abs() * inv_a,
        };
        let second = Phase {
            p0: p_start + first.distance(),
            v0: v_top,
            accel: T::zero(),
            duration: cruise,
        };
        let third = Phase {
            p0: second.p0 + second.distance(),
            v0: v_top,
            accel: -a_m,
            duration: v_top * inv_a,
        };
        Ok(Self {
            phases: [first, second, third],
            p_start,
            distance,
            v_s: v_top,
            shape,
        })
    }

    /// The three phases: ramp to v_s, cruise, brake (a zero-length phase where absent).
    #[inline]
    pub fn phases(&self) -> &[Phase<T>; 3] {
        &self.phases
    }

    /// The cruise speed actually used (the peak speed for a [`Shape::Triangle`]), m/s.
    #[inline]
    pub fn v_s(&self) -> T {
        self.v_s
    }

    /// Cruise duration Δt, s (Eq. 8).
    #[inline]
    pub fn cruise_time(&self) -> T {
        self.phases[1].duration
    }

    /// Whether the profile is a full trapezoid or a triangle.
    #[inline]
    pub fn shape(&self) -> Shape {
        self.shape
    }

    /// Total duration t_e − t_0, s.
    #[inline]
    pub fn duration(&self) -> T {
        self.phases[0].duration + self.phases[1].duration + self.phases[2].duration
    }

    /// Penetration at the start, m.
    #[inline]
    pub fn p_start(&self) -> T {
        self.p_start
    }

    /// Penetration at the end, exactly `p_start + distance`, m.
    #[inline]
    pub fn p_end(&self) -> T {
        self.p_start + self.distance
    }

    /// Penetration, velocity and acceleration at time `t` after the start; before the start it
    /// holds the start, after the end it holds the target at rest exactly.
    #[inline]
    pub fn sample(&self, t: T) -> Sample<T> {
        if !(t > T::zero()) {
            return self.phases[0].sample(T::zero());
        }
        if t >= self.duration() {
            return Sample {
                p: self.p_end(),
                v: T::zero(),
                a: T::zero(),
            };
        }
        let mut t_left = t;
        for phase in self.phases.iter() {
            if t_left <= phase.duration {
                return phase.sample(t_left);
            }
            t_left = t_left - phase.duration;
        }
        Sample {
            p: self.p_end(),
            v: T::zero(),
            a: T::zero(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trapezoid_matches_eq_8_and_lands_on_the_target() {
        // Eq. (8), v0 <= v_s: x_d − x_0 = v_s²/A − v0²/(2A) + v_s Δt.
        let (v0, v_s, a, d): (f64, f64, f64, f64) = (1e-3, 4e-3, 0.1, 1.8e-3);
        let p = TrapezoidProfile::new(v0, v_s, a, 0.0, d).unwrap();
        assert_eq!(p.shape(), Shape::Trapezoid);
        let eq8 = v_s * v_s / a - v0 * v0 / (2.0 * a) + v_s * p.cruise_time();
        assert!((eq8 - d).abs() < 1e-15);
        let end: f64 = p.phases().iter().map(|ph| ph.distance()).sum();
        assert!((end - d).abs() < 1e-12);
        let s = p.sample(p.duration());
        assert!((s.p - d).abs() < 1e-12 && s.v.abs() < 1e-12);
    }

    #[test]
    fn decelerating_start_matches_the_second_branch_of_eq_8() {
        // Eq. (8), v0 > v_s: x_d − x_0 = v0²/(2A) + v_s Δt.
        let (v0, v_s, a, d): (f64, f64, f64, f64) = (1e-3, 0.2e-3, 0.1, 1.8e-3);
        let p = TrapezoidProfile::new(v0, v_s, a, 0.0, d).unwrap();
        assert!((v0 * v0 / (2.0 * a) + v_s * p.cruise_time() - d).abs() < 1e-15);
        assert!(p.phases()[0].accel < 0.0);
    }

    #[test]
    fn short_travel_gives_a_triangle_at_the_peak_speed() {
        let (v0, a, d): (f64, f64, f64) = (1e-3, 0.1, 0.3e-3);
        let p = TrapezoidProfile::new(v0, 8e-3, a, 0.0, d).unwrap();
        assert_eq!(p.shape(), Shape::Triangle);
        // Up from v0 and down to 0 meet at v² = A d + v0²/2.
        assert!((p.v_s() - (a * d + v0 * v0 / 2.0_f64).sqrt()).abs() < 1e-15);
        assert!((p.sample(1.0).p - d).abs() < 1e-15);
        let end: f64 = p.phases().iter().map(|ph| ph.distance()).sum();
        assert!((end - d).abs() < 1e-12);
    }

    #[test]
    fn sampling_is_continuous_at_phase_boundaries() {
        let p = TrapezoidProfile::<f64>::new(1e-3, 5e-3, 0.1, 0.2e-3, 1.6e-3).unwrap();
        let mut t = 0.0;
        for ph in p.phases() {
            t += ph.duration;
            let (a, b) = (p.sample(t - 1e-9), p.sample(t + 1e-9));
            // Across 2 ns the brick moves v·2 ns; anything more is a jump.
            assert!(
                (b.p - a.p - a.v * 2e-9).abs() < 1e-15,
                "p jumps at t = {t}: {a:?} {b:?}"
            );
            assert!((a.v - b.v).abs() < 1e-9, "v jumps at t = {t}: {a:?} {b:?}");
        }
    }

    #[test]
    fn too_short_to_stop_is_an_error_with_the_numbers() {
        let e = TrapezoidProfile::new(8e-3, 1e-3, 0.1, 0.0, 0.1e-3).unwrap_err();
        match e {
            ProfileError::CannotStop {
                braking_distance,
                distance,
            } => {
                assert!((braking_distance - 3.2e-4).abs() < 1e-18 && distance == 1e-4);
            }
            other => panic!("expected CannotStop, got {other:?}"),
        }
        assert!(matches!(
            TrapezoidProfile::<f64>::new(1e-3, 0.0, 0.1, 0.0, 1e-3),
            Err(ProfileError::NonPositive { field: "v_s", .. })
        ));
    }
}
