//! `[run]`: which plant, the seed and the longest press.

use super::check::{range, rule};
use crate::config::PlantKind;
use crate::plausible::TIME_S;
use crate::SimError;
use serde::{Deserialize, Serialize};
use trowel_fpc::axis::AxisScenario;

/// The run (defaults: the arm plant, seed 1, the axis scenario's longest press).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RunSection {
    /// Which plant (default arm; `axis` for the 1-D plant of Fig. 9).
    pub plant: PlantKind,
    /// Seed of every random draw (default 1).
    pub seed: u64,
    /// Longest press, s (default 30).
    pub max_time_s: f64,
}

impl Default for RunSection {
    fn default() -> Self {
        Self {
            plant: PlantKind::Arm,
            seed: 1,
            max_time_s: AxisScenario::<f64>::paper().max_time,
        }
    }
}

impl RunSection {
    /// The longest press, s, validated.
    pub fn max_time(&self) -> Result<f64, SimError> {
        let max_time = range("run.max_time_s", self.max_time_s, TIME_S, " s")?;
        rule(
            "run.max_time_s",
            max_time,
            max_time > 0.0,
            "must be positive",
        )?;
        Ok(max_time)
    }
}
