//! Fitting a plant to measured presses (`trowel.calibrate`) and the bond-strength model
//! (`trowel.bond_strength`): conversions around `trowel_sim::plant_fit` and `trowel_sim::bond`.

use crate::convert::{self, to_py};
use crate::errors::sim;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use trowel_sim::bond::BondModel;
use trowel_sim::plant_fit::{
    fit as run_fit, fitted_toml, save_fitted, FitSettings, TargetCell, Targets,
};

/// Fits the scenario keys `fit` so the simulated presses match `targets`: a targets TOML path, or a
/// list of cells (method, f_d_n, mean_n, std_n, n). The GIL is released while it runs. Returns
/// the fit report with the fitted scenario as TOML (`scenario_toml`); `out` also writes it.
#[pyfunction]
#[pyo3(signature = (targets, fit, config=None, runs=40, max_iterations=20, out=None, **scenario))]
#[allow(clippy::too_many_arguments)]
pub fn calibrate<'py>(
    py: Python<'py>,
    targets: &Bound<'py, PyAny>,
    fit: Vec<String>,
    config: Option<&str>,
    runs: usize,
    max_iterations: usize,
    out: Option<std::path::PathBuf>,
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
    let report = py
        .detach(|| run_fit(&base, &targets, &settings, &mut |_| {}))
        .map_err(sim)?;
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
