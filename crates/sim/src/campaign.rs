//! Campaigns: many bricks, several methods and forces, in parallel with rayon, reduced in a fixed
//! order so a given seed gives bit-identical results whatever the thread count (Table 3, Fig. 13).

use crate::config::SimConfig;
use crate::press::{run_press, PressSummary, TraceRow};
use crate::scenario::Scenario;
use crate::strategy::Method;
use crate::SimError;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::ops::ControlFlow;
use trowel_profile::{reachability, Travel};

/// What a campaign runs: every method at every desired force on the same `runs` bricks.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CampaignSpec {
    /// Strategies to compare.
    pub methods: Vec<Method>,
    /// Desired peak forces, N.
    pub forces_n: Vec<f64>,
    /// Bricks per (method, force); every method presses the same bricks.
    pub runs: usize,
}

impl CampaignSpec {
    /// The main job: the three methods of Table 3 at 7.5-9 N on 20 bricks (6 and 7 N lie below
    /// what 2.7 mm of mortar can reach at the simulation's A_m).
    pub fn paper() -> Self {
        Self {
            methods: Method::ALL.to_vec(),
            forces_n: vec![7.5, 8.0, 8.5, 9.0],
            runs: 20,
        }
    }

    /// Checks that there is something to run and that every force is plausible.
    pub fn validate(&self) -> Result<(), SimError> {
        if self.runs == 0 {
            return Err(SimError::Scenario {
                field: "runs",
                value: 0.0,
                why: "a campaign needs at least one brick",
            });
        }
        if self.methods.is_empty() || self.forces_n.is_empty() {
            return Err(SimError::Scenario {
                field: if self.methods.is_empty() {
                    "methods"
                } else {
                    "forces_n"
                },
                value: 0.0,
                why: "a campaign needs at least one method and one force",
            });
        }
        for &f in &self.forces_n {
            Scenario::check_force("forces_n", f)?;
        }
        Ok(())
    }

    /// Presses in the whole campaign.
    pub fn presses(&self) -> usize {
        self.runs * self.methods.len() * self.forces_n.len()
    }
}

/// Statistics of one (method, force) cell: a row of Table 3.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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
#[derive(Debug, Clone, PartialEq, Serialize)]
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

/// A finished campaign: the table and every press, in (method, force, brick) order.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CampaignResult {
    /// One row per (method, force).
    pub cells: Vec<CellStats>,
    /// Every press.
    pub presses: Vec<CampaignPress>,
}

/// Runs every (brick, method, force) press in parallel. `progress(done, total)` is called as
/// presses finish (from worker threads) and may stop the campaign with `ControlFlow::Break`,
/// which returns [`SimError::Cancelled`]; `keep_traces` keeps the time series for logging.
pub fn run_campaign(
    cfg: &SimConfig,
    spec: &CampaignSpec,
    keep_traces: bool,
    progress: &(dyn Fn(usize, usize) -> ControlFlow<()> + Sync),
) -> Result<CampaignResult, SimError> {
    spec.validate()?;
    let bricks = (0..spec.runs as u64)
        .map(|i| cfg.brick(i))
        .collect::<Result<Vec<_>, _>>()?;
    let mut jobs = Vec::with_capacity(spec.presses());
    for &method in &spec.methods {
        for &f_d in &spec.forces_n {
            for b in &bricks {
                jobs.push((method, f_d, *b));
            }
        }
    }
    let limits = cfg.limits();
    let total = jobs.len();
    let done = std::sync::atomic::AtomicUsize::new(0);
    let stop = std::sync::atomic::AtomicBool::new(false);
    let results: Vec<Result<CampaignPress, SimError>> = jobs
        .par_iter()
        .map(|(method, f_d, brick)| {
            if stop.load(std::sync::atomic::Ordering::Relaxed) {
                return Err(SimError::Cancelled);
            }
            let travel = Travel::from_contact(brick.thickness, cfg.mortar.gap)?;
            let reach = reachability(&cfg.mortar.model, &limits, &travel)?;
            let run = run_press(cfg, *method, *f_d, brick, keep_traces)?;
            let n = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            if progress(n, total).is_break() {
                stop.store(true, std::sync::atomic::Ordering::Relaxed);
            }
            Ok(CampaignPress {
                brick: brick.index,
                reachable: reach.contains(*f_d),
                summary: run.summary,
                trace: run.trace,
            })
        })
        .collect();
    if stop.load(std::sync::atomic::Ordering::Relaxed) {
        return Err(SimError::Cancelled);
    }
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
    Ok(CampaignResult { cells, presses })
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
