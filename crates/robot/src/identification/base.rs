//! Numerical base parameters (Eq. 25): the independent combinations β = π_I + K π_D of the
//! standard parameters that the joint torques actually depend on.

use super::qr::col_piv_qr;
use crate::{joint_torque_regressor, Data, Model, RobotError};
use nalgebra::{DMatrix, DVector};
use trowel_rng::Draw;

/// The base parameter set of a model.
#[derive(Debug, Clone, PartialEq)]
pub struct BaseParameters {
    /// Columns of the full regressor kept as the base set (π_I), in pivot order.
    pub independent: Vec<usize>,
    /// Columns that depend linearly on them (π_D).
    pub dependent: Vec<usize>,
    /// β = π_I + K π_D, K of size r × (p − r).
    pub k: DMatrix<f64>,
    /// Number of base parameters r.
    pub rank: usize,
    /// Condition number of the stacked base regressor on the random states used.
    pub condition: f64,
}

impl BaseParameters {
    /// β = π_I + K π_D for a full parameter vector π (regressor order).
    pub fn project(&self, pi: &DVector<f64>) -> DVector<f64> {
        let pi_i = DVector::from_iterator(self.rank, self.independent.iter().map(|&j| pi[j]));
        let pi_d =
            DVector::from_iterator(self.dependent.len(), self.dependent.iter().map(|&j| pi[j]));
        pi_i + &self.k * pi_d
    }

    /// The base regressor W_b: the independent columns of a full regressor.
    pub fn select(&self, w: &DMatrix<f64>) -> DMatrix<f64> {
        w.select_columns(self.independent.iter())
    }
}

/// Random states for [`base_parameters`] when the caller has no reason to choose: 40 nv
/// regressor rows, over three times the 12 nv columns ([`Model::n_params`]) of any model.
pub const BASE_STATES: usize = 40;

/// Finds the base parameters of `model` from `states` seeded random (q, q̇, q̈) within the joint
/// limits: a rank-revealing QR of the stacked regressor, keeping pivots above 1e-8 |R_00|.
pub fn base_parameters(
    model: &Model,
    states: usize,
    seed: u64,
) -> Result<BaseParameters, RobotError> {
    let n = model.nv();
    if states * n < 2 {
        return Err(RobotError::TooFewSamples {
            what: "base_parameters: states x joints",
            got: states * n,
            needed: 2,
        });
    }
    let mut data = Data::new(model);
    let mut rng = trowel_rng::seeded(seed);
    let p = data.regressor.matrix.ncols();
    let mut w = DMatrix::zeros(states * n, p);
    for s in 0..states {
        let q: Vec<f64> = model
            .joints
            .iter()
            .map(|j| {
                rng.range(
                    j.limits.lower.max(-std::f64::consts::PI),
                    j.limits.upper.min(std::f64::consts::PI),
                )
            })
            .collect();
        let v: Vec<f64> = (0..n).map(|_| rng.range(-2.0, 2.0)).collect();
        let a: Vec<f64> = (0..n).map(|_| rng.range(-5.0, 5.0)).collect();
        let ws = joint_torque_regressor(model, &mut data, &q, &v, &a)?;
        w.view_mut((s * n, 0), (n, p)).copy_from(ws);
    }
    let (r, perm) = col_piv_qr(&w);
    let tol = 1e-8 * r[(0, 0)].abs();
    let rank = (0..r.nrows().min(p))
        .take_while(|&k| r[(k, k)].abs() > tol)
        .count();
    let r11 = r.view((0, 0), (rank, rank)).clone_owned();
    let r12 = r.view((0, rank), (rank, p - rank)).clone_owned();
    let k = r11
        .solve_upper_triangular(&r12)
        .ok_or(RobotError::Singular("the base-parameter block R11"))?;
    let independent = perm[..rank].to_vec();
    let wb = w.select_columns(independent.iter());
    let sv = wb.singular_values();
    let condition = sv.max() / sv.min();
    Ok(BaseParameters {
        independent,
        dependent: perm[rank..].to_vec(),
        k,
        rank,
        condition,
    })
}
