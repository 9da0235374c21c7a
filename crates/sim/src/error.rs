//! Typed errors of the walking simulation: what was wrong, where (field, time) and what would
//! be right. Numerical divergence inside a particle window is *not* an error (it is scored
//! and counted); these are the failures a caller must hear about.

use biped_dyn::DynError;

/// Everything that can go wrong in `biped-sim`.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// The dynamics refused the model or a state.
    #[error("dynamics: {0}")]
    Dyn(#[from] DynError),
    /// The robot description is invalid.
    #[error("robot description: {0}")]
    Model(#[from] biped_model::ModelError),
    /// The gait reference could not be built.
    #[error("gait reference: {0}")]
    Gait(#[from] biped_gait::GaitError),
    /// The contact model refused its parameters.
    #[error("contact model: {0}")]
    Contact(String),
    /// The particle swarm refused its settings.
    #[error("particle swarm: {0}")]
    Pso(#[from] biped_pso::PsoError),
    /// A vector had the wrong number of entries.
    #[error("{what}: expected {expected} values, got {got}")]
    WrongLength {
        /// Which vector.
        what: &'static str,
        /// Number given.
        got: usize,
        /// Number required.
        expected: usize,
    },
    /// A setting out of range.
    #[error("{field}: {message}")]
    BadSetting {
        /// The setting.
        field: String,
        /// What is wrong and what would be right.
        message: String,
    },
    /// The reference has no pelvis path, which the supported mode and the start pose need.
    #[error(
        "the gait reference has no pelvis path (pelvis_tilt, hip_tx, hip_ty columns); the \
         supported mode and the initial pose need it — regenerate fixtures/gait/mean_stride.sto \
         with `cargo xtask make-fixtures`"
    )]
    NoPelvisPath,
    /// The live simulation diverged where no fallback exists (e.g. the initial state, or
    /// the gains that were fixed after the swarm finished).
    #[error("live simulation diverged at t = {t} s and could not recover: {source}")]
    Diverged {
        /// Simulated time, s.
        t: f64,
        /// The dynamics' error.
        source: DynError,
    },
}
