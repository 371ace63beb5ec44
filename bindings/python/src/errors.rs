//! The one place Rust errors become Python exceptions. Bad input raises `trowel.TrowelError`
//! (a `ValueError`); a routine that found no answer raises `trowel.ConvergenceError` (a
//! `RuntimeError`); a file that cannot be read raises the `OSError` subclass of its
//! `std::io::ErrorKind` (`FileNotFoundError`, `PermissionError`, …) with its errno and file
//! name; a run stopped by Ctrl-C re-raises `KeyboardInterrupt`.

use pyo3::create_exception;
use pyo3::exceptions::{
    PyFileNotFoundError, PyIsADirectoryError, PyNotADirectoryError, PyOSError, PyPermissionError,
    PyRuntimeError, PyValueError,
};
use pyo3::PyErr;
use std::io::ErrorKind;
use trowel_robot::{IoError, RobotError};
use trowel_sim::SimError;

create_exception!(
    _trowel,
    TrowelError,
    PyValueError,
    "Invalid input to trowel; the message says what to change."
);

create_exception!(
    _trowel,
    ConvergenceError,
    PyRuntimeError,
    "A routine stopped without an answer (IK, planning, a solver); the message says which."
);

/// The `OSError` subclass Python itself raises for `source`'s kind, as `(errno, strerror,
/// filename)` so `e.errno` and `e.filename` are set.
fn os_error(path: &std::path::Path, source: &IoError, message: String) -> PyErr {
    let args = (
        source.raw_os_error().unwrap_or(0),
        message,
        path.display().to_string(),
    );
    match source.kind() {
        ErrorKind::NotFound => PyFileNotFoundError::new_err(args),
        ErrorKind::PermissionDenied => PyPermissionError::new_err(args),
        ErrorKind::IsADirectory => PyIsADirectoryError::new_err(args),
        ErrorKind::NotADirectory => PyNotADirectoryError::new_err(args),
        _ => PyOSError::new_err(args),
    }
}

/// A robot-crate error as its Python exception.
pub fn robot(e: RobotError) -> PyErr {
    match &e {
        RobotError::Io { path, source } => os_error(path, source, e.to_string()),
        // How to get the feature is a fact about the wheel, not the crate.
        RobotError::MissingFeature { feature, .. } => TrowelError::new_err(format!(
            "{e}: reinstall the wheel with MATURIN_PEP517_ARGS=\"--features {feature}\" pip install ./bindings/python (the sdp feature links the system OpenBLAS: libopenblas-dev)"
        )),
        _ if e.is_convergence_failure() => ConvergenceError::new_err(e.to_string()),
        _ => TrowelError::new_err(e.to_string()),
    }
}

/// A simulator error as its Python exception.
pub fn sim(e: SimError) -> PyErr {
    match e {
        SimError::Io {
            ref path,
            ref source,
        } => os_error(path, source, e.to_string()),
        SimError::Robot(r) => robot(r),
        SimError::Output { .. } => PyOSError::new_err(e.to_string()),
        SimError::Cancelled => pyo3::exceptions::PyKeyboardInterrupt::new_err(e.to_string()),
        other if other.is_bad_input() => TrowelError::new_err(in_keyword_terms(&other)),
        other => PyRuntimeError::new_err(other.to_string()),
    }
}

/// Any other error of the core crates (always bad input there) as a `TrowelError`.
pub fn input<E: std::fmt::Display>(e: E) -> PyErr {
    TrowelError::new_err(e.to_string())
}

/// A `TrowelError` for an argument that failed a check in the conversion itself.
pub fn bad(msg: impl Into<String>) -> PyErr {
    TrowelError::new_err(msg.into())
}

/// `e` as a Python caller reads it: a scenario key is named with the keyword that sets it
/// (`thickness.nominal_mm (keyword thickness_mm) = -1 is outside ...`).
fn in_keyword_terms(e: &SimError) -> String {
    let text = e.to_string();
    let field = match e {
        SimError::Scenario { field, .. } | SimError::Implausible { field, .. } => *field,
        _ => return text,
    };
    match trowel_sim::scenario::keys::flat_name(field) {
        Some(flat) if flat != field => {
            text.replacen(field, &format!("{field} (keyword {flat})"), 1)
        }
        _ => text,
    }
}
