//! Typed errors of the contact model: which parameter was wrong and what would be right.

/// Everything that can go wrong in `biped-contact`.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ContactError {
    /// A parameter outside its physical range.
    #[error("contact parameter {field} = {value}: {rule}")]
    BadParameter {
        /// Field name (`stiffness_n_per_m1_5`, `mu_static`, …).
        field: &'static str,
        /// The value given.
        value: f64,
        /// The rule broken and what would be right.
        rule: &'static str,
    },
}

/// Checks `value` finite and ≥ 0 (or > 0 when `strict`).
pub(crate) fn check(field: &'static str, value: f64, strict: bool) -> Result<f64, ContactError> {
    let ok = value.is_finite() && if strict { value > 0.0 } else { value >= 0.0 };
    if ok {
        Ok(value)
    } else {
        Err(ContactError::BadParameter {
            field,
            value,
            rule: if strict {
                "must be a finite number > 0"
            } else {
                "must be a finite number ≥ 0"
            },
        })
    }
}
