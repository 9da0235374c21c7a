//! # biped-pso — particle swarm optimisation, the report's variant and the standard ones
//!
//! Report §4.1 tunes 12 PD gains with a particle swarm (Table 4.1: D = 12, m = 100, n = 50,
//! w = 1, c1 = c2 = 2, gains clamped to [0, 120]) using
//!
//! - eq. 4.2: `V(k+1) = w·V(k) + c1·r1·(P_i − X(k)) + c2·r2·(P_g − X(k))`,
//! - eq. 4.3 as printed: `X(k+1) = X(k) + V(k)` (the standard PSO uses `V(k+1)`; erratum 6).
//!
//! This crate offers that variant and the standard ones as named [`Variant`] presets, each
//! citing its source (and `pyswarms`, pyswarms 1.3.0's defaults mirrored), with the
//! boundary and velocity rules of pyswarms ([`Boundary`], [`VelocityHandler`]), the
//! neighbourhood topologies star, ring, Von Neumann and SPSO-2011's adaptive random
//! ([`Topology`]), a linearly decreasing inertia ([`Inertia`]) and a restart on stagnation
//! ([`Restart`]), with an ask–tell core ([`Swarm`]) for the report's online scheme
//! (particles applied one after another to a live simulation) and a rayon [`minimize`]
//! driver for independent, parallel evaluations. Every random number comes from one
//! ChaCha8 stream, drawn in a fixed order inside `tell`, so a seed gives the same result on
//! any number of threads.
//!
//! ```
//! use biped_pso::{minimize, TestFunction, Variant};
//! let f = TestFunction::Sphere;
//! let cfg = Variant::Constriction.config().with_seed(7).with_max_iters(200);
//! let out = minimize(|x| f.eval(x), f.bounds(4)?, cfg)?;
//! assert!(out.best_cost < 1e-8);
//! # Ok::<(), biped_pso::PsoError>(())
//! ```
//!
//! Erratum 8: with w = 1, c1 = c2 = 2 and no velocity limit the swarm does not converge
//! (every stability condition of the PSO recurrence needs |w| < 1); the `report` preset shows
//! it, `kennedy-eberhart` adds the velocity limit, `constriction` and `spso2011` converge.

mod bounds;
mod config;
mod error;
pub mod functions;
mod handlers;
mod history;
mod minimize;
mod motion;
mod preset;
mod swarm;
pub mod topology;

pub use bounds::Bounds;
pub use config::{Config, Inertia, Restart, Stall, UpdateForm, VelocityInit};
pub use error::PsoError;
pub use functions::{Optimum, TestFunction};
pub use handlers::{Boundary, VelocityHandler, confine, confine_particle};
pub use history::{History, IterationRecord, Rows};
pub use minimize::{Outcome, evaluate_parallel, minimize, minimize_with, run, run_with};
pub use preset::Variant;
pub use swarm::{StopReason, Swarm, uniform};
pub use topology::Topology;
