//! Filter, derivatives and the reference trajectory checked against closed forms and a
//! second method (finite differences of the evaluated reference).

#![allow(clippy::unwrap_used, clippy::needless_range_loop)]

use approx::assert_abs_diff_eq;
use biped_gait::*;
use rand_chacha::ChaCha8Rng;
use rand_core::{RngCore, SeedableRng};
use std::f64::consts::TAU;

/// Sum of sines (amplitudes rad, frequencies Hz, phases) like a joint angle.
const SINES: [(f64, f64, f64); 3] = [(0.4, 0.82, 0.3), (0.15, 1.64, 1.1), (0.05, 2.46, -0.7)];

fn f(t: f64) -> f64 {
    SINES
        .iter()
        .map(|(a, w, p)| a * (TAU * w * t + p).sin())
        .sum()
}
fn df(t: f64) -> f64 {
    SINES
        .iter()
        .map(|(a, w, p)| a * TAU * w * (TAU * w * t + p).cos())
        .sum()
}
fn ddf(t: f64) -> f64 {
    SINES
        .iter()
        .map(|(a, w, p)| -a * (TAU * w).powi(2) * (TAU * w * t + p).sin())
        .sum()
}

fn gaussian(rng: &mut ChaCha8Rng) -> f64 {
    let u = |r: &mut ChaCha8Rng| ((r.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64;
    let (a, b) = (u(rng), u(rng));
    (-2.0 * a.ln()).sqrt() * (TAU * b).cos()
}

#[test]
fn filtered_derivatives_of_noisy_sines_at_60_hz() {
    // 10 s at 60 Hz, white noise σ = 0.2° (≈ marker-based IK noise). Tolerances: the 6 Hz
    // filtfilt attenuates 2.46 Hz by 1 − 1/(1+(2.46/6)⁶) = 0.5 %; filtered white noise has
    // derivative RMS ≈ σ·2π·√(f_c³/(3·f_s/2)) ≈ 9.7σ = 0.034 rad/s and second derivative
    // RMS ≈ σ·(2π)²·√(f_c⁵/(5·f_s/2)) ≈ 1.0 rad/s². We require RMS errors (whole record,
    // ends included) below 1.5× these noise floors: 0.05 rad/s and 1.5 rad/s² (signal RMS
    // ≈ 1.6 rad/s and 9 rad/s²), and show the raw double central difference is several
    // times worse in acceleration (its noise alone is σ·√6/(4h²) ≈ 7.7 rad/s²).
    let dt = 1.0 / 60.0;
    let n = 600;
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let sigma = 0.2f64.to_radians();
    let t: Vec<f64> = (0..n).map(|i| i as f64 * dt).collect();
    let x: Vec<f64> = t
        .iter()
        .map(|&t| f(t) + sigma * gaussian(&mut rng))
        .collect();
    let d = derivatives(&x, dt, 6.0).unwrap();
    let rms =
        |e: &dyn Fn(usize) -> f64| ((0..n).map(|i| e(i).powi(2)).sum::<f64>() / n as f64).sqrt();
    let e_q = rms(&|i| d.q[i] - f(t[i]));
    let e_qd = rms(&|i| d.qd[i] - df(t[i]));
    let e_qdd = rms(&|i| d.qdd[i] - ddf(t[i]));
    eprintln!("RMS errors: q {e_q:.2e} rad, qd {e_qd:.3} rad/s, qdd {e_qdd:.3} rad/s²");
    assert!(e_q < sigma, "{e_q}");
    assert!(e_qd < 0.05, "{e_qd}");
    assert!(e_qdd < 1.5, "{e_qdd}");
    let raw = central_difference(&central_difference(&x, dt), dt);
    let e_raw = rms(&|i| raw[i] - ddf(t[i]));
    assert!(e_raw > 5.0 * e_qdd, "raw {e_raw} vs filtered {e_qdd}");
}

#[test]
fn noiseless_derivatives_match_closed_form_away_from_ends() {
    // Without noise only the filter attenuation (≤ 0.5 % at 2.46 Hz) and the 4th-order
    // stencil error remain.
    let dt = 1.0 / 60.0;
    let x: Vec<f64> = (0..300).map(|i| f(i as f64 * dt)).collect();
    let d = derivatives(&x, dt, 6.0).unwrap();
    for i in 30..270 {
        let t = i as f64 * dt;
        assert_abs_diff_eq!(d.qd[i], df(t), epsilon = 0.01);
        assert_abs_diff_eq!(d.qdd[i], ddf(t), epsilon = 0.15);
    }
}

#[test]
fn reference_is_continuous_across_the_seam_and_periodic() {
    let r = ReferenceTrajectory::default_robot().unwrap();
    let t_s = r.stride_time_s();
    for k in 1..=8 {
        let seam = k as f64 * t_s;
        let (a, b) = (r.eval(seam - 1e-9), r.eval(seam + 1e-9));
        for j in 0..6 {
            assert_abs_diff_eq!(a.0[j], b.0[j], epsilon = 1e-7);
            assert_abs_diff_eq!(a.1[j], b.1[j], epsilon = 1e-5);
            assert_abs_diff_eq!(a.2[j], b.2[j], epsilon = 1e-3);
        }
        // The left leg's own seam (its heel strike) is continuous too.
        let ls = seam + r.left_phase() * t_s;
        let (a, b) = (r.eval(ls - 1e-9), r.eval(ls + 1e-9));
        for j in 3..6 {
            assert_abs_diff_eq!(a.2[j], b.2[j], epsilon = 1e-3);
        }
    }
    // 10 s (the report's walk) repeats the stride.
    let (a, b) = (r.eval(0.37), r.eval(0.37 + 8.0 * t_s));
    for j in 0..6 {
        assert_abs_diff_eq!(a.0[j], b.0[j], epsilon = 1e-9);
    }
}

#[test]
fn reference_derivatives_match_finite_differences() {
    // Second method: central differences of the evaluated q and q̇ (h = 1e-5 s, error
    // O(h²·q⁽³⁾) ≈ 1e-6).
    let r = ReferenceTrajectory::default_robot().unwrap();
    let h = 1e-5;
    for k in 0..50 {
        let t = 0.0137 + 0.2 * k as f64;
        let (_, qd, qdd) = r.eval(t);
        let (p, m) = (r.eval(t + h), r.eval(t - h));
        for j in 0..6 {
            assert_abs_diff_eq!(qd[j], (p.0[j] - m.0[j]) / (2.0 * h), epsilon = 1e-4);
            assert_abs_diff_eq!(qdd[j], (p.1[j] - m.1[j]) / (2.0 * h), epsilon = 1e-2);
        }
        let (pp, pd, _) = r.pelvis(t).unwrap();
        let (a, b) = (r.pelvis(t + h).unwrap(), r.pelvis(t - h).unwrap());
        for j in 0..3 {
            assert_abs_diff_eq!(pd[j], (a.0[j] - b.0[j]) / (2.0 * h), epsilon = 1e-4);
        }
        assert!(pp[1] > 0.5 && pp[1] < 0.8, "hip height {}", pp[1]);
    }
}

#[test]
fn reference_matches_its_fixture_and_scaling() {
    // At t = 0 the right leg is at its heel strike: the fixture's first row (degrees)
    // averaged with its last (the spline closes the cycle), and knee and ankle near 0°.
    let fx = parse_storage(MEAN_STRIDE_STO, "fixture", &ReadOptions::default()).unwrap();
    let r = ReferenceTrajectory::default_robot().unwrap();
    let (q, _, _) = r.eval(0.0);
    for (j, (name, sign)) in OPENSIM_TO_ROBOT.iter().enumerate().take(3) {
        let c = fx.column(name).unwrap();
        assert_abs_diff_eq!(q[j], sign * 0.5 * (c[0] + c[100]), epsilon = 1e-12);
    }
    // Midway through the stride (50 %), node 50 exactly.
    let (q, _, _) = r.eval(0.5 * r.stride_time_s());
    assert_abs_diff_eq!(
        q[1],
        fx.column("knee_angle_r").unwrap()[50],
        epsilon = 1e-12
    );
    // Keep-cadence: same stride time, speed ÷ λ; Froude: time × 1/√λ.
    let h = ReferenceTrajectory::embedded(Scaling::identity()).unwrap();
    let fr = ReferenceTrajectory::embedded(Scaling::froude()).unwrap();
    let lam = Scaling::report().length_ratio();
    assert_abs_diff_eq!(r.stride_time_s(), h.stride_time_s(), epsilon = 1e-12);
    assert_abs_diff_eq!(r.speed_mps() * lam, h.speed_mps(), epsilon = 1e-12);
    assert_abs_diff_eq!(
        fr.stride_time_s() * lam.sqrt(),
        h.stride_time_s(),
        epsilon = 1e-12
    );
    // Data README: stride ≈ 1.226 s, belt ≈ 1.10 m/s (foot markers; ours: stance ankle).
    assert_abs_diff_eq!(h.stride_time_s(), 1.226, epsilon = 0.002);
    assert_abs_diff_eq!(h.speed_mps(), 1.10, epsilon = 0.03);
    // Froude angular rates are faster by √λ at the same phase.
    let (_, qd_h, _) = h.eval(0.3 * h.stride_time_s());
    let (_, qd_f, _) = fr.eval(0.3 * fr.stride_time_s());
    assert_abs_diff_eq!(qd_f[0], qd_h[0] * lam.sqrt(), epsilon = 1e-9);
}

#[test]
fn stance_grf_scaled_by_weight() {
    let h = StanceGrf::embedded(Scaling::identity()).unwrap();
    let r = StanceGrf::embedded(Scaling::report()).unwrap();
    for k in 0..101 {
        assert_abs_diff_eq!(r.fy_n[k], h.fy_n[k] * 60.0 / 72.6, epsilon = 1e-9);
    }
    // Peak vertical force in walking is 1.0–1.3 body weights (Winter 2009, Biomechanics and
    // Motor Control of Human Movement, ch. 5).
    let peak = h.fy_n.iter().cloned().fold(0.0, f64::max);
    let bw = 72.6 * 9.80665;
    assert!(peak > 1.0 * bw && peak < 1.3 * bw, "{}", peak / bw);
    let impulse: f64 =
        h.fy_n.windows(2).map(|w| 0.5 * (w[0] + w[1])).sum::<f64>() / 100.0 * h.stance_time_s;
    // Two stances per stride carry m·g·T (vertical momentum balance over a periodic stride).
    assert_abs_diff_eq!(2.0 * impulse / (bw * 1.226), 1.0, epsilon = 0.03);
}
