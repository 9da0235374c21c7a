//! Criterion benches of the stride planner (issue 26; `biped_sim::stride`): the parts of
//! one Levenberg–Marquardt iteration on the default problem (40 knots × 9 coordinates,
//! 200 samples × 8 sphere forces) — one sample's derivatives, all 200 on one thread, the
//! whole Jacobian with its banded normal equations on 1 and 2 threads, one damped step
//! (forces eliminated, envelope Cholesky), one cost evaluation — and the whole plan from
//! the human start and warm from the committed plan. Numbers in `docs/performance.md`.

use std::hint::black_box;

use biped_sim::Plant;
use biped_sim::balance::{GroundChoice, balanced_plant, embedded_plan};
use biped_sim::stride::{
    NF, NR, PlanSettings, StrideProblem, StrideWork, cost_at, normal_at, plan_stride, plan_unknowns,
};
use criterion::{Criterion, criterion_group, criterion_main};

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("thread pool")
}

fn plant() -> Plant {
    let robot = biped_model::Robot::default_robot().expect("robot");
    balanced_plant(&robot, GroundChoice::RubberSole, 0.0).expect("plant")
}

/// The default problem at the committed plan, last stage's weights.
fn at_plan(plant: &Plant) -> (StrideProblem<'_>, Vec<f64>, Vec<f64>) {
    let s = PlanSettings::default();
    let mut p = StrideProblem::new(
        &plant.model,
        &plant.contact,
        &plant.target,
        s.knots,
        s.samples,
        [100.0; 6],
    )
    .expect("problem");
    let (wb, wc) = *s.solver.stages.last().expect("stages");
    p.weights.w_base = wb;
    p.weights.w_contact = wc;
    let plan = embedded_plan().expect("committed plan");
    let (z, f) = plan_unknowns(&p, &plan).expect("unknowns");
    (p, z, f)
}

fn iteration(c: &mut Criterion) {
    let plant = plant();
    let (p, z, f) = at_plan(&plant);
    let m = p.samples();
    let mut w = StrideWork::new(p.model);
    let mut g = c.benchmark_group("stride");
    g.bench_function("sample_derivatives", |b| {
        b.iter(|| black_box(p.sample_derivatives(black_box(&z), &f[..NF], 37, &mut w)))
    });
    g.bench_function("derivatives_200_samples_1t", |b| {
        b.iter(|| {
            for i in 0..m {
                black_box(p.sample_derivatives(&z, &f[i * NF..(i + 1) * NF], i, &mut w));
            }
        })
    });
    for threads in [1, 2] {
        let pl = pool(threads);
        g.bench_function(format!("jacobian_and_normal_equations_{threads}t"), |b| {
            b.iter(|| pl.install(|| black_box(normal_at(&p, black_box(&z), &f))))
        });
    }
    let normal = normal_at(&p, &z, &f);
    let mut scratch = normal.scratch();
    for threads in [1, 2] {
        let pl = pool(threads);
        g.bench_function(format!("damped_step_{threads}t"), |b| {
            b.iter(|| pl.install(|| black_box(normal.step(1e-3, 1e-9, &mut scratch))))
        });
    }
    let mut r = vec![0.0; m * NR];
    g.bench_function("cost_2t", |b| {
        b.iter(|| black_box(cost_at(&p, black_box(&z), &f, &mut r)))
    });
    g.finish();
}

fn whole_plan(c: &mut Criterion) {
    let plant = plant();
    let mut g = c.benchmark_group("stride_plan");
    g.sample_size(10);
    let committed = embedded_plan().expect("committed plan");
    for (name, warm) in [
        ("from_human_2t", None),
        ("warm_from_committed_2t", Some(committed)),
    ] {
        let s = PlanSettings {
            warm_start: warm,
            ..PlanSettings::default()
        };
        g.bench_function(name, |b| {
            b.iter(|| {
                black_box(
                    plan_stride(
                        &plant.model,
                        &plant.contact,
                        &plant.target,
                        [100.0; 6],
                        &s,
                        &mut |_, _, _| {},
                    )
                    .expect("plan"),
                )
            })
        });
    }
    g.finish();
}

criterion_group!(benches, iteration, whole_plan);
criterion_main!(benches);
