//! The composite rigid-body algorithm: the joint-space inertia matrix M(q) (Eq. 23).

use crate::check;
use crate::{Data, Model, RobotError};
use nalgebra::DMatrix;

/// M(q) (nv × nv, both triangles filled) into `data.dynamics.mass_matrix`.
pub fn crba<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
) -> Result<&'a DMatrix<f64>, RobotError> {
    check::dofs(model, data, "q", q)?;
    let kin = &mut data.kinematics;
    let dynamics = &mut data.dynamics;
    for (i, joint) in model.joints.iter().enumerate() {
        kin.li_m_i[i] = joint.placement_at(q[i]);
        dynamics.composite[i] = model.inertias[i];
    }
    for i in (0..model.nv()).rev() {
        let joint = &model.joints[i];
        let s = joint.subspace();
        // The force the subtree needs per unit q̈_i, carried toward the base column by column.
        let mut f = dynamics.composite[i].mul_motion(&s);
        dynamics.mass_matrix[(i, i)] = f.dot(&s);
        let mut j = i;
        while let Some(p) = model.joints[j].parent {
            f = kin.li_m_i[j].act_force(&f);
            j = p;
            let mij = f.dot(&model.joints[j].subspace());
            dynamics.mass_matrix[(i, j)] = mij;
            dynamics.mass_matrix[(j, i)] = mij;
        }
        if let Some(p) = joint.parent {
            let moved = dynamics.composite[i].transformed(&kin.li_m_i[i]);
            dynamics.composite[p] = dynamics.composite[p].add(&moved);
        }
    }
    Ok(&dynamics.mass_matrix)
}
