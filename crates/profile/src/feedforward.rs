//! The feedforward solve (Eq. 11-12): the trapezoid whose F_hat equals the desired force.

use crate::error::{check_finite, ProfileError};
use crate::reach::{reachability, Travel};
use crate::{f_hat, PressLimits, Reach, Real, TrapezoidProfile};
use trowel_mortar::MortarModel;

/// Iteration cap of the bracketed root-find.
pub const FEEDFORWARD_MAX_ITERATIONS: u32 = 64;

/// A solved feedforward profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Feedforward<T> {
    /// The profile from the start of the travel to the target.
    pub profile: TrapezoidProfile<T>,
    /// F_hat of the profile (f_start included), N: equals F_d to the solve's tolerance.
    pub f_hat: T,
    /// The reachable range the solve bracketed in.
    pub reach: Reach<T>,
    /// Root-find iterations used.
    pub iterations: u32,
}

/// Relative tolerance on F_hat − F_d: 1e-11 in f64, 32 ulps where the float is coarser.
#[inline]
fn tolerance<T: Real>() -> T {
    T::lit(1e-11).at_least(T::epsilon() * T::lit(32.0))
}

/// Solves Eq. (12) for v_s: the multi-stage trapezoid over `travel` whose peak-force estimate is
/// `f_d`. h_f(v_s) is non-decreasing, so a modified regula falsi root-find inside
/// [v_s_low, v_s_high] (Anderson-Björck variant) converges superlinearly and never leaves the bracket; it stops at a
/// relative residual of 1e-11 (f64) or after [`FEEDFORWARD_MAX_ITERATIONS`].
pub fn feedforward<T: Real, M: MortarModel<T>>(
    model: &M,
    limits: &PressLimits<T>,
    travel: &Travel<T>,
    f_d: T,
) -> Result<Feedforward<T>, ProfileError> {
    let f_d = check_finite("f_d", f_d)?;
    let reach = reachability(model, limits, travel)?;
    let tol = tolerance::<T>() * f_d.abs().at_least(T::one());
    if !(f_d >= reach.low - tol && f_d <= reach.high + tol) {
        return Err(ProfileError::Unreachable {
            desired: f_d.to_f64_lossless(),
            low: reach.low.to_f64_lossless(),
            high: reach.high.to_f64_lossless(),
        });
    }
    let profile_at = |v_s: T| {
        TrapezoidProfile::build(limits.v0, v_s, limits.a_m, travel.p_start, travel.distance)
    };
    let residual = |profile: &TrapezoidProfile<T>| travel.f_start + f_hat(model, profile) - f_d;

    let (mut a, mut b) = (reach.v_s_low, reach.v_s_high);
    let (mut fa, mut fb) = (reach.low - f_d, reach.high - f_d);
    let done = |v_s: T, iterations| -> Result<Feedforward<T>, ProfileError> {
        let profile = profile_at(v_s)?;
        let f_hat = travel.f_start + f_hat(model, &profile);
        Ok(Feedforward {
            profile,
            f_hat,
            reach,
            iterations,
        })
    };
    if fa.abs() <= tol {
        return done(a, 0);
    }
    if fb.abs() <= tol {
        return done(b, 0);
    }
    let mut side = 0i8;
    let mut last = T::nan();
    for i in 1..=FEEDFORWARD_MAX_ITERATIONS {
        let mut c = (a * fb - b * fa) / (fb - fa);
        if !(c > a && c < b) {
            c = (a + b) / T::lit(2.0);
        }
        let profile = profile_at(c)?;
        let fc = residual(&profile);
        last = fc;
        if fc.abs() <= tol || (b - a) <= T::epsilon() * T::lit(4.0) * b {
            return Ok(Feedforward {
                profile,
                f_hat: fc + f_d,
                reach,
                iterations: i,
            });
        }
        // Anderson-Björck: the end that stays is scaled by 1 − f_c/f_new (or ½), which keeps
        // the superlinear rate of the secant where Illinois' fixed ½ would slow it.
        if (fc > T::zero()) == (fb > T::zero()) {
            if side == -1 {
                let m = T::one() - fc / fb;
                fa = fa * if m > T::zero() { m } else { T::lit(0.5) };
            }
            b = c;
            fb = fc;
            side = -1;
        } else {
            if side == 1 {
                let m = T::one() - fc / fa;
                fb = fb * if m > T::zero() { m } else { T::lit(0.5) };
            }
            a = c;
            fa = fc;
            side = 1;
        }
    }
    Err(ProfileError::NotConverged {
        iterations: FEEDFORWARD_MAX_ITERATIONS,
        residual: last.abs().to_f64_lossless(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use trowel_mortar::{HuntCrossley, Identified};

    /// An independent check of F_hat: 2·10⁶ midpoint steps of (a v + b) v along the sampled
    /// profile, sharing nothing with the closed form.
    fn midpoint_f_hat<M: MortarModel<f64>>(model: &M, profile: &TrapezoidProfile<f64>) -> f64 {
        let n = 2_000_000;
        let h = profile.duration() / n as f64;
        (0..n)
            .map(|i| {
                let s = profile.sample((i as f64 + 0.5) * h);
                model.dfdp(s.p, s.v) * s.v * h
            })
            .sum()
    }

    #[test]
    fn solved_profiles_reproduce_f_d_under_an_independent_quadrature() {
        let m = Identified::<f64>::paper();
        for f_d in [6.0, 7.0, 8.0, 9.0] {
            let ff = feedforward(&m, &PressLimits::paper(), &Travel::paper(), f_d).unwrap();
            assert!(
                (ff.f_hat - f_d).abs() <= 1e-9 * f_d,
                "closed form {}",
                ff.f_hat
            );
            let quad = midpoint_f_hat(&m, &ff.profile);
            assert!(
                (quad - f_d).abs() <= 1e-9 * f_d,
                "F_d {f_d}: quadrature gives {quad}"
            );
            let end = ff.profile.sample(ff.profile.duration());
            assert!((end.p - 1.8e-3).abs() <= 1e-12 && end.v == 0.0);
            let sum: f64 = ff.profile.phases().iter().map(|p| p.distance()).sum();
            assert!((sum - 1.8e-3).abs() <= 1e-12);
            assert!(ff.iterations <= 20, "{} iterations", ff.iterations);
        }
    }

    #[test]
    fn gauss_legendre_path_agrees_with_fine_quadrature_for_a_nonlinear_model() {
        let hc = HuntCrossley::matched(&Identified::<f64>::paper(), 2.0, 1.8e-3).unwrap();
        let ff = feedforward(&hc, &PressLimits::paper(), &Travel::paper(), 6.0).unwrap();
        let quad = midpoint_f_hat(&hc, &ff.profile);
        assert!((quad - 6.0).abs() <= 1e-8 * 6.0, "quadrature {quad}");
    }

    #[test]
    fn outside_the_range_is_unreachable_with_the_range() {
        let e = feedforward(
            &Identified::<f64>::paper(),
            &PressLimits::paper(),
            &Travel::paper(),
            10.0,
        )
        .unwrap_err();
        match e {
            ProfileError::Unreachable { desired, low, high } => {
                assert_eq!(desired, 10.0);
                assert!((low - 5.96).abs() < 5e-3 && (high - 9.73).abs() < 5e-3);
            }
            other => panic!("expected Unreachable, got {other:?}"),
        }
        assert!(matches!(
            feedforward(
                &Identified::<f64>::paper(),
                &PressLimits::paper(),
                &Travel::paper(),
                f64::NAN
            ),
            Err(ProfileError::NonFinite("f_d"))
        ));
    }

    #[test]
    fn the_solve_works_in_f32() {
        let m = Identified::<f32>::paper();
        for f_d in [6.0f32, 7.0, 8.0, 9.0] {
            let ff = feedforward(&m, &PressLimits::paper(), &Travel::paper(), f_d).unwrap();
            assert!((ff.f_hat - f_d).abs() <= 1e-5 * f_d);
            assert!((ff.profile.sample(10.0).p - 1.8e-3).abs() < 1e-9);
        }
    }
}
