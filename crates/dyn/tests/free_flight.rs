//! Free flight (no contact, no torque): the centre of mass falls at g (Newton: the only
//! external force is the weight), RK4 conserves the mechanical energy (drift < 1e-8 relative
//! over 1 s at dt = 1e-4), the angular momentum about the COM is conserved (no external
//! moment about the COM), and the COM follows y0 + v0 t − ½ g t² (closed form).
#![allow(clippy::unwrap_used, clippy::needless_range_loop)] // tests: unwrap is the assertion; indices mirror the equations

mod common;

use approx::assert_relative_eq;
use biped_dyn::{
    Integrator, Method, NB, NQ, NoForce, State, angular_momentum_about_com, center_of_mass,
    compute_terms, forward_dynamics, linear_momentum, run,
};
use common::*;

#[test]
fn com_acceleration_is_minus_g_at_random_states() {
    let (_, model, mut data) = setup();
    let mut r = rng(21);
    for _ in 0..100 {
        let q = random_q(&mut r);
        let qd = random_qd(&mut r);
        let qdd = forward_dynamics(&model, &mut data, &q, &qd, &[0.0; NQ]).unwrap();
        // COM acceleration = Σ m_j (J_j q̈ + J̇_j q̇) / M.
        let mut a = [0.0; 2];
        for j in 0..NB {
            for k in 0..2 {
                let jq: f64 = (0..NQ).map(|i| data.com_jac[j][k][i] * qdd[i]).sum();
                a[k] += model.mass_kg[j] * (jq + data.com_acc_bias[j][k]);
            }
        }
        assert_relative_eq!(a[0] / model.total_mass_kg, 0.0, epsilon = 1e-10);
        assert_relative_eq!(
            a[1] / model.total_mass_kg,
            -model.gravity_mps2,
            epsilon = 1e-10
        );
    }
}

#[test]
fn rk4_conserves_energy_and_momenta_in_free_flight() {
    let (_, model, mut data) = setup();
    let mut r = rng(22);
    let q0 = random_q(&mut r);
    let qd0 = random_qd(&mut r);
    compute_terms(&model, &mut data, &q0, &qd0);
    let h0 = angular_momentum_about_com(&model, &data);
    let c0 = center_of_mass(&model, &data);
    let p0 = linear_momentum(&model, &data);
    let (s, drift) = rk4_free_flight_1s(&model, &mut data, q0, qd0);
    assert_relative_eq!(s.t, 1.0, epsilon = 1e-9);
    println!("RK4 1 s, dt 1e-4: relative energy drift {drift:.2e}");
    assert!(drift < 1e-8, "energy drift {drift}");
    let h1 = angular_momentum_about_com(&model, &data);
    assert_relative_eq!(h1, h0, epsilon = 1e-8 * (1.0 + h0.abs()));
    let c1 = center_of_mass(&model, &data);
    let (m, g) = (model.total_mass_kg, model.gravity_mps2);
    assert_relative_eq!(c1[0], c0[0] + p0[0] / m, epsilon = 1e-9);
    assert_relative_eq!(c1[1], c0[1] + p0[1] / m - 0.5 * g, epsilon = 1e-9);
}

#[test]
fn euler_variants_are_first_order_consistent_with_rk4() {
    // Halving the step halves the Euler error against an RK4 reference (first order).
    let (_, model, mut data) = setup();
    let mut r = rng(23);
    let q0 = random_q(&mut r);
    let qd0 = random_qd(&mut r);
    let end = |method, dt: f64, data: &mut biped_dyn::Data| {
        let integ = Integrator::new(method, dt).unwrap();
        let mut s = State {
            t: 0.0,
            q: q0,
            qd: qd0,
        };
        run(
            &model,
            data,
            &integ,
            &mut s,
            (0.1 / dt).round() as usize,
            &mut NoForce,
        )
        .unwrap();
        s
    };
    let reference = end(Method::Rk4, 1e-4, &mut data);
    for method in [Method::ExplicitEuler, Method::SemiImplicitEuler] {
        let err = |s: State| {
            (0..NQ)
                .map(|i| (s.q[i] - reference.q[i]).abs())
                .fold(0.0, f64::max)
        };
        let e1 = err(end(method, 1e-3, &mut data));
        let e2 = err(end(method, 5e-4, &mut data));
        let ratio = e1 / e2;
        assert!(
            (1.7..2.3).contains(&ratio),
            "{method:?}: error ratio {ratio}"
        );
    }
}
