//! Shared helpers of the dyn tests: the default robot, seeded random configurations
//! (ChaCha8, fixed seeds), finite-difference helpers.
#![allow(dead_code)]

use biped_dyn::{Data, Model, NQ};
use rand_chacha::ChaCha8Rng;
use rand_core::{RngCore, SeedableRng};

/// The default robot's model and a Data.
pub fn setup() -> (biped_model::Robot, Model, Data) {
    let robot = biped_model::Robot::default_robot().unwrap();
    let model = Model::new(&robot).unwrap();
    let data = Data::new(&model);
    (robot, model, data)
}

/// Uniform in [0, 1) from the project's recipe.
pub fn uniform(rng: &mut ChaCha8Rng) -> f64 {
    (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64
}

/// A seeded stream.
pub fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// A random configuration: hip in a 1 m box, angles in ±1.5 rad.
pub fn random_q(rng: &mut ChaCha8Rng) -> [f64; NQ] {
    let mut q = [0.0; NQ];
    q[0] = uniform(rng) - 0.5;
    q[1] = 0.5 + uniform(rng);
    for v in q.iter_mut().skip(2) {
        *v = 3.0 * (uniform(rng) - 0.5);
    }
    q
}

/// A random velocity: ±1 m/s, ±3 rad/s.
pub fn random_qd(rng: &mut ChaCha8Rng) -> [f64; NQ] {
    let mut v = [0.0; NQ];
    for (i, x) in v.iter_mut().enumerate() {
        let s = if i < 2 { 2.0 } else { 6.0 };
        *x = s * (uniform(rng) - 0.5);
    }
    v
}

/// q + h·dir.
pub fn shift(q: &[f64; NQ], h: f64, dir: &[f64; NQ]) -> [f64; NQ] {
    let mut out = *q;
    for i in 0..NQ {
        out[i] += h * dir[i];
    }
    out
}

/// Unit vector e_i.
pub fn unit(i: usize) -> [f64; NQ] {
    let mut e = [0.0; NQ];
    e[i] = 1.0;
    e
}

/// D q̇ from Data's column-major D.
pub fn d_times(data: &Data, v: &[f64; NQ]) -> [f64; NQ] {
    let mut out = [0.0; NQ];
    for r in 0..NQ {
        for c in 0..NQ {
            out[r] += data.d[r + NQ * c] * v[c];
        }
    }
    out
}

/// T + V at the state `data` holds (report eq. 3.4, 3.6).
pub fn energy(model: &Model, data: &Data) -> f64 {
    biped_dyn::kinetic_energy(model, data) + biped_dyn::potential_energy(model, data)
}

/// One second of free flight from (q0, q̇0) by RK4 at h = 1e-4 (no force but gravity): the
/// state reached, and the relative energy drift |E₁ − E₀| / (T₀ + |V₀|). `data` is left at
/// the final state's kinematics.
pub fn rk4_free_flight_1s(
    model: &Model,
    data: &mut Data,
    q0: [f64; NQ],
    qd0: [f64; NQ],
) -> (biped_dyn::State, f64) {
    use biped_dyn::{Integrator, Method, NoForce, State, compute_terms, kinematics, run};
    compute_terms(model, data, &q0, &qd0);
    let e0 = energy(model, data);
    let scale =
        biped_dyn::kinetic_energy(model, data) + biped_dyn::potential_energy(model, data).abs();
    let integ = Integrator::new(Method::Rk4, 1e-4).expect("RK4 at 1e-4 s");
    let mut s = State {
        t: 0.0,
        q: q0,
        qd: qd0,
    };
    run(model, data, &integ, &mut s, 10_000, &mut NoForce).expect("free flight");
    kinematics(model, data, &s.q, &s.qd);
    (s, (energy(model, data) - e0).abs() / scale)
}
