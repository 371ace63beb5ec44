//! The oracle bound of a campaign cell: its statistics had every brick landed at the force
//! nearest F_d that its method reaches with an ideal cell, and floors under the bias and
//! spread of any forces within those reaches. Checked against a two-pass recomputation from
//! the presses, and used for what the README says of it: every brick counted, the
//! law-structure envelope's goals (0.5 % and 0.05 N) are below the floors, so out of reach of
//! any press of the method, and adaptive lands at the bound. Seed 3, not the README's 1.

mod common;

use common::{mean_std, oracle_campaign, twin_axis};
use trowel_sim::scenario::PlantMortarKind;
use trowel_sim::{CampaignResult, Method, Scenario};

/// τ 2 s ± 50 %, the batch's ρ 0.65: the README's relaxing row.
fn relaxing() -> Scenario {
    let mut s = twin_axis(3);
    s.mortar.plant = PlantMortarKind::Relaxing;
    s.mortar.relaxation_time_s = 2.0;
    s.mortar.relaxation_time_spread = 0.5;
    s.mortar.relaxation_equilibrium = 0.65;
    s
}

fn hunt_crossley(n: f64) -> Scenario {
    let mut s = twin_axis(3);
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
        // The nearest forces are one choice within the reaches: no lower than the floors.
        assert!(b.bias_floor_pct <= b.bias_pct + 1e-9, "{b:?}");
        assert!(b.std_floor_n.unwrap() <= b.f_max_std_n + 1e-9, "{b:?}");
        if c.oracle_unreach == Some(0) {
            // Every brick in reach: the bound is F_d itself, exactly.
            assert_eq!((b.f_max_std_n, b.bias_pct, b.mae_pct), (0.0, 0.0, 0.0));
        }
    }
}

#[test]
fn every_brick_counted_the_goals_are_below_the_floors_and_adaptive_lands_at_the_bound() {
    for (name, s) in [
        ("relaxing", relaxing()),
        ("Hunt-Crossley 1.3", hunt_crossley(1.3)),
    ] {
        let r = oracle_campaign(&s, &[Method::Adaptive], &FORCES, 20);
        check_bounds(&r);
        for c in &r.cells {
            let b = c.oracle_bound.unwrap();
            // Issue 19's goal (0.5 %, 0.05 N) is out of reach of any press of the method, every
            // brick counted: on the Hunt-Crossley batch no forces within the reaches spread
            // less than 0.05 N (the floor is 0.51 N here); on the relaxing one, at 6 N, none
            // has a mean within 0.5 % of F_d (2.5 %). At 7-9 N the relaxing floors are 0 here.
            let (bias_floor, std_floor) = (b.bias_floor_pct, b.std_floor_n.unwrap());
            let out_of_reach = if name == "relaxing" {
                c.f_d_n == 6.0
            } else {
                true
            };
            if out_of_reach {
                assert!(
                    bias_floor > 0.5 || std_floor > 0.05,
                    "{name} at {} N: floors {bias_floor} % and {std_floor} N",
                    c.f_d_n
                );
            }
            // Adaptive lands at the bound: at most 0.2 % and 0.03 N worse than every brick at
            // its nearest reachable force (measured: 0.08 % and 0.020 N).
            assert!(
                c.bias_pct <= b.bias_pct + 0.2 && c.f_max_std_n <= b.f_max_std_n + 0.03,
                "{name} at {} N: adaptive {:.3} % / {:.4} N, bound {b:?}",
                c.f_d_n,
                c.bias_pct,
                c.f_max_std_n,
            );
        }
    }
}
