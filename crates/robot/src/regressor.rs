//! The joint-torque regressor (Eq. 25): τ = W(q, q̇, q̈) π with π the 10 standard inertial
//! parameters of every body followed by (f_c, f_v) of every joint.

use crate::check;
use crate::friction::sign;
use crate::rnea::forward_pass;
use crate::spatial::{skew, Inertia, Motion};
use crate::{Data, Model, RobotError};
use nalgebra::{DMatrix, DVector, SMatrix, Vector3};

/// Number of standard inertial parameters per body.
pub const PARAMS_PER_BODY: usize = 10;

/// The rows L(w) with I w = L(w) [I_xx, I_xy, I_yy, I_xz, I_yz, I_zz].
#[inline(always)]
fn inertia_rows(w: &Vector3<f64>) -> SMatrix<f64, 3, 6> {
    SMatrix::<f64, 3, 6>::new(
        w.x, w.y, 0.0, w.z, 0.0, 0.0, //
        0.0, w.x, w.y, 0.0, w.z, 0.0, //
        0.0, 0.0, 0.0, w.x, w.y, w.z,
    )
}

/// Sᵀ A for a motion subspace `s` and a body block `a` (both in the body's frame), skipping the
/// block's zero parts: the mass column carries no moment and the rotational-inertia columns no
/// force, so of the 60 products 39 are needed.
#[inline(always)]
fn torque_row(s: &Motion, a: &SMatrix<f64, 6, 10>) -> SMatrix<f64, 1, 10> {
    let mut row = SMatrix::<f64, 1, 10>::zeros();
    row[0] = s.linear.dot(&a.fixed_view::<3, 1>(0, 0));
    row.fixed_view_mut::<1, 3>(0, 1).copy_from(
        &(s.linear.transpose() * a.fixed_view::<3, 3>(0, 1)
            + s.angular.transpose() * a.fixed_view::<3, 3>(3, 1)),
    );
    row.fixed_view_mut::<1, 6>(0, 4)
        .copy_from(&(s.angular.transpose() * a.fixed_view::<3, 6>(3, 4)));
    row
}

/// W(q, q̇, q̈) (nv × [`Model::n_params`]) into `data.regressor.matrix`: the body force of body i
/// is A_i(v_i, a_i) π_i, and joint j sees Sⱼᵀ of every body force in its subtree.
/// `data.regressor.body` holds the blocks A_i, each in its body's own frame.
pub fn joint_torque_regressor<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
) -> Result<&'a DMatrix<f64>, RobotError> {
    check::dofs(model, data, "q", q)?;
    check::dofs(model, data, "v", v)?;
    check::dofs(model, data, "a", a)?;
    forward_pass(model, data, q, Some(v), Some(a), true);
    let n = model.nv();
    let kin = &data.kinematics;
    let reg = &mut data.regressor;
    // A slice fill is one memset; the matrix iterator steps element by element.
    reg.matrix.as_mut_slice().fill(0.0);
    for i in 0..n {
        let (vi, ai) = (&data.dynamics.v[i], &data.dynamics.a[i]);
        let w = &vi.angular;
        // Linear acceleration of the origin's material point, a + ω × v.
        let acc = ai.linear + w.cross(&vi.linear);
        let sw = skew(w);
        let block = &mut reg.body[i];
        block.fill(0.0);
        block.fixed_view_mut::<3, 1>(0, 0).copy_from(&acc);
        block
            .fixed_view_mut::<3, 3>(0, 1)
            .copy_from(&(skew(&ai.angular) + sw * sw));
        block.fixed_view_mut::<3, 3>(3, 1).copy_from(&(-skew(&acc)));
        block
            .fixed_view_mut::<3, 6>(3, 4)
            .copy_from(&(inertia_rows(&ai.angular) + sw * inertia_rows(w)));
    }
    // Joint j's subspace is carried down its subtree, body frame to body frame; its torque from
    // body i's parameters is then (ⁱX_j S_j)ᵀ A_i. The blocks never leave their frames, and a
    // 6-vector moves where a 6 × 10 block would.
    for j in 0..n {
        for i in j..n {
            let s = if i == j {
                model.joints[j].subspace()
            } else {
                match model.joints[i].parent {
                    Some(p) if model.supports(j, p) => {
                        kin.li_m_i[i].act_inv_motion(&reg.axis_in_body[p])
                    }
                    _ => continue,
                }
            };
            reg.axis_in_body[i] = s;
            let row = torque_row(&s, &reg.body[i]);
            reg.matrix
                .view_mut((j, PARAMS_PER_BODY * i), (1, PARAMS_PER_BODY))
                .copy_from(&row);
        }
    }
    let f0 = PARAMS_PER_BODY * model.nbodies();
    for i in 0..n {
        reg.matrix[(i, f0 + 2 * i)] = sign(v[i]);
        reg.matrix[(i, f0 + 2 * i + 1)] = v[i];
    }
    Ok(&reg.matrix)
}

/// The model's own parameter vector π in regressor order: 10 per body, then (f_c, f_v) per joint.
pub fn model_parameters(model: &Model) -> DVector<f64> {
    let f0 = PARAMS_PER_BODY * model.nbodies();
    let mut pi = DVector::zeros(model.n_params());
    for (i, inertia) in model.inertias.iter().enumerate() {
        for (k, x) in inertia.to_params().iter().enumerate() {
            pi[PARAMS_PER_BODY * i + k] = *x;
        }
    }
    for (i, j) in model.joints.iter().enumerate() {
        pi[f0 + 2 * i] = j.friction.coulomb;
        pi[f0 + 2 * i + 1] = j.friction.viscous;
    }
    pi
}

/// A copy of `model` carrying the parameters `pi` (regressor order): how an identified
/// parameter set becomes a model the dynamics algorithms can use.
pub fn with_parameters(model: &Model, pi: &[f64]) -> Result<Model, RobotError> {
    let expected = model.n_params();
    if pi.len() != expected {
        return Err(RobotError::Dimension {
            what: "parameters",
            got: pi.len(),
            expected,
        });
    }
    let mut m = model.clone();
    for i in 0..model.nbodies() {
        m.inertias[i] = Inertia::from_params(&pi[PARAMS_PER_BODY * i..PARAMS_PER_BODY * (i + 1)]);
    }
    let f0 = PARAMS_PER_BODY * model.nbodies();
    for (i, j) in m.joints.iter_mut().enumerate() {
        j.friction.coulomb = pi[f0 + 2 * i];
        j.friction.viscous = pi[f0 + 2 * i + 1];
    }
    Ok(m)
}
