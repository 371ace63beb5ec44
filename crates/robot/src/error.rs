//! The robot crate's error type: one variant per cause, naming the element at fault.

use std::path::PathBuf;
use std::sync::Arc;
use thiserror::Error;

/// What the operating system said when a file could not be read: the `std::io::Error` itself
/// (its [`std::io::ErrorKind`] and OS error number), shared so the errors that carry it stay
/// `Clone`, and compared by kind and message.
#[derive(Debug, Clone)]
pub struct IoError(Arc<std::io::Error>);

impl IoError {
    /// The kind of failure (`NotFound`, `PermissionDenied`, …): what callers branch on.
    pub fn kind(&self) -> std::io::ErrorKind {
        self.0.kind()
    }

    /// The operating system's error number, when it gave one (errno).
    pub fn raw_os_error(&self) -> Option<i32> {
        self.0.raw_os_error()
    }
}

impl From<std::io::Error> for IoError {
    fn from(e: std::io::Error) -> Self {
        IoError(Arc::new(e))
    }
}

impl PartialEq for IoError {
    fn eq(&self, other: &Self) -> bool {
        self.kind() == other.kind() && self.0.to_string() == other.0.to_string()
    }
}

impl std::fmt::Display for IoError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.0.fmt(f)
    }
}

impl std::error::Error for IoError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        Some(&*self.0)
    }
}

/// Why a model could not be built or a query could not be answered.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum RobotError {
    /// The file could not be read.
    #[error("cannot read URDF file `{}`: {source}", path.display())]
    Io {
        /// The path given.
        path: PathBuf,
        /// What the operating system said.
        #[source]
        source: IoError,
    },
    /// The XML is not a URDF robot.
    #[error("invalid URDF: {0}")]
    Parse(String),
    /// Two links share a name.
    #[error("link `{0}` is defined twice")]
    DuplicateLink(String),
    /// Two joints share a name.
    #[error("joint `{0}` is defined twice")]
    DuplicateJoint(String),
    /// A joint names a link that does not exist.
    #[error("joint `{joint}` refers to unknown link `{link}`")]
    UnknownLink {
        /// The joint.
        joint: String,
        /// The missing link.
        link: String,
    },
    /// A link is the child of more than one joint, or the joints form a cycle.
    #[error("link `{0}` closes a kinematic loop (it is reached by more than one joint)")]
    Loop(String),
    /// More than one link has no parent joint, or none has.
    #[error("the URDF must have exactly one root link, found {0:?}")]
    Roots(Vec<String>),
    /// A joint type trowel does not model.
    #[error("joint `{joint}` has unsupported type `{kind}` (supported: revolute, continuous, prismatic, fixed)")]
    UnsupportedJoint {
        /// The joint.
        joint: String,
        /// Its URDF type.
        kind: String,
    },
    /// A joint's axis is zero or not finite.
    #[error("joint `{0}` has a zero or non-finite axis")]
    BadAxis(String),
    /// A joint's limits are inconsistent.
    #[error("joint `{joint}` has lower limit {lower} above upper limit {upper}")]
    BadLimits {
        /// The joint.
        joint: String,
        /// Lower position limit.
        lower: f64,
        /// Upper position limit.
        upper: f64,
    },
    /// A link's mass is negative or not finite.
    #[error("link `{link}` has non-positive or non-finite mass {mass}")]
    NonPositiveMass {
        /// The link.
        link: String,
        /// Its mass, kg.
        mass: f64,
    },
    /// A link's inertia is not that of a real body.
    #[error("link `{link}` has a non-physical inertia ({why})")]
    NonPhysicalInertia {
        /// The link.
        link: String,
        /// Which condition failed.
        why: &'static str,
    },
    /// A link moved by a joint carries no mass, and neither does anything it carries, so its
    /// dynamics are singular.
    #[error("link `{link}` moved by joint `{joint}` carries no mass (no inertial, or mass 0, in its whole subtree)")]
    MissingInertial {
        /// The link.
        link: String,
        /// The joint moving it.
        joint: String,
    },
    /// A joint of the model is missing from a named joint state.
    #[error("joint `{0}` of the model is not among the names given")]
    UnknownJoint(String),
    /// No frame has that name.
    #[error("no frame named `{0}`")]
    UnknownFrame(String),
    /// A frame with that name exists already.
    #[error("a frame named `{0}` exists already")]
    DuplicateFrame(String),
    /// An argument had the wrong length.
    #[error("`{what}` has length {got}, expected {expected}")]
    Dimension {
        /// The argument.
        what: &'static str,
        /// Its length.
        got: usize,
        /// The length expected.
        expected: usize,
    },
    /// A name a routine does not know, with the names it does.
    #[error("unknown {what} `{name}` (known: {})", known.join(", "))]
    UnknownName {
        /// What kind of name it is.
        what: &'static str,
        /// The name given.
        name: String,
        /// Every name accepted.
        known: &'static [&'static str],
    },
    /// What was asked for needs a cargo feature this build was compiled without.
    #[error(
        "{what} needs trowel-robot's `{feature}` feature, which this build was compiled without"
    )]
    MissingFeature {
        /// What was asked for.
        what: &'static str,
        /// The cargo feature of trowel-robot that provides it.
        feature: &'static str,
    },
    /// Matrices that must agree in shape do not.
    #[error("`{what}` has shape {got:?}, expected {expected:?}")]
    Shape {
        /// The argument, and what it must match.
        what: &'static str,
        /// Its (rows, columns).
        got: (usize, usize),
        /// The (rows, columns) expected.
        expected: (usize, usize),
    },
    /// An index is past the end of what it indexes.
    #[error("`{what}` {index} is out of range: it must be below {len}")]
    OutOfRange {
        /// What the index is.
        what: &'static str,
        /// The index given.
        index: usize,
        /// How many there are.
        len: usize,
    },
    /// A setting or argument is outside what the routine accepts.
    #[error("invalid {what} = {value}: {why}")]
    BadArgument {
        /// The argument or setting.
        what: &'static str,
        /// Its value (the offending entry, or the count).
        value: f64,
        /// What it must satisfy.
        why: &'static str,
    },
    /// Too little data for the routine.
    #[error("{what}: {got} given, at least {needed} needed")]
    TooFewSamples {
        /// What is counted.
        what: &'static str,
        /// How many were given.
        got: usize,
        /// How many are needed.
        needed: usize,
    },
    /// An iterative routine stopped at its cap without meeting its tolerance.
    #[error("{what} did not converge within {iterations} iterations (residual {residual:.3e})")]
    NotConverged {
        /// The routine and what it was after.
        what: &'static str,
        /// The cap it ran into.
        iterations: usize,
        /// The residual it stopped at.
        residual: f64,
    },
    /// A matrix that must be invertible is singular.
    #[error("{0} is singular")]
    Singular(&'static str),
    /// A planning start or goal is itself in collision.
    #[error("the {0} configuration collides with the scene")]
    InCollision(&'static str),
    /// The planner found no collision-free path.
    #[error("no collision-free path found in {iterations} iterations")]
    NoPath {
        /// The iteration cap.
        iterations: usize,
    },
    /// Smoothing could not keep the path clear of the obstacles.
    #[error("could not smooth the path without touching an obstacle after {rounds} refinements")]
    SmoothingFailed {
        /// Densification rounds tried.
        rounds: usize,
    },
    /// A path cannot be followed within the joint limits.
    #[error("the path cannot be followed within the velocity and acceleration limits at s = {s:.4} ({why})")]
    Infeasible {
        /// Path parameter where it fails.
        s: f64,
        /// What fails there.
        why: &'static str,
    },
    /// An external solver gave up.
    #[error("{solver} failed: {status}")]
    Solver {
        /// The solver.
        solver: &'static str,
        /// Its status or message.
        status: String,
    },
}

impl RobotError {
    /// Whether a routine failed to find an answer (no convergence, no path, a solver gave up),
    /// as opposed to being given bad input: the bindings raise `RuntimeError` for these.
    pub fn is_convergence_failure(&self) -> bool {
        matches!(
            self,
            RobotError::NotConverged { .. }
                | RobotError::NoPath { .. }
                | RobotError::SmoothingFailed { .. }
                | RobotError::Solver { .. }
                | RobotError::Singular(_)
                | RobotError::Infeasible { .. }
        )
    }
}
