//! The ask–tell particle swarm (report §4.1, eq. 4.2–4.3).
//!
//! `ask()` returns the positions of the whole swarm; the caller evaluates them in any order,
//! on any number of threads, or one after another on a live simulation (the report's online
//! scheme), and hands one cost per particle to `tell(costs)`. `tell` then
//! 1. replaces each personal best whose cost strictly improved (a NaN or infinite cost counts
//!    as `+∞`, the worst, and is counted), then the global best (lowest index wins ties);
//! 2. appends an [`IterationRecord`] and checks the stopping rules (target, stall, budget);
//! 3. unless stopped: re-draws the random topology's links if the global best did not
//!    improve, finds each particle's neighbourhood best `l` (the global best `g` for the
//!    star), and moves every particle: for particle i, coordinate j, in that order, draws
//!    `r1` then `r2` from the ChaCha8 stream and applies
//!    `v' = w·v + c1·r1·(p − x) + c2·r2·(l − x)`, clamps `v'` to the velocity limit, moves
//!    `x ← x + v'` (standard) or `x ← x + v` (eq. 4.3 as printed), stores `v ← v'`; a
//!    particle that left the box is confined by the boundary and velocity rules
//!    ([`crate::confine_particle`]); finally applies the restart rule, if any.
//!
//! Every random number is drawn here, sequentially, never during evaluation: the trajectory
//! depends only on the seed and on the costs, not on how they were computed.

use rand_chacha::ChaCha8Rng;
use rand_core::{RngCore, SeedableRng};

use crate::topology::{draw_random, informants};
use crate::{
    Bounds, Config, History, IterationRecord, PsoError, Rows, Topology, VelocityHandler,
    VelocityInit,
};

/// Why a swarm stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StopReason {
    /// The iteration budget is spent.
    Budget,
    /// The global-best cost reached the target.
    Target,
    /// No improvement beyond the tolerance for the stall window.
    Stall,
}

impl std::fmt::Display for StopReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            StopReason::Budget => "iteration budget spent",
            StopReason::Target => "target cost reached",
            StopReason::Stall => "stalled",
        })
    }
}

/// Uniform f64 in [0, 1) from the top 53 bits of one `u64` draw (the swarm's every draw;
/// public so that callers drawing start positions use the same mapping).
pub fn uniform(rng: &mut ChaCha8Rng) -> f64 {
    (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64
}

/// A particle swarm between an `ask` and a `tell`.
#[derive(Debug, Clone)]
pub struct Swarm {
    pub(crate) bounds: Bounds,
    pub(crate) config: Config,
    pub(crate) vmax: Option<Vec<f64>>,
    pub(crate) vh: VelocityHandler,
    pub(crate) rng: ChaCha8Rng,
    pub(crate) x: Vec<f64>,
    pub(crate) v: Vec<f64>,
    pub(crate) x0: Vec<f64>,
    pub(crate) pbest_x: Vec<f64>,
    pub(crate) pbest_cost: Vec<f64>,
    pub(crate) gbest: usize,
    pub(crate) gbest_cost: f64,
    pub(crate) neighbours: Vec<Vec<usize>>,
    pub(crate) links: Vec<usize>,
    pub(crate) lbest: Vec<usize>,
    pub(crate) iteration: usize,
    pub(crate) evaluations: usize,
    pub(crate) nonfinite: usize,
    pub(crate) boundary_hits: usize,
    pub(crate) stall_ref: f64,
    pub(crate) stall_count: usize,
    pub(crate) stagnant: usize,
    pub(crate) restarts: usize,
    pub(crate) stopped: Option<StopReason>,
    pub(crate) history: History,
}

impl Swarm {
    /// A swarm with random initial positions, uniform in the bounds.
    pub fn new(bounds: Bounds, config: Config) -> Result<Self, PsoError> {
        Swarm::with_warm_start(bounds, config, &[] as &[Vec<f64>])
    }

    /// A swarm whose first particles start at `starts` (each inside the bounds); the rest
    /// start at random. The random stream is the same as without a warm start (positions
    /// are drawn for every particle, then overwritten), so only the started particles differ.
    pub fn with_warm_start<S: AsRef<[f64]>>(
        bounds: Bounds,
        config: Config,
        starts: &[S],
    ) -> Result<Self, PsoError> {
        config.validate()?;
        let (m, d) = (config.particles, bounds.dim());
        if starts.len() > m {
            return Err(PsoError::WarmStartTooMany {
                got: starts.len(),
                particles: m,
            });
        }
        for (i, s) in starts.iter().enumerate() {
            let s = s.as_ref();
            if s.len() != d {
                return Err(PsoError::WarmStartDimension {
                    particle: i,
                    got: s.len(),
                    expected: d,
                });
            }
            for (j, &value) in s.iter().enumerate() {
                let (lo, hi) = (bounds.lo()[j], bounds.hi()[j]);
                if !(value >= lo && value <= hi) {
                    return Err(PsoError::WarmStartOutOfBounds {
                        particle: i,
                        dim: j,
                        value,
                        lo,
                        hi,
                    });
                }
            }
        }
        let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
        let mut x = Vec::with_capacity(m * d);
        for _ in 0..m {
            for j in 0..d {
                x.push(bounds.lo()[j] + uniform(&mut rng) * bounds.range(j));
            }
        }
        for (i, s) in starts.iter().enumerate() {
            x[i * d..(i + 1) * d].copy_from_slice(s.as_ref());
        }
        let mut v = vec![0.0; m * d];
        for (xr, vr) in x.chunks_exact(d).zip(v.chunks_exact_mut(d)) {
            draw_velocity(config.velocity_init, &bounds, xr, vr, &mut rng);
        }
        let vmax: Option<Vec<f64>> = config
            .velocity_limit
            .map(|f| (0..d).map(|j| f * bounds.range(j)).collect());
        if let Some(vmax) = &vmax {
            clamp_velocities(&mut v, vmax);
        }
        let neighbours = config.topology.static_neighbours(m);
        let mut links = Vec::new();
        if let Topology::Random { k } = config.topology {
            draw_random(m, k, &mut links, &mut || uniform(&mut rng));
        }
        Ok(Swarm {
            pbest_x: x.clone(),
            pbest_cost: vec![f64::INFINITY; m],
            gbest: 0,
            gbest_cost: f64::INFINITY,
            lbest: (0..m).collect(),
            neighbours,
            links,
            iteration: 0,
            evaluations: 0,
            nonfinite: 0,
            boundary_hits: 0,
            stall_ref: f64::INFINITY,
            stall_count: 0,
            stagnant: 0,
            restarts: 0,
            stopped: None,
            history: History::default(),
            vh: config.effective_velocity_handler(),
            x0: vec![0.0; d],
            bounds,
            config,
            vmax,
            rng,
            x,
            v,
        })
    }

    /// The positions to evaluate next, one row per particle.
    pub fn ask(&self) -> Rows<'_> {
        Rows::new(&self.x, self.bounds.dim())
    }

    /// Takes one cost per particle (in `ask()` order), updates the bests, records the
    /// iteration, checks the stopping rules and, unless stopped, moves the swarm.
    /// Returns `Some(reason)` once the swarm has stopped.
    pub fn tell(&mut self, costs: &[f64]) -> Result<Option<StopReason>, PsoError> {
        if let Some(reason) = self.stopped {
            return Err(PsoError::Finished { reason });
        }
        let (m, d) = (self.config.particles, self.bounds.dim());
        if costs.len() != m {
            return Err(PsoError::CostCountMismatch {
                got: costs.len(),
                expected: m,
            });
        }
        let (mut sum, mut n_finite, mut it_best, mut bad) = (0.0, 0usize, f64::INFINITY, 0usize);
        for (i, &c) in costs.iter().enumerate() {
            let c = if c.is_finite() {
                sum += c;
                n_finite += 1;
                c
            } else {
                bad += 1;
                f64::INFINITY
            };
            it_best = it_best.min(c);
            if c < self.pbest_cost[i] {
                self.pbest_cost[i] = c;
                self.pbest_x[i * d..(i + 1) * d].copy_from_slice(&self.x[i * d..(i + 1) * d]);
            }
        }
        let before = self.gbest_cost;
        for (i, &c) in self.pbest_cost.iter().enumerate() {
            if c < self.gbest_cost {
                self.gbest_cost = c;
                self.gbest = i;
            }
        }
        let improved = self.gbest_cost < before;
        self.nonfinite += bad;
        self.evaluations += m;
        self.history.records.push(IterationRecord {
            iteration: self.iteration,
            best_cost: self.gbest_cost,
            iteration_best_cost: it_best,
            mean_cost: if n_finite > 0 {
                sum / n_finite as f64
            } else {
                f64::NAN
            },
            nonfinite: bad,
            best_x: self.best_position().to_vec(),
            positions: self.config.record_positions.then(|| self.x.clone()),
        });
        let k = self.iteration;
        self.iteration += 1;
        self.stopped = self.check_stop();
        if self.stopped.is_none() {
            self.update_neighbourhood(improved);
            self.step(k);
            self.apply_restart(improved);
        }
        Ok(self.stopped)
    }

    fn check_stop(&mut self) -> Option<StopReason> {
        if let Some(t) = self.config.target_cost
            && self.gbest_cost <= t
        {
            return Some(StopReason::Target);
        }
        if let Some(s) = self.config.stall {
            if self.stall_ref - self.gbest_cost > s.tolerance {
                self.stall_ref = self.gbest_cost;
                self.stall_count = 0;
            } else {
                self.stall_count += 1;
                if self.stall_count >= s.iterations {
                    return Some(StopReason::Stall);
                }
            }
        }
        (self.iteration >= self.config.max_iters).then_some(StopReason::Budget)
    }

    /// Current velocities, one row per particle.
    pub fn velocities(&self) -> Rows<'_> {
        Rows::new(&self.v, self.bounds.dim())
    }

    /// Personal-best positions, one row per particle.
    pub fn personal_best_positions(&self) -> Rows<'_> {
        Rows::new(&self.pbest_x, self.bounds.dim())
    }

    /// Personal-best costs (`+∞` before a particle's first finite cost).
    pub fn personal_best_costs(&self) -> &[f64] {
        &self.pbest_cost
    }

    /// Global-best position (particle 0's start before any finite cost was told).
    pub fn best_position(&self) -> &[f64] {
        let d = self.bounds.dim();
        &self.pbest_x[self.gbest * d..(self.gbest + 1) * d]
    }

    /// Global-best cost (`+∞` before any finite cost was told).
    pub fn best_cost(&self) -> f64 {
        self.gbest_cost
    }

    /// Iterations told so far.
    pub fn iteration(&self) -> usize {
        self.iteration
    }

    /// Cost evaluations told so far.
    pub fn evaluations(&self) -> usize {
        self.evaluations
    }

    /// NaN or infinite costs told so far (each counted as the worst cost).
    pub fn nonfinite_costs(&self) -> usize {
        self.nonfinite
    }

    /// Coordinates that left the box and were confined, so far.
    pub fn boundary_hits(&self) -> usize {
        self.boundary_hits
    }

    /// Why the swarm stopped, or `None` while it runs.
    pub fn stop_reason(&self) -> Option<StopReason> {
        self.stopped
    }

    /// The per-iteration history.
    pub fn history(&self) -> &History {
        &self.history
    }

    /// The configuration.
    pub fn config(&self) -> &Config {
        &self.config
    }

    /// The bounds.
    pub fn bounds(&self) -> &Bounds {
        &self.bounds
    }

    /// Velocity limit per dimension, if any.
    pub fn velocity_limit(&self) -> Option<&[f64]> {
        self.vmax.as_deref()
    }

    /// Restarts applied so far ([`crate::Restart`]).
    pub fn restarts(&self) -> usize {
        self.restarts
    }

    /// Neighbours of each particle (without itself) for the topology in use: empty lists
    /// for the star, the current informants for `random`.
    pub fn neighbours(&self) -> Vec<Vec<usize>> {
        match self.config.topology {
            Topology::Random { k } => informants(self.config.particles, k, &self.links),
            _ => self.neighbours.clone(),
        }
    }

    /// The particle whose personal best is particle `i`'s social attractor (the global best
    /// for the star), as of the last `tell`; `None` past the end.
    pub fn attractor(&self, i: usize) -> Option<usize> {
        match self.config.topology {
            Topology::Star => (i < self.lbest.len()).then_some(self.gbest),
            _ => self.lbest.get(i).copied(),
        }
    }

    /// Takes the history out, leaving an empty one.
    pub fn take_history(&mut self) -> History {
        std::mem::take(&mut self.history)
    }
}

/// Initial velocity of one particle at `x` (row), drawn per [`VelocityInit`].
pub(crate) fn draw_velocity(
    init: VelocityInit,
    bounds: &Bounds,
    x: &[f64],
    v: &mut [f64],
    rng: &mut ChaCha8Rng,
) {
    for (j, vj) in v.iter_mut().enumerate() {
        *vj = match init {
            VelocityInit::Zero => 0.0,
            VelocityInit::Uniform(f) => {
                let r = f * bounds.range(j);
                -r + 2.0 * r * uniform(rng)
            }
            VelocityInit::TowardsBounds => {
                let (a, b) = (bounds.lo()[j] - x[j], bounds.hi()[j] - x[j]);
                a + (b - a) * uniform(rng)
            }
            VelocityInit::Absolute { lo, hi } => lo + (hi - lo) * uniform(rng),
        };
    }
}

pub(crate) fn clamp_velocities(v: &mut [f64], vmax: &[f64]) {
    for (k, vk) in v.iter_mut().enumerate() {
        let m = vmax[k % vmax.len()];
        *vk = vk.clamp(-m, m);
    }
}
