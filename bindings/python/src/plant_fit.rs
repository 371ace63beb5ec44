//! Fitting a plant to measured presses (`trowel.calibrate`) and the bond-strength model
//! (`trowel.bond_strength`): conversions around `trowel_sim::plant_fit` and `trowel_sim::bond`.

use crate::convert::{self, to_py};
use crate::errors::sim;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use trowel_sim::bond::BondModel;
use trowel_sim::plant_fit::{
    evaluate, fit as run_fit, fit_with, fitted_toml, save_fitted, FitSettings, Prediction,
    TargetCell, Targets,
};
use trowel_sim::SimError;

/// Fits the scenario keys `fit` so the simulated presses match `targets`: a targets TOML path, or a
/// list of cells (method, f_d_n, mean_n, std_n, n). The GIL is released while it runs. Returns
/// the fit report with the fitted scenario as TOML (`scenario_toml`); `out` also writes it.
/// `evaluate_batch(cells, points)`, when given, evaluates each step's candidate points (a
/// list of `calibrate_point` results, in order) instead of this process's threads.
#[pyfunction]
#[pyo3(signature = (targets, fit, config=None, runs=40, max_iterations=20, out=None, evaluate_batch=None, **scenario))]
#[allow(clippy::too_many_arguments)]
pub fn calibrate<'py>(
    py: Python<'py>,
    targets: &Bound<'py, PyAny>,
    fit: Vec<String>,
    config: Option<&str>,
    runs: usize,
    max_iterations: usize,
    out: Option<std::path::PathBuf>,
    evaluate_batch: Option<Py<PyAny>>,
    scenario: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyAny>> {
    let base = convert::scenario(config, scenario)?;
    let (targets, source) = match targets.extract::<std::path::PathBuf>() {
        Ok(path) => (
            Targets::load(&path).map_err(sim)?,
            path.display().to_string(),
        ),
        Err(_) => {
            let cells: Vec<TargetCell> = pythonize::depythonize(targets).map_err(|e| {
                crate::errors::bad(format!(
                    "targets: {e} (a TOML path, or a list of dicts with method, f_d_n, mean_n, std_n, n)"
                ))
            })?;
            (
                Targets::new(cells).map_err(sim)?,
                "cells given in Python".into(),
            )
        }
    };
    let settings = FitSettings {
        runs,
        max_iterations,
        seed: base.run.seed,
        ..FitSettings::new(fit)
    };
    let report = match evaluate_batch {
        None => py
            .detach(|| run_fit(&base, &targets, &settings, &mut |_| {}))
            .map_err(sim)?,
        Some(batch) => {
            let cells = to_py(py, &targets.cells)?.unbind();
            // A Python failure ends the fit; it is raised as itself, not as a fit error.
            let mut failure: Option<PyErr> = None;
            let fitted = py.detach(|| {
                fit_with(&base, &targets, &settings, &mut |_| {}, &mut |points| {
                    Python::attach(|py| {
                        batch
                            .bind(py)
                            .call1((cells.bind(py), points.to_vec()))?
                            .extract::<Vec<Option<Prediction>>>()
                    })
                    .map_err(|e| {
                        failure = Some(e);
                        SimError::Scenario {
                            field: "evaluate_batch",
                            value: points.len() as f64,
                            why: "the batch evaluator raised",
                        }
                    })
                })
            });
            if let Some(e) = failure {
                return Err(e);
            }
            fitted.map_err(sim)?
        }
    };
    let command = "trowel.calibrate (Python)";
    let toml = match &out {
        Some(path) => save_fitted(&report, &source, command, path),
        None => fitted_toml(&report, &source, command),
    }
    .map_err(sim)?;
    let d = to_py(py, &report)?;
    d.set_item("scenario_toml", toml)?;
    Ok(d)
}

/// The prediction, (mean, std) N per target cell, at one candidate point of a fit: the values
/// `point` of the keys `fit` on the scenario, with its seed; None where the scenario refuses
/// them. What `calibrate` evaluates at each point, for a Dask worker to run. GIL released.
#[pyfunction]
#[pyo3(signature = (cells, fit, point, runs=40, config=None, **scenario))]
pub fn calibrate_point<'py>(
    py: Python<'py>,
    cells: &Bound<'py, PyAny>,
    fit: Vec<String>,
    point: Vec<f64>,
    runs: usize,
    config: Option<&str>,
    scenario: Option<&Bound<'py, PyDict>>,
) -> PyResult<Option<Prediction>> {
    let base = convert::scenario(config, scenario)?;
    let cells: Vec<TargetCell> = pythonize::depythonize(cells).map_err(|e| {
        crate::errors::bad(format!(
            "cells: {e} (a list of dicts with method, f_d_n, mean_n, std_n, n)"
        ))
    })?;
    if point.len() != fit.len() {
        return Err(crate::errors::bad(format!(
            "point has {} values for {} keys ({}): give one value per key",
            point.len(),
            fit.len(),
            fit.join(", ")
        )));
    }
    let settings = FitSettings {
        runs,
        seed: base.run.seed,
        ..FitSettings::new(fit)
    };
    py.detach(|| evaluate(&base, &cells, &settings, &point))
        .map_err(sim)
}

/// The shear bond strength predicted for presses of peak-force mean and spread (N), from the
/// model fitted to Sec. 3.5 and Tables 3-4 at `n` presses per figure; with the model.
#[pyfunction]
#[pyo3(signature = (f_max_mean_n, f_max_std_n, n=10))]
pub fn bond_strength<'py>(
    py: Python<'py>,
    f_max_mean_n: f64,
    f_max_std_n: f64,
    n: usize,
) -> PyResult<Bound<'py, PyAny>> {
    let model = BondModel::paper(n).map_err(sim)?;
    let d = to_py(py, &model.predict(f_max_mean_n, f_max_std_n))?;
    d.set_item("model", to_py(py, &model)?)?;
    Ok(d)
}
