//! Identities of the assembled terms (report eq. 3.13, 3.27): D symmetric positive
//! definite, Ḋ − 2C skew-symmetric (Ḋ by central finite differences along q̇), J and J̇q̇
//! against finite differences of the COM positions, point Jacobians against finite
//! differences, T = ½ q̇ᵀ D q̇ against the sum over bodies (eq. 3.4). Seeds fixed.
#![allow(clippy::unwrap_used, clippy::needless_range_loop)] // tests: unwrap is the assertion; indices mirror the equations

mod common;

use approx::assert_relative_eq;
use biped_dyn::{
    Body, NB, NQ, compute_terms, coriolis_matrix, kinematics, kinetic_energy,
    point_bias_acceleration, point_jacobian, point_position, point_velocity,
};
use common::*;
use nalgebra::SMatrix;

#[test]
fn mass_matrix_is_symmetric_positive_definite() {
    let (_, model, mut data) = setup();
    let mut r = rng(1);
    for _ in 0..200 {
        let q = random_q(&mut r);
        compute_terms(&model, &mut data, &q, &[0.0; NQ]);
        let d = SMatrix::<f64, 9, 9>::from_column_slice(&data.d);
        // Symmetric to rounding (assembled upper, mirrored: exactly).
        assert_relative_eq!(d, d.transpose(), epsilon = 0.0);
        // Positive definite: smallest eigenvalue (nalgebra, an independent solver) > 0.
        let eig = d.symmetric_eigen().eigenvalues;
        assert!(
            eig.min() > 1e-6,
            "min eigenvalue {} at q = {q:?}",
            eig.min()
        );
        // Translational block is the total mass (closed form).
        assert_relative_eq!(d[(0, 0)], model.total_mass_kg, max_relative = 1e-14);
        assert_relative_eq!(d[(1, 1)], model.total_mass_kg, max_relative = 1e-14);
        assert_relative_eq!(d[(0, 1)], 0.0);
    }
}

#[test]
fn d_dot_minus_two_c_is_skew() {
    let (_, model, mut data) = setup();
    let mut r = rng(2);
    let h = 1e-6;
    for _ in 0..50 {
        let q = random_q(&mut r);
        let qd = random_qd(&mut r);
        compute_terms(&model, &mut data, &shift(&q, h, &qd), &qd);
        let dp = data.d;
        compute_terms(&model, &mut data, &shift(&q, -h, &qd), &qd);
        let dm = data.d;
        compute_terms(&model, &mut data, &q, &qd);
        let c = coriolis_matrix(&model, &data);
        // C q̇ from the matrix equals the matrix-free C q̇ used by the dynamics.
        for i in 0..NQ {
            let cq: f64 = (0..NQ).map(|k| c[i][k] * qd[k]).sum();
            assert_relative_eq!(cq, data.cqd[i], epsilon = 1e-10, max_relative = 1e-10);
        }
        let mut worst: f64 = 0.0;
        for i in 0..NQ {
            for k in 0..NQ {
                let ddot = (dp[i + NQ * k] - dm[i + NQ * k]) / (2.0 * h);
                let n_ik = ddot - 2.0 * c[i][k];
                let ddot_t = (dp[k + NQ * i] - dm[k + NQ * i]) / (2.0 * h);
                let n_ki = ddot_t - 2.0 * c[k][i];
                worst = worst.max((n_ik + n_ki).abs());
            }
        }
        // FD error ~ h²·|D⃛| + eps·|D|/h ≈ 1e-9.
        assert!(worst < 1e-6, "N + Nᵀ max |entry| = {worst}");
    }
}

#[test]
fn com_jacobian_and_bias_match_finite_differences() {
    let (_, model, mut data) = setup();
    let mut r = rng(3);
    let h = 1e-6;
    for _ in 0..50 {
        let q = random_q(&mut r);
        let qd = random_qd(&mut r);
        kinematics(&model, &mut data, &q, &qd);
        let jac = data.com_jac;
        let vel = data.com_vel;
        let bias = data.com_acc_bias;
        for i in 0..NQ {
            kinematics(&model, &mut data, &shift(&q, h, &unit(i)), &qd);
            let pp = data.com_pos_m;
            kinematics(&model, &mut data, &shift(&q, -h, &unit(i)), &qd);
            let pm = data.com_pos_m;
            for j in 0..NB {
                for a in 0..2 {
                    let fd = (pp[j][a] - pm[j][a]) / (2.0 * h);
                    assert_relative_eq!(jac[j][a][i], fd, epsilon = 1e-8);
                }
            }
        }
        // ṗ = J q̇.
        for j in 0..NB {
            for a in 0..2 {
                let jv: f64 = (0..NQ).map(|i| jac[j][a][i] * qd[i]).sum();
                assert_relative_eq!(vel[j][a], jv, epsilon = 1e-12);
            }
        }
        // J̇q̇ = d/dt (J q̇) along q̇ at fixed q̇: central difference of the velocity.
        kinematics(&model, &mut data, &shift(&q, h, &qd), &qd);
        let vp = data.com_vel;
        kinematics(&model, &mut data, &shift(&q, -h, &qd), &qd);
        let vm = data.com_vel;
        for j in 0..NB {
            for a in 0..2 {
                let fd = (vp[j][a] - vm[j][a]) / (2.0 * h);
                assert_relative_eq!(bias[j][a], fd, epsilon = 1e-6);
            }
        }
    }
}

#[test]
fn point_kinematics_of_heel_and_toe_match_finite_differences() {
    let (_, model, mut data) = setup();
    let mut r = rng(4);
    let h = 1e-6;
    for _ in 0..30 {
        let q = random_q(&mut r);
        let qd = random_qd(&mut r);
        for body in [
            Body::RightFoot,
            Body::LeftFoot,
            Body::Trunk,
            Body::LeftShank,
        ] {
            for local in [model.heel_m, model.toe_m] {
                kinematics(&model, &mut data, &q, &qd);
                let p = point_position(&model, &data, body, local);
                let v = point_velocity(&data, body, p);
                let a = point_bias_acceleration(&data, body, p);
                let mut jac = [[0.0; NQ]; 2];
                point_jacobian(&data, body, p, &mut jac);
                for i in 0..NQ {
                    kinematics(&model, &mut data, &shift(&q, h, &unit(i)), &qd);
                    let pp = point_position(&model, &data, body, local);
                    kinematics(&model, &mut data, &shift(&q, -h, &unit(i)), &qd);
                    let pm = point_position(&model, &data, body, local);
                    for k in 0..2 {
                        assert_relative_eq!(jac[k][i], (pp[k] - pm[k]) / (2.0 * h), epsilon = 1e-8);
                    }
                }
                kinematics(&model, &mut data, &shift(&q, h, &qd), &qd);
                let pp = point_position(&model, &data, body, local);
                let vp = point_velocity(&data, body, pp);
                kinematics(&model, &mut data, &shift(&q, -h, &qd), &qd);
                let pm = point_position(&model, &data, body, local);
                let vm = point_velocity(&data, body, pm);
                for k in 0..2 {
                    assert_relative_eq!(v[k], (pp[k] - pm[k]) / (2.0 * h), epsilon = 1e-7);
                    assert_relative_eq!(a[k], (vp[k] - vm[k]) / (2.0 * h), epsilon = 1e-6);
                }
            }
        }
    }
}

#[test]
fn kinetic_energy_is_half_qd_d_qd() {
    let (_, model, mut data) = setup();
    let mut r = rng(5);
    for _ in 0..200 {
        let q = random_q(&mut r);
        let qd = random_qd(&mut r);
        compute_terms(&model, &mut data, &q, &qd);
        let dq = d_times(&data, &qd);
        let quad: f64 = 0.5 * (0..NQ).map(|i| qd[i] * dq[i]).sum::<f64>();
        assert_relative_eq!(kinetic_energy(&model, &data), quad, max_relative = 1e-12);
    }
}

#[test]
fn tree_ltl_and_faer_give_the_same_accelerations() {
    // Two factorisations (dense faer LLᵀ, sparse Featherstone LTL) of the same D, and D q̈
    // reproducing the right-hand side.
    let (_, model, mut data) = setup();
    let tree = model.clone().with_solver(biped_dyn::solve::Solver::TreeLtl);
    let mut r = rng(6);
    for _ in 0..100 {
        let q = random_q(&mut r);
        let qd = random_qd(&mut r);
        let tau: [f64; NQ] = std::array::from_fn(|_| 100.0 * (uniform(&mut r) - 0.5));
        let a = biped_dyn::forward_dynamics(&model, &mut data, &q, &qd, &tau).unwrap();
        let b = biped_dyn::forward_dynamics(&tree, &mut data, &q, &qd, &tau).unwrap();
        let back = biped_dyn::inverse_dynamics(&model, &mut data, &q, &qd, &b);
        for i in 0..NQ {
            assert_relative_eq!(a[i], b[i], epsilon = 1e-9, max_relative = 1e-10);
            assert_relative_eq!(back[i], tau[i], epsilon = 1e-9);
        }
    }
}

#[test]
fn composite_assembly_equals_body_sum_of_eq_3_27() {
    // Two assemblies of the same sums: composite (default) vs body by body (eq. 3.27), and
    // the composite C q̇, G vs the Jacobian projections of bias.rs.
    let (_, model, mut data) = setup();
    let mut r = rng(7);
    for _ in 0..100 {
        let q = random_q(&mut r);
        let qd = random_qd(&mut r);
        compute_terms(&model, &mut data, &q, &qd);
        let (d1, c1, g1) = (data.d, data.cqd, data.g);
        biped_dyn::mass_matrix_body_sum(&model, &mut data);
        biped_dyn::bias_forces(&model, &mut data);
        for i in 0..NQ * NQ {
            assert_relative_eq!(d1[i], data.d[i], epsilon = 1e-12);
        }
        for i in 0..NQ {
            assert_relative_eq!(c1[i], data.cqd[i], epsilon = 1e-11);
            assert_relative_eq!(g1[i], data.g[i], epsilon = 1e-11);
        }
    }
}
