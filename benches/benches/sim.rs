//! Simulator throughput: one press on the axis plant, one arm control tick (one friction-implicit
//! 1 ms substep with contact, IK, joint control), one arm press and its set-up, a strategy's
//! build, and a 1000-brick arm campaign on all cores.
//! Run: `cargo bench -p trowel-benches --bench sim`.

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use std::time::Duration;
use trowel_fpc::{Feedback, Measurement, PressStrategy};
use trowel_sim::plant::{target_pose, ArmPlant};
use trowel_sim::{
    run_campaign, run_press, BrickSpec, Calibration, CampaignSpec, Method, PlantKind, Scenario,
};

fn presses(c: &mut Criterion) {
    let arm = Scenario::default().to_si().expect("paper scenario");
    let axis = arm.with_plant(PlantKind::Axis);
    let brick = BrickSpec {
        thickness: 2.5e-3,
        ..arm.brick(0).expect("brick")
    };
    let mut g = c.benchmark_group("sim");
    // One feedback press at 8 N of `brick` on `cfg`'s plant, its F_max.
    let press = |cfg: &trowel_sim::SimConfig| {
        run_press(
            cfg,
            &Calibration::none(),
            Method::Feedback,
            8.0,
            &brick,
            false,
        )
        .map(|r| r.summary.f_max_n)
    };
    g.bench_function("axis_press_feedback", |b| {
        b.iter(|| press(black_box(&axis)))
    });
    g.sample_size(20);
    g.bench_function("arm_press_feedback", |b| b.iter(|| press(black_box(&arm))));
    // The same press on the explicit 0.1 ms reference integrator (the default is implicit at
    // 1 ms since issue 20).
    let mut explicit = Scenario::default();
    explicit.arm.integrator = trowel_sim::config::ArmIntegrator::Explicit;
    explicit.arm.substep_ms = 0.1;
    let explicit = explicit.to_si().expect("explicit arm");
    g.bench_function("arm_press_feedback_explicit_0_1ms", |b| {
        b.iter(|| press(black_box(&explicit)))
    });
    // What a press builds before its first tick: the arm model, its perturbed twin, the press
    // line, joint gains and the static-pose tool calibration.
    g.bench_function("arm_plant_setup", |b| {
        b.iter(|| ArmPlant::new(black_box(&arm), &brick, target_pose()).map(|p| p.state().x))
    });
    // What a campaign now builds once per (method, F_d) instead of once per press: the
    // strategy, with the feedforward plan solved for F_d.
    for method in [Method::Feedforward, Method::Feedback, Method::Adaptive] {
        g.bench_function(format!("strategy_build_{}", method.name()), |b| {
            b.iter(|| {
                trowel_sim::strategy::build_strategy(
                    black_box(&axis),
                    &Calibration::none(),
                    method,
                    8.0,
                )
                .map(|s| s.method())
            })
        });
    }
    g.bench_function("arm_model_with_brick", |b| {
        b.iter(|| trowel_robot::arm::model_with_brick().map(|(m, _)| m.nv()))
    });
    // One control tick in mid-press: the default implicit substep (ABA with armature, contact,
    // kinematics at both ends), plus IK and control.
    let mut plant = ArmPlant::new(&arm, &brick, target_pose()).expect("arm builds");
    let fb = Feedback::new(arm.press_params(8.0).expect("valid"), arm.mortar().model);
    let mut state = fb.initial_state();
    for _ in 0..400 {
        let ps = plant.state();
        let out = fb.step(
            &mut state,
            &Measurement {
                x: ps.x,
                f_c: ps.f_contact,
                dt: 1e-3,
            },
        );
        plant.tick(&out.command, ps.f_contact, 1e-3).expect("tick");
    }
    g.sample_size(100);
    g.bench_function("arm_control_tick", |b| {
        b.iter(|| {
            let mut p = plant.clone();
            let mut s = state;
            let ps = p.state();
            let out = fb.step(
                &mut s,
                &Measurement {
                    x: ps.x,
                    f_c: ps.f_contact,
                    dt: 1e-3,
                },
            );
            p.tick(&out.command, ps.f_contact, 1e-3)
                .map(|_| p.state().x)
        })
    });
    g.sample_size(10).measurement_time(Duration::from_secs(60));
    let spec = CampaignSpec {
        methods: vec![Method::Feedback],
        forces_n: vec![8.0],
        runs: 1000,
    };
    g.bench_function("arm_campaign_1000_bricks", |b| {
        b.iter(|| {
            run_campaign(
                black_box(&arm),
                &spec,
                &trowel_sim::RunOptions::SUMMARIES,
                &trowel_sim::silent,
            )
            .map(|r| r.cells.len())
        })
    });
    g.finish();
}

criterion_group!(benches, presses);
criterion_main!(benches);
