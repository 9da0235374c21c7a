//! Settings and results shared by the two gain-tuning schemes ([`crate::online`], the
//! report's; [`crate::snapshot`], the parallel variant), the observer hook that sees every
//! live step, and the per-iteration log of the swarm (report Fig. 4.4).
//!
//! Report §4.1, Table 4.1: 100 particles, 50 iterations, w = 1, c1 = c2 = 2, gains in
//! [0, 120], random start inside the bounds, eq. 4.3 as printed (or the standard update,
//! erratum 6); every particle 2 ms = 20 steps of 0.1 ms; 100 particles = 0.2 s; 50
//! iterations = 10 s.

use biped_pso::{Bounds, Config, UpdateForm, Variant};

use crate::error::SimError;
use crate::fall::FallReason;
use crate::pd::{GAIN_BOUNDS, Gains, NGAIN};
use crate::plant::{SimState, StepInfo, Workspace};
use crate::stats::TrackingStats;

/// Which gain-tuning scheme runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scheme {
    /// The report's: particles applied to the live simulation one after another.
    Online,
    /// Snapshot the state, roll every particle out from it in parallel, advance with gbest.
    Snapshot,
}

impl Scheme {
    /// Short name (`online`, `snapshot`).
    pub fn name(self) -> &'static str {
        match self {
            Scheme::Online => "online",
            Scheme::Snapshot => "snapshot",
        }
    }
}

/// Settings of a walk.
#[derive(Debug, Clone, PartialEq)]
pub struct WalkConfig {
    /// Simulated time, s.
    pub seconds: f64,
    /// Gain-tuning scheme.
    pub scheme: Scheme,
    /// Position update of the swarm (erratum 6).
    pub update: UpdateForm,
    /// Seed of the swarm.
    pub seed: u64,
    /// Swarm size (Table 4.1: 100).
    pub particles: usize,
    /// Iteration budget (Table 4.1: 50); after it the global best stays on.
    pub iterations: usize,
    /// Time each particle is judged over, s (report: 2 ms).
    pub window_s: f64,
    /// Snapshot scheme only: live time advanced with the global best per iteration, s
    /// (default 0.2 s, the report's time per iteration, so 50 iterations = 10 s).
    pub advance_s: f64,
    /// Stop the walk at a fall.
    pub stop_on_fall: bool,
    /// Run with these gains and no swarm (for comparisons and tests).
    pub fixed_gains: Option<Gains>,
    /// Start the first particles here instead of at random (the rest stay random).
    pub warm_start: Vec<Gains>,
}

impl WalkConfig {
    /// The report's experiment (Table 4.1, §4.1) with the printed update.
    pub fn report(seconds: f64, seed: u64) -> Self {
        WalkConfig {
            seconds,
            scheme: Scheme::Online,
            update: UpdateForm::Printed,
            seed,
            particles: 100,
            iterations: 50,
            window_s: 0.002,
            advance_s: 0.2,
            stop_on_fall: true,
            fixed_gains: None,
            warm_start: Vec::new(),
        }
    }

    /// Checks the numbers; `dt` is the plant's step.
    pub fn validate(&self, dt: f64) -> Result<(), SimError> {
        let bad = |field: &str, message: String| SimError::BadSetting {
            field: field.into(),
            message,
        };
        if !(self.seconds.is_finite() && self.seconds > 0.0 && self.seconds <= 3600.0) {
            return Err(bad(
                "seconds",
                format!("must be in (0, 3600] s, got {}", self.seconds),
            ));
        }
        if self.particles == 0 || self.iterations == 0 {
            return Err(bad(
                "particles, iterations",
                format!(
                    "need >= 1 each, got {} and {}",
                    self.particles, self.iterations
                ),
            ));
        }
        for (f, v) in [("window_s", self.window_s), ("advance_s", self.advance_s)] {
            if !(v.is_finite() && v >= dt * 0.999 && v <= 3600.0) {
                return Err(bad(
                    f,
                    format!("must be between one step ({dt} s) and 3600 s, got {v}"),
                ));
            }
        }
        Ok(())
    }

    /// The swarm's configuration: the report preset (w = 1, c = 2, clip) with this update,
    /// size, budget and seed, recording every position (Fig. 4.4).
    pub fn swarm_config(&self) -> Config {
        let mut c = Variant::Report
            .config()
            .with_seed(self.seed)
            .with_particles(self.particles)
            .with_max_iters(self.iterations);
        c.update = self.update;
        c.record_positions = true;
        c
    }

    /// The swarm: random start in the bounds (Table 4.1), warm-started particles first.
    pub fn swarm(&self) -> Result<biped_pso::Swarm, SimError> {
        let starts: Vec<Vec<f64>> = self
            .warm_start
            .iter()
            .map(|g| g.to_array().to_vec())
            .collect();
        Ok(biped_pso::Swarm::with_warm_start(
            Self::bounds()?,
            self.swarm_config(),
            &starts,
        )?)
    }

    /// The gain box of §4.1, [0, 120]¹².
    pub fn bounds() -> Result<Bounds, SimError> {
        Ok(Bounds::uniform(NGAIN, GAIN_BOUNDS.0, GAIN_BOUNDS.1)?)
    }
}

/// Which particle of which iteration drives the live simulation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Slot {
    /// Particle `particle` of iteration `iteration` (online scheme).
    Particle {
        /// 0-based iteration.
        iteration: usize,
        /// 0-based particle.
        particle: usize,
    },
    /// The global best after iteration `iteration` (snapshot scheme).
    Best {
        /// 0-based iteration.
        iteration: usize,
    },
    /// Fixed gains (swarm finished, or no swarm).
    Fixed,
}

/// Sees every live step (not the parallel rollouts).
pub trait Observer {
    /// Called after each successful live step with the state reached.
    fn on_step(&mut self, s: &SimState, info: &StepInfo, ws: &Workspace, gains: &Gains, slot: Slot);
}

/// An observer that does nothing.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoObserver;

impl Observer for NoObserver {
    fn on_step(&mut self, _: &SimState, _: &StepInfo, _: &Workspace, _: &Gains, _: Slot) {}
}

/// One iteration of the swarm.
#[derive(Debug, Clone, PartialEq)]
pub struct IterationLog {
    /// Live time at the start of the iteration, s.
    pub t_start_s: f64,
    /// Live time at its end, s.
    pub t_end_s: f64,
    /// The positions evaluated (`particles × 12`, particle-major).
    pub positions: Vec<f64>,
    /// Their costs (`+∞` for a diverged particle).
    pub costs: Vec<f64>,
    /// Global best after the iteration.
    pub best_x: Vec<f64>,
    /// Its cost.
    pub best_cost: f64,
}

/// What a walk did.
#[derive(Debug, Clone)]
pub struct WalkOutcome {
    /// Time and reason of the fall, if the robot fell.
    pub fall: Option<(f64, FallReason)>,
    /// Live steps integrated.
    pub steps: u64,
    /// Final live state.
    pub final_state: SimState,
    /// Initial live state.
    pub initial_state: SimState,
    /// Particle windows that diverged (online: on the live robot; snapshot: in a rollout).
    pub diverged_particles: usize,
    /// Snapshot rollouts in which the robot fell (scored worst).
    pub fallen_rollouts: usize,
    /// Live-simulation divergences outside a particle's own window (snapshot: with gbest).
    pub live_divergences: usize,
    /// Descriptions of the first divergences (at most 10).
    pub divergence_notes: Vec<String>,
    /// The swarm's iterations (empty with fixed gains).
    pub iterations: Vec<IterationLog>,
    /// The gains in force at the end.
    pub final_gains: Gains,
    /// Statistics over the live steps.
    pub stats: TrackingStats,
    /// Whether the walk stopped before its time because a fixed-gain run diverged.
    pub aborted: bool,
}

impl WalkOutcome {
    /// Hip-centre distance travelled forward, m.
    pub fn distance_m(&self) -> f64 {
        self.final_state.dyn_state.q[0] - self.initial_state.dyn_state.q[0]
    }

    /// Simulated time covered, s.
    pub fn simulated_s(&self) -> f64 {
        self.final_state.dyn_state.t - self.initial_state.dyn_state.t
    }

    /// Mean forward speed of the hip centre, m/s.
    pub fn mean_speed_mps(&self) -> f64 {
        let t = self.simulated_s();
        if t > 0.0 { self.distance_m() / t } else { 0.0 }
    }

    pub(crate) fn note(&mut self, s: String) {
        if self.divergence_notes.len() < 10 {
            self.divergence_notes.push(s);
        }
    }
}

/// Number of whole steps of `dt` in `seconds` (rounded to nearest, ≥ 1).
pub fn steps_in(seconds: f64, dt: f64) -> u64 {
    ((seconds / dt).round() as u64).max(1)
}
