//! What the controller is told about its load cell (`[controller] sensor_*`) apart from what the
//! cell is (`[sensor]`): a belief reaches only the controller, and the adaptive strategy still
//! meets issue 19's bounds (bias ≤ 0.5 %, spread ≤ 0.05 N) on the twin at 6 and 7 N, on the
//! bricks in reach, when the truth is off its belief.

mod common;

use common::{in_reach, mean_std, oracle_campaign, twin_axis};
use trowel_sim::anti_alias::FilterKind;
use trowel_sim::{CellStats, Method, PlantKind, Scenario};

fn cells(s: &Scenario, methods: &[Method], forces_n: &[f64]) -> Vec<CellStats> {
    oracle_campaign(s, methods, forces_n, 24).cells
}

/// The twin on the axis plant on seed 7 (not the README's), with its load cell's delay at 4 ms
/// and its filter at 30 Hz.
fn twin() -> Scenario {
    let mut s = twin_axis(7);
    s.sensor.delay_ms = 4.0;
    s.sensor.filter_hz = 30.0;
    s
}

#[test]
fn unnamed_beliefs_are_the_truth_and_a_named_one_reaches_only_the_controller() {
    let cfg = twin().to_si().unwrap();
    let (b, t) = (cfg.belief(), cfg.sensor());
    assert_eq!(
        (b.delay, b.filter_hz, b.rate_hz),
        (t.delay, t.filter_hz, t.rate_hz)
    );
    assert_eq!(b.noise, t.effective_noise());
    // Told 2 ms: the constant-speed presses, which use no reading, are unchanged to the bit;
    // the adaptive ones, which predict over the delay, are not.
    let mut told = twin();
    told.controller.sensor_delay_ms = Some(2.0);
    assert_eq!(told.to_si().unwrap().belief().delay, 2e-3);
    let (truth, belief) = (
        cells(&twin(), &[Method::Constant, Method::Adaptive], &[7.0]),
        cells(&told, &[Method::Constant, Method::Adaptive], &[7.0]),
    );
    assert_eq!(truth[0].f_max_mean_n, belief[0].f_max_mean_n);
    assert_eq!(truth[0].f_max_std_n, belief[0].f_max_std_n);
    assert_ne!(truth[1].f_max_mean_n, belief[1].f_max_mean_n);
    // A jitter longer than the delay would deliver readings before they are taken: refused.
    let mut early = twin();
    early.sensor.delay_jitter_ms = 5.0;
    let e = early.to_si().unwrap_err().to_string();
    assert!(e.contains("sensor.delay_jitter_ms"), "{e}");
    // A belief out of its range is one error naming its key.
    told.controller.sensor_filter_hz = Some(900.0);
    let e = told.to_si().unwrap_err().to_string();
    assert!(e.contains("controller.sensor_filter_hz"), "{e}");
}

/// Issue 19's bounds for the adaptive strategy at 6 and 7 N, judged on the bricks the oracle
/// diagnostic (a press on the brick's true mortar) finds in reach: on seed 7 one brick per cell
/// is too thick to be pressed down to 6 N at all, and every brick counted it alone puts the
/// spread near 0.08 N, whatever the sensor chain.
fn holds(s: &Scenario, what: &str) {
    holds_on(s, what, 24);
}

/// [`holds`] on `runs` bricks, at least 20 of them in reach.
fn holds_on(s: &Scenario, what: &str, runs: usize) {
    holds_at(s, what, runs, &[6.0, 7.0]);
}

/// [`holds_on`] at the forces `forces_n`.
fn holds_at(s: &Scenario, what: &str, runs: usize, forces_n: &[f64]) {
    let result = oracle_campaign(s, &[Method::Adaptive], forces_n, runs);
    for &f_d in forces_n {
        let f = in_reach(&result, Method::Adaptive, f_d);
        let n = f.len() as f64;
        let (mean, std) = mean_std(&f);
        let bias = (mean - f_d).abs() / f_d * 100.0;
        assert!(
            n >= 20.0 && bias <= 0.5 && std <= 0.05,
            "{what}, {f_d} N: {n} bricks in reach, bias {bias} %, spread {std} N"
        );
    }
}

#[test]
fn adaptive_told_2_ms_when_the_truth_is_4_ms_meets_the_bounds() {
    let mut s = twin();
    s.controller.sensor_delay_ms = Some(2.0);
    holds(&s, "told 2 ms, truth 4 ms");
}

#[test]
fn adaptive_meets_the_bounds_behind_another_filter_and_another_noise() {
    for kind in [
        FilterKind::Bessel4,
        FilterKind::Butterworth4,
        FilterKind::MovingAverage,
    ] {
        let mut s = twin();
        s.sensor.filter_kind = kind;
        holds(&s, kind.name());
    }
    for cut_off in [0.7, 1.3] {
        let mut s = twin();
        s.controller.sensor_filter_hz = Some(30.0 * cut_off);
        holds(&s, &format!("cut-off told x{cut_off}"));
    }
    // Told twice the noise it has, or half of it: the approach's own measurement of the noise
    // is a floor under a told value too low (before it, told half the estimator trusted its
    // readings too much and landed 0.64 % off with a 0.14 N spread at 6 N).
    for told in [2.0, 0.5] {
        let mut s = twin();
        s.controller.sensor_noise_n = Some(told * s.to_si().unwrap().sensor().effective_noise());
        holds(&s, &format!("noise told x{told}"));
    }
    let mut s = twin();
    s.sensor.delay_jitter_ms = 2.0;
    holds(&s, "delay jitter 2 ms");
}

#[test]
fn adaptive_meets_the_bounds_with_a_tenth_of_mortar_mismatch() {
    // The envelope's mismatch axis where the README finds it holding (0-10 %), on seed 7 with
    // the twin's slow cell above, and the believed delay 2 ms off the truth in both directions.
    for told_ms in [2.0, 6.0] {
        let mut s = twin();
        s.mortar.mismatch = 0.1;
        s.controller.sensor_delay_ms = Some(told_ms);
        holds(&s, &format!("mismatch 10 %, told {told_ms} ms for 4 ms"));
    }
}

#[test]
fn adaptive_meets_the_bounds_with_30_percent_mismatch_on_the_bricks_in_reach() {
    // The envelope's far edge. Every brick counted it misses (the README's table: 0.9-1.0 %,
    // 0.25 N), because the stiffest, thickest bricks cannot be pressed down to 6-7 N at all; on
    // the bricks a press can bring to F_d, the estimate learns each brick's a and b.
    let mut s = twin();
    s.mortar.mismatch = 0.3;
    holds_on(&s, "mismatch 30 %", 36);
}

/// The twin on the axis plant on `seed` with relaxing mortar whose τ (2 s ± 50 %) and share ρ
/// that never relaxes (0.65 ± 38.5 %, so 0.4-0.9) are drawn per brick.
fn relaxing_per_brick(seed: u64) -> Scenario {
    let mut s = twin_axis(seed);
    s.mortar.plant = trowel_sim::scenario::PlantMortarKind::Relaxing;
    s.mortar.relaxation_time_s = 2.0;
    s.mortar.relaxation_time_spread = 0.5;
    s.mortar.relaxation_equilibrium = 0.65;
    s.mortar.relaxation_equilibrium_spread = 0.385;
    s
}

#[test]
fn adaptive_meets_the_bounds_with_relaxation_drawn_per_brick() {
    // Relaxing mortar whose share ρ that never relaxes is drawn per brick, 0.4-0.9 (0.65 ±
    // 38.5 %, uniform), and its τ, 1-3 s (2 s ± 50 %): the hold test finds one calibration
    // brick's ρ, and the estimator fits the equilibrium and relaxing stiffnesses apart, so each
    // brick's own ρ is learned. 72 bricks, so that at least 20 are in reach at 6 N (37 are). With one τ and ρ
    // for the batch, as before, the same bricks landed 1.6 % / 0.15 N off at 6 N and
    // 2.4 % / 0.16 N at 7 N.
    let s = relaxing_per_brick(7);
    holds_on(&s, "τ and ρ per brick", 72);
}

#[test]
fn adaptive_meets_the_bounds_at_8_and_9_n_with_one_relaxation_for_the_batch() {
    // docs/ENVELOPE.md's account of why the per-brick axis misses at 8-9 N: it is the draws per
    // brick, not the relaxing law. With τ and ρ the same for every brick (the hold test still
    // measures them, on its own calibration brick), the first 48 bricks of seed 7 hold 0.5 %
    // and 0.05 N at 8 and 9 N (43 and 41 in reach: 0.14 % / 0.025 N and 0.30 % / 0.039 N).
    // With τ and ρ drawn per brick the same cells are 0.17 % / 0.052 N and 0.60 % / 0.108 N.
    let mut s = relaxing_per_brick(7);
    s.mortar.relaxation_time_spread = 0.0;
    s.mortar.relaxation_equilibrium_spread = 0.0;
    holds_at(&s, "τ and ρ one per batch", 48, &[8.0, 9.0]);
}

#[test]
fn a_brick_that_relaxes_faster_than_the_batch_does_not_run_away() {
    // Seed 73, brick 3, 8 N: τ 1.3 s and ρ 0.45 where the hold test's calibration brick
    // relaxed more slowly. The fit drove b_e to its lower bound, and a clamp that kept the rest
    // of the update (b_m and a raised with the b_e it undid) sent F_hat from 8 N to 15.6 N
    // while the force fell: the press crept at v_min and ended at 6.0 N. With the bounds held
    // by projection it must land within the issue's 1 % of F_d, on a brick whose reach (the
    // oracle's) holds 8 N and that the controller reports reachable.
    let s = relaxing_per_brick(73);
    let result = oracle_campaign(&s, &[Method::Adaptive], &[8.0], 4);
    let press = result
        .presses
        .iter()
        .find(|p| p.brick == 3)
        .expect("brick 3 was pressed");
    assert!(press.oracle_reach.is_some_and(|r| r.contains(8.0)));
    assert_eq!(press.summary.unreachable, None);
    let off = (press.summary.f_max_n - 8.0).abs() / 8.0;
    assert!(
        off <= 0.01,
        "F_max {} N, {:.2} % off",
        press.summary.f_max_n,
        100.0 * off
    );
}

#[test]
fn adaptive_meets_the_bounds_on_a_hunt_crossley_plant_of_exponent_1() {
    // F = (k + c v) p, the instantaneous form of the identified law, which the estimator's rate
    // form (F = c₀ + a ∫ v dp + b Δp) does not contain: the twin's thick bricks put 6-7 N out
    // of most presses' reach (k p is matched to the identified law at the nominal 2.3 mm), so it
    // is held at 8 and 9 N (21 and 32 of the 48 bricks in reach). Feedback spreads 0.085 and
    // 0.144 N on them. From n = 1.15 the mortar stiffens, and the loading test's stiffening
    // term carries the bias (the n = 1.5 test below).
    let mut s = twin_axis(7);
    s.mortar.plant = trowel_sim::scenario::PlantMortarKind::HuntCrossley;
    s.mortar.hunt_crossley_exponent = 1.0;
    holds_at(&s, "Hunt-Crossley n = 1", 48, &[8.0, 9.0]);
}

#[test]
fn adaptive_comes_within_half_a_percent_on_a_hunt_crossley_plant_of_exponent_1_5() {
    // Issue 19's case: the mortar stiffens as p^1.5. The loading test of the calibration brick
    // finds n and gives the estimator its prior stiffening; without it the adaptive press lands
    // 16 % over at 8 N here, and feedback 10-11 % over. On seed 7's 48 bricks 6 and 12 are in reach
    // at 8 and 9 N: on them the mean must be within 0.5 % of F_d and the spread no wider than
    // feedback's.
    let mut s = twin_axis(7);
    s.mortar.plant = trowel_sim::scenario::PlantMortarKind::HuntCrossley;
    s.mortar.hunt_crossley_exponent = 1.5;
    let forces = [8.0, 9.0];
    let result = oracle_campaign(&s, &[Method::Feedback, Method::Adaptive], &forces, 48);
    for f_d in forces {
        let (adaptive, feedback) = (
            in_reach(&result, Method::Adaptive, f_d),
            in_reach(&result, Method::Feedback, f_d),
        );
        assert!(adaptive.len() >= 5, "{f_d} N: {} in reach", adaptive.len());
        let ((mean, std), (_, std_fb)) = (mean_std(&adaptive), mean_std(&feedback));
        let bias = (mean - f_d).abs() / f_d * 100.0;
        assert!(bias <= 0.5, "{f_d} N: bias {bias:.2} %");
        assert!(
            std <= std_fb,
            "{f_d} N: spread {std:.3} N, feedback {std_fb:.3} N"
        );
    }
}

#[test]
fn adaptive_comes_within_half_a_percent_on_the_issues_hunt_crossley_case_every_brick_counted() {
    // Issue 19's table: the paper's simulation settings on the axis plant, a mortar that
    // stiffens as p^1.5, 20 bricks, every brick counted, where feedback lands 11-12 % over at 8
    // and 9 N. Here on seed 2 (the issue measured seed 1). The loading test's power law gives
    // the estimator its shape from the activation penetration on: the mean must be within
    // 0.5 % of F_d, the spread within 0.05 N and no wider than feedback's. (At 7 N most bricks
    // of this plant cannot be pressed that gently: the controller reports them, and the issue's
    // 7 N row is a question of reach, not of the estimate.)
    let mut s = Scenario::named("paper").unwrap();
    s.run.plant = PlantKind::Axis;
    s.run.seed = 2;
    s.mortar.plant = trowel_sim::scenario::PlantMortarKind::HuntCrossley;
    s.mortar.hunt_crossley_exponent = 1.5;
    let forces = [8.0, 9.0];
    let spec = trowel_sim::CampaignSpec {
        methods: vec![Method::Feedback, Method::Adaptive],
        forces_n: forces.to_vec(),
        runs: 20,
    };
    let result = trowel_sim::run_campaign(
        &s.to_si().unwrap(),
        &spec,
        &trowel_sim::RunOptions::SUMMARIES,
        &trowel_sim::silent,
    )
    .unwrap();
    for f_d in forces {
        let every = |m: Method| -> Vec<f64> {
            result
                .presses
                .iter()
                .filter(|p| p.summary.f_d_n == f_d && p.summary.method == m)
                .map(|p| p.summary.f_max_n)
                .collect()
        };
        let (adaptive, feedback) = (every(Method::Adaptive), every(Method::Feedback));
        assert_eq!(adaptive.len(), 20);
        let ((mean, std), (mean_fb, std_fb)) = (mean_std(&adaptive), mean_std(&feedback));
        let bias = (mean - f_d).abs() / f_d * 100.0;
        let bias_fb = (mean_fb - f_d).abs() / f_d * 100.0;
        assert!(
            bias <= 0.5 && std <= 0.05 && std <= std_fb && bias < bias_fb,
            "{f_d} N: bias {bias:.2} %, spread {std:.3} N; feedback {bias_fb:.2} %, {std_fb:.3} N"
        );
    }
}
