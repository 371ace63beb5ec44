//! What the cell's own calibration experiments found, run explicitly and passed to the
//! strategies that use it. A configuration is plain data; an experiment is a call a campaign,
//! the CLI or Python makes once, so no simulation hides behind building a controller.

use crate::config::SimConfig;
use crate::hold_test::{hold_test, Relaxation};
use crate::loading_test::{loading_test, Loading};
use crate::SimError;
use serde::{Deserialize, Serialize};
use trowel_fpc::Method;

/// The results of the cell's calibration experiments that a controller may be given.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Calibration {
    /// The mortar batch's relaxation from the hold test ([`crate::hold_test`]); `None` when
    /// the test was not run or found no measurable relaxation.
    pub relaxation: Option<Relaxation>,
    /// The batch's loading curve from the same press ([`crate::loading_test`]); `None` when
    /// the test was not run or had too few readings to fit.
    #[serde(default)]
    pub loading: Option<Loading>,
}

impl Calibration {
    /// No experiment run: a strategy that would use one assumes none is needed (no relaxation).
    pub fn none() -> Self {
        Self::default()
    }

    /// Runs every calibration experiment of `cfg`'s cell on its load cell: the hold test of its
    /// mortar batch (30 simulated seconds) and the loading test of the same press.
    pub fn run(cfg: &SimConfig) -> Result<Self, SimError> {
        Ok(Self {
            relaxation: hold_test(cfg)?,
            loading: loading_test(cfg)?,
        })
    }

    /// [`Calibration::run`] when one of `methods` uses its results (the adaptive strategy),
    /// otherwise [`Calibration::none`], which is then exactly what those methods are given.
    pub fn for_methods(cfg: &SimConfig, methods: &[Method]) -> Result<Self, SimError> {
        if methods.iter().any(|m| m.uses_calibration()) {
            Self::run(cfg)
        } else {
            Ok(Self::none())
        }
    }
}
