//! Criterion benches of a sweep's cost: one variant's workspace (30 000 samples), sizing and a
//! 2 s free walk on one thread; the 25 variants of `fixtures/sweeps/legs.json` (workspace +
//! sizing) on one and on two threads (variants in parallel, results identical).

use std::hint::black_box;
use std::path::Path;

use biped_model::Robot;
use biped_scenario::sweep::{Sweep, evaluate, variants};
use biped_scenario::{
    SizingRequest, WalkRequest, WorkspaceRequest, sizing_of, walk_of, workspace_of,
};
use biped_sizing::Catalogue;
use criterion::{Criterion, criterion_group, criterion_main};
use rayon::prelude::*;

fn benches(c: &mut Criterion) {
    let robot = Robot::default_robot().expect("default robot");
    let cat = Catalogue::default_catalogue().expect("catalogue");
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("pool");
    let ws = WorkspaceRequest {
        samples: 30_000,
        seed: 1,
        voxel_m: Some(0.02),
    };
    c.bench_function("variant_workspace_30k_1thread", |b| {
        b.iter(|| one.install(|| workspace_of(black_box(&robot), &ws).expect("ws")))
    });
    c.bench_function("variant_sizing", |b| {
        b.iter(|| sizing_of(black_box(&robot), &SizingRequest::default(), &cat).expect("sizing"))
    });
    let walk = WalkRequest {
        seconds: 2.0,
        ..WalkRequest::default()
    };
    let mut g = c.benchmark_group("slow");
    g.sample_size(10);
    g.bench_function("variant_walk_2s", |b| {
        b.iter(|| walk_of(black_box(&robot), &walk).expect("walk"))
    });
    let sw = Sweep::from_json_str(
        include_str!("../../../fixtures/sweeps/legs.json"),
        "legs.json",
        Path::new("."),
    )
    .expect("spec");
    let vs = variants(&sw);
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("pool");
        g.bench_function(format!("legs_25_variants_{threads}threads"), |b| {
            b.iter(|| pool.install(|| vs.par_iter().map(|v| evaluate(&sw, v)).collect::<Vec<_>>()))
        });
    }
    g.finish();
}

criterion_group!(group, benches);
criterion_main!(group);
