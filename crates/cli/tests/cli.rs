//! The `trowel` binary at the process boundary: paper numbers out, one clear error line and a
//! non-zero exit on bad input, and no half-written output file.

use std::process::{Command, Output};

fn trowel(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_trowel"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn json(out: &Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("one JSON object")
}

fn fails_with(args: &[&str], needle: &str) {
    let out = trowel(args);
    assert_eq!(out.status.code(), Some(2), "{args:?} should fail");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(needle),
        "{args:?}: stderr {err:?} lacks {needle:?}"
    );
    assert!(
        out.stdout.is_empty(),
        "{args:?} printed output despite failing"
    );
}

#[test]
fn reach_prints_the_papers_range() {
    let v = json(&trowel(&["reach", "--json"]));
    assert_eq!(
        format!(
            "{:.2} {:.2}",
            v["f_low_n"].as_f64().unwrap(),
            v["f_high_n"].as_f64().unwrap()
        ),
        "5.96 9.73"
    );
    // A thicker layer: by hand F_low = 3.25·2.2 + 0.305·(0.2·(2.2 − 0.0048 − 0.0002) + 0.992/300 + 0.008/300).
    let v = json(&trowel(&["reach", "--json", "--thickness-mm", "2.7"]));
    let low = 3.25 * 2.2 + 0.305 * (0.2 * (2.2 - 0.005) + 1.0 / 300.0);
    assert!((v["f_low_n"].as_f64().unwrap() - low).abs() < 1e-9);
}

#[test]
fn feedforward_solves_or_names_the_range() {
    let v = json(&trowel(&["feedforward", "--force-n", "8", "--json"]));
    assert!((v["f_hat_n"].as_f64().unwrap() - 8.0).abs() < 1e-9);
    let v_s = v["v_s_mm_s"].as_f64().unwrap();
    assert!(v_s > 1.0 && v_s < 8.0);
    fails_with(
        &["feedforward", "--force-n", "10"],
        "outside the reachable range [5.9605, 9.7327] N",
    );
}

#[test]
fn press_reports_what_the_issue_names() {
    let v = json(&trowel(&[
        "press",
        "--method",
        "feedback",
        "--force-n",
        "8",
        "--brick-thickness-mm",
        "2.6",
        "--json",
    ]));
    for key in [
        "f_max_n",
        "position_error_mm",
        "final_velocity_mm_s",
        "duration_s",
        "faults",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert!((v["f_max_n"].as_f64().unwrap() - 8.0).abs() < 0.08);
}

#[test]
fn bad_input_is_one_line_and_a_non_zero_exit() {
    fails_with(
        &["reach", "--thickness-mm", "-1"],
        "thickness.nominal_mm (--thickness-mm) = -1 is outside the plausible range [0.05, 20] mm",
    );
    fails_with(
        &["press", "--brick-thickness-mm", "1e308"],
        "thickness.brick_mm (--brick-thickness-mm) = 1e308 is outside the plausible range",
    );
    fails_with(&["press", "--force-n", "1e9"], "f_d");
    fails_with(
        &["reach", "--gap-mm", "3"],
        "invalid thickness.gap_mm (--gap-mm) = 3",
    );
    fails_with(&["reach", "--vmin-mm-s", "9"], "v_min");
    let out = trowel(&["press", "--method", "sideways"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("invalid value 'sideways'"));
    fails_with(&["urdf", "/nonexistent/arm.urdf"], "cannot read URDF file");
    let dir = std::env::temp_dir().join(format!("trowel-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.urdf");
    std::fs::write(&bad, r#"<robot name="r"><link name="a"/><joint name="j" type="floating"><parent link="a"/><child link="b"/></joint><link name="b"/></robot>"#).unwrap();
    fails_with(
        &["urdf", bad.to_str().unwrap()],
        "joint `j` has unsupported type `floating`",
    );
    fails_with(
        &["press", "--mcap", "/nonexistent/dir/run.mcap"],
        "cannot write /nonexistent/dir/run.mcap",
    );
    fails_with(&["campaign", "--runs", "0"], "invalid runs = 0");
}

#[test]
fn urdf_lists_the_shipped_arm() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../robot/assets/arm6.urdf");
    let v = json(&trowel(&["urdf", path, "--json"]));
    assert_eq!(v["dof"], 6);
    assert!((v["total_mass_kg"].as_f64().unwrap() - 9.55).abs() < 1e-9);
    assert_eq!(v["joints"][2]["effort"], 60.0);
}

#[test]
fn outputs_appear_only_when_complete() {
    let dir = std::env::temp_dir().join(format!("trowel-out-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mcap = dir.join("press.mcap");
    let png = dir.join("press.png");
    let out = trowel(&[
        "press",
        "--plant",
        "axis",
        "--mcap",
        mcap.to_str().unwrap(),
        "--plot",
        png.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(mcap.exists() && png.exists());
    assert!(!dir.join("press.mcap.partial").exists());
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[1..4], b"PNG");
}

#[test]
fn wall_builds_the_corner_and_refuses_bad_layouts() {
    let dir = std::env::temp_dir().join(format!("trowel-wall-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let png = dir.join("wall.png");
    let mcap = dir.join("wall.mcap");
    let v = json(&trowel(&[
        "wall",
        "--method",
        "feedback",
        "--json",
        "--plot",
        png.to_str().unwrap(),
        "--mcap",
        mcap.to_str().unwrap(),
    ]));
    assert_eq!(v["bricks"], 24);
    let w = &v["walls"][0];
    assert!((w["f_max_mean_n"].as_f64().unwrap() - 9.0).abs() < 0.1);
    assert!(w["f_max_std_n"].as_f64().unwrap() < 0.1);
    assert!(png.exists() && mcap.exists());
    let bad = dir.join("overlap.toml");
    std::fs::write(
        &bad,
        "name = \"bad\"\nbricks = [[350.0, 0.0, 100.0, 0.0], [355.0, 0.0, 100.0, 0.0]]\n",
    )
    .unwrap();
    fails_with(&["wall", "--layout", bad.to_str().unwrap()], "overlap");
    fails_with(
        &["wall", "--layout", "/nonexistent/layout.toml"],
        "cannot read /nonexistent/layout.toml",
    );
}

#[test]
fn the_experiments_acceleration_alone_is_accepted_and_a_conflict_names_the_key() {
    // --accel-mm-s2 20 (Sec. 3.5) alone: the creep speed follows it (A_m δt = 0.02 mm/s). The
    // range by hand at A_m = 20 mm/s²: decelerate 1 → 0.2 mm/s over 0.024 mm, cruise, brake over
    // 0.001 mm; ∫v dp = 0.2 (2.2 − 0.025) + (1 − 0.008)/60 + 0.008/60 mm²/s.
    let v = json(&trowel(&[
        "reach",
        "--json",
        "--thickness-mm",
        "2.7",
        "--accel-mm-s2",
        "20",
    ]));
    let low = 3.25 * 2.2 + 0.305 * (0.2 * (2.2 - 0.025) + 0.992 / 60.0 + 0.008 / 60.0);
    assert!(
        (v["f_low_n"].as_f64().unwrap() - low).abs() < 1e-9,
        "{v} vs {low}"
    );
    for args in [
        &["press", "--json", "--plant", "axis", "--accel-mm-s2", "20"][..],
        &[
            "feedforward",
            "--json",
            "--force-n",
            "8",
            "--accel-mm-s2",
            "20",
        ],
    ] {
        let out = trowel(args);
        assert!(
            out.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    // A creep speed the user set that the acceleration cannot brake from in one tick.
    let dir = std::env::temp_dir().join(format!("trowel-creep-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("creep.toml");
    std::fs::write(&file, "accel_mm_s2 = 20.0\ncreep_mm_s = 0.05\n").unwrap();
    fails_with(
        &["press", "--config", file.to_str().unwrap()],
        "controller.creep_mm_s",
    );
    // The reachability query (Eq. 6-10) does not use the creep speed, so it is not refused for it.
    let reach = json(&trowel(&[
        "reach",
        "--json",
        "--config",
        file.to_str().unwrap(),
    ]));
    assert!(reach["f_high_n"].as_f64().unwrap() > reach["f_low_n"].as_f64().unwrap());
    std::fs::remove_dir_all(&dir).ok();
}

/// `--set section.key=VALUE` for every key of a (sectioned) scenario file, its value written
/// back as TOML.
fn as_flags(toml_text: &str) -> Vec<String> {
    let table: toml::Table = toml::from_str(toml_text).expect("a shipped scenario parses");
    let inline = |v: &toml::Value| match v {
        // An array of tables (faults) as one inline TOML array.
        toml::Value::Array(items) => format!(
            "[{}]",
            items
                .iter()
                .map(|i| i.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
        other => other.to_string(),
    };
    let mut flags = Vec::new();
    for (section, entries) in &table {
        let toml::Value::Table(entries) = entries else {
            panic!("`{section}` is not a section: the shipped files are sectioned");
        };
        for (k, v) in entries {
            flags.push("--set".to_string());
            flags.push(format!("{section}.{k}={}", inline(v)));
        }
    }
    flags
}

#[test]
fn every_shipped_scenario_given_as_flags_alone_presses_as_its_file() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    for name in [
        "paper",
        "paper_experiment",
        "realistic",
        "faults",
        "dead_cell",
    ] {
        let text = std::fs::read_to_string(dir.join(format!("{name}.toml"))).unwrap();
        let flags = as_flags(&text);
        assert!(flags.len() >= 2, "{name}: no keys");
        let mut by_flags: Vec<&str> = vec!["press", "--json", "--plant", "axis"];
        by_flags.extend(flags.iter().map(String::as_str));
        let from_file = json(&trowel(&[
            "press", "--json", "--plant", "axis", "--config", name,
        ]));
        assert_eq!(json(&trowel(&by_flags)), from_file, "{name}: {flags:?}");
    }
    // A bare word is a string; a key that is not a scenario's is named.
    let relaxing = json(&trowel(&[
        "press",
        "--json",
        "--plant",
        "axis",
        "--set",
        "mortar.plant=relaxing",
    ]));
    assert_eq!(relaxing["mortar"]["law"], "relaxing");
    fails_with(
        &["press", "--set", "sensor_rate=100"],
        "unknown scenario key `sensor_rate`",
    );
    fails_with(&["press", "--set", "sensor_rate_hz"], "KEY=VALUE");
}

#[test]
fn sweep_envelope_runs_a_grid_and_draws_its_heatmaps() {
    let dir = std::env::temp_dir().join(format!("trowel-envelope-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let png = dir.join("envelope.png");
    let v = json(&trowel(&[
        "sweep",
        "envelope",
        "--plant",
        "axis",
        "--runs",
        "3",
        "--forces-n",
        "7",
        "--grid",
        "mortar.mismatch=0,0.2",
        "--grid",
        "controller.sensor_delay_ms=0,2",
        "--plot",
        png.to_str().unwrap(),
        "--json",
    ]));
    assert_eq!(v["scenario"], "twin");
    assert_eq!(
        v["keys"],
        serde_json::json!(["mortar.mismatch", "controller.sensor_delay_ms"])
    );
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 4);
    assert_eq!(rows[1]["point"], serde_json::json!([0, 2]));
    // Feedback and adaptive by default, every brick counted.
    for r in rows {
        let cells = r["cells"].as_array().unwrap();
        assert_eq!(cells.len(), 2);
        assert!(cells.iter().all(|c| c["runs"] == 3));
    }
    assert!(std::fs::metadata(&png).unwrap().len() > 1000);
    // Three keys cannot be drawn: one error, before anything runs, and no file.
    let three = dir.join("three.png");
    fails_with(
        &[
            "sweep",
            "envelope",
            "--grid",
            "mortar.mismatch=0",
            "--grid",
            "seed=1,2",
            "--grid",
            "controller.k_f_n=1",
            "--plot",
            three.to_str().unwrap(),
        ],
        "one or two --grid keys",
    );
    assert!(!three.exists());
    fails_with(
        &["sweep", "envelope", "--grid", "mortar.mismatch"],
        "KEY=V1,V2",
    );
    fails_with(
        &["sweep", "envelope", "--grid", "mortar.mismatch=0,2"],
        "mortar.mismatch",
    );
    fails_with(&["sweep", "envelope"], "--grid");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn threads_zero_is_refused_with_the_valid_range() {
    fails_with(
        &["campaign", "--threads", "0", "--runs", "1"],
        "give 1 or more",
    );
    fails_with(
        &["campaign", "--threads", "many", "--runs", "1"],
        "give 1 or more",
    );
    let v = json(&trowel(&[
        "campaign",
        "--threads",
        "1",
        "--runs",
        "1",
        "--plant",
        "axis",
        "--methods",
        "constant",
        "--forces-n",
        "8",
        "--json",
    ]));
    assert_eq!(v["cells"][0]["runs"], 1);
}

#[test]
fn a_campaign_reports_its_simulated_time_and_realtime_factor() {
    use parquet::file::reader::{FileReader, SerializedFileReader};
    use parquet::record::RowAccessor;
    let dir = std::env::temp_dir().join(format!("trowel-realtime-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let table = dir.join("presses.parquet");
    let t = table.display().to_string();
    let v = json(&trowel(&[
        "campaign",
        "--plant",
        "axis",
        "--methods",
        "constant,feedback",
        "--forces-n",
        "8",
        "--runs",
        "5",
        "--json",
        "--out",
        &t,
    ]));
    // The simulated time is the presses' durations, summed from the per-press table.
    let reader = SerializedFileReader::new(std::fs::File::open(&table).unwrap()).unwrap();
    let at = trowel_sim::row::PressRow::COLUMNS
        .iter()
        .position(|c| c.name == "duration_s")
        .unwrap();
    let total: f64 = reader
        .get_row_iter(None)
        .unwrap()
        .map(|r| r.unwrap().get_double(at).unwrap())
        .sum();
    let simulated = v["simulated_s"].as_f64().unwrap();
    assert!(
        (simulated - total).abs() < 1e-9 * total,
        "{simulated} against {total}"
    );
    let (wall, factor) = (
        v["wall_s"].as_f64().unwrap(),
        v["realtime_factor"].as_f64().unwrap(),
    );
    assert!(wall > 0.0 && (factor * wall - simulated).abs() < 1e-9 * simulated);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_brick_pressed_without_a_scenario_says_which_scenario_it_is_from() {
    // `press` defaults to the paper's settings and `campaign` to the twin, so brick 3 of the
    // one is not brick 3 of the other: the press says so and names the flag that matches them.
    let paper = trowel(&["press", "--brick", "3", "--json"]);
    let note = String::from_utf8_lossy(&paper.stderr);
    assert!(note.contains("--config twin"), "stderr {note:?}");
    let twin = trowel(&["press", "--config", "twin", "--brick", "3", "--json"]);
    assert!(
        twin.stderr.is_empty(),
        "{:?}",
        String::from_utf8_lossy(&twin.stderr)
    );
    let thickness = |out: &Output| json(out)["thickness_mm"].as_f64().unwrap();
    assert_ne!(thickness(&paper), thickness(&twin));
    // A press that names no brick is not reproducing one: no note.
    assert!(trowel(&["press", "--json"]).stderr.is_empty());
    let zero = trowel(&["press", "--brick", "0", "--json"]);
    assert!(String::from_utf8_lossy(&zero.stderr).contains("--config twin"));
}
