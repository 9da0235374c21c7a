//! The report's online PSO (§4.1), exactly as described: the particles of an iteration are
//! applied to the live simulation one after another, each for one window (2 ms = 20 steps of
//! 0.1 ms), its cost being the loss of eq. 4.4 over the states its window produced; after
//! all of them the personal and global bests are updated and the swarm moves (one `tell`);
//! 100 particles × 2 ms = 0.2 s per iteration, 50 iterations = 10 s. After the budget (or in
//! a walk longer than it) the global best drives the robot.
//!
//! Consequences the report does not discuss (see `docs/walking.md`): each particle starts
//! from the state the previous one left, so costs are not comparable, and 20 steps are far
//! shorter than the PD loop's response.

use crate::error::SimError;
use crate::live::{Live, Start, Window};
use crate::pd::Gains;
use crate::plant::Plant;
use crate::schedule::{IterationLog, Observer, Slot, WalkConfig, WalkOutcome, steps_in};

/// Runs a walk with the online scheme (or with `cfg.fixed_gains` and no swarm).
pub fn run_online<O: Observer>(
    plant: &Plant,
    cfg: &WalkConfig,
    obs: &mut O,
) -> Result<WalkOutcome, SimError> {
    let (mut swarm, mut live) = match Live::start(plant, cfg, obs)? {
        Start::Swarm(s, l) => (s, l),
        Start::Done(outcome) => return Ok(outcome),
    };
    let window = steps_in(cfg.window_s, plant.dt());
    let m = cfg.particles;
    let mut costs = vec![f64::INFINITY; m];
    let mut positions: Vec<f64> = Vec::with_capacity(m * crate::pd::NGAIN);
    for iteration in 0..cfg.iterations {
        if live.done() {
            break;
        }
        positions.clear();
        positions.extend_from_slice(swarm.ask().as_flat());
        let t_start_s = live.state.dyn_state.t;
        let mut complete = true;
        for (particle, x) in positions.chunks_exact(crate::pd::NGAIN).enumerate() {
            let n = window.min(live.remaining());
            if live.done() || n < window {
                complete = false;
                break;
            }
            let gains = Gains::from_slice(x)?;
            live.outcome.final_gains = gains;
            let slot = Slot::Particle {
                iteration,
                particle,
            };
            costs[particle] = match live.window(&gains, slot, n) {
                Window::Cost(c) => c,
                Window::Diverged => {
                    live.outcome.diverged_particles += 1;
                    f64::INFINITY
                }
                Window::Fell => f64::INFINITY,
            };
            if live.done() {
                complete = particle + 1 == m;
                break;
            }
        }
        if !complete {
            break;
        }
        swarm.tell(&costs)?;
        live.outcome.iterations.push(IterationLog {
            t_start_s,
            t_end_s: live.state.dyn_state.t,
            positions: positions.clone(),
            costs: costs.clone(),
            best_x: swarm.best_position().to_vec(),
            best_cost: swarm.best_cost(),
        });
    }
    if !live.done() {
        let best = Gains::from_slice(swarm.best_position())?;
        live.run_fixed(&best);
    }
    Ok(live.finish())
}
