//! Named parameter sets of the velocity update (report eq. 4.2) with their sources.
//!
//! | variant | w | c1 = c2 | v limit | update | bounds | source |
//! |---|---|---|---|---|---|---|
//! | `report` | 1 | 2 | none | as printed (eq. 4.3) | clip | report §4.1, Table 4.1 |
//! | `kennedy-eberhart` | 1 | 2 | 0.2·range | standard | clip | Kennedy & Eberhart 1995; Vmax per Eberhart & Shi 2001 |
//! | `shi-eberhart` | 0.9 → 0.4 | 2 | 0.5·range (Vmax = Xmax) | standard | clip | Shi & Eberhart 1999 |
//! | `constriction` | 0.7298 | 1.49618 | none | standard | clip | Clerc & Kennedy 2002 |
//! | `spso2011` | 1/(2 ln 2) | 0.5 + ln 2 | none | standard | clip, v ← −0.5 v | Clerc 2012 (SPSO-2011) |
//! | `pyswarms` | 0.7298 | 1.49618 | none | standard | periodic, v0 ~ U(0, 1) | pyswarms 1.3.0 defaults |
//! | `periodic-restart` | 0.7298 | 1.49618 | none | standard | periodic, restart after 100 | issue 12 |
//!
//! The `spso2011` preset takes SPSO-2011's constants, swarm size (40), initial velocities and
//! confinement, but keeps this crate's global-best topology and per-coordinate random
//! factors (SPSO-2011 proper uses an adaptive random topology and samples a hypersphere), as
//! argmin's `ParticleSwarm` does.
//!
//! ## References
//! - J. Kennedy, R. Eberhart, "Particle swarm optimization", Proc. ICNN'95, vol. 4,
//!   pp. 1942–1948, 1995. doi:10.1109/ICNN.1995.488968
//! - R. C. Eberhart, Y. Shi, "Particle swarm optimization: developments, applications and
//!   resources", Proc. CEC 2001, pp. 81–86. doi:10.1109/CEC.2001.934374 (Vmax "about
//!   10–20 % of the dynamic range").
//! - Y. Shi, R. C. Eberhart, "Empirical study of particle swarm optimization", Proc. CEC 1999,
//!   pp. 1945–1950. doi:10.1109/CEC.1999.785511 (w 0.9 → 0.4, c = 2, Vmax = Xmax).
//! - M. Clerc, J. Kennedy, "The particle swarm — explosion, stability, and convergence in a
//!   multidimensional complex space", IEEE TEC 6(1), pp. 58–73, 2002. doi:10.1109/4235.985692
//!   (χ = 0.7298, c = 2.05·χ = 1.49618).
//! - M. Clerc, "Standard Particle Swarm Optimisation", 2012, hal-00764996; M. Zambrano-
//!   Bigiarini, M. Clerc, R. Rojas, "Standard Particle Swarm Optimisation 2011 at CEC-2013",
//!   Proc. CEC 2013, pp. 2337–2344. doi:10.1109/CEC.2013.6557848

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::{Boundary, Config, Inertia, PsoError, Restart, Topology, UpdateForm, VelocityInit};

/// A named parameter set.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Variant {
    /// The report's: w = 1, c1 = c2 = 2, m = 100, n = 50, clip, eq. 4.3 as printed, no limit.
    Report,
    /// Kennedy–Eberhart (1995): w = 1, c = 2 with a velocity limit of 0.2 of the range.
    KennedyEberhart,
    /// Shi–Eberhart (1999): w linearly 0.9 → 0.4, c = 2, Vmax = Xmax.
    ShiEberhart,
    /// Clerc–Kennedy (2002) constriction: w = 0.7298, c = 1.49618.
    Constriction,
    /// SPSO-2011 constants: w = 1/(2 ln 2), c = 0.5 + ln 2, 40 particles, v ← −0.5 v at a bound.
    Spso2011,
    /// pyswarms 1.3.0's `GlobalBestPSO` defaults with the constriction constants: periodic
    /// bounds, velocities U(0, 1) at the start, no clamp, star topology.
    Pyswarms,
    /// Constriction constants with the periodic boundary and a restart of the worse half of
    /// the swarm after 100 iterations without improvement (this crate's; issue 12).
    PeriodicRestart,
}

impl Variant {
    /// Every preset, in the order of the table above.
    pub const ALL: [Variant; 7] = [
        Variant::Report,
        Variant::KennedyEberhart,
        Variant::ShiEberhart,
        Variant::Constriction,
        Variant::Spso2011,
        Variant::Pyswarms,
        Variant::PeriodicRestart,
    ];

    /// Command-line name (`report`, `kennedy-eberhart`, …).
    pub fn name(self) -> &'static str {
        match self {
            Variant::Report => "report",
            Variant::KennedyEberhart => "kennedy-eberhart",
            Variant::ShiEberhart => "shi-eberhart",
            Variant::Constriction => "constriction",
            Variant::Spso2011 => "spso2011",
            Variant::Pyswarms => "pyswarms",
            Variant::PeriodicRestart => "periodic-restart",
        }
    }

    /// Where the numbers come from.
    pub fn source(self) -> &'static str {
        match self {
            Variant::Report => "design report §4.1, Table 4.1, eq. 4.2-4.3 (as printed)",
            Variant::KennedyEberhart => {
                "Kennedy & Eberhart 1995, doi:10.1109/ICNN.1995.488968; Vmax 0.2 of the range \
                 per Eberhart & Shi 2001, doi:10.1109/CEC.2001.934374"
            }
            Variant::ShiEberhart => "Shi & Eberhart 1999, doi:10.1109/CEC.1999.785511",
            Variant::Constriction => "Clerc & Kennedy 2002, doi:10.1109/4235.985692",
            Variant::Spso2011 => {
                "Clerc 2012, hal-00764996; Zambrano-Bigiarini et al. 2013, \
                 doi:10.1109/CEC.2013.6557848"
            }
            Variant::Pyswarms => {
                "pyswarms 1.3.0 GlobalBestPSO defaults (single/global_best.py, \
                 backend/generators.py, backend/handlers.py) with Clerc & Kennedy 2002 constants"
            }
            Variant::PeriodicRestart => {
                "Clerc & Kennedy 2002 constants, pyswarms' periodic boundary, restart on \
                 stagnation (biped-pso, docs/pso.md)"
            }
        }
    }

    /// The preset's configuration (seed 0; change it with [`Config::with_seed`]).
    pub fn config(self) -> Config {
        let standard = Config {
            particles: 40,
            inertia: Inertia::Constant(1.0),
            c1: 2.0,
            c2: 2.0,
            update: UpdateForm::Standard,
            boundary: Boundary::Clip,
            velocity_handler: None,
            topology: Topology::Star,
            restart: None,
            velocity_limit: None,
            velocity_init: VelocityInit::Zero,
            seed: 0,
            max_iters: 1000,
            target_cost: None,
            stall: None,
            record_positions: false,
        };
        match self {
            // Table 4.1: D = 12 (from the problem), m = 100, n = 50, w = 1, c1 = c2 = 2;
            // "random initial positions" (velocities unstated: zero).
            Variant::Report => Config {
                particles: 100,
                max_iters: 50,
                update: UpdateForm::Printed,
                ..standard
            },
            Variant::KennedyEberhart => Config {
                velocity_limit: Some(0.2),
                velocity_init: VelocityInit::Uniform(0.2),
                ..standard
            },
            Variant::ShiEberhart => Config {
                inertia: Inertia::Linear {
                    start: 0.9,
                    end: 0.4,
                },
                velocity_limit: Some(0.5),
                velocity_init: VelocityInit::Uniform(0.5),
                ..standard
            },
            Variant::Constriction => Config {
                inertia: Inertia::Constant(0.7298),
                c1: 1.49618,
                c2: 1.49618,
                ..standard
            },
            Variant::Spso2011 => {
                let ln2 = std::f64::consts::LN_2;
                Config {
                    inertia: Inertia::Constant(1.0 / (2.0 * ln2)),
                    c1: 0.5 + ln2,
                    c2: 0.5 + ln2,
                    boundary: Boundary::ClipResetVelocity,
                    velocity_init: VelocityInit::TowardsBounds,
                    ..standard
                }
            }
            // pyswarms: bh_strategy "periodic", vh_strategy "unmodified", velocity_clamp
            // None, generate_velocity U(0, 1); bests updated synchronously after each
            // evaluation of the whole swarm, as here.
            Variant::Pyswarms => Config {
                inertia: Inertia::Constant(0.7298),
                c1: 1.49618,
                c2: 1.49618,
                boundary: Boundary::Periodic,
                velocity_init: VelocityInit::Absolute { lo: 0.0, hi: 1.0 },
                ..standard
            },
            Variant::PeriodicRestart => Config {
                inertia: Inertia::Constant(0.7298),
                c1: 1.49618,
                c2: 1.49618,
                boundary: Boundary::Periodic,
                restart: Some(Restart::after(100)),
                ..standard
            },
        }
    }
}

impl fmt::Display for Variant {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Variant {
    type Err = PsoError;
    fn from_str(s: &str) -> Result<Self, PsoError> {
        Variant::ALL
            .into_iter()
            .find(|v| v.name() == s)
            .ok_or_else(|| PsoError::UnknownVariant {
                name: s.to_string(),
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn presets_carry_their_published_constants() {
        // Report Table 4.1.
        let r = Variant::Report.config();
        assert_eq!((r.particles, r.max_iters), (100, 50));
        assert_eq!((r.inertia, r.c1, r.c2), (Inertia::Constant(1.0), 2.0, 2.0));
        assert_eq!(
            (r.update, r.boundary, r.velocity_limit),
            (UpdateForm::Printed, Boundary::Clip, None)
        );
        // Clerc & Kennedy (2002): χ = 2/|2 − φ − √(φ² − 4φ)| with φ = 4.1, c = χ·φ/2.
        let phi: f64 = 4.1;
        let chi = 2.0 / (2.0 - phi - (phi * phi - 4.0 * phi).sqrt()).abs();
        let c = Variant::Constriction.config();
        assert_eq!(c.inertia, Inertia::Constant(0.7298));
        assert_relative_eq!(chi, 0.7298, epsilon = 5e-5);
        assert_relative_eq!(c.c1, chi * phi / 2.0, epsilon = 5e-5);
        // SPSO-2011: w = 1/(2 ln 2) ≈ 0.721, c = 0.5 + ln 2 ≈ 1.193 (Clerc 2012).
        let s = Variant::Spso2011.config();
        assert_eq!(s.particles, 40);
        match s.inertia {
            Inertia::Constant(w) => assert_relative_eq!(w, 0.7213475, epsilon = 1e-7),
            other => panic!("unexpected inertia {other:?}"),
        }
        assert_relative_eq!(s.c1, 1.1931472, epsilon = 1e-7);
        for v in Variant::ALL {
            v.config().validate().expect("every preset is valid");
            assert_eq!(v.name().parse::<Variant>(), Ok(v));
        }
        assert!(matches!(
            "pso".parse::<Variant>(),
            Err(PsoError::UnknownVariant { .. })
        ));
    }
}
