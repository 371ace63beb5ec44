//! The immutable kinematic-tree model: joints in topological order, body inertias, frames.

use crate::spatial::{Inertia, Se3};
use crate::RobotError;
use nalgebra::{Matrix3, Vector3};

/// Index of a frame in [`Model::frames`].
pub type FrameId = usize;

/// How a joint moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the axis, within position limits.
    Revolute,
    /// Rotation about the axis without position limits.
    Continuous,
    /// Translation along the axis.
    Prismatic,
}

/// Position, velocity and effort limits of a joint (SI: rad or m, rad/s or m/s, N·m or N).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimits {
    /// Lowest position (−∞ for a continuous joint).
    pub lower: f64,
    /// Highest position (+∞ for a continuous joint).
    pub upper: f64,
    /// Largest speed magnitude (∞ when the URDF gives 0 or none).
    pub velocity: f64,
    /// Largest effort magnitude (∞ when the URDF gives 0 or none).
    pub effort: f64,
}

/// Coulomb and viscous friction of one joint (Eq. 24).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Friction {
    /// Coulomb coefficient f_c, N·m (URDF `friction`).
    pub coulomb: f64,
    /// Viscous coefficient f_v, N·m·s/rad (URDF `damping`).
    pub viscous: f64,
}

/// One degree of freedom: it moves body `index` relative to its parent body.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// URDF joint name.
    pub name: String,
    /// How it moves.
    pub kind: JointKind,
    /// Unit axis in the joint frame.
    pub axis: Vector3<f64>,
    /// Parent joint (its body), or `None` for the fixed base.
    pub parent: Option<usize>,
    /// Placement of the joint frame in the parent body frame at q = 0.
    pub placement: Se3,
    /// Limits.
    pub limits: JointLimits,
    /// Friction τ_f = f_c sign(q̇) + f_v q̇ (Eq. 24), from the URDF `<dynamics>` element.
    pub friction: Friction,
    /// Name of the URDF link this joint moves (the body's name).
    pub link: String,
}

impl Joint {
    /// The motion subspace S: the body twist per unit joint velocity, in the body frame.
    #[inline(always)]
    pub fn subspace(&self) -> crate::spatial::Motion {
        match self.kind {
            JointKind::Prismatic => crate::spatial::Motion {
                linear: self.axis,
                angular: Vector3::zeros(),
            },
            _ => crate::spatial::Motion {
                linear: Vector3::zeros(),
                angular: self.axis,
            },
        }
    }

    /// liMi = placement ∘ X_J(q). For a revolute joint about ±x, ±y or ±z (every joint of most
    /// arms) only two rotation columns mix, which is a third of a general 3×3 product.
    #[inline(always)]
    pub fn placement_at(&self, q: f64) -> Se3 {
        if self.kind != JointKind::Prismatic {
            if let Some((k, sign)) = self.aligned_axis() {
                let (s, c) = q.sin_cos();
                let s = s * sign;
                let r = &self.placement.rotation;
                let (i, j) = match k {
                    0 => (1, 2),
                    1 => (2, 0),
                    _ => (0, 1),
                };
                let (ci, cj) = (r.column(i).into_owned(), r.column(j).into_owned());
                let mut out = self.placement;
                out.rotation.set_column(i, &(ci * c + cj * s));
                out.rotation.set_column(j, &(cj * c - ci * s));
                return out;
            }
        }
        self.placement.compose(&self.transform(q))
    }

    /// The coordinate axis a revolute or continuous joint turns its body about when its placement
    /// carries no rotation, so that liMi's rotation is a rotation about that axis alone.
    #[inline(always)]
    pub(crate) fn turns_about_parent_axis(&self) -> Option<usize> {
        if self.kind == JointKind::Prismatic || self.placement.rotation != Matrix3::identity() {
            return None;
        }
        self.aligned_axis().map(|(k, _)| k)
    }

    /// Which base axis (0, 1, 2) the joint axis is, with its sign, if it is one exactly.
    #[inline(always)]
    pub(crate) fn aligned_axis(&self) -> Option<(usize, f64)> {
        let a = &self.axis;
        if a.x == 0.0 && a.y == 0.0 {
            Some((2, a.z.signum()))
        } else if a.x == 0.0 && a.z == 0.0 {
            Some((1, a.y.signum()))
        } else if a.y == 0.0 && a.z == 0.0 {
            Some((0, a.x.signum()))
        } else {
            None
        }
    }

    /// The joint's own motion X_J(q): rotation about or translation along the axis.
    #[inline(always)]
    pub fn transform(&self, q: f64) -> Se3 {
        match self.kind {
            JointKind::Prismatic => Se3::new(Matrix3::identity(), self.axis * q),
            _ => {
                let (s, c) = q.sin_cos();
                let a = &self.axis;
                let t = 1.0 - c;
                // Rodrigues' formula R = c I + s [a]× + (1 − c) a aᵀ.
                let r = Matrix3::new(
                    c + t * a.x * a.x,
                    t * a.x * a.y - s * a.z,
                    t * a.x * a.z + s * a.y,
                    t * a.x * a.y + s * a.z,
                    c + t * a.y * a.y,
                    t * a.y * a.z - s * a.x,
                    t * a.x * a.z - s * a.y,
                    t * a.y * a.z + s * a.x,
                    c + t * a.z * a.z,
                );
                Se3::new(r, Vector3::zeros())
            }
        }
    }
}

/// A named frame rigidly attached to a body (or to the fixed base).
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// Unique name: a link, a joint, or a tool frame added in code.
    pub name: String,
    /// The joint whose body carries it, or `None` for the fixed base.
    pub parent: Option<usize>,
    /// Placement in that body's frame.
    pub placement: Se3,
}

/// An immutable kinematic tree with a fixed base, built once (from URDF); algorithms write
/// into a separate [`crate::Data`].
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    /// Robot name.
    pub name: String,
    /// Joints in topological order: a joint's parent always comes before it.
    pub joints: Vec<Joint>,
    /// Inertia of each joint's body in its own frame (fixed-joint children merged in).
    pub inertias: Vec<Inertia>,
    /// Named frames.
    pub frames: Vec<Frame>,
    /// Gravity in the base frame, m/s² (default (0, 0, −9.81)).
    pub gravity: Vector3<f64>,
}

impl Model {
    /// Number of degrees of freedom (joint positions and velocities).
    #[inline]
    pub fn nv(&self) -> usize {
        self.joints.len()
    }

    /// Number of moving bodies (one per joint).
    #[inline]
    pub fn nbodies(&self) -> usize {
        self.inertias.len()
    }

    /// Number of dynamic parameters: the width of [`crate::joint_torque_regressor`] and the
    /// length of π, i.e. [`crate::PARAMS_PER_BODY`] inertial parameters per body, then Coulomb
    /// and viscous friction (f_c, f_v) per joint.
    #[inline]
    pub fn n_params(&self) -> usize {
        crate::PARAMS_PER_BODY * self.nbodies() + 2 * self.nv()
    }

    /// Total mass of the moving bodies, kg.
    pub fn total_mass(&self) -> f64 {
        self.inertias.iter().map(|i| i.mass).sum()
    }

    /// The id of the frame called `name`.
    pub fn frame_id(&self, name: &str) -> Result<FrameId, RobotError> {
        self.frames
            .iter()
            .position(|f| f.name == name)
            .ok_or_else(|| RobotError::UnknownFrame(name.to_string()))
    }

    /// Adds a frame `name` at `placement` relative to frame `parent` (a tool frame such as a
    /// load cell or a gripper tip) and returns its id.
    pub fn add_frame(
        &mut self,
        name: &str,
        parent: FrameId,
        placement: Se3,
    ) -> Result<FrameId, RobotError> {
        if self.frames.iter().any(|f| f.name == name) {
            return Err(RobotError::DuplicateFrame(name.to_string()));
        }
        let p = self
            .frames
            .get(parent)
            .ok_or_else(|| RobotError::UnknownFrame(format!("#{parent}")))?;
        let frame = Frame {
            name: name.to_string(),
            parent: p.parent,
            placement: p.placement.compose(&placement),
        };
        self.frames.push(frame);
        Ok(self.frames.len() - 1)
    }

    /// Rigidly attaches a payload (tool, brick) with `inertia` given in frame `at` to that
    /// frame's body, as a gripped brick becomes part of the last link.
    pub fn attach_payload(&mut self, at: FrameId, inertia: &Inertia) -> Result<(), RobotError> {
        let f = self
            .frames
            .get(at)
            .ok_or_else(|| RobotError::UnknownFrame(format!("#{at}")))?;
        if let Some(j) = f.parent {
            self.inertias[j] = self.inertias[j].add(&inertia.transformed(&f.placement));
        }
        Ok(())
    }

    /// Whether joint `j` is `i` or one of its ancestors (so it moves body `i`).
    #[inline]
    pub fn supports(&self, j: usize, i: usize) -> bool {
        let mut k = Some(i);
        while let Some(x) = k {
            if x == j {
                return true;
            }
            k = self.joints[x].parent;
        }
        false
    }

    /// The joint vector q (model order) of a named joint state, as a ROS `JointState` or a
    /// Pinocchio script gives one: every model joint must be named once; names the model does
    /// not have (a gripper's fingers, say) are ignored.
    pub fn q_from(&self, names: &[&str], values: &[f64]) -> Result<Vec<f64>, RobotError> {
        if names.len() != values.len() {
            return Err(RobotError::Dimension {
                what: "values (one per name)",
                got: values.len(),
                expected: names.len(),
            });
        }
        let mut q: Vec<Option<f64>> = vec![None; self.nv()];
        for (name, &value) in names.iter().zip(values) {
            if let Some(i) = self.joints.iter().position(|j| j.name == *name) {
                if q[i].replace(value).is_some() {
                    return Err(RobotError::DuplicateJoint(name.to_string()));
                }
            }
        }
        q.iter()
            .zip(&self.joints)
            .map(|(x, j)| x.ok_or_else(|| RobotError::UnknownJoint(j.name.clone())))
            .collect()
    }

    /// Lower and upper position limits as vectors.
    pub fn position_limits(&self) -> (Vec<f64>, Vec<f64>) {
        (
            self.joints.iter().map(|j| j.limits.lower).collect(),
            self.joints.iter().map(|j| j.limits.upper).collect(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn aligned_shortcut_equals_the_general_product() {
        let placement = Se3::from_rpy_xyz([0.3, -0.2, 0.9], [0.1, 0.2, 0.3]);
        for axis in [
            Vector3::x(),
            Vector3::y(),
            Vector3::z(),
            -Vector3::x(),
            -Vector3::z(),
            Vector3::new(0.0, 0.6, 0.8),
        ] {
            let j = Joint {
                name: "j".into(),
                kind: JointKind::Revolute,
                axis,
                parent: None,
                placement,
                limits: JointLimits {
                    lower: -1.0,
                    upper: 1.0,
                    velocity: 1.0,
                    effort: 1.0,
                },
                friction: Friction::default(),
                link: "l".into(),
            };
            for q in [-2.0, 0.0, 0.7, 3.0] {
                let fast = j.placement_at(q);
                let slow = placement.compose(&j.transform(q));
                assert!(
                    (fast.rotation - slow.rotation).amax() < 1e-15
                        && (fast.translation - slow.translation).amax() < 1e-15
                );
            }
        }
    }
}
