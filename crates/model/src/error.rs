//! Typed errors of the robot description: what was wrong, where (file, field) and what
//! would be right.

use std::path::PathBuf;

/// Everything that can go wrong when loading or validating a robot or chain description.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ModelError {
    /// The file could not be read.
    #[error("cannot read {path}: {source}")]
    Io {
        /// File that was asked for.
        path: PathBuf,
        /// Operating-system error.
        source: std::io::Error,
    },
    /// The JSON is malformed or does not match the schema (unknown field, wrong type, …).
    #[error("{origin}: line {line}, column {column}: {message}")]
    Json {
        /// File name, or `<string>` when parsed from memory.
        origin: String,
        /// 1-based line of the error.
        line: usize,
        /// 1-based column of the error.
        column: usize,
        /// serde_json's message (names the unknown or missing field).
        message: String,
    },
    /// A number is NaN or infinite.
    #[error("{field}: must be a finite number, got {value}")]
    NonFinite {
        /// Dotted path of the field, e.g. `segments.thigh.mass_kg`.
        field: String,
        /// The value found.
        value: f64,
    },
    /// A number that must be strictly positive is not.
    #[error("{field}: must be > 0, got {value}")]
    NotPositive {
        /// Dotted path of the field.
        field: String,
        /// The value found.
        value: f64,
    },
    /// A joint range whose lower limit is not below the upper one.
    #[error("{field}: joint range needs min < max, got min = {min}, max = {max}")]
    BadRange {
        /// Dotted path of the joint.
        field: String,
        /// Lower limit (rad).
        min: f64,
        /// Upper limit (rad).
        max: f64,
    },
    /// The segment masses do not add up to the stated total.
    #[error(
        "total_mass_kg: segments add up to {sum:.4} kg (trunk + 2 × (thigh + shank + foot)), \
         but total_mass_kg = {total:.4} kg; they must agree within {tol} kg"
    )]
    MassMismatch {
        /// Sum of the segment masses.
        sum: f64,
        /// Stated total.
        total: f64,
        /// Allowed difference.
        tol: f64,
    },
    /// Any other broken rule (empty chain, duplicate joint names, …).
    #[error("{field}: {message}")]
    Invalid {
        /// Dotted path of the field.
        field: String,
        /// What is wrong and what would be right.
        message: String,
    },
}

impl ModelError {
    /// Builds a [`ModelError::Json`] from a serde_json error.
    pub(crate) fn json(origin: &str, e: &serde_json::Error) -> Self {
        // serde_json appends " at line L column C" to its message; keep only the message.
        let full = e.to_string();
        let message = match full.rfind(" at line ") {
            Some(i) => full[..i].to_string(),
            None => full,
        };
        ModelError::Json {
            origin: origin.to_string(),
            line: e.line(),
            column: e.column(),
            message,
        }
    }
}

/// Checks that `value` is finite.
pub(crate) fn finite(field: impl FnOnce() -> String, value: f64) -> Result<(), ModelError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(ModelError::NonFinite {
            field: field(),
            value,
        })
    }
}

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(field: impl Fn() -> String, value: f64) -> Result<(), ModelError> {
    finite(&field, value)?;
    if value > 0.0 {
        Ok(())
    } else {
        Err(ModelError::NotPositive {
            field: field(),
            value,
        })
    }
}

/// Checks that `value` is finite, > 0 and at most `max` (a physical range: a robot of
/// 1e308 m or a gravity of 1e308 m/s² is a typo, and it would overflow the dynamics).
pub(crate) fn positive_at_most(
    field: impl Fn() -> String,
    value: f64,
    max: f64,
    unit: &str,
) -> Result<(), ModelError> {
    positive(&field, value)?;
    if value <= max {
        Ok(())
    } else {
        Err(ModelError::Invalid {
            field: field(),
            message: format!(
                "{value} is not physical for a walking robot; expected at most {max} {unit}"
            ),
        })
    }
}

/// Checks that `value` is finite with |value| ≤ `max_abs` (a physical range).
pub(crate) fn finite_within(
    field: impl Fn() -> String,
    value: f64,
    max_abs: f64,
    unit: &str,
) -> Result<(), ModelError> {
    finite(&field, value)?;
    if value.abs() <= max_abs {
        Ok(())
    } else {
        Err(ModelError::Invalid {
            field: field(),
            message: format!(
                "{value} is not physical for a walking robot; expected within ±{max_abs} {unit}"
            ),
        })
    }
}
