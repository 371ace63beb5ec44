//! The press strategies by name, and one static dispatch over them, so the simulator, the CLI
//! and the Python bindings build and step a strategy the same way.

use crate::calibration::Calibration;
use crate::config::SimConfig;
use crate::SimError;
use serde::{Deserialize, Serialize};
use trowel_fpc::{
    Adaptive, AdaptiveConfig, AdaptiveState, ConstantVelocity, Feedback, FeedforwardPlayback,
    Measurement, Output, PressParams, PressState, PressStrategy,
};
use trowel_mortar::Identified;

/// A press strategy, by the names the CLI and Python use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// Constant-velocity pressing (the 1 mm/s baseline of Sec. 3.5).
    Constant,
    /// Feedforward playback of the profile solved for the nominal thickness (Eq. 11-12).
    Feedforward,
    /// The paper's force-position feedback control (Table 1).
    Feedback,
    /// The same regulator on an online mortar estimate (trowel's adaptive strategy).
    Adaptive,
}

impl Method {
    /// Every method, in the order tables list them.
    pub const ALL: [Method; 4] = [
        Method::Constant,
        Method::Feedforward,
        Method::Feedback,
        Method::Adaptive,
    ];

    /// Whether the method aims at the desired peak force brick by brick (feedback), so a brick
    /// can be out of its reach; open-loop methods give what the mortar gives.
    pub fn regulates_force(self) -> bool {
        matches!(self, Method::Feedback | Method::Adaptive)
    }

    /// Whether the method is given the results of the cell's calibration experiments
    /// ([`Calibration`]): the adaptive strategy takes the hold test's relaxation.
    pub fn uses_calibration(self) -> bool {
        matches!(self, Method::Adaptive)
    }

    /// The name used in flags, files, logs and Python.
    pub fn name(self) -> &'static str {
        match self {
            Method::Constant => "constant",
            Method::Feedforward => "feedforward",
            Method::Feedback => "feedback",
            Method::Adaptive => "adaptive",
        }
    }
}

impl std::fmt::Display for Method {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Method {
    type Err = SimError;
    fn from_str(s: &str) -> Result<Self, SimError> {
        Method::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| SimError::UnknownName {
                what: "method",
                given: s.to_string(),
                known: "constant, feedforward, feedback, adaptive",
            })
    }
}

/// A built strategy of any [`Method`]: one enum, so a press loop is monomorphic and a caller
/// holds any strategy without boxing.
#[derive(Debug, Clone)]
pub enum Strategy {
    /// See [`Method::Constant`].
    Constant(ConstantVelocity<f64>),
    /// See [`Method::Feedforward`].
    Feedforward(FeedforwardPlayback<f64>),
    /// See [`Method::Feedback`].
    Feedback(Feedback<f64, Identified<f64>>),
    /// See [`Method::Adaptive`].
    Adaptive(Adaptive<f64>),
}

/// The state of a [`Strategy`]: the press, and the estimator when the strategy has one.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
// The estimator's state is a few hundred bytes held once per press; boxing it would cost an
// allocation per press and the `Copy` the pickling and reset paths rely on.
#[allow(clippy::large_enum_variant)]
pub enum StrategyState {
    /// Constant, feedforward and feedback carry only the press.
    Press(PressState<f64>),
    /// The adaptive strategy carries its estimator too.
    Adaptive(AdaptiveState<f64>),
}

impl AsRef<PressState<f64>> for StrategyState {
    fn as_ref(&self) -> &PressState<f64> {
        match self {
            StrategyState::Press(s) => s,
            StrategyState::Adaptive(s) => &s.press,
        }
    }
}

impl AsMut<PressState<f64>> for StrategyState {
    fn as_mut(&mut self) -> &mut PressState<f64> {
        match self {
            StrategyState::Press(s) => s,
            StrategyState::Adaptive(s) => &mut s.press,
        }
    }
}

impl Strategy {
    /// `method` aiming at desired peak force `f_d` (N) with `cfg`'s limits and mortar model and
    /// what `calibration` found; the feedforward plan uses the nominal thickness. Fails with the
    /// reason when F_d is outside what the parameters allow or the plan can reach.
    pub fn build(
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
            Method::Adaptive => Strategy::Adaptive(Adaptive::new(
                params,
                model,
                adaptive_config(cfg, calibration),
            )?),
        })
    }

    /// Which method this is.
    pub fn method(&self) -> Method {
        match self {
            Strategy::Constant(_) => Method::Constant,
            Strategy::Feedforward(_) => Method::Feedforward,
            Strategy::Feedback(_) => Method::Feedback,
            Strategy::Adaptive(_) => Method::Adaptive,
        }
    }
}

/// What the adaptive strategy is told: the load cell's rate, filter and delay (the integrator
/// knows its sensor chain) and its noise; the mortar batch's relaxation from the hold test of
/// `calibration`; activation and abort debounced over one and a half samples, so a single wild
/// sample neither activates nor aborts.
pub fn adaptive_config(cfg: &SimConfig, calibration: &Calibration) -> AdaptiveConfig<f64> {
    let sensor = cfg.sensor();
    let relaxation = calibration.relaxation;
    AdaptiveConfig {
        noise: sensor.effective_noise().max(0.01),
        sensor_delay: sensor.delay,
        sensor_filter_hz: sensor.filter_hz.unwrap_or(0.0),
        sensor_rate_hz: sensor.rate_hz,
        debounce: (1.5 / sensor.rate_hz).max(2e-3),
        relaxation_time: relaxation.map_or(0.0, |r| r.tau),
        relaxation_equilibrium: relaxation.map_or(1.0, |r| r.equilibrium),
        k_f: cfg.adaptive_k_f,
        memory: cfg.adaptive_memory,
        ..AdaptiveConfig::for_period(cfg.dt())
    }
}

impl PressStrategy<f64> for Strategy {
    type State = StrategyState;

    fn initial_state(&self) -> StrategyState {
        match self {
            Strategy::Constant(s) => StrategyState::Press(s.initial_state()),
            Strategy::Feedforward(s) => StrategyState::Press(s.initial_state()),
            Strategy::Feedback(s) => StrategyState::Press(s.initial_state()),
            Strategy::Adaptive(s) => StrategyState::Adaptive(s.initial_state()),
        }
    }

    fn step(&self, state: &mut StrategyState, m: &Measurement<f64>) -> Output<f64> {
        match (self, &mut *state) {
            (Strategy::Constant(s), StrategyState::Press(st)) => s.step(st, m),
            (Strategy::Feedforward(s), StrategyState::Press(st)) => s.step(st, m),
            (Strategy::Feedback(s), StrategyState::Press(st)) => s.step(st, m),
            (Strategy::Adaptive(s), StrategyState::Adaptive(st)) => s.step(st, m),
            // A state from another strategy: start this one's own press rather than guess.
            _ => {
                *state = self.initial_state();
                self.step(state, m)
            }
        }
    }

    fn params(&self) -> &PressParams<f64> {
        match self {
            Strategy::Constant(s) => s.params(),
            Strategy::Feedforward(s) => s.params(),
            Strategy::Feedback(s) => s.params(),
            Strategy::Adaptive(s) => s.params(),
        }
    }
}
