//! Tests of the whole-body QP: standing on both feet it must hold the pose with the
//! static forces (Σ f_n = m g, closed form), the planned forces must match the ones the
//! compliant ground then produces, and the torques must respect their bounds.

use super::*;
use biped_contact::contact_forces;
use biped_dyn::{Data, Integrator, Method, State, step};

use crate::balance::{GroundChoice, balanced_plant};

/// What a standing run ends with.
struct Standing {
    state: State,
    /// Last planned (f_n, f_t) per sphere, N.
    planned: [f64; 8],
    /// Last measured normal force per sphere, N.
    measured: [f64; 4],
    /// Largest commanded |τ|, N·m.
    peak: f64,
    /// Largest unconstrained demand |τ| (the QP with its equalities only), N·m.
    demand_peak: f64,
    /// Largest change of a torque from one solve to the next, N·m.
    step_peak: f64,
    /// Solves with a joint at its rate bound.
    rate_bound_solves: usize,
}

/// Simulates `seconds` of standing with the QP holding the balanced stance.
fn stand(set: &WbcSettings, limit: f64, seconds: f64) -> Standing {
    stand_rate(set, limit, None, seconds)
}

/// [`stand`] with the torques' change per solve (every step) bounded by `rate_step` N·m,
/// starting from zero torques.
fn stand_rate(set: &WbcSettings, limit: f64, rate_step: Option<f64>, seconds: f64) -> Standing {
    let robot = biped_model::Robot::default_robot().expect("test setup");
    let plant = balanced_plant(&robot, GroundChoice::RubberSole, 0.0).expect("test setup");
    let model = &plant.model;
    let contact = &plant.contact;
    let mut data = Data::new(model);
    let (_, mut q0) = biped_contact::balanced_stance(model, &mut data, 0.0);
    q0[1] -= biped_contact::static_penetration(
        &contact.params,
        0.25 * model.total_mass_kg * model.gravity_mps2,
    );
    let integ = Integrator::new(Method::SemiImplicitEuler, 1e-4).expect("test setup");
    let mut s = State {
        t: 0.0,
        q: q0,
        qd: [0.0; NQ],
    };
    let mut cdata = ContactData::default();
    let mut qp = DenseQp::default();
    let mut last = WbcOutput::default();
    let mut peak: f64 = 0.0;
    let mut demand_peak: f64 = 0.0;
    let mut step_peak: f64 = 0.0;
    let mut rate_bound_solves = 0;
    for _ in 0..(seconds / 1e-4) as usize {
        let prev_tau = last.alloc.tau;
        let mut force = |m: &biped_dyn::Model,
                         d: &Data,
                         _t: f64,
                         q: &[f64; NQ],
                         qd: &[f64; NQ],
                         out: &mut [f64; NQ]| {
            contact_forces(contact, m, d, &mut cdata, out);
            let mut acc = [f64::NAN; NQ];
            for i in 2..NQ {
                acc[i] = 100.0 * (q0[i] - q[i]) - 20.0 * qd[i];
            }
            let task = WbcTask {
                acc,
                com_acc_x: -5.0 * qd[0],
                engaged: 0b1111,
                landing: 0,
                f_ref: [0.0; 8],
                limit: [limit; 6],
                prev: rate_step.map(|r| (prev_tau, r)),
            };
            last = wbc_torques(set, m, contact, (d, &cdata), &task, &mut qp).expect("test setup");
            rate_bound_solves += usize::from(last.alloc.rate_limited != 0);
            for j in 0..6 {
                step_peak = step_peak.max((last.alloc.tau[j] - prev_tau[j]).abs());
                out[3 + j] += last.alloc.tau[j];
                peak = peak.max(last.alloc.tau[j].abs());
                demand_peak = demand_peak.max(last.alloc.demand[j].abs());
            }
        };
        step(model, &mut data, &integ, &mut s, &mut force).expect("test setup");
    }
    Standing {
        state: s,
        planned: last.force,
        measured: [0, 1, 2, 3].map(|k| cdata.spheres[k].normal_n),
        peak,
        demand_peak,
        step_peak,
        rate_bound_solves,
    }
}

#[test]
fn stands_with_the_static_forces_and_the_ground_delivers_them() {
    let Standing {
        state: s,
        planned,
        measured: meas,
        peak,
        ..
    } = stand(&WbcSettings::default(), 100.0, 2.0);
    let robot = biped_model::Robot::default_robot().expect("test setup");
    let model = biped_dyn::Model::new(&robot).expect("test setup");
    let mg = model.total_mass_kg * model.gravity_mps2;
    // Closed form: at rest the normal forces carry the weight (0.5 %: the residual motion).
    let sum_planned: f64 = (0..4).map(|k| planned[2 * k]).sum();
    let sum_meas: f64 = meas.iter().sum();
    assert!(
        (sum_planned - mg).abs() < 5e-3 * mg,
        "planned {sum_planned} vs m g {mg}"
    );
    assert!(
        (sum_meas - mg).abs() < 5e-3 * mg,
        "measured {sum_meas} vs m g {mg}"
    );
    // The compliant ground delivers what the rigid QP planned, sphere by sphere (1 % of m g).
    for k in 0..4 {
        assert!(
            (planned[2 * k] - meas[k]).abs() < 0.01 * mg,
            "sphere {k}: planned {} measured {}",
            planned[2 * k],
            meas[k]
        );
    }
    assert!(
        s.qd.iter().all(|v| v.abs() < 1e-3),
        "still moving: {:?}",
        s.qd
    );
    assert!(peak <= 100.0, "torque {peak} over its bound");
}

#[test]
fn the_torque_bound_holds_when_the_task_wants_more() {
    // With a 5 N·m bound the QP must keep every torque within ±5 N·m, and the bound must
    // have been active: the same QP without its inequalities (the reported demand, a
    // second solution of the same problem) asks for more.
    let r = stand(&WbcSettings::default(), 5.0, 0.3);
    assert!(
        r.demand_peak > 5.0,
        "the bound was never needed ({} N·m)",
        r.demand_peak
    );
    assert!(r.peak <= 5.0, "torque {} over the 5 N·m bound", r.peak);
}

#[test]
fn the_torque_rate_bound_holds_and_the_robot_still_stands() {
    // From zero torques, each solve may change a torque by at most 0.2 N·m (2 N·m per ms at
    // one solve per 0.1 ms step): the largest step must not exceed it (1e-9 for round-off),
    // the bound must have been active (the stance needs tens of N·m at once), and once the
    // torques have ramped up the robot must stand still as without the bound.
    let r = stand_rate(&WbcSettings::default(), 100.0, Some(0.2), 2.0);
    assert!(
        r.step_peak <= 0.2 + 1e-9,
        "a torque stepped {} N·m",
        r.step_peak
    );
    assert!(r.rate_bound_solves > 10, "the rate bound was never active");
    assert!(
        r.state.qd.iter().all(|v| v.abs() < 1e-2),
        "not standing still after 2 s: {:?}",
        r.state.qd
    );
}
