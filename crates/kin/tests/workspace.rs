//! Monte Carlo workspace (eq. 2.6): determinism across thread counts, monotone bounds in N,
//! samples inside the joint limits, and bounds against closed-form reach.

use biped_kin::{Chain, WorkspaceConfig, sample_workspace};
use biped_model::Robot;

fn robot_chain() -> Chain {
    Chain::new(&Robot::default_robot().expect("default robot").leg_chain)
}

fn cfg(samples: usize, seed: u64) -> WorkspaceConfig {
    WorkspaceConfig {
        samples,
        seed,
        voxel: 0.02,
        keep_points: true,
    }
}

fn in_pool<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("pool")
        .install(f)
}

/// Bit-identical results with 1 and 2 threads (every sample, bounds, voxel count).
#[test]
fn identical_for_any_thread_count() {
    let chain = robot_chain();
    let one = in_pool(1, || sample_workspace(&chain, &cfg(5000, 7)).expect("ws"));
    let two = in_pool(2, || sample_workspace(&chain, &cfg(5000, 7)).expect("ws"));
    let three = in_pool(3, || sample_workspace(&chain, &cfg(5000, 7)).expect("ws"));
    assert_eq!(one, two);
    assert_eq!(one, three);
    let other_seed = sample_workspace(&chain, &cfg(5000, 8)).expect("ws");
    assert_ne!(one.points, other_seed.points);
}

/// With the same seed the first N₁ samples of a larger run are those of the N₁ run, so the
/// box only grows with N.
#[test]
fn bounds_grow_monotonically_with_n() {
    let chain = robot_chain();
    let mut prev: Option<biped_kin::Workspace> = None;
    for n in [100, 1000, 5000, 20000] {
        let ws = sample_workspace(&chain, &cfg(n, 3)).expect("ws");
        if let Some(p) = &prev {
            assert_eq!(&ws.points[..p.samples], &p.points[..]);
            for k in 0..3 {
                assert!(ws.min[k] <= p.min[k] && ws.max[k] >= p.max[k]);
            }
            assert!(ws.occupied_voxels >= p.occupied_voxels);
        }
        prev = Some(ws);
    }
}

/// No sample can lie farther from the hip centre than the straight leg, |d1| + d3 + |a5|
/// (triangle inequality over the chain's offsets), and a 20000-sample cloud comes within
/// 15 % of that reach in its longest direction.
#[test]
fn cloud_respects_closed_form_reach() {
    let robot = Robot::default_robot().expect("default robot");
    let chain = Chain::new(&robot.leg_chain);
    let reach = robot.hip_half_width_m + robot.leg_length_m();
    let ws = sample_workspace(&chain, &cfg(20000, 11)).expect("ws");
    let mut far: f64 = 0.0;
    for p in &ws.points {
        let r = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
        assert!(r <= reach + 1e-12, "sample at {r} m beyond reach {reach} m");
        far = far.max(r);
    }
    assert!(
        far > 0.85 * reach,
        "farthest sample {far} m, reach {reach} m"
    );
}

/// Zero samples or a non-positive voxel are configuration errors.
#[test]
fn bad_config_is_an_error() {
    let chain = robot_chain();
    assert!(sample_workspace(&chain, &cfg(0, 1)).is_err());
    let mut c = cfg(10, 1);
    c.voxel = 0.0;
    assert!(sample_workspace(&chain, &c).is_err());
    c.voxel = f64::NAN;
    assert!(sample_workspace(&chain, &c).is_err());
    // Finite edges whose cube overflows or underflows (volume ∞ or 0).
    for v in [1e200, 1e-200] {
        c.voxel = v;
        assert!(sample_workspace(&chain, &c).is_err(), "{v}");
    }
}

/// The bitmap count equals a brute-force count of distinct voxel triples (second method),
/// for a coarse and a very fine voxel (the fine one takes the sorted-key path).
#[test]
fn voxel_count_matches_brute_force() {
    let chain = robot_chain();
    let ws = sample_workspace(&chain, &cfg(3000, 9)).expect("ws");
    for voxel in [0.05, 0.013, 1e-5] {
        let mut set = std::collections::BTreeSet::new();
        for p in &ws.points {
            set.insert((
                (p[0] / voxel).floor() as i64,
                (p[1] / voxel).floor() as i64,
                (p[2] / voxel).floor() as i64,
            ));
        }
        assert_eq!(
            biped_kin::workspace::occupied_voxels(&ws.points, voxel),
            set.len()
        );
    }
}

/// The lane (SIMD) path gives the scalar FK's bits: every kept sample equals
/// `Chain::end_position_unchecked` of the same draws, redrawn here from the documented
/// stream layout (chunk c = ChaCha8 stream c; per sample, one 32-bit draw per joint,
/// θ = min + (max − min)·(u + ½)/2³²). Exact equality, no tolerance: the lanes run the same
/// IEEE operations in the same order.
#[test]
fn lanes_equal_scalar_fk() {
    use rand_chacha::ChaCha8Rng;
    use rand_core::{RngCore, SeedableRng};
    let chain = robot_chain();
    let n = 2 * biped_kin::workspace::CHUNK + 77; // a partial last chunk and a partial block
    let ws = sample_workspace(&chain, &cfg(n, 5)).expect("ws");
    assert_eq!(ws.points.len(), n);
    let mut k = 0;
    for c in 0..n.div_ceil(biped_kin::workspace::CHUNK) {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        rng.set_stream(c as u64);
        for _ in 0..biped_kin::workspace::CHUNK.min(n - k) {
            let q: Vec<f64> = chain
                .joints
                .iter()
                .map(|j| {
                    let u = (f64::from(rng.next_u32()) + 0.5) * (1.0 / 4_294_967_296.0);
                    j.min + (j.max - j.min) * u
                })
                .collect();
            assert_eq!(ws.points[k], chain.end_position_unchecked(&q), "sample {k}");
            // And the fast sin_cos FK agrees with the plain transform product to 1e-15 m.
            let plain = chain.fk(&q).expect("fk").translation;
            for a in 0..3 {
                assert!((ws.points[k][a] - plain[a]).abs() < 1e-15);
            }
            k += 1;
        }
    }
}

/// The streamed voxel count equals the count over the kept cloud (second method), and
/// the bounds are those of the cloud.
#[test]
fn streamed_statistics_equal_those_of_the_cloud() {
    let chain = robot_chain();
    for voxel in [0.02, 0.003] {
        let mut c = cfg(20000, 4);
        c.voxel = voxel;
        let ws = sample_workspace(&chain, &c).expect("ws");
        assert_eq!(
            ws.occupied_voxels,
            biped_kin::workspace::occupied_voxels(&ws.points, voxel)
        );
        for k in 0..3 {
            let lo = ws.points.iter().map(|p| p[k]).fold(f64::INFINITY, f64::min);
            let hi = ws
                .points
                .iter()
                .map(|p| p[k])
                .fold(f64::NEG_INFINITY, f64::max);
            assert_eq!((ws.min[k], ws.max[k]), (lo, hi));
        }
    }
}

/// Beyond KEPT_POINTS the cloud stays at that size (memory bounded by what is kept) and is
/// the prefix of the sequence; without keep_points nothing is kept.
#[test]
fn kept_cloud_is_bounded_and_a_prefix() {
    use biped_kin::workspace::KEPT_POINTS;
    let chain = robot_chain();
    let big = sample_workspace(&chain, &cfg(KEPT_POINTS + 3000, 2)).expect("ws");
    assert_eq!(big.points.len(), KEPT_POINTS);
    let small = sample_workspace(&chain, &cfg(5000, 2)).expect("ws");
    assert_eq!(&big.points[..5000], &small.points[..]);
    let mut c = cfg(5000, 2);
    c.keep_points = false;
    let none = sample_workspace(&chain, &c).expect("ws");
    assert!(none.points.is_empty());
    assert_eq!(
        (none.min, none.max, none.occupied_voxels),
        (small.min, small.max, small.occupied_voxels)
    );
}
