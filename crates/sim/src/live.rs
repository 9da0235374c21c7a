//! The live simulation both schemes drive: one step with statistics, observer and fall
//! check, the divergence rule, and the fixed-gain tail after the swarm's budget.
//!
//! Divergence rule (issue 7): a window that diverges scores the worst cost (`+∞`, which the
//! swarm counts as worst), the live state reverts to the last good state known — the state
//! at the start of that window — and the clock keeps its schedule (the window's end time),
//! so every particle keeps its 20-step slot and the walk still spans its time.

use crate::error::SimError;
use crate::fall::{FallReason, detect_fall};
use crate::pd::Gains;
use crate::plant::{Divergence, Plant, SimState, Workspace};
use crate::schedule::{Observer, Slot, WalkConfig, WalkOutcome};
use crate::stats::TrackingStats;

/// Result of one live step.
pub(crate) enum LiveStep {
    /// The step went through; its loss sample.
    Ok(f64),
    /// The robot fell (and the walk stops at falls).
    Fell,
    /// The step diverged (state unchanged).
    Diverged(Divergence),
}

/// Result of one particle window.
pub(crate) enum Window {
    /// The window ran through; the mean loss sample of eq. 4.4.
    Cost(f64),
    /// A step diverged (state reverted).
    Diverged,
    /// The robot fell.
    Fell,
}

/// The live robot, its buffers, the running outcome and the observer.
pub(crate) struct Live<'a, O: Observer> {
    pub plant: &'a Plant,
    pub ws: Workspace,
    pub state: SimState,
    pub outcome: WalkOutcome,
    pub obs: &'a mut O,
    /// Step index (schedule) at which the walk ends.
    pub total: u64,
    pub stop_on_fall: bool,
}

/// How a walk begins: with a swarm to run, or already finished (fixed gains, no swarm).
// Built once per walk and moved once: the size difference of the variants costs nothing.
#[allow(clippy::large_enum_variant)]
pub(crate) enum Start<'a, O: Observer> {
    /// The swarm and the live walk, ready for the scheme's iterations.
    Swarm(biped_pso::Swarm, Live<'a, O>),
    /// `cfg.fixed_gains` was set: the walk ran to its end with those gains.
    Done(WalkOutcome),
}

impl<'a, O: Observer> Live<'a, O> {
    /// What both schemes do first: validate the configuration, build the swarm and the live
    /// walk (starting with the swarm's initial best); with fixed gains, run the walk to its end.
    pub fn start(
        plant: &'a Plant,
        cfg: &WalkConfig,
        obs: &'a mut O,
    ) -> Result<Start<'a, O>, SimError> {
        cfg.validate(plant.dt())?;
        let swarm = cfg.swarm()?;
        let first = Gains::from_slice(swarm.best_position())?;
        let mut live = Live::new(
            plant,
            obs,
            cfg.seconds,
            cfg.stop_on_fall,
            cfg.fixed_gains.unwrap_or(first),
        );
        if let Some(g) = cfg.fixed_gains {
            live.run_fixed(&g);
            return Ok(Start::Done(live.finish()));
        }
        Ok(Start::Swarm(swarm, live))
    }

    pub fn new(
        plant: &'a Plant,
        obs: &'a mut O,
        seconds: f64,
        stop_on_fall: bool,
        gains: Gains,
    ) -> Self {
        let state = plant.initial_state(0.0);
        let total = crate::schedule::steps_in(seconds, plant.dt());
        Live {
            plant,
            ws: Workspace::new(plant),
            state,
            outcome: WalkOutcome {
                fall: None,
                steps: 0,
                final_state: state,
                initial_state: state,
                diverged_particles: 0,
                fallen_rollouts: 0,
                live_divergences: 0,
                divergence_notes: Vec::new(),
                iterations: Vec::new(),
                final_gains: gains,
                stats: TrackingStats::default(),
                aborted: false,
            },
            obs,
            total,
            stop_on_fall,
        }
    }

    /// Steps left in the schedule.
    pub fn remaining(&self) -> u64 {
        self.total.saturating_sub(self.state.steps)
    }

    /// Whether the walk is over (time spent, fallen or aborted).
    pub fn done(&self) -> bool {
        self.remaining() == 0
            || (self.stop_on_fall && self.outcome.fall.is_some())
            || self.outcome.aborted
    }

    /// One live step with `gains`.
    pub fn step(&mut self, gains: &Gains, slot: Slot) -> LiveStep {
        match self.plant.step(&mut self.ws, &mut self.state, gains) {
            Ok(info) => {
                self.outcome.steps += 1;
                self.outcome.stats.add(&self.state, &info);
                self.obs.on_step(&self.state, &info, &self.ws, gains, slot);
                if self.outcome.fall.is_none()
                    && let Some(r) = detect_fall(
                        &self.plant.fall,
                        &self.state.dyn_state.q,
                        &self.plant.contact.ground,
                    )
                {
                    self.outcome.fall = Some((self.state.dyn_state.t, r));
                    if self.stop_on_fall {
                        return LiveStep::Fell;
                    }
                }
                LiveStep::Ok(info.loss_sample)
            }
            Err(d) => LiveStep::Diverged(d),
        }
    }

    /// Reverts to `start` with the clock moved on by `steps` steps (the divergence rule).
    pub fn revert(&mut self, start: &SimState, steps: u64) {
        let mut s = *start;
        s.steps = start.steps + steps;
        s.dyn_state.t = start.dyn_state.t + steps as f64 * self.plant.dt();
        self.plant.refresh_errors(&mut s);
        self.state = s;
    }

    /// Runs `n` steps with `gains`: the mean loss sample, or whether a step diverged (then
    /// the state is reverted to the start with the clock at the window's end) or the robot
    /// fell.
    pub fn window(&mut self, gains: &Gains, slot: Slot, n: u64) -> Window {
        let start = self.state;
        let mut sum = 0.0;
        let mut k = 0u64;
        while k < n {
            match self.step(gains, slot) {
                LiveStep::Ok(l) => sum += l,
                LiveStep::Fell => return Window::Fell,
                LiveStep::Diverged(d) => {
                    self.outcome.note(d.describe());
                    self.revert(&start, n);
                    return Window::Diverged;
                }
            }
            k += 1;
        }
        Window::Cost(if k == 0 {
            f64::INFINITY
        } else {
            sum / k as f64
        })
    }

    /// Runs the rest of the walk with fixed gains; a divergence there aborts the walk.
    pub fn run_fixed(&mut self, gains: &Gains) {
        self.outcome.final_gains = *gains;
        while !self.done() {
            if let LiveStep::Diverged(d) = self.step(gains, Slot::Fixed) {
                self.outcome.live_divergences += 1;
                self.outcome
                    .note(format!("with fixed gains: {}", d.describe()));
                self.outcome.aborted = true;
            }
        }
    }

    /// The outcome with the final state.
    pub fn finish(mut self) -> WalkOutcome {
        self.outcome.final_state = self.state;
        self.outcome
    }
}

/// Describes a fall for outputs.
pub fn describe_fall(f: &Option<(f64, FallReason)>) -> String {
    match f {
        None => "no fall".into(),
        Some((t, r)) => format!("fell at t = {t:.3} s ({})", r.describe()),
    }
}
