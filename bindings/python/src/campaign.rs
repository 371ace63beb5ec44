//! Campaigns from Python: the Rust campaign runs on its own thread while this one keeps the
//! interpreter responsive, calling the progress callback and checking for Ctrl-C, so either can
//! stop it and their exception reaches the caller.

use crate::convert::{self, to_py};
use crate::errors::sim;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::ops::ControlFlow;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Duration;
use trowel_sim::{CampaignPress, CampaignSpec};

/// How often the waiting thread wakes to report progress and check signals.
const POLL: Duration = Duration::from_millis(20);

/// A campaign (Table 3): every method and force on `runs` bricks. Returns ``cells`` and
/// ``presses`` (and the ``scenario`` it ran on). `progress(done, total)` is called from the calling thread as presses finish;
/// an exception it raises, or Ctrl-C, stops the campaign and propagates. `oracle_reach` also
/// measures each brick's reach on its true mortar (a diagnostic).
#[pyfunction]
#[pyo3(signature = (methods, forces, runs, progress=None, config=None, oracle_reach=false, **scenario))]
#[allow(clippy::too_many_arguments)]
pub fn campaign<'py>(
    py: Python<'py>,
    methods: Vec<String>,
    forces: Vec<f64>,
    runs: usize,
    progress: Option<Py<PyAny>>,
    config: Option<&str>,
    oracle_reach: bool,
    scenario: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let options = trowel_sim::RunOptions {
        oracle_reach,
        ..trowel_sim::RunOptions::SUMMARIES
    };
    let cfg = convert::config(config, scenario)?;
    let spec = spec_of(&methods, forces, runs)?;
    let total = spec.presses();
    let done = AtomicUsize::new(0);
    let stop = AtomicBool::new(false);
    let on_press = |n: usize, _: usize| {
        done.fetch_max(n, Ordering::Relaxed);
        if stop.load(Ordering::Relaxed) {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    };
    let mut raised: Option<PyErr> = None;
    let result = std::thread::scope(|scope| {
        let worker = scope.spawn(|| trowel_sim::run_campaign(&cfg, &spec, &options, &on_press));
        let mut reported = 0;
        while !worker.is_finished() {
            py.detach(|| std::thread::sleep(POLL));
            if raised.is_none() {
                let n = done.load(Ordering::Relaxed);
                let outcome = py.check_signals().and_then(|_| match &progress {
                    Some(cb) if n != reported => cb.call1(py, (n, total)).map(|_| ()),
                    _ => Ok(()),
                });
                reported = n;
                if let Err(e) = outcome {
                    raised = Some(e);
                    stop.store(true, Ordering::Relaxed);
                }
            }
        }
        worker.join()
    });
    if let Some(e) = raised {
        return Err(e);
    }
    let result = result
        .map_err(|_| pyo3::exceptions::PyRuntimeError::new_err("the campaign thread panicked"))?
        .map_err(sim)?;
    if let Some(cb) = &progress {
        cb.call1(py, (total, total))?;
    }
    let d = PyDict::new(py);
    d.set_item("scenario", config.unwrap_or("default"))?;
    d.set_item("cells", to_py(py, &result.cells)?)?;
    d.set_item("presses", to_py(py, &result.presses)?)?;
    Ok(d)
}

/// A validated campaign request from Python's method names.
fn spec_of(methods: &[String], forces: Vec<f64>, runs: usize) -> PyResult<CampaignSpec> {
    let spec = CampaignSpec {
        methods: methods
            .iter()
            .map(|m| trowel_sim::strategy::method_named(m))
            .collect::<Result<_, _>>()
            .map_err(sim)?,
        forces_n: forces,
        runs,
    };
    spec.validate().map_err(sim)?;
    Ok(spec)
}

/// One chunk of a campaign: bricks `first` to `first + count − 1`, every method and force, run
/// with the GIL released; returns its presses in (brick, method, force) order, the order
/// `campaign_result` folds. `count = 0` only validates the request. For trowel.distributed.
#[pyfunction]
#[pyo3(signature = (methods, forces, first, count, config=None, oracle_reach=false, **scenario))]
#[allow(clippy::too_many_arguments)]
pub fn campaign_chunk<'py>(
    py: Python<'py>,
    methods: Vec<String>,
    forces: Vec<f64>,
    first: u64,
    count: u64,
    config: Option<&str>,
    oracle_reach: bool,
    scenario: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyAny>> {
    let options = trowel_sim::RunOptions {
        oracle_reach,
        ..trowel_sim::RunOptions::SUMMARIES
    };
    let cfg = convert::config(config, scenario)?;
    let spec = spec_of(&methods, forces, 1)?;
    let bricks = first..first.saturating_add(count);
    let presses = py
        .detach(|| {
            let mut presses: Vec<CampaignPress> = Vec::new();
            // A worker runs many chunks of one campaign: its hold test once per process.
            let setup = trowel_sim::CampaignSetup::shared(&cfg, &spec.methods, oracle_reach)?;
            trowel_sim::stream_campaign_bricks_with(
                &cfg,
                &setup,
                &spec,
                bricks,
                &options,
                &trowel_sim::silent,
                &mut |p| {
                    presses.push(p);
                    Ok(())
                },
            )
            .map(|_| presses)
        })
        .map_err(sim)?;
    to_py(py, &presses)
}

/// A campaign's result from its presses in the order a campaign streams them (chunks
/// concatenated in brick order): the cells folded bit for bit as a local campaign folds them,
/// and the presses in (method, force, brick) order. For trowel.distributed.
#[pyfunction]
pub fn campaign_result<'py>(
    py: Python<'py>,
    methods: Vec<String>,
    forces: Vec<f64>,
    presses: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let spec = spec_of(&methods, forces, 1)?;
    let presses: Vec<CampaignPress> =
        pythonize::depythonize(presses).map_err(|e| crate::errors::bad(format!("presses: {e}")))?;
    let result = trowel_sim::CampaignResult::from_streamed(&spec, presses).map_err(sim)?;
    to_py(py, &result)
}

/// The rows of the per-press table of `presses` (one dict per press, the columns of
/// `trowel_sim::row::PressRow`): what `trowel.table` builds its tables from.
#[pyfunction]
pub fn press_rows<'py>(
    py: Python<'py>,
    presses: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let presses: Vec<CampaignPress> =
        pythonize::depythonize(presses).map_err(|e| crate::errors::bad(format!("presses: {e}")))?;
    let rows: Vec<trowel_sim::row::PressRow> =
        presses.iter().map(trowel_sim::row::PressRow::of).collect();
    to_py(py, &rows)
}
