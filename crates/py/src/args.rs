//! Argument checks shared by every binding, so that bad input raises the same exception with
//! a message naming the argument everywhere:
//! - integers ([`uint`], and the per-argument extractors [`seed`], [`samples`], … used as
//!   `#[pyo3(from_py_with = crate::args::seed)]`): any Python integer (int, numpy integer,
//!   anything with `__index__`) is accepted and its range checked here, so a negative or too
//!   large value is `ValueError("seed=-1: must be a non-negative integer")` instead of
//!   pyo3's `OverflowError` naming no argument; a float or a string is `TypeError`;
//! - floats ([`finite`]): NaN and infinities are `ValueError` naming the argument;
//! - files ([`readable_file`], [`io_error`]): a path that does not exist is
//!   `FileNotFoundError("params: cannot read /x/set.json: No such file or directory (os
//!   error 2)")`, a directory `IsADirectoryError`, no permission `PermissionError`, each
//!   naming the argument and the path; checked before the library reads the file, so the
//!   exception does not depend on how a library crate words or wraps its I/O error.

use std::path::Path;

use pyo3::exceptions::{
    PyFileNotFoundError, PyIsADirectoryError, PyNotADirectoryError, PyOSError, PyPermissionError,
    PyTypeError,
};
use pyo3::prelude::*;
use pyo3::types::PyBool;

use crate::value_error;

/// The name of `obj`'s type, for messages.
pub fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "?".into())
}

/// `obj` as a non-negative integer of at most `u64::MAX`: a Python int, a numpy integer or
/// anything with `__index__` (not a bool, a float or a string: `TypeError`); out of range is
/// `ValueError` naming `name`.
pub fn uint(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<u64> {
    let not_int = || {
        PyTypeError::new_err(format!(
            "{name}: expected an integer, got {}",
            type_name(obj)
        ))
    };
    if obj.is_instance_of::<PyBool>() {
        return Err(not_int());
    }
    let index = obj
        .py()
        .import("operator")?
        .getattr("index")?
        .call1((obj,))
        .map_err(|_| not_int())?;
    if index.lt(0)? {
        return Err(value_error(format!(
            "{name}={index}: must be a non-negative integer"
        )));
    }
    index.extract::<u64>().map_err(|_| {
        value_error(format!(
            "{name}={index}: must be a non-negative integer of at most {}",
            u64::MAX
        ))
    })
}

/// [`uint`] with an upper bound `max` (memory or time a larger value would take); `why`
/// says what the bound protects, for the message.
pub fn uint_max(obj: &Bound<'_, PyAny>, name: &str, max: u64, why: &str) -> PyResult<u64> {
    let v = uint(obj, name)?;
    if v > max {
        return Err(value_error(format!(
            "{name}={v}: must be at most {max} ({why})"
        )));
    }
    Ok(v)
}

/// `u64` → `usize` (lossless on the 64-bit targets the wheel is built for).
fn to_usize(v: u64, name: &str) -> PyResult<usize> {
    usize::try_from(v).map_err(|_| {
        value_error(format!(
            "{name}={v}: must be at most {} on this platform",
            usize::MAX
        ))
    })
}

/// Defines `pub fn NAME(obj) -> PyResult<T>`: [`uint`] named after the argument, for
/// `#[pyo3(from_py_with = crate::args::NAME)]` (a default in `signature` still applies).
macro_rules! uint_args {
    ($($(#[$doc:meta])* $name:ident: $t:ty),* $(,)?) => {$(
        $(#[$doc])*
        pub fn $name(obj: &Bound<'_, PyAny>) -> PyResult<$t> {
            let v = uint(obj, stringify!($name))?;
            <$t>::try_from(v).map_err(|_| {
                value_error(format!(concat!(stringify!($name), "={}: too large"), v))
            })
        }
    )*};
}

/// As [`uint_args`] for an optional argument (`None` passes through as `None`).
macro_rules! opt_uint_args {
    ($($(#[$doc:meta])* $name:ident),* $(,)?) => {$(
        $(#[$doc])*
        pub fn $name(obj: &Bound<'_, PyAny>) -> PyResult<Option<usize>> {
            if obj.is_none() {
                return Ok(None);
            }
            let v = uint(obj, stringify!($name))?;
            to_usize(v, stringify!($name)).map(Some)
        }
    )*};
}

uint_args! {
    /// `seed` (any non-negative integer below 2⁶⁴).
    seed: u64,
    /// `samples` (workspace).
    samples: usize,
    /// `record_every` (walk; `0` is refused by the walk's own check).
    record_every: u64,
}

opt_uint_args! {
    /// `particles` (minimize).
    particles,
    /// `iters` (minimize).
    iters,
    /// `dim` (minimize).
    dim,
}

/// `v` when it is finite, else `ValueError("{name}={v}: must be a finite number")`.
pub fn finite(name: &str, v: f64) -> PyResult<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(value_error(format!("{name}={v}: must be a finite number")))
    }
}

/// The `OSError` subclass Python itself raises for an I/O error of `kind`, with `msg`
/// (also used by [`crate::to_py_err`] for an I/O error in a library error's source chain).
pub(crate) fn os_error(kind: std::io::ErrorKind, msg: String) -> PyErr {
    use std::io::ErrorKind as K;
    match kind {
        K::NotFound => PyFileNotFoundError::new_err(msg),
        K::PermissionDenied => PyPermissionError::new_err(msg),
        K::IsADirectory => PyIsADirectoryError::new_err(msg),
        K::NotADirectory => PyNotADirectoryError::new_err(msg),
        _ => PyOSError::new_err(msg),
    }
}

/// The Python exception for I/O error `e` on the file `path` given as argument `name`:
/// `FileNotFoundError` (missing), `PermissionError`, `IsADirectoryError`,
/// `NotADirectoryError` or `OSError`, with the message
/// `"{name}: cannot read {path}: {e}"`.
pub fn io_error(name: &str, path: &Path, e: &std::io::Error) -> PyErr {
    os_error(
        e.kind(),
        format!("{name}: cannot read {}: {e}", path.display()),
    )
}

/// Checks, before a library function reads it, that the file at `path` (argument `name`)
/// exists and is a file: otherwise the [`io_error`] naming the argument and the path
/// (`FileNotFoundError` for a missing file, `IsADirectoryError` for a directory).
pub fn readable_file(path: &Path, name: &str) -> PyResult<()> {
    match std::fs::metadata(path) {
        Ok(m) if m.is_dir() => Err(PyIsADirectoryError::new_err(format!(
            "{name}: cannot read {}: is a directory, not a file",
            path.display()
        ))),
        Ok(_) => Ok(()),
        Err(e) => Err(io_error(name, path, &e)),
    }
}
