//! Running campaigns: [`run_campaign`] in memory, and [`stream_campaign`] in constant memory: bricks are drawn from their index and the seed a wave at a
//! time, pressed in parallel, and folded into the cells' online statistics in brick order, so
//! memory is O(cells + wave) whatever `runs` is, and a seed's result does not depend on the
//! thread count. Every press is handed to a sink in brick order as its wave completes (an MCAP
//! log, a per-press table). A time limit or a stop from `progress` ends the campaign after the
//! last brick whose presses are all done, with the statistics so far marked partial.

use crate::campaign::{CampaignPress, CampaignResult, CampaignSpec, CellStats, Cells};
use crate::config::SimConfig;
use crate::plant::target_pose;
use crate::press::{run_press, run_press_with};
use crate::setup::CampaignSetup;
use crate::strategy::{build_strategy, Strategy};
use crate::SimError;
use rayon::prelude::*;
use serde::Serialize;
use std::ops::ControlFlow;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// Bricks per wave without traces: a few thousand presses' summaries in memory at a time.
const WAVE_BRICKS: u64 = 256;
/// Bricks per wave when every press keeps its time series (a few MB per press on the arm).
const WAVE_BRICKS_TRACED: u64 = 4;

/// What one (brick, method) job gives: its presses, an error, or None when a stop cut it short.
type JobResult = Option<Result<Vec<CampaignPress>, SimError>>;

/// A campaign's `progress` that reports nothing and never stops it.
pub fn silent(_done: usize, _total: usize) -> ControlFlow<()> {
    ControlFlow::Continue(())
}

/// How a streamed campaign runs.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RunOptions {
    /// Keep every press's time series (for a log); memory then grows per press of a wave.
    pub keep_traces: bool,
    /// Wall-clock budget; the campaign ends cleanly after it with the bricks done so far.
    pub max_seconds: Option<f64>,
    /// Measure each brick's oracle reach, a diagnostic (`oracle_unreach`, `oracle_bound`): two
    /// more presses of every closed-loop (brick, method) on its true mortar, and one more hold
    /// test.
    pub oracle_reach: bool,
}

impl RunOptions {
    /// Summaries only, no time limit, no oracle: what a campaign needs for its statistics.
    pub const SUMMARIES: RunOptions = RunOptions {
        keep_traces: false,
        max_seconds: None,
        oracle_reach: false,
    };
    /// [`RunOptions::SUMMARIES`] with every press's time series kept, for a log.
    pub const TRACED: RunOptions = RunOptions {
        keep_traces: true,
        ..RunOptions::SUMMARIES
    };
    /// [`RunOptions::SUMMARIES`] with the oracle reach measured, a diagnostic.
    pub const ORACLE: RunOptions = RunOptions {
        oracle_reach: true,
        ..RunOptions::SUMMARIES
    };
}

/// What a streamed campaign produced.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CampaignOutcome {
    /// One row per (method, force), over the bricks done.
    pub cells: Vec<CellStats>,
    /// Bricks whose presses all ran: the statistics cover bricks 0..bricks.
    pub bricks: u64,
    /// Whether the campaign ended before its last brick (a time limit or a stop).
    pub partial: bool,
}

/// Runs every (brick, method, force) press in parallel and keeps every press.
/// `progress(done, total)` is called as presses finish (from worker threads) and may stop the
/// campaign with `ControlFlow::Break`, which returns [`SimError::Cancelled`]; `options` say
/// whether to keep the time series (for logging) and to measure the oracle reach (a time limit
/// in them ends the campaign as cancelled). Memory grows with the runs: for large campaigns
/// use [`crate::stream_campaign`], which this wraps.
pub fn run_campaign(
    cfg: &SimConfig,
    spec: &CampaignSpec,
    options: &RunOptions,
    progress: &(dyn Fn(usize, usize) -> ControlFlow<()> + Sync),
) -> Result<CampaignResult, SimError> {
    let mut presses = Vec::new();
    let outcome = stream_campaign(cfg, spec, options, progress, &mut |p| {
        presses.push(p);
        Ok(())
    })?;
    if outcome.partial {
        return Err(SimError::Cancelled);
    }
    // The cells were folded as the presses streamed: only their order is left to change.
    Ok(CampaignResult::of_cells(spec, outcome.cells, presses))
}

/// Runs `spec` on `cfg` in waves of bricks and hands every press to `sink` in (brick, method,
/// force) order. `progress(done, total)` is called as presses finish, from worker threads; a
/// `Break` ends the campaign as partial, as the time limit of `limits` does. An error from a
/// press or from `sink` ends it with that error.
pub fn stream_campaign(
    cfg: &SimConfig,
    spec: &CampaignSpec,
    options: &RunOptions,
    progress: &(dyn Fn(usize, usize) -> ControlFlow<()> + Sync),
    sink: &mut (dyn FnMut(CampaignPress) -> Result<(), SimError> + Send),
) -> Result<CampaignOutcome, SimError> {
    let bricks = 0..spec.runs as u64;
    stream_campaign_bricks(cfg, spec, bricks, options, progress, sink)
}

/// [`stream_campaign`] over the bricks `bricks` only (one chunk of a campaign split across
/// processes or machines; `spec.runs` is then ignored). The outcome's `bricks` counts from
/// the range's start.
pub fn stream_campaign_bricks(
    cfg: &SimConfig,
    spec: &CampaignSpec,
    bricks: std::ops::Range<u64>,
    options: &RunOptions,
    progress: &(dyn Fn(usize, usize) -> ControlFlow<()> + Sync),
    sink: &mut (dyn FnMut(CampaignPress) -> Result<(), SimError> + Send),
) -> Result<CampaignOutcome, SimError> {
    spec.validate()?;
    let setup = CampaignSetup::new(cfg, &spec.methods, options.oracle_reach)?;
    stream_campaign_bricks_with(cfg, &setup, spec, bricks, options, progress, sink)
}

/// [`stream_campaign_bricks`] with its experiments already run (`setup`, built for `cfg` and
/// `spec.methods`, for example by [`CampaignSetup::shared`]); the oracle reach is measured
/// when the setup has a probe, whatever `options.oracle_reach` says.
pub fn stream_campaign_bricks_with(
    cfg: &SimConfig,
    setup: &CampaignSetup,
    spec: &CampaignSpec,
    bricks: std::ops::Range<u64>,
    options: &RunOptions,
    progress: &(dyn Fn(usize, usize) -> ControlFlow<()> + Sync),
    sink: &mut (dyn FnMut(CampaignPress) -> Result<(), SimError> + Send),
) -> Result<CampaignOutcome, SimError> {
    spec.validate()?;
    let keep_traces = options.keep_traces;
    let deadline = match options.max_seconds {
        Some(s) if !(s > 0.0 && s.is_finite()) => {
            return Err(SimError::Scenario {
                field: "max_seconds",
                value: s,
                why: "a time limit must be a positive number of seconds",
            })
        }
        Some(s) => Some(Instant::now() + Duration::from_secs_f64(s)),
        None => None,
    };
    let (methods, forces) = (&spec.methods, &spec.forces_n);
    let mut cells = Cells::for_spec(spec);
    let in_range = bricks.end.saturating_sub(bricks.start);
    let total = (in_range as usize)
        .saturating_mul(methods.len())
        .saturating_mul(forces.len());
    let done = AtomicUsize::new(0);
    let stop = AtomicBool::new(false);
    let stopped = || stop.load(Ordering::Acquire) || deadline.is_some_and(|d| Instant::now() >= d);
    let wave = if keep_traces {
        WAVE_BRICKS_TRACED
    } else {
        WAVE_BRICKS
    };
    let (probe, calibration) = (&setup.probe, &setup.calibration);
    // One strategy (and feedforward plan) per (method, F_d), shared by every press of the cell.
    let strategies: Vec<Result<Strategy, SimError>> = methods
        .iter()
        .flat_map(|&m| {
            forces
                .iter()
                .map(move |&f_d| build_strategy(cfg, calibration, m, f_d))
        })
        .collect();
    let (first, runs) = (bricks.start, bricks.end);
    let mut next = first;
    while next < runs && !stopped() {
        let end = (next + wave).min(runs);
        let bricks = (next..end)
            .map(|i| cfg.brick(i))
            .collect::<Result<Vec<_>, _>>()?;
        let nb = bricks.len();
        // One job per (brick, method): its oracle reach (a diagnostic), when asked for, is measured once, then
        // every force is pressed. Workers take jobs in index order from a shared counter. A stop
        // cuts only the jobs past the highest one finished (`frontier`): a job below it still
        // runs, so the done bricks form a prefix, and a stop from `progress` keeps every job
        // finished before it, even behind a worker preempted on an earlier job. (Under a time
        // limit, a job cut while a later one is still running loses that one.) A cut job gives
        // None and its brick is not counted.
        let n_jobs = methods.len() * nb;
        let next_job = AtomicUsize::new(0);
        let frontier = AtomicUsize::new(0);
        let job = |j: usize| -> JobResult {
            let mi = j % methods.len();
            let (method, brick) = (methods[mi], &bricks[j / methods.len()]);
            let cut = || stopped() && j >= frontier.load(Ordering::Acquire);
            if cut() {
                return None;
            }
            let reach = match probe.as_ref().map(|p| p.reach(method, brick)) {
                Some(Ok(r)) => r,
                Some(Err(e)) => return Some(Err(e)),
                None => None,
            };
            let mut out = Vec::with_capacity(forces.len());
            for (fi, &f_d) in forces.iter().enumerate() {
                if cut() {
                    return None;
                }
                let pressed = match &strategies[mi * forces.len() + fi] {
                    Ok(strategy) => {
                        run_press_with(cfg, strategy, brick, keep_traces, target_pose())
                    }
                    // The build's own error, raised where a press built per brick raised it.
                    Err(_) => run_press(cfg, calibration, method, f_d, brick, keep_traces),
                };
                let run = match pressed {
                    Ok(r) => r,
                    Err(e) => return Some(Err(e)),
                };
                if fi + 1 == forces.len() {
                    // Before the progress call, so a stop it raises already sees this job done.
                    frontier.fetch_max(j + 1, Ordering::Release);
                }
                // AcqRel: the press that raises a stop has acquired every earlier job's frontier.
                let n = done.fetch_add(1, Ordering::AcqRel) + 1;
                if progress(n, total).is_break() {
                    stop.store(true, Ordering::Release);
                }
                out.push(CampaignPress {
                    brick: brick.index,
                    seed: brick.seed,
                    oracle_reach: reach,
                    summary: run.summary,
                    trace: run.trace,
                });
            }
            Some(Ok(out))
        };
        let mut finished: Vec<(usize, JobResult)> = (0..rayon::current_num_threads().min(n_jobs))
            .into_par_iter()
            .flat_map_iter(|_| {
                let mut mine = Vec::new();
                loop {
                    let j = next_job.fetch_add(1, Ordering::Relaxed);
                    if j >= n_jobs {
                        break mine;
                    }
                    mine.push((j, job(j)));
                }
            })
            .collect();
        finished.sort_by_key(|(j, _)| *j);
        let results: Vec<JobResult> = finished.into_iter().map(|(_, r)| r).collect();
        // The first error in job order is the campaign's; otherwise the bricks up to the first
        // one with an unfinished job are complete.
        let mut complete = nb;
        let mut by_job = Vec::with_capacity(results.len());
        for (job, r) in results.into_iter().enumerate() {
            match r {
                Some(Ok(presses)) => by_job.push(Some(presses)),
                Some(Err(e)) => return Err(e),
                None => {
                    complete = complete.min(job / methods.len());
                    by_job.push(None);
                }
            }
        }
        let mut by_job: Vec<std::vec::IntoIter<CampaignPress>> = by_job
            .into_iter()
            .map(|p| p.unwrap_or_default().into_iter())
            .collect();
        for b in 0..complete {
            for mi in 0..methods.len() {
                for (fi, press) in by_job[b * methods.len() + mi].by_ref().enumerate() {
                    cells.at(mi, fi).push(&press);
                    sink(press)?;
                }
            }
        }
        next += complete as u64;
        if complete < nb {
            break;
        }
    }
    Ok(CampaignOutcome {
        cells: cells.stats(),
        bricks: next - first,
        partial: next < runs,
    })
}
