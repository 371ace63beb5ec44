//! `trowel campaign --out DIR/`: the per-press table as a dataset of part files that a killed
//! run leaves readable, every finished press once and in order.

use parquet::file::reader::{FileReader, SerializedFileReader};
use parquet::record::RowAccessor;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Presses of one method at one force on the axis plant: the brick index is the stream order.
const CAMPAIGN: [&str; 8] = [
    "campaign",
    "--plant",
    "axis",
    "--methods",
    "constant",
    "--forces-n",
    "8",
    "--threads",
];

fn fresh_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("trowel-dataset-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// The closed part files, in name order.
fn parts(dir: &Path) -> Vec<PathBuf> {
    let mut parts: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|entries| entries.flatten().map(|e| e.path()).collect())
        .unwrap_or_default();
    parts.retain(|p| {
        let name = p.file_name().unwrap().to_string_lossy().into_owned();
        name.starts_with("part-") && name.ends_with(".parquet")
    });
    parts.sort();
    parts
}

/// The brick column of every closed part, and each part's row count.
fn bricks(dir: &Path) -> (Vec<u64>, Vec<usize>) {
    let (mut bricks, mut sizes) = (Vec::new(), Vec::new());
    for part in parts(dir) {
        let reader = SerializedFileReader::new(std::fs::File::open(&part).unwrap())
            .unwrap_or_else(|e| panic!("{} is not a whole Parquet file: {e}", part.display()));
        let before = bricks.len();
        for row in reader.get_row_iter(None).unwrap() {
            bricks.push(row.unwrap().get_ulong(0).unwrap());
        }
        sizes.push(bricks.len() - before);
    }
    (bricks, sizes)
}

#[test]
fn a_finished_dataset_holds_every_press_in_order_and_a_marker() {
    let dir = fresh_dir("done");
    let out = format!("{}/", dir.display());
    let mut args = CAMPAIGN.to_vec();
    args.extend(["2", "--runs", "2500", "--json", "--out", &out]);
    let run = Command::new(env!("CARGO_BIN_EXE_trowel"))
        .args(&args)
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let (bricks, sizes) = bricks(&dir);
    assert_eq!(bricks, (0..2500).collect::<Vec<u64>>());
    // 1024 presses a part at most, so at least three parts; more when a part stays open 2 s.
    assert!(
        sizes.len() >= 3 && sizes.iter().all(|&n| (1..=1024).contains(&n)),
        "{sizes:?}"
    );
    assert!(dir.join("_SUCCESS").exists());
    let hidden: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().starts_with('.'))
        .collect();
    assert!(hidden.is_empty(), "an open part was left: {hidden:?}");

    // A second run into the same directory would read as one with the first: refused.
    let again = Command::new(env!("CARGO_BIN_EXE_trowel"))
        .args(&args)
        .output()
        .unwrap();
    assert_eq!(again.status.code(), Some(2));
    let err = String::from_utf8_lossy(&again.stderr);
    assert!(err.contains("already holds a dataset"), "{err}");
    assert_eq!(
        parts(&dir).len(),
        sizes.len(),
        "the refused run wrote a part"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_killed_campaign_keeps_every_finished_press() {
    let dir = fresh_dir("killed");
    let out = format!("{}/", dir.display());
    let mut args = CAMPAIGN.to_vec();
    args.extend(["1", "--runs", "1000000", "--json", "--out", &out]);
    let mut child = Command::new(env!("CARGO_BIN_EXE_trowel"))
        .args(&args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while parts(&dir).len() < 2 {
        assert!(
            start.elapsed() < Duration::from_secs(300),
            "no two parts closed in 300 s"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    child.kill().unwrap(); // SIGKILL: no handler runs, nothing is flushed
    child.wait().unwrap();
    let (bricks, sizes) = bricks(&dir);
    assert!(sizes.len() >= 2, "{sizes:?}");
    // Every closed press once, in order, from the first: nothing lost before the open part.
    assert_eq!(bricks, (0..bricks.len() as u64).collect::<Vec<u64>>());
    assert!(!dir.join("_SUCCESS").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}
