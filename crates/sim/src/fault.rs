//! Why a simulated press stopped short, typed end to end: the controller's own guard
//! ([`trowel_fpc::Fault`]) or the simulator's time limit. Serialised flat and tagged
//! (`{"source": "core", "kind": "over_force", "force": 9.2, "limit": 9.0}`), so a table, a log
//! or Python reads the kind and the numbers, not prose.

use serde::{Deserialize, Serialize};
use trowel_fpc::Fault;

/// A fault that stopped a press.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(tag = "source", rename_all = "snake_case")]
pub enum PressFault {
    /// The controller's guard stopped the press (`kind` is [`Fault::name`]).
    Core(Fault),
    /// The press had not ended when the scenario's `max_time_s` ran out.
    Timeout {
        /// The limit, s.
        max_time_s: f64,
    },
}

impl PressFault {
    /// The fault's name: [`Fault::name`] for the controller's, `timeout` for the simulator's.
    pub fn name(&self) -> &'static str {
        match self {
            PressFault::Core(f) => f.name(),
            PressFault::Timeout { .. } => "timeout",
        }
    }
}

impl std::fmt::Display for PressFault {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PressFault::Core(fault) => fault.fmt(f),
            PressFault::Timeout { max_time_s } => {
                write!(f, "press did not finish within {max_time_s} s")
            }
        }
    }
}

impl From<Fault> for PressFault {
    fn from(f: Fault) -> Self {
        PressFault::Core(f)
    }
}
