//! Inverse dynamics by a second method: a trajectory made by *forward* dynamics (biped-dyn,
//! RK4) under known joint torques and known foot loads (point force at a foot point plus a
//! free moment) must give those torques back, and zero base residuals, when fed to
//! `inverse_dynamics_with_loads`. Also: the load's generalised force equals the explicit
//! Jacobian transpose `J_pᵀF + J_θᵀM` built from `point_jacobian` (another route through dyn).

#![allow(clippy::unwrap_used)]

use approx::assert_relative_eq;
use biped_dyn::{
    Body, Data, Integrator, Method, Model, NQ, State, forward_dynamics, kinematics, point_jacobian,
    point_position, step,
};
use biped_sizing::{FootLoad2, add_foot_load, inverse_dynamics_with_loads};

fn torques(t: f64) -> [f64; 6] {
    [
        20.0 * (3.0 * t).sin(),
        -15.0 + 5.0 * t,
        8.0 * (5.0 * t).cos(),
        -10.0,
        12.0 * (2.0 * t).sin(),
        4.0,
    ]
}

#[test]
fn forward_then_inverse_returns_the_applied_torques() {
    let robot = biped_model::Robot::default_robot().unwrap();
    let model = Model::new(&robot).unwrap();
    let mut data = Data::new(&model);
    let integ = Integrator::new(Method::Rk4, 1e-3).unwrap();
    let mut q0 = model.standing_configuration(0.0);
    q0[3] = 0.3;
    q0[4] = -0.4;
    q0[5] = 0.1;
    q0[6] = -0.2;
    let mut s = State {
        t: 0.0,
        q: q0,
        qd: [0.0; NQ],
    };
    // The foot load: a fixed force at a foot-fixed point 5 cm ahead of the ankle, plus a free
    // moment, both constant in the world.
    let (f, m) = ([30.0, 250.0], 3.0);
    let local = [0.05, -0.04];
    let mut max_err: f64 = 0.0;
    let mut max_res: f64 = 0.0;
    for k in 0..300 {
        let mut applied = |model: &Model,
                           data: &Data,
                           t: f64,
                           _q: &[f64; NQ],
                           _qd: &[f64; NQ],
                           out: &mut [f64; NQ]| {
            let tau = torques(t);
            for i in 0..6 {
                out[3 + i] += tau[i];
            }
            let p = point_position(model, data, Body::RightFoot, local);
            add_foot_load(
                data,
                Body::RightFoot,
                &FootLoad2 {
                    force_n: f,
                    cop_m: p,
                    free_moment_nm: m,
                },
                out,
            );
        };
        if k % 10 == 0 {
            // q̈ by forward dynamics with the same generalised force, then inverse dynamics.
            kinematics(&model, &mut data, &s.q, &s.qd);
            let p = point_position(&model, &data, Body::RightFoot, local);
            let load = FootLoad2 {
                force_n: f,
                cop_m: p,
                free_moment_nm: m,
            };
            let mut qgen = [0.0; NQ];
            applied(&model, &data, s.t, &s.q, &s.qd, &mut qgen);
            let qdd = forward_dynamics(&model, &mut data, &s.q, &s.qd, &qgen).unwrap();
            let back = inverse_dynamics_with_loads(
                &model,
                &mut data,
                &s.q,
                &s.qd,
                &qdd,
                Some(&load),
                None,
            );
            let tau = torques(s.t);
            for i in 0..6 {
                max_err = max_err.max((back[3 + i] - tau[i]).abs());
            }
            for v in &back[..3] {
                max_res = max_res.max(v.abs());
            }
        }
        step(&model, &mut data, &integ, &mut s, &mut applied).unwrap();
    }
    // Round-off of a 9×9 Cholesky solve and product: 1e-9 N·m on torques of ~20 N·m.
    assert!(max_err < 1e-9, "torque error {max_err}");
    assert!(max_res < 1e-9, "residual {max_res}");
}

#[test]
fn foot_load_equals_explicit_jacobian_transpose() {
    let robot = biped_model::Robot::default_robot().unwrap();
    let model = Model::new(&robot).unwrap();
    let mut data = Data::new(&model);
    let q = [0.1, 0.8, 0.15, 0.4, -0.6, 0.2, -0.3, -0.1, -0.15];
    kinematics(&model, &mut data, &q, &[0.0; NQ]);
    for foot in [Body::RightFoot, Body::LeftFoot] {
        let p = point_position(&model, &data, foot, [0.07, -0.05]);
        let load = FootLoad2 {
            force_n: [-40.0, 600.0],
            cop_m: p,
            free_moment_nm: 2.5,
        };
        let mut a = [0.0; NQ];
        add_foot_load(&data, foot, &load, &mut a);
        let mut j = [[0.0; NQ]; 2];
        point_jacobian(&data, foot, p, &mut j);
        // The foot angle depends on q_UB and the leg's three joints (eq. 3.5).
        let legs = if foot == Body::RightFoot {
            [3, 4, 5]
        } else {
            [6, 7, 8]
        };
        for i in 0..NQ {
            let jt = if i == 2 || legs.contains(&i) {
                1.0
            } else {
                0.0
            };
            let b =
                j[0][i] * load.force_n[0] + j[1][i] * load.force_n[1] + jt * load.free_moment_nm;
            assert_relative_eq!(a[i], b, epsilon = 1e-10);
        }
        // Finite differences of the point's position give the Jacobian (third route).
        for i in 0..NQ {
            let h = 1e-6;
            let (mut qp, mut qm) = (q, q);
            qp[i] += h;
            qm[i] -= h;
            let mut d2 = Data::new(&model);
            kinematics(&model, &mut d2, &qp, &[0.0; NQ]);
            let pp = point_position(&model, &d2, foot, [0.07, -0.05]);
            kinematics(&model, &mut d2, &qm, &[0.0; NQ]);
            let pm = point_position(&model, &d2, foot, [0.07, -0.05]);
            assert_relative_eq!(j[0][i], (pp[0] - pm[0]) / (2.0 * h), epsilon = 1e-6);
            assert_relative_eq!(j[1][i], (pp[1] - pm[1]) / (2.0 * h), epsilon = 1e-6);
        }
    }
}
