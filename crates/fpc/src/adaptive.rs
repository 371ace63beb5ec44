//! The adaptive force-position controller: the paper's Case 1 / Case 2 regulator (Table 1),
//! with F_hat computed from a mortar estimate it updates online during the press.
//!
//! Where it departs from [`crate::Feedback`], and why:
//! * F_hat starts from the estimator's force now (`estimator.rs`), not the raw reading: the
//!   fitted integral law runs ahead of a delayed, filtered, quantised, noisy reading, so a
//!   100 Hz load cell behind a filter and a bus does not make the press late.
//! * The remaining profile is integrated with the estimated a and b, not the identified ones:
//!   mortar that differs from the model does not bias F_hat. When the batch's loading test
//!   found it stiffening, the estimated stiffening too: the rise left at the end of a press is
//!   not judged by the stiffness at its start.
//! * F_hat is peak-aware: never below the press's estimated peak so far, so a relaxing mortar
//!   whose force falls while the brick creeps is not read as room to push again.
//! * Case 1 may speed up at A_m, not only A_r, when F_hat is below F_d: the range it can reach
//!   grows toward the A_m trapezoid that its activation check assumes.
//! * Activation and the over-force abort are debounced: the reading must stay past the
//!   threshold for `debounce` seconds, so one spike neither activates nor aborts.
//! * The reading's noise is measured during the approach (`noise.rs`) and the estimator assumes
//!   the larger of it and the told value (at most [`NOISE_CAP`] times the told σ), so a
//!   datasheet noise that is too low does not make it trust its readings too much.

use crate::estimator::{EstimatorSettings, MortarEstimator, DELAY_TICKS_MAX};
use crate::feedback::{activation_range, from_activation, geometry, place, regulate, Estimate};
use crate::filter::Butterworth2;
use crate::guard::Wish;
use crate::noise::NoiseMeter;
use crate::power::PowerShape;
use crate::predict::{Plain, Predict, SolidForce, SolidLaw};
use crate::{
    Case, Fault, Measurement, Output, ParamError, PressParams, PressState, PressStrategy, Real,
    Stage, Unreachable,
};
use trowel_mortar::{Identified, ModelError};
use trowel_profile::{reachability_by, PressLimits, TrapezoidProfile, Travel};

/// The most the measured noise σ may exceed the told one by: a fault in the approach (a spike,
/// a glitch) cannot make the estimator ignore its readings.
pub const NOISE_CAP: f64 = 4.0;

/// How the adaptive strategy learns and what it is told about its sensor, SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdaptiveConfig<T> {
    /// Memory of the estimator, s: a sample `age` old weighs e^{−age/memory} (default 10 s; the
    /// mortar does not change within a press, forgetting only guards against slow drift).
    pub memory: T,
    /// Relative standard deviation of the prior a and b (default 0.3): a's is this times a, the
    /// equilibrium stiffness's this times the whole b and the relaxing one's half that.
    pub prior_spread: T,
    /// a stays within [prior / bound, prior · bound], and each share of b between its prior /
    /// bound (0 for the relaxing one) and the whole prior b · bound (default 3).
    pub bound: T,
    /// Relaxation time τ of the mortar batch, s, from a hold test (default 0: no relaxation,
    /// the paper's model).
    pub relaxation_time: T,
    /// Share ρ of the elastic stiffness that the hold test found never relaxes (default 1).
    pub relaxation_equilibrium: T,
    /// Width k_f of the tanh law, N (default: the press configuration's). The estimate is
    /// smooth, so it can regulate more tightly than a raw 0.08 N reading allows.
    pub k_f: T,
    /// Standard deviation of a reading, N: noise and quantisation (default 0.05 N). The least
    /// a press assumes: a larger noise measured during the approach replaces it.
    pub noise: T,
    /// Outlier gate, in standard deviations of the prediction (default 6).
    pub outlier_gate: T,
    /// Least motion between two updates, m (default 1 µm): no update without excitation.
    pub min_excitation: T,
    /// Transport delay of the reading, s (default 0), at most 15 control periods.
    pub sensor_delay: T,
    /// Cut-off of the load cell's anti-aliasing filter, Hz (default 0: none).
    pub sensor_filter_hz: T,
    /// Sample rate of the load cell, Hz (default: the control rate).
    pub sensor_rate_hz: T,
    /// Time after activation before samples are learned from, s (default 20 ms).
    pub settle: T,
    /// The prior stiffening q₀, N/m²: the equilibrium stiffness grows as b_e + 2 q Δp, or by
    /// the power shape's g'(Δp) with a `stiffening_origin`. From a loading test of the mortar
    /// batch (default 0: the identified law's straight stiffness, and q is not estimated).
    pub stiffening: T,
    /// Relative standard deviation of the prior q₀ (default 0.5); q stays in [0, q₀ · bound].
    pub stiffening_spread: T,
    /// The exponent n of the loading test's power law F = K pⁿ, 1 < n ≤ 3 (default 2): with a
    /// `stiffening_origin`, the stiffening follows that law's shape (`power.rs`) and q₀ is its
    /// half-curvature at activation.
    pub stiffening_exponent: T,
    /// The penetration at activation p_a by the loading test's law, m (default 0: no power
    /// shape, the stiffening is q Δp² and the viscous part unweighted).
    pub stiffening_origin: T,
    /// Prior correlation of the equilibrium stiffness b_e and the stiffening q, in (−1, 1)
    /// (default 0.9), always checked and used only with a power shape: a stiffer brick scales
    /// its whole law K pⁿ, so both rise together; below 1, for what moves b_e alone (ρ, the
    /// penetration at activation).
    pub stiffening_correlation: T,
    /// How long a reading must stay past the activation or abort threshold, s (default 2 ms).
    pub debounce: T,
}

impl<T: Real> AdaptiveConfig<T> {
    /// Defaults for a load cell read at the control rate `1 / dt` with no filter or delay; a
    /// `k_f` of 0 means the press configuration's.
    pub fn for_period(dt: T) -> Self {
        Self {
            memory: T::lit(10.0),
            prior_spread: T::lit(0.3),
            bound: T::lit(3.0),
            relaxation_time: T::zero(),
            relaxation_equilibrium: T::one(),
            k_f: T::zero(),
            noise: T::lit(0.05),
            outlier_gate: T::lit(6.0),
            min_excitation: T::lit(1e-6),
            sensor_delay: T::zero(),
            sensor_filter_hz: T::zero(),
            sensor_rate_hz: T::one() / dt,
            settle: T::lit(0.02),
            stiffening: T::zero(),
            stiffening_spread: T::lit(0.5),
            stiffening_exponent: T::lit(2.0),
            stiffening_origin: T::zero(),
            stiffening_correlation: T::lit(0.9),
            debounce: T::lit(2e-3),
        }
    }
}

/// The adaptive press strategy.
#[derive(Debug, Clone, Copy)]
pub struct Adaptive<T> {
    params: PressParams<T>,
    prior: Identified<T>,
    estimator: EstimatorSettings<T>,
    debounce: T,
    inv_k_f: T,
    noise_cap_var: T,
}

/// The adaptive strategy's state: the press and the estimator, small and `Copy`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(bound(
        serialize = "T: serde::Serialize + Real",
        deserialize = "T: serde::Deserialize<'de> + Real"
    ))
)]
pub struct AdaptiveState<T> {
    /// The press, as every strategy has it.
    pub press: PressState<T>,
    /// The online mortar estimate.
    pub estimator: MortarEstimator<T>,
    /// The reading's noise measured during the approach.
    pub noise: NoiseMeter<T>,
    /// The position read on the tick before, m (NaN before the first).
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_nan"))]
    x_prev: T,
    above_activation: T,
    above_abort: T,
    /// The commanded speed at activation, m/s: where [`PressStrategy::verdict`] starts its
    /// profiles from. NaN in a state saved before it was kept: the verdict is then the
    /// activation report.
    #[cfg_attr(feature = "serde", serde(default = "nan", with = "crate::serde_nan"))]
    v_act: T,
}

/// NaN, serde's default for a field a saved state may lack.
#[cfg(feature = "serde")]
fn nan<T: Real>() -> T {
    T::nan()
}

impl<T> AsRef<PressState<T>> for AdaptiveState<T> {
    fn as_ref(&self) -> &PressState<T> {
        &self.press
    }
}

impl<T> AsMut<PressState<T>> for AdaptiveState<T> {
    fn as_mut(&mut self) -> &mut PressState<T> {
        &mut self.press
    }
}

fn field<T: Real>(name: &'static str, x: T, ok: bool) -> Result<T, ParamError> {
    if !x.is_finite() {
        Err(ParamError::NonFinite(name))
    } else if !ok {
        Err(ParamError::NonPositive {
            field: name,
            value: x.to_f64_lossless(),
        })
    } else {
        Ok(x)
    }
}

impl<T: Real> Adaptive<T> {
    /// A controller with validated `params`, the identified `prior` it starts from, and `cfg`,
    /// validated here: positive memory, spread, noise, gate and sensor rate; bound above 1; a
    /// delay of at most 15 control periods; a filter cut-off of 0 (none) or below half the
    /// control rate; a stiffening, its spread and its origin of at least 0; with an origin, an
    /// exponent in (1, 3]; a stiffening correlation in (−1, 1).
    pub fn new(
        params: PressParams<T>,
        prior: Identified<T>,
        cfg: AdaptiveConfig<T>,
    ) -> Result<Self, ParamError> {
        let dt = params.config().dt;
        let zero = T::zero();
        let memory = field("memory", cfg.memory, cfg.memory > zero)?;
        field("prior_spread", cfg.prior_spread, cfg.prior_spread > zero)?;
        field("bound", cfg.bound, cfg.bound > T::one())?;
        let tau = field(
            "relaxation_time",
            cfg.relaxation_time,
            cfg.relaxation_time >= zero,
        )?;
        let rho = field(
            "relaxation_equilibrium",
            cfg.relaxation_equilibrium,
            cfg.relaxation_equilibrium >= zero && cfg.relaxation_equilibrium <= T::one(),
        )?;
        let k_f = field("k_f", cfg.k_f, cfg.k_f >= zero)?;
        let k_f = if k_f > zero { k_f } else { params.config().k_f };
        let relax_rate = if tau > zero { T::one() / tau } else { zero };
        // Without relaxation nothing ever relaxes, whatever share the configuration names: the
        // relaxing stiffness's regressor would equal the equilibrium one's.
        let rho = if tau > zero { rho } else { T::one() };
        field("noise", cfg.noise, cfg.noise > zero)?;
        field("outlier_gate", cfg.outlier_gate, cfg.outlier_gate > zero)?;
        field(
            "min_excitation",
            cfg.min_excitation,
            cfg.min_excitation >= zero,
        )?;
        field("settle", cfg.settle, cfg.settle >= zero)?;
        let q0 = field("stiffening", cfg.stiffening, cfg.stiffening >= zero)?;
        let stiffening_spread = field(
            "stiffening_spread",
            cfg.stiffening_spread,
            cfg.stiffening_spread >= zero,
        )?;
        let origin = field(
            "stiffening_origin",
            cfg.stiffening_origin,
            cfg.stiffening_origin >= zero,
        )?;
        let exponent = cfg.stiffening_exponent;
        if !exponent.is_finite() {
            return Err(ParamError::NonFinite("stiffening_exponent"));
        }
        if origin > zero && !(exponent > T::one() && exponent <= T::lit(3.0)) {
            return Err(ParamError::Model(ModelError::OutOfRange {
                field: "stiffening_exponent",
                value: exponent.to_f64_lossless(),
                low: 1.0,
                high: 3.0,
            }));
        }
        let correlation = cfg.stiffening_correlation;
        if !correlation.is_finite() {
            return Err(ParamError::NonFinite("stiffening_correlation"));
        }
        // |ρ| = 1 would make the prior covariance singular, and the update's gain unbounded.
        if !(correlation > -T::one() && correlation < T::one()) {
            return Err(ParamError::Model(ModelError::OutOfRange {
                field: "stiffening_correlation",
                value: correlation.to_f64_lossless(),
                low: -1.0,
                high: 1.0,
            }));
        }
        let shape = if origin > zero && q0 > zero {
            Some(PowerShape::new(exponent, origin))
        } else {
            None
        };
        field("debounce", cfg.debounce, cfg.debounce >= zero)?;
        let rate = field(
            "sensor_rate_hz",
            cfg.sensor_rate_hz,
            cfg.sensor_rate_hz > zero,
        )?;
        let delay = field("sensor_delay", cfg.sensor_delay, cfg.sensor_delay >= zero)?;
        let delay_ticks = (delay / dt).round();
        if delay_ticks > T::lit(DELAY_TICKS_MAX as f64) {
            return Err(ParamError::MustBeBelow {
                field: "sensor_delay",
                value: delay.to_f64_lossless(),
                limit_field: "15 control periods",
                limit: (dt * T::lit(DELAY_TICKS_MAX as f64)).to_f64_lossless(),
            });
        }
        let cutoff = field(
            "sensor_filter_hz",
            cfg.sensor_filter_hz,
            cfg.sensor_filter_hz >= zero,
        )?;
        let nyquist = T::lit(0.5) / dt;
        if cutoff >= nyquist {
            return Err(ParamError::MustBeBelow {
                field: "sensor_filter_hz",
                value: cutoff.to_f64_lossless(),
                limit_field: "half the control rate",
                limit: nyquist.to_f64_lossless(),
            });
        }
        let inv_lambda = T::one() / (-(T::one() / rate) / memory).exp();
        let noise_var = cfg.noise * cfg.noise;
        let cfg_p = params.config();
        let sigma_c0 = cfg.noise * T::lit(3.0) + cfg_p.f_activation * T::lit(0.5);
        let (a0, b0) = (prior.a(), prior.b());
        let (b_e, b_m) = (rho * b0, (T::one() - rho) * b0);
        let spread = cfg.prior_spread;
        Ok(Self {
            params,
            prior,
            estimator: EstimatorSettings {
                // λ as 1/(1/λ): the value plain `rls_step` divides out, so the update keeps its bits.
                lambda: T::one() / inv_lambda,
                inv_lambda,
                bound: cfg.bound,
                inv_bound: T::one() / cfg.bound,
                q_max: q0 * cfg.bound,
                prior: [a0, b_e, b_m, q0],
                p0: [
                    sigma_c0 * sigma_c0,
                    (spread * a0) * (spread * a0),
                    // A brick's own ρ may lie anywhere the hold test's batch value does not
                    // say, so each share of b is as uncertain as the whole b, not a fraction of
                    // its own prior; without relaxation b_m stays exactly 0.
                    (spread * b0) * (spread * b0),
                    if b_m > T::zero() {
                        (T::lit(0.5) * spread * b0) * (T::lit(0.5) * spread * b0)
                    } else {
                        T::zero()
                    },
                    (stiffening_spread * q0) * (stiffening_spread * q0),
                ],
                gate: cfg.outlier_gate,
                noise_var,
                fresh: cfg.noise * T::lit(0.1),
                sample_ticks: (T::one() / (rate * dt))
                    .round()
                    .at_least(T::one())
                    .at_most(T::lit(u16::MAX as f64))
                    .to_f64_lossless() as u16,
                min_excitation: cfg.min_excitation,
                delay_ticks: delay_ticks.to_f64_lossless() as usize,
                filter: if cutoff > zero {
                    Some(Butterworth2::new(cutoff, T::one() / dt))
                } else {
                    None
                },
                settle: cfg.settle,
                max_step: cfg_p.v_max * dt * T::lit(10.0),
                relax_rate,
                decay: (-dt * relax_rate).exp(),
                dt,
                shape,
                p0_be_q: if shape.is_some() {
                    correlation * (spread * b0) * (stiffening_spread * q0)
                } else {
                    T::zero()
                },
            },
            debounce: cfg.debounce,
            inv_k_f: T::one() / k_f,
            noise_cap_var: noise_var * T::lit(NOISE_CAP * NOISE_CAP),
        })
    }

    /// The identified model it starts each press from.
    pub fn prior(&self) -> &Identified<T> {
        &self.prior
    }

    /// Whether F_d lies in what the A_m trapezoid from the activation state reaches by the
    /// prior law with the batch's relaxation and stiffening (Eq. 10 with this strategy's
    /// prediction). A power shape is collapsed over the travel left ([`SolidLaw::collapsed`]):
    /// six shaped phases would put the activation tick near 2 300 instructions on the
    /// Cortex-M4F. The verdict after the press judges by the shape itself.
    fn reach(&self, state: &PressState<T>, m: &Measurement<T>) -> Option<Unreachable<T>> {
        let (limits, travel) = from_activation(&self.params, state, m);
        let law = SolidLaw::new(
            self.estimator.prior,
            self.estimator.relax_rate,
            self.estimator.shape.as_ref(),
        );
        let law = if law.shape.is_some() {
            law.collapsed(travel.distance)
        } else {
            law
        };
        self.reach_over(&Plain(&law), &limits, &travel)
    }

    /// The verdict again after the press, by the law it identified, over the same profiles as
    /// at activation (the speed, placement and position kept then), from the fitted force at
    /// activation c₀.
    fn revised_reach(&self, s: &AdaptiveState<T>) -> Option<Unreachable<T>> {
        let (limits, travel) = activation_range(
            &self.params,
            s.v_act,
            s.press.p_act,
            s.press.x_act,
            s.estimator.intercept(),
        );
        self.reach_by(&s.estimator.law(&self.estimator), &limits, &travel)
    }

    /// Eq. 10 by `law`: the peak of the slowest and the fastest profile over `travel`, from its
    /// force at the start. Whether the law has a power shape is decided once, not per phase.
    fn reach_by(
        &self,
        law: &SolidLaw<T>,
        limits: &PressLimits<T>,
        travel: &Travel<T>,
    ) -> Option<Unreachable<T>> {
        if law.shape.is_some() {
            self.reach_over(law, limits, travel)
        } else {
            self.reach_over(&Plain(law), limits, travel)
        }
    }

    /// [`Self::reach_by`] with the predictor `law`.
    fn reach_over<P: Predict<T, Force = SolidForce<T>>>(
        &self,
        law: &P,
        limits: &PressLimits<T>,
        travel: &Travel<T>,
    ) -> Option<Unreachable<T>> {
        let start = SolidForce {
            eq: travel.f_start,
            relaxing: T::zero(),
            dp: T::zero(),
            w: T::one(),
            g: T::zero(),
        };
        let peak = |profile: &TrapezoidProfile<T>| {
            let mut f = start;
            let mut top = law.total(&f);
            for phase in profile.phases() {
                f = law.advance(phase, f);
                // A compare and select, not `max`: on the Cortex-M4F `fmaxf` costs 25
                // instructions, and this runs six times in the dearest tick. The start (the
                // reading that passed the activation test, or a finite fitted c₀) is never
                // NaN, so `top` is not; a NaN total is passed over, as `max` would.
                let total = law.total(&f);
                if total > top {
                    top = total;
                }
            }
            top
        };
        Unreachable::verdict(
            self.params.config().f_d,
            reachability_by(limits, travel, peak),
        )
    }
}

impl<T: Real> PressStrategy<T> for Adaptive<T> {
    type State = AdaptiveState<T>;

    fn initial_state(&self) -> AdaptiveState<T> {
        AdaptiveState {
            press: PressState::at_rest(),
            estimator: MortarEstimator::idle(),
            noise: NoiseMeter::new(),
            x_prev: T::nan(),
            above_activation: T::zero(),
            above_abort: T::zero(),
            v_act: T::nan(),
        }
    }

    fn params(&self) -> &PressParams<T> {
        &self.params
    }

    fn step(&self, s: &mut AdaptiveState<T>, m: &Measurement<T>) -> Output<T> {
        if let Err(out) = self.params.pre_step_with(&mut s.press, m, false) {
            return out;
        }
        let cfg = self.params.config();
        // Debounced over-force abort: the reading must stay above the limit.
        s.above_abort = if m.f_c > cfg.f_abort {
            s.above_abort + m.dt
        } else {
            T::zero()
        };
        if s.above_abort > self.debounce {
            let fault = Fault::OverForce {
                force: m.f_c.to_f64_lossless(),
                limit: cfg.f_abort.to_f64_lossless(),
            };
            return self.params.abort(&mut s.press, m, fault);
        }
        if s.press.stage == Stage::Approach {
            s.above_activation = if m.f_c > cfg.f_activation {
                s.above_activation + m.dt
            } else {
                T::zero()
            };
            if !(s.above_activation > self.debounce) {
                // Not on the activation tick, the dearest: it only reads the result.
                s.noise.tick(
                    m.f_c,
                    self.estimator.sample_ticks,
                    self.estimator.noise_var,
                    self.noise_cap_var,
                );
                return self.params.finish(&mut s.press, m, Wish::approach(cfg.v0));
            }
            // As in Feedback: the activation tick places the brick on the model and starts the
            // estimator; regulation starts on the next tick. Its reachability check uses its
            // own law (the prior with the batch's relaxation), not the rate form.
            place(&self.prior, &mut s.press, m);
            s.v_act = s.press.v;
            s.press.unreachable = self.reach(&s.press, m);
            s.estimator = MortarEstimator::start(
                &self.estimator,
                m.f_c,
                s.noise.assumed(self.estimator.noise_var),
                cfg.x_d - m.x,
            );
            s.x_prev = m.x;
            let hold = Wish {
                stage: Stage::Regulating(Case::Case1),
                v: s.press.v,
                v_floor: T::zero(),
                f_hat: None,
                x_b: None,
            };
            let mut out = self.params.finish(&mut s.press, m, hold);
            out.unreachable = s.press.unreachable;
            return out;
        }
        // Ahead of the update, which it does not need: the power shape where Case 1's cruise
        // ends, bit for bit as the prediction would compute it after the update, so that an
        // out-of-order core overlaps its latency with the update's instead of following it. Not
        // on the firmware: an in-order core gains nothing, and it would cost flash and ticks.
        let dx = m.x - s.x_prev;
        #[cfg(not(target_os = "none"))]
        let cruise_end = if self.estimator.shape.is_some() {
            geometry(&self.params, &s.press, m)
                .case1_cruise(&s.press)
                .and_then(|distance| s.estimator.cruise_end(&self.estimator, dx, distance))
        } else {
            None
        };
        #[cfg(target_os = "none")]
        let cruise_end = None;
        let (parts, peak) = s.estimator.tick(&self.estimator, dx, m.dt, m.f_c);
        s.x_prev = m.x;
        // After the update: its few values held across it would cost the firmware spills.
        let at = geometry(&self.params, &s.press, m);
        // The brick's own equilibrium and relaxing stiffnesses, so its own ρ (b_m is exactly 0
        // without relaxation: its prior and prior variance are 0), and its stiffening.
        let law = s
            .estimator
            .law(&self.estimator)
            .with_cruise_end(cruise_end.as_ref());
        let wish = regulate(
            &self.params,
            &mut s.press,
            m,
            at,
            &Estimate {
                force: parts,
                peak: Some(peak),
                predict: &law,
                speed_up: cfg.a_m,
                inv_k_f: self.inv_k_f,
            },
        );
        self.params.finish(&mut s.press, m, wish)
    }

    /// After a press that landed, F_d judged again by the law the press identified (Eq. 10 with
    /// the fitted a, b_e, b_m and q, from the activation state); otherwise the activation report
    /// (a safe stop, a press without an update, or a state restored from before `v_act` was
    /// kept). One update already moves c₀ and the law; the fewer there were, the nearer the
    /// law is its prior and the verdict the activation report.
    fn verdict(&self, s: &AdaptiveState<T>) -> Option<Unreachable<T>> {
        if s.press.stage == Stage::Done
            && s.estimator.counts().0 > 0
            && s.v_act.is_finite()
            && s.estimator.intercept().is_finite()
        {
            self.revised_reach(s)
        } else {
            s.press.unreachable
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::predict::ShapeAt;
    use crate::PressConfig;
    use trowel_profile::Phase;

    /// The strategy on the paper's settings with the adaptive configuration `edit` makes.
    fn strategy(edit: impl FnOnce(&mut AdaptiveConfig<f64>)) -> Adaptive<f64> {
        let params = PressParams::new(PressConfig::paper()).unwrap();
        let mut cfg = AdaptiveConfig::for_period(params.config().dt);
        edit(&mut cfg);
        Adaptive::new(params, Identified::paper(), cfg).unwrap()
    }

    #[test]
    fn a_state_saved_before_the_activation_speed_was_kept_keeps_its_activation_report() {
        // A landed press on a mortar 40 % softer than the prior, at 5 N (below the prior's
        // range): its verdict is reachable; without v_act (NaN, as serde restores an older
        // state) it is the activation report.
        let params = PressParams::new(PressConfig {
            f_d: 5.0,
            ..PressConfig::paper()
        })
        .unwrap();
        let ad = Adaptive::new(
            params,
            Identified::paper(),
            AdaptiveConfig::for_period(params.config().dt),
        )
        .unwrap();
        let soft = Identified::new(0.6 * 0.305e6, 0.6 * 3.25e3).unwrap();
        let mut plant = trowel_mortar::plant::Rate::new(soft);
        let x_contact = params.config().x_d - 1.8e-3;
        let mut s = ad.initial_state();
        let (mut x, mut f) = (x_contact - 0.2e-3, 0.0);
        for _ in 0..30_000 {
            let m = Measurement {
                x,
                f_c: f,
                dt: 1e-3,
            };
            let out = ad.step(&mut s, &m);
            x = out.command.x_ref;
            f = trowel_mortar::plant::MortarPlant::step(
                &mut plant,
                x - x_contact,
                out.command.v_ref,
                1e-3,
            );
            if out.stage == Stage::Done && out.command.v_ref == 0.0 {
                break;
            }
        }
        assert!(s.press.unreachable.is_some());
        assert_eq!(ad.verdict(&s), None);
        s.v_act = f64::NAN;
        assert_eq!(ad.verdict(&s), s.press.unreachable);
    }

    fn relaxing(tau: f64, rho: f64) -> Adaptive<f64> {
        strategy(|c| {
            c.relaxation_time = tau;
            c.relaxation_equilibrium = rho;
        })
    }

    /// A strategy without relaxation whose loading test found the stiffening `q0`.
    fn stiffening(q0: f64) -> Adaptive<f64> {
        strategy(|c| c.stiffening = q0)
    }

    /// 1 mm/s for `ticks` ms from activation at 0.6 N, the readings the prior law's own
    /// (0.6 N + b Δp + a v Δp, no relaxation within the ramp's 0.3 s to speak of) on a mortar
    /// that stiffens by `q` (N/m²): plus q Δp².
    fn ramp(ad: &Adaptive<f64>, ticks: usize, q: f64) -> (MortarEstimator<f64>, f64) {
        let s = &ad.estimator;
        let mut e = MortarEstimator::start(s, 0.6, s.noise_var, 2.0e-3);
        let (dx, dt) = (1e-6, 1e-3);
        let mut f = 0.6;
        for k in 1..=ticks {
            let dp = k as f64 * dx;
            f = 0.6 + (ad.prior.b() + ad.prior.a() * 1e-3) * dp + q * dp * dp;
            e.tick(s, dx, dt, f);
        }
        (e, f)
    }

    /// A strategy told a batch whose loading test found F = K pⁿ, with the half-curvature `q0`
    /// at the penetration at activation `origin` (0: q Δp²), and the tangent `b` there as its
    /// prior (a at 1 % of it at 1 mm/s); `edit` sets the rest.
    fn power_law(
        n: f64,
        origin: f64,
        q0: f64,
        b: f64,
        edit: impl FnOnce(&mut AdaptiveConfig<f64>),
    ) -> Adaptive<f64> {
        let params = PressParams::new(PressConfig::paper()).unwrap();
        let mut cfg = AdaptiveConfig {
            stiffening: q0,
            stiffening_exponent: n,
            stiffening_origin: origin,
            ..AdaptiveConfig::for_period(params.config().dt)
        };
        edit(&mut cfg);
        Adaptive::new(params, Identified::new(0.01 * b / 1e-3, b).unwrap(), cfg).unwrap()
    }

    /// `ticks` readings of `truth(Δp)` at 1 mm/s from activation at `f_act`, and the force
    /// the fitted law predicts after `seconds` more at 1 µm/s (slow enough for no viscous part).
    fn ramp_and_predict(
        ad: &Adaptive<f64>,
        f_act: f64,
        ticks: usize,
        truth: impl Fn(f64) -> f64,
        seconds: f64,
    ) -> (MortarEstimator<f64>, f64) {
        let s = &ad.estimator;
        let mut e = MortarEstimator::start(s, f_act, s.noise_var, 2.0e-3);
        for i in 1..=ticks {
            e.tick(s, 1e-6, 1e-3, truth(i as f64 * 1e-6));
        }
        let ahead = Phase {
            p0: 0.0,
            v0: 1e-6,
            accel: 0.0,
            duration: seconds,
        };
        let end = e.law(s).advance(&ahead, e.parts(s));
        (e, end.eq + end.relaxing)
    }

    #[test]
    fn a_press_learns_the_stiffening_from_its_loading_test_prior() {
        // The truth stiffens by 1.2e6 N/m² (the stiffness doubles over 1.5 mm); the loading test
        // said half that. The press's own readings move the estimate more than halfway to the
        // truth, and the force now follows the readings.
        let q = 1.2e6;
        let ad = stiffening(0.5 * q);
        let (e, truth) = ramp(&ad, 1500, q);
        assert!(
            (e.stiffening() - q).abs() < 0.25 * q,
            "q {} against {q}",
            e.stiffening()
        );
        let force = e.force(&ad.estimator);
        assert!((force - truth).abs() < 0.05, "{force} against {truth}");
    }

    #[test]
    fn a_press_on_a_power_law_learns_its_shape_where_a_constant_curvature_cannot() {
        // Readings of F = 0.6 N + K [(p_a + Δp)^1.5 − p_a^1.5] at 1 mm/s, no viscous part to
        // speak of at that speed here (the prior's a, 1 % of b at 1 mm/s, is left to the fit),
        // told the shape with its half-curvature at p_a. After 1.5 mm the shaped estimate's
        // force follows the readings within 20 mN and predicts the next 0.5 mm within 1 %
        // (−0.3 %); the same readings fitted with q Δp² from the same q₀ miss it by more than
        // 1 % (+2.3 %).
        let (n, p_a, k) = (1.5, 2.2e-4, 1.2e5);
        let truth = |dp: f64| 0.6 + k * ((p_a + dp).powf(n) - p_a.powf(n));
        let b = n * k * p_a.powf(n - 1.0);
        let q0 = 0.5 * n * (n - 1.0) * k * p_a.powf(n - 2.0);
        // The equilibrium part 0.5 mm on by the fitted law, against the truth there.
        let press = |origin: f64| {
            let ad = power_law(n, origin, q0, b, |_| {});
            let (e, ahead) = ramp_and_predict(&ad, 0.6, 1500, truth, 500.0);
            (e.force(&ad.estimator), ahead)
        };
        let (now, ahead) = press(p_a);
        assert!(
            (now - truth(1.5e-3)).abs() < 0.02,
            "{now} against {}",
            truth(1.5e-3)
        );
        let target = truth(2.0e-3);
        assert!(
            (ahead - target).abs() < 0.01 * target,
            "{ahead} against {target}"
        );
        let (_, quadratic) = press(0.0);
        assert!(
            (quadratic - target).abs() > 0.01 * target,
            "q Δp² {quadratic}, shape {ahead}, truth {target}"
        );
    }

    #[test]
    fn a_stiffer_brick_raises_the_stiffening_with_its_stiffness_by_their_prior_correlation() {
        // The batch's law is F = K p^1.5, activation at 0.6 N, so at p_a = (0.6 N / K)^(1/n).
        // This brick's K is 30 % higher: it activates at a smaller p_a', and by the closed form
        // its b = n K p_a'^(n−1) is 1.3^(1/n) and its half-curvature q = n (n−1)/2 K p_a'^(n−2)
        // is 1.3^(2/n) times the prior's. After a short ramp, where Δp² has barely grown, the
        // readings have shown the higher b. After 0.15 mm, correlated with b, q has moved more
        // than halfway to the truth and the force 1 mm ahead is within 2 % (−1.6 %);
        // uncorrelated, q has moved less than halfway and the force is 6 % low.
        let (n, f_a, p_a): (f64, f64, f64) = (1.5, 0.6, 2.2e-4);
        let k = f_a / p_a.powf(n);
        let k_brick = 1.3 * k;
        let p_brick = (f_a / k_brick).powf(1.0 / n);
        let truth = |dp: f64| k_brick * (p_brick + dp).powf(n);
        let b = n * k * p_a.powf(n - 1.0);
        let q0 = 0.5 * n * (n - 1.0) * k * p_a.powf(n - 2.0);
        let q_true = 0.5 * n * (n - 1.0) * k_brick * p_brick.powf(n - 2.0);
        let ticks = 150;
        let press = |correlation: f64| {
            let ad = power_law(n, p_a, q0, b, |c| c.stiffening_correlation = correlation);
            let (e, ahead) = ramp_and_predict(&ad, f_a, ticks, truth, 1000.0);
            (e.stiffening(), ahead)
        };
        let target = truth(ticks as f64 * 1e-6 + 1e-3);
        let (q_corr, f_corr) = press(0.9);
        let (q_none, f_none) = press(0.0);
        let halfway = 0.5 * (q_true - q0);
        assert!(
            (q_corr - q_true).abs() < halfway,
            "q {q_corr} against {q_true}"
        );
        assert!(
            (q_none - q_true).abs() > halfway,
            "uncorrelated q {q_none} against {q_true}"
        );
        assert!(
            (f_corr - target).abs() < 0.02 * target,
            "{f_corr} against {target}"
        );
        assert!(
            (f_corr - target).abs() < (f_none - target).abs(),
            "{f_corr} and uncorrelated {f_none} against {target}"
        );
    }

    #[test]
    fn a_stiffening_correlation_outside_the_open_unit_interval_is_refused_by_name() {
        let with = |c: f64| {
            let params = PressParams::new(PressConfig::paper()).unwrap();
            let cfg = AdaptiveConfig {
                stiffening_correlation: c,
                ..AdaptiveConfig::for_period(params.config().dt)
            };
            Adaptive::new(params, Identified::paper(), cfg)
        };
        for c in [1.0, -1.0, 1.5, -7.0] {
            match with(c) {
                Err(ParamError::Model(ModelError::OutOfRange {
                    field: "stiffening_correlation",
                    value,
                    low,
                    high,
                })) => assert_eq!((value, low, high), (c, -1.0, 1.0)),
                other => panic!("{c}: {:?}", other.err()),
            }
        }
        for c in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            assert!(
                matches!(
                    with(c),
                    Err(ParamError::NonFinite("stiffening_correlation"))
                ),
                "{c}"
            );
        }
        for c in [-0.99, 0.0, 0.99] {
            assert!(with(c).is_ok(), "{c}");
        }
    }

    #[test]
    fn without_a_stiffening_batch_the_stiffening_stays_exactly_zero() {
        // A straight loading curve gives q₀ = 0: however the readings bend, q is not estimated.
        let ad = stiffening(0.0);
        let (e, _) = ramp(&ad, 1500, 1.2e6);
        assert_eq!(e.stiffening(), 0.0);
    }

    #[test]
    fn an_overflowed_update_restarts_from_the_prior_without_a_jump_in_force() {
        // Four infinite readings: three are outliers, the fourth is taken as a change of the
        // mortar and overflows the update. The estimate restarts from the prior with c₀ chosen
        // to predict what it predicted before, so the force now stays near the last good one
        // (a restart at c₀ = 0 lands 0.6 N low, one at the last reading far off).
        let ad = relaxing(2.0, 0.8);
        let (mut e, f_good) = ramp(&ad, 300, 0.0);
        let before = e.force(&ad.estimator);
        assert!((before - f_good).abs() < 0.1, "{before} against {f_good}");
        for _ in 0..4 {
            e.tick(&ad.estimator, 1e-6, 1e-3, f64::INFINITY);
        }
        let after = e.force(&ad.estimator);
        assert!(
            after.is_finite() && (after - before).abs() < 0.1,
            "{after} against {before}"
        );
        assert_eq!(e.stiffness().0, ad.prior.a());
    }

    #[test]
    fn without_relaxation_the_relaxing_stiffness_stays_exactly_zero_whatever_rho_is_named() {
        // τ = 0 is no relaxation: Ψ₂ would equal Δp, so a named ρ < 1 must not open b_m.
        let ad = relaxing(0.0, 0.5);
        let (e, _) = ramp(&ad, 300, 0.0);
        let (_, b_e, b_m) = e.stiffness();
        assert_eq!(b_m, 0.0);
        assert!((b_e - ad.prior.b()).abs() < 0.05 * ad.prior.b(), "{b_e}");
    }

    #[test]
    fn the_cruise_end_fixed_before_a_tick_is_the_one_the_prediction_computes_after_it() {
        // The shape at Case 1's cruise end, fixed before each tick, must be bit for bit the one
        // the prediction computes after it (`advance_shaped` from the tick's Δp), on steps the
        // tick takes and on an encoder jump it refuses (past max_step: Δp does not move).
        let ad = power_law(1.5, 2.2e-4, 1.5e6, 3.25e3, |_| {});
        let s = &ad.estimator;
        let shape = s.shape.as_ref().unwrap();
        let mut e = MortarEstimator::start(s, 0.6, s.noise_var, 2.0e-3);
        let jump = 2.0 * s.max_step;
        let cruise = 1.3e-3;
        let mut refused = false;
        for (k, dx) in [1e-6, 3.3e-6, jump, 2.7e-6, -0.4e-6, 1e-6]
            .into_iter()
            .enumerate()
        {
            let fixed = e.cruise_end(s, dx, cruise).unwrap();
            let dp_before = e.parts(s).dp;
            e.tick(s, dx, 1e-3, 0.6 + 0.1 * k as f64);
            let dp = e.parts(s).dp;
            refused |= dp == dp_before;
            assert_eq!(fixed, ShapeAt::of(shape, dp + cruise), "tick {k}");
        }
        assert!(
            refused,
            "the jump was not refused: the test misses that branch"
        );
        // Without a shape there is nothing to fix.
        let plain = strategy(|_| {});
        let e = MortarEstimator::start(&plain.estimator, 0.6, plain.estimator.noise_var, 2e-3);
        assert_eq!(e.cruise_end(&plain.estimator, 1e-6, cruise), None);
    }

    #[cfg(feature = "serde")]
    #[test]
    fn a_shaped_state_saved_before_the_target_was_kept_restores_and_lands_where_it_would() {
        // The firmware's misfit press (a mortar 15 % stiffer than the model and straight, told of
        // a p^1.5 stiffening), its state saved mid-regulation (tick 1000). Restored whole, it
        // lands bit for bit where the uninterrupted press does. Restored without the target, as a
        // state saved before it was kept, the prediction computes its last phase's end itself,
        // the same Δp up to rounding: it lands within 10⁻⁶ N.
        use trowel_mortar::plant::{MortarPlant, Rate};
        let ad = strategy(|c| {
            c.stiffening = 1.5e6;
            c.stiffening_exponent = 1.5;
            c.stiffening_origin = 2.2e-4;
        });
        let paper = Identified::<f64>::paper();
        let press = |restore: Option<bool>| {
            let mortar = Identified::new(1.15 * paper.a(), 1.15 * paper.b()).unwrap();
            let mut plant = Rate::new(mortar);
            let dt = ad.params().config().dt;
            let x_contact = -2.0e-3;
            let (mut x, mut f, mut f_max) = (x_contact - 0.2e-3, 0.0, 0.0);
            let mut state = ad.initial_state();
            for tick in 0..20_000 {
                if tick == 1000 {
                    assert!(matches!(state.press.stage, Stage::Regulating(_)));
                    if let Some(strip) = restore {
                        // The hold position, NaN until a stop, goes as null and comes back.
                        assert!(state.press.x_hold.is_nan());
                        let mut saved = serde_json::to_value(state).unwrap();
                        assert!(saved["press"]["x_hold"].is_null());
                        if strip {
                            let estimator = saved["estimator"].as_object_mut().unwrap();
                            assert!(estimator.remove("target").is_some());
                        }
                        state = serde_json::from_value(saved).unwrap();
                        assert!(state.press.x_hold.is_nan());
                    }
                }
                let out = ad.step(&mut state, &Measurement { x, f_c: f, dt });
                x = out.command.x_ref;
                f = plant.step(x - x_contact, out.command.v_ref, dt);
                if f > f_max {
                    f_max = f;
                }
                if out.stage == Stage::Done {
                    return f_max;
                }
            }
            panic!("the press did not land");
        };
        let whole = press(None);
        assert!(whole > 7.0, "{whole}");
        assert_eq!(press(Some(false)).to_bits(), whole.to_bits());
        let without = press(Some(true));
        assert!((without - whole).abs() < 1e-6, "{without} against {whole}");
    }
}
