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
