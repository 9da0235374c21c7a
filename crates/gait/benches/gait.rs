//! Benchmarks: the reference trajectory at one t (the control loop's call, every 0.1 ms of
//! simulated time in report §4.1) and the zero-lag filter and derivatives of a 2.5 s record
//! (the planar IK: 151 samples at 60 Hz; the GRF: 1501 samples at 600 Hz).

use std::hint::black_box;

use biped_gait::{
    Derivatives, FilterWorkspace, ReferenceTrajectory, derivatives_into, lowpass_filtfilt_into,
};
use criterion::{Criterion, criterion_group, criterion_main};

fn signal(n: usize, dt: f64) -> Vec<f64> {
    (0..n)
        .map(|i| {
            let t = i as f64 * dt;
            0.4 * (5.1 * t).sin() + 0.1 * (10.3 * t + 0.2).sin()
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let r = ReferenceTrajectory::default_robot().expect("embedded reference");
    let mut t = 0.0;
    c.bench_function("reference_eval_one_t", |b| {
        b.iter(|| {
            t += 1e-4;
            black_box(r.eval(black_box(t)))
        })
    });
    c.bench_function("reference_pelvis_one_t", |b| {
        b.iter(|| black_box(r.pelvis(black_box(1.234))))
    });
    for (name, n, dt) in [
        ("60Hz_151", 151, 1.0 / 60.0),
        ("600Hz_1501", 1501, 1.0 / 600.0),
    ] {
        let x = signal(n, dt);
        let mut ws = FilterWorkspace::default();
        let mut out = Vec::new();
        c.bench_function(&format!("filtfilt_2.5s_{name}"), |b| {
            b.iter(|| {
                lowpass_filtfilt_into(black_box(&x), dt, 6.0, &mut ws, &mut out).expect("filter");
                black_box(out.len())
            })
        });
        let mut d = Derivatives::default();
        c.bench_function(&format!("derivatives_2.5s_{name}"), |b| {
            b.iter(|| {
                derivatives_into(black_box(&x), dt, 6.0, &mut ws, &mut d).expect("derivatives");
                black_box(d.qd.len())
            })
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
