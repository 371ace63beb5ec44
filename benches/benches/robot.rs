//! Rigid-body kernels on the shipped 6-DOF arm (with its brick payload): forward kinematics,
//! frame Jacobian, RNEA, CRBA, ABA and the joint-torque regressor.
//! Run: `cargo bench -p trowel-benches --bench robot`.

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use trowel_robot::*;

fn kernels(c: &mut Criterion) {
    let (model, brick) = arm::model_with_brick().expect("shipped arm loads");
    let mut data = Data::new(&model);
    let q = [0.1, -0.4, 0.9, 0.2, 0.6, -0.3];
    let v = [0.2, 0.1, -0.3, 0.5, -0.2, 0.1];
    let a = [1.0, -0.5, 0.3, 0.0, 2.0, -1.0];
    let mut g = c.benchmark_group("robot/arm6");
    g.bench_function("forward_kinematics", |b| {
        b.iter(|| forward_kinematics(&model, &mut data, black_box(&q)).is_ok())
    });
    g.bench_function("frame_jacobian", |b| {
        b.iter(|| {
            frame_jacobian(
                &model,
                &mut data,
                black_box(&q),
                brick,
                JacobianFrame::World,
            )
            .is_ok()
        })
    });
    g.bench_function("rnea", |b| {
        b.iter(|| {
            rnea(
                &model,
                &mut data,
                black_box(&q),
                black_box(&v),
                black_box(&a),
            )
            .is_ok()
        })
    });
    g.bench_function("crba", |b| {
        b.iter(|| crba(&model, &mut data, black_box(&q)).is_ok())
    });
    g.bench_function("aba", |b| {
        b.iter(|| {
            aba(
                &model,
                &mut data,
                black_box(&q),
                black_box(&v),
                black_box(&a),
            )
            .is_ok()
        })
    });
    g.bench_function("joint_torque_regressor", |b| {
        b.iter(|| {
            joint_torque_regressor(
                &model,
                &mut data,
                black_box(&q),
                black_box(&v),
                black_box(&a),
            )
            .is_ok()
        })
    });
    g.finish();
    // Time-optimal parameterisation of a 10-waypoint 6-DOF spline on 100 and 1000 grid points.
    let pts: Vec<Vec<f64>> = (0..10)
        .map(|k| {
            (0..6)
                .map(|j| ((k * 7 + j * 3) % 11) as f64 * 0.15 - 0.7)
                .collect()
        })
        .collect();
    let spline = trowel_robot::planning::CubicSpline::through(&pts).expect("distinct waypoints");
    let (v, a) = ([1.5; 6], [3.0; 6]);
    let mut g = c.benchmark_group("planning");
    for grid in [100usize, 1000] {
        g.bench_function(format!("topp_10_waypoints_grid_{grid}"), |b| {
            b.iter(|| {
                trowel_robot::planning::parameterize(black_box(&spline), &v, &a, grid)
                    .map(|p| p.duration())
            })
        });
    }
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().warm_up_time(std::time::Duration::from_millis(500)).measurement_time(std::time::Duration::from_secs(2));
    targets = kernels
}
criterion_main!(benches);
