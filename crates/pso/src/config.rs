//! Configuration of a swarm: coefficients of the velocity update (report eq. 4.2)
//!
//! `v ← w·v + c1·r1⊙(p − x) + c2·r2⊙(g − x)`, r1, r2 ~ U[0, 1) per coordinate,
//!
//! the position update (report eq. 4.3 as printed, `x ← x + v_old`, or the standard
//! `x ← x + v_new`), the velocity limit `|v_j| ≤ f·(hi_j − lo_j)`, the initial velocities,
//! the confinement rule, the neighbourhood topology, the restart rule, the seed and the
//! stopping rules. Named presets live in [`crate::Variant`]; [`Config::validate`] turns
//! every bad number into a typed error. Every type here is `serde`-serialisable with the
//! command line's kebab-case names, so a caller can keep a whole configuration in JSON.
//!
//! Restart on stagnation (off by default): when the global best has not strictly improved
//! for `after` consecutive iterations, the `⌈fraction·m⌉` particles with the worst personal
//! bests (never the global best's particle) are re-drawn uniformly in the box with fresh
//! initial velocities and forget their personal bests; the counter starts again.

use serde::{Deserialize, Serialize};

use crate::{Boundary, PsoError, Topology, VelocityHandler};

/// Inertia weight `w` of the velocity update.
///
/// A linear schedule is well formed when both ends are finite and in `[0, 1]` (w > 1 makes
/// the recurrence diverge for any c, Trelea 2003); it may decrease (Shi & Eberhart: 0.9 →
/// 0.4, the usual case) or increase.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Inertia {
    /// The same `w` at every iteration.
    Constant(f64),
    /// `w(k) = start + (end − start)·k/(n − 1)` for the move after 0-based iteration k of a
    /// budget of n iterations (Shi & Eberhart 1999: 0.9 → 0.4 over the run); the last move,
    /// after iteration n − 2, uses a `w` one step short of `end`.
    Linear {
        /// `w` for the first velocity update.
        start: f64,
        /// `w` for the last velocity update of the iteration budget.
        end: f64,
    },
}

impl Inertia {
    /// `w` for the velocity update that follows iteration `k` (0-based) of a budget of
    /// `max_iters` iterations; the linear schedule stays at `end` beyond the budget.
    pub fn at(self, k: usize, max_iters: usize) -> f64 {
        match self {
            Inertia::Constant(w) => w,
            Inertia::Linear { start, end } => {
                let t = if max_iters > 1 {
                    (k as f64 / (max_iters - 1) as f64).min(1.0)
                } else {
                    1.0
                };
                start + (end - start) * t
            }
        }
    }
}

/// Which velocity moves the particle (erratum 6 of the report).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum UpdateForm {
    /// `x(k+1) = x(k) + v(k+1)`: the canonical PSO (Shi & Eberhart 1998).
    Standard,
    /// `x(k+1) = x(k) + v(k)`: report eq. 4.3 as printed (the velocity before the update).
    Printed,
}

impl UpdateForm {
    /// Text saying which form ran, for tables and logs.
    pub fn describe(self) -> &'static str {
        match self {
            UpdateForm::Standard => "standard x <- x + v_new",
            UpdateForm::Printed => "as printed (eq. 4.3) x <- x + v_old",
        }
    }
}

/// How the initial velocities are drawn.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum VelocityInit {
    /// All zero.
    Zero,
    /// `v_j ~ U(−f·range_j, f·range_j)` with the given fraction `f`.
    Uniform(f64),
    /// `v_j ~ U(lo_j − x_j, hi_j − x_j)`: SPSO-2011's initialisation (Clerc 2012).
    TowardsBounds,
    /// `v_j ~ U(lo, hi)` in absolute units, whatever the box: pyswarms 1.3.0's
    /// `generate_velocity` draws U(0, 1) when no velocity clamp is set.
    Absolute {
        /// Lower end.
        lo: f64,
        /// Upper end (> lo).
        hi: f64,
    },
}

impl VelocityInit {
    /// Name on the command line and in JSON (`zero`, `uniform:F`, `towards-bounds`,
    /// `absolute:LO:HI`).
    pub fn name(self) -> String {
        match self {
            VelocityInit::Zero => "zero".into(),
            VelocityInit::Uniform(f) => format!("uniform:{f}"),
            VelocityInit::TowardsBounds => "towards-bounds".into(),
            VelocityInit::Absolute { lo, hi } => format!("absolute:{lo}:{hi}"),
        }
    }
}

impl std::str::FromStr for VelocityInit {
    type Err = PsoError;
    fn from_str(s: &str) -> Result<Self, PsoError> {
        let unknown = || PsoError::UnknownName {
            what: "velocity initialisation",
            name: s.to_string(),
            expected: "zero, towards-bounds, uniform:F (fraction of the range), absolute:LO:HI",
        };
        let parts: Vec<&str> = s.split(':').collect();
        let num = |t: &str| t.parse::<f64>().map_err(|_| unknown());
        let v = match parts.as_slice() {
            ["zero"] => VelocityInit::Zero,
            ["towards-bounds"] => VelocityInit::TowardsBounds,
            ["uniform", f] => VelocityInit::Uniform(num(f)?),
            ["absolute", lo, hi] => VelocityInit::Absolute {
                lo: num(lo)?,
                hi: num(hi)?,
            },
            _ => return Err(unknown()),
        };
        v.validate()?;
        Ok(v)
    }
}

impl VelocityInit {
    fn validate(self) -> Result<(), PsoError> {
        match self {
            VelocityInit::Uniform(f) => non_negative("velocity_init", f),
            VelocityInit::Absolute { lo, hi } => {
                finite("velocity_init.lo", lo, "a finite number")?;
                if hi.is_finite() && hi > lo {
                    Ok(())
                } else {
                    Err(PsoError::InvalidParameter {
                        name: "velocity_init.hi",
                        value: hi,
                        expected: "a finite number above velocity_init.lo",
                    })
                }
            }
            _ => Ok(()),
        }
    }
}

/// Re-seed part of the swarm after `after` iterations without improvement of the global
/// best (see the module header).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Restart {
    /// Iterations without strict improvement that trigger a restart (≥ 1).
    pub after: usize,
    /// Share of the swarm re-drawn, 0 < fraction ≤ 1 (the global best's particle is kept).
    pub fraction: f64,
}

impl Restart {
    /// Restart half the swarm after `after` stagnant iterations.
    pub fn after(after: usize) -> Self {
        Restart {
            after,
            fraction: 0.5,
        }
    }
}

/// Stop when the global best has not improved by more than `tolerance` (absolute) for
/// `iterations` consecutive iterations.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Stall {
    /// Number of iterations without improvement that stops the run (≥ 1).
    pub iterations: usize,
    /// Improvement of the global-best cost that counts as progress (≥ 0).
    pub tolerance: f64,
}

/// Everything a [`crate::Swarm`] needs besides its bounds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Config {
    /// Swarm size m (report Table 4.1: 100).
    pub particles: usize,
    /// Inertia weight schedule.
    pub inertia: Inertia,
    /// Cognitive coefficient c1 (pull to the particle's own best).
    pub c1: f64,
    /// Social coefficient c2 (pull to the swarm's best).
    pub c2: f64,
    /// Position update form.
    pub update: UpdateForm,
    /// Confinement rule at the bounds.
    pub boundary: Boundary,
    /// Velocity rule for coordinates that left the box (`None`: the boundary rule's own,
    /// [`Boundary::default_velocity_handler`]).
    pub velocity_handler: Option<VelocityHandler>,
    /// Neighbourhood topology of the social term.
    pub topology: Topology,
    /// Restart part of the swarm on stagnation (`None`: never).
    pub restart: Option<Restart>,
    /// Velocity limit as a fraction of each dimension's range (`None`: unlimited).
    pub velocity_limit: Option<f64>,
    /// Initial velocities.
    pub velocity_init: VelocityInit,
    /// Seed of the ChaCha8 stream that draws every random number.
    pub seed: u64,
    /// Iteration budget n (report Table 4.1: 50); one iteration = one `tell`.
    pub max_iters: usize,
    /// Stop as soon as the global-best cost is ≤ this.
    pub target_cost: Option<f64>,
    /// Stop after a stall.
    pub stall: Option<Stall>,
    /// Keep every particle's position of every iteration in the history (report Fig. 4.4).
    pub record_positions: bool,
}

fn finite(name: &'static str, value: f64, expected: &'static str) -> Result<(), PsoError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(PsoError::InvalidParameter {
            name,
            value,
            expected,
        })
    }
}

fn non_negative(name: &'static str, value: f64) -> Result<(), PsoError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(PsoError::InvalidParameter {
            name,
            value,
            expected: "a finite number >= 0",
        })
    }
}

impl Config {
    /// Checks every field; the error names the field and the valid range.
    pub fn validate(&self) -> Result<(), PsoError> {
        if self.particles == 0 {
            return Err(PsoError::ZeroParticles);
        }
        match self.inertia {
            Inertia::Constant(w) => finite("inertia", w, "a finite number")?,
            Inertia::Linear { start, end } => {
                for (name, w) in [("inertia.start", start), ("inertia.end", end)] {
                    if !(w.is_finite() && (0.0..=1.0).contains(&w)) {
                        return Err(PsoError::InvalidParameter {
                            name,
                            value: w,
                            expected: "a finite inertia weight in [0, 1] (e.g. 0.9 -> 0.4)",
                        });
                    }
                }
            }
        }
        non_negative("c1", self.c1)?;
        non_negative("c2", self.c2)?;
        if let Some(f) = self.velocity_limit
            && !(f.is_finite() && f > 0.0)
        {
            return Err(PsoError::InvalidParameter {
                name: "velocity_limit",
                value: f,
                expected: "a finite fraction of the range > 0 (or no limit)",
            });
        }
        self.velocity_init.validate()?;
        if let Some(h) = self.velocity_handler {
            h.validate()?;
        }
        self.topology.validate(self.particles)?;
        if let Some(r) = self.restart {
            if r.after == 0 {
                return Err(PsoError::InvalidParameter {
                    name: "restart.after",
                    value: 0.0,
                    expected: "at least 1 iteration without improvement",
                });
            }
            if !(r.fraction.is_finite() && r.fraction > 0.0 && r.fraction <= 1.0) {
                return Err(PsoError::InvalidParameter {
                    name: "restart.fraction",
                    value: r.fraction,
                    expected: "a share of the swarm in (0, 1]",
                });
            }
        }
        if self.max_iters == 0 {
            return Err(PsoError::InvalidParameter {
                name: "max_iters",
                value: 0.0,
                expected: "at least 1 iteration",
            });
        }
        if let Some(t) = self.target_cost {
            finite("target_cost", t, "a finite number (or no target)")?;
        }
        if let Some(s) = self.stall {
            if s.iterations == 0 {
                return Err(PsoError::InvalidParameter {
                    name: "stall.iterations",
                    value: 0.0,
                    expected: "at least 1 iteration",
                });
            }
            non_negative("stall.tolerance", s.tolerance)?;
        }
        Ok(())
    }

    /// The same configuration with another seed.
    pub fn with_seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// The same configuration with another swarm size.
    pub fn with_particles(mut self, particles: usize) -> Self {
        self.particles = particles;
        self
    }

    /// The velocity rule that runs: the chosen one or the boundary rule's own.
    pub fn effective_velocity_handler(&self) -> VelocityHandler {
        self.velocity_handler
            .unwrap_or_else(|| self.boundary.default_velocity_handler())
    }

    /// The same configuration with another iteration budget.
    pub fn with_max_iters(mut self, max_iters: usize) -> Self {
        self.max_iters = max_iters;
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn linear_inertia_runs_from_start_to_end() {
        // Shi & Eberhart (1999): 0.9 at the first move, 0.4 at the last of the budget.
        let w = Inertia::Linear {
            start: 0.9,
            end: 0.4,
        };
        assert_relative_eq!(w.at(0, 11), 0.9);
        assert_relative_eq!(w.at(5, 11), 0.65, epsilon = 1e-15);
        assert_relative_eq!(w.at(10, 11), 0.4, epsilon = 1e-15);
        assert_relative_eq!(w.at(50, 11), 0.4, epsilon = 1e-15);
        assert_relative_eq!(w.at(0, 1), 0.4);
    }
}
