//! The simulator's error type: what the CLI prints as one line before exiting non-zero.

use thiserror::Error;

/// Why a simulation, a scenario or an output could not be produced.
#[derive(Debug, Error)]
pub enum SimError {
    /// A scenario value is out of range.
    #[error("invalid {field} = {value}: {why}")]
    Scenario {
        /// The field, with its unit suffix as written in a scenario file or flag.
        field: &'static str,
        /// The value given.
        value: f64,
        /// What it must satisfy.
        why: &'static str,
    },
    /// A scenario file could not be read or parsed.
    #[error("scenario file {path}: {reason}")]
    ScenarioFile {
        /// The path.
        path: String,
        /// What went wrong.
        reason: String,
    },
    /// Controller parameters were rejected.
    #[error("{0}")]
    Params(#[from] trowel_fpc::ParamError),
    /// A profile could not be planned.
    #[error("{0}")]
    Profile(#[from] trowel_profile::ProfileError),
    /// A mortar model was rejected.
    #[error("{0}")]
    Mortar(#[from] trowel_mortar::ModelError),
    /// The robot model failed.
    #[error("{0}")]
    Robot(#[from] trowel_robot::RobotError),
    /// An output could not be written.
    #[error("cannot write {path}: {reason}")]
    Output {
        /// The path.
        path: String,
        /// What the system said.
        reason: String,
    },
}
