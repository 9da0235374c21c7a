//! The crate's error type: a bad sweep spec names its field (and file, line, column when the
//! JSON itself is malformed); errors of the analyses keep their crate's message.

use thiserror::Error;

/// Everything that can go wrong in a scenario or a sweep.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum ScenarioError {
    /// A field of a sweep spec (or of a request) is wrong; `field` is its path.
    #[error("{origin}: {field}: {message}")]
    Spec {
        /// The file (or "spec").
        origin: String,
        /// Path of the field, e.g. `parameters[1].levels`.
        field: String,
        /// What is wrong and what would be right.
        message: String,
    },
    /// A setting (flag) of a request is invalid; the message names it.
    #[error("{0}")]
    Invalid(String),
    /// The robot description of a variant is invalid.
    #[error(transparent)]
    Model(#[from] biped_model::ModelError),
    /// Kinematics failed.
    #[error(transparent)]
    Kin(#[from] biped_kin::KinError),
    /// Gait data could not be analysed.
    #[error(transparent)]
    Gait(#[from] biped_gait::GaitError),
    /// Sizing failed.
    #[error(transparent)]
    Sizing(#[from] biped_sizing::SizingError),
    /// The walking simulation failed to set up.
    #[error(transparent)]
    Sim(#[from] biped_sim::SimError),
    /// A results file is malformed or does not belong to this sweep.
    #[error("{path}: {message}")]
    Results {
        /// The file.
        path: String,
        /// What is wrong.
        message: String,
    },
}

impl ScenarioError {
    /// A spec error at `field` of `origin`.
    pub fn spec(origin: &str, field: impl Into<String>, message: impl Into<String>) -> Self {
        ScenarioError::Spec {
            origin: origin.to_string(),
            field: field.into(),
            message: message.into(),
        }
    }

    /// The same error with its field under `prefix` (`stages[0]` + `seed` → `stages[0].seed`);
    /// other errors unchanged.
    pub fn under(self, prefix: &str) -> Self {
        match self {
            ScenarioError::Spec {
                origin,
                field,
                message,
            } => ScenarioError::Spec {
                origin,
                field: format!("{prefix}.{field}"),
                message,
            },
            other => other,
        }
    }
}
