//! A dynamics step allocates nothing (Model/Data split): a counting global allocator
//! (stats_alloc) around 1000 RK4 and Euler steps with a PD torque closure. The only test in
//! this binary, run without libtest's harness (crates/dyn/Cargo.toml), so no other thread
//! allocates meanwhile.
#![allow(clippy::unwrap_used, clippy::needless_range_loop)] // tests: unwrap is the assertion; indices mirror the equations

use biped_dyn::{Data, Integrator, Method, Model, State, step};
use stats_alloc::{INSTRUMENTED_SYSTEM, Region, StatsAlloc};
use std::alloc::System;

#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

fn main() {
    step_allocates_nothing();
    println!("test step_allocates_nothing ... ok");
}

fn step_allocates_nothing() {
    let robot = biped_model::Robot::default_robot().unwrap();
    let model = Model::new(&robot).unwrap();
    let mut data = Data::new(&model);
    let mut pd = |_: &Model, d: &Data, _: f64, q: &[f64; 9], qd: &[f64; 9], o: &mut [f64; 9]| {
        for i in 3..9 {
            o[i] += -200.0 * q[i] - 10.0 * qd[i];
        }
        let p = biped_dyn::point_position(&model, d, biped_dyn::Body::RightFoot, model.toe_m);
        biped_dyn::add_point_force(d, biped_dyn::Body::RightFoot, p, [1.0, 50.0], o);
    };
    // The counter works: one Vec is one allocation.
    let region = Region::new(GLOBAL);
    let v: Vec<f64> = std::hint::black_box(Vec::with_capacity(4));
    assert_eq!(region.change().allocations, 1);
    drop(v);
    let mut s = State {
        t: 0.0,
        q: model.standing_configuration(0.2),
        qd: [0.0; 9],
    };
    for method in [
        Method::Rk4,
        Method::ExplicitEuler,
        Method::SemiImplicitEuler,
    ] {
        let integ = Integrator::new(method, 1e-4).unwrap();
        step(&model, &mut data, &integ, &mut s, &mut pd).unwrap();
        // The counter is global: the test harness's main thread may allocate while this
        // test runs (seen on a loaded machine: 4 allocations, 900 bytes, never freed). An
        // allocation of the step itself repeats in every attempt; a foreign one does not.
        let mut attempts = Vec::new();
        for _ in 0..3 {
            let region = Region::new(GLOBAL);
            for _ in 0..1000 {
                step(&model, &mut data, &integ, &mut s, &mut pd).unwrap();
            }
            let stats = region.change();
            attempts.push(stats);
            if stats.allocations == 0 && stats.reallocations == 0 {
                break;
            }
        }
        let last = attempts[attempts.len() - 1];
        assert!(
            last.allocations == 0 && last.reallocations == 0,
            "{method:?} allocated in every attempt: {attempts:?}"
        );
    }
}
