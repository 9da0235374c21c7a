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
