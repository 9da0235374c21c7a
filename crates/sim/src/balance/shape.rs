//! A periodic reshaping of the human reference, tuned with the controller (issue 10: "where
//! the scaled human motion is not dynamically consistent for this robot, make it consistent
//! first"): the target of each joint is the human angle plus a smooth periodic offset in the
//! leg's own stride phase ψ (0 at that leg's reference heel strike), the same for both legs,
//!
//! Δq_k(ψ) = Σ_{n=1}^{N} a_kn cos 2πnψ + b_kn sin 2πnψ,   k ∈ {hip, knee, ankle},
//!
//! a truncated Fourier series (N = [`SHAPE_HARMONICS`]) without a constant term, so the
//! reshaping cannot shift a joint's mean posture (the lean does that for the trunk). With
//! ψ = c/T − φ_leg (c the reference clock, T the stride time, φ_leg = 0 right, φ_L left),
//! dΔ/dt = (1/T) dΔ/dψ and d²Δ/dt² = (1/T²) d²Δ/dψ².
//!
//! The offset moves only the *targets*; every tracking error the walk reports is measured
//! against the pure human reference (module [`crate::balance::run`]), so a reshaping that
//! moves the gait away from the human costs the swarm exactly as much as it reports.

use crate::pd::NJOINT;
use crate::target::Target;

/// Harmonics per joint.
pub const SHAPE_HARMONICS: usize = 2;

/// Coefficients: 3 joint kinds × (a_n, b_n) for n = 1..N, in the order hip, knee, ankle,
/// and within a joint a_1, b_1, a_2, b_2, …
pub const NSHAPE: usize = 3 * 2 * SHAPE_HARMONICS;

/// Offset (angle, rate, acceleration) of the six joints at
/// clock phase `phase` (c/T), with the left leg's stride starting at `left_phase`.
pub fn shape_offsets(
    coef: &[f64; NSHAPE],
    phase: f64,
    left_phase: f64,
    period_s: f64,
) -> ([f64; NJOINT], [f64; NJOINT], [f64; NJOINT]) {
    let mut q = [0.0; NJOINT];
    let mut qd = [0.0; NJOINT];
    let mut qdd = [0.0; NJOINT];
    if coef.iter().all(|c| *c == 0.0) {
        return (q, qd, qdd);
    }
    let w0 = 2.0 * std::f64::consts::PI;
    for leg in 0..2 {
        let psi = phase - if leg == 0 { 0.0 } else { left_phase };
        for k in 0..3 {
            let j = 3 * leg + k;
            for n in 0..SHAPE_HARMONICS {
                let a = coef[k * 2 * SHAPE_HARMONICS + 2 * n];
                let b = coef[k * 2 * SHAPE_HARMONICS + 2 * n + 1];
                let w = w0 * (n + 1) as f64;
                let (s, c) = (w * psi).sin_cos();
                let rate = w / period_s;
                q[j] += a * c + b * s;
                qd[j] += rate * (-a * s + b * c);
                qdd[j] += -rate * rate * (a * c + b * s);
            }
        }
    }
    (q, qd, qdd)
}

/// `base` (q, q̇, q̈ of the six joints at clock `c`) plus the reshaping, for a stride of
/// `period_s` with the left leg's stride starting at `left_phase`.
pub fn add_shape(
    base: ([f64; NJOINT], [f64; NJOINT], [f64; NJOINT]),
    coef: &[f64; NSHAPE],
    c: f64,
    left_phase: f64,
    period_s: f64,
) -> ([f64; NJOINT], [f64; NJOINT], [f64; NJOINT]) {
    let (mut q, mut qd, mut qdd) = base;
    let (sq, sqd, sqdd) = shape_offsets(coef, c / period_s, left_phase, period_s);
    for j in 0..NJOINT {
        q[j] += sq[j];
        qd[j] += sqd[j];
        qdd[j] += sqdd[j];
    }
    (q, qd, qdd)
}

/// The joint targets at clock `c`: the human reference of `target` plus the reshaping.
pub fn shaped_targets(
    target: &Target,
    coef: &[f64; NSHAPE],
    c: f64,
) -> ([f64; NJOINT], [f64; NJOINT], [f64; NJOINT]) {
    let reference = target.reference();
    add_shape(
        target.joints(c),
        coef,
        c,
        reference.left_phase(),
        reference.stride_time_s(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivatives_match_finite_differences() {
        let mut coef = [0.0; NSHAPE];
        for (i, c) in coef.iter_mut().enumerate() {
            *c = 0.01 * (i as f64 + 1.0) * if i % 2 == 0 { 1.0 } else { -1.0 };
        }
        let t_s = 1.2;
        let h = 1e-5;
        let c0 = 0.37;
        let (q0, qd0, qdd0) = shape_offsets(&coef, c0 / t_s, 0.5, t_s);
        let (qp, qdp, _) = shape_offsets(&coef, (c0 + h) / t_s, 0.5, t_s);
        let (qm, qdm, _) = shape_offsets(&coef, (c0 - h) / t_s, 0.5, t_s);
        // Central differences err by h²/6 · |d³q/dt³| ≤ h²/6 · Σ|c| (2πN/T)³ ≈ 2e-8 here (and
        // by ε/h ≈ 1e-11 of round-off), far inside the bounds; |Δq| ≤ Σ|c| ≤ 0.42 rad per joint.
        for j in 0..NJOINT {
            assert!(((qp[j] - qm[j]) / (2.0 * h) - qd0[j]).abs() < 1e-6);
            assert!(((qdp[j] - qdm[j]) / (2.0 * h) - qdd0[j]).abs() < 1e-5);
            assert!(q0[j].abs() < 1.0);
        }
    }

    #[test]
    fn zero_coefficients_give_zero_offsets() {
        let (q, qd, qdd) = shape_offsets(&[0.0; NSHAPE], 0.3, 0.5, 1.2);
        assert_eq!(q, [0.0; NJOINT]);
        assert_eq!(qd, [0.0; NJOINT]);
        assert_eq!(qdd, [0.0; NJOINT]);
    }
}
