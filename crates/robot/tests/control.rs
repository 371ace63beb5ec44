//! Joint control (Sec. 3.2): IK, the Cartesian press line, and Fig. 6's point that velocity and
//! torque feedforward cut the tracking error of a P-PI cascade several times.

mod common;
use common::Rng;
use nalgebra::Vector3;
use trowel_robot::control::{JointController, JointReference, PpiGains};
use trowel_robot::ik::{inverse_kinematics, solve, IkSettings, PressLine};
use trowel_robot::*;

const HOME: [f64; 6] = [0.0, -0.6, 1.6, 0.0, 0.6, 0.0];

#[test]
fn ik_reaches_reachable_poses_and_refuses_unreachable_ones() {
    let (model, brick) = arm::model_with_brick().unwrap();
    let mut data = Data::new(&model);
    let mut rng = Rng::new(31);
    for _ in 0..20 {
        let q_true: Vec<f64> = HOME.iter().map(|h| h + rng.range(-0.4, 0.4)).collect();
        forward_kinematics(&model, &mut data, &q_true).unwrap();
        let target = frame_placement(&model, &data, brick).unwrap();
        let mut q: Vec<f64> = q_true.iter().map(|x| x + rng.range(-0.1, 0.1)).collect();
        inverse_kinematics(
            &model,
            &mut data,
            brick,
            &target,
            &mut q,
            &IkSettings::default(),
        )
        .unwrap();
        forward_kinematics(&model, &mut data, &q).unwrap();
        let reached = frame_placement(&model, &data, brick).unwrap();
        assert!((reached.translation - target.translation).norm() < 1e-9);
        assert!((reached.rotation - target.rotation).amax() < 1e-9);
    }
    let far = spatial::Se3::new(nalgebra::Matrix3::identity(), Vector3::new(2.0, 0.0, 0.5));
    let mut q = HOME.to_vec();
    assert!(matches!(
        inverse_kinematics(
            &model,
            &mut data,
            brick,
            &far,
            &mut q,
            &IkSettings::default()
        ),
        Err(RobotError::NotConverged {
            what: "inverse kinematics",
            ..
        })
    ));
}

#[test]
fn press_line_references_follow_the_axis() {
    let (model, brick) = arm::model_with_brick().unwrap();
    let mut data = Data::new(&model);
    forward_kinematics(&model, &mut data, &HOME).unwrap();
    let start = frame_placement(&model, &data, brick).unwrap();
    let axis = start.rotation * Vector3::z();
    let mut line = PressLine::new(&model, brick, start, axis, &HOME).unwrap();
    let (mut q, mut qd, mut qdd) = ([0.0; 6], [0.0; 6], [0.0; 6]);
    // s(t) = 2 mm · sin(t): check q against FK, q̇ and q̈ against time differences of q.
    let s_of = |t: f64| (2e-3 * t.sin(), 2e-3 * t.cos(), -2e-3 * t.sin());
    // A step large enough that the IK tolerance (1e-10) is negligible in the difference, small
    // enough that the truncation error of the sine path (h²/6 · q⃛) is too.
    let h = 1e-2;
    let q_at = |t: f64, line: &mut PressLine, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]| {
        line.reference(&model, s_of(t), (q, qd, qdd)).unwrap();
    };
    let (mut qm, mut qp) = ([0.0; 6], [0.0; 6]);
    let (mut vm, mut vp) = ([0.0; 6], [0.0; 6]);
    let mut scratch = [0.0; 6];
    for t in [0.3, 1.1, 2.0] {
        q_at(t - h, &mut line, &mut qm, &mut vm, &mut scratch);
        q_at(t + h, &mut line, &mut qp, &mut vp, &mut scratch);
        q_at(t, &mut line, &mut q, &mut qd, &mut qdd);
        forward_kinematics(&model, &mut data, &q).unwrap();
        let pose = frame_placement(&model, &data, brick).unwrap();
        assert!((pose.translation - (start.translation + axis * s_of(t).0)).norm() < 1e-9);
        for i in 0..6 {
            assert!(
                ((qp[i] - qm[i]) / (2.0 * h) - qd[i]).abs() < 1e-6,
                "q̇ joint {i}: {} vs {}",
                (qp[i] - qm[i]) / (2.0 * h),
                qd[i]
            );
            assert!(
                ((vp[i] - vm[i]) / (2.0 * h) - qdd[i]).abs() < 1e-4,
                "q̈ joint {i}: {} vs {}",
                (vp[i] - vm[i]) / (2.0 * h),
                qdd[i]
            );
        }
    }
}

/// Integrates the true arm with ABA at 0.1 ms under a 1 kHz controller along a periodic joint
/// path and returns the largest tracking error over the second period, rad.
fn track(model: &Model, controller: &mut JointController) -> f64 {
    let mut data = Data::new(model);
    let w = std::f64::consts::TAU * 0.5;
    let amp = [0.5, 0.4, 0.5, 0.8, 0.6, 0.8];
    let reference = |t: f64| -> ([f64; 6], [f64; 6], [f64; 6]) {
        let mut r = ([0.0; 6], [0.0; 6], [0.0; 6]);
        for i in 0..6 {
            r.0[i] = HOME[i] + amp[i] * (w * t).sin();
            r.1[i] = amp[i] * w * (w * t).cos();
            r.2[i] = -amp[i] * w * w * (w * t).sin();
        }
        r
    };
    let (start_q, start_v, _) = reference(0.0);
    let (mut q, mut v) = (start_q, start_v);
    let mut worst: f64 = 0.0;
    for tick in 0..4000 {
        let t = tick as f64 * 1e-3;
        let (rq, rv, ra) = reference(t);
        let tau = controller
            .step(
                &q,
                &v,
                &JointReference {
                    q: &rq,
                    v: &rv,
                    a: &ra,
                },
                None,
                1e-3,
            )
            .unwrap()
            .to_vec();
        for _ in 0..10 {
            let fr = friction(model, &mut data, &v, 0.5).unwrap().clone();
            let applied: Vec<f64> = (0..6).map(|i| tau[i] - fr[i]).collect();
            let a = aba(model, &mut data, &q, &v, &applied).unwrap();
            for i in 0..6 {
                v[i] += a[i] * 1e-4;
                q[i] += v[i] * 1e-4;
            }
        }
        if tick >= 2000 {
            let (rq, _, _) = reference(t + 1e-3);
            worst = worst.max((0..6).map(|i| (q[i] - rq[i]).abs()).fold(0.0, f64::max));
        }
    }
    worst
}

#[test]
fn ik_without_a_seed_starts_mid_range() {
    // The tree has a prismatic joint on [0, 0.5] and a continuous one, the arm symmetric limits.
    let tree = Model::from_urdf_str(common::TREE_URDF).unwrap();
    let seed = trowel_robot::ik::default_seed(&tree);
    for (j, s) in tree.joints.iter().zip(&seed) {
        let want = match j.name.as_str() {
            "lift" => 0.25,
            _ => 0.0,
        };
        assert_eq!(*s, want, "{}", j.name);
    }
    let (model, brick) = arm::model_with_brick().unwrap();
    assert_eq!(trowel_robot::ik::default_seed(&model), vec![0.0; 6]);
    // A pose near the seed is reached from it, and a seed of the wrong length is refused.
    let mut data = Data::new(&model);
    let near = [0.1, 0.2, 0.3, -0.1, 0.2, 0.1];
    forward_kinematics(&model, &mut data, &near).unwrap();
    let target = frame_placement(&model, &data, brick).unwrap();
    let settings = IkSettings {
        max_iterations: 200,
        ..IkSettings::default()
    };
    let q = solve(&model, &mut data, brick, &target, None, &settings).unwrap();
    forward_kinematics(&model, &mut data, &q).unwrap();
    let reached = frame_placement(&model, &data, brick).unwrap();
    assert!((reached.translation - target.translation).norm() < 1e-9);
    assert_eq!(
        solve(
            &model,
            &mut data,
            brick,
            &target,
            Some(&[0.0; 5]),
            &settings
        ),
        Err(RobotError::Dimension {
            what: "seed",
            got: 5,
            expected: 6
        })
    );
}

#[test]
fn feedforward_cuts_the_tracking_error_several_times() {
    let (truth, _) = arm::model_with_brick().unwrap();
    // The feedforward model is an identified one: every body and friction coefficient 10 % off.
    let mut rng = Rng::new(41);
    let pi = model_parameters(&truth);
    let mut scaled = pi.clone();
    for b in 0..truth.nbodies() {
        let f = rng.range(0.9, 1.1);
        for k in 0..PARAMS_PER_BODY {
            scaled[PARAMS_PER_BODY * b + k] = pi[PARAMS_PER_BODY * b + k] * f;
        }
    }
    for k in PARAMS_PER_BODY * truth.nbodies()..pi.len() {
        scaled[k] = pi[k] * 0.9;
    }
    let identified = with_parameters(&truth, scaled.as_slice()).unwrap();
    let gains = PpiGains::from_bandwidths(&truth, &HOME, 100.0, 20.0).unwrap();
    let mut without = JointController::new(&truth, gains.clone(), None).unwrap();
    let mut with = JointController::new(&truth, gains, Some(identified)).unwrap();
    let e_without = track(&truth, &mut without);
    let e_with = track(&truth, &mut with);
    println!("max tracking error: P-PI {e_without:.5} rad, with feedforward {e_with:.5} rad");
    assert!(
        e_with * 3.0 < e_without,
        "feedforward {e_with} vs none {e_without}"
    );
}
