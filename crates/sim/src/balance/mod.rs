//! # The balanced free walk (issue 10)
//!
//! The robot walks with no support: only gravity, the four contact spheres and the six joint
//! torques act on it. The controller ([`control`]) tracks the scaled human reference,
//! phase-locked to the robot's heel strikes, by computed torque with the measured foot
//! forces ([`alloc`], within the motor limits), holds the trunk in the world frame through
//! the stance hip and places the swing foot by SIMBICON's feedback law; the human targets
//! are reshaped by a tuned periodic offset ([`shape`]) to a stride this robot can follow.
//! Or the torques and the loaded spheres' forces are chosen together by the whole-body QP
//! ([`wbc`], spheres chosen by [`wbc_sets`], solver [`crate::qp`]), at 1 kHz.
//! Its thirty parameters ([`params`]) are tuned by the project's swarm from snapshots
//! ([`tune`]).

// Index loops over joints and coordinates read like the equations they implement.
#![allow(clippy::needless_range_loop)]

mod accel;
pub mod alloc;
mod allocator;
mod clock;
pub mod control;
pub mod controller;
pub mod estimator;
pub mod flight;
pub mod joint_stops;
pub(crate) mod limits;
pub mod params;
pub mod push;
pub mod push_spread;
pub mod record;
pub mod run;
pub mod sensed;
pub mod sensors;
pub mod setup;
pub mod shape;
pub mod step_timing;
pub mod summary;
mod targets;
pub mod tracked;
pub mod tune;
pub mod tuned;
pub mod view;
pub mod walk;
pub mod wbc;
pub mod wbc_sets;

pub use alloc::{AllocInput, AllocOutput, allocate_torques};
pub use control::{BalanceStep, External, Walker, WalkerState};
pub use controller::Controller;
pub use params::{BalanceParams, BalanceSettings, NPARAM, PARAM_BOUNDS, PARAM_NAMES};
pub use push::{PushProtocol, PushResult, PushScan, push_moment, push_scan, push_test};
pub use push_spread::{PushSpread, SpreadMoment, SpreadProtocol, push_spread};
pub use record::BalanceRecorder;
pub use run::{
    BalanceMetrics, BalanceRun, EstimatorChoice, MAX_SCHEDULED_PUSHES, Push, Quiet, RunOptions,
    StepObserver, Strike,
};
pub use sensed::{EstimatorError, SensedLoop, SensedPlant};
pub use sensors::{SensorModel, Sensors, read_sensors};
pub use setup::{
    GroundChoice, balanced_plant, balanced_walker, gent_modulus_pa, hertz_stiffness,
    plan_check_level, plan_fits,
};
pub use shape::SwingFade;
pub use summary::{BALANCED_JSON, STRIDE_PLAN_JSON, committed_params, embedded_plan, summary_json};
pub use tune::{TuneConfig, TuneOutcome, rollout_cost, rollout_cost_full, tune, tune_on};
pub use tuned::{TunedFile, parse_tuned, read_plan_file, read_tuned, tuned_walker};
pub use walk::{SensorNoise, run_balanced, run_balanced_with};
pub use wbc::{WbcOutput, WbcSettings, WbcTask, wbc_torques};
