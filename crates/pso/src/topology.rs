//! Neighbourhood topologies: which personal bests a particle's social term `c2·r2·(l − x)`
//! pulls towards (`l` = best personal best among the particle and its neighbours).
//!
//! - `star`: every particle sees every other; `l` is the global best (the gbest PSO of
//!   Kennedy & Eberhart 1995, pyswarms' `GlobalBestPSO`).
//! - `ring:K`: particle i sees the K nearest indices on a ring, `i+1, i−1, i+2, i−2, …`
//!   (K = 2: the classic lbest ring; Kennedy & Mendes, "Population structure and particle
//!   swarm performance", CEC 2002, doi:10.1109/CEC.2002.1004493). 1 ≤ K < m. (pyswarms'
//!   `Ring` picks the K nearest particles *in space* each iteration, a different rule.)
//! - `von-neumann`: the particles on an `r × c` torus grid (r the largest divisor of m with
//!   r ≤ √m), each seeing its four grid neighbours north, south, east, west (Kennedy &
//!   Mendes 2002).
//! - `random:K`: SPSO-2011's adaptive random topology (Clerc, "Standard Particle Swarm
//!   Optimisation", 2012, hal-00764996, §2.1): at the start and after every iteration in
//!   which the global best did not improve, each particle informs itself and K particles
//!   chosen at random (with repetition); K = 3 in SPSO-2011. Particle j's neighbours are
//!   the particles that inform it.
//!
//! The random links are drawn from the swarm's one stream, inside `tell`, so they depend
//! only on the seed and the costs (thread-count independent like everything else). They
//! are kept as a flat list of `m·k` targets; the neighbourhood best of j is the best of j
//! and every i with a link i → j (ties: j, then the lowest informer).

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use crate::PsoError;

/// A neighbourhood topology.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Topology {
    /// Global best: everyone sees everyone.
    #[default]
    Star,
    /// Index ring with `k` neighbours (1 ≤ k < m).
    Ring {
        /// Number of neighbours besides the particle itself.
        k: usize,
    },
    /// Von Neumann grid (four neighbours on a torus).
    VonNeumann,
    /// SPSO-2011 adaptive random topology, each particle informing `k` others.
    Random {
        /// Particles each particle informs per re-draw (SPSO-2011: 3).
        k: usize,
    },
}

impl Topology {
    /// Name on the command line and in JSON (`star`, `ring:2`, `von-neumann`, `random:3`).
    pub fn name(self) -> String {
        match self {
            Topology::Star => "star".into(),
            Topology::Ring { k } => format!("ring:{k}"),
            Topology::VonNeumann => "von-neumann".into(),
            Topology::Random { k } => format!("random:{k}"),
        }
    }

    /// Checks `k` against the swarm size `m`.
    pub fn validate(self, m: usize) -> Result<(), PsoError> {
        match self {
            Topology::Ring { k } if k == 0 || k >= m => Err(PsoError::TopologySize {
                topology: self.name(),
                particles: m,
                expected: "1 <= k < number of particles",
            }),
            Topology::Random { k: 0 } => Err(PsoError::TopologySize {
                topology: self.name(),
                particles: m,
                expected: "k >= 1",
            }),
            _ => Ok(()),
        }
    }

    /// The fixed neighbour lists (without the particle itself) of a static topology; empty
    /// lists for `star` (handled as the global best) and `random` (drawn by [`draw_random`]).
    pub fn static_neighbours(self, m: usize) -> Vec<Vec<usize>> {
        match self {
            Topology::Star | Topology::Random { .. } => vec![Vec::new(); m],
            Topology::Ring { k } => (0..m)
                .map(|i| {
                    (0..k.min(m.saturating_sub(1)))
                        .map(|n| {
                            let step = n / 2 + 1;
                            if n % 2 == 0 {
                                (i + step) % m
                            } else {
                                (i + m - step % m) % m
                            }
                        })
                        .collect()
                })
                .collect(),
            Topology::VonNeumann => {
                let (r, c) = grid(m);
                (0..m)
                    .map(|i| {
                        let (row, col) = (i / c, i % c);
                        let mut n = Vec::with_capacity(4);
                        for (rr, cc) in [
                            ((row + r - 1) % r, col),
                            ((row + 1) % r, col),
                            (row, (col + 1) % c),
                            (row, (col + c - 1) % c),
                        ] {
                            let j = rr * c + cc;
                            if j != i && !n.contains(&j) {
                                n.push(j);
                            }
                        }
                        n
                    })
                    .collect()
            }
        }
    }
}

/// Rows × columns of the Von Neumann grid for `m` particles: the largest divisor r ≤ √m.
pub fn grid(m: usize) -> (usize, usize) {
    let r = (1..=m.max(1))
        .take_while(|r| r * r <= m)
        .filter(|r| m.is_multiple_of(*r))
        .last()
        .unwrap_or(1);
    (r, m.max(1) / r)
}

/// SPSO-2011 links: for informer i = 0..m, k times, draws j = ⌊u·m⌋ ("i informs j"),
/// into `targets[i·k + n]`. `uniform` gives U[0, 1).
pub fn draw_random(
    m: usize,
    k: usize,
    targets: &mut Vec<usize>,
    uniform: &mut impl FnMut() -> f64,
) {
    targets.clear();
    for _ in 0..m * k {
        targets.push(((uniform() * m as f64) as usize).min(m - 1));
    }
}

/// The neighbour lists (informants of each particle, without itself, each once, in
/// informer order) of random links drawn by [`draw_random`].
pub fn informants(m: usize, k: usize, targets: &[usize]) -> Vec<Vec<usize>> {
    let mut n = vec![Vec::new(); m];
    for (link, &j) in targets.iter().enumerate() {
        let i = link / k.max(1);
        if j != i && !n[j].contains(&i) {
            n[j].push(i);
        }
    }
    n
}

impl fmt::Display for Topology {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.name())
    }
}

impl FromStr for Topology {
    type Err = PsoError;
    /// `star`, `ring` (k = 2), `ring:K`, `von-neumann`, `random` (k = 3), `random:K`.
    fn from_str(s: &str) -> Result<Self, PsoError> {
        let unknown = || PsoError::UnknownName {
            what: "topology",
            name: s.to_string(),
            expected: "star, ring, ring:K, von-neumann, random, random:K (K a whole number >= 1)",
        };
        let (head, k) = match s.split_once(':') {
            Some((h, t)) => (h, Some(t.parse::<usize>().map_err(|_| unknown())?)),
            None => (s, None),
        };
        match (head, k) {
            ("star", None) => Ok(Topology::Star),
            ("von-neumann", None) => Ok(Topology::VonNeumann),
            ("ring", k) => Ok(Topology::Ring { k: k.unwrap_or(2) }),
            ("random", k) => Ok(Topology::Random { k: k.unwrap_or(3) }),
            _ => Err(unknown()),
        }
    }
}
