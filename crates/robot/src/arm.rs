//! The shipped 6-DOF arm of the paper's robot class (see `assets/arm6.urdf` for what it is
//! modelled after) and the brick payload of Sec. 3.3.

use crate::spatial::{Inertia, Se3};
use crate::{FrameId, Model, RobotError};
use nalgebra::{Matrix3, Vector3};

/// The arm's URDF text.
pub const URDF: &str = include_str!("../assets/arm6.urdf");

/// A configuration near the press pose in front of the base: shoulder and elbow bent so the
/// tool points down. IK for presses and wall building starts here.
pub const Q_PRESS: [f64; 6] = [0.0, 0.7, 1.5, 0.0, 0.94, 0.0];

/// The wrist joint (joint 5) whose rotation tilts the tool for the load cell's static payload
/// calibration.
pub const TILT_JOINT: usize = 4;

/// Capsule radii of the arm's links for collision checks, m: shoulder to wrist, then the thin
/// gripper segment that carries the brick (one per joint plus the tool).
pub const CAPSULE_RADII: [f64; 7] = [0.06, 0.05, 0.045, 0.035, 0.035, 0.02, 0.02];

/// Mass of the gripper below the load cell, kg (the URDF's `gripper` link; a test keeps the two
/// equal).
pub const GRIPPER_MASS: f64 = 0.55;

/// Mass below the load cell while it holds a paper brick: gripper and brick, kg.
pub fn payload_below_cell() -> f64 {
    GRIPPER_MASS + Brick::paper().mass
}

/// A 1:6-scale acrylic brick (Sec. 3.3) of a 240 × 115 × 53 mm Chinese standard brick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Brick {
    /// Edge lengths (x, y, z), m.
    pub size: Vector3<f64>,
    /// Mass, kg.
    pub mass: f64,
}

impl Brick {
    /// 40 × 19.2 × 8.8 mm of acrylic (1190 kg/m³).
    pub fn paper() -> Self {
        let size = Vector3::new(0.240 / 6.0, 0.115 / 6.0, 0.053 / 6.0);
        Self {
            size,
            mass: 1190.0 * size.x * size.y * size.z,
        }
    }

    /// Its inertia about its centre (a solid box).
    pub fn inertia(&self) -> Inertia {
        let (x, y, z) = (self.size.x, self.size.y, self.size.z);
        let k = self.mass / 12.0;
        Inertia::from_com(
            self.mass,
            Vector3::zeros(),
            Matrix3::from_diagonal(&Vector3::new(
                k * (y * y + z * z),
                k * (x * x + z * z),
                k * (x * x + y * y),
            )),
        )
    }
}

/// The arm with its tool frames: `load_cell`, `gripper_tip` (from the URDF) and `brick_centre`
/// (half a brick below the tip, along the tool z axis that is also the press axis). The URDF is
/// parsed once per process and the model cloned after that: parsing took 0.37 ms, 2 % of an arm
/// press, which builds its plant from this model (docs/BENCHMARKS.md).
pub fn model() -> Result<Model, RobotError> {
    static PARSED: std::sync::OnceLock<Model> = std::sync::OnceLock::new();
    if let Some(m) = PARSED.get() {
        return Ok(m.clone());
    }
    let m = parse()?;
    Ok(PARSED.get_or_init(|| m).clone())
}

fn parse() -> Result<Model, RobotError> {
    let mut m = Model::from_urdf_str(URDF)?;
    let tip = m.frame_id("gripper_tip")?;
    let half = Brick::paper().size.z / 2.0;
    m.add_frame(
        "brick_centre",
        tip,
        Se3::new(Matrix3::identity(), Vector3::new(0.0, 0.0, half)),
    )?;
    Ok(m)
}

/// The arm holding a paper brick: its mass and inertia join the last body.
pub fn model_with_brick() -> Result<(Model, FrameId), RobotError> {
    let mut m = model()?;
    let brick = m.frame_id("brick_centre")?;
    m.attach_payload(brick, &Brick::paper().inertia())?;
    Ok((m, brick))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_gripper_mass_is_the_urdfs() {
        let robot = urdf_rs::read_from_string(URDF).unwrap();
        let gripper = robot.links.iter().find(|l| l.name == "gripper").unwrap();
        assert_eq!(gripper.inertial.mass.value, GRIPPER_MASS);
        assert_eq!(Q_PRESS.len(), model().unwrap().nv());
        assert_eq!(CAPSULE_RADII.len(), model().unwrap().nv() + 1);
    }
}
