//! The articulated-body algorithm: forward dynamics q̈ = M⁻¹ (τ − C q̇ − g) in O(n).

use crate::check;
use crate::model::{Joint, JointKind};
use crate::spatial::{AxisRotation, Force, Motion, Se3};
use crate::{Data, Model, RobotError};
use nalgebra::{DVector, Matrix3, Matrix6, Vector3, Vector6};

/// [p]× M, column by column (p × m_c): 18 products where a 3×3 product takes 27.
#[inline(always)]
fn skew_mul(p: &Vector3<f64>, m: &Matrix3<f64>) -> Matrix3<f64> {
    Matrix3::from_columns(&[
        p.cross(&m.column(0).into_owned()),
        p.cross(&m.column(1).into_owned()),
        p.cross(&m.column(2).into_owned()),
    ])
}

/// Adds Xᵀ I X into `parent`, X = [[Rᵀ, −Rᵀ[p]×], [0, Rᵀ]] the motion transform of `li_m_i`
/// and I = [[A, B], [Bᵀ, C]] the symmetric articulated inertia `ia`: the inertia carried to the
/// parent frame. With Ã = R A Rᵀ, B̃ = R B Rᵀ, C̃ = R C Rᵀ and S = [p]× the blocks are
/// Ã, B̃ − Ã S, its transpose, and C̃ + S (B̃ − Ã S) + (S B̃)ᵀ: three rotations and three skew
/// products, two thirds of the work of carrying both block rows through X. `about` is the
/// coordinate axis when liMi's rotation is a plane rotation about it
/// ([`Joint::turns_about_parent_axis`]), so each rotation touches two axes.
#[inline(always)]
fn add_to_parent(li_m_i: &Se3, about: Option<usize>, ia: &Matrix6<f64>, parent: &mut Matrix6<f64>) {
    let r = &li_m_i.rotation;
    let p = &li_m_i.translation;
    let block = |row: usize, col: usize| -> Matrix3<f64> { ia.fixed_view::<3, 3>(row, col).into() };
    let (a_t, b_t, c_t) = match about {
        Some(k) => {
            let x = AxisRotation::about(k, r);
            (
                x.congruence(&block(0, 0)),
                x.congruence(&block(0, 3)),
                x.congruence(&block(3, 3)),
            )
        }
        None => {
            let rt = r.transpose();
            (
                r * block(0, 0) * rt,
                r * block(0, 3) * rt,
                r * block(3, 3) * rt,
            )
        }
    };
    // Ã S = −(S Ã)ᵀ for the symmetric Ã.
    let upper = b_t + skew_mul(p, &a_t).transpose();
    let lower = c_t + skew_mul(p, &upper) + skew_mul(p, &b_t).transpose();
    let mut add = |row: usize, col: usize, m: &Matrix3<f64>| {
        let mut block = parent.fixed_view_mut::<3, 3>(row, col);
        block += m;
    };
    add(0, 0, &a_t);
    add(0, 3, &upper);
    add(3, 0, &upper.transpose());
    add(3, 3, &lower);
}

/// Where the joint's subspace S sits in a [linear; angular] 6-vector, with its sign, when S is
/// one signed unit vector (a joint about or along ±x, ±y or ±z): Ia S is then a column of Ia.
#[inline(always)]
fn subspace_index(joint: &Joint) -> Option<(usize, f64)> {
    let (k, sign) = joint.aligned_axis()?;
    Some(match joint.kind {
        JointKind::Prismatic => (k, sign),
        _ => (3 + k, sign),
    })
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
    articulated(model, data, v, tau, None)
}

/// [`aba_from_kinematics`] with a joint-space inertia `armature` (length nv, kg·m² or kg)
/// added to each joint: q̈ = (M + diag(armature))⁻¹ (τ − C q̇ − g), as a rotor's reflected
/// inertia adds it (Featherstone's D_i = Sᵀ Iᴬ S + armature_i). An integrator that is implicit
/// in a joint damping D uses it with armature = h D: (M + h D) q̈ = τ − … is its step.
pub fn aba_with_armature<'a>(
    model: &Model,
    data: &'a mut Data,
    v: &[f64],
    tau: &[f64],
    armature: &[f64],
) -> Result<&'a DVector<f64>, RobotError> {
    check::dofs(model, data, "v", v)?;
    check::dofs(model, data, "tau", tau)?;
    check::dofs(model, data, "armature", armature)?;
    articulated(model, data, v, tau, Some(armature))
}

/// The three passes of ABA on validated inputs.
#[inline(always)]
fn articulated<'a>(
    model: &Model,
    data: &'a mut Data,
    v: &[f64],
    tau: &[f64],
    armature: Option<&[f64]>,
) -> Result<&'a DVector<f64>, RobotError> {
    let n = model.nv();
    let kin = &data.kinematics;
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
        let (u_vec, d, u) = match subspace_index(joint) {
            Some((k, sign)) => (
                w.ia[i].column(k) * sign,
                w.ia[i][(k, k)],
                tau[i] - sign * w.pa[i][k],
            ),
            None => {
                let s = joint.subspace().to_vector();
                let u_vec = w.ia[i] * s;
                (u_vec, s.dot(&u_vec), tau[i] - s.dot(&w.pa[i]))
            }
        };
        let d = match armature {
            Some(extra) => d + extra[i],
            None => d,
        };
        w.u_vec[i] = u_vec;
        w.d[i] = d;
        w.u[i] = u;
        if let Some(p) = joint.parent {
            // Ia − U Uᵀ / D, in place: body i's own inertia is not read again.
            w.ia[i].ger(-1.0 / d, &u_vec, &u_vec, 1.0);
            let pa = w.pa[i] + w.ia[i] * w.c[i].to_vector() + u_vec * (u / d);
            let (head, tail) = w.ia.split_at_mut(i);
            add_to_parent(
                &kin.li_m_i[i],
                joint.turns_about_parent_axis(),
                &tail[0],
                &mut head[p],
            );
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
        let mut a_i = a_prime;
        match subspace_index(joint) {
            Some((k, sign)) => a_i[k] += sign * qdd,
            None => a_i += joint.subspace().to_vector() * qdd,
        }
        dynamics.a[i] = Motion::from_vector(&a_i);
    }
    Ok(&w.ddq)
}
