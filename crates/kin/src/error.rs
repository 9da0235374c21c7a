//! Typed errors of the kinematics crate; each carries the numbers that went wrong.

/// Errors of forward kinematics, limit checks and workspace sampling.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum KinError {
    /// The number of joint values does not match the chain.
    #[error("chain {chain:?} has {expected} joints, but {got} joint values were given")]
    WrongJointCount {
        /// Chain name.
        chain: String,
        /// Joints of the chain.
        expected: usize,
        /// Values given.
        got: usize,
    },
    /// A joint value is NaN or infinite.
    #[error("joint {index} ({joint}): value {value} is not finite")]
    NonFinite {
        /// Joint index (0-based).
        index: usize,
        /// Joint name.
        joint: String,
        /// The value.
        value: f64,
    },
    /// A joint value lies outside its range where limits are enforced.
    #[error(
        "joint {index} ({joint}): q = {value:.6} rad is outside its range [{min:.6}, {max:.6}] rad"
    )]
    OutOfLimits {
        /// Joint index (0-based).
        index: usize,
        /// Joint name.
        joint: String,
        /// The value, rad.
        value: f64,
        /// Lower limit, rad.
        min: f64,
        /// Upper limit, rad.
        max: f64,
    },
    /// A workspace configuration that cannot run (zero samples, non-positive voxel size).
    #[error("workspace: {0}")]
    BadConfig(String),
}
