//! Joint friction τ_f = f_c sign(q̇) + f_v q̇ (Eq. 24).

use crate::check;
use crate::{Data, Model, RobotError};
use nalgebra::DVector;

/// Friction torques at velocities `v` into `data.dynamics.friction`. With `smoothing` > 0
/// (rad/s) the sign is replaced by tanh(q̇ / smoothing), which a stiff integrator needs; 0 gives
/// the exact sign used in identification.
pub fn friction<'a>(
    model: &Model,
    data: &'a mut Data,
    v: &[f64],
    smoothing: f64,
) -> Result<&'a DVector<f64>, RobotError> {
    check::dofs(model, data, "v", v)?;
    for (i, joint) in model.joints.iter().enumerate() {
        let s = if smoothing > 0.0 {
            (v[i] / smoothing).tanh()
        } else {
            sign(v[i])
        };
        data.dynamics.friction[i] = joint.friction.coulomb * s + joint.friction.viscous * v[i];
    }
    Ok(&data.dynamics.friction)
}

/// [`friction`] with smoothing > 0, and its slope ∂τ_f/∂q̇ = f_c sech²(q̇/ε)/ε + f_v per joint
/// into `slope` (length nv): what an integrator implicit in the friction linearises, from the
/// same tanh.
pub fn friction_linearised<'a>(
    model: &Model,
    data: &'a mut Data,
    v: &[f64],
    smoothing: f64,
    slope: &mut [f64],
) -> Result<&'a DVector<f64>, RobotError> {
    check::dofs(model, data, "v", v)?;
    check::dofs(model, data, "slope", slope)?;
    if !(smoothing > 0.0) {
        return Err(RobotError::BadArgument {
            what: "smoothing",
            value: smoothing,
            why: "the friction's slope needs smoothing > 0 rad/s",
        });
    }
    for (i, joint) in model.joints.iter().enumerate() {
        let t = (v[i] / smoothing).tanh();
        let (c, f) = (joint.friction.coulomb, joint.friction.viscous);
        data.dynamics.friction[i] = c * t + f * v[i];
        slope[i] = c * (1.0 - t * t) / smoothing + f;
    }
    Ok(&data.dynamics.friction)
}

/// sign(x) with sign(0) = 0, so a joint at rest carries no Coulomb term.
#[inline]
pub(crate) fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}
