//! # A dynamically consistent stride (issue 10)
//!
//! The scaled human stride is not a motion this robot can make on its own: its inverse
//! dynamics needs forces on the trunk that no actuator supplies. This module finds the
//! periodic stride closest to the human one whose inverse dynamics, with the walk's own
//! contact spheres, needs only the six joint torques, within the motors
//! ([`problem`]: the least-squares problem; [`basis`]: the periodic spline correction;
//! [`bspline`]: the same splines in local B-splines; [`sample`]: one sample's dynamics and
//! weights; [`jacobian`]: one sample's derivatives; [`normal`]: the banded normal
//! equations with the forces eliminated; [`band`]: the envelope Cholesky that keeps the
//! cyclic band; [`solve`]: Levenberg–Marquardt with a penalty continuation; [`plan`]: the
//! result as a reference the balanced walk tracks; [`planner`]: settings, the solve from the
//! human start or a warm start, its summary).

// Index loops over joints and coordinates read like the equations they implement.
#![allow(clippy::needless_range_loop)]

pub mod band;
pub mod basis;
pub mod bspline;
pub mod jacobian;
pub mod normal;
pub mod plan;
pub mod planner;
pub mod problem;
pub mod sample;
pub mod solve;

pub use basis::Basis;
pub use bspline::LocalBasis;
pub use jacobian::SampleDerivs;
pub use plan::{PlanCheck, PlanFile, StridePlan};
pub use planner::{PlanProfile, PlanSettings, PlanSummary, plan_file, plan_stride, plan_unknowns};
pub use problem::{
    NF, NK, NR, SampleEval, SampleRows, StrideProblem, StrideWeights, StrideWork, eval_sample,
};
pub use solve::{LmOptions, StageReport, cost_at, normal_at, solve_stride};
