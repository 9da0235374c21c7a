//! The contact laws, per sphere: Hunt–Crossley normal force (report eq. 3.28) and the
//! Simbody/OpenSim friction law (eq. 3.29), as `contact-control-pso.md` §1 implements them:
//! - F_N = max(0, k·δ^(3/2)·(1 + 1.5·c·δ̇)), δ the penetration, δ̇ > 0 while penetrating;
//!   clamped at zero (a fast lift-off makes the damping term negative) *before* friction;
//! - μ(s) = min(s/vt, 1)·(μd + 2(μs − μd)/(1 + (s/vt)²)) + μv·s on the slip speed s = |v_t|,
//!   F_t = −sign(v_t)·F_N·μ(s): against the slip, μ(0) = 0, peak exactly μs at s = vt.

use crate::params::ContactParams;

/// Hunt–Crossley normal force, N (eq. 3.28), clamped at zero; zero for δ ≤ 0.
#[inline]
pub fn normal_force(p: &ContactParams, depth_m: f64, depth_rate_mps: f64) -> f64 {
    if depth_m <= 0.0 {
        return 0.0;
    }
    let f = p.stiffness_n_per_m1_5
        * depth_m
        * depth_m.sqrt()
        * (1.0 + 1.5 * p.dissipation_s_per_m * depth_rate_mps);
    f.max(0.0)
}

/// Friction coefficient μ(s) for slip speed `slip_speed_mps` ≥ 0 (eq. 3.29).
#[inline]
pub fn friction_coefficient(p: &ContactParams, slip_speed_mps: f64) -> f64 {
    let s = slip_speed_mps.abs();
    let r = s / p.transition_speed_mps;
    r.min(1.0) * (p.mu_dynamic + 2.0 * (p.mu_static - p.mu_dynamic) / (1.0 + r * r))
        + p.mu_viscous_s_per_m * s
}

/// Tangential friction force, N, along the ground tangent, for normal force `normal_n` ≥ 0
/// and signed tangential slip velocity `slip_mps`: always against the slip.
#[inline]
pub fn friction_force(p: &ContactParams, normal_n: f64, slip_mps: f64) -> f64 {
    -slip_mps.signum() * normal_n * friction_coefficient(p, slip_mps)
}

/// Static penetration of a sphere carrying `load_n` at rest: δ = (F/k)^(2/3), m.
pub fn static_penetration(p: &ContactParams, load_n: f64) -> f64 {
    (load_n.max(0.0) / p.stiffness_n_per_m1_5).powf(2.0 / 3.0)
}
