//! Recursive Newton-Euler inverse dynamics (Eq. 23): τ = M(q) q̈ + C(q, q̇) q̇ + g(q).

use crate::check;
use crate::spatial::{Force, Motion};
use crate::{Data, Model, RobotError};
use nalgebra::{DVector, Vector3};

/// The forward pass shared by RNEA and the regressor: body twists and accelerations in body
/// frames, with gravity entering as a base acceleration −g. `None` stands for a zero vector.
#[inline]
pub(crate) fn forward_pass(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: Option<&[f64]>,
    a: Option<&[f64]>,
    with_gravity: bool,
) {
    let kin = &mut data.kinematics;
    let dynamics = &mut data.dynamics;
    let a0 = Motion {
        linear: if with_gravity {
            -model.gravity
        } else {
            Vector3::zeros()
        },
        angular: Vector3::zeros(),
    };
    for (i, joint) in model.joints.iter().enumerate() {
        let li = joint.placement_at(q[i]);
        kin.li_m_i[i] = li;
        let s = joint.subspace();
        let qd = v.map_or(0.0, |v| v[i]);
        let qdd = a.map_or(0.0, |a| a[i]);
        let vj = Motion {
            linear: s.linear * qd,
            angular: s.angular * qd,
        };
        let (v_parent, a_parent) = match joint.parent {
            Some(p) => (dynamics.v[p], dynamics.a[p]),
            None => (Motion::zero(), a0),
        };
        let vi = li.act_inv_motion(&v_parent).add(&vj);
        let ai = li
            .act_inv_motion(&a_parent)
            .add(&Motion {
                linear: s.linear * qdd,
                angular: s.angular * qdd,
            })
            .add(&vi.cross_motion(&vj));
        dynamics.v[i] = vi;
        dynamics.a[i] = ai;
    }
}

/// Backward pass: body forces f_i = I a + v ×* I v − f_ext,i accumulated toward the base;
/// τ_i = Sᵀ f_i into `data.dynamics.tau`.
#[inline]
fn backward_pass(model: &Model, data: &mut Data, f_ext: Option<&[Force]>) {
    let dynamics = &mut data.dynamics;
    for (i, inertia) in model.inertias.iter().enumerate() {
        let vi = dynamics.v[i];
        let h = inertia.mul_motion(&vi);
        let f = inertia.mul_motion(&dynamics.a[i]);
        let vxh = vi.cross_force(&h);
        let mut fi = Force {
            linear: f.linear + vxh.linear,
            angular: f.angular + vxh.angular,
        };
        if let Some(ext) = f_ext {
            fi.linear -= ext[i].linear;
            fi.angular -= ext[i].angular;
        }
        dynamics.f[i] = fi;
    }
    for i in (0..model.nv()).rev() {
        let joint = &model.joints[i];
        dynamics.tau[i] = dynamics.f[i].dot(&joint.subspace());
        if let Some(p) = joint.parent {
            let fp = data.kinematics.li_m_i[i].act_force(&dynamics.f[i]);
            dynamics.f[p].linear += fp.linear;
            dynamics.f[p].angular += fp.angular;
        }
    }
}

/// Inverse dynamics τ = RNEA(q, q̇, q̈) (each length nv) into `data.dynamics.tau`.
pub fn rnea<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
) -> Result<&'a DVector<f64>, RobotError> {
    check::dofs(model, data, "q", q)?;
    check::dofs(model, data, "v", v)?;
    check::dofs(model, data, "a", a)?;
    forward_pass(model, data, q, Some(v), Some(a), true);
    backward_pass(model, data, None);
    Ok(&data.dynamics.tau)
}

/// C(q, q̇) q̇ + g(q) = RNEA(q, q̇, 0), into `data.dynamics.nle`.
pub fn nonlinear_effects<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
) -> Result<&'a DVector<f64>, RobotError> {
    check::dofs(model, data, "q", q)?;
    check::dofs(model, data, "v", v)?;
    forward_pass(model, data, q, Some(v), None, true);
    backward_pass(model, data, None);
    data.dynamics.nle.copy_from(&data.dynamics.tau);
    Ok(&data.dynamics.nle)
}

/// Gravity torques g(q) = RNEA(q, 0, 0), into `data.dynamics.gravity`.
pub fn gravity<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
) -> Result<&'a DVector<f64>, RobotError> {
    check::dofs(model, data, "q", q)?;
    forward_pass(model, data, q, None, None, true);
    backward_pass(model, data, None);
    data.dynamics.gravity.copy_from(&data.dynamics.tau);
    Ok(&data.dynamics.gravity)
}

/// Inverse dynamics with external body forces `f_ext` (one per body, in body frames):
/// τ = M q̈ + C q̇ + g − Σ Jᵢᵀ f_ext,i, into `data.dynamics.tau`. The torque feedforward
/// τ_ff = τ_r + Jᵀ F_e of Eq. (27) is this with the contact wrench as f_ext.
pub fn rnea_with_external<'a>(
    model: &Model,
    data: &'a mut Data,
    (q, v, a): (&[f64], &[f64], &[f64]),
    f_ext: &[Force],
) -> Result<&'a DVector<f64>, RobotError> {
    check::dofs(model, data, "q", q)?;
    check::dofs(model, data, "v", v)?;
    check::dofs(model, data, "a", a)?;
    if f_ext.len() != model.nbodies() {
        return Err(RobotError::Dimension {
            what: "f_ext",
            got: f_ext.len(),
            expected: model.nbodies(),
        });
    }
    forward_pass(model, data, q, Some(v), Some(a), true);
    backward_pass(model, data, Some(f_ext));
    Ok(&data.dynamics.tau)
}
