//! The press strategies by name, and one static dispatch over them, so the simulator, the CLI
//! and the Python bindings build and step a strategy the same way.

use crate::config::SimConfig;
use crate::SimError;
use serde::{Deserialize, Serialize};
use trowel_fpc::{
    ConstantVelocity, Feedback, FeedforwardPlayback, Measurement, Output, PressParams, PressState,
    PressStrategy,
};
use trowel_mortar::Identified;

/// A press strategy, by the names the CLI and Python use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[cfg_attr(feature = "mcap", derive(schemars::JsonSchema))]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// Constant-velocity pressing (the 1 mm/s baseline of Sec. 3.5).
    Constant,
    /// Feedforward playback of the profile solved for the nominal thickness (Eq. 11-12).
    Feedforward,
    /// The paper's force-position feedback control (Table 1).
    Feedback,
}

impl Method {
    /// Every method, in the order tables list them.
    pub const ALL: [Method; 3] = [Method::Constant, Method::Feedforward, Method::Feedback];

    /// The name used in flags, files, logs and Python.
    pub fn name(self) -> &'static str {
        match self {
            Method::Constant => "constant",
            Method::Feedforward => "feedforward",
            Method::Feedback => "feedback",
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
                known: "constant, feedforward, feedback",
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
}

impl Strategy {
    /// `method` aiming at desired peak force `f_d` (N) with `cfg`'s limits and mortar model;
    /// the feedforward plan uses the nominal thickness. Fails with the reason when F_d is
    /// outside what the parameters allow or the plan can reach.
    pub fn build(cfg: &SimConfig, method: Method, f_d: f64) -> Result<Strategy, SimError> {
        let params: PressParams<f64> = cfg.press_params(f_d)?;
        let model = cfg.mortar().model;
        Ok(match method {
            Method::Constant => {
                Strategy::Constant(ConstantVelocity::new(params, cfg.constant_speed())?)
            }
            Method::Feedforward => Strategy::Feedforward(FeedforwardPlayback::new(
                params,
                &model,
                cfg.mortar().nominal_thickness,
                cfg.mortar().gap,
            )?),
            Method::Feedback => Strategy::Feedback(Feedback::new(params, model)),
        })
    }

    /// Which method this is.
    pub fn method(&self) -> Method {
        match self {
            Strategy::Constant(_) => Method::Constant,
            Strategy::Feedforward(_) => Method::Feedforward,
            Strategy::Feedback(_) => Method::Feedback,
        }
    }
}

impl PressStrategy<f64> for Strategy {
    fn initial_state(&self) -> PressState<f64> {
        match self {
            Strategy::Constant(s) => s.initial_state(),
            Strategy::Feedforward(s) => s.initial_state(),
            Strategy::Feedback(s) => s.initial_state(),
        }
    }

    fn step(&self, state: &mut PressState<f64>, m: &Measurement<f64>) -> Output<f64> {
        match self {
            Strategy::Constant(s) => s.step(state, m),
            Strategy::Feedforward(s) => s.step(state, m),
            Strategy::Feedback(s) => s.step(state, m),
        }
    }

    fn params(&self) -> &PressParams<f64> {
        match self {
            Strategy::Constant(s) => s.params(),
            Strategy::Feedforward(s) => s.params(),
            Strategy::Feedback(s) => s.params(),
        }
    }
}
