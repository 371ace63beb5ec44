//! Campaigns: many bricks, several methods and forces, in parallel with rayon, reduced in a fixed
//! order so a given seed gives bit-identical results whatever the thread count (Table 3, Fig. 13).

use crate::press::{run_press, BrickSpec, Method, PressSummary, TraceRow};
use crate::scenario::{brick_seed, Scenario};
use crate::SimError;
use rayon::prelude::*;
use serde::Serialize;
use trowel_profile::{reachability, Travel};
use trowel_robot::identification::SeededRng;

/// What to run.
#[derive(Debug, Clone, PartialEq)]
pub struct CampaignSpec {
    /// Strategies to compare.
    pub methods: Vec<Method>,
    /// Desired peak forces, N.
    pub forces_n: Vec<f64>,
    /// Bricks per (method, force); every method presses the same bricks.
    pub runs: usize,
}

/// Statistics of one (method, force) cell: a row of Table 3.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CellStats {
    /// Strategy.
    pub method: Method,
    /// Desired peak force, N.
    pub f_d_n: f64,
    /// Bricks pressed.
    pub runs: usize,
    /// Bricks whose F_d lies outside their own reachable range (excluded from the statistics).
    pub unreachable: usize,
    /// Presses that ended in a fault (excluded from the statistics).
    pub faults: usize,
    /// Mean peak force, N.
    pub f_max_mean_n: f64,
    /// Standard deviation of the peak force, N.
    pub f_max_std_n: f64,
    /// Mean relative error |F_max − F_d| / F_d, %.
    pub rel_error_mean_pct: f64,
    /// Mean |position error|, mm.
    pub position_error_mean_mm: f64,
    /// Largest |position error|, mm.
    pub position_error_max_mm: f64,
}

/// One press of a campaign.
#[derive(Debug, Clone, Serialize)]
pub struct CampaignPress {
    /// Brick index.
    pub brick: u64,
    /// Whether F_d was reachable for this brick's thickness.
    pub reachable: bool,
    /// The press.
    pub summary: PressSummary,
    /// Its time series (kept only when asked for).
    #[serde(skip)]
    pub trace: Vec<TraceRow>,
}

/// The bricks of a campaign: thickness and plant mortar drawn per brick from its own seed.
pub fn bricks(s: &Scenario, runs: usize) -> Result<Vec<BrickSpec>, SimError> {
    (0..runs as u64)
        .map(|i| {
            let seed = brick_seed(s.seed, i);
            let mut rng = SeededRng::new(seed);
            Ok(BrickSpec {
                index: i,
                thickness: s.draw_thickness(&mut rng),
                mortar: s.draw_plant_mortar(&mut rng)?,
                seed,
            })
        })
        .collect()
}

/// Runs every (brick, method, force) press in parallel; `on_done` is called once per press (for
/// a progress bar); `keep_traces` keeps the time series for logging.
pub fn run_campaign(
    s: &Scenario,
    spec: &CampaignSpec,
    keep_traces: bool,
    on_done: &(dyn Fn() + Sync),
) -> Result<(Vec<CellStats>, Vec<CampaignPress>), SimError> {
    s.validate()?;
    if spec.runs == 0 || spec.methods.is_empty() || spec.forces_n.is_empty() {
        return Err(SimError::Scenario {
            field: "runs",
            value: spec.runs as f64,
            why: "a campaign needs runs >= 1, a method and a force",
        });
    }
    let bricks = bricks(s, spec.runs)?;
    let mortar = s.mortar()?;
    let mut jobs = Vec::new();
    for &method in &spec.methods {
        for &f_d in &spec.forces_n {
            for b in &bricks {
                jobs.push((method, f_d, *b));
            }
        }
    }
    let limits = s.limits();
    let results: Vec<Result<CampaignPress, SimError>> = jobs
        .par_iter()
        .map(|(method, f_d, brick)| {
            let travel = Travel::from_contact(brick.thickness, s.gap_mm * 1e-3)?;
            let reach = reachability(&mortar, &limits, &travel)?;
            let (summary, trace) = run_press(s, *method, *f_d, brick, keep_traces)?;
            on_done();
            Ok(CampaignPress {
                brick: brick.index,
                reachable: reach.contains(*f_d),
                summary,
                trace,
            })
        })
        .collect();
    let presses: Vec<CampaignPress> = results.into_iter().collect::<Result<_, _>>()?;
    let mut cells = Vec::new();
    for &method in &spec.methods {
        for &f_d in &spec.forces_n {
            let cell: Vec<&CampaignPress> = presses
                .iter()
                .filter(|p| p.summary.method == method && p.summary.f_d_n == f_d)
                .collect();
            cells.push(stats(method, f_d, &cell));
        }
    }
    Ok((cells, presses))
}

fn stats(method: Method, f_d: f64, cell: &[&CampaignPress]) -> CellStats {
    let unreachable = cell.iter().filter(|p| !p.reachable).count();
    let faults = cell
        .iter()
        .filter(|p| p.reachable && !p.summary.faults.is_empty())
        .count();
    let good: Vec<&PressSummary> = cell
        .iter()
        .filter(|p| p.reachable && p.summary.faults.is_empty())
        .map(|p| &p.summary)
        .collect();
    let n = good.len() as f64;
    let mean = |f: &dyn Fn(&PressSummary) -> f64| {
        if good.is_empty() {
            f64::NAN
        } else {
            good.iter().map(|p| f(p)).sum::<f64>() / n
        }
    };
    let f_mean = mean(&|p| p.f_max_n);
    let var = if good.len() > 1 {
        good.iter()
            .map(|p| (p.f_max_n - f_mean).powi(2))
            .sum::<f64>()
            / (n - 1.0)
    } else {
        0.0
    };
    CellStats {
        method,
        f_d_n: f_d,
        runs: cell.len(),
        unreachable,
        faults,
        f_max_mean_n: f_mean,
        f_max_std_n: var.sqrt(),
        rel_error_mean_pct: mean(&|p| (p.f_max_n - f_d).abs() / f_d * 100.0),
        position_error_mean_mm: mean(&|p| p.position_error_mm.abs()),
        position_error_max_mm: good
            .iter()
            .map(|p| p.position_error_mm.abs())
            .fold(0.0, f64::max),
    }
}
