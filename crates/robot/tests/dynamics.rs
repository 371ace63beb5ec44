//! Dynamics oracles that share no code with the algorithms they check, on the shipped arm and
//! on a branching tree, at seeded random states.

mod common;
use common::{Rng, TREE_URDF};
use nalgebra::{DVector, Matrix3, Vector3};
use trowel_robot::spatial::Se3;
use trowel_robot::*;

fn models() -> Vec<(&'static str, Model)> {
    vec![
        ("arm", arm::model_with_brick().unwrap().0),
        ("tree", Model::from_urdf_str(TREE_URDF).unwrap()),
    ]
}

#[test]
fn aba_inverts_rnea() {
    for (name, model) in models() {
        let n = model.nv();
        let mut data = Data::new(&model);
        let mut rng = Rng::new(11);
        for _ in 0..50 {
            let (q, v, a) = (rng.vec(n, 2.0), rng.vec(n, 2.0), rng.vec(n, 5.0));
            let tau = rnea(&model, &mut data, &q, &v, &a).unwrap().clone();
            let ddq = aba(&model, &mut data, &q, &v, tau.as_slice()).unwrap();
            let err = (ddq - DVector::from_column_slice(&a)).amax();
            assert!(err < 1e-8, "{name}: ABA(RNEA(a)) differs from a by {err}");
        }
    }
}

#[test]
fn aba_with_armature_solves_the_inertia_plus_the_armature() {
    // An independent route: (M + diag(armature)) q̈ = τ − RNEA(q, q̇, 0), M from CRBA, solved
    // by Cholesky; RNEA(q, q̇, q̈) + armature q̈ must then give τ back.
    for (name, model) in models() {
        let n = model.nv();
        let mut data = Data::new(&model);
        let mut rng = Rng::new(13);
        for _ in 0..30 {
            let (q, v, tau) = (rng.vec(n, 2.0), rng.vec(n, 2.0), rng.vec(n, 20.0));
            let armature: Vec<f64> = rng.vec(n, 1.0).iter().map(|x| x.abs()).collect();
            forward_kinematics(&model, &mut data, &q).unwrap();
            let ddq = aba_with_armature(&model, &mut data, &v, &tau, &armature)
                .unwrap()
                .clone();
            let m = crba(&model, &mut data, &q).unwrap().clone()
                + nalgebra::DMatrix::from_diagonal(&DVector::from_column_slice(&armature));
            let bias = rnea(&model, &mut data, &q, &v, &vec![0.0; n])
                .unwrap()
                .clone();
            let expected = m
                .cholesky()
                .unwrap()
                .solve(&(DVector::from_column_slice(&tau) - bias));
            let err = (&ddq - expected).amax();
            assert!(err < 1e-8, "{name}: (M + armature) solve differs by {err}");
        }
        // No armature is plain ABA, bit for bit.
        let (q, v, tau) = (rng.vec(n, 2.0), rng.vec(n, 2.0), rng.vec(n, 20.0));
        forward_kinematics(&model, &mut data, &q).unwrap();
        let plain = aba_from_kinematics(&model, &mut data, &v, &tau)
            .unwrap()
            .clone();
        let zero = aba_with_armature(&model, &mut data, &v, &tau, &vec![0.0; n]).unwrap();
        assert_eq!(&plain, zero, "{name}");
        assert!(aba_with_armature(&model, &mut data, &v, &tau, &[0.0]).is_err());
    }
}

#[test]
fn the_linearised_friction_is_the_friction_and_its_central_difference() {
    let model = arm::model_with_brick().unwrap().0;
    let n = model.nv();
    let mut data = Data::new(&model);
    let mut rng = Rng::new(14);
    let eps = 0.05;
    for _ in 0..50 {
        // Velocities around the smoothing width, where the slope is steepest and varies most.
        let v = rng.vec(n, 3.0 * eps);
        let mut slope = vec![0.0; n];
        let fr = friction_linearised(&model, &mut data, &v, eps, &mut slope)
            .unwrap()
            .clone();
        assert_eq!(fr, friction(&model, &mut data, &v, eps).unwrap().clone());
        for i in 0..n {
            let h = 1e-7;
            let (mut up, mut down) = (v.clone(), v.clone());
            up[i] += h;
            down[i] -= h;
            let d = (friction(&model, &mut data, &up, eps).unwrap()[i]
                - friction(&model, &mut data, &down, eps).unwrap()[i])
                / (2.0 * h);
            assert!(
                (slope[i] - d).abs() <= 1e-5 * d.abs().max(1.0),
                "joint {i}: {} against {d}",
                slope[i]
            );
        }
    }
    let mut slope = vec![0.0; n];
    assert!(friction_linearised(&model, &mut data, &vec![0.0; n], 0.0, &mut slope).is_err());
}

#[test]
fn crba_is_spd_and_matches_rnea_columns() {
    for (name, model) in models() {
        let n = model.nv();
        let mut data = Data::new(&model);
        let mut rng = Rng::new(12);
        for _ in 0..20 {
            let q = rng.vec(n, 2.0);
            let m = crba(&model, &mut data, &q).unwrap().clone();
            assert!(
                (&m - m.transpose()).amax() < 1e-12,
                "{name}: M not symmetric"
            );
            assert!(
                m.clone().cholesky().is_some(),
                "{name}: M not positive definite"
            );
            let g = gravity(&model, &mut data, &q).unwrap().clone();
            for i in 0..n {
                let mut e = vec![0.0; n];
                e[i] = 1.0;
                let col = rnea(&model, &mut data, &q, &vec![0.0; n], &e).unwrap() - &g;
                assert!(
                    (col - m.column(i)).amax() < 1e-10,
                    "{name}: column {i} of M"
                );
            }
        }
    }
}

/// Finite differences at √ε of frame placements: linear part from positions, angular part
/// from R(q + h) R(q)ᵀ ≈ I + [ω h]×.
#[test]
fn frame_jacobian_matches_finite_differences() {
    for (name, model) in models() {
        let n = model.nv();
        let mut data = Data::new(&model);
        let mut rng = Rng::new(13);
        for frame in 0..model.frames.len() {
            let q = rng.vec(n, 1.5);
            let jw = frame_jacobian(&model, &mut data, &q, frame, JacobianFrame::World)
                .unwrap()
                .clone();
            let jl = frame_jacobian(&model, &mut data, &q, frame, JacobianFrame::Local)
                .unwrap()
                .clone();
            let at = |q: &[f64], data: &mut Data| -> Se3 {
                forward_kinematics(&model, data, q).unwrap();
                frame_placement(&model, data, frame).unwrap()
            };
            let x0 = at(&q, &mut data);
            let h = 1e-7;
            for j in 0..n {
                let (mut qp, mut qm) = (q.clone(), q.clone());
                qp[j] += h;
                qm[j] -= h;
                let (xp, xm) = (at(&qp, &mut data), at(&qm, &mut data));
                let lin = (xp.translation - xm.translation) / (2.0 * h);
                let dr = (xp.rotation - xm.rotation) / (2.0 * h) * x0.rotation.transpose();
                let ang = Vector3::new(dr[(2, 1)], dr[(0, 2)], dr[(1, 0)]);
                let col = jw.column(j);
                let err = (lin - col.fixed_rows::<3>(0))
                    .amax()
                    .max((ang - col.fixed_rows::<3>(3)).amax());
                assert!(
                    err < 1e-6,
                    "{name}: frame {} column {j}: {err}",
                    model.frames[frame].name
                );
                let local = x0.rotation.transpose() * lin;
                assert!((local - jl.column(j).fixed_rows::<3>(0)).amax() < 1e-6);
            }
        }
    }
}

#[test]
fn kinetic_energy_rate_equals_power_in_free_motion() {
    // Without gravity or friction, d/dt ½ q̇ᵀ M q̇ = q̇ᵀ τ along q̈ = ABA(q, q̇, τ): a central
    // difference along the motion against the power.
    for (name, mut model) in models() {
        model.gravity = Vector3::zeros();
        let n = model.nv();
        let mut data = Data::new(&model);
        let mut rng = Rng::new(14);
        for _ in 0..10 {
            let (q, v, tau) = (rng.vec(n, 1.5), rng.vec(n, 1.0), rng.vec(n, 3.0));
            let a = aba(&model, &mut data, &q, &v, &tau).unwrap().clone();
            let h = 1e-6;
            let mut energy = |s: f64| {
                let qs: Vec<f64> = (0..n)
                    .map(|i| q[i] + v[i] * s + 0.5 * a[i] * s * s)
                    .collect();
                let vs = DVector::from_iterator(n, (0..n).map(|i| v[i] + a[i] * s));
                let m = crba(&model, &mut data, &qs).unwrap();
                0.5 * vs.dot(&(m * &vs))
            };
            let rate = (energy(h) - energy(-h)) / (2.0 * h);
            let power: f64 = (0..n).map(|i| v[i] * tau[i]).sum();
            assert!(
                (rate - power).abs() < 1e-6 * power.abs().max(1.0),
                "{name}: {rate} vs {power}"
            );
        }
    }
}

/// The planar two-link arm of every robotics textbook, in closed form.
#[test]
fn two_link_planar_arm_matches_its_closed_form() {
    let (m1, m2, l1, lc1, lc2, i1, i2) = (2.0, 1.3, 0.5, 0.22, 0.17, 0.04, 0.02);
    let xml = format!(
        r#"<robot name="planar">
        <link name="base"/>
        <joint name="j1" type="continuous"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/></joint>
        <link name="l1"><inertial><origin xyz="{lc1} 0 0"/><mass value="{m1}"/><inertia ixx="0.03" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="{i1}"/></inertial></link>
        <joint name="j2" type="continuous"><parent link="l1"/><child link="l2"/><origin xyz="{l1} 0 0"/><axis xyz="0 0 1"/></joint>
        <link name="l2"><inertial><origin xyz="{lc2} 0 0"/><mass value="{m2}"/><inertia ixx="0.03" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="{i2}"/></inertial></link>
        </robot>"#
    );
    let mut model = Model::from_urdf_str(&xml).unwrap();
    let g = 9.81;
    model.gravity = Vector3::new(0.0, -g, 0.0);
    let mut data = Data::new(&model);
    let mut rng = Rng::new(15);
    for _ in 0..20 {
        let (q, v, a) = (rng.vec(2, 3.0), rng.vec(2, 2.0), rng.vec(2, 4.0));
        let (c2, s2) = (q[1].cos(), q[1].sin());
        let m11 = m1 * lc1 * lc1 + i1 + m2 * (l1 * l1 + lc2 * lc2 + 2.0 * l1 * lc2 * c2) + i2;
        let m12 = m2 * (lc2 * lc2 + l1 * lc2 * c2) + i2;
        let m22 = m2 * lc2 * lc2 + i2;
        let hh = m2 * l1 * lc2 * s2;
        let g1 = (m1 * lc1 + m2 * l1) * g * q[0].cos() + m2 * lc2 * g * (q[0] + q[1]).cos();
        let g2 = m2 * lc2 * g * (q[0] + q[1]).cos();
        let tau1 = m11 * a[0] + m12 * a[1] - hh * (2.0 * v[0] * v[1] + v[1] * v[1]) + g1;
        let tau2 = m12 * a[0] + m22 * a[1] + hh * v[0] * v[0] + g2;
        let tau = rnea(&model, &mut data, &q, &v, &a).unwrap();
        assert!(
            (tau[0] - tau1).abs() < 1e-12 && (tau[1] - tau2).abs() < 1e-12,
            "{tau} vs {tau1} {tau2}"
        );
        let m = crba(&model, &mut data, &q).unwrap();
        assert!(
            (m[(0, 0)] - m11).abs() < 1e-12
                && (m[(0, 1)] - m12).abs() < 1e-12
                && (m[(1, 1)] - m22).abs() < 1e-12
        );
    }
}

#[test]
fn regressor_times_parameters_is_rnea_plus_friction() {
    for (name, model) in models() {
        let n = model.nv();
        let mut data = Data::new(&model);
        let pi = model_parameters(&model);
        let mut rng = Rng::new(16);
        for _ in 0..30 {
            let (q, v, a) = (rng.vec(n, 2.0), rng.vec(n, 2.0), rng.vec(n, 5.0));
            let w = joint_torque_regressor(&model, &mut data, &q, &v, &a)
                .unwrap()
                .clone();
            let mut expected = rnea(&model, &mut data, &q, &v, &a).unwrap().clone();
            expected += friction(&model, &mut data, &v, 0.0).unwrap();
            let err = (w * &pi - expected).amax();
            assert!(err < 1e-10, "{name}: W π − (RNEA + friction) = {err}");
        }
    }
}

#[test]
fn n_params_is_the_regressor_width_from_its_definition() {
    // Written out once here, independently of the crate: Pinocchio's
    // `computeJointTorqueRegressor` has 10 columns per body, [m, m c, I_xx, I_xy, I_yy, I_xz,
    // I_yz, I_zz] (its `dynamicParameters` order), and trowel appends (f_c, f_v) per joint.
    for (name, model) in models() {
        let (nb, nv) = (model.nbodies(), model.nv());
        assert_eq!(model.n_params(), 10 * nb + 2 * nv, "{name}");
        let mut data = Data::new(&model);
        let zero = vec![0.0; nv];
        let w = joint_torque_regressor(&model, &mut data, &zero, &zero, &zero).unwrap();
        assert_eq!(w.shape(), (nv, model.n_params()), "{name}: regressor");
        assert_eq!(
            model_parameters(&model).len(),
            model.n_params(),
            "{name}: π"
        );
    }
    // The shipped arm: 6 bodies, 6 joints, as Python's `joint_torque_regressor` shape (6, 72).
    assert_eq!(arm::model().unwrap().n_params(), 72);
}

#[test]
fn merged_fixed_children_equal_a_hand_combined_body() {
    // The tree's torso carries its head on a fixed joint: the same robot with the head's mass
    // folded into the torso by hand (parallel axes) must have the same dynamics.
    let merged = Model::from_urdf_str(TREE_URDF).unwrap();
    let torso = merged
        .joints
        .iter()
        .position(|j| j.link == "torso")
        .unwrap();
    // Head: 1.2 kg at (0.02, 0, 0.35) in the torso frame, about its centre diag(4, 4, 3) g·m².
    let head = trowel_robot::spatial::Inertia::from_com(
        1.2,
        Vector3::new(0.02, 0.0, 0.35),
        Matrix3::from_diagonal(&Vector3::new(0.004, 0.004, 0.003)),
    );
    let head_inertial = r#"<inertial><origin xyz="0.02 0 0.05"/><mass value="1.2"/><inertia ixx="0.004" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.003"/></inertial>"#;
    assert!(TREE_URDF.contains(head_inertial));
    let torso_alone = Model::from_urdf_str(&TREE_URDF.replace(head_inertial, "")).unwrap();
    let by_hand = torso_alone.inertias[torso].add(&head);
    assert!((merged.inertias[torso].mass - by_hand.mass).abs() < 1e-8);
    assert!((merged.inertias[torso].i_o - by_hand.i_o).amax() < 1e-8);
    assert!((merged.inertias[torso].h - by_hand.h).amax() < 1e-8);
    assert!(merged.frame_id("head").is_ok() && merged.frame_id("right_tcp").is_ok());
}

#[test]
fn the_shared_kinematics_pass_gives_what_the_standalone_calls_give() {
    // The arm plant's substep runs forward kinematics once and hands it to the Jacobian and ABA;
    // a pass at another q in between must not leak into either.
    for (name, model) in models() {
        let n = model.nv();
        let frame = model.frames.len() - 1;
        let (mut shared, mut alone) = (Data::new(&model), Data::new(&model));
        let mut rng = Rng::new(5);
        for _ in 0..20 {
            let (q, v, tau) = (rng.vec(n, 2.0), rng.vec(n, 2.0), rng.vec(n, 5.0));
            forward_kinematics(&model, &mut shared, &rng.vec(n, 2.0)).unwrap();
            forward_kinematics(&model, &mut shared, &q).unwrap();
            let j =
                frame_jacobian_from_kinematics(&model, &mut shared, frame, JacobianFrame::World)
                    .unwrap()
                    .clone();
            let expected =
                frame_jacobian(&model, &mut alone, &q, frame, JacobianFrame::World).unwrap();
            assert_eq!(&j, expected, "{name}: Jacobian");
            let ddq = aba_from_kinematics(&model, &mut shared, &v, &tau)
                .unwrap()
                .clone();
            assert_eq!(
                &ddq,
                aba(&model, &mut alone, &q, &v, &tau).unwrap(),
                "{name}: ABA"
            );
        }
    }
}
