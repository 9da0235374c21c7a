//! # biped-sim — walking simulation with PD tracking and PSO-tuned gains (report ch. 4)
//!
//! The robot of `biped-dyn` on the foot contact of `biped-contact` tracks the scaled human
//! joint trajectories of `biped-gait` with the PD torques of eq. 4.1, whose 12 gains a
//! particle swarm (`biped-pso`, Table 4.1) tunes while it walks; the loss is eq. 4.4.
//!
//! - [`pd`]: eq. 4.1 with a finite-difference (the report's) or measured derivative and a
//!   torque limit (100 N·m); [`loss`]: eq. 4.4 over six joints with α, β;
//! - [`Plant`] / [`Workspace`] / [`SimState`]: the Model/Data split of one simulation step
//!   (explicit Euler at 0.1 ms by default), a `Copy` state that snapshots and restores;
//! - two modes ([`Mode`]): `report` (free trunk) and `supported` (trunk held on the
//!   reference path by residual spring-dampers, [`support`]);
//! - two schemes ([`Scheme`]): [`run_online`], the report's (particles applied one after
//!   another, 2 ms each, bests updated after all 100), and [`run_snapshot`], the parallel
//!   variant (every particle rolled out from one snapshot, rayon);
//! - fall (|pitch| > 60°, hip below ½ standing height) and divergence detection: a
//!   diverged particle scores worst and the walk continues from the last good state;
//! - [`Recorder`]: the time series (q, q̇, reference, torques, gains, GRF and CoP per foot)
//!   as a `biped-gait` [`biped_gait::Table`] for CSV and `.sto`.
//!
//! ```no_run
//! use biped_sim::{Mode, NoObserver, Plant, WalkConfig, walk};
//! let plant = Plant::default_robot(Mode::Supported)?;
//! let out = walk(&plant, &WalkConfig::report(1.0, 7), &mut NoObserver)?;
//! println!("RMS error right hip: {:.2} deg", out.stats.rms_error_rad()[0].to_degrees());
//! # Ok::<(), biped_sim::SimError>(())
//! ```
#![recursion_limit = "256"]

pub mod balance;
mod error;
pub mod fall;
mod ground;
mod live;
pub mod loss;
mod online;
pub mod pd;
mod plant;
pub mod qp;
mod record;
mod schedule;
mod snapshot;
mod stats;
mod stick;
pub mod stride;
pub mod support;
mod target;

pub use biped_dyn::{Data, Model};
pub use error::SimError;
pub use fall::{FallCriteria, FallReason, detect_fall};
pub use ground::{FeetForces, default_contact, feet_forces};
pub use live::describe_fall;
pub use loss::{LossAccumulator, LossWeights};
pub use online::run_online;
pub use pd::{Derivative, GAIN_BOUNDS, Gains, JOINT_NAMES, NGAIN, NJOINT, PdConfig};
pub use plant::{Divergence, Mode, Plant, PlantConfig, SimState, StepInfo, Workspace};
pub use record::Recorder;
pub use schedule::{
    IterationLog, NoObserver, Observer, Scheme, Slot, WalkConfig, WalkOutcome, steps_in,
};
pub use snapshot::{Rollout, evaluate_from_snapshot, rollout, run_snapshot};
pub use stats::TrackingStats;
pub use stick::{StickFigure, stick_figure};
pub use support::ResidualGains;
pub use target::{Target, lowest_sphere_centre};

/// Runs a walk with the scheme of `cfg` (online or snapshot).
pub fn walk<O: Observer>(
    plant: &Plant,
    cfg: &WalkConfig,
    obs: &mut O,
) -> Result<WalkOutcome, SimError> {
    match cfg.scheme {
        Scheme::Online => run_online(plant, cfg, obs),
        Scheme::Snapshot => run_snapshot(plant, cfg, obs),
    }
}

impl Plant {
    /// The default robot (`fixtures/robot.json`), the default contact, the embedded gait
    /// reference (report scaling) and the report's settings in `mode`.
    pub fn default_robot(mode: Mode) -> Result<Self, SimError> {
        Self::with_config(PlantConfig::report(mode))
    }

    /// The default robot, contact and reference with the given settings.
    pub fn with_config(config: PlantConfig) -> Result<Self, SimError> {
        let robot = biped_model::Robot::default_robot()?;
        let model = biped_dyn::Model::new(&robot)?;
        let contact = default_contact(&model)?;
        let reference = biped_gait::ReferenceTrajectory::default_robot()?;
        let target = Target::new(&model, reference, config.sink_m)?;
        Plant::new(model, contact, target, config)
    }
}
