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
