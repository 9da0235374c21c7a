//! Designs of experiments on the unit cube [0, 1)^d: the full grid, the Sobol sequence and
//! Latin hypercube sampling. Each is a pure function of its inputs (and seed), so the variant
//! list of a sweep is a pure function of its spec.
//!
//! * **Sobol** (Sobol 1967; direction numbers of Joe & Kuo 2008, `new-joe-kuo-6.21201`, the
//!   first 21 dimensions), generated in Gray-code order (Antonov & Saleev 1979), 32-bit. With a
//!   seed, each dimension is XOR-ed with one random 32-bit word (a random digital shift, Owen
//!   2003 §3): the shifted sequence keeps the net property (each of the first 2^m points lies
//!   in its own interval [k/2^m, (k+1)/2^m) of every coordinate) but loses the corner point 0.
//! * **Latin hypercube** (McKay, Beckman & Conover 1979): for each dimension a random
//!   permutation of the n strata and a uniform position inside the stratum, so each stratum of
//!   each coordinate holds exactly one point.
//! * **Grid**: every combination of the levels, the first parameter varying slowest.

use rand_chacha::ChaCha8Rng;
use rand_core::{RngCore, SeedableRng};

/// Joe–Kuo primitive polynomials and initial direction numbers for dimensions 2…21:
/// (degree s, coefficients a, m_1 … m_s). Dimension 1 is the van der Corput sequence.
const JOE_KUO: [(u32, u32, &[u32]); 20] = [
    (1, 0, &[1]),
    (2, 1, &[1, 3]),
    (3, 1, &[1, 3, 1]),
    (3, 2, &[1, 1, 1]),
    (4, 1, &[1, 1, 3, 3]),
    (4, 4, &[1, 3, 5, 13]),
    (5, 2, &[1, 1, 5, 5, 17]),
    (5, 4, &[1, 1, 5, 5, 5]),
    (5, 7, &[1, 1, 7, 11, 19]),
    (5, 11, &[1, 1, 5, 1, 1]),
    (5, 13, &[1, 1, 1, 3, 11]),
    (5, 14, &[1, 3, 5, 5, 31]),
    (6, 1, &[1, 3, 3, 9, 7, 49]),
    (6, 13, &[1, 1, 1, 15, 21, 21]),
    (6, 16, &[1, 3, 1, 13, 27, 49]),
    (6, 19, &[1, 1, 1, 15, 7, 5]),
    (6, 22, &[1, 3, 1, 15, 13, 25]),
    (6, 25, &[1, 1, 5, 5, 19, 61]),
    (7, 1, &[1, 3, 7, 11, 23, 15, 103]),
    (7, 4, &[1, 3, 7, 13, 13, 15, 69]),
];

/// Largest dimension the Sobol generator supports.
pub const SOBOL_MAX_DIMS: usize = JOE_KUO.len() + 1;

const BITS: usize = 32;

/// Direction numbers V_1 … V_32 of dimension `dim` (0-based), scaled to 32 bits.
fn directions(dim: usize) -> [u32; BITS] {
    let mut v = [0u32; BITS];
    if dim == 0 {
        for (k, x) in v.iter_mut().enumerate() {
            *x = 1u32 << (BITS - 1 - k);
        }
        return v;
    }
    let (s, a, m) = JOE_KUO[dim - 1];
    let s = s as usize;
    for k in 0..BITS {
        v[k] = if k < s {
            m[k] << (BITS - 1 - k)
        } else {
            let mut x = v[k - s] ^ (v[k - s] >> s);
            for i in 1..s {
                if (a >> (s - 1 - i)) & 1 == 1 {
                    x ^= v[k - i];
                }
            }
            x
        };
    }
    v
}

/// The first `n` points of the `d`-dimensional Sobol sequence; `shift_seed`: a random digital
/// shift (module header). `d` ≤ [`SOBOL_MAX_DIMS`] and `n` ≤ 2^32 (the caller checks).
pub fn sobol(d: usize, n: usize, shift_seed: Option<u64>) -> Vec<Vec<f64>> {
    SobolPoints::new(d, n, shift_seed).collect()
}

/// The points of [`sobol`] one at a time, from O(d) state (the Gray-code recurrence), so a
/// sweep of 10⁶ variants never holds its design.
#[derive(Debug, Clone)]
pub struct SobolPoints {
    dirs: Vec<[u32; BITS]>,
    shift: Vec<u32>,
    x: Vec<u32>,
    next: usize,
    n: usize,
}

impl SobolPoints {
    /// The first `n` points in `d` dimensions, shifted by `shift_seed` (as [`sobol`]).
    pub fn new(d: usize, n: usize, shift_seed: Option<u64>) -> Self {
        let shift: Vec<u32> = match shift_seed {
            Some(seed) => {
                let mut rng = ChaCha8Rng::seed_from_u64(seed);
                (0..d).map(|_| rng.next_u32()).collect()
            }
            None => vec![0; d],
        };
        SobolPoints {
            dirs: (0..d).map(directions).collect(),
            shift,
            x: vec![0; d],
            next: 0,
            n,
        }
    }
}

impl Iterator for SobolPoints {
    type Item = Vec<f64>;

    fn next(&mut self) -> Option<Vec<f64>> {
        let i = self.next;
        if i >= self.n {
            return None;
        }
        if i > 0 {
            // Gray code: flip the direction of the lowest zero bit of i − 1.
            let c = (!(i - 1)).trailing_zeros() as usize;
            for (xj, dj) in self.x.iter_mut().zip(&self.dirs) {
                *xj ^= dj[c.min(BITS - 1)];
            }
        }
        self.next += 1;
        Some(
            self.x
                .iter()
                .zip(&self.shift)
                .map(|(&xj, &sj)| f64::from(xj ^ sj) / 4_294_967_296.0)
                .collect(),
        )
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        let left = self.n.saturating_sub(self.next);
        (left, Some(left))
    }
}

/// `n` Latin hypercube points in `d` dimensions from `seed` (module header).
pub fn latin_hypercube(d: usize, n: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut out = vec![vec![0.0; d]; n];
    let mut perm: Vec<usize> = (0..n).collect();
    for j in 0..d {
        // Fisher–Yates with unbiased bounded draws (rejection), then a jitter per point.
        for i in (1..n).rev() {
            let k = bounded(&mut rng, i as u64 + 1) as usize;
            perm.swap(i, k);
        }
        for (i, row) in out.iter_mut().enumerate() {
            let u = (f64::from(rng.next_u32()) + 0.5) / 4_294_967_296.0;
            row[j] = (perm[i] as f64 + u) / n as f64;
        }
    }
    out
}

/// A uniform integer in [0, n) by rejection (no modulo bias).
fn bounded(rng: &mut ChaCha8Rng, n: u64) -> u64 {
    let zone = u64::MAX - (u64::MAX % n);
    loop {
        let r = rng.next_u64();
        if r < zone {
            return r % n;
        }
    }
}

/// Index tuples of the full grid with `levels[k]` levels per dimension, the first varying
/// slowest; `None` if the count overflows `usize`.
pub fn grid(levels: &[usize]) -> Option<Vec<Vec<usize>>> {
    let n = grid_count(levels)?;
    Some((0..n).map(|i| grid_point(levels, i)).collect())
}

/// Number of points of the full grid; `None` if it overflows `usize`.
pub fn grid_count(levels: &[usize]) -> Option<usize> {
    levels.iter().try_fold(1usize, |acc, &l| acc.checked_mul(l))
}

/// Index tuple of grid point `i` (the first dimension slowest), without the others.
pub fn grid_point(levels: &[usize], i: usize) -> Vec<usize> {
    let mut rest = i;
    let mut idx = vec![0; levels.len()];
    for (k, &l) in levels.iter().enumerate().rev() {
        idx[k] = rest % l.max(1);
        rest /= l.max(1);
    }
    idx
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_order_first_slowest() {
        let g = grid(&[2, 3]).unwrap_or_default();
        assert_eq!(g.len(), 6);
        assert_eq!(g[0], vec![0, 0]);
        assert_eq!(g[1], vec![0, 1]);
        assert_eq!(g[3], vec![1, 0]);
        assert!(grid(&[usize::MAX, 2]).is_none());
    }

    #[test]
    fn sobol_is_a_net_with_and_without_shift() {
        // Net property (module header): the first 2^m points of every coordinate fall one
        // per interval of width 2^-m — for the plain and for the shifted sequence.
        for seed in [None, Some(7)] {
            let n = 256;
            let p = sobol(SOBOL_MAX_DIMS, n, seed);
            for j in 0..SOBOL_MAX_DIMS {
                let mut seen = vec![false; n];
                for x in &p {
                    let k = (x[j] * n as f64) as usize;
                    assert!(!seen[k], "dimension {j}: two points in bin {k}");
                    seen[k] = true;
                }
            }
        }
    }

    #[test]
    fn sobol_points_one_at_a_time_equal_the_list() {
        let all = sobol(5, 300, Some(11));
        let mut it = SobolPoints::new(5, 300, Some(11));
        assert_eq!(it.size_hint(), (300, Some(300)));
        let first: Vec<Vec<f64>> = it.by_ref().take(7).collect();
        assert_eq!(first, all[..7].to_vec());
        assert_eq!(it.collect::<Vec<_>>(), all[7..].to_vec());
        assert_eq!(grid_point(&[3, 4, 5], 59), vec![2, 3, 4]);
        assert_eq!(grid_point(&[3, 4, 5], 26), vec![1, 1, 1]);
    }

    #[test]
    fn latin_hypercube_has_one_point_per_stratum() {
        let n = 50;
        let p = latin_hypercube(4, n, 3);
        for j in 0..4 {
            let mut seen = vec![false; n];
            for x in &p {
                let k = (x[j] * n as f64) as usize;
                assert!(!seen[k]);
                seen[k] = true;
            }
        }
        assert_eq!(p, latin_hypercube(4, n, 3));
        assert_ne!(p, latin_hypercube(4, n, 4));
    }
}
