//! Typed errors of the optimiser: what was wrong (bounds, swarm size, a parameter, the cost
//! vector handed to `tell`, a warm-start position), where (dimension, particle, parameter
//! name) and what would be right. Bad input never panics.

use crate::StopReason;

/// Everything that can go wrong when configuring or driving a swarm.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PsoError {
    /// The bounds have no dimension at all.
    #[error("bounds: empty (0 dimensions); give at least one (lo, hi) pair")]
    EmptyBounds,
    /// Lower and upper bound vectors differ in length.
    #[error(
        "bounds: {lo_len} lower bounds but {hi_len} upper bounds; they must have the same length"
    )]
    BoundsLengthMismatch {
        /// Number of lower bounds.
        lo_len: usize,
        /// Number of upper bounds.
        hi_len: usize,
    },
    /// A bound is NaN or infinite.
    #[error("bounds: dimension {dim}: bounds must be finite, got lo = {lo}, hi = {hi}")]
    NonFiniteBound {
        /// 0-based dimension.
        dim: usize,
        /// Lower bound found.
        lo: f64,
        /// Upper bound found.
        hi: f64,
    },
    /// A lower bound is not strictly below its upper bound.
    #[error(
        "bounds: dimension {dim}: need lo < hi, got lo = {lo}, hi = {hi} \
         ({})",
        if lo == hi { "empty interval" } else { "inverted" }
    )]
    InvertedBounds {
        /// 0-based dimension.
        dim: usize,
        /// Lower bound found.
        lo: f64,
        /// Upper bound found.
        hi: f64,
    },
    /// The swarm has no particle.
    #[error("particles: must be at least 1, got 0")]
    ZeroParticles,
    /// A numeric parameter is non-finite or outside its valid range.
    #[error("{name}: got {value}, expected {expected}")]
    InvalidParameter {
        /// Parameter name as in [`crate::Config`] (e.g. `c1`, `inertia.start`).
        name: &'static str,
        /// The value found.
        value: f64,
        /// What would be right (e.g. `a finite number >= 0`).
        expected: &'static str,
    },
    /// `tell` got a different number of costs than there are particles.
    #[error("tell: got {got} costs, expected one per particle ({expected})")]
    CostCountMismatch {
        /// Number of costs handed in.
        got: usize,
        /// Number of particles.
        expected: usize,
    },
    /// More warm-start positions than particles.
    #[error("warm start: {got} positions given, but the swarm has only {particles} particles")]
    WarmStartTooMany {
        /// Positions given.
        got: usize,
        /// Swarm size.
        particles: usize,
    },
    /// A warm-start position has the wrong number of coordinates.
    #[error("warm start: position {particle} has {got} coordinates, expected {expected}")]
    WarmStartDimension {
        /// 0-based index of the position.
        particle: usize,
        /// Coordinates found.
        got: usize,
        /// Problem dimension.
        expected: usize,
    },
    /// A warm-start coordinate is non-finite or outside the bounds.
    #[error(
        "warm start: position {particle}, dimension {dim}: {value} is outside the bounds [{lo}, {hi}]"
    )]
    WarmStartOutOfBounds {
        /// 0-based index of the position.
        particle: usize,
        /// 0-based dimension.
        dim: usize,
        /// The coordinate found.
        value: f64,
        /// Lower bound of that dimension.
        lo: f64,
        /// Upper bound of that dimension.
        hi: f64,
    },
    /// `tell` was called after a stopping criterion fired.
    #[error("tell: the swarm has already stopped ({reason}); build a new swarm or warm-start one")]
    Finished {
        /// Why it stopped.
        reason: StopReason,
    },
    /// A preset name that is not known.
    #[error(
        "unknown PSO variant {name:?}; expected one of report, kennedy-eberhart, shi-eberhart, \
         constriction, spso2011, pyswarms, periodic-restart"
    )]
    UnknownVariant {
        /// The name given.
        name: String,
    },
    /// A handler, topology or initialisation name that is not known.
    #[error("unknown {what} {name:?}; expected one of {expected}")]
    UnknownName {
        /// What was named (`boundary handler`, `velocity handler`, `topology`, …).
        what: &'static str,
        /// The name given.
        name: String,
        /// The names accepted.
        expected: &'static str,
    },
    /// A topology whose neighbourhood size does not fit the swarm.
    #[error("topology {topology}: swarm of {particles} particles; expected {expected}")]
    TopologySize {
        /// The topology (e.g. `ring:40`).
        topology: String,
        /// Swarm size.
        particles: usize,
        /// The valid range.
        expected: &'static str,
    },
    /// A test-function name that is not known.
    #[error(
        "unknown test function {name:?}; expected one of sphere, rosenbrock, rastrigin, ackley, \
         himmelblau, styblinski-tang"
    )]
    UnknownFunction {
        /// The name given.
        name: String,
    },
    /// A test function evaluated in a dimension it is not defined for.
    #[error("{function}: defined for dimension {expected}, got {dim}")]
    FunctionDimension {
        /// Function name.
        function: &'static str,
        /// Dimension asked for.
        dim: usize,
        /// Dimensions it accepts (e.g. `2`, `>= 2`).
        expected: &'static str,
    },
}
