//! The sensor-only controller's cycle allocates nothing (issue 23: "allocation-free"): a
//! counting global allocator (stats_alloc) around 2000 cycles of `Controller::step` fed by
//! our plant's sensor model, computed torque (the default set) and the whole-body QP (the QP
//! set). Run without libtest's harness (crates/sim/Cargo.toml): `main` below is the test, and
//! no other thread allocates meanwhile.
#![allow(clippy::unwrap_used)] // tests: unwrap is the assertion

use biped_sim::Workspace;
use biped_sim::balance::{
    BalanceSettings, Controller, GroundChoice, SensedPlant, balanced_walker, committed_params,
    read_tuned, tuned_walker,
};
use stats_alloc::{INSTRUMENTED_SYSTEM, Region, StatsAlloc};
use std::alloc::System;

#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

fn main() {
    a_control_cycle_allocates_nothing();
    println!("test a_control_cycle_allocates_nothing ... ok");
}

fn a_control_cycle_allocates_nothing() {
    let robot = biped_model::Robot::default_robot().unwrap();
    let ct = balanced_walker(
        &robot,
        GroundChoice::RubberSole,
        0.0,
        committed_params().unwrap().0,
        BalanceSettings::for_robot(&robot),
    )
    .unwrap();
    let dir = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/walk"));
    let file = read_tuned(&dir.join("balanced_qp.json")).unwrap();
    let qp = tuned_walker(
        &robot,
        GroundChoice::RubberSole,
        0.0,
        &file,
        dir,
        BalanceSettings::for_robot(&robot),
    )
    .unwrap();
    for walker in [ct, qp] {
        let mut ws = Workspace::new(&walker.plant);
        let mut plant = SensedPlant::new(0.0, 1, 0);
        let mut ctrl = Controller::new(&walker, 0.2);
        let mut s = walker.initial_state(0.2);
        let first = plant.read(&walker, &mut ws, &s);
        ctrl.reset(&first).unwrap();
        // Warm-up cycle, then count.
        let tau = ctrl.step(&first).unwrap();
        plant
            .integrate(&walker, &mut ws, &mut s, &tau, [0.0, 0.0])
            .unwrap();
        let region = Region::new(GLOBAL);
        for _ in 0..2000 {
            let r = plant.read(&walker, &mut ws, &s);
            let tau = ctrl.step(&r).unwrap();
            plant
                .integrate(&walker, &mut ws, &mut s, &tau, [0.0, 0.0])
                .unwrap();
        }
        let c = region.change();
        assert_eq!(c.allocations, 0, "{c:?}");
        assert_eq!(c.reallocations, 0, "{c:?}");
    }
}
