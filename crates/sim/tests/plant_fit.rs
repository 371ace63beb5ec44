//! `trowel calibrate` on known plants: presses simulated with known keys (on their own seed)
//! are the measurements, and the fit, starting elsewhere and pressing other bricks, must recover
//! the keys within its own stated uncertainty, from summary cells and from recorded presses.

use trowel_sim::plant_fit::{self, FitSettings, TargetCell, Targets};
use trowel_sim::scenario::ThicknessDistribution;
use trowel_sim::{run_campaign, CampaignSpec, Method, PlantKind, Scenario};

const KEYS: [&str; 2] = ["thickness.mean_mm", "thickness.std_mm"];
const TRUTH: [f64; 2] = [2.8, 0.3];

/// The paper's experiment settings on the axis plant, thickness drawn normal (mean, std) mm.
fn plant(mean_mm: f64, std_mm: f64, seed: u64) -> Scenario {
    let mut s = Scenario::named("paper_experiment").unwrap();
    s.run.plant = PlantKind::Axis;
    s.run.seed = seed;
    s.thickness.distribution = ThicknessDistribution::Normal;
    s.thickness.min_mm = 1.5;
    s.thickness.max_mm = 4.2;
    s.thickness.mean_mm = mean_mm;
    s.thickness.std_mm = std_mm;
    s
}

/// The "measured" presses: constant 1 mm/s and feedforward at 6 and 8 N on `n` bricks of the
/// true plant under seed 99 (the fit presses seed 1's bricks).
fn measured(n: usize) -> trowel_sim::CampaignResult {
    let truth = plant(TRUTH[0], TRUTH[1], 99).to_si().unwrap();
    let spec = CampaignSpec {
        methods: vec![Method::Constant, Method::Feedforward],
        forces_n: vec![6.0, 8.0],
        runs: n,
    };
    run_campaign(
        &truth,
        &spec,
        &trowel_sim::RunOptions::TRACED,
        &trowel_sim::silent,
    )
    .unwrap()
}

fn settings() -> FitSettings {
    FitSettings {
        runs: 30,
        max_iterations: 12,
        ..FitSettings::new(KEYS.iter().map(|k| k.to_string()).collect())
    }
}

fn assert_recovered(report: &plant_fit::FitReport) {
    for (k, truth) in report.keys.iter().zip(TRUTH) {
        assert!(k.se > 0.0 && k.se.is_finite(), "{k:?}");
        assert!(
            (k.value - truth).abs() <= 3.0 * k.se,
            "{}: fitted {} ± {}, truth {truth}",
            k.key,
            k.value,
            k.se
        );
        // It moved: the start was off by more than the stated uncertainty.
        assert!((k.start - truth).abs() > 2.0 * k.se, "{k:?}");
    }
    assert!(report.chi2 < 3.0 * report.dof as f64 + 10.0, "{report:?}");
}

#[test]
fn recovers_thickness_from_summary_cells() {
    let n = 30;
    let measured = measured(n);
    let cells: Vec<TargetCell> = measured
        .cells
        .iter()
        .filter(|c| c.method == Method::Feedforward || c.f_d_n == 8.0)
        .map(|c| TargetCell {
            method: c.method,
            f_d_n: c.f_d_n,
            mean_n: c.f_max_mean_n,
            std_n: c.f_max_std_n,
            n,
        })
        .collect();
    let targets = Targets::new(cells).unwrap();
    let report = plant_fit::fit(&plant(2.5, 0.15, 1), &targets, &settings(), &mut |_| {}).unwrap();
    assert_recovered(&report);
    // The report's predictions are the fitted scenario's, bit for bit, whether or not the fit
    // ran them again.
    let again = plant_fit::predict(&report.scenario, &targets.cells, 30, settings().seed).unwrap();
    let reported: Vec<f64> = report.residuals.iter().map(|r| r.predicted_n).collect();
    let fresh: Vec<f64> = again.iter().flat_map(|(m, s)| [*m, *s]).collect();
    assert_eq!(reported, fresh);
    // The fitted scenario is a scenario: it parses back with the fitted values.
    let text = plant_fit::fitted_toml(&report, "cells", "test").unwrap();
    let back = Scenario::from_toml_str(&text).unwrap();
    assert_eq!(back.thickness.mean_mm, report.keys[0].value);
    assert!(text.contains("# thickness.mean_mm = "));

    // One point at a time, in order, on this thread: the same fit bit for bit as rayon's
    // parallel batches, and every Jacobian asked for both keys' points at once.
    let base = plant(2.5, 0.15, 1);
    let mut sizes = Vec::new();
    let serial = plant_fit::fit_with(&base, &targets, &settings(), &mut |_| {}, &mut |points| {
        sizes.push(points.len());
        points
            .iter()
            .map(|x| plant_fit::evaluate(&base, &targets.cells, &settings(), x))
            .collect()
    })
    .unwrap();
    assert_eq!(format!("{serial:?}"), format!("{report:?}"));
    assert!(sizes.iter().filter(|&&n| n == 2).count() >= 2, "{sizes:?}");
    assert_eq!(sizes.iter().sum::<usize>(), report.evaluations);
}

#[test]
fn recovers_thickness_from_recorded_presses_in_a_csv() {
    let n = 30;
    let measured = measured(n);
    let dir = std::env::temp_dir().join(format!("trowel-fit-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut targets_toml = String::new();
    for (method, f_d) in [
        (Method::Constant, 8.0),
        (Method::Feedforward, 6.0),
        (Method::Feedforward, 8.0),
    ] {
        let name = format!("{}_{f_d}.csv", method.name());
        let mut csv = String::from("press,t_s,position_mm,force_n\n");
        for p in measured
            .presses
            .iter()
            .filter(|p| p.summary.method == method && p.summary.f_d_n == f_d)
        {
            for row in &p.trace {
                csv += &format!("{},{},{},{}\n", p.brick, row.t, row.x * 1e3, row.f_true);
            }
        }
        std::fs::write(dir.join(&name), csv).unwrap();
        targets_toml += &format!(
            "[[presses]]\npath = \"{name}\"\nmethod = \"{}\"\nf_d_n = {f_d:?}\n\n",
            method.name()
        );
    }
    let path = dir.join("targets.toml");
    std::fs::write(&path, targets_toml).unwrap();
    let targets = Targets::load(&path).unwrap();
    assert_eq!(targets.cells.len(), 3);
    assert!(targets.cells.iter().all(|c| c.n == n));
    // The CSV's peaks are the presses' own peak forces.
    let direct: Vec<f64> = measured
        .presses
        .iter()
        .filter(|p| p.summary.method == Method::Constant && p.summary.f_d_n == 8.0)
        .map(|p| p.summary.f_max_n)
        .collect();
    let mean = direct.iter().sum::<f64>() / n as f64;
    assert!((targets.cells[0].mean_n - mean).abs() < 1e-9);
    let report = plant_fit::fit(&plant(2.5, 0.15, 1), &targets, &settings(), &mut |_| {}).unwrap();
    assert_recovered(&report);
}

#[test]
fn bad_targets_and_keys_are_named() {
    let bad_key = plant_fit::key_value(&Scenario::default(), "thickness.thicc_mm").unwrap_err();
    assert!(
        bad_key.to_string().contains("thickness.thicc_mm"),
        "{bad_key}"
    );
    let empty = Targets::new(Vec::new()).unwrap_err();
    assert!(empty.to_string().contains("[[cell]]"), "{empty}");
    let one = Targets::new(vec![TargetCell {
        method: Method::Constant,
        f_d_n: 8.0,
        mean_n: 8.0,
        std_n: 1.0,
        n: 1,
    }])
    .unwrap_err();
    assert!(one.to_string().contains("n ≥ 2"), "{one}");
}
