//! Typed errors of the planar dynamics: what was wrong, where (field, coordinate, time) and
//! what would be right.

use biped_model::ModelError;

/// Everything that can go wrong in `biped-dyn`.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum DynError {
    /// The robot description itself is invalid (from `biped-model`'s validation).
    #[error("invalid robot description: {0}")]
    Model(#[from] ModelError),
    /// A vector had the wrong number of entries.
    #[error(
        "{what}: expected {expected} values (q order x_UB, y_UB, q_UB, q_rh, q_rk, q_ra, q_lh, q_lk, q_la), got {got}"
    )]
    WrongLength {
        /// Which vector (`q`, `qd`, `tau`, …).
        what: String,
        /// Number of values given.
        got: usize,
        /// Number required.
        expected: usize,
    },
    /// A state or input value is NaN or infinite.
    #[error("{what}[{index}] ({name}) is not finite ({value}) at t = {t} s")]
    NonFinite {
        /// Which vector (`q`, `qd`, `tau`, `Q`).
        what: &'static str,
        /// Index in the report's order (eq. 3.1).
        index: usize,
        /// Coordinate name (`q_rk`, …).
        name: &'static str,
        /// The value found.
        value: f64,
        /// Simulated time, s.
        t: f64,
    },
    /// The kinetic energy exceeded the integrator's limit: the integration is diverging.
    #[error(
        "energy runaway at t = {t} s: kinetic energy {kinetic_j:.3e} J exceeds the limit \
         {limit_j:.3e} J (reduce the step, lower the gains, or use the semi-implicit/RK4 method)"
    )]
    EnergyRunaway {
        /// Simulated time, s.
        t: f64,
        /// Kinetic energy found, J.
        kinetic_j: f64,
        /// The integrator's limit, J.
        limit_j: f64,
    },
    /// A step size that is not a finite positive number.
    #[error("step size dt = {dt} s: must be a finite number > 0 (the report uses 1e-4 s)")]
    BadStep {
        /// The step given, s.
        dt: f64,
    },
    /// An integrator or model setting that is out of range.
    #[error("{field}: {message}")]
    BadSetting {
        /// The setting.
        field: &'static str,
        /// What is wrong and what would be right.
        message: String,
    },
    /// The mass matrix is not positive definite (a broken description or a non-finite q).
    #[error("mass matrix D(q) is not positive definite (Cholesky pivot {pivot} ≤ 0) at t = {t} s")]
    NotPositiveDefinite {
        /// Index of the failing pivot.
        pivot: usize,
        /// Simulated time, s (0 outside an integration).
        t: f64,
    },
}
