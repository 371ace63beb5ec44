//! The joint-torque regressor (Eq. 25): τ = W(q, q̇, q̈) π with π the 10 standard inertial
//! parameters of every body followed by (f_c, f_v) of every joint.

use crate::check;
use crate::friction::sign;
use crate::rnea::forward_pass;
use crate::spatial::{skew, Force, Inertia};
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

/// W(q, q̇, q̈) (nv × (10 nbodies + 2 nv)) into `data.regressor.matrix`: the body force of body i
/// is A_i(v_i, a_i) π_i, and joint j sees Sⱼᵀ of every body force in its subtree. Also writes
/// oMi; `data.regressor.body` holds the blocks A_i expressed in the base frame.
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
    let kin = &mut data.kinematics;
    let reg = &mut data.regressor;
    reg.matrix.fill(0.0);
    // Every body block and every joint axis is taken to the base frame once; each torque entry
    // is then a dot product, instead of carrying columns up each chain.
    for i in 0..n {
        kin.o_m_i[i] = match model.joints[i].parent {
            Some(p) => kin.o_m_i[p].compose(&kin.li_m_i[i]),
            None => kin.li_m_i[i],
        };
        let (vi, ai) = (&data.dynamics.v[i], &data.dynamics.a[i]);
        let w = &vi.angular;
        // Linear acceleration of the origin's material point, a + ω × v.
        let acc = ai.linear + w.cross(&vi.linear);
        let sw = skew(w);
        let mut block = SMatrix::<f64, 6, 10>::zeros();
        block.fixed_view_mut::<3, 1>(0, 0).copy_from(&acc);
        block
            .fixed_view_mut::<3, 3>(0, 1)
            .copy_from(&(skew(&ai.angular) + sw * sw));
        block.fixed_view_mut::<3, 3>(3, 1).copy_from(&(-skew(&acc)));
        block
            .fixed_view_mut::<3, 6>(3, 4)
            .copy_from(&(inertia_rows(&ai.angular) + sw * inertia_rows(w)));
        let x = &kin.o_m_i[i];
        for c in 0..PARAMS_PER_BODY {
            let col = block.column(c);
            let f = Force {
                linear: Vector3::new(col[0], col[1], col[2]),
                angular: Vector3::new(col[3], col[4], col[5]),
            };
            let g = x.act_force(&f);
            block.fixed_view_mut::<3, 1>(0, c).copy_from(&g.linear);
            block.fixed_view_mut::<3, 1>(3, c).copy_from(&g.angular);
        }
        reg.body[i] = block;
    }
    for j in 0..n {
        let s = kin.o_m_i[j].act_motion(&model.joints[j].subspace());
        let s = SMatrix::<f64, 1, 6>::new(
            s.linear.x,
            s.linear.y,
            s.linear.z,
            s.angular.x,
            s.angular.y,
            s.angular.z,
        );
        for i in j..n {
            if model.supports(j, i) {
                let row = s * reg.body[i];
                reg.matrix
                    .view_mut((j, PARAMS_PER_BODY * i), (1, PARAMS_PER_BODY))
                    .copy_from(&row);
            }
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
    let mut pi = DVector::zeros(f0 + 2 * model.nv());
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
    let expected = PARAMS_PER_BODY * model.nbodies() + 2 * model.nv();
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
