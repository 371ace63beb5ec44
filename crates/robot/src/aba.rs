//! The articulated-body algorithm: forward dynamics q̈ = M⁻¹ (τ − C q̇ − g) in O(n).

use crate::check;
use crate::spatial::{skew, Force, Motion, Se3};
use crate::{Data, Model, RobotError};
use nalgebra::{DVector, Matrix3, Matrix6, Vector3, Vector6};

/// Xᵀ I X for the motion transform X = [[Rᵀ, −Rᵀ[p]×], [0, Rᵀ]] of `li_m_i`: the articulated
/// inertia carried to the parent frame, by 3×3 blocks (a third of the work of two 6×6 products).
#[inline(always)]
fn to_parent(li_m_i: &Se3, ia: &Matrix6<f64>) -> Matrix6<f64> {
    let r = &li_m_i.rotation;
    let rt = r.transpose();
    let s = skew(&li_m_i.translation);
    let a: Matrix3<f64> = ia.fixed_view::<3, 3>(0, 0).into_owned();
    let b: Matrix3<f64> = ia.fixed_view::<3, 3>(0, 3).into_owned();
    let bt: Matrix3<f64> = ia.fixed_view::<3, 3>(3, 0).into_owned();
    let c: Matrix3<f64> = ia.fixed_view::<3, 3>(3, 3).into_owned();
    // Y = I X, then Xᵀ Y = [[R Y11, R Y12], [S R Y11 + R Y21, S R Y12 + R Y22]].
    let y11 = a * rt;
    let y21 = bt * rt;
    let y12 = b * rt - y11 * s;
    let y22 = c * rt - y21 * s;
    let (ry11, ry12) = (r * y11, r * y12);
    let mut out = Matrix6::zeros();
    out.fixed_view_mut::<3, 3>(0, 0).copy_from(&ry11);
    out.fixed_view_mut::<3, 3>(0, 3).copy_from(&ry12);
    out.fixed_view_mut::<3, 3>(3, 0)
        .copy_from(&(s * ry11 + r * y21));
    out.fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&(s * ry12 + r * y22));
    out
}

/// Forward dynamics q̈ = ABA(q, q̇, τ) (each length nv) into `data.aba.ddq`.
pub fn aba<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
) -> Result<&'a DVector<f64>, RobotError> {
    check::dofs(model, data, "q", q)?;
    check::dofs(model, data, "v", v)?;
    check::dofs(model, data, "tau", tau)?;
    for (i, joint) in model.joints.iter().enumerate() {
        data.kinematics.li_m_i[i] = joint.placement_at(q[i]);
    }
    aba_from_kinematics(model, data, v, tau)
}

/// Forward dynamics at the joint placements liMi of the last [`crate::forward_kinematics`]
/// (each of `v`, `tau` length nv) into `data.aba.ddq`: for a caller that also needs the
/// Jacobian or frame placements at the same q, so the kinematics pass runs once.
pub fn aba_from_kinematics<'a>(
    model: &Model,
    data: &'a mut Data,
    v: &[f64],
    tau: &[f64],
) -> Result<&'a DVector<f64>, RobotError> {
    check::dofs(model, data, "v", v)?;
    check::dofs(model, data, "tau", tau)?;
    let n = model.nv();
    let kin = &mut data.kinematics;
    let dynamics = &mut data.dynamics;
    let w = &mut data.aba;
    // Pass 1: twists, velocity-product accelerations, rigid inertias and bias forces.
    for (i, joint) in model.joints.iter().enumerate() {
        let li = kin.li_m_i[i];
        let s = joint.subspace();
        let vj = Motion {
            linear: s.linear * v[i],
            angular: s.angular * v[i],
        };
        let vi = match joint.parent {
            Some(p) => li.act_inv_motion(&dynamics.v[p]).add(&vj),
            None => vj,
        };
        dynamics.v[i] = vi;
        w.c[i] = vi.cross_motion(&vj);
        let inertia = &model.inertias[i];
        w.ia[i] = inertia.to_matrix();
        w.pa[i] = vi.cross_force(&inertia.mul_motion(&vi)).to_vector();
    }
    // Pass 2: articulated inertias and bias forces, leaves to base.
    for i in (0..n).rev() {
        let joint = &model.joints[i];
        let s = joint.subspace().to_vector();
        let u_vec = w.ia[i] * s;
        let d = s.dot(&u_vec);
        let u = tau[i] - s.dot(&w.pa[i]);
        w.u_vec[i] = u_vec;
        w.d[i] = d;
        w.u[i] = u;
        if let Some(p) = joint.parent {
            let ia = w.ia[i] - u_vec * (u_vec.transpose() / d);
            let pa = w.pa[i] + ia * w.c[i].to_vector() + u_vec * (u / d);
            let contribution = to_parent(&kin.li_m_i[i], &ia);
            w.ia[p] += contribution;
            let f = kin.li_m_i[i].act_force(&Force::from_vector(&pa));
            w.pa[p] += f.to_vector();
        }
    }
    // Pass 3: accelerations, base to leaves (the base accelerates at −g).
    let a0 = Motion {
        linear: -model.gravity,
        angular: Vector3::zeros(),
    };
    for (i, joint) in model.joints.iter().enumerate() {
        let li = &kin.li_m_i[i];
        let a_parent = match joint.parent {
            Some(p) => dynamics.a[p],
            None => a0,
        };
        let a_prime: Vector6<f64> = li.act_inv_motion(&a_parent).to_vector() + w.c[i].to_vector();
        let qdd = (w.u[i] - w.u_vec[i].dot(&a_prime)) / w.d[i];
        w.ddq[i] = qdd;
        let s = joint.subspace().to_vector();
        dynamics.a[i] = Motion::from_vector(&(a_prime + s * qdd));
    }
    Ok(&w.ddq)
}
