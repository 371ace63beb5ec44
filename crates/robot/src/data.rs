//! The workspace the algorithms write into, sized once from a [`Model`] and grouped by
//! algorithm family, so a 1 kHz loop allocates nothing.

use crate::spatial::{Force, Inertia, Motion, Se3};
use crate::Model;
use nalgebra::{DMatrix, DVector, Dyn, Matrix6, OMatrix, Vector6, U6};

/// Placements and the frame Jacobian.
#[derive(Debug, Clone)]
pub struct KinematicsData {
    /// Placement of each body in its parent body, liMi.
    pub li_m_i: Vec<Se3>,
    /// Placement of each body in the base, oMi.
    pub o_m_i: Vec<Se3>,
    /// Placement of each frame in the base, oMf (after `update_frame_placements`).
    pub o_m_f: Vec<Se3>,
    /// The last frame Jacobian, 6 × nv, rows [linear; angular].
    pub jacobian: OMatrix<f64, U6, Dyn>,
}

/// Body velocities, accelerations and forces, and the joint-space results of RNEA and CRBA.
#[derive(Debug, Clone)]
pub struct DynamicsData {
    /// Body twists in body frames.
    pub v: Vec<Motion>,
    /// Body accelerations in body frames (gravity included as a base acceleration).
    pub a: Vec<Motion>,
    /// Body forces in body frames.
    pub f: Vec<Force>,
    /// Joint torques from `rnea`, length nv.
    pub tau: DVector<f64>,
    /// Nonlinear effects C(q, q̇) q̇ + g(q), length nv.
    pub nle: DVector<f64>,
    /// Gravity torques g(q), length nv.
    pub gravity: DVector<f64>,
    /// Friction torques τ_f (Eq. 24), length nv.
    pub friction: DVector<f64>,
    /// Joint-space inertia M(q), nv × nv, symmetric (both triangles filled).
    pub mass_matrix: DMatrix<f64>,
    /// Composite inertias of the subtrees (CRBA).
    pub composite: Vec<Inertia>,
}

/// The articulated-body workspace and the accelerations it solves for.
#[derive(Debug, Clone)]
pub struct AbaData {
    /// Articulated inertias I^A; after ABA, a body with a parent holds I^A − U Uᵀ / D, what it
    /// passes on.
    pub ia: Vec<Matrix6<f64>>,
    /// Articulated bias forces.
    pub pa: Vec<Vector6<f64>>,
    /// U = I^A S.
    pub u_vec: Vec<Vector6<f64>>,
    /// D = Sᵀ U.
    pub d: Vec<f64>,
    /// u = τ − Sᵀ p^A.
    pub u: Vec<f64>,
    /// Velocity-product accelerations c = v × S q̇.
    pub c: Vec<Motion>,
    /// Joint accelerations q̈ from `aba`, length nv.
    pub ddq: DVector<f64>,
}

/// The joint-torque regressor W(q, q̇, q̈).
#[derive(Debug, Clone)]
pub struct RegressorData {
    /// nv × (10 nbodies + 2 nv): 10 inertial parameters per body, then (f_c, f_v) per joint.
    pub matrix: DMatrix<f64>,
    /// Per-body regressor blocks A_i (6 × 10), each in its body's own frame.
    pub body: Vec<nalgebra::SMatrix<f64, 6, 10>>,
    /// Scratch: the subspace of the joint being processed, expressed in each body of its subtree.
    pub axis_in_body: Vec<Motion>,
}

/// Everything the algorithms write, sized for one model.
#[derive(Debug, Clone)]
pub struct Data {
    /// Placements and Jacobians.
    pub kinematics: KinematicsData,
    /// RNEA / CRBA results.
    pub dynamics: DynamicsData,
    /// ABA workspace and result.
    pub aba: AbaData,
    /// Regressor workspace and result.
    pub regressor: RegressorData,
}

impl Data {
    /// A workspace for `model`: every buffer is allocated here and never again.
    pub fn new(model: &Model) -> Data {
        let n = model.nv();
        let nb = model.nbodies();
        Data {
            kinematics: KinematicsData {
                li_m_i: vec![Se3::identity(); n],
                o_m_i: vec![Se3::identity(); n],
                o_m_f: vec![Se3::identity(); model.frames.len()],
                jacobian: OMatrix::<f64, U6, Dyn>::zeros(n),
            },
            dynamics: DynamicsData {
                v: vec![Motion::zero(); n],
                a: vec![Motion::zero(); n],
                f: vec![Force::zero(); n],
                tau: DVector::zeros(n),
                nle: DVector::zeros(n),
                gravity: DVector::zeros(n),
                friction: DVector::zeros(n),
                mass_matrix: DMatrix::zeros(n, n),
                composite: vec![Inertia::default(); n],
            },
            aba: AbaData {
                ia: vec![Matrix6::zeros(); n],
                pa: vec![Vector6::zeros(); n],
                u_vec: vec![Vector6::zeros(); n],
                d: vec![0.0; n],
                u: vec![0.0; n],
                c: vec![Motion::zero(); n],
                ddq: DVector::zeros(n),
            },
            regressor: RegressorData {
                matrix: DMatrix::zeros(n, model.n_params()),
                body: vec![nalgebra::SMatrix::<f64, 6, 10>::zeros(); nb],
                axis_in_body: vec![Motion::zero(); n],
            },
        }
    }

    /// Whether this workspace fits `model` (the frame list may have grown after `new`).
    pub fn fits(&self, model: &Model) -> bool {
        self.kinematics.li_m_i.len() == model.nv()
            && self.kinematics.o_m_f.len() == model.frames.len()
    }
}
