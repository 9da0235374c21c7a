//! # biped-kin — DH kinematics and Monte Carlo workspace (report chapter 2)
//!
//! - [`dh`]: link transforms in the standard (report eq. 2.1 as printed) and modified (Craig,
//!   Table 2.1's header) conventions;
//! - [`Chain`]: a serial chain built once from a [`biped_model::ChainDesc`] (offsets, limits),
//!   forward kinematics of every frame or of the end frame, limit checks;
//! - [`jacobian`]: the 6×n geometric Jacobian (linear rows first, then angular);
//! - [`workspace`]: the seeded, rayon-parallel Monte Carlo workspace of eq. 2.6 with bounds,
//!   point cloud and voxel-occupancy volume, bit-identical for any thread count.
//!
//! Lengths are in the chain's unit ([`biped_model::LengthUnit`]); angles in radians.

pub mod chain;
pub mod dh;
pub mod error;
pub mod jacobian;
pub mod lanes;
pub mod pose;
pub mod trig;
pub mod workspace;

pub use chain::{Chain, LimitViolation, Twist};
pub use dh::{Convention, link_transform};
pub use error::KinError;
pub use jacobian::geometric_jacobian;
pub use pose::Pose;
pub use workspace::{Workspace, WorkspaceConfig, sample_workspace};
