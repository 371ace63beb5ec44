//! Shear bond strength as the outcome (Sec. 3.5, Eq. 34, Table 4, Fig. 15): a linear model
//! τ_s = τ_0 + k (F_max − F_ref) + ε, ε ~ N(0, σ_ε²), fitted to the paper's figures, and its
//! prediction of a cell's τ_s mean and spread from the cell's peak forces.
//!
//! The paper gives τ_s's mean only at 1 mm/s (0.124 MPa at 8.13 N) and its spreads for every
//! method and force (Sec. 3.5, Table 4), beside the peak-force spreads of the same presses
//! (Table 3). Under the model a cell's τ_s variance is k² σ_F² + σ_ε², linear in (k², σ_ε²), so
//! the nine (σ_F, σ_τ) pairs fit both. Each sample variance s² of n presses (an assumed n: the
//! paper gives none) is σ² χ²_{n−1} / (n − 1), a Gamma variable, so the maximum-likelihood fit is
//! a Gamma GLM with identity link, found by iteratively reweighted least squares (weights
//! (n − 1) / (2 σ⁴) at the current fit); its covariance is the inverse Fisher information.
//! Fig. 15's means are only drawn, so k rests on the spreads, and "a positive correlation" is
//! the only check on its sign.

use crate::paper::{paper_entry, PAPER_CONSTANT_BASELINE, PAPER_CONSTANT_TAU_S, PAPER_TABLE4};
use crate::SimError;
use serde::Serialize;

/// One figure the model is fitted to: the peak-force and τ_s spreads of the same presses.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SpreadPair {
    /// Standard deviation of F_max, N.
    pub f_max_std_n: f64,
    /// Standard deviation of τ_s, MPa.
    pub tau_s_std_mpa: f64,
}

/// The paper's nine spread pairs: the 1 mm/s presses, then Table 3 beside Table 4.
pub fn paper_pairs() -> Vec<SpreadPair> {
    let mut pairs = vec![SpreadPair {
        f_max_std_n: PAPER_CONSTANT_BASELINE.1,
        tau_s_std_mpa: PAPER_CONSTANT_TAU_S.1,
    }];
    for (m, f, tau_std) in PAPER_TABLE4 {
        if let Some(row) = paper_entry(m, f) {
            pairs.push(SpreadPair {
                f_max_std_n: row.f_max_std_n,
                tau_s_std_mpa: tau_std,
            });
        }
    }
    pairs
}

/// The fitted bond-strength model with its standard errors.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct BondModel {
    /// τ_s at the reference force, MPa.
    pub tau_0_mpa: f64,
    /// Standard error of τ_0, MPa.
    pub tau_0_se_mpa: f64,
    /// The reference force, N (the 1 mm/s presses' mean).
    pub f_ref_n: f64,
    /// Slope k = dτ_s / dF_max, MPa/N.
    pub slope_mpa_per_n: f64,
    /// Standard error of k, MPa/N.
    pub slope_se_mpa_per_n: f64,
    /// Scatter σ_ε of τ_s at a fixed peak force, MPa.
    pub scatter_mpa: f64,
    /// Standard error of σ_ε, MPa.
    pub scatter_se_mpa: f64,
    /// Presses assumed behind every figure.
    pub n_assumed: usize,
    /// χ² of the variances against their sampling errors, over `pairs − 2` degrees of freedom.
    pub chi2: f64,
    /// Degrees of freedom of `chi2`.
    pub dof: usize,
}

/// A cell's predicted shear bond strength.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct BondPrediction {
    /// Predicted mean τ_s, MPa.
    pub tau_s_mean_mpa: f64,
    /// Predicted standard deviation of τ_s, MPa.
    pub tau_s_std_mpa: f64,
}

impl BondModel {
    /// Fits k and σ_ε to `pairs` (each from `n` presses) and anchors τ_0 at (f_ref, tau_ref)
    /// measured on `n` presses with spread `tau_ref_std`.
    pub fn fit(
        pairs: &[SpreadPair],
        n: usize,
        f_ref_n: f64,
        tau_ref: (f64, f64),
    ) -> Result<BondModel, SimError> {
        if n < 2 || pairs.len() < 3 {
            return Err(SimError::Scenario {
                field: "bond fit",
                value: pairs.len() as f64,
                why: "needs at least 3 spread pairs of at least 2 presses each",
            });
        }
        // y = s_τ², x = s_F²: y = k² x + σ_ε², weights 1 / Var(s²) = (n − 1) / (2 σ⁴).
        let (xs, ys): (Vec<f64>, Vec<f64>) = pairs
            .iter()
            .map(|p| (p.f_max_std_n.powi(2), p.tau_s_std_mpa.powi(2)))
            .unzip();
        let mut sigma2: Vec<f64> = ys.clone();
        let mut beta = (0.0, 0.0);
        let mut cov = [[0.0; 2]; 2];
        for _ in 0..50 {
            let (mut s00, mut s01, mut s11, mut r0, mut r1) = (0.0, 0.0, 0.0, 0.0, 0.0);
            for ((x, y), s2) in xs.iter().zip(&ys).zip(&sigma2) {
                let w = (n as f64 - 1.0) / (2.0 * s2 * s2);
                s00 += w * x * x;
                s01 += w * x;
                s11 += w;
                r0 += w * x * y;
                r1 += w * y;
            }
            let det = s00 * s11 - s01 * s01;
            let k2 = (s11 * r0 - s01 * r1) / det;
            let e2 = (s00 * r1 - s01 * r0) / det;
            cov = [[s11 / det, -s01 / det], [-s01 / det, s00 / det]];
            let next: Vec<f64> = xs.iter().map(|x| (k2 * x + e2).max(1e-300)).collect();
            let done = (k2 - beta.0).abs() <= 1e-15 && (e2 - beta.1).abs() <= 1e-18;
            beta = (k2, e2);
            sigma2 = next;
            if done {
                break;
            }
        }
        let (k2, e2) = beta;
        if !(k2 > 0.0 && e2 > 0.0) {
            return Err(SimError::Scenario {
                field: "bond fit",
                value: k2,
                why: "the spreads give no positive slope and scatter (k² and σ_ε² must be > 0)",
            });
        }
        let chi2 = xs
            .iter()
            .zip(&ys)
            .zip(&sigma2)
            .map(|((_, y), s2)| (y - s2).powi(2) * (n as f64 - 1.0) / (2.0 * s2 * s2))
            .sum();
        let (k, e) = (k2.sqrt(), e2.sqrt());
        Ok(BondModel {
            tau_0_mpa: tau_ref.0,
            tau_0_se_mpa: tau_ref.1 / (n as f64).sqrt(),
            f_ref_n,
            slope_mpa_per_n: k,
            slope_se_mpa_per_n: cov[0][0].sqrt() / (2.0 * k),
            scatter_mpa: e,
            scatter_se_mpa: cov[1][1].sqrt() / (2.0 * e),
            n_assumed: n,
            chi2,
            dof: pairs.len() - 2,
        })
    }

    /// The model fitted to the paper's figures at `n` presses per figure.
    pub fn paper(n: usize) -> Result<BondModel, SimError> {
        Self::fit(
            &paper_pairs(),
            n,
            PAPER_CONSTANT_BASELINE.0,
            PAPER_CONSTANT_TAU_S,
        )
    }

    /// τ_s predicted for presses of peak-force mean `f_mean` and spread `f_std`, N.
    pub fn predict(&self, f_mean: f64, f_std: f64) -> BondPrediction {
        BondPrediction {
            tau_s_mean_mpa: self.tau_0_mpa + self.slope_mpa_per_n * (f_mean - self.f_ref_n),
            tau_s_std_mpa: (self.slope_mpa_per_n.powi(2) * f_std.powi(2)
                + self.scatter_mpa.powi(2))
            .sqrt(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_exact_pairs_determine_the_model() {
        // σ_τ² = k² σ_F² + σ_ε² with k = 0.01, σ_ε = 0.005: three exact pairs give them back.
        let pair = |f: f64| SpreadPair {
            f_max_std_n: f,
            tau_s_std_mpa: (1e-4 * f * f + 2.5e-5_f64).sqrt(),
        };
        let m = BondModel::fit(&[pair(0.1), pair(1.0), pair(1.5)], 10, 8.0, (0.12, 0.01)).unwrap();
        assert!((m.slope_mpa_per_n - 0.01).abs() < 1e-12, "{m:?}");
        assert!((m.scatter_mpa - 0.005).abs() < 1e-12, "{m:?}");
        assert!(m.chi2 < 1e-20);
        let p = m.predict(9.0, 0.0);
        assert!((p.tau_s_mean_mpa - 0.13).abs() < 1e-12 && (p.tau_s_std_mpa - 0.005).abs() < 1e-12);
    }

    #[test]
    fn no_slope_is_an_error() {
        let flat = |f: f64| SpreadPair {
            f_max_std_n: f,
            tau_s_std_mpa: 0.01 / (1.0 + f),
        };
        assert!(BondModel::fit(&[flat(0.1), flat(1.0), flat(2.0)], 10, 8.0, (0.1, 0.01)).is_err());
    }
}
