use super::*;
use trowel_fpc::PressConfig;
use trowel_mortar::Identified;

#[test]
fn the_defaults_are_the_cores_paper_settings() {
    let cfg = Scenario::default().to_si().unwrap();
    let paper = PressConfig::<f64>::paper();
    let p = cfg.press();
    // The mm round trip may move the last ulp; nothing more.
    for (x, y) in [
        (p.v0, paper.v0),
        (p.v_min, paper.v_min),
        (p.v_max, paper.v_max),
        (p.a_m, paper.a_m),
        (p.a_r, paper.a_r),
        (p.v_creep, paper.v_creep),
        (p.dt, paper.dt),
        (cfg.mortar().model.a(), Identified::PAPER.a()),
        (cfg.mortar().model.b(), Identified::PAPER.b()),
    ] {
        assert!((x - y).abs() <= 4.0 * f64::EPSILON * y.abs(), "{x} vs {y}");
    }
    assert_eq!(
        (p.k_f, p.f_activation, p.f_abort),
        (paper.k_f, paper.f_activation, paper.f_abort)
    );
}

#[test]
fn implausible_values_are_refused_with_the_key_as_a_file_writes_it() {
    let mut bad = Scenario::default();
    bad.thickness.max_mm = 1e308;
    let e = bad.to_si().unwrap_err().to_string();
    assert!(
        e.contains("thickness.max_mm") && e.contains("[0.05, 20] mm"),
        "{e}"
    );
    let mut bad = Scenario::default();
    bad.thickness.gap_mm = 2.5;
    assert!(matches!(
        bad.to_si(),
        Err(SimError::Scenario {
            field: "thickness.gap_mm",
            ..
        })
    ));
    let mut bad = Scenario::default();
    bad.sensor.rate_hz = 2000.0;
    assert!(bad
        .to_si()
        .unwrap_err()
        .to_string()
        .contains("sensor.rate_hz"));
    let mut bad = Scenario::default();
    bad.controller.rated_accel_mm_s2 = Some(200.0);
    assert!(bad
        .to_si()
        .unwrap_err()
        .to_string()
        .contains("controller.rated_accel_mm_s2"));
}

#[test]
fn the_stiffening_correlation_reaches_the_adaptive_strategy_and_must_lie_inside_the_unit_interval()
{
    let mut scenario = Scenario::default();
    scenario.controller.adaptive_stiffening_correlation = 0.5;
    let cfg = scenario.to_si().unwrap();
    let (_, adaptive) = crate::strategy::adaptive_config(&cfg, &crate::Calibration::none());
    assert_eq!(adaptive.stiffening_correlation, 0.5);
    // The default is the core's own.
    let cfg = Scenario::default().to_si().unwrap();
    let (_, adaptive) = crate::strategy::adaptive_config(&cfg, &crate::Calibration::none());
    let core = trowel_fpc::AdaptiveConfig::<f64>::for_period(cfg.dt());
    assert_eq!(adaptive.stiffening_correlation, core.stiffening_correlation);
    for bad in [1.0, -1.0, 1.5, f64::NAN] {
        let mut scenario = Scenario::default();
        scenario.controller.adaptive_stiffening_correlation = bad;
        let e = scenario.to_si().unwrap_err().to_string();
        assert!(
            e.contains("controller.adaptive_stiffening_correlation"),
            "{bad}: {e}"
        );
    }
}

#[test]
fn every_key_is_documented_in_the_scenarios_readme_and_has_its_flat_name() {
    let readme = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/README.md"),
    )
    .unwrap();
    let value = serde_json::to_value(Scenario::default()).unwrap();
    let mut keys = 0;
    for (section, entries) in value.as_object().unwrap() {
        assert!(keys::SECTIONS.contains(&section.as_str()), "{section}");
        for key in entries.as_object().unwrap().keys() {
            keys += 1;
            assert!(
                readme.contains(&format!("| `{key}` |")),
                "scenarios/README.md lacks [{section}] `{key}`"
            );
            // Exactly one flat name reaches it.
            let flat: Vec<&str> = keys::FLAT_KEYS
                .iter()
                .filter(|(_, s, k)| s == section && k == key)
                .map(|(f, _, _)| *f)
                .chain(
                    keys::SAME_NAME
                        .iter()
                        .filter(|(k, s)| s == section && k == key)
                        .map(|(k, _)| *k),
                )
                .collect();
            assert_eq!(flat.len(), 1, "[{section}] {key}: flat names {flat:?}");
        }
    }
    assert_eq!(keys, keys::FLAT_KEYS.len() + keys::SAME_NAME.len());
}

#[test]
fn overrides_take_flat_dotted_and_section_keys_and_name_unknown_ones() {
    let mut o = Map::new();
    o.insert("gap_mm".into(), 0.4.into());
    o.insert("sensor.rate_hz".into(), 100.0.into());
    o.insert("run".into(), serde_json::json!({"plant": "axis"}));
    let s = Scenario::default().with_overrides(&o).unwrap();
    assert_eq!(s.thickness.gap_mm, 0.4);
    assert_eq!(s.sensor.rate_hz, 100.0);
    assert_eq!(s.run.plant, crate::PlantKind::Axis);
    o.insert("colour".into(), 3.into());
    let e = Scenario::default()
        .with_overrides(&o)
        .unwrap_err()
        .to_string();
    assert!(e.contains("unknown scenario key `colour`"), "{e}");
}

#[test]
fn a_flat_file_reads_as_its_sectioned_twin_with_a_note() {
    let flat = "sensor_rate_hz = 100.0\naccel_mm_s2 = 20.0\nplant = \"axis\"\n";
    let sectioned =
        "[sensor]\nrate_hz = 100.0\n[controller]\naccel_mm_s2 = 20.0\n[run]\nplant = \"axis\"\n";
    let (a, notes) = Scenario::parse(flat, "old.toml").unwrap();
    let (b, none) = Scenario::parse(sectioned, "new.toml").unwrap();
    assert_eq!(a, b);
    assert!(none.is_empty());
    let note = deprecation_note("old.toml", &notes).unwrap();
    assert!(note.contains("sensor_rate_hz → [sensor] rate_hz"), "{note}");
    // The same key twice, flat and in its section, is refused.
    let twice = "sensor_rate_hz = 100.0\n[sensor]\nrate_hz = 200.0\n";
    assert!(Scenario::parse(twice, "x.toml")
        .unwrap_err()
        .to_string()
        .contains("given twice"));
}

#[test]
fn the_shipped_scenarios_are_sectioned_and_the_experiment_file_is_the_cores_preset() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let text = std::fs::read_to_string(&path).unwrap();
            let (s, flat) = Scenario::parse(&text, &path.display().to_string())
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            s.to_si()
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            assert!(flat.is_empty(), "{}: flat keys {flat:?}", path.display());
        }
    }
    let exp = Scenario::from_toml_file(&dir.join("paper_experiment.toml"))
        .unwrap()
        .to_si()
        .unwrap();
    let core = PressConfig::<f64>::paper_experiment();
    let p = exp.press();
    for (x, y) in [
        (p.a_m, core.a_m),
        (p.a_r, core.a_r),
        (p.k_f, core.k_f),
        (p.v_creep, core.v_creep),
    ] {
        assert!((x - y).abs() <= 4.0 * f64::EPSILON * y.abs(), "{x} vs {y}");
    }
}
