//! How the regulator predicts the force at the end of the profile that remains (Fig. 3): the
//! paper's F_hat increments of a mortar model (Eq. 18, 31), or the identified law with a
//! relaxation rate, which the adaptive strategy estimates.

use crate::power::PowerShape;
use crate::Real;
use trowel_mortar::MortarModel;
use trowel_profile::{f_hat_phase, Phase};

/// Below this λT the relaxation integrals use their series: the closed forms cancel there.
const SERIES_BELOW: f64 = 0.05;

/// A predictor of the force over phases of constant acceleration.
pub(crate) trait Predict<T: Real> {
    /// What a prediction carries from phase to phase: the force, or its parts.
    type Force: Copy;
    /// The force in N.
    fn total(&self, f: &Self::Force) -> T;
    /// The force at the end of `phase`, starting from `f0` at its start.
    fn advance(&self, phase: &Phase<T>, f0: Self::Force) -> Self::Force;
    /// [`Self::advance`] over a `phase` that ends at the target x_d, as the last phase of each
    /// case of Table 1 does: a predictor may use what it fixed there once per press.
    #[inline(always)]
    fn advance_to_target(&self, phase: &Phase<T>, f0: Self::Force) -> Self::Force {
        self.advance(phase, f0)
    }
    /// [`Self::advance`] over Case 1's cruise, which ends where the brake to x_d begins: a
    /// predictor may use the end it fixed before the tick's estimate.
    #[inline(always)]
    fn advance_cruise(&self, phase: &Phase<T>, f0: Self::Force) -> Self::Force {
        self.advance(phase, f0)
    }
}

/// The paper's prediction: f0 plus the rate-form increment ∫ ∂g/∂p · v dt of `model`.
pub(crate) struct Increments<'a, M>(pub &'a M);

impl<T: Real, M: MortarModel<T>> Predict<T> for Increments<'_, M> {
    type Force = T;
    #[inline]
    fn total(&self, f: &T) -> T {
        *f
    }
    #[inline]
    fn advance(&self, phase: &Phase<T>, f0: T) -> T {
        f0 + f_hat_phase(self.0, phase)
    }
}

/// The identified law as a standard linear solid (the estimator's, `estimator.rs`): an
/// equilibrium part ρ b Δp + q g(Δp) that stays, and a relaxing part driven by
/// ((1 − ρ) b + a w v) v that decays at rate 1/τ. Without a power shape g = Δp² and w = 1;
/// with one, g and w follow the loading test's power law (`power.rs`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SolidLaw<'a, T> {
    /// a, N·s/m².
    pub a: T,
    /// The equilibrium stiffness ρ b, N/m.
    pub b_e: T,
    /// The relaxing stiffness (1 − ρ) b, N/m.
    pub b_m: T,
    /// The stiffening q, N/m²: the equilibrium stiffness at Δp is b_e + q g'(Δp).
    pub q: T,
    /// 1/τ, 1/s (0: no relaxation).
    pub relax_rate: T,
    /// The stiffening's power shape, if the loading test found one.
    pub shape: Option<&'a PowerShape<T>>,
    /// The shape at the target, fixed at activation ([`ShapeAt`]), if the state has one.
    pub target: Option<&'a ShapeAt<T>>,
    /// The shape where Case 1's cruise ends, fixed before the tick's estimate, if it was.
    pub cruise_end: Option<&'a ShapeAt<T>>,
}

/// The power shape at a point where the prediction ends a phase, fixed ahead: the Δp from
/// activation there (m), the viscous weight w and the regressor g (m²). At the target x_d it is
/// fixed once per press, so the last phase of each tick's prediction ends there without a
/// weight of its own. At Case 1's cruise end it is fixed before the tick's update, off the
/// firmware, so that an out-of-order core overlaps its latency with the update's.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ShapeAt<T> {
    dp: T,
    w: T,
    g: T,
}

impl<T: Real> ShapeAt<T> {
    /// The shape at `dp` (m) past the penetration at activation.
    #[inline]
    pub(crate) fn of(shape: &PowerShape<T>, dp: T) -> Self {
        let w = shape.w(dp);
        Self {
            dp,
            w,
            g: shape.g(dp, w),
        }
    }
}

/// The force a [`SolidLaw`] prediction carries from phase to phase: its equilibrium and
/// relaxing parts (N), the Δp since activation (m), and the power shape's viscous weight w and
/// regressor g there (m²), so a phase starts from its predecessor's g instead of recomputing
/// it (without a shape, 1 and anything: unused).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SolidForce<T> {
    pub eq: T,
    pub relaxing: T,
    pub dp: T,
    pub w: T,
    pub g: T,
}

impl<'a, T> SolidLaw<'a, T> {
    /// The law [a, b_e, b_m, q] with relaxation rate `relax_rate` (1/s, 0: none) and the
    /// stiffening's `shape`.
    pub fn new([a, b_e, b_m, q]: [T; 4], relax_rate: T, shape: Option<&'a PowerShape<T>>) -> Self {
        Self {
            a,
            b_e,
            b_m,
            q,
            relax_rate,
            shape,
            target: None,
            cruise_end: None,
        }
    }

    /// The law with the shape at the target fixed (`target`; none: each tick computes it).
    pub fn with_target(self, target: Option<&'a ShapeAt<T>>) -> Self {
        Self { target, ..self }
    }

    /// The law with the shape where Case 1's cruise ends fixed (`cruise_end`).
    pub fn with_cruise_end(self, cruise_end: Option<&'a ShapeAt<T>>) -> Self {
        Self { cruise_end, ..self }
    }
}

impl<T: Real> Predict<T> for SolidLaw<'_, T> {
    type Force = SolidForce<T>;
    #[inline]
    fn total(&self, f: &SolidForce<T>) -> T {
        f.eq + f.relaxing
    }
    // Always inline: with the shaped branch beside it LLVM kept it out of line, a call and its
    // spills in each of activation's six phases (55 instructions on the Cortex-M4F).
    #[inline(always)]
    fn advance(&self, phase: &Phase<T>, f: SolidForce<T>) -> SolidForce<T> {
        self.advance_to(phase, f, None)
    }
    #[inline(always)]
    fn advance_to_target(&self, phase: &Phase<T>, f: SolidForce<T>) -> SolidForce<T> {
        self.advance_to(phase, f, self.target)
    }
    #[inline(always)]
    fn advance_cruise(&self, phase: &Phase<T>, f: SolidForce<T>) -> SolidForce<T> {
        self.advance_to(phase, f, self.cruise_end)
    }
}

/// A [`SolidLaw`] known to have no power shape: its prediction tests for none. For a loop over
/// phases that decides once (the activation's reach check).
pub(crate) struct Plain<'l, 'a, T>(pub &'l SolidLaw<'a, T>);

impl<T: Real> Predict<T> for Plain<'_, '_, T> {
    type Force = SolidForce<T>;
    #[inline]
    fn total(&self, f: &SolidForce<T>) -> T {
        f.eq + f.relaxing
    }
    #[inline(always)]
    fn advance(&self, phase: &Phase<T>, f: SolidForce<T>) -> SolidForce<T> {
        self.0.advance_plain(phase, f)
    }
}

impl<'a, T: Real> SolidLaw<'a, T> {
    /// The law without its power shape, collapsed over a travel of `d` (m) from activation: q
    /// times g(d) / d² (the equilibrium force exact at the travel's end) and a times the mean
    /// weight over it (its viscous part exact at a constant speed). For a check that cannot
    /// afford the shape per phase: activation's reach. Below 1 % of p_a, g is d² and w is 1.
    #[inline]
    pub fn collapsed(&self, d: T) -> SolidLaw<'a, T> {
        let (q_factor, a_factor) = self.shape.map_or((T::one(), T::one()), |s| s.collapse(d));
        SolidLaw {
            a: self.a * a_factor,
            q: self.q * q_factor,
            shape: None,
            ..*self
        }
    }

    /// [`Predict::advance`] to the shape at the phase's `end` when that was fixed ahead; `end`
    /// is unused without a shape.
    #[inline(always)]
    fn advance_to(
        &self,
        phase: &Phase<T>,
        f: SolidForce<T>,
        end: Option<&ShapeAt<T>>,
    ) -> SolidForce<T> {
        match self.shape {
            None => self.advance_plain(phase, f),
            Some(shape) => self.advance_shaped(shape, phase, f, end),
        }
    }

    /// [`Predict::advance`] without a power shape: q Δp² and an unweighted viscous part.
    #[inline(always)]
    fn advance_plain(&self, phase: &Phase<T>, f: SolidForce<T>) -> SolidForce<T> {
        let d = phase.distance();
        let maxwell = RelaxingLaw {
            a: self.a,
            b: self.b_m,
            lambda: self.relax_rate,
        };
        // q ((Δp + d)² − Δp²) = q (2 Δp + d) d.
        SolidForce {
            eq: f.eq + (self.b_e + self.q * (f.dp + f.dp + d)) * d,
            relaxing: maxwell.end_force(phase, f.relaxing),
            dp: f.dp + d,
            w: f.w,
            g: f.g,
        }
    }

    /// [`Predict::advance`] with the power shape, to the shape at its `end` when that was fixed
    /// ahead (the target, or Case 1's cruise end). Out of line: a batch without a shape keeps
    /// the common tick's code and frame as they were.
    #[inline(never)]
    fn advance_shaped(
        &self,
        shape: &PowerShape<T>,
        phase: &Phase<T>,
        f: SolidForce<T>,
        end: Option<&ShapeAt<T>>,
    ) -> SolidForce<T> {
        let d = phase.distance();
        let ShapeAt { dp, w, g } = match end {
            Some(t) => *t,
            None => ShapeAt::of(shape, f.dp + d),
        };
        // The viscous part with a at the phase's mean weight: exact at constant speed.
        let maxwell = RelaxingLaw {
            a: self.a * shape.mean_w(f.dp, f.w, dp, w),
            b: self.b_m,
            lambda: self.relax_rate,
        };
        SolidForce {
            eq: f.eq + self.b_e * d + self.q * (g - f.g),
            relaxing: maxwell.end_force(phase, f.relaxing),
            dp,
            w,
            g,
        }
    }
}

/// The identified law with relaxation: dF/dt = (a v + b) v − λ F.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct RelaxingLaw<T> {
    /// a, N·s/m².
    pub a: T,
    /// b, N/m.
    pub b: T,
    /// Relaxation rate λ, 1/s.
    pub lambda: T,
}

impl<T: Real> RelaxingLaw<T> {
    /// The force at the end of phase `p` from `f0`. With v = v₀ + A s, the source g(s) = (a v + b) v = α + β s + γ s² and
    /// F(T) = e^{−λT} F₀ + α T φ₀(u) + β T² φ₁(u) + γ T³ φ₂(u), u = λT, where
    /// φ₀ = (1 − e^{−u})/u, φ₁ = (u − 1 + e^{−u})/u², φ₂ = (u² − 2u + 2 − 2e^{−u})/u³
    /// (each → 1, 1/2, 1/3 as u → 0: the rate form of Eq. 31). One exponential per phase.
    // Always inline, with the weights of a relaxing phase out of line: without relaxation the
    // prediction is a few products, and a call with its spills cost it more than its work.
    #[inline(always)]
    pub fn end_force(&self, p: &Phase<T>, f0: T) -> T {
        let (v0, acc, t) = (p.v0, p.accel, p.duration);
        let alpha = (self.a * v0 + self.b) * v0;
        let beta = (T::lit(2.0) * self.a * v0 + self.b) * acc;
        let gamma = self.a * acc * acc;
        let u = self.lambda * t;
        let [em1, phi0, phi1, phi2] = if u == T::zero() {
            // No relaxation: the rate form of Eq. (31) exactly.
            [T::zero(), T::one(), T::lit(0.5), T::lit(1.0 / 3.0)]
        } else {
            relaxation_weights(u)
        };
        (T::one() + em1) * f0 + t * (alpha * phi0 + t * (beta * phi1 + t * gamma * phi2))
    }
}

/// [e^{−u} − 1, φ₀(u), φ₁(u), φ₂(u)] of [`RelaxingLaw::end_force`] for u = λT > 0.
#[inline(never)]
fn relaxation_weights<T: Real>(u: T) -> [T; 4] {
    if u < T::lit(SERIES_BELOW) {
        // φ_k = (k+1)! Σ_j (−u)^j / (j+k+1)! up to u⁵: below 0.05 the rest is under 1e-12.
        // e^{−u} − 1 = −u φ₀ comes with it, so a short phase costs no exponential.
        let series = |c: [f64; 6]| {
            let mut acc = T::lit(c[5]);
            for &ck in c[..5].iter().rev() {
                acc = T::lit(ck) - u * acc;
            }
            acc
        };
        let phi0 = series([
            1.0,
            1.0 / 2.0,
            1.0 / 6.0,
            1.0 / 24.0,
            1.0 / 120.0,
            1.0 / 720.0,
        ]);
        [
            -u * phi0,
            phi0,
            series([
                1.0 / 2.0,
                1.0 / 6.0,
                1.0 / 24.0,
                1.0 / 120.0,
                1.0 / 720.0,
                1.0 / 5040.0,
            ]),
            series([
                1.0 / 3.0,
                1.0 / 12.0,
                1.0 / 60.0,
                1.0 / 360.0,
                1.0 / 2520.0,
                1.0 / 20160.0,
            ]),
        ]
    } else {
        let em1 = (-u).exp_m1();
        let inv = T::one() / u;
        let inv2 = inv * inv;
        [
            em1,
            -em1 * inv,
            (u + em1) * inv2,
            (u * u - T::lit(2.0) * u - T::lit(2.0) * em1) * inv2 * inv,
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use trowel_mortar::Identified;

    /// dF/dt = g(t) − λ F integrated by RK4 on a fine grid: an independent reference.
    fn rk4(law: &RelaxingLaw<f64>, p: &Phase<f64>, f0: f64) -> f64 {
        let g = |s: f64| {
            let v = p.v0 + p.accel * s;
            (law.a * v + law.b) * v
        };
        let n = 20_000;
        let h = p.duration / n as f64;
        let mut f = f0;
        for k in 0..n {
            let s = k as f64 * h;
            let d = |s: f64, f: f64| g(s) - law.lambda * f;
            let k1 = d(s, f);
            let k2 = d(s + h / 2.0, f + h / 2.0 * k1);
            let k3 = d(s + h / 2.0, f + h / 2.0 * k2);
            let k4 = d(s + h, f + h * k3);
            f += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        }
        f
    }

    #[test]
    fn the_stiffening_adds_q_times_the_difference_of_the_squares_over_any_phases() {
        // Without relaxation the equilibrium part over phases from Δp₀ to Δp₁ is
        // b_e (Δp₁ − Δp₀) + q (Δp₁² − Δp₀²), however the travel is split into phases.
        let law = SolidLaw::<f64>::new([0.0, 3.25e3, 0.0, 8e5], 0.0, None);
        let cruise = Phase {
            p0: 0.0,
            v0: 3e-3,
            accel: 0.0,
            duration: 0.2,
        };
        let brake = Phase {
            p0: 0.0,
            v0: 3e-3,
            accel: -0.02,
            duration: 0.15,
        };
        let dp0: f64 = 4e-4;
        let start = SolidForce {
            eq: 1.0,
            relaxing: 0.0,
            dp: dp0,
            w: 1.0,
            g: 0.0,
        };
        let SolidForce {
            eq,
            relaxing,
            dp: dp1,
            ..
        } = law.advance(&brake, law.advance(&cruise, start));
        let d = cruise.distance() + brake.distance();
        assert!((dp1 - (dp0 + d)).abs() < 1e-15);
        let closed = 1.0 + law.b_e * d + law.q * ((dp0 + d).powi(2) - dp0 * dp0);
        assert!((eq - closed).abs() < 1e-12, "{eq} against {closed}");
        assert_eq!(relaxing, 0.0);
    }

    #[test]
    fn with_a_power_shape_a_cruise_predicts_the_hunt_crossley_rate_form_in_closed_form() {
        // F = (k + c v) pⁿ in the rate form from p_a, at a constant v over the cruise and a brake
        // after: the equilibrium part is k [(p_a + Δp)ⁿ − p_aⁿ] whatever the phases; the viscous
        // part over the cruise is c v [(p_a + Δp)ⁿ − p_aⁿ], and over the brake it is within 1 %
        // of the fine integral n c ∫ pⁿ⁻¹ v dp: the brake weighs w by distance, not by speed
        // (0.6 % here, 1.6 mN of the brake's 0.25 N).
        let (k, c, n, p_a): (f64, f64, f64, f64) = (1.2e5, 1.1e7, 1.5, 2.2e-4);
        let shape = PowerShape::new(n, p_a);
        let b = n * k * p_a.powf(n - 1.0);
        let law = SolidLaw::new(
            [
                n * c * p_a.powf(n - 1.0),
                b,
                0.0,
                0.5 * n * (n - 1.0) * k * p_a.powf(n - 2.0),
            ],
            0.0,
            Some(&shape),
        );
        let v = 4e-3;
        let cruise = Phase {
            p0: 0.0,
            v0: v,
            accel: 0.0,
            duration: 0.25,
        };
        let brake = Phase {
            p0: 0.0,
            v0: v,
            accel: -0.05,
            duration: v / 0.05,
        };
        let start = SolidForce {
            eq: 0.0,
            relaxing: 0.0,
            dp: 0.0,
            w: 1.0,
            g: 0.0,
        };
        let after_cruise = law.advance(&cruise, start);
        let p1 = p_a + cruise.distance();
        let rise = p1.powf(n) - p_a.powf(n);
        assert!((after_cruise.eq - k * rise).abs() < 1e-4 * k * rise);
        assert!((after_cruise.relaxing - c * v * rise).abs() < 1e-4 * c * v * rise);
        let end = law.advance(&brake, after_cruise);
        let p2 = p1 + brake.distance();
        let rise2 = p2.powf(n) - p_a.powf(n);
        assert!((end.eq - k * rise2).abs() < 1e-4 * k * rise2);
        let steps = 100_000;
        let h = brake.duration / steps as f64;
        let mut viscous = 0.0;
        for i in 0..steps {
            let t = (i as f64 + 0.5) * h;
            let vt = v - 0.05 * t;
            let p = p1 + v * t - 0.025 * t * t;
            viscous += n * c * p.powf(n - 1.0) * vt * vt * h;
        }
        let brake_part = end.relaxing - after_cruise.relaxing;
        assert!(
            (brake_part - viscous).abs() < 1e-2 * viscous,
            "{brake_part} against {viscous}"
        );
        // With the shape fixed at the target, where the brake ends, the last phase takes its
        // end from there and meets the same closed forms; a target fixed elsewhere is what
        // it reads (the equilibrium part then misses by far).
        let at_end = ShapeAt::of(&shape, p2 - p_a);
        let pinned = law.with_target(Some(&at_end));
        let end_pinned = pinned.advance_to_target(&brake, pinned.advance(&cruise, start));
        assert!((end_pinned.eq - k * rise2).abs() < 1e-4 * k * rise2);
        let brake_pinned = end_pinned.relaxing - after_cruise.relaxing;
        assert!((brake_pinned - viscous).abs() < 1e-2 * viscous);
        let beyond = ShapeAt::of(&shape, 2.0 * (p2 - p_a));
        let elsewhere = law.with_target(Some(&beyond));
        let end_elsewhere = elsewhere.advance_to_target(&brake, after_cruise);
        assert!((end_elsewhere.eq - k * rise2).abs() > 0.1 * k * rise2);
        // The cruise's end fixed ahead: the cruise takes its end from there and meets the
        // cruise's closed forms, and the brake from it the brake's; a cruise end fixed
        // elsewhere is what the cruise reads.
        let cruise_end = ShapeAt::of(&shape, cruise.distance());
        let both = pinned.with_cruise_end(Some(&cruise_end));
        let cruise_fixed = both.advance_cruise(&cruise, start);
        assert_eq!(cruise_fixed, pinned.advance(&cruise, start));
        assert!((cruise_fixed.eq - k * rise).abs() < 1e-4 * k * rise);
        assert!((cruise_fixed.relaxing - c * v * rise).abs() < 1e-4 * c * v * rise);
        let end_fixed = both.advance_to_target(&brake, cruise_fixed);
        assert!((end_fixed.eq - k * rise2).abs() < 1e-4 * k * rise2);
        assert!((end_fixed.relaxing - cruise_fixed.relaxing - viscous).abs() < 1e-2 * viscous);
        let early = ShapeAt::of(&shape, 0.5 * cruise.distance());
        let short = pinned.with_cruise_end(Some(&early));
        assert!((short.advance_cruise(&cruise, start).eq - k * rise).abs() > 0.1 * k * rise);
        // Without a fixed end the cruise computes its own, as `advance` does.
        assert_eq!(pinned.advance_cruise(&cruise, start), after_cruise);
    }

    #[test]
    fn the_collapsed_law_ends_a_constant_speed_travel_where_the_shaped_one_does() {
        // Over one cruise of the whole travel, the collapsed law (one curvature, one weight)
        // gives the shaped law's equilibrium and viscous parts at the end; halfway, its
        // equilibrium part lies below the shaped one's (n = 1.5: g / d² falls along d, so the
        // curvature of the whole travel is less than that of its first half).
        let (k, c, n, p_a): (f64, f64, f64, f64) = (1.2e5, 1.1e7, 1.5, 2.2e-4);
        let shape = PowerShape::new(n, p_a);
        let law = SolidLaw::new(
            [
                n * c * p_a.powf(n - 1.0),
                n * k * p_a.powf(n - 1.0),
                0.0,
                0.5 * n * (n - 1.0) * k * p_a.powf(n - 2.0),
            ],
            0.0,
            Some(&shape),
        );
        let cruise = |duration: f64| Phase {
            p0: 0.0,
            v0: 4e-3,
            accel: 0.0,
            duration,
        };
        let start = SolidForce {
            eq: 0.5,
            relaxing: 0.0,
            dp: 0.0,
            w: 1.0,
            g: 0.0,
        };
        let whole = cruise(0.3);
        let collapsed = law.collapsed(whole.distance());
        assert!(collapsed.shape.is_none());
        let (exact, flat) = (law.advance(&whole, start), collapsed.advance(&whole, start));
        assert!((exact.eq - flat.eq).abs() < 1e-9 * exact.eq);
        assert!((exact.relaxing - flat.relaxing).abs() < 1e-9 * exact.relaxing);
        let half = cruise(0.15);
        assert!(collapsed.advance(&half, start).eq < law.advance(&half, start).eq);
        // A travel within 1 % of p_a keeps q and a.
        let short = law.collapsed(1e-3 * p_a);
        assert_eq!((short.q, short.a), (law.q, law.a));
    }

    #[test]
    fn the_closed_form_matches_a_fine_integration_and_the_rate_form_without_relaxation() {
        let brake = Phase {
            p0: 0.0,
            v0: 3e-3,
            accel: -0.02,
            duration: 0.15,
        };
        for lambda in [0.0, 1e-4, 0.01, 0.3, 2.0, 20.0] {
            let law = RelaxingLaw {
                a: 3.05e5,
                b: 3.25e3,
                lambda,
            };
            let reference = rk4(&law, &brake, 6.0);
            let got = law.end_force(&brake, 6.0);
            assert!(
                (got - reference).abs() < 1e-9,
                "λ {lambda}: {got} vs {reference}"
            );
        }
        let m = Identified::<f64>::paper();
        let law = RelaxingLaw {
            a: m.a(),
            b: m.b(),
            lambda: 0.0,
        };
        let rate = Increments(&m).advance(&brake, 6.0);
        assert!((law.end_force(&brake, 6.0) - rate).abs() < 1e-12);
        let f32_law = RelaxingLaw::<f32> {
            a: 3.05e5,
            b: 3.25e3,
            lambda: 0.3,
        };
        let b32 = Phase::<f32> {
            p0: 0.0,
            v0: 3e-3,
            accel: -0.02,
            duration: 0.15,
        };
        let f64_law = RelaxingLaw {
            a: 3.05e5,
            b: 3.25e3,
            lambda: 0.3,
        };
        let r = rk4(&f64_law, &brake, 6.0);
        assert!((f32_law.end_force(&b32, 6.0) as f64 - r).abs() < 1e-5 * r);
    }
}
