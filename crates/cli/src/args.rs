//! The command line's shape: subcommands, their flags (paper units, with the unit in the
//! name) and how flags override a scenario. Defaults that belong to the simulator are not
//! repeated here: an absent flag means "the scenario's value" or "the main job's".

use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;
use trowel_sim::{Method, PlantKind, Scenario, SimError, SweepKind};

#[derive(Parser)]
#[command(
    name = "trowel",
    version,
    about = "Force-position control of robotic bricklaying with wet mortar (Zhou et al. 2025)"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand)]
pub enum Command {
    /// Reachable peak-force range [F_low, F_high] of the nominal press (Eq. 6, 7, 10).
    #[command(allow_negative_numbers = true)]
    Reach(Common),
    /// The feedforward profile whose peak force is F_d (Eq. 11, 12).
    #[command(allow_negative_numbers = true)]
    Feedforward {
        #[command(flatten)]
        common: Common,
        /// Desired peak force, N.
        #[arg(long)]
        force_n: f64,
    },
    /// One simulated press of brick `--brick` of the scenario.
    #[command(allow_negative_numbers = true)]
    Press(PressArgs),
    /// Many bricks x methods x forces: the Table 3 / Fig. 13 comparison.
    #[command(allow_negative_numbers = true)]
    Campaign(CampaignArgs),
    /// The Fig. 9 families: feedback presses over thicknesses or forces.
    #[command(allow_negative_numbers = true)]
    Sweep(SweepArgs),
    /// Build a wall (Sec. 3.6): pick, dip, plan, press, release for every brick of a layout.
    #[command(allow_negative_numbers = true)]
    Wall(WallArgs),
    /// Fit scenario keys so simulated presses match measured ones (`trowel calibrate`).
    #[command(allow_negative_numbers = true)]
    Calibrate(CalibrateArgs),
    /// What a URDF model holds.
    Urdf {
        /// The URDF file.
        file: PathBuf,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
    },
}

/// Scenario overrides shared by every command; each sets the scenario key of the same name.
#[derive(Args, Clone)]
pub struct Common {
    /// Scenario: a shipped one by name (paper, paper_experiment, realistic, twin, faults, dead_cell) or a TOML
    /// file (keys in scenarios/README.md); flags override it. Default: the paper's simulation
    /// settings; for `campaign`, `sweep mismatch` and `sweep envelope`, twin.
    #[arg(long)]
    pub config: Option<String>,
    /// Nominal mortar thickness the plan uses, mm (paper 2.3).
    #[arg(long)]
    pub thickness_mm: Option<f64>,
    /// Final joint gap, mm (paper 0.5).
    #[arg(long)]
    pub gap_mm: Option<f64>,
    /// Contact velocity v0, mm/s (paper 1).
    #[arg(long)]
    pub v0_mm_s: Option<f64>,
    /// Lowest cruise speed, mm/s (paper 0.2).
    #[arg(long)]
    pub vmin_mm_s: Option<f64>,
    /// Highest speed, mm/s (paper 8).
    #[arg(long)]
    pub vmax_mm_s: Option<f64>,
    /// Maximum acceleration A_m, mm/s² (paper 100).
    #[arg(long)]
    pub accel_mm_s2: Option<f64>,
    /// The controller's mortar a, N·s/mm² (paper 0.305).
    #[arg(long)]
    pub mortar_a_n_s_per_mm2: Option<f64>,
    /// The controller's mortar b, N/mm (paper 3.25).
    #[arg(long)]
    pub mortar_b_n_per_mm: Option<f64>,
    /// Plant: axis or arm (default: the scenario's, arm).
    #[arg(long)]
    pub plant: Option<PlantKind>,
    /// Seed of every draw (default: the scenario's, 1).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Any scenario key, its value as a scenario file writes it (TOML; a bare word is a string):
    /// `--set sensor.rate_hz=100 --set mortar.plant=relaxing` (or the flat names of
    /// scenarios/README.md, `--set sensor_rate_hz=100`). Repeatable; the flags above win.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

#[derive(Args, Clone)]
pub struct Outputs {
    /// Write an MCAP log (Foxglove-ready).
    #[arg(long)]
    pub mcap: Option<PathBuf>,
    /// Write a PNG plot.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Stream the log's topics live to the Foxglove app over WebSocket, on HOST:PORT
    /// (open "Foxglove WebSocket" at ws://HOST:PORT; layouts/foxglove/press.json lays it out).
    #[arg(long, value_name = "ADDR", num_args = 0..=1,
          default_missing_value = trowel_sim::log::LiveOptions::DEFAULT_ADDR)]
    pub live: Option<String>,
    /// Simulated seconds per second in the live view (0: as fast as it runs).
    #[arg(long, default_value_t = 1.0, requires = "live", value_parser = non_negative)]
    pub live_speed: f64,
}

#[derive(Args)]
pub struct CalibrateArgs {
    #[command(flatten)]
    pub common: Common,
    /// The measured presses: `[[cell]]` tables (method, f_d_n, mean_n, std_n, n) and
    /// `[[presses]]` files (a trowel .parquet or .mcap, or a .csv of press,t_s,position_mm,force_n).
    #[arg(long)]
    pub targets: PathBuf,
    /// The scenario keys to fit, comma-separated (`thickness.mean_mm,thickness.std_mm`).
    #[arg(long, value_delimiter = ',', required = true)]
    pub fit: Vec<String>,
    /// Simulated bricks per target cell and evaluation (default 40).
    #[arg(long)]
    pub runs: Option<usize>,
    /// Levenberg-Marquardt steps at most (default 20).
    #[arg(long)]
    pub max_iterations: Option<usize>,
    /// Targets files the fit does not use, predicted by the fitted plant (comma-separated).
    #[arg(long, value_delimiter = ',')]
    pub validate: Vec<PathBuf>,
    /// Write the fitted scenario here, with its provenance.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

#[derive(Args)]
pub struct PressArgs {
    #[command(flatten)]
    pub common: Common,
    #[command(flatten)]
    pub out: Outputs,
    /// Press strategy: constant, feedforward, feedback or adaptive.
    #[arg(long, default_value = "feedback")]
    pub method: Method,
    /// Desired peak force, N.
    #[arg(long, default_value_t = trowel_fpc::PressConfig::<f64>::paper().f_d)]
    pub force_n: f64,
    /// Which brick of the scenario (its drawn thickness and mortar); brick 0 if not given.
    #[arg(long)]
    pub brick: Option<u64>,
    /// This brick's mortar thickness instead of the drawn one, mm (the plan keeps the nominal).
    #[arg(long = "brick-thickness-mm")]
    pub brick_thickness_mm: Option<f64>,
}

#[derive(Args)]
pub struct CampaignArgs {
    #[command(flatten)]
    pub common: Common,
    #[command(flatten)]
    pub out: Outputs,
    /// Methods to compare (default: all four, constant,feedforward,feedback,adaptive).
    #[arg(long, value_delimiter = ',')]
    pub methods: Option<Vec<Method>>,
    /// Desired peak forces, N (default: 6,7,8,9).
    #[arg(long, value_delimiter = ',')]
    pub forces_n: Option<Vec<f64>>,
    /// Bricks per method and force (default: 20). Any number is accepted: memory does not grow
    /// with it (except with `--plot`, which keeps a summary per press), and `--max-seconds` or
    /// Ctrl-C end the campaign with the statistics so far.
    #[arg(long)]
    pub runs: Option<usize>,
    /// Write the per-press table as Parquet, one typed row per press (columns in README.md):
    /// FILE.parquet is one file, complete when the campaign ends; DIR/ (a trailing slash or a
    /// directory) is a dataset of part files closed every 1024 presses or 2 s, so a killed run
    /// keeps every finished press (`pyarrow.dataset.dataset(DIR)` reads it).
    #[arg(long = "out")]
    pub out_table: Option<std::path::PathBuf>,
    /// Stop after this many seconds with the statistics of the bricks done, marked partial.
    #[arg(long = "max-seconds")]
    pub max_seconds: Option<f64>,
    /// Also measure each brick's reach by pressing its true mortar on an ideal sensor, an
    /// oracle no work cell has (`oracle_unreach`, `oracle_reach_*`, and the bound: each cell as if
    /// every brick landed at its nearest reachable force): a diagnostic that filters nothing and
    /// costs two presses per brick and closed-loop method.
    #[arg(long = "oracle-reach")]
    pub oracle_reach: bool,
    /// Worker threads, 1 or more (default: all cores); results do not depend on it.
    #[arg(long, value_parser = threads)]
    pub threads: Option<usize>,
}

#[derive(Args)]
pub struct SweepArgs {
    /// Which family: thickness (Fig. 9 a), force (Fig. 9 b), mismatch (campaigns over the
    /// mortar mismatch, 0-30 %) or envelope (campaigns over a grid of keys, `--grid`).
    pub kind: SweepKind,
    /// Methods (default: feedback for thickness and force; all four for mismatch; feedback and
    /// adaptive for envelope).
    #[arg(long, value_delimiter = ',')]
    pub methods: Option<Vec<Method>>,
    /// Desired peak force of the mismatch sweep, N (default 8).
    #[arg(long)]
    pub force_n: Option<f64>,
    /// Desired peak forces of the envelope, N (default 6,7,8,9).
    #[arg(long, value_delimiter = ',')]
    pub forces_n: Option<Vec<f64>>,
    /// An axis of the envelope: a scenario key and its values, `--grid mortar.mismatch=0,0.15,0.3`
    /// (scalar values as `--set` writes them; the commas separate them). Repeat for more axes;
    /// the grid is their product.
    #[arg(long = "grid", value_name = "KEY=V1,V2,...")]
    pub grid: Vec<String>,
    /// Bricks per method and mismatch level or grid point (default 20).
    #[arg(long)]
    pub runs: Option<usize>,
    /// Envelope only: also measure each brick's reach on its true mortar, an oracle no work cell
    /// has, and print each cell's bound beside it (its statistics had every brick landed at the
    /// force nearest F_d in its reach); a diagnostic, two more presses per brick and closed-loop
    /// method.
    #[arg(long = "oracle-reach")]
    pub oracle_reach: bool,
    #[command(flatten)]
    pub common: Common,
    #[command(flatten)]
    pub out: Outputs,
}

#[derive(Args)]
pub struct WallArgs {
    #[command(flatten)]
    pub common: Common,
    #[command(flatten)]
    pub out: Outputs,
    /// `corner` (the paper's corner wall, layouts/corner.toml) or a layout TOML file.
    #[arg(long, default_value = "corner")]
    pub layout: String,
    /// Methods to build with, one wall each (default: all four, constant,feedforward,feedback,adaptive).
    #[arg(long, value_delimiter = ',')]
    pub method: Option<Vec<Method>>,
    /// Desired peak force, N (the paper builds at 9 N).
    #[arg(long, default_value_t = 9.0)]
    pub force_n: f64,
}

/// The scenario: `--config` (or the paper's settings) with the flags on top.
pub fn scenario(c: &Common) -> Result<Scenario, SimError> {
    scenario_or(c, None)
}

/// The scenario: `--config`, else the shipped `default_name` (or the paper's settings), with
/// the flags on top.
pub fn scenario_or(c: &Common, default_name: Option<&str>) -> Result<Scenario, SimError> {
    let mut s = match (&c.config, default_name) {
        (Some(p), _) => {
            let (s, flat) = Scenario::load_noting(p)?;
            if let Some(note) = trowel_sim::scenario::deprecation_note(p, &flat) {
                eprintln!("{note}");
            }
            s
        }
        (None, Some(name)) => Scenario::named(name)?,
        (None, None) => Scenario::default(),
    };
    // Every override, `--set` and the named flags alike, goes through the one path Python's
    // keywords take, so each is checked as a scenario file's key is.
    let mut overrides = serde_json::Map::new();
    // Keys by where they live (`sensor.rate_hz`), so a flag overrides a `--set` of the same
    // key however either was spelt.
    let canonical = |key: &str| {
        trowel_sim::scenario::keys::locate(key)
            .map_or_else(|| key.to_string(), |(section, k)| format!("{section}.{k}"))
    };
    for kv in &c.set {
        let (key, value) = set_pair(kv)?;
        overrides.insert(canonical(&key), value);
    }
    let values: [Option<serde_json::Value>; 10] = [
        c.thickness_mm.map(Into::into),
        c.gap_mm.map(Into::into),
        c.v0_mm_s.map(Into::into),
        c.vmin_mm_s.map(Into::into),
        c.vmax_mm_s.map(Into::into),
        c.accel_mm_s2.map(Into::into),
        c.mortar_a_n_s_per_mm2.map(Into::into),
        c.mortar_b_n_per_mm.map(Into::into),
        c.plant.map(|p| p.name().into()),
        c.seed.map(Into::into),
    ];
    for (key, value) in NAMED_FLAGS.into_iter().zip(values) {
        if let Some(v) = value {
            overrides.insert(canonical(key), v);
        }
    }
    if overrides.is_empty() {
        return Ok(s);
    }
    s = s.with_overrides(&overrides)?;
    Ok(s)
}

/// `--threads N`: a count of 1 or more, so 0 is refused rather than read as one thread or all.
fn threads(s: &str) -> Result<usize, String> {
    match s.parse::<usize>() {
        Ok(n) if n >= 1 => Ok(n),
        _ => Err(format!(
            "`{s}` is not a thread count: give 1 or more, or leave --threads out for all cores"
        )),
    }
}

/// `KEY=V1,V2,...` of `--grid` as an envelope axis, each value read as `--set` reads one.
pub fn grid_axis(kv: &str) -> Result<trowel_sim::envelope::EnvelopeAxis, SimError> {
    let (key, values) = kv.split_once('=').ok_or_else(|| SimError::Parse {
        path: format!("--grid {kv}"),
        reason: "write it as KEY=V1,V2,..., e.g. --grid mortar.mismatch=0,0.15,0.3".into(),
    })?;
    let values = values
        .split(',')
        .map(|v| set_pair(&format!("{key}={v}")).map(|(_, v)| v))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(trowel_sim::envelope::EnvelopeAxis {
        key: key.trim().to_string(),
        values,
    })
}

/// `KEY=VALUE` of `--set` as a scenario key and its value: TOML (`100`, `true`, `"arm"`,
/// `[{ kind = "spike", at_s = 0.5, magnitude_n = 5.0 }]`), or else the text as a string.
fn set_pair(kv: &str) -> Result<(String, serde_json::Value), SimError> {
    let bad = |why: &str| SimError::Parse {
        path: format!("--set {kv}"),
        reason: why.to_string(),
    };
    let (key, value) = kv
        .split_once('=')
        .ok_or_else(|| bad("write it as KEY=VALUE, e.g. --set sensor_rate_hz=100"))?;
    let key = key.trim();
    if key.is_empty()
        || !key
            .chars()
            .all(|ch| ch.is_ascii_alphanumeric() || ch == '_' || ch == '.')
    {
        return Err(bad(
            "KEY is a scenario key such as sensor.rate_hz or sensor_rate_hz (scenarios/README.md)",
        ));
    }
    let value = value.trim();
    let parsed = toml::from_str::<toml::Table>(&format!("v = {value}"))
        .ok()
        .and_then(|mut t| t.remove("v"));
    let json = match parsed {
        Some(v) => serde_json::to_value(v).map_err(|e| bad(&e.to_string()))?,
        None => serde_json::Value::String(value.to_string()),
    };
    Ok((key.to_string(), json))
}

/// The name a report gives the scenario it ran on.
pub fn scenario_name(c: &Common, default_name: &str) -> String {
    c.config.clone().unwrap_or_else(|| default_name.to_string())
}

/// The flat scenario keys [`Common`]'s flags set, in the order `scenario_or` reads them; each
/// flag is its key with dashes (`accel_mm_s2` is `--accel-mm-s2`).
const NAMED_FLAGS: [&str; 10] = [
    "thickness_mm",
    "gap_mm",
    "v0_mm_s",
    "vmin_mm_s",
    "vmax_mm_s",
    "accel_mm_s2",
    "mortar_a_n_s_per_mm2",
    "mortar_b_n_per_mm",
    "plant",
    "seed",
];

/// A number ≥ 0, for clap.
fn non_negative(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(v),
        _ => Err(format!("`{s}` is not a number ≥ 0")),
    }
}

/// `e` as the user reads it: a scenario key that has a flag is named with its flag too
/// (`thickness.nominal_mm (--thickness-mm) = -1 is outside ...`).
pub fn in_flag_terms(e: &SimError) -> String {
    let text = e.to_string();
    let field = match e {
        SimError::Scenario { field, .. } | SimError::Implausible { field, .. } => *field,
        _ => return text,
    };
    // `press --brick-thickness-mm` sets its key too (PressArgs).
    match trowel_sim::scenario::keys::flat_name(field) {
        Some(flat) if NAMED_FLAGS.contains(&flat) || flat == "brick_thickness_mm" => {
            let flag = format!("--{}", flat.replace('_', "-"));
            text.replacen(field, &format!("{field} ({flag})"), 1)
        }
        _ => text,
    }
}
