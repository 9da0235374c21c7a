//! The `minimize` driver: ask, evaluate the whole swarm in parallel with rayon, tell, until a
//! stopping rule fires.
//!
//! Evaluation is the only parallel part. Each cost lands in its particle's slot; the swarm
//! draws its random numbers afterwards, sequentially (see [`crate::Swarm`]), so the result
//! is bit-identical for any number of threads as long as the cost function is a pure
//! function of the position. Run inside `ThreadPool::install` to choose the pool.
//! [`minimize_with`] gives every rayon job its own scratch state (a simulator `Data`
//! buffer, say), created by `init`, so a cost that needs work buffers never allocates per
//! call and never shares mutable state between threads.

use rayon::prelude::*;

use crate::{Bounds, Config, History, PsoError, Rows, StopReason, Swarm};

/// The result of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// Best position found.
    pub best_x: Vec<f64>,
    /// Its cost.
    pub best_cost: f64,
    /// Iterations run.
    pub iterations: usize,
    /// Cost evaluations.
    pub evaluations: usize,
    /// NaN or infinite costs met (each counted as the worst cost).
    pub nonfinite_costs: usize,
    /// Coordinates confined at the bounds.
    pub boundary_hits: usize,
    /// Restarts applied ([`crate::Restart`]).
    pub restarts: usize,
    /// Why the run stopped.
    pub stop_reason: StopReason,
    /// Per-iteration record.
    pub history: History,
}

/// Minimises `cost` over `bounds` with a fresh swarm configured by `config`.
pub fn minimize<F>(cost: F, bounds: Bounds, config: Config) -> Result<Outcome, PsoError>
where
    F: Fn(&[f64]) -> f64 + Sync,
{
    let mut swarm = Swarm::new(bounds, config)?;
    run(&mut swarm, cost)
}

/// Minimises `cost(state, x)` where each rayon job owns a `state` made by `init`.
pub fn minimize_with<S, I, F>(
    init: I,
    cost: F,
    bounds: Bounds,
    config: Config,
) -> Result<Outcome, PsoError>
where
    I: Fn() -> S + Sync,
    F: Fn(&mut S, &[f64]) -> f64 + Sync,
{
    let mut swarm = Swarm::new(bounds, config)?;
    run_with(&mut swarm, init, cost)
}

/// Drives an existing swarm (e.g. warm-started, or already partly told) to its stop.
pub fn run<F>(swarm: &mut Swarm, cost: F) -> Result<Outcome, PsoError>
where
    F: Fn(&[f64]) -> f64 + Sync,
{
    run_with(swarm, || (), |_: &mut (), x: &[f64]| cost(x))
}

/// [`run`] with per-job scratch state.
pub fn run_with<S, I, F>(swarm: &mut Swarm, init: I, cost: F) -> Result<Outcome, PsoError>
where
    I: Fn() -> S + Sync,
    F: Fn(&mut S, &[f64]) -> f64 + Sync,
{
    let mut costs = vec![0.0; swarm.config().particles];
    let reason = loop {
        if let Some(r) = swarm.stop_reason() {
            break r;
        }
        evaluate_parallel_with(swarm.ask(), &mut costs, &init, &cost);
        if let Some(r) = swarm.tell(&costs)? {
            break r;
        }
    };
    Ok(Outcome {
        best_x: swarm.best_position().to_vec(),
        best_cost: swarm.best_cost(),
        iterations: swarm.iteration(),
        evaluations: swarm.evaluations(),
        nonfinite_costs: swarm.nonfinite_costs(),
        boundary_hits: swarm.boundary_hits(),
        restarts: swarm.restarts(),
        stop_reason: reason,
        history: swarm.take_history(),
    })
}

/// Evaluates `cost` at every row of `positions` in parallel, writing `costs[i]` for row i.
pub fn evaluate_parallel<F>(positions: Rows<'_>, costs: &mut [f64], cost: F)
where
    F: Fn(&[f64]) -> f64 + Sync,
{
    evaluate_parallel_with(positions, costs, &|| (), &|_: &mut (), x: &[f64]| cost(x));
}

fn evaluate_parallel_with<S, I, F>(positions: Rows<'_>, costs: &mut [f64], init: &I, cost: &F)
where
    I: Fn() -> S + Sync,
    F: Fn(&mut S, &[f64]) -> f64 + Sync,
{
    positions
        .as_flat()
        .par_chunks_exact(positions.dim())
        .zip(costs.par_iter_mut())
        .for_each_init(init, |state, (x, c)| *c = cost(state, x));
}
