//! What a plant is fitted to: cells of measured peak forces (a method at a desired force, their
//! mean, spread and count), written as `[[cell]]` tables or computed from recorded presses
//! (`[[presses]]`: a trowel Parquet table or MCAP log, or a CSV of t, position and force).
//!
//! ```toml
//! [[cell]]            # Sec. 3.5: constant 1 mm/s
//! method = "constant"
//! f_d_n = 8.0
//! mean_n = 8.1333
//! std_n = 1.4946
//! n = 10
//!
//! [[presses]]         # every press of a trowel table, grouped by (method, F_d)
//! path = "presses.parquet"
//!
//! [[presses]]         # or of a dataset directory (`trowel campaign --out DIR/`)
//! path = "presses/"
//!
//! [[presses]]         # a CSV of presses: press,t_s,position_mm,force_n (one row per sample)
//! path = "constant.csv"
//! method = "constant"
//! f_d_n = 8.0
//! ```
//!
//! A recorded press enters the fit through its peak force, the quantity the targets compare.

use crate::strategy::Method;
use crate::SimError;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// One measured cell: presses of `method` aimed at `f_d_n`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct TargetCell {
    /// Strategy.
    pub method: Method,
    /// Desired peak force, N (the nominal one for open-loop methods).
    pub f_d_n: f64,
    /// Mean peak force, N.
    pub mean_n: f64,
    /// Standard deviation of the peak force, N.
    pub std_n: f64,
    /// Presses behind the figure.
    pub n: usize,
}

/// A file of recorded presses.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PressFile {
    /// The file: `.parquet` (a trowel table), a directory of them (a trowel dataset), `.mcap`
    /// (a trowel log) or `.csv`.
    pub path: PathBuf,
    /// The method of a CSV's presses (Parquet and MCAP rows name their own).
    pub method: Option<Method>,
    /// The desired peak force of a CSV's presses, N.
    pub f_d_n: Option<f64>,
}

/// A targets file as written.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct TargetsFile {
    #[serde(default)]
    cell: Vec<TargetCell>,
    #[serde(default)]
    presses: Vec<PressFile>,
}

/// The cells a fit matches, each with its sampling errors.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Targets {
    /// Every cell, from tables and from recorded presses.
    pub cells: Vec<TargetCell>,
}

fn bad(path: &Path, reason: impl std::fmt::Display) -> SimError {
    SimError::Parse {
        path: path.display().to_string(),
        reason: reason.to_string(),
    }
}

impl Targets {
    /// Reads a targets file; press files are found relative to it.
    pub fn load(path: &Path) -> Result<Targets, SimError> {
        let text = std::fs::read_to_string(path).map_err(|e| SimError::read(path, e))?;
        let file: TargetsFile = toml::from_str(&text).map_err(|e| bad(path, e))?;
        let dir = path.parent().unwrap_or(Path::new("."));
        let mut cells = file.cell;
        for p in &file.presses {
            let at = if p.path.is_absolute() {
                p.path.clone()
            } else {
                dir.join(&p.path)
            };
            cells.extend(cells_of(&peaks_of(&at, p)?));
        }
        Targets::new(cells).map_err(|e| match e {
            SimError::Scenario { why, .. } => bad(path, why),
            other => other,
        })
    }

    /// Checked cells: at least one, each with n ≥ 2, a finite mean and a positive spread.
    pub fn new(cells: Vec<TargetCell>) -> Result<Targets, SimError> {
        if cells.is_empty() {
            return Err(SimError::Scenario {
                field: "targets",
                value: 0.0,
                why: "no [[cell]] or [[presses]] to fit to",
            });
        }
        for c in &cells {
            let ok = c.n >= 2 && c.mean_n.is_finite() && c.std_n.is_finite() && c.std_n > 0.0;
            if !ok {
                return Err(SimError::Scenario {
                    field: "targets",
                    value: c.n as f64,
                    why: "every cell needs n ≥ 2 presses, a finite mean_n and std_n > 0",
                });
            }
            crate::Scenario::check_force("targets f_d_n", c.f_d_n)?;
        }
        Ok(Targets { cells })
    }

    /// The sampling standard errors of a cell's mean and spread when `runs` simulated presses
    /// are set against its `n` measured ones: σ²/n + σ²/runs, and σ²/(2(n − 1)) + σ²/(2(runs − 1)).
    pub fn sigmas(c: &TargetCell, runs: usize) -> (f64, f64) {
        let (n, r) = (c.n as f64, runs.max(2) as f64);
        let s2 = c.std_n * c.std_n;
        (
            (s2 / n + s2 / r).sqrt(),
            (s2 / (2.0 * (n - 1.0)) + s2 / (2.0 * (r - 1.0))).sqrt(),
        )
    }
}

/// One recorded press: its method, desired force and peak force.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RecordedPeak {
    /// Strategy.
    pub method: Method,
    /// Desired peak force, N.
    pub f_d_n: f64,
    /// Peak force, N.
    pub f_max_n: f64,
}

/// Groups recorded peaks by (method, F_d), in first-seen order: mean, spread (n − 1) and count.
pub fn cells_of(peaks: &[RecordedPeak]) -> Vec<TargetCell> {
    let mut groups: Vec<(Method, f64, Vec<f64>)> = Vec::new();
    for p in peaks {
        match groups
            .iter_mut()
            .find(|g| g.0 == p.method && g.1.to_bits() == p.f_d_n.to_bits())
        {
            Some(g) => g.2.push(p.f_max_n),
            None => groups.push((p.method, p.f_d_n, vec![p.f_max_n])),
        }
    }
    groups
        .into_iter()
        .map(|(method, f_d_n, f)| {
            let n = f.len();
            let mean = f.iter().sum::<f64>() / n as f64;
            let var = f.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n.max(2) - 1) as f64;
            TargetCell {
                method,
                f_d_n,
                mean_n: mean,
                std_n: var.sqrt(),
                n,
            }
        })
        .collect()
}

/// The peak forces of a press file.
pub fn peaks_of(path: &Path, file: &PressFile) -> Result<Vec<RecordedPeak>, SimError> {
    if path.is_dir() {
        return dataset_peaks(path);
    }
    match path.extension().and_then(|e| e.to_str()) {
        Some("csv") => {
            let (Some(method), Some(f_d_n)) = (file.method, file.f_d_n) else {
                return Err(bad(
                    path,
                    "a CSV of presses needs `method` and `f_d_n` in its [[presses]] table",
                ));
            };
            csv_peaks(path, method, f_d_n)
        }
        Some("parquet") => parquet_peaks(path),
        Some("mcap") => mcap_peaks(path),
        _ => Err(bad(
            path,
            "recorded presses are a .parquet table, a directory of them, an .mcap log or a .csv",
        )),
    }
}

/// `press,t_s,position_mm,force_n`, one row per sample, with a header row: each press's peak.
fn csv_peaks(path: &Path, method: Method, f_d_n: f64) -> Result<Vec<RecordedPeak>, SimError> {
    let text = std::fs::read_to_string(path).map_err(|e| SimError::read(path, e))?;
    let mut lines = text.lines().filter(|l| !l.trim().is_empty());
    let header: Vec<&str> = lines
        .next()
        .ok_or_else(|| bad(path, "empty CSV"))?
        .split(',')
        .map(str::trim)
        .collect();
    if header != ["press", "t_s", "position_mm", "force_n"] {
        return Err(bad(
            path,
            format!(
                "the header must be press,t_s,position_mm,force_n, not {}",
                header.join(",")
            ),
        ));
    }
    let mut peaks: Vec<(String, f64)> = Vec::new();
    for (i, line) in lines.enumerate() {
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let force = fields
            .get(3)
            .and_then(|f| f.parse::<f64>().ok())
            .filter(|f| f.is_finite())
            .ok_or_else(|| {
                bad(
                    path,
                    format!("row {}: expected 4 fields, a finite force_n", i + 2),
                )
            })?;
        let press = fields[0].to_string();
        match peaks.iter_mut().find(|p| p.0 == press) {
            Some(p) => p.1 = p.1.max(force),
            None => peaks.push((press, force)),
        }
    }
    Ok(peaks
        .into_iter()
        .map(|(_, f_max_n)| RecordedPeak {
            method,
            f_d_n,
            f_max_n,
        })
        .collect())
}

#[cfg(feature = "parquet")]
fn parquet_peaks(path: &Path) -> Result<Vec<RecordedPeak>, SimError> {
    use parquet::file::reader::{FileReader, SerializedFileReader};
    let file = std::fs::File::open(path).map_err(|e| SimError::read(path, e))?;
    let reader = SerializedFileReader::new(file).map_err(|e| bad(path, e))?;
    let columns = crate::row::PressRow::COLUMNS;
    let index = |name: &str| columns.iter().position(|c| c.name == name);
    let (Some(im), Some(ifd), Some(ifm)) = (index("method"), index("f_d_n"), index("f_max_n"))
    else {
        return Err(bad(path, "not a trowel press table"));
    };
    let mut out = Vec::new();
    for row in reader.get_row_iter(None).map_err(|e| bad(path, e))? {
        use parquet::record::RowAccessor;
        let row = row.map_err(|e| bad(path, e))?;
        let method = row.get_string(im).map_err(|e| bad(path, e))?;
        out.push(RecordedPeak {
            method: crate::strategy::method_named(method)?,
            f_d_n: row.get_double(ifd).map_err(|e| bad(path, e))?,
            f_max_n: row.get_double(ifm).map_err(|e| bad(path, e))?,
        });
    }
    Ok(out)
}

/// The part files of a dataset directory in name order, which is the campaign's order; the
/// open part of a killed run (a hidden `.partial`) is skipped, as Parquet readers skip it.
fn dataset_peaks(dir: &Path) -> Result<Vec<RecordedPeak>, SimError> {
    let mut parts: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| SimError::read(dir, e))?
        .flatten()
        .map(|e| e.path())
        .filter(|p| {
            let name = p.file_name().map(|n| n.to_string_lossy().into_owned());
            name.is_some_and(|n| !n.starts_with(['.', '_']) && n.ends_with(".parquet"))
        })
        .collect();
    if parts.is_empty() {
        return Err(bad(
            dir,
            "a directory of presses holds no .parquet part files",
        ));
    }
    parts.sort();
    let mut out = Vec::new();
    for part in parts {
        out.extend(parquet_peaks(&part)?);
    }
    Ok(out)
}

#[cfg(not(feature = "parquet"))]
fn parquet_peaks(path: &Path) -> Result<Vec<RecordedPeak>, SimError> {
    Err(bad(
        path,
        "this build reads Parquet tables only with the `parquet` feature (the trowel CLI has it)",
    ))
}

#[cfg(feature = "mcap")]
fn mcap_peaks(path: &Path) -> Result<Vec<RecordedPeak>, SimError> {
    let bytes = std::fs::read(path).map_err(|e| SimError::read(path, e))?;
    let mut out = Vec::new();
    for m in mcap::MessageStream::new(&bytes).map_err(|e| bad(path, e))? {
        let m = m.map_err(|e| bad(path, e))?;
        if m.channel.topic != "/summary" {
            continue;
        }
        let row: serde_json::Value = serde_json::from_slice(&m.data).map_err(|e| bad(path, e))?;
        let field = |k: &str| {
            row.get(k)
                .and_then(serde_json::Value::as_f64)
                .ok_or_else(|| bad(path, format!("a /summary message without `{k}`")))
        };
        let method = row
            .get("method")
            .and_then(serde_json::Value::as_str)
            .ok_or_else(|| bad(path, "a /summary message without `method`"))?;
        out.push(RecordedPeak {
            method: crate::strategy::method_named(method)?,
            f_d_n: field("f_d_n")?,
            f_max_n: field("f_max_n")?,
        });
    }
    Ok(out)
}

#[cfg(not(feature = "mcap"))]
fn mcap_peaks(path: &Path) -> Result<Vec<RecordedPeak>, SimError> {
    Err(bad(
        path,
        "this build reads MCAP logs only with the `mcap` feature (the trowel CLI has it)",
    ))
}
