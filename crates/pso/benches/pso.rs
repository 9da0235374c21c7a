//! Speed of the swarm: its own overhead per particle update (`tell` with precomputed costs,
//! report Table 4.1's m = 100, D = 12), and parallel evaluation of an expensive cost
//! (≈ 1 ms per particle, a calibrated busy loop) on explicit rayon pools of 1 and 2 threads;
//! and the whole `minimize` loop with a trivial cost (swarm update plus rayon dispatch).
//! The overhead is measured for every preset and for the topologies, boundary and velocity
//! rules of issue 12 (target: ≤ 0.3 µs per particle update).

use std::hint::black_box;
use std::time::{Duration, Instant};

use biped_pso::{Boundary, Bounds, Config, Swarm, Topology, Variant, VelocityHandler, minimize};
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};

/// A deterministic cost that burns `work` loop iterations (pure function of `x`).
fn expensive(x: &[f64], work: u64) -> f64 {
    let mut s = x.iter().sum::<f64>();
    for k in 0..work {
        s = (s * 1.000_000_1 + (k as f64) * 1e-9).sin();
    }
    s + x.iter().map(|v| v * v).sum::<f64>()
}

/// Loop count that makes [`expensive`] take about `target` on this machine: the fastest of
/// five timings of a 20-evaluation batch (the machine is shared; the minimum is the
/// uncontended speed).
fn calibrate(target: Duration) -> u64 {
    let x = [0.5; 12];
    let probe = 20_000u64;
    let per_eval = (0..5)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..20 {
                black_box(expensive(black_box(&x), probe));
            }
            t.elapsed() / 20
        })
        .min()
        .unwrap_or(Duration::from_micros(100));
    (probe as f64 * target.as_secs_f64() / per_eval.as_secs_f64().max(1e-9)) as u64
}

/// Fastest of five timings of one evaluation.
fn time_one(work: u64) -> Duration {
    (0..5)
        .map(|_| {
            let t = Instant::now();
            black_box(expensive(black_box(&[0.5; 12]), work));
            t.elapsed()
        })
        .min()
        .unwrap_or_default()
}

fn overhead(c: &mut Criterion) {
    let mut g = c.benchmark_group("swarm_overhead");
    // The presets, and the issue-12 rules on top of `pyswarms` (periodic bounds). The costs
    // never improve after the first tell: the random topology re-draws its links at every
    // tell and the restart rule fires every 100 (worst cases).
    let with = |f: fn(&mut Config)| {
        let mut c = Variant::Pyswarms.config();
        f(&mut c);
        c
    };
    let cases: Vec<(&str, Config)> = vec![
        ("report", Variant::Report.config()),
        ("constriction", Variant::Constriction.config()),
        ("pyswarms", Variant::Pyswarms.config()),
        ("periodic-restart", Variant::PeriodicRestart.config()),
        ("ring2", with(|c| c.topology = Topology::Ring { k: 2 })),
        ("von-neumann", with(|c| c.topology = Topology::VonNeumann)),
        ("random3", with(|c| c.topology = Topology::Random { k: 3 })),
        ("shrink", with(|c| c.boundary = Boundary::Shrink)),
        (
            "reflective-adjust",
            with(|c| {
                c.boundary = Boundary::Reflect;
                c.velocity_handler = Some(VelocityHandler::Adjust);
            }),
        ),
    ];
    for (name, cfg) in cases {
        let m = 100;
        let bounds = Bounds::uniform(12, 0.0, 120.0).expect("valid bounds");
        let cfg = cfg.with_particles(m).with_max_iters(usize::MAX);
        let costs: Vec<f64> = (0..m).map(|i| ((i * 37) % 101) as f64).collect();
        g.throughput(Throughput::Elements(m as u64));
        g.bench_function(BenchmarkId::new("tell_100x12", name), |b| {
            let mut swarm = Swarm::new(bounds.clone(), cfg.clone()).expect("valid config");
            b.iter(|| {
                black_box(swarm.ask());
                swarm.tell(black_box(&costs)).expect("costs match");
            });
        });
    }
    g.finish();
}

fn parallel(c: &mut Criterion) {
    let work = calibrate(Duration::from_millis(1));
    eprintln!(
        "expensive cost: {work} loop iterations, {:?} per evaluation (fastest of 5)",
        time_one(work)
    );
    let (m, iters) = (24, 4);
    let bounds = Bounds::uniform(12, -5.0, 5.0).expect("valid bounds");
    let cfg = Variant::Constriction
        .config()
        .with_particles(m)
        .with_max_iters(iters)
        .with_seed(1);
    let mut g = c.benchmark_group("parallel_eval_1ms");
    g.sample_size(10);
    g.throughput(Throughput::Elements((m * iters) as u64));
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("thread pool");
        g.bench_function(
            BenchmarkId::new("minimize_24x4", format!("{threads}t")),
            |b| {
                b.iter(|| {
                    pool.install(|| {
                        minimize(|x| expensive(x, work), bounds.clone(), cfg.clone())
                            .expect("valid run")
                    })
                });
            },
        );
    }
    g.finish();
}

fn dispatch(c: &mut Criterion) {
    // Whole minimize loop with a trivial cost (12-D sphere): swarm update plus rayon dispatch.
    let f = biped_pso::TestFunction::Sphere;
    let bounds = f.bounds(12).expect("valid bounds");
    let cfg = Variant::Constriction
        .config()
        .with_particles(100)
        .with_max_iters(10);
    let mut g = c.benchmark_group("minimize_cheap_cost");
    g.throughput(Throughput::Elements(100 * 10));
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("thread pool");
        g.bench_function(
            BenchmarkId::new("sphere_100x12x10", format!("{threads}t")),
            |b| {
                b.iter(|| {
                    pool.install(|| minimize(|x| f.eval(x), bounds.clone(), cfg.clone()))
                        .expect("valid run")
                });
            },
        );
    }
    g.finish();
}

criterion_group!(benches, overhead, dispatch, parallel);
criterion_main!(benches);
