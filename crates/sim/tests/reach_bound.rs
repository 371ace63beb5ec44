//! The oracle bound of a campaign cell: its statistics had every brick landed at the force
//! nearest F_d that its method reaches with an ideal cell. Checked against a two-pass
//! recomputation from the presses, and used for what the README says of it: every brick
//! counted, the law-structure envelope's goals (0.5 % and 0.05 N) are out of any press's
//! reach in some cells, and there adaptive lands at the bound. Seed 3, not the README's 1.

mod common;

use common::{mean_std, oracle_campaign};
use trowel_sim::scenario::PlantMortarKind;
use trowel_sim::{CampaignResult, Method, PlantKind, Scenario};

fn twin_seed_3() -> Scenario {
    let mut s = Scenario::named("twin").unwrap();
    s.run.plant = PlantKind::Axis;
    s.run.seed = 3;
    s
}

/// τ 2 s ± 50 %, the batch's ρ 0.65: the README's relaxing row.
fn relaxing() -> Scenario {
    let mut s = twin_seed_3();
    s.mortar.plant = PlantMortarKind::Relaxing;
    s.mortar.relaxation_time_s = 2.0;
    s.mortar.relaxation_time_spread = 0.5;
    s.mortar.relaxation_equilibrium = 0.65;
    s
}

fn hunt_crossley(n: f64) -> Scenario {
    let mut s = twin_seed_3();
    s.mortar.plant = PlantMortarKind::HuntCrossley;
    s.mortar.hunt_crossley_exponent = n;
    s
}

const FORCES: [f64; 4] = [6.0, 7.0, 8.0, 9.0];

/// Every cell's bound against the mean, sample deviation and largest gap of its presses' own
/// nearest reachable forces, computed in two passes (the cell folds them online).
fn check_bounds(r: &CampaignResult) {
    for c in &r.cells {
        let presses: Vec<_> = r
            .presses
            .iter()
            .filter(|p| p.summary.method == c.method && p.summary.f_d_n == c.f_d_n)
            .collect();
        let nearest: Vec<f64> = presses
            .iter()
            .map(|p| p.oracle_reach.unwrap().nearest(c.f_d_n))
            .collect();
        let (mean, std) = mean_std(&nearest);
        let b = c.oracle_bound.expect("a bound for every closed-loop cell");
        assert!((b.f_max_mean_n - mean).abs() < 1e-12, "{b:?} mean {mean}");
        assert!((b.f_max_std_n - std).abs() < 1e-9, "{b:?} std {std}");
        let mae = nearest.iter().map(|f| (f - c.f_d_n).abs()).sum::<f64>() / nearest.len() as f64;
        assert!((b.mae_pct - mae / c.f_d_n * 100.0).abs() < 1e-9);
        let gap = presses
            .iter()
            .zip(&nearest)
            .map(|(p, f)| (p.summary.f_max_n - f).abs())
            .fold(0.0, f64::max);
        assert_eq!(b.gap_max_n, gap);
        if c.oracle_unreach == Some(0) {
            // Every brick in reach: the bound is F_d itself, exactly.
            assert_eq!((b.f_max_std_n, b.bias_pct, b.mae_pct), (0.0, 0.0, 0.0));
        }
    }
}

#[test]
fn every_brick_counted_the_goals_are_out_of_any_presss_reach_and_adaptive_lands_at_the_bound() {
    for (name, s) in [
        ("relaxing", relaxing()),
        ("Hunt-Crossley 1.3", hunt_crossley(1.3)),
    ] {
        let r = oracle_campaign(&s, &[Method::Adaptive], &FORCES, 20);
        check_bounds(&r);
        let mut unattainable = 0;
        for c in &r.cells {
            let b = c.oracle_bound.unwrap();
            if b.bias_pct <= 0.5 && b.f_max_std_n <= 0.05 {
                continue;
            }
            unattainable += 1;
            // Where no press of the method can meet the goal, adaptive lands at what its own
            // reach allows: within 0.2 % and 0.03 N of the bound's bias and spread (measured
            // 0.08 % and 0.020 N), and no nearer F_d on average than the bound allows, but for
            // a sensor's noise (0.05 %).
            assert!(
                (c.bias_pct - b.bias_pct).abs() <= 0.2
                    && (c.f_max_std_n - b.f_max_std_n).abs() <= 0.03
                    && c.mae_pct >= b.mae_pct - 0.05,
                "{name} at {} N: adaptive {:.3} % / {:.4} N / mae {:.3} %, bound {b:?}",
                c.f_d_n,
                c.bias_pct,
                c.f_max_std_n,
                c.mae_pct
            );
        }
        // The relaxing batch at 6 N, and the Hunt-Crossley one at 6-9 N, miss the goal brick
        // by brick: their bound's bias is 5.6 % and 1.9-40 %.
        let expected = if name == "relaxing" { 1 } else { 4 };
        assert!(unattainable >= expected, "{name}: {unattainable} cells");
    }
}
