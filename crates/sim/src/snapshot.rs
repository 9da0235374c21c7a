//! The parallel variant of the report's scheme (the design card's rayon-parallel particle
//! evaluation): at each iteration the live state is snapshotted, every particle is rolled
//! out from that same snapshot over the same window in parallel (each with its own
//! [`Workspace`]), the swarm is told, and the live simulation advances with the global best
//! for `advance_s` (default 0.2 s, the report's time per iteration, so 50 iterations still
//! span 10 s).
//!
//! Every particle now starts from the same state, so the costs are comparable, and the window
//! is a free parameter: 2 ms as the report, or longer (a gain set is judged better over a
//! time comparable with the PD loop's response, 0.1–0.3 s). Rollouts are independent and
//! their costs are collected in particle order, so a seed gives the same result for any
//! number of threads. A diverged rollout scores `+∞` (worst); so does one in which the robot
//! falls. If the live advance with the global best diverges, the divergence rule of
//! [`crate::live`] applies (revert to the snapshot, clock at the advance's end).

use rayon::prelude::*;

use crate::error::SimError;
use crate::fall::detect_fall;
use crate::live::{Live, LiveStep, Start};
use crate::pd::{Gains, NGAIN};
use crate::plant::{Plant, SimState, Workspace};
use crate::schedule::{IterationLog, Observer, Slot, WalkConfig, WalkOutcome, steps_in};

/// Outcome of one rollout from a snapshot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Rollout {
    /// Mean loss sample (eq. 4.4) over the window.
    Cost(f64),
    /// A step diverged.
    Diverged,
    /// The robot fell.
    Fell,
}

impl Rollout {
    /// The cost given to the swarm (`+∞` = worst for a diverged or fallen rollout).
    pub fn cost(self) -> f64 {
        match self {
            Rollout::Cost(c) => c,
            Rollout::Diverged | Rollout::Fell => f64::INFINITY,
        }
    }
}

/// Rolls `gains` out for `n` steps from `start` (not changed) with the buffers `ws`.
pub fn rollout(
    plant: &Plant,
    ws: &mut Workspace,
    start: &SimState,
    gains: &Gains,
    n: u64,
) -> Rollout {
    let mut s = *start;
    let mut sum = 0.0;
    for _ in 0..n {
        match plant.step(ws, &mut s, gains) {
            Ok(info) => sum += info.loss_sample,
            Err(_) => return Rollout::Diverged,
        }
        if detect_fall(&plant.fall, &s.dyn_state.q, &plant.contact.ground).is_some() {
            return Rollout::Fell;
        }
    }
    Rollout::Cost(sum / n as f64)
}

/// Evaluates every particle of `positions` (`m × 12`) from `start` in parallel into
/// `out` (one [`Rollout`] per particle, in order), with one workspace per particle.
pub fn evaluate_from_snapshot(
    plant: &Plant,
    workspaces: &mut [Workspace],
    start: &SimState,
    positions: &[f64],
    n: u64,
    out: &mut [Rollout],
) -> Result<(), SimError> {
    let m = out.len();
    if positions.len() != m * NGAIN || workspaces.len() < m {
        return Err(SimError::WrongLength {
            what: "particles × 12 gains (snapshot evaluation)",
            got: positions.len(),
            expected: m * NGAIN,
        });
    }
    out.par_iter_mut()
        .zip(workspaces[..m].par_iter_mut())
        .zip(positions.par_chunks_exact(NGAIN))
        .for_each(|((r, ws), x)| {
            *r = match Gains::from_slice(x) {
                Ok(g) => rollout(plant, ws, start, &g, n),
                Err(_) => Rollout::Diverged,
            };
        });
    Ok(())
}

/// Runs a walk with the snapshot scheme (or with `cfg.fixed_gains` and no swarm).
pub fn run_snapshot<O: Observer>(
    plant: &Plant,
    cfg: &WalkConfig,
    obs: &mut O,
) -> Result<WalkOutcome, SimError> {
    let (mut swarm, mut live) = match Live::start(plant, cfg, obs)? {
        Start::Swarm(s, l) => (s, l),
        Start::Done(outcome) => return Ok(outcome),
    };
    let window = steps_in(cfg.window_s, plant.dt());
    let advance = steps_in(cfg.advance_s, plant.dt());
    let m = cfg.particles;
    let mut workspaces: Vec<Workspace> = (0..m).map(|_| Workspace::new(plant)).collect();
    let mut results = vec![Rollout::Diverged; m];
    let mut costs = vec![f64::INFINITY; m];
    let mut positions: Vec<f64> = Vec::with_capacity(m * NGAIN);
    for iteration in 0..cfg.iterations {
        if live.done() {
            break;
        }
        let snap = live.state;
        positions.clear();
        positions.extend_from_slice(swarm.ask().as_flat());
        evaluate_from_snapshot(
            plant,
            &mut workspaces,
            &snap,
            &positions,
            window,
            &mut results,
        )?;
        for (c, r) in costs.iter_mut().zip(&results) {
            *c = r.cost();
            match r {
                Rollout::Diverged => live.outcome.diverged_particles += 1,
                Rollout::Fell => live.outcome.fallen_rollouts += 1,
                Rollout::Cost(_) => {}
            }
        }
        swarm.tell(&costs)?;
        let best = Gains::from_slice(swarm.best_position())?;
        live.outcome.final_gains = best;
        let n = advance.min(live.remaining());
        let slot = Slot::Best { iteration };
        for _ in 0..n {
            match live.step(&best, slot) {
                LiveStep::Ok(_) => {}
                LiveStep::Fell => break,
                LiveStep::Diverged(d) => {
                    live.outcome.live_divergences += 1;
                    live.outcome
                        .note(format!("live advance with gbest: {}", d.describe()));
                    live.revert(&snap, n);
                    break;
                }
            }
        }
        live.outcome.iterations.push(IterationLog {
            t_start_s: snap.dyn_state.t,
            t_end_s: live.state.dyn_state.t,
            positions: positions.clone(),
            costs: costs.clone(),
            best_x: swarm.best_position().to_vec(),
            best_cost: swarm.best_cost(),
        });
        if swarm.stop_reason().is_some() {
            break;
        }
    }
    if !live.done() {
        let best = Gains::from_slice(swarm.best_position())?;
        live.run_fixed(&best);
    }
    Ok(live.finish())
}
