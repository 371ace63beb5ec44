//! What the campaign tests share: a campaign with the oracle reach diagnostic, and the
//! statistics they hold it to. Each test crate uses part of it.
#![allow(dead_code)]

use trowel_sim::{run_campaign, CampaignResult, CampaignSpec, Method, PlantKind, Scenario};

/// The twin on the axis plant, on `seed`.
pub fn twin_axis(seed: u64) -> Scenario {
    let mut s = Scenario::named("twin").unwrap();
    s.run.plant = PlantKind::Axis;
    s.run.seed = seed;
    s
}

/// `runs` bricks of `s` pressed by `methods` at `forces_n`, every press kept, with the oracle
/// reach diagnostic (each brick's true mortar pressed at both ends of its reach).
pub fn oracle_campaign(
    s: &Scenario,
    methods: &[Method],
    forces_n: &[f64],
    runs: usize,
) -> CampaignResult {
    let spec = CampaignSpec {
        methods: methods.to_vec(),
        forces_n: forces_n.to_vec(),
        runs,
    };
    run_campaign(
        &s.to_si().unwrap(),
        &spec,
        &trowel_sim::RunOptions::ORACLE,
        &trowel_sim::silent,
    )
    .unwrap()
}

/// F_max of `method`'s presses at `f_d` on the bricks the oracle finds F_d in reach of.
pub fn in_reach(result: &CampaignResult, method: Method, f_d: f64) -> Vec<f64> {
    result
        .presses
        .iter()
        .filter(|p| p.summary.f_d_n == f_d && p.summary.method == method)
        .filter(|p| p.oracle_reach.is_some_and(|r| r.contains(f_d)))
        .map(|p| p.summary.f_max_n)
        .collect()
}

/// The mean and the sample standard deviation of `f`.
pub fn mean_std(f: &[f64]) -> (f64, f64) {
    let n = f.len() as f64;
    let mean = f.iter().sum::<f64>() / n;
    let std = (f.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    (mean, std)
}
