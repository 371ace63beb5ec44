//! The arm as a chain of capsules (one per link, between successive joint origins and out to the
//! tool) against axis-aligned boxes (basket, mortar tray, wall). Self-collision is not checked.

use crate::{forward_kinematics, frame_placement, Data, FrameId, Model, RobotError};
use nalgebra::Vector3;

/// An axis-aligned box in the base frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoxObstacle {
    /// Centre, m.
    pub center: Vector3<f64>,
    /// Half extents, m.
    pub half: Vector3<f64>,
}

impl BoxObstacle {
    /// Distance from point `p` to the box (0 inside).
    pub fn distance(&self, p: &Vector3<f64>) -> f64 {
        let d = (p - self.center).abs() - self.half;
        Vector3::new(d.x.max(0.0), d.y.max(0.0), d.z.max(0.0)).norm()
    }
}

/// Obstacles of a work cell.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Scene {
    /// The boxes.
    pub boxes: Vec<BoxObstacle>,
}

/// Capsules along the arm and the check against a scene.
#[derive(Debug, Clone)]
pub struct CollisionModel {
    /// Capsule radius per link (one per joint, plus the tool), m.
    pub radii: Vec<f64>,
    /// The tool-tip frame closing the last capsule.
    pub tool: FrameId,
    /// Extra clearance kept from every box, m.
    pub margin: f64,
    data: Data,
}

impl CollisionModel {
    /// Capsules of `radius` on every link and the tool (ending at frame `tool`).
    pub fn new(model: &Model, tool: FrameId, radius: f64, margin: f64) -> Self {
        Self {
            radii: vec![radius; model.nv() + 1],
            tool,
            margin,
            data: Data::new(model),
        }
    }

    /// The smallest clearance (m) between the arm's capsules at `q` and the scene's boxes;
    /// negative means a collision. Capsule axes are sampled at a spacing of half a radius.
    pub fn clearance(
        &mut self,
        model: &Model,
        scene: &Scene,
        q: &[f64],
    ) -> Result<f64, RobotError> {
        forward_kinematics(model, &mut self.data, q)?;
        let tip = frame_placement(model, &self.data, self.tool)?.translation;
        let mut best = f64::INFINITY;
        // Links: from joint i's origin to joint i+1's origin; the last one to the tool tip. The
        // base link (below joint 0) is the robot's own pedestal and is not checked.
        for i in 0..model.nv() {
            let a = self.data.kinematics.o_m_i[i].translation;
            let b = if i + 1 < model.nv() {
                self.data.kinematics.o_m_i[i + 1].translation
            } else {
                tip
            };
            let r = self.radii[i];
            let steps = (((b - a).norm() / (0.5 * r).max(1e-3)).ceil() as usize).max(1);
            for k in 0..=steps {
                let p = a + (b - a) * (k as f64 / steps as f64);
                for bx in &scene.boxes {
                    best = best.min(bx.distance(&p) - r - self.margin);
                }
            }
        }
        Ok(best)
    }

    /// Whether the arm at `q` is clear of every box.
    pub fn is_free(&mut self, model: &Model, scene: &Scene, q: &[f64]) -> Result<bool, RobotError> {
        Ok(self.clearance(model, scene, q)? > 0.0)
    }
}
