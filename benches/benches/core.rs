//! Control-core latency: one feedback and one adaptive step per input class (the adaptive one also
//! with a power-shaped stiffening), F_hat, reachability, the feedforward solve, and a whole press on
//! the axis plant; each in f32 and f64 (the shaped adaptive step in f64).
//! Run: `cargo bench -p trowel-benches --bench core`.

use criterion::{criterion_group, criterion_main, BatchSize, BenchmarkId, Criterion, Throughput};
use std::hint::black_box;
use trowel_benches::{adaptive, adaptive_shaped, feedback, step_classes};
use trowel_fpc::axis::{run_axis_press, AxisScenario};
use trowel_fpc::{
    AdaptiveState, ConstantVelocity, Feedback, FeedforwardPlayback, PressConfig, PressParams,
    PressStrategy, Real,
};
use trowel_mortar::plant::Rate;
use trowel_mortar::{HuntCrossley, Identified};
use trowel_profile::{f_hat, feedforward, reachability, PressLimits, TrapezoidProfile, Travel};

/// One step of each class on a fresh copy of its state, the copy made outside the timing (a
/// controller steps its state in place); 32 copies per batch stay in the L1 cache, as a state
/// stepped every millisecond would.
fn controller_step<T: Real, S: PressStrategy<T>>(
    c: &mut Criterion,
    group: &str,
    controller: &S,
    updated: impl Fn(&S::State, &S::State) -> bool,
) {
    let classes = step_classes::<T, S>(controller, updated);
    let mut g = c.benchmark_group(group);
    for (name, state, m) in classes {
        g.bench_function(name, |b| {
            b.iter_batched_ref(
                || black_box(state),
                |s| black_box(controller.step(s, black_box(&m))),
                BatchSize::NumIterations(32),
            )
        });
    }
    g.finish();
}

fn profile_kernels<T: Real>(c: &mut Criterion, ty: &str) {
    let m = Identified::<T>::paper();
    let hc = HuntCrossley::matched(&m, T::lit(1.5), T::lit(1.8e-3)).expect("valid");
    let limits = PressLimits::<T>::paper();
    let travel = Travel::<T>::paper();
    let profile = TrapezoidProfile::new(
        limits.v0,
        T::lit(4e-3),
        limits.a_m,
        T::zero(),
        travel.distance,
    )
    .expect("valid");
    let mut g = c.benchmark_group(format!("profile/{ty}"));
    g.bench_function("f_hat_closed_form", |b| {
        b.iter(|| f_hat(black_box(&m), black_box(&profile)))
    });
    g.bench_function("f_hat_gauss_legendre_hunt_crossley", |b| {
        b.iter(|| f_hat(black_box(&hc), black_box(&profile)))
    });
    g.bench_function("reachability", |b| {
        b.iter(|| reachability(black_box(&m), black_box(&limits), black_box(&travel)))
    });
    for f_d in [6.5, 8.0, 9.5] {
        g.bench_with_input(
            BenchmarkId::new("feedforward_solve", f_d),
            &T::lit(f_d),
            |b, &f_d| {
                b.iter(|| {
                    feedforward(
                        black_box(&m),
                        black_box(&limits),
                        black_box(&travel),
                        black_box(f_d),
                    )
                })
            },
        );
    }
    g.finish();
}

fn axis_press<T: Real>(c: &mut Criterion, ty: &str) {
    let params = PressParams::new(PressConfig::<T>::paper()).expect("valid");
    let m = Identified::<T>::paper();
    let scenario = AxisScenario::with_thickness(T::lit(2.5e-3));
    let mut g = c.benchmark_group(format!("axis_press/{ty}"));
    let fb = Feedback::new(params, m);
    let ff = FeedforwardPlayback::new(params, &m, T::lit(2.3e-3), T::lit(0.5e-3)).expect("valid");
    let cv = ConstantVelocity::at_v0(params);
    fn one<T: Real, S: PressStrategy<T>>(s: &S, m: Identified<T>, sc: &AxisScenario<T>) -> u32 {
        run_axis_press(s, &mut Rate::new(m), sc, |_| {}).ticks
    }
    let ticks = one(&fb, m, &scenario) as u64;
    g.throughput(Throughput::Elements(ticks));
    g.bench_function("feedback", |b| b.iter(|| one(black_box(&fb), m, &scenario)));
    g.bench_function("feedforward", |b| {
        b.iter(|| one(black_box(&ff), m, &scenario))
    });
    g.bench_function("constant", |b| b.iter(|| one(black_box(&cv), m, &scenario)));
    let ad = adaptive::<T>();
    g.bench_function("adaptive", |b| b.iter(|| one(black_box(&ad), m, &scenario)));
    g.finish();
}

/// Any tick: feedback has no estimator.
fn always<S>(_: &S, _: &S) -> bool {
    true
}

/// Whether the adaptive estimator updated between two states.
fn updated<T: Real>(before: &AdaptiveState<T>, after: &AdaptiveState<T>) -> bool {
    after.estimator.counts().0 > before.estimator.counts().0
}

fn all(c: &mut Criterion) {
    controller_step(c, "controller_step/f64", &feedback::<f64>(), always);
    controller_step(c, "controller_step/f32", &feedback::<f32>(), always);
    controller_step(c, "adaptive_step/f64", &adaptive::<f64>(), updated::<f64>);
    controller_step(c, "adaptive_step/f32", &adaptive::<f32>(), updated::<f32>);
    let shaped = adaptive_shaped::<f64>();
    controller_step(c, "adaptive_shaped_step/f64", &shaped, updated::<f64>);
    profile_kernels::<f64>(c, "f64");
    profile_kernels::<f32>(c, "f32");
    axis_press::<f64>(c, "f64");
    axis_press::<f32>(c, "f32");
}

criterion_group! {
    name = benches;
    config = Criterion::default().warm_up_time(std::time::Duration::from_millis(500)).measurement_time(std::time::Duration::from_secs(2));
    targets = all
}
criterion_main!(benches);
