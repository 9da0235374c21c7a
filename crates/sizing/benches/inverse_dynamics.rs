//! Benchmarks of biped-sizing: reading the `.osim` model and building the planar human.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn osim(c: &mut Criterion) {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/data/subject01/planar/subject01.osim");
    let Ok(text) = std::fs::read_to_string(path) else {
        eprintln!("skipping: {path} not found");
        return;
    };
    c.bench_function("osim_parse_and_build", |b| {
        b.iter(|| {
            let m = biped_sizing::OsimModel::from_str(black_box(&text), "bench").unwrap();
            biped_sizing::HumanModel::from_osim(&m, biped_sizing::HumanOptions::default()).unwrap()
        })
    });
}

criterion_group!(benches, osim);
criterion_main!(benches);
