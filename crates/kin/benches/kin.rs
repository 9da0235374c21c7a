//! Criterion benches: one FK call of the 7-joint leg chain; a 30000-sample workspace on one
//! thread (report §2.3) with and without the voxel volume.

use std::hint::black_box;

use biped_kin::{Chain, WorkspaceConfig, sample_workspace};
use biped_model::Robot;
use criterion::{Criterion, criterion_group, criterion_main};

fn benches(c: &mut Criterion) {
    let robot = Robot::default_robot().expect("default robot");
    let chain = Chain::new(&robot.leg_chain);
    let q = [0.1, 0.4, -0.3, 0.2, -0.9, 0.15, -0.25];
    c.bench_function("fk_end_pose_7dof", |b| {
        b.iter(|| chain.fk_unchecked(black_box(&q)))
    });
    c.bench_function("fk_end_position_7dof", |b| {
        b.iter(|| chain.end_position_unchecked(black_box(&q)))
    });
    // Varying joint values (as in workspace sampling): 1024 pseudo-random poses in turn.
    let qs: Vec<[f64; 7]> = (0..1024)
        .map(|i| std::array::from_fn(|j| ((i * 7 + j) as f64 * 0.618_034).fract() * 6.0 - 3.0))
        .collect();
    let mut i = 0usize;
    c.bench_function("fk_end_position_7dof_varying_q", |b| {
        b.iter(|| {
            i = (i + 1) & 1023;
            chain.end_position_unchecked(black_box(&qs[i]))
        })
    });
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("pool");
    let cfg = WorkspaceConfig {
        samples: 30000,
        seed: 1,
        voxel: 0.02,
        keep_points: false,
    };
    c.bench_function("workspace_30000_1thread", |b| {
        b.iter(|| pool.install(|| sample_workspace(&chain, black_box(&cfg))))
    });
}

criterion_group!(kin, benches);
criterion_main!(kin);
