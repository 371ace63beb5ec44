//! The simulator's error type: what the CLI prints as one line before exiting non-zero, and
//! what Python raises.

use thiserror::Error;

/// A number as a person wants to read it in an error: plain when moderate, scientific when huge
/// or tiny (`1e308`, not three hundred digits).
#[derive(Debug, Clone, Copy)]
pub struct Shown(pub f64);

impl std::fmt::Display for Shown {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let x = self.0;
        if x == 0.0 || !x.is_finite() || (1e-4..1e6).contains(&x.abs()) {
            write!(f, "{x}")
        } else {
            write!(f, "{x:e}")
        }
    }
}

/// Why a simulation, a scenario or an output could not be produced.
#[derive(Debug, Error)]
pub enum SimError {
    /// A scenario value breaks a rule (sign, ordering, consistency with another value).
    #[error("invalid {field} = {}: {why}", Shown(*.value))]
    Scenario {
        /// The field, with its unit suffix as written in a scenario file or flag.
        field: &'static str,
        /// The value given.
        value: f64,
        /// What it must satisfy.
        why: &'static str,
    },
    /// A scenario value is outside the range a real press could have.
    #[error("{field} = {} is outside the plausible range [{low}, {high}]{unit}", Shown(*.value))]
    Implausible {
        /// The field, with its unit suffix.
        field: &'static str,
        /// The value given.
        value: f64,
        /// Lowest plausible value.
        low: f64,
        /// Highest plausible value.
        high: f64,
        /// The unit, with a leading space (or empty).
        unit: &'static str,
    },
    /// A name (method, plant, sweep) is not one trowel knows.
    #[error("unknown {what} `{given}` (known: {known})")]
    UnknownName {
        /// What kind of name.
        what: &'static str,
        /// The name given.
        given: String,
        /// The names trowel knows.
        known: &'static str,
    },
    /// A scenario or layout file could not be read.
    #[error("cannot read {}: {source}", path.display())]
    Io {
        /// The path.
        path: std::path::PathBuf,
        /// What the operating system said: its kind and error number.
        #[source]
        source: trowel_robot::IoError,
    },
    /// A scenario or layout file could not be parsed.
    #[error("{path}: {reason}")]
    Parse {
        /// The path (or `scenario` for in-memory input).
        path: String,
        /// What the parser said.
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
    /// The live view's WebSocket server could not start.
    #[error("cannot serve the live view on {addr}: {reason} (pass another --live HOST:PORT)")]
    Live {
        /// The address asked for.
        addr: String,
        /// Why.
        reason: String,
    },
    /// The caller asked a long run to stop (Ctrl-C, a callback).
    #[error("stopped on request")]
    Cancelled,
}

impl SimError {
    /// [`SimError::Io`] for `path`, carrying the operating system's error.
    pub fn read(path: &std::path::Path, e: std::io::Error) -> SimError {
        SimError::Io {
            path: path.to_path_buf(),
            source: e.into(),
        }
    }

    /// [`SimError::Output`] for `path`, with what the system or the writer said.
    pub fn output(path: &std::path::Path, reason: impl std::fmt::Display) -> SimError {
        SimError::Output {
            path: path.display().to_string(),
            reason: reason.to_string(),
        }
    }

    /// `path.partial`: where a streamed output (MCAP log, Parquet table) is written until it is
    /// finished and renamed, so a killed run never leaves a file that looks complete.
    pub fn partial_path(path: &std::path::Path) -> std::path::PathBuf {
        let mut partial = path.as_os_str().to_owned();
        partial.push(".partial");
        partial.into()
    }

    /// Whether the error is the caller's input (a scenario, a name, a range) rather than a
    /// failure to compute or to write: the bindings raise `ValueError` for these.
    pub fn is_bad_input(&self) -> bool {
        !matches!(
            self,
            SimError::Io { .. }
                | SimError::Output { .. }
                | SimError::Live { .. }
                | SimError::Cancelled
        ) && !matches!(self, SimError::Robot(e) if e.is_convergence_failure())
    }
}
