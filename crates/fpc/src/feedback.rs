//! The force-position feedback controller: Table 1 and Eq. (13-22).

use crate::guard::Wish;
use crate::predict::{Increments, Predict};
use crate::{
    Case, Measurement, Output, PressParams, PressState, PressStrategy, Real, Stage, Unreachable,
};
use trowel_mortar::MortarModel;
use trowel_profile::{reachability, Phase, PressLimits, Travel};

/// Force-position control (Sec. 2.3): approach at v0; once F_c exceeds the activation force,
/// every tick estimates the peak force F_hat over the case's remaining profile (Eq. 18) and
/// regulates the acceleration with the tanh law of Table 1.
///
/// Where the paper leaves a gap, this closes it: Case 1 uses A_n = −A_r tanh((F_hat − F_d)/k_f)
/// (Table 1 prints +A_r, which would speed up when the estimate is already too high; Case 2's
/// law has the consistent sign), the cruise speed of Case 1 is kept at or above v_min, Case 2
/// keeps a creep speed so the brick always reaches x_d, and the shared guard clamps v and A
/// and lands on x_d.
#[derive(Debug, Clone, Copy)]
pub struct Feedback<T, M> {
    params: PressParams<T>,
    model: M,
}

impl<T: Real, M: MortarModel<T>> Feedback<T, M> {
    /// A controller with validated `params` and the identified `model` it estimates with.
    pub fn new(params: PressParams<T>, model: M) -> Self {
        Self { params, model }
    }

    /// The mortar model used for F_hat.
    pub fn model(&self) -> &M {
        &self.model
    }

    /// Activation: place the brick on the model from the force reading and report when F_d is
    /// outside what is reachable from here.
    fn activate(&self, state: &mut PressState<T>, m: &Measurement<T>) {
        place(&self.model, state, m);
        let (limits, travel) = from_activation(&self.params, state, m);
        state.unreachable = Unreachable::verdict(
            self.params.config().f_d,
            reachability(&self.model, &limits, &travel),
        );
    }
}

/// The A_m trapezoid's limits from the speed at activation and the travel left from the
/// placed brick: what a strategy judges reachability over (Eq. 7, 10).
pub(crate) fn from_activation<T: Real>(
    params: &PressParams<T>,
    state: &PressState<T>,
    m: &Measurement<T>,
) -> (PressLimits<T>, Travel<T>) {
    activation_range(params, state.v, state.p_act, m.x, m.f_c)
}

/// [`from_activation`] from its parts: the speed `v` (m/s), the placed penetration `p_act` and
/// position `x` (m) and the force `f` (N) at activation.
pub(crate) fn activation_range<T: Real>(
    params: &PressParams<T>,
    v: T,
    p_act: T,
    x: T,
    f: T,
) -> (PressLimits<T>, Travel<T>) {
    let limits = PressLimits {
        v0: v.at_least(T::min_positive_value()),
        ..params.limits()
    };
    let travel = Travel {
        p_start: p_act,
        distance: (params.config().x_d - x).at_least(T::zero()),
        f_start: f,
    };
    (limits, travel)
}

/// Activation (Table 1's start): the brick placed on `model` from the force reading; the
/// strategy then judges reachability from there by its own law.
pub(crate) fn place<T: Real, M: MortarModel<T>>(
    model: &M,
    state: &mut PressState<T>,
    m: &Measurement<T>,
) {
    state.x_act = m.x;
    state.p_act = model.penetration(m.f_c, state.v).unwrap_or(T::zero());
    state.case1_latch = true;
}

impl<T: Real, M: MortarModel<T>> PressStrategy<T> for Feedback<T, M> {
    type State = PressState<T>;

    fn initial_state(&self) -> PressState<T> {
        PressState::at_rest()
    }

    fn params(&self) -> &PressParams<T> {
        &self.params
    }

    fn step(&self, state: &mut PressState<T>, m: &Measurement<T>) -> Output<T> {
        if let Err(out) = self.params.pre_step(state, m) {
            return out;
        }
        let cfg = self.params.config();
        if state.stage == Stage::Approach {
            if !(m.f_c > cfg.f_activation) {
                return self.params.finish(state, m, Wish::approach(cfg.v0));
            }
            // The activation tick only places the brick on the model and checks reachability,
            // holding v_c; regulation starts on the next tick. That costs 1 ms of reaction and
            // keeps every tick's work within 2x of the others (deterministic timing).
            self.activate(state, m);
            let hold = Wish {
                stage: Stage::Regulating(Case::Case1),
                v: state.v,
                v_floor: T::zero(),
                f_hat: None,
                x_b: None,
            };
            let mut out = self.params.finish(state, m, hold);
            out.unreachable = state.unreachable;
            return out;
        }
        let at = geometry(&self.params, state, m);
        let wish = regulate(
            &self.params,
            state,
            m,
            at,
            &Estimate {
                force: m.f_c,
                peak: None,
                predict: &Increments(&self.model),
                speed_up: cfg.a_r,
                inv_k_f: self.params.inv_k_f,
            },
        );
        self.params.finish(state, m, wish)
    }
}

/// What the regulator of Table 1 works from in one tick.
pub(crate) struct Estimate<'a, T: Real, P: Predict<T>> {
    /// The contact force now: the reading (the paper) or the estimator's (adaptive).
    pub force: P::Force,
    /// The highest force of the press so far, N, when the peak must not be exceeded again.
    pub peak: Option<T>,
    /// How the force over the remaining profile is predicted.
    pub predict: &'a P,
    /// Largest acceleration of Case 1 when F_hat is below F_d, m/s² (A_r in the paper).
    pub speed_up: T,
    /// 1/k_f of the tanh law, 1/N.
    pub inv_k_f: T,
}

/// One tick of Table 1 after activation, at the tick's [`geometry`] `at`: F_hat (Eq. 18) over
/// the case's remaining profile, and A_n from the tanh law of the case.
pub(crate) fn regulate<T: Real, P: Predict<T>>(
    params: &PressParams<T>,
    state: &mut PressState<T>,
    m: &Measurement<T>,
    at: Geometry<T>,
    e: &Estimate<'_, T, P>,
) -> Wish<T> {
    let cfg = params.config();
    let two = T::lit(2.0);
    let Geometry { delta_x, v, x_b } = at;
    let p_c = state.p_act + (m.x - state.x_act);
    let inv_k_f = e.inv_k_f;
    if !(delta_x > T::zero()) {
        Wish {
            stage: Stage::Regulating(Case::Case2),
            v: T::zero(),
            v_floor: T::zero(),
            f_hat: Some(e.predict.total(&e.force)),
            x_b: Some(x_b),
        }
    } else if at.case1(state) {
        // Case 1 (Fig. 3a): cruise at v_c for Δx − x_b, then brake at A_r.
        let cruise = at.cruise(p_c);
        let brake = Phase {
            p0: p_c + delta_x - x_b,
            v0: v,
            accel: -cfg.a_r,
            duration: v / cfg.a_r,
        };
        let after_cruise = e.predict.advance_cruise(&cruise, e.force);
        let after_brake = e.predict.advance_to_target(&brake, after_cruise);
        // With relaxation the force can fall while the brick brakes slowly: the higher end.
        let f_hat = saturate(peak_aware(
            e,
            e.predict
                .total(&after_cruise)
                .at_least(e.predict.total(&after_brake)),
        ));
        let t = tanh_law((f_hat - cfg.f_d) * inv_k_f);
        // Table 1 with the sign that slows down when F_hat > F_d; below F_d it may speed up
        // at up to `speed_up`.
        let a_n = if t > T::zero() {
            -cfg.a_r * t
        } else {
            -e.speed_up * t
        };
        Wish {
            stage: Stage::Regulating(Case::Case1),
            v: state.v + a_n * m.dt,
            v_floor: cfg.v_min,
            f_hat: Some(f_hat),
            x_b: Some(x_b),
        }
    } else {
        // Case 2 (Fig. 3b): brake at A_0 = −v_c²/(2Δx) (Eq. 21); the latch never returns to Case 1.
        state.case1_latch = false;
        // Δx floored at a picometre: A_0 would overflow on a vanishing Δx, and the guard limits
        // the braking to A_m anyway.
        let a_0 = -v * v / (two * delta_x.at_least(T::lit(LANDED)));
        let brake = Phase {
            p0: p_c,
            v0: v,
            accel: a_0,
            duration: two * delta_x / v,
        };
        let f_hat = saturate(peak_aware(
            e,
            e.predict
                .total(&e.predict.advance_to_target(&brake, e.force)),
        ));
        let a_n = a_0 + (-cfg.a_m - a_0) * tanh_law((f_hat - cfg.f_d) * inv_k_f);
        Wish {
            stage: Stage::Regulating(Case::Case2),
            v: state.v + a_n * m.dt,
            v_floor: cfg.v_creep,
            f_hat: Some(f_hat),
            x_b: Some(x_b),
        }
    }
}

/// Where the brick is against Table 1's cases this tick: the distance to x_d (m), the speed
/// (m/s, at least the smallest positive one) and the distance it brakes over at A_r, x_b (m).
#[derive(Clone, Copy)]
pub(crate) struct Geometry<T> {
    pub delta_x: T,
    pub v: T,
    pub x_b: T,
}

/// The tick's [`Geometry`], from the state before it: known before any estimate of the tick.
#[inline(always)]
pub(crate) fn geometry<T: Real>(
    params: &PressParams<T>,
    state: &PressState<T>,
    m: &Measurement<T>,
) -> Geometry<T> {
    // A zero speed would make the cruise time infinite; the smallest positive one keeps the
    // phase lengths finite and the integrals exact in the limit.
    let v = state.v.at_least(T::min_positive_value());
    Geometry {
        delta_x: params.config().x_d - m.x,
        v,
        x_b: v * v * params.inv_a_r * T::lit(0.5),
    }
}

impl<T: Real> Geometry<T> {
    /// Case 1's cruise (Fig. 3a) from the penetration `p_c`: at v_c for Δx − x_b.
    #[inline(always)]
    fn cruise(&self, p_c: T) -> Phase<T> {
        Phase {
            p0: p_c,
            v0: self.v,
            accel: T::zero(),
            duration: (self.delta_x - self.x_b) / self.v,
        }
    }

    /// Whether the tick regulates in Case 1 (Fig. 3a) from `state`: short of x_d, x_b within
    /// Δx, and the latch still set.
    #[inline(always)]
    fn case1(&self, state: &PressState<T>) -> bool {
        self.delta_x > T::zero() && self.x_b <= self.delta_x && state.case1_latch
    }

    /// The distance of Case 1's cruise, as [`regulate`] computes it, when the tick regulates in
    /// Case 1 from `state`; `None` in Case 2 or on target. For a predictor that fixes the
    /// cruise's end before the tick's estimate (not on the firmware).
    #[cfg(not(target_os = "none"))]
    #[inline(always)]
    pub(crate) fn case1_cruise(&self, state: &PressState<T>) -> Option<T> {
        self.case1(state).then(|| self.cruise(T::zero()).distance())
    }
}

/// Where the tanh law's rational form reaches 1 (to 10⁻⁴ of tanh there) and is held at ±1.
const TANH_SATURATES: f64 = 4.97;

/// tanh(x) for Table 1's law as Lambert's continued fraction to seven terms, the [7/6] Padé
/// form x (135135 + 17325 x² + 378 x⁴ + x⁶) / (135135 + 62370 x² + 3150 x⁴ + 28 x⁶), held at
/// ±1 from |x| = 4.97 where it reaches 1: within 10⁻⁶ of tanh for |x| ≤ 3 and 10⁻⁴ everywhere,
/// odd, monotonic and bounded by 1, at a fifth of glibc's `tanh` (which goes through `expm1`).
/// An error of 10⁻⁴ in the law moves the commanded acceleration by 10⁻⁴ A_m.
#[inline]
pub(crate) fn tanh_law<T: Real>(x: T) -> T {
    let limit = T::lit(TANH_SATURATES);
    if x >= limit {
        T::one()
    } else if x <= -limit {
        -T::one()
    } else {
        // NaN falls through to NaN, as tanh's does; the callers saturate F_hat before.
        let x2 = x * x;
        let num = T::lit(135135.0) + x2 * (T::lit(17325.0) + x2 * (T::lit(378.0) + x2));
        let den =
            T::lit(135135.0) + x2 * (T::lit(62370.0) + x2 * (T::lit(3150.0) + x2 * T::lit(28.0)));
        x * num / den
    }
}

/// The smallest distance to x_d Case 2 brakes over, m (1 pm, below any position sensor).
const LANDED: f64 = 1e-12;

/// F_hat kept finite: a prediction that overflowed or failed (a hostile position
/// light-years from x_d) is read as far above any F_d, which brakes: the safe side.
#[inline]
fn saturate<T: Real>(f_hat: T) -> T {
    if f_hat.is_finite() {
        f_hat
    } else {
        T::max_value()
    }
}

/// The peak force the press will reach: the estimate at the end of the remaining profile, or
/// the press's peak so far when that is higher (a relaxing mortar falls below its peak, and
/// the regulator must not read the fall as room to push again).
#[inline]
fn peak_aware<T: Real, P: Predict<T>>(e: &Estimate<'_, T, P>, predicted: T) -> T {
    match e.peak {
        Some(p) if p > predicted => p,
        _ => predicted,
    }
}

#[cfg(test)]
mod tests {
    use super::tanh_law;

    /// Against libm's tanh on a fine grid, in f64 and f32: within 10⁻⁶ for |x| ≤ 3 and 10⁻⁴
    /// everywhere, odd, non-decreasing and bounded by 1, and NaN for NaN.
    #[test]
    fn the_rational_tanh_follows_tanh() {
        let mut previous = -1.0f64;
        for i in -200_000..=200_000 {
            let x = i as f64 * 1e-4;
            let t = tanh_law(x);
            let err = (t - x.tanh()).abs();
            let bound = if x.abs() <= 3.0 { 1e-6 } else { 1e-4 };
            assert!(err <= bound, "x = {x}: {t} against {}", x.tanh());
            assert!(t >= previous && t.abs() <= 1.0, "x = {x}");
            assert_eq!(tanh_law(-x), -t);
            previous = t;
            let t32 = tanh_law(x as f32);
            assert!((t32 as f64 - x.tanh()).abs() <= bound + 1e-6, "f32 x = {x}");
        }
        assert_eq!(tanh_law(f64::INFINITY), 1.0);
        assert_eq!(tanh_law(f64::NEG_INFINITY), -1.0);
        assert!(tanh_law(f64::NAN).is_nan());
    }
}
