//! The adaptive strategy's reachability verdict after the press, against the oracle diagnostic
//! (each brick's true mortar pressed at the slowest and the fastest profile on an ideal
//! sensor), on plants outside the estimator's family: the twin's creeping mortar, a
//! Hunt-Crossley mortar and relaxation drawn per brick. Seed 7, not the README's. On the presses
//! it reports reachable, issue 19's rule holds too: none overshoots F_d by more than 1 %.

use trowel_sim::scenario::PlantMortarKind;
use trowel_sim::{run_campaign, CampaignSpec, Method, PlantKind, Scenario};

/// The share of adaptive presses at 6-9 N whose verdict (F_d out of reach or not) is the
/// oracle's, over 30 bricks of the twin as `edit` leaves it; the presses; and the largest
/// overshoot of F_d, %, among those it reports reachable.
fn agreement(edit: impl FnOnce(&mut Scenario)) -> (f64, usize, f64) {
    let mut s = Scenario::named("twin").unwrap();
    s.run.plant = PlantKind::Axis;
    s.run.seed = 7;
    edit(&mut s);
    let spec = CampaignSpec {
        methods: vec![Method::Adaptive],
        forces_n: vec![6.0, 7.0, 8.0, 9.0],
        runs: 30,
    };
    let result = run_campaign(
        &s.to_si().unwrap(),
        &spec,
        &trowel_sim::RunOptions::ORACLE,
        &trowel_sim::silent,
    )
    .unwrap();
    let agree = result
        .presses
        .iter()
        .filter(|p| {
            let f_d = p.summary.f_d_n;
            let oracle = p.oracle_reach.expect("the oracle ran");
            oracle.contains(f_d) == p.summary.unreachable.is_none()
        })
        .count();
    let n = result.presses.len();
    let overshoot = result
        .presses
        .iter()
        .filter(|p| p.summary.unreachable.is_none())
        .map(|p| (p.summary.f_max_n / p.summary.f_d_n - 1.0) * 100.0)
        .fold(f64::NEG_INFINITY, f64::max);
    (agree as f64 / n as f64, n, overshoot)
}

#[test]
fn the_verdict_after_the_press_is_the_oracles_on_the_twin() {
    // The activation report, by the prior alone, called 68 of 120 of these presses on seed 3
    // out of reach where the oracle found 11.
    let (share, n, overshoot) = agreement(|_| {});
    assert!(n == 120 && share >= 0.95, "{share} of {n}");
    assert!(overshoot <= 1.0, "{overshoot} %");
}

#[test]
fn the_verdict_after_the_press_is_the_oracles_on_a_hunt_crossley_mortar() {
    let (share, n, overshoot) = agreement(|s| {
        s.mortar.plant = PlantMortarKind::HuntCrossley;
        s.mortar.hunt_crossley_exponent = 1.3;
    });
    assert!(n == 120 && share >= 0.95, "{share} of {n}");
    assert!(overshoot <= 1.0, "{overshoot} %");
}

#[test]
fn the_verdict_after_the_press_is_the_oracles_with_relaxation_drawn_per_brick() {
    let (share, n, overshoot) = agreement(|s| {
        s.mortar.plant = PlantMortarKind::Relaxing;
        s.mortar.relaxation_time_s = 2.0;
        s.mortar.relaxation_time_spread = 0.5;
        s.mortar.relaxation_equilibrium = 0.65;
        s.mortar.relaxation_equilibrium_spread = 0.385;
    });
    assert!(n == 120 && share >= 0.95, "{share} of {n}");
    assert!(overshoot <= 1.0, "{overshoot} %");
}
