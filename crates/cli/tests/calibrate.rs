//! `trowel calibrate` from recorded presses as the CLI writes them: a campaign on a known plant
//! (mean mortar thickness 2.8 mm, its own seed) saved as a Parquet table and an MCAP log, then a
//! fit of the thickness from each file, starting at 2.5 mm on other bricks, which must land
//! within three of its own standard errors.

use std::process::Command;

const PLANT: [&str; 12] = [
    "--config",
    "paper_experiment",
    "--plant",
    "axis",
    "--set",
    "thickness.distribution=normal",
    "--set",
    "thickness.min_mm=1.5",
    "--set",
    "thickness.max_mm=4.2",
    "--set",
    "thickness.std_mm=0.3",
];

fn trowel(args: &[&str]) -> std::process::Output {
    let out = Command::new(env!("CARGO_BIN_EXE_trowel"))
        .args(args)
        .output()
        .expect("the binary runs");
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

#[test]
fn recovers_a_thickness_from_a_parquet_table_and_from_an_mcap_log() {
    let dir = std::env::temp_dir().join(format!("trowel-calibrate-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (table, log) = (dir.join("measured.parquet"), dir.join("measured.mcap"));
    let mut args = vec![
        "campaign",
        "--methods",
        "constant,feedforward",
        "--forces-n",
        "6,8",
    ];
    args.extend([
        "--runs",
        "30",
        "--seed",
        "99",
        "--set",
        "thickness.mean_mm=2.8",
    ]);
    args.extend(PLANT);
    let (t, l) = (table.display().to_string(), log.display().to_string());
    args.extend(["--out", &t, "--mcap", &l]);
    trowel(&args);
    // The same campaign again as a dataset directory (`--out DIR/`): the fit reads its parts.
    let dataset = format!("{}/", dir.join("measured").display());
    let n = args.len();
    args.truncate(n - 4);
    args.extend(["--out", &dataset]);
    trowel(&args);
    for file in ["measured.parquet", "measured.mcap", "measured/"] {
        let targets = dir.join(format!("{}.toml", file.trim_end_matches('/')));
        std::fs::write(&targets, format!("[[presses]]\npath = \"{file}\"\n")).unwrap();
        let tp = targets.display().to_string();
        let mut fit = vec!["calibrate", "--targets", &tp, "--fit", "thickness.mean_mm"];
        fit.extend(["--runs", "30", "--json", "--set", "thickness.mean_mm=2.5"]);
        fit.extend(PLANT);
        let out = trowel(&fit);
        let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let key = &report["keys"][0];
        let (value, se) = (key["value"].as_f64().unwrap(), key["se"].as_f64().unwrap());
        assert!(
            (value - 2.8).abs() <= 3.0 * se && se < 0.1,
            "{file}: {value} ± {se}"
        );
        // 4 cells (constant and feedforward at 6 and 8 N) of 30 presses: 8 residuals.
        assert_eq!(report["residuals"].as_array().unwrap().len(), 8, "{file}");
    }
}

#[test]
fn a_fit_refuses_an_unknown_key_and_a_bad_targets_file() {
    let dir = std::env::temp_dir().join(format!("trowel-calibrate-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let targets = dir.join("t.toml");
    std::fs::write(
        &targets,
        "[[cell]]\nmethod = \"constant\"\nf_d_n = 8.0\nmean_n = 8.0\nstd_n = 1.0\nn = 10\n",
    )
    .unwrap();
    let tp = targets.display().to_string();
    let out = Command::new(env!("CARGO_BIN_EXE_trowel"))
        .args(["calibrate", "--targets", &tp, "--fit", "thickness.thicc_mm"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("thickness.thicc_mm"));
    std::fs::write(&targets, "[[cell]]\nmethod = \"constant\"\n").unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_trowel"))
        .args(["calibrate", "--targets", &tp, "--fit", "thickness.mean_mm"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("t.toml") && err.contains("f_d_n"), "{err}");
}
