//! Monte Carlo workspace (report §2.3, eq. 2.6): θi = θi,min + (θi,max − θi,min)·rand, N
//! samples, end-frame positions in the base frame {0}; bounds, point cloud and a
//! voxel-occupancy volume estimate.
//!
//! Determinism: samples are drawn in chunks of [`CHUNK`]; chunk c uses its own ChaCha8
//! stream (`seed`, stream c), so sample k is the same number whatever the thread count and
//! whatever N (the first N₁ samples of a run with N₂ > N₁ are those of the N₁ run: bounds
//! grow monotonically with N). Chunks are evaluated in parallel with rayon and written in
//! place; the min/max reductions and the sorted voxel list do not depend on the order.

use rand_chacha::ChaCha8Rng;
use rand_core::{RngCore, SeedableRng};
use rayon::prelude::*;

use crate::chain::Chain;
use crate::error::KinError;

/// Samples per random stream.
pub const CHUNK: usize = 512;

/// What to sample.
#[derive(Debug, Clone, PartialEq)]
pub struct WorkspaceConfig {
    /// Number of samples N (report: 30000).
    pub samples: usize,
    /// Seed of the ChaCha8 streams.
    pub seed: u64,
    /// Edge of the voxels of the volume estimate, in the chain's unit.
    pub voxel: f64,
    /// Keep the point cloud in the result (for plots).
    pub keep_points: bool,
}

/// The sampled workspace.
#[derive(Debug, Clone, PartialEq)]
pub struct Workspace {
    /// Number of samples.
    pub samples: usize,
    /// Seed.
    pub seed: u64,
    /// Lower bounds (x, y, z), chain unit.
    pub min: [f64; 3],
    /// Upper bounds (x, y, z), chain unit.
    pub max: [f64; 3],
    /// Voxel edge used, chain unit.
    pub voxel: f64,
    /// Number of voxels holding at least one sample.
    pub occupied_voxels: usize,
    /// Occupied volume = occupied voxels × voxel³, chain unit³.
    pub volume: f64,
    /// End positions (empty unless `keep_points`).
    pub points: Vec<[f64; 3]>,
}

/// A uniform number in (0, 1) from 32 random bits (resolution 2.3e-10 of the joint range,
/// far below any mechanical tolerance; half the cost of 53 bits).
#[inline]
fn uniform(rng: &mut ChaCha8Rng) -> f64 {
    (f64::from(rng.next_u32()) + 0.5) * (1.0 / 4_294_967_296.0)
}

/// Fills `out` with the end positions of chunk `c` of the sample sequence.
fn sample_chunk(chain: &Chain, seed: u64, c: usize, out: &mut [[f64; 3]]) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(c as u64);
    let n = chain.dof();
    let mut q = [0.0f64; 16];
    for p in out.iter_mut() {
        for (qi, j) in q.iter_mut().zip(&chain.joints) {
            *qi = j.min + (j.max - j.min) * uniform(&mut rng);
        }
        *p = chain.end_position_unchecked(&q[..n]);
    }
}

/// Samples the workspace of `chain` within its joint limits (eq. 2.6).
pub fn sample_workspace(chain: &Chain, cfg: &WorkspaceConfig) -> Result<Workspace, KinError> {
    if cfg.samples == 0 {
        return Err(KinError::BadConfig("samples must be at least 1".into()));
    }
    if !(cfg.voxel.is_finite() && cfg.voxel > 0.0) {
        return Err(KinError::BadConfig(format!(
            "voxel edge must be a positive length, got {}",
            cfg.voxel
        )));
    }
    if chain.dof() > 16 {
        return Err(KinError::BadConfig(format!(
            "chains of at most 16 joints are sampled, this one has {}",
            chain.dof()
        )));
    }
    let mut points = vec![[0.0f64; 3]; cfg.samples];
    points
        .par_chunks_mut(CHUNK)
        .enumerate()
        .for_each(|(c, out)| sample_chunk(chain, cfg.seed, c, out));
    let (min, max) = points
        .par_iter()
        .fold(
            || ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]),
            |(mut lo, mut hi), p| {
                for k in 0..3 {
                    lo[k] = lo[k].min(p[k]);
                    hi[k] = hi[k].max(p[k]);
                }
                (lo, hi)
            },
        )
        .reduce(
            || ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]),
            |(a, b), (c, d)| {
                (
                    [a[0].min(c[0]), a[1].min(c[1]), a[2].min(c[2])],
                    [b[0].max(d[0]), b[1].max(d[1]), b[2].max(d[2])],
                )
            },
        );
    let occupied_voxels = occupied_voxels(&points, cfg.voxel);
    let volume = occupied_voxels as f64 * cfg.voxel.powi(3);
    if !cfg.keep_points {
        points = Vec::new();
    }
    Ok(Workspace {
        samples: cfg.samples,
        seed: cfg.seed,
        min,
        max,
        voxel: cfg.voxel,
        occupied_voxels,
        volume,
        points,
    })
}

/// Number of distinct voxels of edge `voxel` that hold at least one point.
///
/// A bitmap over the points' bounding grid when it has at most 2²⁸ cells (32 MiB), else a
/// sorted list of packed voxel keys; both count exactly the same set.
pub fn occupied_voxels(points: &[[f64; 3]], voxel: f64) -> usize {
    if points.is_empty() {
        return 0;
    }
    let inv = 1.0 / voxel;
    let cell = |v: f64| (v * inv).floor() as i64;
    let mut lo = [i64::MAX; 3];
    let mut hi = [i64::MIN; 3];
    for p in points {
        for k in 0..3 {
            let c = cell(p[k]);
            lo[k] = lo[k].min(c);
            hi[k] = hi[k].max(c);
        }
    }
    let n = [hi[0] - lo[0] + 1, hi[1] - lo[1] + 1, hi[2] - lo[2] + 1];
    let cells = n[0].saturating_mul(n[1]).saturating_mul(n[2]);
    if cells <= 1 << 28 {
        let mut bits = vec![0u64; (cells as usize).div_ceil(64)];
        let mut count = 0;
        for p in points {
            let i =
                ((cell(p[0]) - lo[0]) * n[1] + (cell(p[1]) - lo[1])) * n[2] + (cell(p[2]) - lo[2]);
            let (w, b) = ((i >> 6) as usize, 1u64 << (i & 63));
            if bits[w] & b == 0 {
                bits[w] |= b;
                count += 1;
            }
        }
        return count;
    }
    // Pack the three voxel indices (offset to be non-negative, 21 bits each) into one u64.
    let key = |v: f64| (cell(v).clamp(-(1 << 20), (1 << 20) - 1) + (1 << 20)) as u64;
    let mut keys: Vec<u64> = points
        .iter()
        .map(|p| (key(p[0]) << 42) | (key(p[1]) << 21) | key(p[2]))
        .collect();
    keys.sort_unstable();
    keys.dedup();
    keys.len()
}

/// A default voxel edge: 1/40 of the chain's reach Σ(|a| + |d|) (chain unit).
pub fn default_voxel(chain: &Chain) -> f64 {
    let reach: f64 = chain.joints.iter().map(|j| j.a.abs() + j.d.abs()).sum();
    if reach > 0.0 { reach / 40.0 } else { 1.0 }
}
