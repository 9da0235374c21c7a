//! The per-sphere laws against closed forms (report eq. 3.28–3.29,
//! `contact-control-pso.md` §1): k from OpenSim's E, the friction curve (zero at zero slip,
//! peak exactly μs at vt, odd in the slip velocity, against the slip), clamping before
//! friction, static penetration (F/k)^(2/3), and the restitution of a sphere dropped at low
//! speed, e ≈ 1 − c·v_in (Hunt & Crossley 1975: α = 3(1 − e)/(2 v_in) with α = 1.5 c).
#![allow(clippy::unwrap_used, clippy::needless_range_loop)] // tests: unwrap is the assertion; indices mirror the equations

use approx::assert_relative_eq;
use biped_contact::{
    ContactError, ContactParams, Ground, friction_coefficient, friction_force, normal_force,
    static_penetration, stiffness_from_opensim,
};

#[test]
fn stiffness_from_opensim_modulus() {
    // contact-control-pso.md §1: k = 0.4714·√R·E; for R = 0.03 m, k = 0.08165·E.
    assert_relative_eq!(
        stiffness_from_opensim(1.0, 1.0),
        0.4714,
        max_relative = 1e-4
    );
    assert_relative_eq!(
        stiffness_from_opensim(2e6, 0.03),
        0.08165 * 2e6,
        max_relative = 1e-4
    );
    let p = ContactParams::scone_h0918m();
    assert_relative_eq!(p.stiffness_n_per_m1_5, 1.633e5, max_relative = 1e-3);
    let q = ContactParams::from_opensim(2e6, 0.03, 1.0, 0.9, 0.8, 0.6, 0.1).unwrap();
    assert_eq!(p, q);
}

#[test]
fn friction_is_zero_at_zero_slip_and_peaks_at_mu_s_at_vt() {
    let mut p = ContactParams::scone_h0918m();
    assert_eq!(friction_coefficient(&p, 0.0), 0.0);
    // At s = vt: 1·(μd + 2(μs − μd)/2) + μv·vt = μs + μv·vt.
    assert_relative_eq!(
        friction_coefficient(&p, 0.1),
        0.9 + 0.6 * 0.1,
        max_relative = 1e-15
    );
    // Without the viscous term the peak is exactly μs at vt (scan for the maximum).
    p.mu_viscous_s_per_m = 0.0;
    let (mut best_s, mut best) = (0.0, 0.0);
    for i in 0..=20_000 {
        let s = i as f64 * 1e-5;
        let mu = friction_coefficient(&p, s);
        if mu > best {
            best = mu;
            best_s = s;
        }
    }
    assert_relative_eq!(best, 0.9, max_relative = 1e-12);
    assert_relative_eq!(best_s, 0.1, epsilon = 1e-5);
    // Far above vt it tends to μd.
    assert_relative_eq!(friction_coefficient(&p, 100.0), 0.8, epsilon = 1e-5);
}

#[test]
fn friction_opposes_slip_and_is_odd() {
    let p = ContactParams::scone_h0918m();
    for v in [1e-4, 0.05, 0.1, 0.3, 2.0] {
        let f = friction_force(&p, 100.0, v);
        assert!(f < 0.0);
        assert_eq!(friction_force(&p, 100.0, -v), -f);
        // A signed v plugged into the formula would differ for v < −vt: this one does not.
        assert_relative_eq!(
            f.abs(),
            100.0 * friction_coefficient(&p, v),
            max_relative = 1e-15
        );
    }
}

#[test]
fn normal_force_clamps_before_friction() {
    let p = ContactParams::scone_h0918m();
    assert_eq!(normal_force(&p, -0.001, 0.0), 0.0);
    // Fast lift-off: 1 + 1.5·c·δ̇ < 0 would pull; clamped to zero, hence zero friction.
    let fast_lift = -1.0;
    let f = normal_force(&p, 0.005, fast_lift);
    assert_eq!(f, 0.0);
    assert_eq!(friction_force(&p, f, 0.5), 0.0);
    // Penetrating adds damping: k δ^1.5 (1 + 1.5 c δ̇).
    let k = p.stiffness_n_per_m1_5;
    assert_relative_eq!(
        normal_force(&p, 0.004, 0.2),
        k * 0.004f64.powf(1.5) * 1.3,
        max_relative = 1e-14
    );
    // Static penetration inverts k δ^1.5.
    let d = static_penetration(&p, 150.0);
    assert_relative_eq!(normal_force(&p, d, 0.0), 150.0, max_relative = 1e-12);
}

/// Drops a point sphere of mass `m` at `v_in` onto the ground (no gravity, pure impact) and
/// returns the restitution v_out / v_in (RK4, dt = 1e-6 s).
fn restitution(p: &ContactParams, m: f64, v_in: f64) -> f64 {
    let acc = |d: f64, dd: f64| normal_force(p, d, dd) / m; // δ̈ = −F/m (F pushes out)
    let (mut d, mut v) = (0.0_f64, v_in); // δ and δ̇ (into the ground)
    let h = 1e-6;
    loop {
        let k1 = (v, -acc(d, v));
        let k2 = (
            v + 0.5 * h * k1.1,
            -acc(d + 0.5 * h * k1.0, v + 0.5 * h * k1.1),
        );
        let k3 = (
            v + 0.5 * h * k2.1,
            -acc(d + 0.5 * h * k2.0, v + 0.5 * h * k2.1),
        );
        let k4 = (v + h * k3.1, -acc(d + h * k3.0, v + h * k3.1));
        d += h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
        v += h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
        if d < 0.0 {
            return -v / v_in;
        }
    }
}

#[test]
fn dropped_sphere_rebounds_with_restitution_one_minus_c_v() {
    let p = ContactParams::scone_h0918m();
    for v_in in [0.02, 0.05, 0.1] {
        let e = restitution(&p, 2.0, v_in);
        let expected = 1.0 - p.dissipation_s_per_m * v_in;
        println!("v_in = {v_in} m/s: e = {e:.5}, 1 − c·v = {expected:.5}");
        // e = 1 − c·v + O((c·v)²): the remainder stays below (c·v)² (within 10 %).
        let cv = p.dissipation_s_per_m * v_in;
        assert!(
            (e - expected).abs() <= 1.1 * cv * cv,
            "e − (1 − cv) = {}",
            e - expected
        );
    }
    // Without dissipation the rebound is elastic (energy conserved by the law).
    let mut elastic = p;
    elastic.dissipation_s_per_m = 0.0;
    assert_relative_eq!(restitution(&elastic, 2.0, 0.1), 1.0, epsilon = 1e-6);
}

#[test]
fn bad_parameters_are_refused() {
    let err = ContactParams::new(-1.0, 1.0, 0.9, 0.8, 0.6, 0.1).unwrap_err();
    assert!(matches!(
        err,
        ContactError::BadParameter {
            field: "stiffness_n_per_m1_5",
            ..
        }
    ));
    assert!(
        ContactParams::new(1e5, 1.0, 0.7, 0.8, 0.6, 0.1).is_err(),
        "μs < μd"
    );
    assert!(
        ContactParams::new(1e5, 1.0, 0.9, 0.8, 0.6, 0.0).is_err(),
        "vt = 0"
    );
    assert!(ContactParams::new(1e5, f64::NAN, 0.9, 0.8, 0.6, 0.1).is_err());
    assert!(ContactParams::from_opensim(2e6, -0.03, 1.0, 0.9, 0.8, 0.6, 0.1).is_err());
    assert!(Ground::new(0.0, 2.0).is_err());
    assert!(Ground::new(f64::INFINITY, 0.0).is_err());
}

#[test]
fn sloped_ground_geometry() {
    let g = Ground::new(0.1, 0.2).unwrap();
    // A point on the plane has height 0; one unit along the normal has height 1.
    let p = g.point_at(0.7);
    assert_relative_eq!(g.height_above(p), 0.0, epsilon = 1e-15);
    let n = g.normal();
    assert_relative_eq!(
        g.height_above([p[0] + n[0], p[1] + n[1]]),
        1.0,
        epsilon = 1e-15
    );
    assert_relative_eq!(g.along(p), 0.7, epsilon = 1e-15);
}
