//! The README's finding about today's plant family, pinned: fitted with `trowel calibrate` on
//! the paper's open-loop figures alone (Sec. 3.5, Table 3's feedforward rows), it fits them, and
//! then predicts the paper's feedback (Table 3) far outside its sampling uncertainty. The bounds
//! are the paper's figures and their sampling errors at the assumed n = 10.

use std::path::Path;
use trowel_sim::plant_fit::{self, FitSettings, Targets};
use trowel_sim::{Method, PlantKind, Scenario};

fn targets(name: &str) -> Targets {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/targets");
    Targets::load(&root.join(name)).unwrap()
}

#[test]
fn fitted_on_the_open_loop_figures_the_family_misses_the_closed_loop_ones() {
    let mut base = Scenario::realistic();
    base.run.plant = PlantKind::Axis;
    let settings = FitSettings::new(vec![
        "thickness.mean_mm".into(),
        "thickness.std_mm".into(),
        "mortar.mismatch".into(),
    ]);
    let open = targets("paper_open_loop.toml");
    let report = plant_fit::fit(&base, &open, &settings, &mut |_| {}).unwrap();
    // A good fit: χ² within its 99 % range on 7 degrees of freedom (18.5).
    assert!(report.chi2 < 18.5, "open-loop chi2 {}", report.chi2);
    let closed = targets("paper_closed_loop.toml");
    let report = plant_fit::validate(report, &closed, &settings).unwrap();
    // Rejected: at every F_d feedback's predicted spread is more than twice the paper's, many
    // sampling errors away.
    for r in report.validation.iter().filter(|r| r.statistic == "std") {
        assert_eq!(r.method, Method::Feedback);
        assert!(
            r.predicted_n > 2.0 * r.target_n && r.z > 5.0,
            "{} N: predicted {} N against the paper's {} N",
            r.f_d_n,
            r.predicted_n,
            r.target_n
        );
    }
}

/// The README's table of fitted families, row by row. The stated χ² values (open-loop to 0.1,
/// closed-loop to 1) are a snapshot of the simulator's own result that keeps the README in step;
/// the evidence is the bound: every closed-loop χ² is far outside its 99.9 % range on 14 figures
/// (36.1, the χ² quantile).
#[test]
fn the_readme_family_table() {
    let set = |s: &mut Scenario, key: &str, v: serde_json::Value| {
        *s = s
            .with_overrides(&serde_json::Map::from_iter([(key.to_string(), v)]))
            .unwrap();
    };
    let mut validation = targets("paper_closed_loop.toml").cells;
    validation.extend(targets("paper_wall.toml").cells);
    let validation = Targets::new(validation).unwrap();
    type Row = (
        &'static [(&'static str, f64)],
        &'static [&'static str],
        f64,
        f64,
    );
    let rows: [Row; 5] = [
        (
            &[],
            &["thickness.mean_mm", "thickness.std_mm", "mortar.mismatch"],
            9.4,
            2949.0,
        ),
        (
            &[("mortar.mismatch", 0.0)],
            &["thickness.mean_mm", "thickness.std_mm"],
            9.4,
            16005.0,
        ),
        (
            &[("mortar.mismatch", 0.0), ("mortar.relaxation_time_s", 2.0)],
            &[
                "thickness.mean_mm",
                "thickness.std_mm",
                "mortar.relaxation_time_s",
            ],
            7.2,
            11517.0,
        ),
        (
            &[("mortar.mismatch", 0.0), ("mortar.relaxation_time_s", 1.0)],
            &[
                "thickness.mean_mm",
                "thickness.std_mm",
                "mortar.relaxation_equilibrium",
            ],
            6.8,
            11010.0,
        ),
        (
            &[("thickness.std_mm", 0.05)],
            &["thickness.mean_mm", "mortar.mismatch"],
            9.6,
            4801.0,
        ),
    ];
    for (i, (fixed, keys, open_chi2, closed_chi2)) in rows.iter().enumerate() {
        let mut base = Scenario::realistic();
        base.run.plant = PlantKind::Axis;
        if i == 1 {
            set(&mut base, "mortar.plant", "identified".into());
        }
        for (k, v) in *fixed {
            set(&mut base, k, (*v).into());
        }
        let settings = FitSettings::new(keys.iter().map(|k| k.to_string()).collect());
        let report = plant_fit::fit(
            &base,
            &targets("paper_open_loop.toml"),
            &settings,
            &mut |_| {},
        )
        .unwrap();
        let report = plant_fit::validate(report, &validation, &settings).unwrap();
        assert!(
            (report.chi2 - open_chi2).abs() < 0.05,
            "row {i}: open chi2 {}",
            report.chi2
        );
        assert!(
            (report.validation_chi2 - closed_chi2).abs() < 0.5,
            "row {i}: closed chi2 {}",
            report.validation_chi2
        );
        assert!(report.validation_chi2 > 36.1);
    }
}
