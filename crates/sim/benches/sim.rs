//! Criterion benches of the walking simulation: one 2 ms particle window (20 explicit-Euler
//! steps with contact and PD), the whole 10 s run with its swarm (online scheme, supported
//! mode, which walks the full 10 s; and the report mode, which falls at ≈ 0.85 s), and the
//! snapshot variant on 1 and 2 threads (the 100 parallel rollouts of one iteration, and a
//! 1 s walk with 20 ms windows). Numbers in `docs/performance-sim.md`.

use std::hint::black_box;

use biped_sim::{
    Gains, Mode, NoObserver, Plant, Rollout, Scheme, WalkConfig, Workspace, evaluate_from_snapshot,
    rollout, walk,
};
use criterion::{Criterion, criterion_group, criterion_main};

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("thread pool")
}

fn window(c: &mut Criterion) {
    for mode in [Mode::Report, Mode::Supported] {
        let plant = Plant::default_robot(mode).expect("plant");
        let mut ws = Workspace::new(&plant);
        let s0 = plant.initial_state(0.3);
        let g = Gains::uniform(60.0, 5.0);
        c.bench_function(&format!("particle_window_2ms_{}", mode.name()), |b| {
            b.iter(|| black_box(rollout(&plant, &mut ws, black_box(&s0), &g, 20)))
        });
    }
}

fn whole_run(c: &mut Criterion) {
    let mut group = c.benchmark_group("walk_10s_online");
    group.sample_size(10);
    let one = pool(1);
    for mode in [Mode::Supported, Mode::Report] {
        let plant = Plant::default_robot(mode).expect("plant");
        let cfg = WalkConfig::report(10.0, 1);
        group.bench_function(mode.name(), |b| {
            b.iter(|| one.install(|| black_box(walk(&plant, &cfg, &mut NoObserver).expect("walk"))))
        });
    }
    group.finish();
}

fn snapshot(c: &mut Criterion) {
    let plant = Plant::default_robot(Mode::Supported).expect("plant");
    let cfg = WalkConfig {
        scheme: Scheme::Snapshot,
        window_s: 0.02,
        ..WalkConfig::report(1.0, 1)
    };
    let swarm = cfg.swarm().expect("swarm");
    let positions = swarm.ask().as_flat().to_vec();
    let s0 = plant.initial_state(0.3);
    let mut group = c.benchmark_group("snapshot");
    group.sample_size(10);
    for threads in [1, 2] {
        let p = pool(threads);
        let mut wss: Vec<Workspace> = (0..100).map(|_| Workspace::new(&plant)).collect();
        let mut out = vec![Rollout::Diverged; 100];
        group.bench_function(format!("eval_100x20ms_{threads}t"), |b| {
            b.iter(|| {
                p.install(|| {
                    evaluate_from_snapshot(&plant, &mut wss, &s0, &positions, 200, &mut out)
                        .expect("evaluate")
                });
                black_box(&out);
            })
        });
        group.bench_function(format!("walk_1s_window20ms_{threads}t"), |b| {
            b.iter(|| p.install(|| black_box(walk(&plant, &cfg, &mut NoObserver).expect("walk"))))
        });
    }
    group.finish();
}

/// Issue 10: the 10 s balanced free walk with the committed parameters on one core, and
/// one tuning iteration's rollouts (8 particles × 2 snapshots × 1 s) on 1 and 2 threads.
/// A committed set under `fixtures/walk/` that tracks the committed plan, with its share of
/// planned forces, its whole-body QP settings and its swing fade (if any).
fn plan_walker(robot: &biped_model::Robot, file: &str) -> biped_sim::balance::Walker {
    use biped_sim::balance::{BalanceParams, BalanceSettings, GroundChoice, balanced_walker};
    let path = format!("{}/../../fixtures/walk/{file}", env!("CARGO_MANIFEST_DIR"));
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).expect("fixture")).expect("json");
    let params: BalanceParams = serde_json::from_value(v["params"].clone()).expect("params");
    let settings = BalanceSettings {
        planned_force_share: v["planned_force_share"].as_f64().unwrap_or(0.0),
        whole_body_qp: serde_json::from_value(v["whole_body_qp"].clone()).expect("wbc"),
        shape_swing_fade: match v.get("shape_swing_fade") {
            Some(f) => serde_json::from_value(f.clone()).expect("fade"),
            None => Default::default(),
        },
        ..BalanceSettings::default()
    };
    balanced_walker(robot, GroundChoice::RubberSole, 0.0, params, settings)
        .expect("walker")
        .with_plan(biped_sim::balance::embedded_plan().expect("plan"))
        .expect("plan")
}

fn balanced(c: &mut Criterion) {
    use biped_sim::balance::{
        BalanceParams, BalanceSettings, GroundChoice, Quiet, RunOptions, balanced_walker,
        rollout_cost, run_balanced,
    };
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/walk/balanced.json"
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).expect("fixture")).expect("json");
    let params: BalanceParams = serde_json::from_value(v["params"].clone()).expect("params");
    let robot = biped_model::Robot::default_robot().expect("robot");
    // The default set as `walk` runs it: with its torque-rate bound (issue 22).
    let settings = BalanceSettings {
        torque_rate_nm_per_ms: v["torque_rate_nm_per_ms"].as_f64(),
        ..BalanceSettings::default()
    };
    let w =
        balanced_walker(&robot, GroundChoice::RubberSole, 0.0, params, settings).expect("walker");
    let s0 = w.initial_state(0.2);
    let mut group = c.benchmark_group("balanced");
    group.sample_size(10);
    let one = pool(1);
    group.bench_function("walk_10s_1t", |b| {
        b.iter(|| {
            one.install(|| black_box(run_balanced(&w, &s0, &RunOptions::plain(10.0), &mut Quiet)))
        })
    });
    // The named alternative set, tracking the committed plan with the whole-body QP at 1 kHz.
    let wp = plan_walker(&robot, "balanced_qp.json");
    let sp = wp.initial_state(0.2);
    group.bench_function("walk_10s_qp_1t", |b| {
        b.iter(|| {
            one.install(|| black_box(run_balanced(&wp, &sp, &RunOptions::plain(10.0), &mut Quiet)))
        })
    });
    let jobs: Vec<usize> = (0..16).collect();
    for threads in [1, 2] {
        let p = pool(threads);
        group.bench_function(format!("tune_iteration_16x1s_{threads}t"), |b| {
            b.iter(|| {
                p.install(|| {
                    use rayon::prelude::*;
                    let costs: Vec<f64> = jobs
                        .par_iter()
                        .map_init(
                            || Workspace::new(&w.plant),
                            |ws, _| {
                                rollout_cost(
                                    &w,
                                    &params,
                                    ws,
                                    &s0,
                                    1.0,
                                    &[10.0, 1.0, 0.2, 1.0, 1.0, 2.0],
                                )
                            },
                        )
                        .collect();
                    black_box(costs)
                })
            })
        });
    }
    group.finish();
}

criterion_group!(benches, window, whole_run, snapshot, balanced);
criterion_main!(benches);
