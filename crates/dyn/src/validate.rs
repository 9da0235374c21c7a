//! Residuals of the identities that check the dynamics (report eq. 3.2–3.27), computed at
//! seeded pseudo-random states, for the reproduction report (`cargo xtask reproduce`):
//! Ḋ − 2C skew (Ḋ by central differences), J and J̇q̇ against finite differences,
//! T = ½q̇ᵀDq̇ against the body sum, D and Cq̇ + G against the Euler–Lagrange equations by
//! finite differences of an independent T and V (positions written out segment by segment
//! from the robot description, velocities by dual numbers), free-flight RK4 energy drift and
//! angular momentum about the COM. The integration tests check the same identities with
//! their own code; this module only measures them.

use rand_chacha::ChaCha8Rng;
use rand_core::{RngCore, SeedableRng};

use crate::data::{Data, State};
use crate::dynamics::compute_terms;
use crate::energy::{angular_momentum_about_com, kinetic_energy, potential_energy};
use crate::integrate::{Integrator, Method, NoForce, run};
use crate::kinematics::kinematics;
use crate::mass::coriolis_matrix;
use crate::model::{Model, NB, NQ};

/// The measured residuals (largest over the sampled states).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Validation {
    /// Number of random states sampled.
    pub samples: usize,
    /// max |(Ḋ − 2C) + (Ḋ − 2C)ᵀ| (skew symmetry).
    pub skew: f64,
    /// Smallest Cholesky pivot² seen (D positive definite when > 0), kg·m² or kg.
    pub min_pivot: f64,
    /// max |J − ∂x_seg/∂q (FD)|.
    pub jacobian: f64,
    /// max |J̇q̇ − d(Jq̇)/dt (FD)|, m/s².
    pub jdot_qd: f64,
    /// max |T_bodies − ½q̇ᵀDq̇| / T.
    pub kinetic: f64,
    /// max |D − ∂²T/∂q̇²| (independent T).
    pub mass_vs_lagrange: f64,
    /// max |C q̇ + G − Euler–Lagrange by finite differences| (independent T, V), N or N·m.
    pub bias_vs_lagrange: f64,
    /// RK4, dt 1e-4, 1 s free flight: |ΔE| / (T + |V|).
    pub energy_drift: f64,
    /// Same run: |ΔH_com| / (1 + |H_com|).
    pub momentum_drift: f64,
}

/// Uniform in [0, 1) from the project's recipe (ChaCha8, 53 bits).
fn uniform(rng: &mut ChaCha8Rng) -> f64 {
    (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64
}

fn shift(q: &[f64; NQ], h: f64, dir: &[f64; NQ]) -> [f64; NQ] {
    std::array::from_fn(|i| q[i] + h * dir[i])
}

fn unit(i: usize) -> [f64; NQ] {
    std::array::from_fn(|k| if k == i { 1.0 } else { 0.0 })
}

/// Independent kinetic and potential energy of `robot` at (q, q̇): positions written out
/// segment by segment, velocities by forward-mode dual numbers.
fn energies(robot: &biped_model::Robot, q: &[f64; NQ], qd: &[f64; NQ]) -> (f64, f64) {
    type D = (f64, f64);
    let add = |a: D, b: D| (a.0 + b.0, a.1 + b.1);
    let place = |o: [D; 2], th: D, r: [f64; 2]| -> [D; 2] {
        let (s, c) = th.0.sin_cos();
        let (ds, dc) = (th.1 * c, -th.1 * s);
        [
            (o[0].0 + c * r[0] - s * r[1], o[0].1 + dc * r[0] - ds * r[1]),
            (o[1].0 + s * r[0] + c * r[1], o[1].1 + ds * r[0] + dc * r[1]),
        ]
    };
    let z: [D; NQ] = std::array::from_fn(|i| (q[i], qd[i]));
    let s = &robot.segments;
    let (lt, ls) = (robot.thigh_length_m(), robot.shank_length_m());
    let hip = [z[0], z[1]];
    let mut bodies = vec![(&s.trunk, place(hip, z[2], s.trunk.com_m), z[2])];
    for (h, k, a) in [(3, 4, 5), (6, 7, 8)] {
        let a1 = add(z[2], z[h]);
        let a2 = add(a1, z[k]);
        let a3 = add(a2, z[a]);
        let knee = place(hip, a1, [0.0, -lt]);
        let ankle = place(knee, a2, [0.0, -ls]);
        bodies.push((&s.thigh, place(hip, a1, s.thigh.com_m), a1));
        bodies.push((&s.shank, place(knee, a2, s.shank.com_m), a2));
        bodies.push((&s.foot, place(ankle, a3, s.foot.com_m), a3));
    }
    let mut t = 0.0;
    let mut v = 0.0;
    for (seg, p, th) in bodies {
        t += 0.5
            * (seg.mass_kg * (p[0].1 * p[0].1 + p[1].1 * p[1].1) + seg.inertia_kgm2 * th.1 * th.1);
        v += seg.mass_kg * robot.gravity_mps2 * p[1].0;
    }
    (t, v)
}

/// Measures every residual at `samples` states drawn from `seed`.
#[allow(clippy::needless_range_loop)]
pub fn validate(
    robot: &biped_model::Robot,
    model: &Model,
    seed: u64,
    samples: usize,
) -> Validation {
    let mut data = Data::new(model);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut out = Validation {
        samples,
        min_pivot: f64::INFINITY,
        ..Validation::default()
    };
    let tkin = |q: &[f64; NQ], v: &[f64; NQ]| energies(robot, q, v).0;
    for _ in 0..samples {
        let q: [f64; NQ] = std::array::from_fn(|i| match i {
            0 => uniform(&mut rng) - 0.5,
            1 => 0.5 + uniform(&mut rng),
            _ => 3.0 * (uniform(&mut rng) - 0.5),
        });
        let qd: [f64; NQ] =
            std::array::from_fn(|i| if i < 2 { 2.0 } else { 6.0 } * (uniform(&mut rng) - 0.5));
        let h = 1e-6;
        compute_terms(model, &mut data, &shift(&q, h, &qd), &qd);
        let dp = data.d;
        compute_terms(model, &mut data, &shift(&q, -h, &qd), &qd);
        let dm = data.d;
        compute_terms(model, &mut data, &q, &qd);
        let c = coriolis_matrix(model, &data);
        for i in 0..NQ {
            for k in 0..NQ {
                let nik = (dp[i + NQ * k] - dm[i + NQ * k]) / (2.0 * h) - 2.0 * c[i][k];
                let nki = (dp[k + NQ * i] - dm[k + NQ * i]) / (2.0 * h) - 2.0 * c[k][i];
                out.skew = out.skew.max((nik + nki).abs());
            }
        }
        let mut l = [0.0; NQ * NQ];
        let mut b = [0.0; NQ];
        let mut scratch = crate::solve::Scratch::new();
        if crate::solve::cholesky_solve_in_place(&data.d, &mut l, &mut b, &mut scratch).is_ok() {
            for i in 0..NQ {
                out.min_pivot = out.min_pivot.min(l[i + NQ * i] * l[i + NQ * i]);
            }
        } else {
            out.min_pivot = f64::NAN;
        }
        let quad: f64 = 0.5
            * (0..NQ)
                .map(|r| qd[r] * (0..NQ).map(|k| data.d[r + NQ * k] * qd[k]).sum::<f64>())
                .sum::<f64>();
        let t = kinetic_energy(model, &data);
        out.kinetic = out.kinetic.max((t - quad).abs() / t);
        // D against ∂²T/∂q̇² of the independent T (exact for a quadratic form).
        for i in 0..NQ {
            for k in 0..NQ {
                let (ep, em) = (
                    shift(&unit(i), 1.0, &unit(k)),
                    shift(&unit(i), -1.0, &unit(k)),
                );
                let dik = (tkin(&q, &ep) - tkin(&q, &em)) / 2.0;
                out.mass_vs_lagrange = out.mass_vs_lagrange.max((data.d[i + NQ * k] - dik).abs());
            }
        }
        // C q̇ + G against the Euler–Lagrange equations by central differences.
        let he = 1e-5;
        let mom = |qq: &[f64; NQ]| -> [f64; NQ] {
            std::array::from_fn(|i| {
                (tkin(qq, &shift(&qd, 1.0, &unit(i))) - tkin(qq, &shift(&qd, -1.0, &unit(i)))) / 2.0
            })
        };
        let (pp, pm) = (mom(&shift(&q, he, &qd)), mom(&shift(&q, -he, &qd)));
        for i in 0..NQ {
            let (qp, qm) = (shift(&q, he, &unit(i)), shift(&q, -he, &unit(i)));
            let (tp, vp) = energies(robot, &qp, &qd);
            let (tm, vm) = energies(robot, &qm, &qd);
            let el = (pp[i] - pm[i]) / (2.0 * he) - (tp - tm) / (2.0 * he) + (vp - vm) / (2.0 * he);
            out.bias_vs_lagrange = out
                .bias_vs_lagrange
                .max((data.cqd[i] + data.g[i] - el).abs());
        }
        // J and J̇q̇ against finite differences.
        kinematics(model, &mut data, &q, &qd);
        let (jac, bias) = (data.com_jac, data.com_acc_bias);
        for i in 0..NQ {
            kinematics(model, &mut data, &shift(&q, h, &unit(i)), &qd);
            let pp = data.com_pos_m;
            kinematics(model, &mut data, &shift(&q, -h, &unit(i)), &qd);
            let pm = data.com_pos_m;
            for j in 0..NB {
                for a in 0..2 {
                    out.jacobian = out
                        .jacobian
                        .max((jac[j][a][i] - (pp[j][a] - pm[j][a]) / (2.0 * h)).abs());
                }
            }
        }
        kinematics(model, &mut data, &shift(&q, h, &qd), &qd);
        let vp = data.com_vel;
        kinematics(model, &mut data, &shift(&q, -h, &qd), &qd);
        let vm = data.com_vel;
        for j in 0..NB {
            for a in 0..2 {
                out.jdot_qd = out
                    .jdot_qd
                    .max((bias[j][a] - (vp[j][a] - vm[j][a]) / (2.0 * h)).abs());
            }
        }
    }
    // Free flight, RK4, 1 s at dt = 1e-4.
    let q0: [f64; NQ] = [0.0, 1.0, 0.1, 0.3, -0.4, 0.2, -0.2, -0.8, 0.1];
    let qd0: [f64; NQ] = [0.5, 1.0, 0.8, -2.0, 1.5, 3.0, 2.0, -1.0, -2.5];
    kinematics(model, &mut data, &q0, &qd0);
    let e0 = kinetic_energy(model, &data) + potential_energy(model, &data);
    let scale = kinetic_energy(model, &data) + potential_energy(model, &data).abs();
    let h0 = angular_momentum_about_com(model, &data);
    let mut s = State {
        t: 0.0,
        q: q0,
        qd: qd0,
    };
    let ok = Integrator::new(Method::Rk4, 1e-4)
        .and_then(|integ| run(model, &mut data, &integ, &mut s, 10_000, &mut NoForce));
    if ok.is_ok() {
        kinematics(model, &mut data, &s.q, &s.qd);
        let e1 = kinetic_energy(model, &data) + potential_energy(model, &data);
        out.energy_drift = (e1 - e0).abs() / scale;
        out.momentum_drift =
            (angular_momentum_about_com(model, &data) - h0).abs() / (1.0 + h0.abs());
    } else {
        out.energy_drift = f64::NAN;
        out.momentum_drift = f64::NAN;
    }
    out
}
