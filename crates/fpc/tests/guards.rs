//! The guards DESIGN.md adds where the paper leaves a gap, each shown on the axis plant.

use trowel_fpc::axis::{run_axis_press, AxisScenario, PressSummary};
use trowel_fpc::{Fault, Feedback, PressConfig, PressParams, Stage};
use trowel_mortar::plant::Rate;
use trowel_mortar::{Identified, MortarModel};
use trowel_profile::{reachability, PressLimits, Travel};

fn run(cfg: PressConfig<f64>, plant_model: Identified<f64>, thickness: f64) -> PressSummary<f64> {
    let fb = Feedback::new(PressParams::new(cfg).unwrap(), Identified::paper());
    run_axis_press(
        &fb,
        &mut Rate::new(plant_model),
        &AxisScenario::with_thickness(thickness),
        |_| {},
    )
}

#[test]
fn desired_force_below_reach_is_reported_and_the_press_still_lands() {
    // At 2.7 mm the slowest finish from activation already gives about
    // 0.5 + 3.25 N/mm · (2.2 − 0.14) mm ≈ 7.2 N, so 7 N cannot be had.
    let s = run(
        PressConfig {
            f_d: 7.0,
            ..PressConfig::paper()
        },
        Identified::paper(),
        2.7e-3,
    );
    let u = s
        .unreachable
        .expect("F_d = 7 N at 2.7 mm must be reported unreachable");
    assert_eq!(u.desired, 7.0);
    assert!(u.low > 7.0 && u.low < 7.6, "low end {}", u.low);
    // The press does the best it can: the low end of the range, at the target.
    assert!(
        (s.f_max - u.low).abs() < 0.05 * u.low,
        "peak {} vs low {}",
        s.f_max,
        u.low
    );
    assert!(s.position_error.abs() <= 1e-6 && s.stage == Stage::Done);
}

#[test]
fn the_reported_range_matches_an_independent_reachability() {
    // Activation at 0.5 N while approaching at 1 mm/s: p = 0.5 / 3.555 N/mm, and the range is the
    // profile crate's over what is left, offset by the force already there.
    let s = run(
        PressConfig {
            f_d: 9.6,
            ..PressConfig::paper()
        },
        Identified::paper(),
        2.3e-3,
    );
    let u = s
        .unreachable
        .expect("9.6 N at 2.3 mm is above the range left at activation");
    let m = Identified::<f64>::paper();
    // The press starts at rest 0.2 mm above contact and ramps to 1 mm/s at A_m (0.1 mm/s a
    // tick); the first tick at which F > 0.5 N, with F growing by (a v + b) dp.
    let (mut x, mut v, mut f, mut p_act) = (-0.2e-3f64, 0.0f64, 0.0f64, 0.0f64);
    while f <= 0.5 {
        v = (v + 0.1 * 1e-3).min(1e-3);
        let x_new = x + v * 1e-3;
        if x_new > 0.0 {
            f += (3.05e5 * v + 3.25e3) * (x_new - x.max(0.0));
            p_act = x_new;
        }
        x = x_new;
    }
    let f_act = m.force(p_act, 1e-3);
    let travel = Travel::mid_press(p_act, 1.8e-3 - p_act, f_act).unwrap();
    let r = reachability(&m, &PressLimits::paper(), &travel).unwrap();
    assert!(
        (u.low - r.low).abs() < 1e-3 && (u.high - r.high).abs() < 1e-3,
        "{u:?} vs {r:?}"
    );
}

#[test]
fn over_force_aborts_into_a_safe_stop() {
    // A plant three times stiffer than the model, with a low abort limit.
    let stiff = Identified::new(3.05e5, 3.0 * 3.25e3).unwrap();
    let cfg = PressConfig {
        f_abort: 9.0,
        ..PressConfig::paper()
    };
    let s = run(cfg, stiff, 2.7e-3);
    assert_eq!(s.stage, Stage::SafeStop);
    assert!(
        matches!(s.fault, Some(Fault::OverForce { limit, .. }) if limit == 9.0),
        "{:?}",
        s.fault
    );
    assert_eq!(s.v_final, 0.0);
    assert!(s.position_error < 0.0, "stopped short of x_d");
}

#[test]
fn with_the_guard_off_table_1_runs_as_printed() {
    // No landing guard: the press ends on the first tick with Δx <= 0 and brakes at A_m from
    // there, so it may pass x_d by at most one tick of travel plus that braking distance.
    let cfg = PressConfig {
        overshoot_guard: false,
        ..PressConfig::paper()
    };
    for l in [2.3e-3, 2.7e-3] {
        let s = run(cfg, Identified::paper(), l);
        assert!((s.f_max - 8.0).abs() <= 0.01 * 8.0, "peak {}", s.f_max);
        assert!(
            s.position_error >= 0.0 && s.position_error < 1e-6,
            "overshoot {}",
            s.position_error
        );
        assert_eq!(s.stage, Stage::Done);
    }
}

#[test]
fn a_softer_plant_than_the_model_still_finishes_on_the_target() {
    // Model mismatch: the real mortar is 30 % softer, so the estimate is high all the way and
    // Case 2 brakes hard; the creep speed still brings the brick to x_d.
    let soft = Identified::new(0.7 * 3.05e5, 0.7 * 3.25e3).unwrap();
    let s = run(
        PressConfig {
            f_d: 6.0,
            ..PressConfig::paper()
        },
        soft,
        2.3e-3,
    );
    assert_eq!(s.stage, Stage::Done);
    assert!(s.position_error.abs() <= 1e-6 && s.v_final == 0.0);
    assert!(s.duration < 30.0);
}
