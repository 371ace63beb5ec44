//! `AnyStrategy` is the strategy it holds: the same press bit for bit, tick by tick, and a
//! state of another strategy's kind is reported by `try_step` (the C ABI's `Uninitialized`) or
//! restarts the strategy's own press in `step`.

use trowel_fpc::axis::{run_axis_press, AxisScenario};
use trowel_fpc::{
    Adaptive, AdaptiveConfig, AnyState, AnyStrategy, ConstantVelocity, Feedback,
    FeedforwardPlayback, Measurement, Method, PressConfig, PressParams, PressStrategy, Stage,
};
use trowel_mortar::plant::Rate;
use trowel_mortar::Identified;

fn trace<S: PressStrategy<f64>>(s: &S) -> Vec<(u64, u64, Stage)> {
    let mut plant = Rate::new(Identified::paper());
    let mut ticks = Vec::new();
    run_axis_press(s, &mut plant, &AxisScenario::with_thickness(2.5e-3), |t| {
        ticks.push((t.x.to_bits(), t.f.to_bits(), t.output.stage))
    });
    ticks
}

#[test]
fn each_variant_presses_as_the_strategy_it_holds() {
    let params = PressParams::new(PressConfig::<f64>::paper()).unwrap();
    let m = Identified::paper();
    let ff = FeedforwardPlayback::new(params, &m, 2.3e-3, 0.5e-3).unwrap();
    let ad = Adaptive::new(params, m, AdaptiveConfig::for_period(1e-3)).unwrap();
    let cv = ConstantVelocity::at_v0(params);
    let fb = Feedback::new(params, m);
    let cases = [
        (
            trace(&cv),
            trace(&AnyStrategy::Constant(cv)),
            Method::Constant,
        ),
        (
            trace(&ff),
            trace(&AnyStrategy::Feedforward(ff)),
            Method::Feedforward,
        ),
        (
            trace(&fb),
            trace(&AnyStrategy::Feedback(fb)),
            Method::Feedback,
        ),
        (
            trace(&ad),
            trace(&AnyStrategy::Adaptive(ad)),
            Method::Adaptive,
        ),
    ];
    for (inner, any, method) in cases {
        assert!(inner.len() > 300, "{method}");
        assert_eq!(inner, any, "{method}");
    }
    assert_eq!(AnyStrategy::Adaptive(ad).method(), Method::Adaptive);
    for m in Method::ALL {
        assert_eq!(Method::from_name(m.name()), Some(m));
        assert_eq!(m.name().parse::<Method>(), Ok(m));
    }
    assert!("pid".parse::<Method>().is_err());
}

#[test]
fn a_foreign_state_is_reported_or_restarts_the_own_press() {
    let params = PressParams::new(PressConfig::<f64>::paper()).unwrap();
    let m = Identified::paper();
    let fb = AnyStrategy::Feedback(Feedback::new(params, m));
    let ad =
        AnyStrategy::Adaptive(Adaptive::new(params, m, AdaptiveConfig::for_period(1e-3)).unwrap());
    let tick = Measurement {
        x: -2.0e-3,
        f_c: 0.0,
        dt: 1e-3,
    };
    let mut foreign = ad.initial_state();
    assert!(fb.try_step(&mut foreign, &tick).is_none());
    assert!(matches!(foreign, AnyState::Adaptive(_)), "try_step left it");
    // step starts feedback's own press: the same output as from its own initial state.
    let mut own = fb.initial_state();
    let expected = fb.step(&mut own, &tick);
    assert_eq!(fb.step(&mut foreign, &tick), expected);
    // NaN fields (times not yet reached) make `==` false: compare what they print.
    assert_eq!(format!("{foreign:?}"), format!("{own:?}"));
}
