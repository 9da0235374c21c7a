//! # biped-sizing — motor sizing from human gait data, checked against OpenSim
//!
//! Report §1.3–1.4: human walking kinematics and ground reaction forces are applied to a
//! planar 9-DOF body (report eq. 3.1, 3.26); the joint torques
//! `τ = D(q)q̈ + C(q, q̇)q̇ + G(q) − J_GRFᵀ F_ext` give each motor's demand; the knee peaks at
//! ≈ 70 N·m and a 100 N·m motor is chosen; the brackets' FEA stress is scaled to our peaks.
//!
//! - [`osim`]: OpenSim 4 `.osim` reader (bodies, joint frames, CustomJoint functions);
//!   [`spline`]: OpenSim's `SimmSpline`;
//! - [`human`]: the planar human body (pelvis + torso = trunk, femur, tibia, foot) and the map
//!   from OpenSim coordinates to our q;
//! - [`motor`]: the catalogue and the choice rule; [`structure`]: bracket stress scaling.

pub mod error;
pub mod human;
pub mod inverse;
pub mod lumbar;
pub mod motor;
pub mod osim;
pub mod pipeline;
pub mod prepare;
pub mod robot;
pub mod spline;
pub mod stats;
pub mod structure;
pub mod summary;

pub use error::SizingError;
pub use human::{CoordinateNames, HumanModel, HumanOptions, KneeChoice, scale_body};
pub use inverse::{FootLoad2, Loads, Motion, add_foot_load, inverse_dynamics_series, inverse_dynamics_with_loads};
pub use pipeline::{HumanId, HumanInputs, foot_mapping, human_inverse_dynamics, run_human};
pub use prepare::{OpensimCoordinates, loads_on_grid, motion_from_ik, restrict_to};
pub use osim::{AxisFunction, OsimBody, OsimFrame, OsimJoint, OsimModel, TransformAxis};
pub use spline::SimmSpline;
pub use robot::{RobotRecord, embedded_record, scale_human_record};
pub use stats::{JOINT_NAMES, JointStats, joint_stats, residual_peaks};
pub use motor::{Catalogue, Choice, DEFAULT_SAFETY_FACTOR, Demand, Motor, choose_motor};
pub use summary::{Fea, Sizing, SizingOptions, size_robot};
pub use structure::{BracketMargin, PROOF_STRENGTH_316_MPA, bracket_margin};
