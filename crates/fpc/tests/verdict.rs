//! The adaptive strategy's verdict after the press (`PressStrategy::verdict`) against Eq. 10 on
//! the plant's own law, evaluated in closed form from the press's activation point: the
//! activation report judges by the prior, the verdict by what the press identified.

use trowel_fpc::{
    Adaptive, AdaptiveConfig, AdaptiveState, PressConfig, PressParams, PressStrategy, Stage,
    Unreachable,
};
use trowel_mortar::plant::{MortarPlant, Rate};
use trowel_mortar::Identified;
use trowel_profile::{reachability, Reach, Travel};

/// The paper's load-cell resolution, N (Sec. 3.1).
const RESOLUTION: f64 = 0.08;

/// A mortar 40 % softer than the controller's prior (the paper's identified law, Sec. 3.2): at
/// the paper's 2.3 mm the prior's range is 5.96-9.73 N (Sec. 3.4.2), the plant's about 3.6-5.8 N.
fn soft_plant() -> Identified<f64> {
    Identified::new(0.6 * 0.305e6, 0.6 * 3.25e3).unwrap()
}

struct Pressed {
    f_max: f64,
    stage: Stage,
    /// What the controller reported on its activation tick.
    at_activation: Option<Unreachable<f64>>,
    /// What it says after the press.
    verdict: Option<Unreachable<f64>>,
    /// Eq. 10 on the plant's law from where the press activated: its true penetration and
    /// force there and the travel left.
    truth: Reach<f64>,
    strategy: Adaptive<f64>,
    state: AdaptiveState<f64>,
}

/// One press of the paper's 2.3 mm brick at `f_d` on the soft plant, read through 0.08 N
/// steps.
fn press(f_d: f64) -> Pressed {
    let params = PressParams::new(PressConfig {
        f_d,
        ..PressConfig::paper()
    })
    .unwrap();
    let cfg = *params.config();
    let ad = Adaptive::new(
        params,
        Identified::paper(),
        AdaptiveConfig::for_period(cfg.dt),
    )
    .unwrap();
    let plant_law = soft_plant();
    let mut plant = Rate::new(plant_law);
    let x_contact = cfg.x_d - (trowel_profile::PAPER_THICKNESS - trowel_profile::PAPER_GAP);
    let mut state = ad.initial_state();
    let (mut x, mut f, mut f_max) = (x_contact - 0.2e-3, 0.0f64, 0.0f64);
    let (mut at_activation, mut truth, mut stage) = (None, None, Stage::Approach);
    for _ in 0..30_000 {
        let reading = (f / RESOLUTION).round() * RESOLUTION;
        let m = trowel_fpc::Measurement {
            x,
            f_c: reading,
            dt: cfg.dt,
        };
        let before = state.press.stage;
        let out = ad.step(&mut state, &m);
        if before == Stage::Approach && matches!(out.stage, Stage::Regulating(_)) {
            at_activation = out.unreachable;
            let limits = trowel_profile::PressLimits {
                v0: state.press.v,
                ..params.limits()
            };
            let travel = Travel::mid_press(x - x_contact, cfg.x_d - x, f).unwrap();
            truth = Some(reachability(&plant_law, &limits, &travel).unwrap());
        }
        x = out.command.x_ref;
        f = plant.step(x - x_contact, out.command.v_ref, cfg.dt);
        f_max = f_max.max(f);
        stage = out.stage;
        if out.stage == Stage::Done && out.command.v_ref == 0.0 {
            break;
        }
    }
    Pressed {
        f_max,
        stage,
        at_activation,
        verdict: ad.verdict(&state),
        truth: truth.expect("the press activated"),
        strategy: ad,
        state,
    }
}

#[test]
fn a_force_the_prior_puts_out_of_reach_is_judged_reachable_after_a_press_that_reaches_it() {
    // 5 N is below the prior's lowest peak (5.96 N) but inside the soft plant's range.
    let r = press(5.0);
    assert!(r.truth.low < 5.0 && 5.0 < r.truth.high, "{:?}", r.truth);
    let reported = r.at_activation.expect("the prior puts 5 N below its range");
    assert!(reported.low > 5.0, "{reported:?}");
    assert_eq!(r.stage, Stage::Done);
    // Within 2 % of F_d on a plant 40 % off the prior (a slow press learns a only roughly).
    assert!((r.f_max - 5.0).abs() < 0.1, "F_max {}", r.f_max);
    assert_eq!(r.verdict, None);
}

#[test]
fn a_force_out_of_the_plants_reach_stays_out_with_the_plants_range() {
    // 3 N is below the soft plant's lowest peak. The verdict's low end is the plant's (Eq. 10
    // in closed form on its law), not the prior's 65 % higher one: a press at v_min pins b,
    // which the slowest profile's peak is made of, to within 1 %. Its high end is the fastest
    // profile's, mostly a's: a press at 0.2 mm/s barely excites a, so a stays near its prior
    // and the high end lies between the plant's and the prior's.
    let r = press(3.0);
    assert!(r.truth.low > 3.0, "{:?}", r.truth);
    let prior = r.at_activation.expect("out of the prior's range too");
    let v = r.verdict.expect("out of the plant's range");
    assert!(
        prior.low > 1.4 * r.truth.low,
        "{prior:?} against {:?}",
        r.truth
    );
    assert!(
        (v.low - r.truth.low).abs() < 0.01 * r.truth.low,
        "{v:?} against {:?}",
        r.truth
    );
    assert!(
        r.truth.high < v.high && v.high < prior.high,
        "{v:?} against {:?}",
        r.truth
    );
}

#[test]
fn a_press_that_did_not_land_keeps_its_activation_report() {
    // The 5 N press of the first test, which learned enough to judge 5 N reachable, with its
    // end made a safe stop instead: its fit is then not trusted, and the activation report
    // (5 N below the prior's range) stands.
    let r = press(5.0);
    assert_eq!(r.verdict, None);
    assert!(r.state.estimator.counts().0 > 0);
    let mut stopped = r.state;
    stopped.press.stage = Stage::SafeStop;
    assert_eq!(r.strategy.verdict(&stopped), r.at_activation);
    assert!(r.at_activation.is_some());
}
