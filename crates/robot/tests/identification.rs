//! End-to-end identification on the shipped arm (Sec. 3.2, Table 2): optimise an excitation,
//! simulate it with noise, filter, identify, and predict torques on a different trajectory.

mod common;
use common::Rng;
use nalgebra::DVector;
use trowel_robot::identification::*;
use trowel_robot::*;

struct Setup {
    model: Model,
    base: BaseParameters,
    train: Samples,
    held_out: Samples,
}

fn setup() -> Setup {
    let (model, _) = arm::model_with_brick().unwrap();
    let base = base_parameters(&model, 40, 3).unwrap();
    let cfg = ExcitationConfig {
        iterations: 40,
        samples: 40,
        ..ExcitationConfig::default()
    };
    let (traj, _) = optimize_excitation(&model, &base, &cfg).unwrap();
    let train =
        simulate_measurements(&model, &traj, 100.0, 1.0, &MeasurementNoise::default()).unwrap();
    // A different trajectory (another seed, no optimisation), measured without noise: the truth.
    let other = ExcitationConfig {
        iterations: 0,
        seed: 99,
        ..cfg
    };
    let (val, _) = optimize_excitation(&model, &base, &other).unwrap();
    let clean = MeasurementNoise {
        q_sigma: 0.0,
        tau_sigma: [0.0, 0.0],
        cutoff_hz: 0.0,
        ..MeasurementNoise::default()
    };
    let held_out = simulate_measurements(&model, &val, 100.0, 0.5, &clean).unwrap();
    Setup {
        model,
        base,
        train,
        held_out,
    }
}

#[test]
fn base_parameters_reproduce_the_full_regressor() {
    let (model, _) = arm::model_with_brick().unwrap();
    let base = base_parameters(&model, 40, 3).unwrap();
    let p = model.n_params();
    assert_eq!(base.independent.len() + base.dependent.len(), p);
    assert!(
        base.rank < p && base.rank > 2 * model.nv(),
        "rank {}",
        base.rank
    );
    // W π = W_b β at states the QR never saw, for a parameter vector it never saw.
    let mut rng = Rng::new(5);
    let pi = DVector::from_iterator(p, (0..p).map(|_| rng.range(-1.0, 1.0)));
    let beta = base.project(&pi);
    let mut data = Data::new(&model);
    for _ in 0..10 {
        let (q, v, a) = (rng.vec(6, 2.0), rng.vec(6, 2.0), rng.vec(6, 4.0));
        let w = joint_torque_regressor(&model, &mut data, &q, &v, &a)
            .unwrap()
            .clone();
        let err = (&w * &pi - base.select(&w) * &beta).amax();
        assert!(err < 1e-8, "W π − W_b β = {err}");
    }
}

#[test]
fn optimised_excitation_is_better_conditioned_and_within_limits() {
    let (model, _) = arm::model_with_brick().unwrap();
    let base = base_parameters(&model, 40, 3).unwrap();
    let cfg = ExcitationConfig {
        iterations: 40,
        samples: 40,
        ..ExcitationConfig::default()
    };
    let (_, start) = optimize_excitation(
        &model,
        &base,
        &ExcitationConfig {
            iterations: 0,
            ..cfg.clone()
        },
    )
    .unwrap();
    let (traj, cond) = optimize_excitation(&model, &base, &cfg).unwrap();
    assert!(cond < start, "optimised {cond} vs start {start}");
    assert_eq!(traj.harmonics(), 5);
    assert!((traj.period() - 10.0).abs() < 1e-12, "ω_f = 2π·0.1 rad/s");
    // Limits at a fine resolution: 10 000 instants over the period.
    let (mut q, mut qd, mut qdd) = ([0.0; 6], [0.0; 6], [0.0; 6]);
    for k in 0..10_000 {
        traj.sample(
            traj.period() * k as f64 / 10_000.0,
            &mut q,
            &mut qd,
            &mut qdd,
        );
        for (i, j) in model.joints.iter().enumerate() {
            assert!(q[i] >= j.limits.lower && q[i] <= j.limits.upper);
            assert!(qd[i].abs() <= j.limits.velocity && qdd[i].abs() <= cfg.acceleration_limit);
        }
    }
    // Seeded: the same settings give the same trajectory.
    assert_eq!(optimize_excitation(&model, &base, &cfg).unwrap().0, traj);
}

#[test]
fn least_squares_predicts_held_out_torques() {
    let s = setup();
    let fit = least_squares(&s.model, &s.base, &s.train).unwrap();
    let (pred, truth) = fit.predict(&s.model, &s.base, &s.held_out).unwrap();
    let rmse = rmse_per_joint(6, &pred, &truth);
    println!("held-out RMSE (N·m): {rmse:.4?}");
    // The fitted model predicts better than the raw sensor it was fitted to: below the injected
    // torque noise σ (1 N·m on joints 1-3, 0.2 N·m on the wrist).
    let sigma = MeasurementNoise::default().tau_sigma;
    for j in 0..6 {
        let bound = if j < 3 { sigma[0] } else { sigma[1] };
        assert!(
            rmse[j] < bound,
            "joint {}: {} N·m vs noise σ {bound}",
            j + 1,
            rmse[j]
        );
    }
}

#[test]
fn without_noise_the_pipeline_recovers_the_dynamics() {
    // Without noise or filter, central differences leave only O(dt²) error: the held-out
    // prediction of the identified model must be within 1 % of the torque scale on every joint.
    let (model, _) = arm::model_with_brick().unwrap();
    let base = base_parameters(&model, 40, 3).unwrap();
    let cfg = ExcitationConfig {
        iterations: 10,
        samples: 40,
        ..ExcitationConfig::default()
    };
    let (traj, _) = optimize_excitation(&model, &base, &cfg).unwrap();
    let clean = MeasurementNoise {
        q_sigma: 0.0,
        tau_sigma: [0.0, 0.0],
        cutoff_hz: 0.0,
        ..MeasurementNoise::default()
    };
    let train = simulate_measurements(&model, &traj, 200.0, 1.0, &clean).unwrap();
    let (val, _) = optimize_excitation(
        &model,
        &base,
        &ExcitationConfig {
            iterations: 0,
            seed: 99,
            ..cfg
        },
    )
    .unwrap();
    let held_out = simulate_measurements(&model, &val, 200.0, 0.5, &clean).unwrap();
    let fit = least_squares(&model, &base, &train).unwrap();
    let (pred, truth) = fit.predict(&model, &base, &held_out).unwrap();
    let rmse = rmse_per_joint(6, &pred, &truth);
    let scale = rmse_per_joint(6, &DVector::zeros(truth.len()), &truth);
    for j in 0..6 {
        assert!(
            rmse[j] < 0.01 * scale[j],
            "joint {}: {} vs torque RMS {}",
            j + 1,
            rmse[j],
            scale[j]
        );
    }
}

#[cfg(feature = "sdp")]
#[test]
fn physically_consistent_fit_is_realisable_and_no_worse_held_out() {
    let s = setup();
    let ls = least_squares(&s.model, &s.base, &s.train).unwrap();
    let (ls_pred, truth) = ls.predict(&s.model, &s.base, &s.held_out).unwrap();
    let ls_rmse = rmse_per_joint(6, &ls_pred, &truth);
    // A CAD-like prior: every true parameter off by up to ±30 %.
    let mut rng = Rng::new(21);
    let truth_pi = model_parameters(&s.model);
    let prior = DVector::from_iterator(
        truth_pi.len(),
        truth_pi.iter().map(|x| x * rng.range(0.7, 1.3)),
    );
    let pc = physically_consistent(&s.model, &s.train, &prior, 1e-4).unwrap();
    for i in 0..s.model.nbodies() {
        let body = spatial::Inertia::from_params(
            &pc.pi.as_slice()[PARAMS_PER_BODY * i..PARAMS_PER_BODY * (i + 1)],
        );
        assert!(body.mass > 0.0, "body {i} mass {}", body.mass);
        let eig = body.pseudo_inertia().symmetric_eigenvalues();
        assert!(
            eig.min() >= -1e-7 * eig.amax(),
            "body {i} pseudo-inertia {eig}"
        );
    }
    let pc_model = with_parameters(&s.model, pc.pi.as_slice()).unwrap();
    let mut data = Data::new(&pc_model);
    let mut pc_pred = DVector::zeros(truth.len());
    for k in 0..s.held_out.len() {
        let row = |m: &nalgebra::DMatrix<f64>| -> Vec<f64> { m.row(k).iter().copied().collect() };
        let (q, v, a) = (row(&s.held_out.q), row(&s.held_out.v), row(&s.held_out.a));
        let mut tau = rnea(&pc_model, &mut data, &q, &v, &a).unwrap().clone();
        tau += friction(&pc_model, &mut data, &v, 0.0).unwrap();
        pc_pred.rows_mut(6 * k, 6).copy_from(&tau);
    }
    let pc_rmse = rmse_per_joint(6, &pc_pred, &truth);
    println!("held-out RMSE LS {ls_rmse:.4?}\n             PC {pc_rmse:.4?}");
    let (ls_sum, pc_sum): (f64, f64) = (ls_rmse.iter().sum(), pc_rmse.iter().sum());
    assert!(
        pc_sum <= ls_sum * 1.01,
        "physically consistent {pc_sum} vs least squares {ls_sum}"
    );
}

#[test]
fn identify_by_default_is_least_squares_on_the_default_base() {
    let s = setup();
    let fit = identify(&s.model, &s.train, &IdentifySettings::default()).unwrap();
    let base = base_parameters(&s.model, BASE_STATES, 1).unwrap();
    let ls = least_squares(&s.model, &base, &s.train).unwrap();
    assert_eq!(fit.method, Method::LeastSquares);
    assert_eq!(
        (&fit.base, &fit.beta, &fit.rmse),
        (&base, &ls.beta, &ls.rmse)
    );
    assert_eq!(fit.pi, None);
    let (pred, _) = ls.predict(&s.model, &base, &s.held_out).unwrap();
    assert_eq!(fit.predict(&s.model, &s.held_out).unwrap(), pred);
}

#[test]
fn a_method_is_chosen_by_name() {
    let s = setup();
    let by_name = IdentifySettings {
        method: "least_squares".parse().unwrap(),
        seed: 3,
        ..IdentifySettings::default()
    };
    let fit = identify(&s.model, &s.train, &by_name).unwrap();
    assert_eq!(fit.base, base_parameters(&s.model, BASE_STATES, 3).unwrap());
    let err = "ridge".parse::<Method>().unwrap_err();
    assert!(matches!(&err, RobotError::UnknownName { name, known, .. }
        if name == "ridge" && *known == Method::NAMES));
}

#[test]
fn samples_must_agree_in_shape() {
    let (q, v) = (
        nalgebra::DMatrix::zeros(4, 6),
        nalgebra::DMatrix::zeros(3, 6),
    );
    let err = Samples::new(q.clone(), v, q.clone(), q.clone()).unwrap_err();
    assert_eq!(
        err,
        RobotError::Shape {
            what: "v (shaped as q)",
            got: (3, 6),
            expected: (4, 6),
        }
    );
    let motion = Samples::motion(q.clone(), q.clone(), q.clone()).unwrap();
    assert_eq!((motion.len(), motion.tau.shape()), (4, (4, 6)));
}

#[cfg(not(feature = "sdp"))]
#[test]
fn physically_consistent_without_the_sdp_feature_says_which_feature() {
    let (model, _) = arm::model_with_brick().unwrap();
    let empty = Samples::motion(
        nalgebra::DMatrix::zeros(0, 6),
        nalgebra::DMatrix::zeros(0, 6),
        nalgebra::DMatrix::zeros(0, 6),
    )
    .unwrap();
    let settings = IdentifySettings {
        method: Method::PhysicallyConsistent,
        ..IdentifySettings::default()
    };
    let err = identify(&model, &empty, &settings).unwrap_err();
    assert!(
        matches!(err, RobotError::MissingFeature { feature: "sdp", .. }),
        "{err:?}"
    );
    let msg = err.to_string();
    assert!(
        msg.contains("physically_consistent") && msg.contains("`sdp`"),
        "{msg}"
    );
}

#[cfg(feature = "sdp")]
#[test]
fn identify_physically_consistent_defaults_its_prior_to_the_model() {
    let s = setup();
    let settings = IdentifySettings {
        method: Method::PhysicallyConsistent,
        ..IdentifySettings::default()
    };
    let fit = identify(&s.model, &s.train, &settings).unwrap();
    let direct = physically_consistent(
        &s.model,
        &s.train,
        &model_parameters(&s.model),
        IdentifySettings::default().weight,
    )
    .unwrap();
    assert_eq!(fit.pi.as_ref(), Some(&direct.pi));
    assert_eq!(fit.beta, fit.base.project(&direct.pi));
    assert_eq!(fit.rmse, direct.rmse);
    // A prior is checked where it is read.
    let mut prior = model_parameters(&s.model);
    prior[3] = f64::NAN;
    let bad = IdentifySettings {
        prior: Some(prior),
        ..settings
    };
    assert!(matches!(
        identify(&s.model, &s.train, &bad),
        Err(RobotError::BadArgument { what: "prior", .. })
    ));
}

#[test]
fn an_excitation_is_planned_for_the_default_base_and_sampled_over_one_period() {
    let (model, _) = arm::model_with_brick().unwrap();
    let cfg = ExcitationConfig {
        iterations: 5,
        samples: 40,
        seed: 4,
        ..ExcitationConfig::default()
    };
    let ex = plan_excitation(&model, &cfg, 20.0).unwrap();
    let base = base_parameters(&model, BASE_STATES, 4).unwrap();
    let (traj, cond) = optimize_excitation(&model, &base, &cfg).unwrap();
    assert_eq!((&ex.trajectory, ex.condition), (&traj, cond));
    // 10 s at 20 Hz: 200 instants from t = 0, the period's end left to the next repetition.
    let s = &ex.samples;
    assert_eq!((s.t.len(), s.q.shape()), (200, (200, 6)));
    assert_eq!((s.t[0], s.t[199]), (0.0, 199.0 / 20.0));
    let (mut q, mut v, mut a) = ([0.0; 6], [0.0; 6], [0.0; 6]);
    traj.sample(s.t[57], &mut q, &mut v, &mut a);
    let row = |m: &nalgebra::DMatrix<f64>| -> Vec<f64> { m.row(57).iter().copied().collect() };
    assert_eq!(
        (row(&s.q), row(&s.v), row(&s.a)),
        (q.to_vec(), v.to_vec(), a.to_vec())
    );
    for bad in [0.0, -5.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            plan_excitation(&model, &cfg, bad),
            Err(RobotError::BadArgument {
                what: "rate_hz",
                ..
            })
        ));
        assert!(traj.sample_period(bad).is_err());
    }
}
