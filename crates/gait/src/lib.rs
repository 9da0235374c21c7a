//! # biped-gait — human gait data for the biped (report §1.3, §4.2)
//!
//! Reads OpenSim motion and force files, finds gait events, filters and differentiates,
//! normalises strides, scales human to robot and serves a periodic reference trajectory.
//! SI inside (rad, m, s, N); degrees only in files.
//!
//! ## Public API (for `sizing`, `sim`, xtask)
//! * Files: [`read_storage`]/[`parse_storage`] → [`Table`] (time + named [`Column`]s, each
//!   with a [`ColumnKind`]: angles in rad after `inDegrees=yes`, translations in m);
//!   [`Table::column`] errors with the available names; [`write_storage`],
//!   [`read_csv`]/[`write_csv`].
//! * Forces: [`Grf::from_files`]/[`Grf::from_table`] with a [`LoadMapping`] from the
//!   ExternalLoads XML ([`LoadMapping::from_external_loads`]) or explicit; per-foot
//!   [`FootLoad`] (force, CoP masked below [`DEFAULT_THRESHOLD_N`], free torque).
//! * Events: [`events_from_force`], [`events_from_kinematics`] (fallback), [`strides`],
//!   [`stride_stats`] (stride time, stance fraction).
//! * Signals: [`lowpass_filtfilt`] (OpenSim's 3rd-order Butterworth, forward–backward,
//!   padded), [`derivatives`] (filtered q, q̇, q̈ by 4th-order central differences),
//!   [`central_difference`] (raw).
//! * Cycles: [`mean_cycle`] (101 points, mean ± SD).
//! * Control: [`ReferenceTrajectory::default_robot`] (scaled robot reference keeping
//!   cadence) with [`ReferenceTrajectory::eval`]`(t) -> (q[6], q̇[6], q̈[6])` in the report's
//!   order (right hip, knee, ankle, left hip, knee, ankle) and
//!   [`ReferenceTrajectory::pelvis`]`(t)` → (x_UB, y_UB, q_UB) with derivatives;
//!   [`Scaling`] (length ratio, speed, force, CoP; [`TimeScaling`] cadence or Froude);
//!   [`StanceGrf`] (mean scaled stance GRF).
//!
//! Sign conventions: the robot's joint angles equal OpenSim's `hip_flexion`, `knee_angle`,
//! `ankle_angle` ([`OPENSIM_TO_ROBOT`] is the identity). See `docs/gait.md`.

mod csv;
mod cycle;
mod deriv;
mod error;
mod events;
mod filter;
mod grf;
mod legfk;
mod reference;
mod scaling;
mod spline;
mod stance;
mod storage;
mod table;

pub use csv::{csv_string, parse_csv, read_csv, write_csv};
pub use cycle::{
    CYCLE_POINTS, MeanCycle, mean_cycle, mean_sd_of, normalise_interval, normalise_interval_smooth,
    strides_within,
};
pub use deriv::{Derivatives, central_difference, derivatives, derivatives_into};
pub use error::GaitError;
pub use events::{
    FootEvents, Stride, StrideStats, events_from_force, events_from_kinematics, local_maxima,
    stride_stats, strides,
};
pub use filter::{
    Butterworth3, DEFAULT_CUTOFF_HZ, FilterWorkspace, lowpass_filtfilt, lowpass_filtfilt_into,
    lowpass_filtfilt_padded, pad_reflect_negate,
};
pub use grf::{DEFAULT_THRESHOLD_N, Foot, FootLoad, ForceColumns, Grf, LoadMapping};
pub use legfk::LegLengths;
pub use reference::{
    JointState, MEAN_STRIDE_STO, OPENSIM_TO_ROBOT, PelvisState, ReferenceTrajectory, STANCE_GRF_STO,
};
pub use scaling::{Scaling, TimeScaling};
pub use spline::PeriodicSpline;
pub use stance::StanceGrf;
pub use storage::{
    DegreesPolicy, ReadOptions, WriteOptions, parse_storage, read_storage, storage_string,
    write_storage,
};
pub use table::{Column, ColumnKind, Table, interpolate_hermite, interpolate_linear};

/// Largest magnitude of any value read from a gait file (Storage or CSV), in the file's own
/// units. The real recordings stay below 1e3 (`../shared/data`: forces ≤ 823 N, angles ≤ 72°);
/// 1e9 leaves six orders of margin for any unit (mm, N·mm) while keeping filters,
/// derivatives (÷ dt² with dt ≥ [`MIN_TIME_STEP_S`]) and plot ranges far from overflow: a
/// single 1e308 in an IK file used to overflow the velocity plot's range and hang `gait`
/// (the plotting library's tick search never ends on such a range).
pub const MAX_ABS_VALUE: f64 = 1e9;

/// Smallest step between consecutive times accepted from a file (s): 10 MHz, so that a
/// 1 MHz record whose printed times differ by 1e-6 − rounding is read, and 1000×
/// above any motion-capture or force-plate rate.
pub const MIN_TIME_STEP_S: f64 = 1e-7;

/// Minimum contact or flight duration (s) kept by [`events_from_force`] in the defaults.
pub const DEFAULT_MIN_PHASE_S: f64 = 0.05;
