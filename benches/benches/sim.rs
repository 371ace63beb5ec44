//! Simulator throughput: one press on the axis plant, one arm control tick (10 ABA substeps with
//! contact, IK, joint control), one arm press, and a 1000-brick arm campaign on all cores.
//! Run: `cargo bench -p trowel-benches --bench sim`.

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use std::time::Duration;
use trowel_fpc::{Feedback, Measurement, PressParams, PressStrategy};
use trowel_sim::campaign::{run_campaign, CampaignSpec};
use trowel_sim::plant::ArmPlant;
use trowel_sim::press::{run_press, BrickSpec, Method};
use trowel_sim::scenario::{PlantKind, Scenario};

fn presses(c: &mut Criterion) {
    let axis = Scenario {
        plant: PlantKind::Axis,
        ..Scenario::default()
    };
    let arm = Scenario {
        plant: PlantKind::Arm,
        ..Scenario::default()
    };
    let brick = BrickSpec {
        index: 0,
        thickness: 2.5e-3,
        mortar: axis.mortar().expect("valid"),
        seed: 1,
    };
    let mut g = c.benchmark_group("sim");
    g.bench_function("axis_press_feedback", |b| {
        b.iter(|| {
            run_press(black_box(&axis), Method::Feedback, 8.0, &brick, false).map(|r| r.0.f_max_n)
        })
    });
    g.sample_size(20);
    g.bench_function("arm_press_feedback", |b| {
        b.iter(|| {
            run_press(black_box(&arm), Method::Feedback, 8.0, &brick, false).map(|r| r.0.f_max_n)
        })
    });
    // One control tick in mid-press: 10 substeps of ABA + contact + sensor, plus IK and control.
    let mortar = arm.mortar().expect("valid");
    let mut plant = ArmPlant::new(&arm, mortar, 2.5e-3, 1).expect("arm builds");
    let fb = Feedback::new(
        PressParams::new(arm.press_config(8.0)).expect("valid"),
        mortar,
    );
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
    g.bench_function("arm_control_tick_10_substeps", |b| {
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
        b.iter(|| run_campaign(black_box(&arm), &spec, false, &|| {}).map(|r| r.0.len()))
    });
    g.finish();
}

criterion_group!(benches, presses);
criterion_main!(benches);
