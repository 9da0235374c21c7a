//! Criterion bench of one full simulation step of the default robot standing on its four
//! Hunt–Crossley spheres with joint PD torques (the evaluation every PSO particle runs),
//! with semi-implicit Euler (1 evaluation), explicit Euler and RK4 (4 evaluations), and of
//! the contact evaluation alone. Numbers in `docs/performance-dyn.md`.
#![allow(clippy::unwrap_used, clippy::needless_range_loop)] // tests: unwrap is the assertion; indices mirror the equations
#![allow(missing_docs)]

use std::hint::black_box;

use biped_contact::{
    ContactData, ContactModel, ContactParams, FootContact, Ground, balanced_stance, contact_forces,
};
use biped_dyn::{Data, GeneralisedForce, Integrator, Method, Model, NQ, State, kinematics, step};
use criterion::{Criterion, criterion_group, criterion_main};

fn benches(c: &mut Criterion) {
    let model = Model::new(&biped_model::Robot::default_robot().unwrap()).unwrap();
    let cm = ContactModel::new(&model, ContactParams::scone_h0918m(), Ground::flat()).unwrap();
    let mut data = Data::new(&model);
    let (_, mut q0) = balanced_stance(&model, &mut data, 0.0);
    q0[1] -= 0.009; // all four spheres loaded
    let qd0 = [0.01, -0.02, 0.01, 0.05, -0.03, 0.02, -0.04, 0.02, 0.03];
    kinematics(&model, &mut data, &q0, &qd0);
    let mut out = ContactData::default();
    c.bench_function("contact forces, 4 spheres (after kinematics)", |b| {
        b.iter(|| {
            let mut qg = [0.0; NQ];
            contact_forces(&cm, &model, black_box(&data), &mut out, &mut qg);
            qg
        })
    });
    let tree = model.clone().with_solver(biped_dyn::solve::Solver::TreeLtl);
    for (name, method, model) in [
        ("semi-implicit Euler", Method::SemiImplicitEuler, &model),
        ("explicit Euler", Method::ExplicitEuler, &model),
        ("RK4", Method::Rk4, &model),
        (
            "semi-implicit Euler, tree LTL solve",
            Method::SemiImplicitEuler,
            &tree,
        ),
        ("RK4, tree LTL solve", Method::Rk4, &tree),
    ] {
        let integ = Integrator::new(method, 1e-4).unwrap();
        let mut contact = FootContact::new(&cm);
        let mut forces =
            |m: &Model, d: &Data, t: f64, q: &[f64; NQ], qd: &[f64; NQ], o: &mut [f64; NQ]| {
                contact.add(m, d, t, q, qd, o);
                for i in 3..NQ {
                    o[i] += -120.0 * q[i] - 10.0 * qd[i];
                }
            };
        c.bench_function(&format!("full step {name}: 4 contacts + PD"), |b| {
            b.iter(|| {
                let mut s = State {
                    t: 0.0,
                    q: black_box(q0),
                    qd: black_box(qd0),
                };
                step(model, &mut data, &integ, &mut s, &mut forces).unwrap();
                s
            })
        });
    }
}

criterion_group!(contact_benches, benches);
criterion_main!(contact_benches);
