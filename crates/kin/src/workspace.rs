//! Monte Carlo workspace (report §2.3, eq. 2.6): θi = θi,min + (θi,max − θi,min)·rand, N
//! samples, end-frame positions in the base frame {0}; bounds, point cloud and a
//! voxel-occupancy volume estimate.
//!
//! Determinism: samples are drawn in chunks of [`CHUNK`]; chunk c uses its own ChaCha8
//! stream (`seed`, stream c), so sample k is the same number whatever the thread count and
//! whatever N (the first N₁ samples of a run with N₂ > N₁ are those of the N₁ run: bounds
//! grow monotonically with N). Chunks are evaluated in parallel with rayon, eight poses per
//! SIMD register ([`crate::lanes`], bit-identical to the scalar FK), and streamed into the
//! min/max bounds and a voxel set (a union), neither of which depends on the order: memory
//! is bounded by the voxel grid and the kept points ([`KEPT_POINTS`]), not by N.

use std::collections::HashSet;
use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, Ordering};

use rand_chacha::ChaCha8Rng;
use rand_core::{RngCore, SeedableRng};
use rayon::prelude::*;

use crate::chain::Chain;
use crate::error::KinError;
use crate::lanes::{LANES, end_positions_batch};
use crate::trig::in_fast_range;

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
    /// Keep the first `min(N, KEPT_POINTS)` end positions in the result (for plots).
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
    /// End positions of the first `min(N, KEPT_POINTS)` samples (empty unless `keep_points`).
    pub points: Vec<[f64; 3]>,
}

/// A uniform number in (0, 1) from 32 random bits (resolution 2.3e-10 of the joint range,
/// far below any mechanical tolerance; half the cost of 53 bits).
#[inline]
fn uniform(rng: &mut ChaCha8Rng) -> f64 {
    (f64::from(rng.next_u32()) + 0.5) * (1.0 / 4_294_967_296.0)
}

/// Points kept for figures when [`WorkspaceConfig::keep_points`] is set: the first
/// `min(N, KEPT_POINTS)` samples (i.i.d. uniform draws of the seeded streams, hence a
/// uniform, seeded subsample of any longer run). 100 000 points = 2.4 MB, whatever N.
pub const KEPT_POINTS: usize = 100_000;

/// Largest voxel bitmap (cells) before the exact hash-set count is used: 2²⁸ bits = 32 MiB.
const MAX_BITMAP_CELLS: i64 = 1 << 28;

/// Blocks of [`LANES`] samples per chunk.
const BLOCKS: usize = CHUNK / LANES;

/// Fills `out` (≤ [`CHUNK`] samples) with the end positions of chunk `c` of the sequence:
/// sample k of the chunk takes the 7 (dof) next 32-bit draws of stream c, in order.
fn sample_chunk(chain: &Chain, seed: u64, c: usize, out: &mut [[f64; 3]], lanes: bool) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(c as u64);
    let n = chain.dof();
    if !lanes {
        let mut q = [0.0f64; 16];
        for p in out.iter_mut() {
            for (qi, j) in q.iter_mut().zip(&chain.joints) {
                *qi = j.min + (j.max - j.min) * uniform(&mut rng);
            }
            *p = chain.end_position_unchecked(&q[..n]);
        }
        return;
    }
    let mut q = [[[0.0f64; LANES]; 16]; BLOCKS];
    let blocks = out.len().div_ceil(LANES);
    for (k, _) in out.iter().enumerate() {
        let (b, l) = (k / LANES, k % LANES);
        for (i, j) in chain.joints.iter().enumerate() {
            q[b][i][l] = j.min + (j.max - j.min) * uniform(&mut rng);
        }
    }
    let mut pos = [[[0.0f64; LANES]; 3]; BLOCKS];
    end_positions_batch(chain, &q[..blocks], &mut pos[..blocks]);
    for (k, p) in out.iter_mut().enumerate() {
        let (b, l) = (k / LANES, k % LANES);
        *p = [pos[b][0][l], pos[b][1][l], pos[b][2][l]];
    }
}

/// True when every θ = q + offset inside the limits takes the polynomial `sin_cos`, so
/// the lane path gives the scalar path's bits.
fn lanes_apply(chain: &Chain) -> bool {
    chain.joints.iter().all(|j| {
        in_fast_range(j.min + j.offset)
            && in_fast_range(j.max + j.offset)
            && in_fast_range(j.min)
            && in_fast_range(j.max)
    })
}

/// The voxel set, counted while streaming: a shared bitmap over the cells that the chain's
/// reach can touch, or an exact hash set when that grid would be too large.
enum Voxels {
    Bitmap {
        lo: i64,
        n: i64,
        bits: Vec<AtomicU64>,
    },
    Set(Mutex<HashSet<[i64; 3]>>),
}

impl Voxels {
    fn new(reach: f64, inv: f64) -> Self {
        let (lo, hi) = (cell(-reach, inv), cell(reach, inv));
        let cells = hi
            .checked_sub(lo)
            .and_then(|d| d.checked_add(1))
            .and_then(|n| n.checked_mul(n)?.checked_mul(n).map(|c| (n, c)));
        match cells {
            Some((n, c)) if c <= MAX_BITMAP_CELLS => Voxels::Bitmap {
                lo,
                n,
                bits: (0..(c as usize).div_ceil(64))
                    .map(|_| AtomicU64::new(0))
                    .collect(),
            },
            _ => Voxels::Set(Mutex::new(HashSet::new())),
        }
    }

    fn insert(&self, points: &[[f64; 3]], inv: f64) {
        match self {
            Voxels::Bitmap { lo, n, bits } => {
                let idx = |v: f64| (cell(v, inv) - lo).clamp(0, n - 1);
                for p in points {
                    let i = (idx(p[0]) * n + idx(p[1])) * n + idx(p[2]);
                    let (w, b) = ((i >> 6) as usize, 1u64 << (i & 63));
                    if bits[w].load(Ordering::Relaxed) & b == 0 {
                        bits[w].fetch_or(b, Ordering::Relaxed);
                    }
                }
            }
            Voxels::Set(set) => {
                let mut local: Vec<[i64; 3]> = points
                    .iter()
                    .map(|p| [cell(p[0], inv), cell(p[1], inv), cell(p[2], inv)])
                    .collect();
                local.sort_unstable();
                local.dedup();
                let mut g = set.lock().unwrap_or_else(|e| e.into_inner());
                g.extend(local);
            }
        }
    }

    fn count(self) -> usize {
        match self {
            Voxels::Bitmap { bits, .. } => bits
                .into_iter()
                .map(|w| w.into_inner().count_ones() as usize)
                .sum(),
            Voxels::Set(set) => set.into_inner().unwrap_or_else(|e| e.into_inner()).len(),
        }
    }
}

/// Voxel index of a coordinate (saturating for huge or non-finite values).
#[inline]
fn cell(v: f64, inv: f64) -> i64 {
    (v * inv).floor() as i64
}

/// Per-thread running state: bounds and the kept chunks.
struct Acc {
    lo: [f64; 3],
    hi: [f64; 3],
    kept: Vec<(usize, Vec<[f64; 3]>)>,
}

impl Acc {
    fn new() -> Self {
        Acc {
            lo: [f64::INFINITY; 3],
            hi: [f64::NEG_INFINITY; 3],
            kept: Vec::new(),
        }
    }

    fn merge(mut self, o: Acc) -> Acc {
        for k in 0..3 {
            self.lo[k] = self.lo[k].min(o.lo[k]);
            self.hi[k] = self.hi[k].max(o.hi[k]);
        }
        self.kept.extend(o.kept);
        self
    }
}

/// Samples the workspace of `chain` within its joint limits (eq. 2.6).
///
/// Streams: each chunk of [`CHUNK`] samples is drawn, evaluated ([`LANES`] at a time) and
/// folded into the bounds and the voxel set at once, so memory does not grow with N (a
/// voxel bitmap over the reach, ≤ 32 MiB, plus at most [`KEPT_POINTS`] points when asked).
/// Bounds are min/max and the voxel set a union, so neither depends on the order in which
/// threads fold the chunks: the result is bit-identical for any thread count.
pub fn sample_workspace(chain: &Chain, cfg: &WorkspaceConfig) -> Result<Workspace, KinError> {
    if cfg.samples == 0 {
        return Err(KinError::BadConfig("samples must be at least 1".into()));
    }
    let v3 = cfg.voxel.powi(3);
    if !(cfg.voxel.is_finite() && cfg.voxel > 0.0 && v3.is_finite() && v3 > 0.0) {
        return Err(KinError::BadConfig(format!(
            "voxel edge must be a positive length whose cube is a finite, non-zero volume \
             (about 1e-100 to 1e100), got {}",
            cfg.voxel
        )));
    }
    if chain.dof() > 16 {
        return Err(KinError::BadConfig(format!(
            "chains of at most 16 joints are sampled, this one has {}",
            chain.dof()
        )));
    }
    let inv = 1.0 / cfg.voxel;
    let reach: f64 = chain.joints.iter().map(|j| j.a.abs() + j.d.abs()).sum();
    let voxels = Voxels::new(reach, inv);
    let lanes = lanes_apply(chain);
    let n_chunks = cfg.samples.div_ceil(CHUNK);
    let kept_chunks = if cfg.keep_points {
        KEPT_POINTS.min(cfg.samples).div_ceil(CHUNK)
    } else {
        0
    };
    let acc = (0..n_chunks)
        .into_par_iter()
        .fold(Acc::new, |mut acc, c| {
            let len = CHUNK.min(cfg.samples - c * CHUNK);
            let mut buf = [[0.0f64; 3]; CHUNK];
            let pts = &mut buf[..len];
            sample_chunk(chain, cfg.seed, c, pts, lanes);
            for p in pts.iter() {
                for (k, &v) in p.iter().enumerate() {
                    acc.lo[k] = acc.lo[k].min(v);
                    acc.hi[k] = acc.hi[k].max(v);
                }
            }
            voxels.insert(pts, inv);
            if c < kept_chunks {
                acc.kept.push((c, pts.to_vec()));
            }
            acc
        })
        .reduce(Acc::new, Acc::merge);
    let mut kept = acc.kept;
    kept.sort_unstable_by_key(|(c, _)| *c);
    let mut points: Vec<[f64; 3]> = kept.into_iter().flat_map(|(_, v)| v).collect();
    points.truncate(KEPT_POINTS.min(cfg.samples));
    if !cfg.keep_points {
        points = Vec::new();
    }
    let occupied_voxels = voxels.count();
    let volume = occupied_voxels as f64 * v3;
    Ok(Workspace {
        samples: cfg.samples,
        seed: cfg.seed,
        min: acc.lo,
        max: acc.hi,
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
