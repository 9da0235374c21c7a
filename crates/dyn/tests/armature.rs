//! Joint armature (reflected rotor inertia, issue 25): D(q) gains a_k on the diagonal at the
//! joint coordinates and nothing else (closed form: the rotor of joint k spins at N q̇_k, so
//! its energy is ½ J N² q̇_k² = ½ a_k q̇_k², MuJoCo's armature); the composite assembly and
//! the body-by-body sum of eq. 3.27 still agree; T = ½ q̇ᵀ D q̇ with the rotor term; RK4
//! conserves the energy with it in free flight; a zero armature gives D bit for bit.
#![allow(clippy::unwrap_used, clippy::needless_range_loop)]

mod common;

use approx::assert_relative_eq;
use biped_dyn::{Data, Model, NQ, compute_terms, kinetic_energy, mass_matrix_body_sum};
use biped_model::{JointArmature, Robot};
use common::*;

/// Hip, knee, ankle: a geared rotor's J N² of the size of the catalogue's MyActuator RMD-X8-120
/// (1.5 kg·cm² × 19.61²) and smaller ones (any positive values serve the identities).
const ARM: [f64; 3] = [0.0577, 0.031, 0.012];

fn with_armature() -> (Robot, Model, Data) {
    let mut robot = Robot::default_robot().unwrap();
    robot.joint_armature_kgm2 = Some(JointArmature {
        hip_kgm2: ARM[0],
        knee_kgm2: ARM[1],
        ankle_kgm2: ARM[2],
    });
    let model = Model::new(&robot).unwrap();
    let data = Data::new(&model);
    (robot, model, data)
}

#[test]
fn armature_adds_to_the_joint_diagonal_only() {
    let (_, m0, mut d0) = setup();
    let (_, m1, mut d1) = with_armature();
    let mut r = rng(31);
    for _ in 0..100 {
        let q = random_q(&mut r);
        let qd = random_qd(&mut r);
        compute_terms(&m0, &mut d0, &q, &qd);
        compute_terms(&m1, &mut d1, &q, &qd);
        for c in 0..NQ {
            for rr in 0..NQ {
                let add = if rr == c && c >= 3 {
                    ARM[(c - 3) % 3]
                } else {
                    0.0
                };
                // Exact off the diagonal; one rounding of the sum on it.
                assert_relative_eq!(
                    d1.d[rr + NQ * c],
                    d0.d[rr + NQ * c] + add,
                    max_relative = 1e-15
                );
            }
        }
        // Bias terms do not depend on a constant diagonal inertia.
        assert_eq!(d1.cqd, d0.cqd);
        assert_eq!(d1.g, d0.g);
    }
}

#[test]
fn zero_armature_leaves_the_mass_matrix_bit_for_bit() {
    let (_, m0, mut d0) = setup();
    let mut robot = Robot::default_robot().unwrap();
    robot.joint_armature_kgm2 = Some(JointArmature {
        hip_kgm2: 0.0,
        knee_kgm2: 0.0,
        ankle_kgm2: 0.0,
    });
    let m1 = Model::new(&robot).unwrap();
    let mut d1 = Data::new(&m1);
    let mut r = rng(32);
    let q = random_q(&mut r);
    let qd = random_qd(&mut r);
    compute_terms(&m0, &mut d0, &q, &qd);
    compute_terms(&m1, &mut d1, &q, &qd);
    assert_eq!(d0.d, d1.d);
}

#[test]
fn body_sum_and_energy_include_the_rotor() {
    let (_, model, mut data) = with_armature();
    let mut r = rng(33);
    for _ in 0..100 {
        let q = random_q(&mut r);
        let qd = random_qd(&mut r);
        compute_terms(&model, &mut data, &q, &qd);
        let composite = data.d;
        mass_matrix_body_sum(&model, &mut data);
        for k in 0..NQ * NQ {
            assert_relative_eq!(
                data.d[k],
                composite[k],
                epsilon = 1e-12,
                max_relative = 1e-12
            );
        }
        let dq = d_times(&data, &qd);
        let quad: f64 = 0.5 * (0..NQ).map(|i| qd[i] * dq[i]).sum::<f64>();
        assert_relative_eq!(kinetic_energy(&model, &data), quad, max_relative = 1e-12);
    }
}

#[test]
fn rk4_conserves_energy_with_armature_in_free_flight() {
    let (_, model, mut data) = with_armature();
    let mut r = rng(34);
    let (q0, qd0) = (random_q(&mut r), random_qd(&mut r));
    let (_, drift) = rk4_free_flight_1s(&model, &mut data, q0, qd0);
    // The same bound as without armature (free_flight.rs): RK4's O(h⁴) over 1 s.
    assert!(drift < 1e-8, "energy drift {drift}");
}

#[test]
fn a_negative_or_non_finite_armature_is_refused_with_its_field() {
    for (v, what) in [(-0.01, "≥ 0"), (f64::NAN, "")] {
        let mut robot = Robot::default_robot().unwrap();
        robot.joint_armature_kgm2 = Some(JointArmature {
            hip_kgm2: 0.0,
            knee_kgm2: v,
            ankle_kgm2: 0.0,
        });
        let e = Model::new(&robot).unwrap_err().to_string();
        assert!(e.contains("joint_armature_kgm2.knee_kgm2"), "{e}");
        assert!(e.contains(what), "{e}");
    }
}
