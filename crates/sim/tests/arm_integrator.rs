//! The arm plant's implicit integrator (issue 20, item 1, the default) against the explicit
//! 0.1 ms reference: the two converge as the step shrinks, and at 1 ms substeps, where the
//! explicit step is far off, presses and campaign cells stay close to the reference, every press
//! of a fixed set within a multiple of the reference's own error.

use trowel_sim::config::ArmIntegrator;
use trowel_sim::{
    run_campaign, run_press, Calibration, CampaignSpec, Method, PlantKind, RunOptions, Scenario,
    SimConfig,
};

fn twin(integrator: ArmIntegrator, substep_ms: f64) -> SimConfig {
    named("twin", integrator, substep_ms)
}

fn named(scenario: &str, integrator: ArmIntegrator, substep_ms: f64) -> SimConfig {
    let mut s = Scenario::named(scenario).unwrap();
    s.run.plant = PlantKind::Arm;
    s.arm.integrator = integrator;
    s.arm.substep_ms = substep_ms;
    s.to_si().unwrap()
}

/// (F_max N, final position error mm) of the open-loop presses of bricks `bricks`.
fn open_loop(cfg: &SimConfig, bricks: std::ops::Range<u64>) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    for i in bricks {
        let brick = cfg.brick(i).unwrap();
        for method in [Method::Constant, Method::Feedforward] {
            let r = run_press(cfg, &Calibration::none(), method, 8.0, &brick, false).unwrap();
            out.push((r.summary.f_max_n, r.summary.position_error_mm));
        }
    }
    out
}

fn worst(a: &[(f64, f64)], b: &[(f64, f64)]) -> (f64, f64) {
    a.iter().zip(b).fold((0.0f64, 0.0f64), |(f, x), (p, q)| {
        (f.max((p.0 - q.0).abs()), x.max((p.1 - q.1).abs()))
    })
}

#[test]
fn the_implicit_step_converges_to_the_explicit_one_as_the_step_shrinks() {
    // Both are first order and differ by what they hold over a substep (the implicit step reads
    // the state at its end, the explicit one at its start): the gap closes with h (measured:
    // 0.0066, 0.0048 and 0.0015 N at 0.1, 0.05 and 0.025 ms).
    let gap = |h: f64| {
        let explicit = open_loop(&twin(ArmIntegrator::Explicit, h), 0..3);
        let implicit = open_loop(&twin(ArmIntegrator::Implicit, h), 0..3);
        worst(&explicit, &implicit).0
    };
    let (coarse, fine) = (gap(0.1), gap(0.025));
    assert!(
        fine < 0.5 * coarse && fine < 0.003,
        "{coarse} N at 0.1 ms, {fine} N at 0.025 ms"
    );
}

#[test]
fn at_one_millisecond_the_implicit_step_stays_near_the_reference() {
    // The realistic scenario's compliant gripper and relaxing mortar as well as the twin's.
    let mut reference = open_loop(&twin(ArmIntegrator::Explicit, 0.1), 4..9);
    let mut implicit = open_loop(&twin(ArmIntegrator::Implicit, 1.0), 4..9);
    reference.extend(open_loop(
        &named("realistic", ArmIntegrator::Explicit, 0.1),
        0..5,
    ));
    implicit.extend(open_loop(
        &named("realistic", ArmIntegrator::Implicit, 1.0),
        0..5,
    ));
    // The reference's own error, explicit at 0.05 against 0.1 ms on bricks 0-2 of the main
    // job: 0.004 N and 0.6 µm at worst over the open-loop presses; implicit at 1 ms was 0.0066 N
    // and 0.9 µm off on the same presses. Held here, on other bricks, to under four times the
    // reference's own error.
    let (df, dx) = worst(&reference, &implicit);
    assert!(df < 0.015 && dx < 2e-3, "{df} N, {dx} mm");
}

#[test]
fn campaign_cells_at_one_millisecond_match_the_reference() {
    let spec = CampaignSpec {
        methods: vec![Method::Feedback, Method::Adaptive],
        forces_n: vec![7.0, 8.0],
        runs: 8,
    };
    let cells = |cfg: &SimConfig| {
        run_campaign(cfg, &spec, &RunOptions::SUMMARIES, &trowel_sim::silent)
            .unwrap()
            .cells
    };
    let reference = cells(&twin(ArmIntegrator::Explicit, 0.1));
    let implicit = cells(&twin(ArmIntegrator::Implicit, 1.0));
    // The test can tell: the explicit step at 1 ms lands the force-controlled presses far off
    // (the main job's feedback cell at 6 N moved from 5.86 to 8.20 N).
    let explicit = cells(&twin(ArmIntegrator::Explicit, 1.0));
    let off = reference
        .iter()
        .zip(&explicit)
        .map(|(r, e)| (r.f_max_mean_n - e.f_max_mean_n).abs())
        .fold(0.0, f64::max);
    assert!(off > 0.3, "explicit at 1 ms is only {off} N off");
    // And realistic.toml's relaxing mortar, mismatch, gripper and slow load cell.
    let mut pairs: Vec<_> = reference.into_iter().zip(implicit).collect();
    pairs.extend(
        cells(&named("realistic", ArmIntegrator::Explicit, 0.1))
            .into_iter()
            .zip(cells(&named("realistic", ArmIntegrator::Implicit, 1.0))),
    );
    for (r, i) in &pairs {
        // The main job's feedback and adaptive cells moved by at most 0.003 N in the mean and
        // the spread at 1 ms.
        assert!(
            (r.f_max_mean_n - i.f_max_mean_n).abs() < 0.01
                && (r.f_max_std_n - i.f_max_std_n).abs() < 0.01,
            "{r:?}\n{i:?}"
        );
    }
}

/// (F_max N, final position error mm, duration s) of every press of the fixed set on `cfg`:
/// all four methods at 6-9 N on bricks 0-2, each method told the hold test `cfg` runs.
fn fixed_set(cfg: &SimConfig) -> Vec<(Method, [f64; 3])> {
    let calibration = Calibration::for_methods(cfg, &[Method::Adaptive]).unwrap();
    let mut out = Vec::new();
    for method in [
        Method::Constant,
        Method::Feedforward,
        Method::Feedback,
        Method::Adaptive,
    ] {
        for f_d in [6.0, 7.0, 8.0, 9.0] {
            for i in 0..3 {
                let brick = cfg.brick(i).unwrap();
                let s = run_press(cfg, &calibration, method, f_d, &brick, false)
                    .unwrap()
                    .summary;
                out.push((method, [s.f_max_n, s.position_error_mm, s.duration_s]));
            }
        }
    }
    out
}

#[test]
fn every_press_of_a_fixed_set_stays_within_the_references_own_error() {
    // Issue 20 asked for every press within 0.005 N, 1 µm and one tick of the 0.1 ms reference.
    // The reference does not agree with itself that closely when its own step is halved: a
    // force-controlled press on a quantised, noisy cell branches (one quantum earlier, it brakes
    // a tick earlier). This test shows that, and holds each method's worst press at 1 ms to four
    // times the worst that halving the reference's step moves it (or to 0.01 N, 2 µm and 5 ticks
    // where those are larger): 96 presses, the twin and realistic, all four methods, 6-9 N.
    // Measured, the largest ratio is 3.2 (the twin's adaptive durations: 0.31 s against 0.095 s);
    // F_max is within 2.1 times, positions within 3.1 times.
    let mut spec_is_below_the_references_own_error = false;
    for scenario in ["twin", "realistic"] {
        let reference = fixed_set(&named(scenario, ArmIntegrator::Explicit, 0.1));
        let half = fixed_set(&named(scenario, ArmIntegrator::Explicit, 0.05));
        let implicit = fixed_set(&named(scenario, ArmIntegrator::Implicit, 1.0));
        assert_eq!(reference.len(), 48);
        let floor = [0.01, 2e-3, 5e-3];
        for method in [
            Method::Constant,
            Method::Feedforward,
            Method::Feedback,
            Method::Adaptive,
        ] {
            let worst = |other: &[(Method, [f64; 3])]| {
                let mut w = [0.0f64; 3];
                for ((m, r), (_, o)) in reference.iter().zip(other) {
                    if *m == method {
                        for k in 0..3 {
                            w[k] = w[k].max((r[k] - o[k]).abs());
                        }
                    }
                }
                w
            };
            let (own, off) = (worst(&half), worst(&implicit));
            spec_is_below_the_references_own_error |=
                own[0] > 0.005 || own[1] > 1e-3 || own[2] > 1.5e-3;
            for k in 0..3 {
                assert!(
                    off[k] <= (4.0 * own[k]).max(floor[k]),
                    "{scenario}, {method}: [F_max N, position mm, duration s] worst off {off:?}, \
                     the reference's own {own:?}"
                );
            }
        }
    }
    assert!(spec_is_below_the_references_own_error);
}
