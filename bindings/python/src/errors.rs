//! The one place Rust errors become Python exceptions. Bad input raises `trowel.TrowelError`
//! (a `ValueError`); a routine that found no answer raises `trowel.ConvergenceError` (a
//! `RuntimeError`); a file that cannot be read raises `OSError` (`FileNotFoundError` when it is
//! missing); a run stopped by Ctrl-C re-raises `KeyboardInterrupt`.

use pyo3::create_exception;
use pyo3::exceptions::{PyFileNotFoundError, PyOSError, PyRuntimeError, PyValueError};
use pyo3::PyErr;
use trowel_robot::RobotError;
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

fn os_error(path: &str, reason: &str) -> PyErr {
    let msg = format!("cannot read {path}: {reason}");
    if reason.contains("No such file") || reason.contains("not found") {
        PyFileNotFoundError::new_err(msg)
    } else {
        PyOSError::new_err(msg)
    }
}

/// A robot-crate error as its Python exception.
pub fn robot(e: RobotError) -> PyErr {
    match &e {
        RobotError::Io { path, reason } => os_error(path, reason),
        _ if e.is_convergence_failure() => ConvergenceError::new_err(e.to_string()),
        _ => TrowelError::new_err(e.to_string()),
    }
}

/// A simulator error as its Python exception.
pub fn sim(e: SimError) -> PyErr {
    match e {
        SimError::Io { path, reason } => os_error(&path, &reason),
        SimError::Robot(r) => robot(r),
        SimError::Output { .. } => PyOSError::new_err(e.to_string()),
        SimError::Cancelled => pyo3::exceptions::PyKeyboardInterrupt::new_err(e.to_string()),
        other => TrowelError::new_err(other.to_string()),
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
