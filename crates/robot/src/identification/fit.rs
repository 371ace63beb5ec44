//! Ordinary least squares on the base parameters (Sec. 3.2) and the Table-2 error measure.

use super::base::BaseParameters;
use super::measure::Samples;
use crate::{joint_torque_regressor, Data, Model, RobotError};
use nalgebra::{DMatrix, DVector};

/// Base parameters fitted by least squares.
#[derive(Debug, Clone, PartialEq)]
pub struct BaseFit {
    /// The estimate of β.
    pub beta: DVector<f64>,
    /// Per-joint RMSE of the fit on its own samples, N·m.
    pub rmse: Vec<f64>,
}

/// The stacked base regressor and torque vector of `samples`.
pub(crate) fn stack(
    model: &Model,
    columns: &[usize],
    samples: &Samples,
) -> Result<(DMatrix<f64>, DVector<f64>), RobotError> {
    let n = model.nv();
    let mut data = Data::new(model);
    let rows = samples.len() * n;
    let mut w = DMatrix::zeros(rows, columns.len());
    let mut tau = DVector::zeros(rows);
    for k in 0..samples.len() {
        let q: Vec<f64> = samples.q.row(k).iter().copied().collect();
        let v: Vec<f64> = samples.v.row(k).iter().copied().collect();
        let a: Vec<f64> = samples.a.row(k).iter().copied().collect();
        let wk = joint_torque_regressor(model, &mut data, &q, &v, &a)?;
        for (c, &j) in columns.iter().enumerate() {
            for r in 0..n {
                w[(k * n + r, c)] = wk[(r, j)];
            }
        }
        for r in 0..n {
            tau[k * n + r] = samples.tau[(k, r)];
        }
    }
    Ok((w, tau))
}

/// Per-joint RMSE between predicted and measured torques, each stacked joint-fastest.
pub fn rmse_per_joint(n: usize, predicted: &DVector<f64>, measured: &DVector<f64>) -> Vec<f64> {
    let rows = predicted.len() / n.max(1);
    (0..n)
        .map(|j| {
            let s: f64 = (0..rows)
                .map(|k| (predicted[k * n + j] - measured[k * n + j]).powi(2))
                .sum();
            (s / rows.max(1) as f64).sqrt()
        })
        .collect()
}

/// β = argmin ‖W_b β − τ‖ by SVD (Eq. 25).
pub fn least_squares(
    model: &Model,
    base: &BaseParameters,
    samples: &Samples,
) -> Result<BaseFit, RobotError> {
    if samples.len() * model.nv() < base.rank {
        return Err(RobotError::TooFewSamples {
            what: "least squares: torque samples",
            got: samples.len() * model.nv(),
            needed: base.rank,
        });
    }
    let (w, tau) = stack(model, &base.independent, samples)?;
    let beta = w
        .clone()
        .svd(true, true)
        .solve(&tau, 1e-12)
        .map_err(|e| RobotError::Solver {
            solver: "SVD least squares",
            status: e.to_string(),
        })?;
    let rmse = rmse_per_joint(model.nv(), &(&w * &beta), &tau);
    Ok(BaseFit { beta, rmse })
}

impl BaseFit {
    /// Predicted torques W_b β on other samples, stacked joint-fastest, with their measured
    /// counterparts.
    pub fn predict(
        &self,
        model: &Model,
        base: &BaseParameters,
        samples: &Samples,
    ) -> Result<(DVector<f64>, DVector<f64>), RobotError> {
        let (w, tau) = stack(model, &base.independent, samples)?;
        Ok((w * &self.beta, tau))
    }
}

/// Torques W[:, independent] β at `samples` for base parameters `beta` on the regressor columns
/// `independent` (as an identification returned them), stacked joint-fastest, N·m.
pub fn predict(
    model: &Model,
    independent: &[usize],
    beta: &DVector<f64>,
    samples: &Samples,
) -> Result<DVector<f64>, RobotError> {
    if beta.len() != independent.len() {
        return Err(RobotError::Dimension {
            what: "beta (one per independent column)",
            got: beta.len(),
            expected: independent.len(),
        });
    }
    let columns = model.n_params();
    if let Some(&j) = independent.iter().find(|&&j| j >= columns) {
        return Err(RobotError::OutOfRange {
            what: "independent (regressor column)",
            index: j,
            len: columns,
        });
    }
    let (w, _) = stack(model, independent, samples)?;
    Ok(w * beta)
}
