//! Property tests: random and hostile measurements (NaN, ±inf, negative and huge forces,
//! positions past the target, zero or wild δt) never produce a non-finite command, a velocity or
//! acceleration beyond the limits, or, with the guard on, a position past x_d.
//! Cases: `PROPTEST_CASES` (the test script runs 10⁵; for 10⁷ run
//! `PROPTEST_CASES=10000000 cargo test --release -p trowel-fpc --test hostile`).

use proptest::prelude::*;
use trowel_fpc::{
    Adaptive, AdaptiveConfig, ConstantVelocity, Feedback, FeedforwardPlayback, Measurement,
    PressConfig, PressParams, PressStrategy, Real, Stage,
};
use trowel_mortar::Identified;

fn hostile_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -5e-3..5e-3f64,
        2 => -50.0..50.0f64,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(0.0),
        1 => Just(1e300),
        1 => Just(-1e300),
        1 => any::<f64>(),
    ]
}

fn hostile_dt() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => Just(1e-3),
        2 => 1e-6..1e-2f64,
        1 => Just(0.0),
        1 => Just(-1e-3),
        1 => Just(f64::NAN),
        1 => Just(1.0),
    ]
}

fn measurement() -> impl Strategy<Value = Measurement<f64>> {
    (hostile_f64(), hostile_f64(), hostile_dt()).prop_map(|(x, f_c, dt)| Measurement { x, f_c, dt })
}

/// Checks one tick's output against the limits the controller promises.
fn check<T: Real>(
    cfg: &PressConfig<T>,
    v_prev: T,
    m: &Measurement<T>,
    out: &trowel_fpc::Output<T>,
) -> Result<(), TestCaseError> {
    let c = out.command;
    prop_assert!(
        c.x_ref.is_finite() && c.v_ref.is_finite() && c.a_ref.is_finite(),
        "non-finite {c:?} for {m:?}"
    );
    prop_assert!(
        c.v_ref >= T::zero() && c.v_ref <= cfg.v_max,
        "v_ref {:?} outside [0, v_max]",
        c.v_ref
    );
    // f32 rounds (v − v_prev)/δt at a few ulps; f64 holds to 1e-9.
    let slack = T::one() + T::lit(1e-9).at_least(T::epsilon() * T::lit(64.0));
    prop_assert!(
        c.a_ref.abs() <= cfg.a_m * slack,
        "a_ref {:?} beyond A_m for {m:?}",
        c.a_ref
    );
    let dt_ok = m.dt > T::zero() && m.dt <= cfg.dt * T::lit(10.0);
    let dt = if dt_ok { m.dt } else { cfg.dt };
    prop_assert!(
        (c.v_ref - v_prev).abs()
            <= cfg.a_m * dt * slack + T::lit(1e-15) + v_prev.abs() * T::epsilon() * T::lit(4.0),
        "velocity jump {v_prev:?} -> {:?}",
        c.v_ref
    );
    if cfg.overshoot_guard {
        prop_assert!(c.x_ref <= cfg.x_d, "x_ref {:?} past x_d", c.x_ref);
    }
    if out.fault.is_some() {
        prop_assert_eq!(out.stage, Stage::SafeStop);
    }
    prop_assert!(
        out.f_hat.is_none_or(|f| f.is_finite()) && out.x_b.is_none_or(|x| x.is_finite()),
        "non-finite diagnostics {out:?} for {m:?}"
    );
    Ok(())
}

fn run<S: PressStrategy<f64>>(s: &S, seq: &[Measurement<f64>]) -> Result<(), TestCaseError> {
    let cfg = s.params().config();
    let mut state = s.initial_state();
    for m in seq {
        let v_prev = state.as_ref().v;
        let out = s.step(&mut state, m);
        check(cfg, v_prev, m, &out)?;
        prop_assert_eq!(state.as_ref().v, out.command.v_ref);
    }
    Ok(())
}

/// The adaptive strategy told of a 100 Hz load cell behind a 50 Hz filter and 2 ms of delay;
/// `shaped`: and of a batch stiffening as p^1.5 from 0.2 mm (the power shape's code paths).
fn adaptive<T: Real>(guard: bool, shaped: bool) -> Adaptive<T> {
    let params = PressParams::new(PressConfig {
        overshoot_guard: guard,
        ..PressConfig::paper()
    })
    .unwrap();
    let cfg = AdaptiveConfig {
        sensor_delay: T::lit(2e-3),
        sensor_filter_hz: T::lit(50.0),
        sensor_rate_hz: T::lit(100.0),
        stiffening: T::lit(if shaped { 2e6 } else { 0.0 }),
        stiffening_exponent: T::lit(1.5),
        stiffening_origin: T::lit(if shaped { 2e-4 } else { 0.0 }),
        ..AdaptiveConfig::for_period(T::lit(1e-3))
    };
    Adaptive::new(params, Identified::paper(), cfg).unwrap()
}

/// A whole press on a rate-form plant whose mortar is `scale` times the model, with a hostile
/// reading replacing the true one on every tick in `bad` (and noise on the others): every tick
/// within the limits, and the press ends at rest (done, or a safe stop after a fault).
fn whole_press<T: Real, S: PressStrategy<T>>(
    s: &S,
    scale: (f64, f64),
    thickness: f64,
    bad: &[(usize, f64)],
) -> Result<(), TestCaseError> {
    let cfg = *s.params().config();
    let mut state = s.initial_state();
    let (a, b) = (3.05e5 * scale.0, 3.25e3 * scale.1);
    let x_contact = -(thickness - 0.5e-3);
    let (mut x, mut f, mut v) = (x_contact - 0.2e-3, 0.0f64, 0.0f64);
    for k in 0..40_000 {
        let reading = bad
            .iter()
            .find(|(at, _)| *at == k)
            .map_or(f + 0.01 * ((k * 7919 % 13) as f64 - 6.0) / 6.0, |(_, r)| *r);
        let m = Measurement {
            x: T::lit(x),
            f_c: T::lit(reading),
            dt: cfg.dt,
        };
        let v_prev = state.as_ref().v;
        let out = s.step(&mut state, &m);
        check(&cfg, v_prev, &m, &out)?;
        let x_new = out.command.x_ref.to_f64_lossless();
        v = out.command.v_ref.to_f64_lossless();
        if x_new > x_contact {
            f += (a * v + b) * (x_new - x.max(x_contact));
        }
        x = x_new;
        if matches!(out.stage, Stage::Done | Stage::SafeStop) && v == 0.0 {
            return Ok(());
        }
    }
    prop_assert!(false, "the press did not end: v = {v}, x = {x}");
    Ok(())
}

fn params(guard: bool) -> PressParams<f64> {
    PressParams::new(PressConfig {
        overshoot_guard: guard,
        ..PressConfig::paper()
    })
    .unwrap()
}

proptest! {
    // PROPTEST_CASES sets the count (256 by default; scripts/test.sh runs 100 000).
    #![proptest_config(ProptestConfig::default())]

    #[test]
    fn feedback_survives_hostile_sequences(seq in prop::collection::vec(measurement(), 1..40), guard in any::<bool>()) {
        run(&Feedback::new(params(guard), Identified::paper()), &seq)?;
    }

    #[test]
    fn feedforward_survives_hostile_sequences(seq in prop::collection::vec(measurement(), 1..40)) {
        let ff = FeedforwardPlayback::new(params(true), &Identified::paper(), 2.3e-3, 0.5e-3).unwrap();
        run(&ff, &seq)?;
    }

    #[test]
    fn constant_survives_hostile_sequences(seq in prop::collection::vec(measurement(), 1..40)) {
        run(&ConstantVelocity::at_v0(params(true)), &seq)?;
    }

    #[test]
    fn adaptive_survives_hostile_sequences(seq in prop::collection::vec(measurement(), 1..40), guard in any::<bool>(), shaped in any::<bool>()) {
        run(&adaptive::<f64>(guard, shaped), &seq)?;
    }

    /// Whole presses, not only first ticks: random mortar (±40 %) and thickness, hostile
    /// readings at random ticks, in f64 and f32, for the adaptive strategy and the paper's.
    #[test]
    fn whole_presses_stay_within_the_limits(
        sa in 0.6..1.4f64, sb in 0.6..1.4f64, thickness in 1.0e-3..4.0e-3f64,
        bad in prop::collection::vec((0usize..4000, hostile_f64()), 0..6),
        guard in any::<bool>(), shaped in any::<bool>(),
    ) {
        whole_press(&adaptive::<f64>(guard, shaped), (sa, sb), thickness, &bad)?;
        whole_press(&adaptive::<f32>(guard, shaped), (sa, sb), thickness, &bad)?;
        whole_press(&Feedback::new(params(guard), Identified::paper()), (sa, sb), thickness, &bad)?;
    }

    /// A plausible press (contact force rising with penetration) interrupted by one hostile
    /// reading: the press ends in SafeStop with the fault reported, and still within limits.
    #[test]
    fn one_bad_reading_mid_press_brings_a_safe_stop(at in 5usize..400, bad in prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(50.0)]) {
        let fb = Feedback::new(params(true), Identified::paper());
        let cfg = *fb.params().config();
        let mut state = fb.initial_state();
        let (mut x, mut f) = (-2.0e-3, 0.0);
        let mut stage = state.stage;
        for k in 0..3000 {
            let m = Measurement { x, f_c: if k == at { bad } else { f }, dt: 1e-3 };
            let v_prev = state.v;
            let out = fb.step(&mut state, &m);
            check(&cfg, v_prev, &m, &out)?;
            x = out.command.x_ref;
            f = 3.555e3 * (x + 1.8e-3).max(0.0);
            stage = out.stage;
        }
        prop_assert_eq!(stage, Stage::SafeStop);
        prop_assert!(state.fault.is_some());
        prop_assert_eq!(state.v, 0.0);
    }
}

#[test]
fn f32_controller_holds_the_limits_on_a_sweep_of_hostile_values() {
    let p = PressParams::new(PressConfig::<f32>::paper()).unwrap();
    let fb = Feedback::new(p, Identified::<f32>::paper());
    let values = [f32::NAN, f32::INFINITY, -1.0, 0.0, 1e-3, -1.9e-3, 7.0, 1e30];
    for &x in &values {
        for &f_c in &values {
            for &dt in &[1e-3f32, 0.0, f32::NAN] {
                let mut state = fb.initial_state();
                let m = Measurement { x, f_c, dt };
                let v_prev = state.v;
                let out = fb.step(&mut state, &m);
                check(p.config(), v_prev, &m, &out).unwrap();
            }
        }
    }
}
