//! A running press's state through JSON before every tick, for each strategy: the press
//! continued from the state read back is the uninterrupted one, bit for bit, to its landing or
//! its safe stop. NaN marks a value not known yet (the reference before the first tick, the
//! hold position before a stop), and JSON has none: such a field goes as null and comes back
//! as NaN. serde_json reads floats back bit for bit only with its `float_roundtrip` feature
//! (this crate's dev-dependency has it); without it, a reference may come back an ulp off.
#![cfg(feature = "serde")]

use serde::{de::DeserializeOwned, Serialize};
use trowel_fpc::{
    Adaptive, AdaptiveConfig, ConstantVelocity, Feedback, FeedforwardPlayback, Measurement,
    PressConfig, PressParams, PressStrategy, Stage, Unreachable,
};
use trowel_mortar::Identified;

/// The paper's press on a rate-law mortar 15 % stiffer than the model, in contact at −2 mm from
/// 0.2 mm above; from tick `dies` on, the load cell reads 0 (a safe stop). Each tick's output
/// and state as Debug text (which writes every bit of a float but a NaN's payload), the state
/// sent through JSON before every tick when `json`; how many of the JSON texts held a null; and
/// the stage it ended in.
fn press<S: PressStrategy<f64>>(s: &S, json: bool, dies: usize) -> (Vec<String>, usize, Stage)
where
    S::State: Serialize + DeserializeOwned + core::fmt::Debug,
{
    let dt = s.params().config().dt;
    let (a, b) = (1.15 * 3.05e5, 1.15 * 3.25e3);
    let x_contact = -2.0e-3;
    let (mut x, mut f) = (x_contact - 0.2e-3, 0.0f64);
    let mut state = s.initial_state();
    let (mut seen, mut nulls, mut after_end) = (Vec::new(), 0, 0);
    let mut stage = Stage::Approach;
    for k in 0..6_000 {
        if json {
            let text = serde_json::to_string(&state).unwrap();
            nulls += usize::from(text.contains("null"));
            let back: S::State = serde_json::from_str(&text)
                .unwrap_or_else(|e| panic!("tick {k}: {e} reading back {text}"));
            assert_eq!(format!("{back:?}"), format!("{state:?}"), "tick {k}");
            state = back;
        }
        let f_c = if k >= dies { 0.0 } else { f };
        let out = s.step(&mut state, &Measurement { x, f_c, dt });
        seen.push(format!("{out:?} {state:?}"));
        stage = out.stage;
        if matches!(out.stage, Stage::Done | Stage::SafeStop) {
            after_end += 1;
            if after_end > 300 {
                break;
            }
        }
        let x_new = out.command.x_ref;
        if x_new > x_contact {
            f += (a * out.command.v_ref + b) * (x_new - x.max(x_contact));
        }
        x = x_new;
    }
    assert!(after_end > 300, "the press neither landed nor stopped");
    (seen, nulls, stage)
}

/// Every strategy's press continues from JSON as it would have, landing and in a safe stop.
fn holds<S: PressStrategy<f64>>(name: &str, s: &S)
where
    S::State: Serialize + DeserializeOwned + core::fmt::Debug,
{
    for (dies, end) in [(usize::MAX, Stage::Done), (600, Stage::SafeStop)] {
        let (whole, _, stage) = press(s, false, dies);
        assert_eq!(stage, end, "{name}, cell dies at {dies}");
        let (restored, nulls, _) = press(s, true, dies);
        assert!(
            nulls > 0,
            "{name}: no state held a NaN, so none went through JSON"
        );
        assert_eq!(whole.len(), restored.len(), "{name}, cell dies at {dies}");
        for (k, (w, r)) in whole.iter().zip(&restored).enumerate() {
            assert_eq!(w, r, "{name}, cell dies at {dies}: tick {k}");
        }
    }
}

#[test]
fn every_strategy_s_running_state_round_trips_through_json() {
    let params = || PressParams::new(PressConfig::paper()).unwrap();
    let model = Identified::<f64>::paper();
    holds("constant", &ConstantVelocity::at_v0(params()));
    holds(
        "feedforward",
        &FeedforwardPlayback::nearest(params(), &model, 2.3e-3, 0.5e-3).unwrap(),
    );
    holds("feedback", &Feedback::new(params(), model));
    // Told of a filtered, delayed, slower cell: the filter's and the delay ring's states too.
    let told = AdaptiveConfig {
        sensor_delay: 2e-3,
        sensor_filter_hz: 50.0,
        sensor_rate_hz: 100.0,
        ..AdaptiveConfig::for_period(1e-3)
    };
    holds("adaptive", &Adaptive::new(params(), model, told).unwrap());
    // Told of a power-shaped stiffening: the shape at the target, fixed at activation, too.
    let shaped = AdaptiveConfig {
        stiffening: 1.5e6,
        stiffening_exponent: 1.5,
        stiffening_origin: 2.2e-4,
        ..AdaptiveConfig::for_period(1e-3)
    };
    holds("shaped", &Adaptive::new(params(), model, shaped).unwrap());
}

#[test]
fn a_reach_with_no_range_goes_as_nulls_and_comes_back_nan() {
    // A press that could not stop within the travel left has no reachable range: its ends are
    // NaN. Written as nulls, read back as NaN; a range with ends is written as numbers.
    let none = Unreachable {
        desired: 8.0,
        low: f64::NAN,
        high: f64::NAN,
    };
    let text = serde_json::to_string(&none).unwrap();
    assert_eq!(text, r#"{"desired":8.0,"low":null,"high":null}"#);
    let back: Unreachable<f64> = serde_json::from_str(&text).unwrap();
    assert_eq!(back.desired, 8.0);
    assert!(back.low.is_nan() && back.high.is_nan());
    let range = Unreachable {
        desired: 8.0f32,
        low: 3.25,
        high: 7.5,
    };
    let text = serde_json::to_string(&range).unwrap();
    assert_eq!(text, r#"{"desired":8.0,"low":3.25,"high":7.5}"#);
    assert_eq!(
        serde_json::from_str::<Unreachable<f32>>(&text).unwrap(),
        range
    );
}
