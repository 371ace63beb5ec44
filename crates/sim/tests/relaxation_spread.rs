//! Relaxation drawn per brick (`relaxation_time_spread`, `relaxation_equilibrium_spread`): each
//! brick's τ and ρ are uniform within their spreads, so over many bricks their mean and standard
//! deviation are the uniform distribution's, s/√3 of the centre; and a spread that would take ρ
//! above 1 is refused.

use trowel_sim::plant::PlantMortar;
use trowel_sim::scenario::PlantMortarKind;
use trowel_sim::Scenario;

fn relaxing(tau_spread: f64, ratio_spread: f64) -> Scenario {
    let mut s = Scenario::default();
    s.mortar.plant = PlantMortarKind::Relaxing;
    s.mortar.relaxation_time_s = 2.0;
    s.mortar.relaxation_equilibrium = 0.6;
    s.mortar.relaxation_time_spread = tau_spread;
    s.mortar.relaxation_equilibrium_spread = ratio_spread;
    s
}

fn drawn(s: &Scenario, n: u64) -> Vec<(f64, f64)> {
    let cfg = s.to_si().unwrap();
    (0..n)
        .map(|i| match cfg.brick(i).unwrap().mortar {
            PlantMortar::Relaxing { tau, ratio, .. } => (tau, ratio),
            m => panic!("{m:?}"),
        })
        .collect()
}

#[test]
fn each_brick_draws_its_own_relaxation_within_the_spreads() {
    let n = 4000;
    let bricks = drawn(&relaxing(0.5, 0.3), n);
    let stats = |x: Vec<f64>| {
        let m = x.iter().sum::<f64>() / x.len() as f64;
        let sd = (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (x.len() - 1) as f64).sqrt();
        (m, sd)
    };
    for (values, centre, s) in [
        (bricks.iter().map(|b| b.0).collect::<Vec<_>>(), 2.0, 0.5),
        (bricks.iter().map(|b| b.1).collect::<Vec<_>>(), 0.6, 0.3),
    ] {
        assert!(values
            .iter()
            .all(|v| (centre * (1.0 - s)..=centre * (1.0 + s)).contains(v)));
        let (m, sd) = stats(values);
        // Uniform on centre (1 ± s): σ = centre s / √3; the mean within 4 standard errors.
        let sigma = centre * s / 3f64.sqrt();
        assert!(
            (m - centre).abs() < 4.0 * sigma / (n as f64).sqrt(),
            "mean {m}"
        );
        assert!((sd - sigma).abs() < 0.05 * sigma, "sd {sd} vs {sigma}");
    }
    // No spread: every brick has the scenario's τ and ρ.
    assert!(drawn(&relaxing(0.0, 0.0), 50)
        .iter()
        .all(|&b| b == (2.0, 0.6)));
}

#[test]
fn a_spread_that_takes_the_share_above_one_is_refused() {
    let e = relaxing(0.0, 0.8).to_si().unwrap_err().to_string();
    assert!(e.contains("mortar.relaxation_equilibrium_spread"), "{e}");
    let e = relaxing(0.95, 0.0).to_si().unwrap_err().to_string();
    assert!(e.contains("mortar.relaxation_time_spread"), "{e}");
}
