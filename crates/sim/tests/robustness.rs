//! Robustness on plants that are not the controller's model (issue 10): per-brick mortar
//! mismatch, the relaxing mortar, a delayed and filtered load cell, a compliant gripper. The
//! bounds are the goals and the paper's Table 3, not this code's output. The axis
//! plant keeps them fast; the arm runs the same scenario in the README's main job.

mod common;

use common::oracle_campaign;
use trowel_sim::{CellStats, Method, PlantKind, Scenario};

fn cells(s: &Scenario, methods: &[Method], forces_n: &[f64], runs: usize) -> Vec<CellStats> {
    oracle_campaign(s, methods, forces_n, runs).cells
}

fn cell(cells: &[CellStats], m: Method, f_d: f64) -> &CellStats {
    cells
        .iter()
        .find(|c| c.method == m && c.f_d_n == f_d)
        .unwrap()
}

fn on_axis(mut s: Scenario) -> Scenario {
    s.run.plant = PlantKind::Axis;
    s
}

#[test]
fn with_20_percent_mismatch_adaptive_errs_and_spreads_less_than_feedback() {
    let mut s = on_axis(Scenario::default());
    s.mortar.mismatch = 0.2;
    let forces = [7.5, 8.5];
    let c = cells(&s, &[Method::Feedback, Method::Adaptive], &forces, 16);
    for f in forces {
        let (fb, ad) = (cell(&c, Method::Feedback, f), cell(&c, Method::Adaptive, f));
        assert_eq!((fb.runs, ad.runs), (16, 16), "every brick counts");
        // Every brick counted, the bricks out of reach dominate both spreads, so the margin is
        // smaller than on the bricks in reach alone (3x before they counted).
        assert!(
            ad.f_max_std_n < fb.f_max_std_n && ad.mae_pct < fb.mae_pct,
            "{f} N: adaptive {ad:?} vs feedback {fb:?}"
        );
    }
}

#[test]
fn on_realistic_mortar_every_brick_counted_adaptive_beats_feedback() {
    // realistic.toml is a stress scenario the paper's data rejects (see the README), so the
    // claim is comparative: every brick counted, the adaptive regulator's mean absolute error and
    // spread are no larger than the paper's feedback's at every F_d. (The bricks it did not
    // report out of reach do not all land within 0.5 %: its verdict after the press judges by the
    // law it identified, which can be off on this plant. See the README.)
    let s = on_axis(Scenario::realistic());
    let forces = [6.0, 7.0, 8.0, 9.0];
    let r = oracle_campaign(&s, &[Method::Feedback, Method::Adaptive], &forces, 20);
    for f in forces {
        let (fb, ad) = (
            cell(&r.cells, Method::Feedback, f),
            cell(&r.cells, Method::Adaptive, f),
        );
        assert_eq!((ad.runs, ad.faults), (20, 0));
        assert!(ad.mae_pct <= fb.mae_pct, "{f} N: {ad:?} vs {fb:?}");
        assert!(ad.f_max_std_n <= fb.f_max_std_n, "{f} N: {ad:?} vs {fb:?}");
        // The gripper gives 0.016 mm at 8 N (500 N/mm): the brick still lands within 0.02 mm.
        assert!(ad.position_error_max_mm <= 0.02, "{f} N: {ad:?}");
        // `unreach` is exactly the presses whose controller said so.
        let said = r
            .presses
            .iter()
            .filter(|p| p.summary.method == Method::Adaptive && p.summary.f_d_n == f)
            .filter(|p| p.summary.unreachable.is_some())
            .count();
        assert_eq!(said, ad.unreach);
    }
}

#[test]
fn with_no_mismatch_and_no_delay_adaptive_is_no_worse_than_feedback() {
    // The paper's simulation settings, plant = model: feedback's home ground.
    let s = on_axis(Scenario::default());
    let forces = [7.0, 8.0, 9.0];
    let c = cells(&s, &[Method::Feedback, Method::Adaptive], &forces, 16);
    for f in forces {
        let (fb, ad) = (cell(&c, Method::Feedback, f), cell(&c, Method::Adaptive, f));
        assert!(ad.oracle_unreach.is_some());
        assert_eq!(
            ad.oracle_unreach, fb.oracle_unreach,
            "{f} N: same bricks in reach"
        );
        // "No worse", up to what 16 bricks can tell apart: a twentieth of a percent of F_d on
        // the mean error, a sixteenth of the 0.08 N load-cell step on the spread.
        assert!(
            ad.mae_pct <= fb.mae_pct + 0.05,
            "{f} N: adaptive {} % vs feedback {} %",
            ad.mae_pct,
            fb.mae_pct
        );
        assert!(
            ad.f_max_std_n <= fb.f_max_std_n + 0.005,
            "{f} N: adaptive std {} vs feedback {}",
            ad.f_max_std_n,
            fb.f_max_std_n
        );
    }
}

#[test]
fn a_force_out_of_some_bricks_reach_is_counted_and_the_rest_run() {
    // The paper's experiment settings pressed at 9 N (Table 3): beyond the reach of the
    // stiffer-looking bricks, which used to abort the whole campaign.
    let s = on_axis(Scenario::named("paper_experiment").unwrap());
    let r = oracle_campaign(&s, &[Method::Feedback, Method::Adaptive], &[9.0], 12);
    for c in &r.cells {
        assert_eq!(c.runs, 12);
        let presses: Vec<_> = r
            .presses
            .iter()
            .filter(|p| p.summary.method == c.method)
            .collect();
        assert_eq!(presses.len(), 12);
        // The oracle's diagnostic is exactly the bricks whose own reach excludes F_d, and
        // `unreach` exactly the presses whose controller said so (its verdict after the press)...
        let outside = |p: &&&trowel_sim::CampaignPress| !p.oracle_reach.unwrap().contains(9.0);
        let out = presses.iter().filter(outside).count();
        assert_eq!(c.oracle_unreach, Some(out), "{:?}", c.method);
        let said = presses
            .iter()
            .filter(|p| p.summary.unreachable.is_some())
            .count();
        assert_eq!(c.unreach, said, "{:?}", c.method);
        // The outcome, not the label: a brick out of reach at 9 N did stay below 9 N, and it
        // is in the mean, which is then below F_d.
        assert!(presses
            .iter()
            .filter(outside)
            .all(|p| p.summary.f_max_n < 9.0));
        assert!(c.f_max_mean_n < 9.0 && c.runs == 12);
        assert!(
            out > 0 && out < 12,
            "{:?}: {out} of 12 out of reach",
            c.method
        );
        assert!(c.f_max_mean_n.is_finite());
        // ...and those bricks still land on x_d. The adaptive controller also gets as close
        // to F_d as its limits allow (its reach's top) and says so; the paper's feedback,
        // which predicts with the prior, stops short of its top by up to 5 %.
        for p in presses.iter().filter(outside) {
            let reach = p.oracle_reach.unwrap();
            assert!(p.summary.completed);
            assert!(p.summary.position_error_mm.abs() <= 0.02);
            if c.method == Method::Adaptive {
                assert!(p.summary.unreachable.is_some(), "brick {}", p.brick);
                assert!(
                    (p.summary.f_max_n - reach.high).abs() <= 0.01 * reach.high,
                    "brick {}: {} N against a reach up to {} N",
                    p.brick,
                    p.summary.f_max_n,
                    reach.high
                );
            }
        }
    }
}

#[test]
fn realistic_constant_pressing_reproduces_the_papers_experiment() {
    // Sec. 3.5: pressing at a constant 1 mm/s gave "8.1333 N, with a standard deviation of
    // 1.4946 N" over "multiple sets". Taking 20 presses (a Table 3 row) as their count, their
    // sampling error is the tolerance: 1.49/√20 = 0.33 N on the mean and 1.49/√38 = 0.24 N on
    // the standard deviation. 400 bricks make ours small against that.
    let s = on_axis(Scenario::realistic());
    let c = cells(&s, &[Method::Constant], &[8.0], 400);
    let constant = cell(&c, Method::Constant, 8.0);
    assert!(
        (constant.f_max_mean_n - 8.13).abs() <= 0.33,
        "mean {}",
        constant.f_max_mean_n
    );
    assert!(
        (constant.f_max_std_n - 1.49).abs() <= 0.24,
        "std {}",
        constant.f_max_std_n
    );
}
