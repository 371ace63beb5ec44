//! The robot crate's error type: one variant per cause, naming the element at fault.

use thiserror::Error;

/// Why a model could not be built or a query could not be answered.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum RobotError {
    /// The file could not be read.
    #[error("cannot read URDF file `{path}`: {reason}")]
    Io {
        /// The path given.
        path: String,
        /// What the operating system said.
        reason: String,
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
    /// A link moved by a joint carries no mass (no inertial, or mass 0), so its dynamics are
    /// singular.
    #[error("link `{link}` moved by joint `{joint}` has no inertial (or zero mass)")]
    MissingInertial {
        /// The link.
        link: String,
        /// The joint moving it.
        joint: String,
    },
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
    /// A numerical routine failed.
    #[error("{0}")]
    Numerical(String),
}
