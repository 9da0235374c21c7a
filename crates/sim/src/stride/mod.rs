//! # A dynamically consistent stride (issue 10)
//!
//! The scaled human stride is not a motion this robot can make on its own: its inverse
//! dynamics needs forces on the trunk that no actuator supplies. This module finds the
//! periodic stride closest to the human one whose inverse dynamics, with the walk's own
//! contact spheres, needs only the six joint torques, within the motors
//! ([`problem`]: the least-squares problem; [`basis`]: the periodic spline correction;
//! [`sample`]: one sample's dynamics and weights; [`solve`]: Levenberg–Marquardt with a
//! penalty continuation; [`plan`]: the result as a reference the balanced walk tracks;
//! [`planner`]: settings, the solve from the human start, its summary).

// Index loops over joints and coordinates read like the equations they implement.
#![allow(clippy::needless_range_loop)]

pub mod basis;
pub mod plan;
pub mod planner;
pub mod problem;
pub mod sample;
pub mod solve;

pub use basis::Basis;
pub use plan::{PlanCheck, PlanFile, StridePlan};
pub use planner::{PlanSettings, PlanSummary, plan_stride};
pub use problem::{
    NF, NR, SampleEval, SampleRows, StrideProblem, StrideWeights, StrideWork, eval_sample,
};
pub use solve::{LmOptions, StageReport, solve_stride};
