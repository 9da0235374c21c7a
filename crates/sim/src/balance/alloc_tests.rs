//! Tests of the computed-torque allocation (module `alloc`): forward dynamics gives back the
//! known accelerations, the limits and the torque-rate band hold.

use super::*;
use biped_dyn::{Data, Model, compute_terms, forward_dynamics};

fn setup() -> (Model, Data, [f64; NQ], [f64; NQ]) {
    let robot = biped_model::Robot::default_robot().expect("robot");
    let model = Model::new(&robot).expect("model");
    let data = Data::new(&model);
    let q = [0.1, 0.7, 0.05, 0.3, -0.4, 0.1, -0.2, -0.1, 0.05];
    let qd = [0.8, -0.1, 0.2, 1.0, -2.0, 0.5, -1.0, 0.3, -0.2];
    (model, data, q, qd)
}

#[test]
fn known_accelerations_are_met_by_forward_dynamics() {
    // Second method: biped-dyn's forward dynamics with the allocated torques must give
    // back the requested accelerations (to round-off, 1e-9).
    let (model, mut data, q, qd) = setup();
    compute_terms(&model, &mut data, &q, &qd);
    let mut h = [0.0; NQ];
    for i in 0..NQ {
        h[i] = data.cqd[i] + data.g[i];
    }
    let q_contact = [5.0, 300.0, 12.0, -4.0, 3.0, 20.0, 0.0, 0.0, 0.0];
    let want = [f64::NAN, f64::NAN, 0.3, f64::NAN, 1.0, -2.0, 0.5, 0.2, -1.0];
    let d = data.d;
    let out = allocate_torques(&AllocInput {
        d: &d,
        h,
        q_contact,
        acc: want,
        limit: [1e6; 6],
        stance_hip: Some(0),
        band: None,
    });
    assert_eq!(out.saturated, 0);
    let mut qf = q_contact;
    for j in 0..6 {
        qf[3 + j] += out.tau[j];
    }
    let qdd = forward_dynamics(&model, &mut data, &q, &qd, &qf).expect("fd");
    for i in [2, 4, 5, 6, 7, 8] {
        approx::assert_abs_diff_eq!(qdd[i], want[i], epsilon = 1e-9);
    }
}

#[test]
fn saturated_torques_stay_at_the_limit_and_free_their_joint() {
    let (model, mut data, q, qd) = setup();
    compute_terms(&model, &mut data, &q, &qd);
    let mut h = [0.0; NQ];
    for i in 0..NQ {
        h[i] = data.cqd[i] + data.g[i];
    }
    let want = [
        f64::NAN,
        f64::NAN,
        0.0,
        f64::NAN,
        4000.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ];
    let d = data.d;
    let inp = AllocInput {
        d: &d,
        h,
        q_contact: [0.0, 588.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        acc: want,
        limit: [30.0; 6],
        stance_hip: Some(0),
        band: None,
    };
    let out = allocate_torques(&inp);
    assert!(
        out.demand[1].abs() > 30.0,
        "the test must demand too much: {:?}",
        out.demand
    );
    for t in out.tau {
        assert!(t.abs() <= 30.0 + 1e-9, "{t}");
    }
    assert!(out.saturated & 0b10 != 0);
    // The saturated joint's torque is exactly at its limit with the demand's sign.
    approx::assert_abs_diff_eq!(out.tau[1], 30.0f64.copysign(out.demand[1]), epsilon = 1e-12);
}

#[test]
fn a_band_as_wide_as_the_limits_is_the_limit_box() {
    // Second method: the band path with [−L, L] must choose the same active set and
    // torques as the ±L path, bit for bit (30 N·m limits that bind, as above).
    let (model, mut data, q, qd) = setup();
    compute_terms(&model, &mut data, &q, &qd);
    let h: [f64; NQ] = std::array::from_fn(|i| data.cqd[i] + data.g[i]);
    let d = data.d;
    let inp = AllocInput {
        d: &d,
        h,
        q_contact: [0.0, 588.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        acc: [
            f64::NAN,
            f64::NAN,
            0.0,
            f64::NAN,
            4000.0,
            -900.0,
            0.0,
            300.0,
            0.0,
        ],
        limit: [30.0; 6],
        stance_hip: Some(0),
        band: None,
    };
    let a = allocate_torques(&inp);
    let b = allocate_torques(&AllocInput {
        band: Some(([-30.0; 6], [30.0; 6])),
        ..inp
    });
    assert_ne!(a.saturated, 0, "the limits must bind");
    assert_eq!(a.saturated, b.saturated);
    for j in 0..6 {
        assert_eq!(a.tau[j].to_bits(), b.tau[j].to_bits(), "joint {j}");
    }
}

#[test]
fn a_tight_band_holds_every_torque_and_frees_only_its_joints() {
    // Every torque within 1 N·m of its previous value; the joints the band holds are
    // flagged `rate_limited`, and forward dynamics with the torques meets the known
    // accelerations of the joints the band left free (to round-off, 1e-8).
    let (model, mut data, q, qd) = setup();
    compute_terms(&model, &mut data, &q, &qd);
    let h: [f64; NQ] = std::array::from_fn(|i| data.cqd[i] + data.g[i]);
    let d = data.d;
    let q_contact = [5.0, 300.0, 12.0, -4.0, 3.0, 20.0, 0.0, 0.0, 0.0];
    let want = [f64::NAN, f64::NAN, 0.3, f64::NAN, 1.0, -2.0, 0.5, 0.2, -1.0];
    let free = allocate_torques(&AllocInput {
        d: &d,
        h,
        q_contact,
        acc: want,
        limit: [1e3; 6],
        stance_hip: Some(0),
        band: None,
    });
    // The previous torques: the free demand, 3 N·m off at the knee and 0.5 at the ankle.
    let mut prev = free.tau;
    prev[1] += 3.0;
    prev[2] -= 0.5;
    let band = rate_band(&prev, 1.0, &[1e3; 6]);
    let out = allocate_torques(&AllocInput {
        d: &d,
        h,
        q_contact,
        acc: want,
        limit: [1e3; 6],
        stance_hip: Some(0),
        band: Some(band),
    });
    for j in 0..6 {
        assert!(
            out.tau[j] >= band.0[j] - 1e-12 && out.tau[j] <= band.1[j] + 1e-12,
            "joint {j}: {} outside [{}, {}]",
            out.tau[j],
            band.0[j],
            band.1[j]
        );
    }
    assert_ne!(out.rate_limited & 0b10, 0, "the knee is held: {out:?}");
    assert_eq!(out.saturated, 0);
    let mut qf = q_contact;
    for j in 0..6 {
        qf[3 + j] += out.tau[j];
    }
    let qdd = forward_dynamics(&model, &mut data, &q, &qd, &qf).expect("fd");
    for j in 1..6 {
        if out.rate_limited & (1 << j) == 0 {
            approx::assert_abs_diff_eq!(qdd[3 + j], want[3 + j], epsilon = 1e-8);
        }
    }
}

#[test]
fn the_rate_band_is_clamped_to_the_limits() {
    // Closed form: prev 50, step 2, limit 51 → [48, 51]; prev −60 beyond a 51 limit
    // (the limit fell with the speed) → [−51, −51].
    let (lo, hi) = rate_band(&[50.0, -60.0, 0.0, 0.0, 0.0, 0.0], 2.0, &[51.0; 6]);
    assert_eq!((lo[0], hi[0]), (48.0, 51.0));
    assert_eq!((lo[1], hi[1]), (-51.0, -51.0));
    assert_eq!((lo[2], hi[2]), (-2.0, 2.0));
}
