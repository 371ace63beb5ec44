//! The articulated-body algorithm: forward dynamics q̈ = M⁻¹ (τ − C q̇ − g) in O(n).

use crate::check;
use crate::spatial::Motion;
use crate::{Data, Model, RobotError};
use nalgebra::{DVector, Vector3, Vector6};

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
    let n = model.nv();
    let kin = &mut data.kinematics;
    let dynamics = &mut data.dynamics;
    let w = &mut data.aba;
    // Pass 1: twists, velocity-product accelerations, rigid inertias and bias forces.
    for (i, joint) in model.joints.iter().enumerate() {
        let li = joint.placement_at(q[i]);
        kin.li_m_i[i] = li;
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
            let x = kin.li_m_i[i].act_inv_motion_matrix();
            let xt = x.transpose();
            w.ia[p] += xt * ia * x;
            w.pa[p] += xt * pa;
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
