//! How the swarm moves between two `tell`s (report eq. 4.2–4.3): neighbourhood bests, the
//! velocity and position update with confinement, and the restart rule.
//!
//! `v' = w(k)·v + c1·r1·(p − x) + c2·r2·(l − x)`, `|v'_j| ≤ vmax_j`, then `x ← x + v'`
//! (standard) or `x ← x + v` (printed), `l` the best personal best in the particle's
//! neighbourhood ([`crate::Topology`]). Random numbers, in this order: the random
//! topology's links (only after an iteration without improvement), r1 and r2 per particle
//! and coordinate, the `random` boundary rule's re-draws (d per particle that left, right
//! after that particle's move), then the restarted particles' positions and velocities.
//!
//! A new velocity below the smallest normal f64 (2.2e-308) is set to 0: a particle that
//! sits on its own attractor (every particle of a local topology whose personal best is its
//! neighbourhood's) would otherwise decay into subnormal numbers, whose arithmetic is
//! about 100× slower (measured: the ring's update cost doubled after 10⁵ iterations), and
//! such a velocity moves no coordinate larger than 1e-292.

use crate::handlers::confine_coordinate;
use crate::swarm::{draw_velocity, uniform};
use crate::topology::draw_random;
use crate::{Swarm, Topology, UpdateForm, confine_particle};

impl Swarm {
    /// Re-draws random links after an unsuccessful iteration and finds each particle's
    /// neighbourhood best (itself unless a neighbour's personal best is strictly lower).
    pub(crate) fn update_neighbourhood(&mut self, improved: bool) {
        let m = self.config.particles;
        match self.config.topology {
            Topology::Star => return,
            Topology::Random { k } => {
                if !improved {
                    let rng = &mut self.rng;
                    draw_random(m, k, &mut self.links, &mut || uniform(rng));
                }
                for (j, l) in self.lbest.iter_mut().enumerate() {
                    *l = j;
                }
                for (i, targets) in self.links.chunks_exact(k).enumerate() {
                    for &j in targets {
                        if self.pbest_cost[i] < self.pbest_cost[self.lbest[j]] {
                            self.lbest[j] = i;
                        }
                    }
                }
                return;
            }
            _ => {}
        }
        for i in 0..m {
            let mut best = i;
            for &j in &self.neighbours[i] {
                if self.pbest_cost[j] < self.pbest_cost[best] {
                    best = j;
                }
            }
            self.lbest[i] = best;
        }
    }

    /// Velocity and position update after iteration `k`.
    #[allow(clippy::needless_range_loop)] // i indexes x, v, pbest_x and lbest alike
    pub(crate) fn step(&mut self, k: usize) {
        let d = self.bounds.dim();
        let w = self.config.inertia.at(k, self.config.max_iters);
        let (c1, c2) = (self.config.c1, self.config.c2);
        let star = self.config.topology == Topology::Star;
        let printed = self.config.update == UpdateForm::Printed;
        let (rule, vh) = (self.config.boundary, self.vh);
        let m = self.config.particles;
        let per_particle = rule.per_particle();
        let Swarm {
            bounds,
            vmax,
            rng,
            x,
            v,
            x0,
            pbest_x,
            lbest,
            gbest,
            boundary_hits,
            ..
        } = self;
        let (lo, hi) = (bounds.lo(), bounds.hi());
        for i in 0..m {
            let a = if star { *gbest } else { lbest[i] } * d; // lbest: one per particle
            let row = i * d..(i + 1) * d;
            x0.copy_from_slice(&x[row.clone()]);
            let mut out = false;
            for j in 0..d {
                let idx = i * d + j;
                let r1 = uniform(rng);
                let r2 = uniform(rng);
                let (xi, v_old) = (x0[j], v[idx]);
                let mut v_new =
                    w * v_old + c1 * r1 * (pbest_x[idx] - xi) + c2 * r2 * (pbest_x[a + j] - xi);
                if let Some(vmax) = vmax {
                    v_new = v_new.clamp(-vmax[j], vmax[j]);
                }
                if v_new.abs() < f64::MIN_POSITIVE {
                    v_new = 0.0; // flush subnormals (see the module header)
                }
                let mut x_new = xi + if printed { v_old } else { v_new };
                if per_particle {
                    out |= !(x_new >= lo[j] && x_new <= hi[j]);
                } else if confine_coordinate(rule, vh, xi, &mut x_new, &mut v_new, lo[j], hi[j]) {
                    *boundary_hits += 1;
                }
                x[idx] = x_new;
                v[idx] = v_new;
            }
            if out {
                *boundary_hits += confine_particle(
                    rule,
                    vh,
                    x0,
                    &mut x[row.clone()],
                    &mut v[row],
                    lo,
                    hi,
                    &mut || uniform(rng),
                );
            }
        }
    }

    /// Counts stagnant iterations and, when the restart rule fires, re-draws the worst
    /// `⌈fraction·m⌉` particles (never the global best's) with fresh velocities and no
    /// personal best.
    pub(crate) fn apply_restart(&mut self, improved: bool) {
        let Some(r) = self.config.restart else {
            return;
        };
        if improved {
            self.stagnant = 0;
            return;
        }
        self.stagnant += 1;
        if self.stagnant < r.after {
            return;
        }
        self.stagnant = 0;
        self.restarts += 1;
        let (m, d) = (self.config.particles, self.bounds.dim());
        let n = ((r.fraction * m as f64).ceil() as usize).min(m.saturating_sub(1));
        let mut order: Vec<usize> = (0..m).filter(|&i| i != self.gbest).collect();
        // Worst personal best first; ties: the higher index first (a fixed rule).
        order.sort_by(|&a, &b| {
            self.pbest_cost[b]
                .total_cmp(&self.pbest_cost[a])
                .then(b.cmp(&a))
        });
        let mut chosen: Vec<usize> = order.into_iter().take(n).collect();
        chosen.sort_unstable();
        for i in chosen {
            let row = i * d..(i + 1) * d;
            for j in 0..d {
                self.x[i * d + j] =
                    self.bounds.lo()[j] + uniform(&mut self.rng) * self.bounds.range(j);
            }
            draw_velocity(
                self.config.velocity_init,
                &self.bounds,
                &self.x[row.clone()],
                &mut self.v[row.clone()],
                &mut self.rng,
            );
            if let Some(vmax) = &self.vmax {
                crate::swarm::clamp_velocities(&mut self.v[row.clone()], vmax);
            }
            self.pbest_cost[i] = f64::INFINITY;
            self.pbest_x[row.clone()].copy_from_slice(&self.x[row]);
        }
    }
}
