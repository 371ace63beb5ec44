//! Forward kinematics, frame placements and frame Jacobians.

use crate::check;
use crate::model::{FrameId, JointKind};
use crate::spatial::Se3;
use crate::{Data, Model, RobotError};
use nalgebra::{Dyn, OMatrix, U6};

/// In which axes a frame Jacobian expresses the frame's velocity.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JacobianFrame {
    /// The frame's own axes (body Jacobian).
    Local,
    /// Base axes, linear velocity of the frame origin (Pinocchio's LOCAL_WORLD_ALIGNED, what
    /// Cartesian control and Jᵀ F use).
    World,
}

/// Computes liMi and oMi for every body at `q` (length nv) into `data.kinematics`.
pub fn forward_kinematics(model: &Model, data: &mut Data, q: &[f64]) -> Result<(), RobotError> {
    check::dofs(model, data, "q", q)?;
    let kin = &mut data.kinematics;
    for (i, joint) in model.joints.iter().enumerate() {
        let li = joint.placement_at(q[i]);
        kin.o_m_i[i] = match joint.parent {
            Some(p) => kin.o_m_i[p].compose(&li),
            None => li,
        };
        kin.li_m_i[i] = li;
    }
    Ok(())
}

/// Writes every frame's placement oMf into `data.kinematics.o_m_f` from the last
/// [`forward_kinematics`].
pub fn update_frame_placements(model: &Model, data: &mut Data) {
    for (k, f) in model.frames.iter().enumerate() {
        data.kinematics.o_m_f[k] = match f.parent {
            Some(j) => data.kinematics.o_m_i[j].compose(&f.placement),
            None => f.placement,
        };
    }
}

/// Placement of frame `frame` in the base, from the last [`forward_kinematics`].
pub fn frame_placement(model: &Model, data: &Data, frame: FrameId) -> Result<Se3, RobotError> {
    check::frame(model, frame)?;
    let f = &model.frames[frame];
    Ok(match f.parent {
        Some(j) => data.kinematics.o_m_i[j].compose(&f.placement),
        None => f.placement,
    })
}

/// The 6 × nv Jacobian of frame `frame` at `q`, rows [linear; angular], in `axes`; runs
/// forward kinematics and stores the result in `data.kinematics.jacobian`.
pub fn frame_jacobian<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    frame: FrameId,
    axes: JacobianFrame,
) -> Result<&'a OMatrix<f64, U6, Dyn>, RobotError> {
    check::frame(model, frame)?;
    forward_kinematics(model, data, q)?;
    frame_jacobian_from_kinematics(model, data, frame, axes)
}

/// The 6 × nv Jacobian of frame `frame` at the configuration of the last
/// [`forward_kinematics`] (Pinocchio's `getFrameJacobian`), into `data.kinematics.jacobian`:
/// for a caller that also needs the placements, so the kinematics pass runs once.
pub fn frame_jacobian_from_kinematics<'a>(
    model: &Model,
    data: &'a mut Data,
    frame: FrameId,
    axes: JacobianFrame,
) -> Result<&'a OMatrix<f64, U6, Dyn>, RobotError> {
    let o_m_f = frame_placement(model, data, frame)?;
    let kin = &mut data.kinematics;
    kin.jacobian.as_mut_slice().fill(0.0);
    let mut next = model.frames[frame].parent;
    while let Some(j) = next {
        let joint = &model.joints[j];
        let o_m_j = &kin.o_m_i[j];
        let axis = o_m_j.rotation * joint.axis;
        let (lin, ang) = match joint.kind {
            JointKind::Prismatic => (axis, nalgebra::Vector3::zeros()),
            _ => (axis.cross(&(o_m_f.translation - o_m_j.translation)), axis),
        };
        let (lin, ang) = match axes {
            JacobianFrame::World => (lin, ang),
            JacobianFrame::Local => (
                o_m_f.rotation.transpose() * lin,
                o_m_f.rotation.transpose() * ang,
            ),
        };
        kin.jacobian.fixed_view_mut::<3, 1>(0, j).copy_from(&lin);
        kin.jacobian.fixed_view_mut::<3, 1>(3, j).copy_from(&ang);
        next = joint.parent;
    }
    Ok(&kin.jacobian)
}
