//! The results the issue names, on reduced runs: Fig. 9 on the axis plant, and on the arm plant
//! with sensor noise the Table 3 comparison (feedback within 1 % and 0.1 N std, the other two
//! several times more spread, all within 0.02 mm of x_d).

use trowel_sim::{
    run_campaign, run_press, BrickSpec, Calibration, CampaignSpec, Method, PlantKind, Scenario,
    SimConfig,
};

/// The paper's defaults on the axis plant.
fn axis() -> Scenario {
    let mut s = Scenario::default();
    s.run.plant = PlantKind::Axis;
    s
}

fn brick(cfg: &SimConfig, mm: f64) -> BrickSpec {
    BrickSpec {
        thickness: mm * 1e-3,
        ..cfg.brick(3).unwrap()
    }
}

#[test]
fn fig9_on_the_axis_plant_with_the_load_cell() {
    let s = axis().to_si().unwrap();
    for (f_d, l) in [
        (8.0, 2.3),
        (8.0, 2.5),
        (8.0, 2.7),
        (6.0, 2.3),
        (7.0, 2.3),
        (9.0, 2.3),
    ] {
        let r = run_press(
            &s,
            &Calibration::none(),
            Method::Feedback,
            f_d,
            &brick(&s, l),
            false,
        )
        .unwrap()
        .summary;
        assert!(
            (r.f_max_n - f_d).abs() <= 0.01 * f_d,
            "F_d {f_d} at {l} mm: {}",
            r.f_max_n
        );
        assert!(r.position_error_mm.abs() <= 1e-3 && r.final_velocity_mm_s == 0.0 && r.completed);
    }
}

#[test]
fn arm_campaign_reproduces_table_3() {
    let s = Scenario::default().to_si().unwrap();
    let spec = CampaignSpec {
        methods: vec![Method::Constant, Method::Feedforward, Method::Feedback],
        forces_n: vec![7.5, 9.0],
        runs: 8,
    };
    let cells = run_campaign(
        &s,
        &spec,
        &trowel_sim::RunOptions::ORACLE,
        &trowel_sim::silent,
    )
    .unwrap()
    .cells;
    let get = |m: Method, f: f64| {
        cells
            .iter()
            .find(|c| c.method == m && c.f_d_n == f)
            .unwrap()
    };
    for f in [7.5, 9.0] {
        let fb = get(Method::Feedback, f);
        assert_eq!(fb.oracle_unreach, Some(0));
        assert_eq!(fb.unreach + fb.faults, 0);
        assert!(fb.bias_pct < 1.0, "feedback {f} N: {} %", fb.bias_pct);
        assert!(
            fb.f_max_std_n < 0.1,
            "feedback {f} N: std {}",
            fb.f_max_std_n
        );
        for m in [Method::Constant, Method::Feedforward] {
            let other = get(m, f);
            assert!(
                other.f_max_std_n > 3.0 * fb.f_max_std_n,
                "{m:?} std {} vs feedback {}",
                other.f_max_std_n,
                fb.f_max_std_n
            );
        }
        for m in [Method::Constant, Method::Feedforward, Method::Feedback] {
            assert!(
                get(m, f).position_error_max_mm < 0.02,
                "{m:?} position error {}",
                get(m, f).position_error_max_mm
            );
        }
    }
}

#[test]
fn a_brick_outside_its_own_reach_is_counted_and_averaged() {
    // 2.7 mm of mortar: even the slowest press gives about 7.2 N, so F_d = 7 N is unreachable.
    let mut s = axis();
    s.thickness.brick_mm = Some(2.7);
    let s = s.to_si().unwrap();
    let spec = CampaignSpec {
        methods: vec![Method::Feedback],
        forces_n: vec![7.0, 8.0],
        runs: 3,
    };
    let r = run_campaign(
        &s,
        &spec,
        &trowel_sim::RunOptions::ORACLE,
        &trowel_sim::silent,
    )
    .unwrap();
    let (cells, presses) = (r.cells, r.presses);
    // The controller's own check and the oracle agree here, and every brick is in the mean,
    // pressed as softly as the limits allow: above F_d, so the bias is what it costs.
    assert_eq!(
        (cells[0].runs, cells[0].unreach, cells[0].oracle_unreach),
        (3, 3, Some(3))
    );
    assert!(cells[0].f_max_mean_n > 7.0, "{:?}", cells[0]);
    let bias = (cells[0].f_max_mean_n - 7.0) / 7.0 * 100.0;
    assert!(
        (cells[0].bias_pct - bias).abs() < 1e-12 && cells[0].mae_pct >= cells[0].bias_pct - 1e-9
    );
    assert_eq!((cells[1].unreach, cells[1].oracle_unreach), (0, Some(0)));
    assert!(presses
        .iter()
        .filter(|p| p.summary.f_d_n == 7.0)
        .all(|p| p.summary.unreachable.is_some()));
}

#[test]
fn campaigns_are_bit_identical_whatever_the_thread_count() {
    let mut s = axis();
    s.sensor.noise_n = 0.05;
    s.mortar.mismatch = 0.1;
    let spec = CampaignSpec {
        methods: vec![Method::Feedback, Method::Feedforward],
        forces_n: vec![8.0],
        runs: 12,
    };
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let cells = pool
            .install(|| {
                run_campaign(
                    &s.to_si().unwrap(),
                    &spec,
                    &trowel_sim::RunOptions::ORACLE,
                    &trowel_sim::silent,
                )
            })
            .unwrap()
            .cells;
        serde_json::to_string(&cells).unwrap()
    };
    assert_eq!(run(1), run(2));
    let mut other_seed = s.clone();
    other_seed.run.seed = 2;
    let cells = run_campaign(
        &other_seed.to_si().unwrap(),
        &spec,
        &trowel_sim::RunOptions::ORACLE,
        &trowel_sim::silent,
    )
    .unwrap()
    .cells;
    assert_ne!(
        serde_json::to_string(&cells).unwrap(),
        run(1),
        "the seed must matter"
    );
}

#[test]
fn sensor_faults_end_in_a_reported_safe_stop() {
    use trowel_sim::config::FaultKind;
    use trowel_sim::scenario::FaultSpec;
    for (kind, magnitude) in [
        (FaultKind::Nan, 0.0),
        (FaultKind::Dropout, 0.0),
        (FaultKind::Spike, 50.0),
    ] {
        let fault = FaultSpec {
            kind,
            at_s: 0.6,
            duration_s: 0.05,
            magnitude_n: magnitude,
        };
        let mut s = axis();
        s.sensor.faults = vec![fault];
        let s = s.to_si().unwrap();
        let r = run_press(
            &s,
            &Calibration::none(),
            Method::Feedback,
            8.0,
            &brick(&s, 2.5),
            false,
        )
        .unwrap()
        .summary;
        assert!(!r.completed, "{kind:?}");
        assert_eq!(r.faults.len(), 1, "{kind:?}: {:?}", r.faults);
        assert_eq!(r.final_velocity_mm_s, 0.0);
        assert!(r.position_error_mm < 0.0, "stopped short of the target");
    }
}

#[test]
fn the_papers_100_hz_load_cell_still_reaches_the_force() {
    let mut s = axis();
    s.sensor.rate_hz = 100.0;
    let s = s.to_si().unwrap();
    let r = run_press(
        &s,
        &Calibration::none(),
        Method::Feedback,
        8.0,
        &brick(&s, 2.5),
        false,
    )
    .unwrap()
    .summary;
    assert!((r.f_max_n - 8.0).abs() < 0.02 * 8.0, "{}", r.f_max_n);
}

#[test]
fn a_faulty_load_cell_ends_in_its_named_fault_and_the_campaign_counts_it() {
    use trowel_sim::config::FaultKind;
    use trowel_sim::scenario::FaultSpec;
    // The four cells of the load-cell safety issue, on the paper's axis press: dead from the
    // start, saturating at 4 N (a 4 N cell asked for 8 N), a −5 N offset the zeroing missed,
    // and dead after contact.
    let cases = [
        (FaultKind::Stuck, 0.0, 0.0, 200.0, 8.0, "no_contact"),
        (FaultKind::Saturate, 0.0, 4.0, 4.0, 8.0, "sensor_saturated"),
        (FaultKind::Offset, 0.0, -5.0, 200.0, 8.0, "bad_zero"),
        (FaultKind::Stuck, 0.5, 0.0, 200.0, 8.0, "force_lost"),
    ];
    for (kind, at_s, magnitude_n, range_n, f_d, says) in cases {
        for method in [
            Method::Constant,
            Method::Feedforward,
            Method::Feedback,
            Method::Adaptive,
        ] {
            let mut s = axis();
            s.sensor.range_n = range_n;
            s.sensor.faults = vec![FaultSpec {
                kind,
                at_s,
                duration_s: 3600.0,
                magnitude_n,
            }];
            let s = s.to_si().unwrap();
            let r = run_press(
                &s,
                &Calibration::run(&s).unwrap(),
                method,
                f_d,
                &brick(&s, 2.5),
                false,
            )
            .unwrap()
            .summary;
            assert!(!r.completed, "{kind:?} {method:?}");
            assert_eq!(r.faults.len(), 1, "{kind:?} {method:?}: {:?}", r.faults);
            assert_eq!(r.faults[0].name(), says, "{kind:?} {method:?}");
            assert_eq!(r.final_velocity_mm_s, 0.0, "{kind:?} {method:?}");
        }
    }
    // A campaign on the shipped dead cell counts every press as faulted.
    let dead = Scenario::named("dead_cell").unwrap().to_si().unwrap();
    let spec = CampaignSpec {
        methods: vec![Method::Feedback, Method::Adaptive],
        forces_n: vec![8.0],
        runs: 3,
    };
    for cell in run_campaign(
        &dead,
        &spec,
        &trowel_sim::RunOptions::ORACLE,
        &trowel_sim::silent,
    )
    .unwrap()
    .cells
    {
        assert_eq!(cell.faults, cell.runs, "{:?}", cell.method);
    }
}
