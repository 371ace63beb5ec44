//! Campaigns: many bricks, several methods and forces, in parallel with rayon, reduced in a fixed
//! order so a given seed gives bit-identical results whatever the thread count (Table 3, Fig. 13).

use crate::config::SimConfig;
use crate::press::{run_press, PressSummary, TraceRow};
use crate::reach::{brick_reach, BrickReach};
use crate::scenario::Scenario;
use crate::strategy::Method;
use crate::SimError;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::ops::ControlFlow;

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
    /// The main job: every method at the forces of Table 3, 6-9 N, on 20 bricks (run on the
    /// realistic scenario, `scenarios/realistic.toml`).
    pub fn paper() -> Self {
        Self {
            methods: Method::ALL.to_vec(),
            forces_n: vec![6.0, 7.0, 8.0, 9.0],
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
    /// Bricks whose F_d lies outside what the method can reach on them (excluded from the
    /// statistics; always 0 for methods that do not aim per brick).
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
    /// Whether F_d was within the method's reach on this brick.
    pub reachable: bool,
    /// The method's reach on this brick, N (none for open-loop methods).
    pub reach: Option<BrickReach>,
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
    // One job per (method, brick): its reach is measured once, then every force is pressed, so
    // cancellation is checked between presses and never waits for a probe phase.
    let jobs: Vec<(Method, usize)> = spec
        .methods
        .iter()
        .flat_map(|&m| (0..bricks.len()).map(move |i| (m, i)))
        .collect();
    let total = spec.presses();
    let done = std::sync::atomic::AtomicUsize::new(0);
    let stop = std::sync::atomic::AtomicBool::new(false);
    let cancelled = || stop.load(std::sync::atomic::Ordering::Relaxed);
    let results: Vec<Result<Vec<CampaignPress>, SimError>> = jobs
        .par_iter()
        .map(|&(method, i)| {
            if cancelled() {
                return Err(SimError::Cancelled);
            }
            let brick = &bricks[i];
            let reach = brick_reach(cfg, method, brick)?;
            let mut out = Vec::with_capacity(spec.forces_n.len());
            for &f_d in &spec.forces_n {
                if cancelled() {
                    return Err(SimError::Cancelled);
                }
                let run = run_press(cfg, method, f_d, brick, keep_traces)?;
                let n = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                if progress(n, total).is_break() {
                    stop.store(true, std::sync::atomic::Ordering::Relaxed);
                }
                out.push(CampaignPress {
                    brick: brick.index,
                    reachable: reach.is_none_or(|r| r.contains(f_d)),
                    reach,
                    summary: run.summary,
                    trace: run.trace,
                });
            }
            Ok(out)
        })
        .collect();
    if cancelled() {
        return Err(SimError::Cancelled);
    }
    let by_brick: Vec<Vec<CampaignPress>> = results.into_iter().collect::<Result<_, _>>()?;
    // Reported in (method, force, brick) order, as the table reads.
    let n_bricks = bricks.len();
    let mut slots: Vec<Option<CampaignPress>> = (0..total).map(|_| None).collect();
    for (job, presses) in by_brick.into_iter().enumerate() {
        let (k, i) = (job / n_bricks, job % n_bricks);
        for (j, press) in presses.into_iter().enumerate() {
            slots[(k * spec.forces_n.len() + j) * n_bricks + i] = Some(press);
        }
    }
    let presses: Vec<CampaignPress> = slots.into_iter().flatten().collect();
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
