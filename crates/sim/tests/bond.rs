//! The bond-strength fit (Sec. 3.5, Table 4) against data drawn from known models: its stated
//! standard errors must cover the truth as often as standard errors do, and at the paper's
//! figures it must reproduce the anchor it was given.

use trowel_rng::Draw;
use trowel_sim::bond::{BondModel, SpreadPair};

fn std(x: &[f64]) -> f64 {
    let m = x.iter().sum::<f64>() / x.len() as f64;
    (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (x.len() - 1) as f64).sqrt()
}

#[test]
fn the_stated_slope_uncertainty_covers_the_truth() {
    // The paper's design: nine cells with its peak-force spreads, n = 10 presses each.
    let f_spreads = [1.49, 0.90, 0.80, 1.24, 1.67, 0.048, 0.059, 0.082, 0.096];
    let (k, e, n) = (0.010, 0.006, 10);
    let trials = 400;
    let (mut covered_k, mut covered_e) = (0, 0);
    for t in 0..trials {
        let mut rng = trowel_rng::stream(77, t);
        let pairs: Vec<SpreadPair> = f_spreads
            .iter()
            .map(|&sf| {
                let (mut f, mut tau) = (Vec::new(), Vec::new());
                for _ in 0..n {
                    let x = 8.0 + sf * rng.gauss();
                    f.push(x);
                    tau.push(0.12 + k * (x - 8.0) + e * rng.gauss());
                }
                SpreadPair {
                    f_max_std_n: std(&f),
                    tau_s_std_mpa: std(&tau),
                }
            })
            .collect();
        let Ok(m) = BondModel::fit(&pairs, n, 8.0, (0.12, 0.0166)) else {
            continue;
        };
        covered_k += usize::from((m.slope_mpa_per_n - k).abs() <= 2.0 * m.slope_se_mpa_per_n);
        covered_e += usize::from((m.scatter_mpa - e).abs() <= 2.0 * m.scatter_se_mpa);
    }
    // ±2 standard errors cover about 95 %; the delta method on nine figures may be a little
    // optimistic, so at least 85 % of 400 trials.
    for (name, c) in [("slope", covered_k), ("scatter", covered_e)] {
        let share = c as f64 / trials as f64;
        assert!(
            share >= 0.85,
            "{name}: ±2 se covered the truth in {share:.2} of trials"
        );
    }
}

#[test]
fn at_the_papers_figures_the_fit_is_the_likelihood_maximum() {
    // The Gamma log-likelihood of the nine sample variances, maximised by a grid search: a
    // different algorithm from the fit's reweighted least squares, for the same estimator.
    let n = 10.0;
    let pairs = trowel_sim::bond::paper_pairs();
    let loglik = |k2: f64, e2: f64| -> f64 {
        pairs
            .iter()
            .map(|p| {
                let mu = k2 * p.f_max_std_n.powi(2) + e2;
                -(n - 1.0) / 2.0 * (p.tau_s_std_mpa.powi(2) / mu + mu.ln())
            })
            .sum()
    };
    let (mut best, mut at) = (f64::NEG_INFINITY, (0.0, 0.0));
    for i in 1..=600 {
        for j in 1..=600 {
            let (k, e) = (i as f64 * 5e-5, j as f64 * 2e-5);
            let l = loglik(k * k, e * e);
            if l > best {
                (best, at) = (l, (k, e));
            }
        }
    }
    let m = BondModel::paper(10).unwrap();
    assert!(
        (m.slope_mpa_per_n - at.0).abs() <= 5e-5,
        "{m:?} vs grid {at:?}"
    );
    assert!((m.scatter_mpa - at.1).abs() <= 2e-5, "{m:?} vs grid {at:?}");
    // The positive correlation the paper reports, more than two standard errors from zero.
    assert!(m.slope_mpa_per_n > 2.0 * m.slope_se_mpa_per_n, "{m:?}");
    // τ_0 is the paper's 1 mm/s mean, with the standard error of a mean of n presses.
    assert_eq!(m.tau_0_mpa, 0.124);
    assert!((m.tau_0_se_mpa - 0.0166 / 10f64.sqrt()).abs() < 1e-15);
}
