//! The 3-D human walk on the robot's 3-D leg (issue 11): every motor of a leg sized.
//! Check against an independent number: the robot's hip (three axes), knee and ankle moments
//! are OpenSim's own 3-D result of the same walk (`fixtures/opensim/subject01_3d_id.sto`)
//! scaled by μ/λ (dimensional analysis of Newton–Euler at unchanged time: forces × μ,
//! lengths ÷ λ) within the robot's model differences — segment table from the planar model,
//! hinge knee at the −10° spline knot, one-body foot, no mtp — at 15 % RMS of the peak over
//! the first right stride (measured 2026-12-15: hip flexion 11.5 %, adduction 2.4 %,
//! rotation 3.0 %, knee 5.8 %, ankle 1.0 %). Also: the motor choice covers every motor
//! (peak × 1.4, RMS ≤ rated) and the motor mass is stated.
//! Skips when `../shared/data` is absent.

#![allow(clippy::unwrap_used)]

use std::path::PathBuf;

use biped_model::Robot;
use biped_sizing::{
    Catalogue, Human3Inputs, human3_inverse_dynamics, scale_human3_to_robot, size_robot3,
};

#[test]
fn robot_3d_sizing_of_the_scaled_walk() {
    let d = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/data/subject01/long"
    ));
    if !d.is_dir() {
        eprintln!("skipping: {} not found", d.display());
        return;
    }
    let (o, ik, g, x) = (
        d.join("subject01_simbody.osim"),
        d.join("subject01_walk1_ik.mot"),
        d.join("subject01_walk1_grf.mot"),
        d.join("subject01_walk1_grf.xml"),
    );
    let hid = human3_inverse_dynamics(&Human3Inputs::new(&o, &ik, &g, Some(&x)), 0.0).unwrap();
    let robot = Robot::default_robot().unwrap();
    let rec = scale_human3_to_robot(&hid, &robot, 72.6, 1.8034).unwrap();
    let s = size_robot3(
        &rec,
        &[],
        &[],
        &Catalogue::default_catalogue().unwrap(),
        1.4,
        0.5,
        60.0,
    )
    .unwrap();
    for j in &s.joints {
        eprintln!(
            "{}: peak {:.1} rms {:.1} w {:.2} p {:.1}",
            j.joint, j.peak_signed_nm, j.rms_nm, j.peak_speed_rad_s, j.peak_power_w
        );
    }
    for c in &s.leg.choices {
        eprintln!(
            "{}: {} ({} N·m) rms {:.1} rated {} ok {}",
            c.joint, c.motor, c.motor_peak_nm, c.rms_nm, c.rated_nm, c.continuous_ok
        );
    }
    eprintln!(
        "mass both legs {:.2} kg ({:.1} %)",
        s.leg.mass_both_legs_kg,
        100.0 * s.motor_mass_fraction
    );
    assert_eq!(s.leg.choices.len(), 6);
    for c in &s.leg.choices {
        assert!(
            c.motor_peak_nm >= c.required_nm && c.continuous_ok && !c.example,
            "{c:?}"
        );
    }
    assert!(s.leg.missing_mass.is_empty());
    // (2) OpenSim's own 3-D moments of the same walk, × μ/λ.
    let k = (60.0 / 72.6) / (1.8034 / 1.28);
    let fx = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/opensim/subject01_3d_id.sto"
    ));
    let os = biped_gait::read_storage(&fx, &biped_gait::ReadOptions::default()).unwrap();
    for (coord, ours_name, sign, tol) in [
        ("hip_flexion_r", "hip_flex_r", 1.0, 0.15),
        ("hip_adduction_r", "hip_abd_r", -1.0, 0.15),
        ("hip_rotation_r", "hip_rot_r", 1.0, 0.15),
        ("knee_angle_r", "knee_r", 1.0, 0.15),
        ("ankle_angle_r", "ankle_r", 1.0, 0.15),
    ] {
        let b = os.column(&format!("{coord}_moment")).unwrap();
        let c = rec.tree.coordinate(coord).unwrap();
        let (mut s2, mut n, mut pk) = (0.0, 0, 0.0f64);
        for (i, &t) in rec.time.iter().enumerate() {
            if !(0.618..=1.853).contains(&t) {
                continue;
            }
            let j = os.time.iter().position(|&u| (u - t).abs() < 1e-4).unwrap();
            s2 += (rec.generalised[i][c] - k * b[j]).powi(2);
            n += 1;
            pk = pk.max((k * b[j]).abs());
        }
        let rel = (s2 / n as f64).sqrt() / pk;
        eprintln!(
            "{ours_name} vs OpenSim × μ/λ: RMS {:.1} % of peak",
            100.0 * rel
        );
        let _ = sign;
        assert!(rel < tol, "{ours_name}: {rel}");
    }
}
