//! Criterion benches of the planar dynamics (one thread): COM kinematics with J and J̇q̇,
//! D + Cq̇ + G assembly, forward dynamics, one RK4 / semi-implicit Euler step with PD
//! torques, and the 9×9 Cholesky solve with faer (our `solve` module) against nalgebra's
//! fixed-size Cholesky. Numbers in `docs/performance-dyn.md`.
#![allow(clippy::unwrap_used, clippy::needless_range_loop)] // tests: unwrap is the assertion; indices mirror the equations
#![allow(missing_docs)]

use std::hint::black_box;

use biped_dyn::{
    Data, Integrator, Method, Model, NQ, State, bias_forces, forward_dynamics, kinematics, step,
};
use criterion::{Criterion, criterion_group, criterion_main};

const Q: [f64; NQ] = [0.1, 0.7, 0.1, 0.2, -0.3, 0.1, -0.2, -0.5, 0.05];
const QD: [f64; NQ] = [0.1, 0.0, 0.5, 1.0, -1.0, 0.5, 0.2, 0.3, -0.4];

fn benches(c: &mut Criterion) {
    let robot = biped_model::Robot::default_robot().unwrap();
    let model = Model::new(&robot).unwrap();
    let mut data = Data::new(&model);
    c.bench_function("kinematics (COM, J, J̇q̇)", |b| {
        b.iter(|| kinematics(&model, &mut data, black_box(&Q), black_box(&QD)))
    });
    kinematics(&model, &mut data, &Q, &QD);
    c.bench_function("assemble D + Cq̇ + G, composite (after kinematics)", |b| {
        b.iter(|| biped_dyn::composite_terms(&model, black_box(&mut data)))
    });
    c.bench_function(
        "assemble D + Cq̇ + G, body sum of eq. 3.27 (after kinematics)",
        |b| {
            b.iter(|| {
                biped_dyn::mass_matrix_body_sum(&model, black_box(&mut data));
                bias_forces(&model, black_box(&mut data));
            })
        },
    );
    c.bench_function(
        "forward dynamics (kinematics + D, Cq̇, G + faer LLᵀ solve)",
        |b| {
            b.iter(|| {
                forward_dynamics(&model, &mut data, black_box(&Q), black_box(&QD), &[0.0; NQ])
                    .unwrap()
            })
        },
    );
    for (name, method) in [
        ("semi-implicit Euler", Method::SemiImplicitEuler),
        ("RK4", Method::Rk4),
    ] {
        let integ = Integrator::new(method, 1e-4).unwrap();
        let mut pd =
            |_: &Model, _: &Data, _: f64, q: &[f64; NQ], qd: &[f64; NQ], o: &mut [f64; NQ]| {
                for i in 3..NQ {
                    o[i] += -100.0 * q[i] - 5.0 * qd[i];
                }
            };
        c.bench_function(&format!("step {name}, PD torques, no contact"), |b| {
            let mut s = State {
                t: 0.0,
                q: Q,
                qd: QD,
            };
            b.iter(|| {
                let mut st = s;
                step(&model, &mut data, &integ, &mut st, &mut pd).unwrap();
                s.t = black_box(st.t) - 1e-4;
            })
        });
    }
    // 9×9 SPD solve: faer in place (our solve module) vs nalgebra fixed-size Cholesky.
    forward_dynamics(&model, &mut data, &Q, &QD, &[0.0; NQ]).unwrap();
    let a = data.d;
    let rhs = [1.0, -2.0, 0.5, 3.0, -1.0, 0.2, 0.7, -0.3, 0.9];
    let mut l = [0.0; NQ * NQ];
    let mut scratch = biped_dyn::solve::Scratch::new();
    c.bench_function("cholesky 9x9 solve: faer (in place, MemStack)", |b| {
        b.iter(|| {
            let mut x = black_box(rhs);
            biped_dyn::solve::cholesky_solve_in_place(black_box(&a), &mut l, &mut x, &mut scratch)
                .unwrap();
            x
        })
    });
    c.bench_function("9x9 solve: tree LTL (Featherstone, sparse)", |b| {
        b.iter(|| {
            let mut x = black_box(rhs);
            biped_dyn::solve::tree_ltl_solve_in_place(black_box(&a), &mut l, &mut x).unwrap();
            x
        })
    });
    let an = nalgebra::SMatrix::<f64, 9, 9>::from_column_slice(&a);
    let bn = nalgebra::SVector::<f64, 9>::from_column_slice(&rhs);
    c.bench_function("cholesky 9x9 solve: nalgebra (SMatrix)", |b| {
        b.iter(|| {
            let ch = nalgebra::linalg::Cholesky::new(black_box(an)).unwrap();
            ch.solve(&black_box(bn))
        })
    });
}

criterion_group!(dyn_benches, benches);
criterion_main!(dyn_benches);
