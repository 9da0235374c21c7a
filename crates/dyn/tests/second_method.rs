//! D, C q̇ and G against a second, independent method: the Euler–Lagrange equations
//! evaluated by finite differences of T and V (issue 4; report eq. 3.2–3.9):
//! D = ∂²T/∂q̇², C q̇ + G = (∂²T/∂q̇∂q) q̇ − ∂T/∂q + ∂V/∂q.
//!
//! T and V are computed here from scratch, straight from the robot description (not from
//! `Model` or the crate's kinematics): body positions written out segment by segment
//! (eq. 3.5, errata 1), velocities by forward-mode dual numbers (exact derivatives of those
//! positions along q̇). Since T is quadratic in q̇, its q̇-derivatives by differences of unit
//! size are exact up to rounding; the q-derivatives use central differences (h = 1e-5).
#![allow(clippy::unwrap_used, clippy::needless_range_loop)] // tests: unwrap is the assertion; indices mirror the equations

mod common;

use std::ops::{Add, Mul, Sub};

use approx::assert_relative_eq;
use biped_dyn::{NQ, compute_terms};
use common::*;

/// a + b·ε with ε² = 0.
#[derive(Clone, Copy, Debug)]
struct Dual(f64, f64);
impl Add for Dual {
    type Output = Dual;
    fn add(self, o: Dual) -> Dual {
        Dual(self.0 + o.0, self.1 + o.1)
    }
}
impl Sub for Dual {
    type Output = Dual;
    fn sub(self, o: Dual) -> Dual {
        Dual(self.0 - o.0, self.1 - o.1)
    }
}
impl Mul<f64> for Dual {
    type Output = Dual;
    fn mul(self, k: f64) -> Dual {
        Dual(self.0 * k, self.1 * k)
    }
}
impl Mul for Dual {
    type Output = Dual;
    fn mul(self, o: Dual) -> Dual {
        Dual(self.0 * o.0, self.0 * o.1 + self.1 * o.0)
    }
}
fn sin(a: Dual) -> Dual {
    Dual(a.0.sin(), a.1 * a.0.cos())
}
fn cos(a: Dual) -> Dual {
    Dual(a.0.cos(), -a.1 * a.0.sin())
}

/// o + R(θ)·(rx, ry).
fn place(o: [Dual; 2], th: Dual, r: [f64; 2]) -> [Dual; 2] {
    let (c, s) = (cos(th), sin(th));
    [o[0] + c * r[0] - s * r[1], o[1] + s * r[0] + c * r[1]]
}

/// (mass, inertia, COM position, angle) of the seven bodies as dual numbers.
fn bodies(robot: &biped_model::Robot, q: [Dual; NQ]) -> Vec<(f64, f64, [Dual; 2], Dual)> {
    let s = &robot.segments;
    let lt = robot.thigh_length_m();
    let ls = robot.shank_length_m();
    let hip = [q[0], q[1]];
    let mut out = vec![(
        s.trunk.mass_kg,
        s.trunk.inertia_kgm2,
        place(hip, q[2], s.trunk.com_m),
        q[2],
    )];
    for (h, k, a) in [(3, 4, 5), (6, 7, 8)] {
        let a1 = q[2] + q[h];
        let a2 = a1 + q[k];
        let a3 = a2 + q[a];
        let knee = place(hip, a1, [0.0, -lt]);
        let ankle = place(knee, a2, [0.0, -ls]);
        out.push((
            s.thigh.mass_kg,
            s.thigh.inertia_kgm2,
            place(hip, a1, s.thigh.com_m),
            a1,
        ));
        out.push((
            s.shank.mass_kg,
            s.shank.inertia_kgm2,
            place(knee, a2, s.shank.com_m),
            a2,
        ));
        out.push((
            s.foot.mass_kg,
            s.foot.inertia_kgm2,
            place(ankle, a3, s.foot.com_m),
            a3,
        ));
    }
    out
}

fn duals(q: &[f64; NQ], qd: &[f64; NQ]) -> [Dual; NQ] {
    std::array::from_fn(|i| Dual(q[i], qd[i]))
}

/// T(q, q̇), eq. 3.4/3.6, from the independent kinematics.
fn kinetic(robot: &biped_model::Robot, q: &[f64; NQ], qd: &[f64; NQ]) -> f64 {
    bodies(robot, duals(q, qd))
        .iter()
        .map(|(m, i, p, th)| 0.5 * (m * (p[0].1 * p[0].1 + p[1].1 * p[1].1) + i * th.1 * th.1))
        .sum()
}

/// V(q), eq. 3.7–3.8.
fn potential(robot: &biped_model::Robot, q: &[f64; NQ]) -> f64 {
    bodies(robot, duals(q, &[0.0; NQ]))
        .iter()
        .map(|(m, _, p, _)| m * robot.gravity_mps2 * p[1].0)
        .sum()
}

/// ∂T/∂q̇ (exact for a quadratic form: difference of unit steps).
fn momentum(robot: &biped_model::Robot, q: &[f64; NQ], qd: &[f64; NQ]) -> [f64; NQ] {
    std::array::from_fn(|i| {
        (kinetic(robot, q, &shift(qd, 1.0, &unit(i)))
            - kinetic(robot, q, &shift(qd, -1.0, &unit(i))))
            / 2.0
    })
}

#[test]
fn mass_matrix_equals_hessian_of_kinetic_energy() {
    let (robot, model, mut data) = setup();
    let mut r = rng(11);
    for _ in 0..20 {
        let q = random_q(&mut r);
        compute_terms(&model, &mut data, &q, &[0.0; NQ]);
        for i in 0..NQ {
            for k in 0..NQ {
                let mut ep = unit(i);
                let mut em = unit(i);
                ep[k] += 1.0;
                em[k] -= 1.0;
                // T(e_i + e_k) − T(e_i − e_k) = 2 D_ik for T = ½ q̇ᵀ D q̇.
                let dik = (kinetic(&robot, &q, &ep) - kinetic(&robot, &q, &em)) / 2.0;
                assert_relative_eq!(
                    data.d[i + NQ * k],
                    dik,
                    epsilon = 1e-12,
                    max_relative = 1e-12
                );
            }
        }
    }
}

#[test]
fn bias_forces_equal_euler_lagrange_by_finite_differences() {
    let (robot, model, mut data) = setup();
    let mut r = rng(12);
    let h = 1e-5;
    let mut worst_c: f64 = 0.0;
    let mut worst_g: f64 = 0.0;
    for _ in 0..20 {
        let q = random_q(&mut r);
        let qd = random_qd(&mut r);
        compute_terms(&model, &mut data, &q, &qd);
        // (∂²T/∂q̇∂q) q̇: derivative of the momentum along q̇ at fixed q̇.
        let pp = momentum(&robot, &shift(&q, h, &qd), &qd);
        let pm = momentum(&robot, &shift(&q, -h, &qd), &qd);
        for i in 0..NQ {
            let dpdt = (pp[i] - pm[i]) / (2.0 * h);
            let dtdq = (kinetic(&robot, &shift(&q, h, &unit(i)), &qd)
                - kinetic(&robot, &shift(&q, -h, &unit(i)), &qd))
                / (2.0 * h);
            let dvdq = (potential(&robot, &shift(&q, h, &unit(i)))
                - potential(&robot, &shift(&q, -h, &unit(i))))
                / (2.0 * h);
            // Central differences: error ≈ h²·|f'''| + eps·|f|/h ≈ 1e-9 on values of O(10–100).
            assert_relative_eq!(
                data.cqd[i],
                dpdt - dtdq,
                epsilon = 1e-6,
                max_relative = 1e-7
            );
            assert_relative_eq!(data.g[i], dvdq, epsilon = 1e-6, max_relative = 1e-8);
            worst_c = worst_c.max((data.cqd[i] - (dpdt - dtdq)).abs());
            worst_g = worst_g.max((data.g[i] - dvdq).abs());
        }
    }
    println!("max |Cq̇ − EL| = {worst_c:.2e}, max |G − ∂V/∂q| = {worst_g:.2e}");
}
