//! Conversions between Python values and the Rust API's: numpy arrays (any array-like, any
//! float dtype) to checked slices, scenario keywords to a validated scenario, serde results to
//! Python dicts. Nothing here decides anything about bricklaying.

use crate::errors::{bad, sim};
use numpy::ndarray::{Array2, ArrayView1};
use numpy::{AllowTypeChange, PyArrayLike1, PyArrayLike2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use trowel_sim::{Scenario, SimConfig};

/// A 1-D float array-like.
pub type Vector<'py> = PyArrayLike1<'py, f64, AllowTypeChange>;
/// A 2-D float array-like.
pub type Matrix<'py> = PyArrayLike2<'py, f64, AllowTypeChange>;

/// `x` as a vector of length `n` with finite entries.
pub fn vector(x: &Vector<'_>, n: usize, what: &str) -> PyResult<Vec<f64>> {
    finite(x.as_array(), what, Some(n))
}

fn finite(a: ArrayView1<'_, f64>, what: &str, n: Option<usize>) -> PyResult<Vec<f64>> {
    if let Some(n) = n {
        if a.len() != n {
            return Err(bad(format!(
                "`{what}` has length {}, expected {n}",
                a.len()
            )));
        }
    }
    if a.iter().any(|v| !v.is_finite()) {
        return Err(bad(format!("`{what}` contains NaN or infinity")));
    }
    Ok(a.iter().copied().collect())
}

/// `x` as a finite matrix with `cols` columns.
pub fn matrix(x: &Matrix<'_>, cols: usize, what: &str) -> PyResult<Array2<f64>> {
    let a = x.as_array();
    if a.ncols() != cols {
        return Err(bad(format!(
            "`{what}` must have {cols} columns (one per joint), got shape {:?}",
            a.shape()
        )));
    }
    if a.iter().any(|v| !v.is_finite()) {
        return Err(bad(format!("`{what}` contains NaN or infinity")));
    }
    Ok(a.to_owned())
}

/// The scenario: the paper's, or `config` (a shipped scenario's name or a TOML file), with the
/// keyword overrides on top.
pub fn scenario(config: Option<&str>, overrides: Option<&Bound<'_, PyDict>>) -> PyResult<Scenario> {
    let base = match config {
        Some(name_or_path) => {
            let (s, flat) = Scenario::load_noting(name_or_path).map_err(sim)?;
            if let Some(note) = trowel_sim::scenario::deprecation_note(name_or_path, &flat) {
                // A file of flat keys still reads; Python says so the way it says it of its own.
                Python::attach(|py| {
                    let note = std::ffi::CString::new(note).unwrap_or_default();
                    let kind = py.get_type::<pyo3::exceptions::PyDeprecationWarning>();
                    PyErr::warn(py, &kind, &note, 1)
                })?;
            }
            s
        }
        None => Scenario::default(),
    };
    let mut map = serde_json::Map::new();
    if let Some(d) = overrides {
        for (k, v) in d.iter() {
            let key: String = k.extract()?;
            let value: serde_json::Value = pythonize::depythonize(&v)
                .map_err(|e| bad(format!("scenario key `{key}`: {e}")))?;
            map.insert(key, value);
        }
    }
    base.with_overrides(&map).map_err(sim)
}

/// The validated SI configuration of [`scenario`].
pub fn config(config: Option<&str>, overrides: Option<&Bound<'_, PyDict>>) -> PyResult<SimConfig> {
    scenario(config, overrides)?.to_si().map_err(sim)
}

/// A serde value as a Python object (dicts, lists, floats, strings).
pub fn to_py<'py, T: serde::Serialize>(py: Python<'py>, value: &T) -> PyResult<Bound<'py, PyAny>> {
    pythonize::pythonize(py, value).map_err(|e| bad(e.to_string()))
}
