//! The one place Rust errors become Python exceptions: `trowel.TrowelError`, a `ValueError`
//! subclass, carrying the Rust error's text.

use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::PyErr;

create_exception!(
    _trowel,
    TrowelError,
    PyValueError,
    "Invalid input to trowel; the message says what to change."
);

/// Converts any trowel error into a `TrowelError` with its message.
pub fn to_py<E: std::fmt::Display>(e: E) -> PyErr {
    TrowelError::new_err(e.to_string())
}

/// A `TrowelError` for an argument that failed a check in the bindings themselves.
pub fn bad(msg: impl Into<String>) -> PyErr {
    TrowelError::new_err(msg.into())
}
