//! The two press plants. Both measure x along the press axis from the target (x_d = 0, first
//! contact at −(thickness − gap)) and press the brick's own mortar law (identified,
//! Hunt-Crossley or relaxing) through the gripper ([`Contact`]).

mod arm;
mod axis;
mod contact;

pub use arm::{target_pose, ArmPlant, FRICTION_SMOOTHING, JOINT_BANDWIDTHS};
pub use axis::AxisPlant;
pub use contact::{Contact, MortarState, PlantMortar};

/// Gravity along the press axis (pointing down), m/s².
pub const G_ALONG_AXIS: f64 = 9.81;

/// The plant's state after a tick.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PlantState {
    /// Tool position on the press axis, m: what the robot's kinematics report.
    pub x: f64,
    /// Brick position on the press axis, m: behind the tool by the gripper's deflection.
    pub x_brick: f64,
    /// Tool velocity on the press axis, m/s.
    pub v: f64,
    /// Tool acceleration on the press axis, m/s².
    pub a: f64,
    /// True contact force, N.
    pub f_contact: f64,
}
