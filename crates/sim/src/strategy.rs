//! Building the core's strategies ([`AnyStrategy`], static dispatch in `trowel-fpc`) from a
//! simulator configuration and what the cell's calibration found.

use crate::calibration::Calibration;
use crate::config::SimConfig;
use crate::SimError;
use trowel_fpc::{
    Adaptive, AdaptiveConfig, AnyState, AnyStrategy, ConstantVelocity, Feedback,
    FeedforwardPlayback, PressParams,
};
use trowel_mortar::Identified;

pub use trowel_fpc::Method;

/// The method called `name`, or an error listing the known names.
pub fn method_named(name: &str) -> Result<Method, SimError> {
    Method::from_name(name).ok_or_else(|| SimError::UnknownName {
        what: "method",
        given: name.to_string(),
        known: Method::NAMES,
    })
}

/// A built strategy of any [`Method`] (the core's [`AnyStrategy`]), in f64.
pub type Strategy = AnyStrategy<f64>;

/// The state of a [`Strategy`].
pub type StrategyState = AnyState<f64>;

/// `method` aiming at desired peak force `f_d` (N) with `cfg`'s limits and mortar model and what
/// `calibration` found; the feedforward plan uses the nominal thickness. Fails with the reason
/// when F_d is outside what the parameters allow or the plan can reach.
pub fn build_strategy(
    cfg: &SimConfig,
    calibration: &Calibration,
    method: Method,
    f_d: f64,
) -> Result<Strategy, SimError> {
    let params: PressParams<f64> = cfg.press_params(f_d)?;
    let model = cfg.mortar().model;
    Ok(match method {
        Method::Constant => {
            Strategy::Constant(ConstantVelocity::new(params, cfg.constant_speed())?)
        }
        Method::Feedforward => Strategy::Feedforward(FeedforwardPlayback::nearest(
            params,
            &model,
            cfg.mortar().nominal_thickness,
            cfg.mortar().gap,
        )?),
        Method::Feedback => Strategy::Feedback(Feedback::new(params, model)),
        Method::Adaptive => {
            let (prior, adaptive) = adaptive_config(cfg, calibration);
            Strategy::Adaptive(Adaptive::new(params, prior, adaptive)?)
        }
    })
}

/// What the adaptive strategy is told: its prior law and its configuration. The prior is the
/// identified law, or, when the loading test found the batch stiffening, that law linearised at
/// the activation penetration, with the test's power shape beyond it. The rest: the load cell's
/// rate, filter and delay (the integrator knows its sensor chain) and its noise; the batch's
/// relaxation from the hold test of `calibration`; activation and abort debounced over one and
/// a half samples, so a single wild sample neither activates nor aborts.
pub fn adaptive_config(
    cfg: &SimConfig,
    calibration: &Calibration,
) -> (Identified<f64>, AdaptiveConfig<f64>) {
    let sensor = cfg.belief();
    let relaxation = calibration.relaxation;
    let model = cfg.mortar().model;
    // The power prior and its linearised law together, or neither: a prior law the model
    // refuses leaves the batch without its shape, not with a shape on the chord's law.
    let shaped = calibration
        .loading
        .and_then(|l| l.power_prior(model.a(), model.b(), cfg.press().f_activation))
        .and_then(|p| Identified::new(p.a, p.b).ok().map(|law| (p, law)));
    let (power, prior) = (shaped.map(|(p, _)| p), shaped.map_or(model, |(_, law)| law));
    let defaults = AdaptiveConfig::for_period(cfg.dt());
    let adaptive = AdaptiveConfig {
        stiffening: power.map_or(0.0, |p| p.stiffening),
        stiffening_exponent: power.map_or(defaults.stiffening_exponent, |p| p.exponent),
        stiffening_origin: power.map_or(0.0, |p| p.origin),
        noise: sensor.noise.max(0.01),
        sensor_delay: sensor.delay,
        sensor_filter_hz: sensor.filter_hz.unwrap_or(0.0),
        sensor_rate_hz: sensor.rate_hz,
        debounce: (1.5 / sensor.rate_hz).max(2e-3),
        relaxation_time: relaxation.map_or(0.0, |r| r.tau),
        relaxation_equilibrium: relaxation.map_or(1.0, |r| r.equilibrium),
        k_f: cfg.adaptive_k_f,
        memory: cfg.adaptive_memory,
        stiffening_correlation: cfg.adaptive_stiffening_correlation,
        ..defaults
    };
    (prior, adaptive)
}
