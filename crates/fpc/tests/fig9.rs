//! Fig. 9 on the axis plant: the feedback controller reaches F_d at every thickness and lands on
//! x_d; feedforward playback misses F_d when the thickness is not the nominal one.

use trowel_fpc::axis::{run_axis_press, AxisScenario, PressSummary};
use trowel_fpc::{
    ConstantVelocity, Feedback, FeedforwardPlayback, PressConfig, PressParams, PressStrategy, Real,
    Stage,
};
use trowel_mortar::plant::Rate;
use trowel_mortar::Identified;

fn press<T: Real, S: PressStrategy<T>>(strategy: &S, thickness_mm: f64) -> PressSummary<T> {
    let mut plant = Rate::new(Identified::<T>::paper());
    let cfg = *strategy.params().config();
    let (a_m, dt, x_d) = (
        cfg.a_m.to_f64_lossless(),
        cfg.dt.to_f64_lossless(),
        cfg.x_d.to_f64_lossless(),
    );
    let (mut v_prev, mut worst_dv, mut furthest) = (0.0f64, 0.0f64, f64::NEG_INFINITY);
    let s = run_axis_press(
        strategy,
        &mut plant,
        &AxisScenario::with_thickness(T::lit(thickness_mm * 1e-3)),
        |t| {
            let v = t.v.to_f64_lossless();
            worst_dv = worst_dv.max((v - v_prev).abs());
            furthest = furthest.max(t.x.to_f64_lossless());
            v_prev = v;
        },
    );
    // The plant tracks the reference exactly, so landing on x_d alone proves little: the brick
    // must get there braking within A_m (no last-tick stop from speed) and never pass x_d.
    assert!(
        worst_dv <= a_m * dt * (1.0 + 1e-4),
        "{thickness_mm} mm: a velocity step of {worst_dv:e} m/s in one tick exceeds A_m dt {:e}",
        a_m * dt
    );
    assert!(
        furthest <= x_d + 1e-9,
        "{thickness_mm} mm: passed x_d by {:e} m",
        furthest - x_d
    );
    s
}

fn feedback<T: Real>(f_d: f64) -> Feedback<T, Identified<T>> {
    let cfg = PressConfig {
        f_d: T::lit(f_d),
        ..PressConfig::paper()
    };
    Feedback::new(PressParams::new(cfg).unwrap(), Identified::paper())
}

/// F_d within 1 %, x_d within 1 µm, at rest, done (and, checked in `press`, landed within A_m
/// without passing x_d).
fn assert_fig9<T: Real>(s: &PressSummary<T>, f_d: f64, what: &str) {
    let f = s.f_max.to_f64_lossless();
    assert!(
        (f - f_d).abs() <= 0.01 * f_d,
        "{what}: peak {f:.4} N for F_d {f_d} N"
    );
    assert!(
        s.position_error.to_f64_lossless().abs() <= 1e-6,
        "{what}: position error {:?}",
        s.position_error
    );
    assert_eq!(s.v_final, T::zero(), "{what}");
    assert_eq!(s.stage, Stage::Done, "{what}");
    assert!(
        s.fault.is_none() && s.unreachable.is_none(),
        "{what}: {:?} {:?}",
        s.fault,
        s.unreachable
    );
}

fn fig9_a<T: Real>() {
    for l in [2.3, 2.4, 2.5, 2.6, 2.7] {
        assert_fig9(
            &press::<T, _>(&feedback::<T>(8.0), l),
            8.0,
            &format!("thickness {l} mm"),
        );
    }
}

fn fig9_b<T: Real>() {
    for f_d in [6.0, 7.0, 8.0, 9.0] {
        assert_fig9(
            &press::<T, _>(&feedback::<T>(f_d), 2.3),
            f_d,
            &format!("F_d {f_d} N"),
        );
    }
}

#[test]
fn fig9a_feedback_reaches_8n_at_every_thickness_f64() {
    fig9_a::<f64>();
}

#[test]
fn fig9b_feedback_reaches_6_to_9n_at_2_3mm_f64() {
    fig9_b::<f64>();
}

#[test]
fn fig9a_feedback_reaches_8n_at_every_thickness_f32() {
    fig9_a::<f32>();
}

#[test]
fn fig9b_feedback_reaches_6_to_9n_at_2_3mm_f32() {
    fig9_b::<f32>();
}

#[test]
fn feedforward_hits_f_d_only_at_the_nominal_thickness() {
    let params = PressParams::new(PressConfig::<f64>::paper()).unwrap();
    let ff = FeedforwardPlayback::new(params, &Identified::paper(), 2.3e-3, 0.5e-3).unwrap();
    let nominal = press::<f64, _>(&ff, 2.3);
    assert!(
        (nominal.f_max - 8.0).abs() <= 0.01 * 8.0,
        "nominal {}",
        nominal.f_max
    );
    for l in [2.5, 2.7] {
        let s = press::<f64, _>(&ff, l);
        // Each extra 0.1 mm of mortar is pressed at v0 before the plan starts: about
        // (a·v0 + b)·0.1 mm = 0.36 N more, so the error grows with the thickness.
        let err = (s.f_max - 8.0) / 8.0;
        assert!(
            err > 0.05,
            "thickness {l} mm: peak {} N should miss 8 N",
            s.f_max
        );
        assert!(s.position_error.abs() <= 1e-6 && s.v_final == 0.0);
    }
}

#[test]
fn constant_velocity_peak_follows_the_thickness() {
    // At 1 mm/s throughout, F_max = (a v0 + b)(l − gap) = 3.555 N/mm · (l − 0.5 mm) (Eq. 28),
    // less the last few µm of braking.
    let c = ConstantVelocity::at_v0(PressParams::new(PressConfig::<f64>::paper()).unwrap());
    for l in [2.3, 2.7] {
        let s = press::<f64, _>(&c, l);
        let closed = 3.555 * (l - 0.5);
        assert!(
            (s.f_max - closed).abs() < 0.01,
            "thickness {l}: {} vs {closed}",
            s.f_max
        );
        assert!(s.position_error.abs() <= 1e-6 && s.v_final == 0.0);
    }
}
