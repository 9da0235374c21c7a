//! The 3-D inverse dynamics of subject01's walk against OpenSim 4.6's own InverseDynamicsTool
//! on the same inputs (`fixtures/opensim/subject01_3d_id.sto`, made by `tools/opensim_id3d.py`:
//! the independent reference). Issue 11's aim: over the first complete right stride
//! (0.618–1.853 s, heel strikes from the 20 N vertical-force crossings, shared/data README)
//! the hip flexion, adduction, rotation, knee and ankle moments within 10 % RMS of OpenSim's
//! peak, and peaks within 10 %. Skips when `../shared/data` is absent.

#![allow(clippy::unwrap_used)]

use std::path::PathBuf;

use biped_gait::{ReadOptions, read_storage};
use biped_sizing::{Human3Inputs, human3_inverse_dynamics};

fn data() -> Option<PathBuf> {
    let d = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/data/subject01/long"
    ));
    if d.is_dir() {
        Some(d)
    } else {
        eprintln!("skipping: {} not found", d.display());
        None
    }
}

/// (RMS difference / |OpenSim peak|, ours peak / OpenSim peak − 1) over the right stride.
fn compare(col: &str) -> Option<(f64, f64, f64, f64)> {
    let d = data()?;
    let (o, ik, g, x) = (
        d.join("subject01_simbody.osim"),
        d.join("subject01_walk1_ik.mot"),
        d.join("subject01_walk1_grf.mot"),
        d.join("subject01_walk1_grf.xml"),
    );
    let id = human3_inverse_dynamics(&Human3Inputs::new(&o, &ik, &g, Some(&x)), 0.0).unwrap();
    let ours = id.opensim_table().unwrap();
    let fx = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/opensim/subject01_3d_id.sto"
    ));
    let os = read_storage(&fx, &ReadOptions::default()).unwrap();
    let a = ours.column(col).unwrap();
    let b = os.column(col).unwrap();
    let mut s2 = 0.0;
    let (mut pa, mut pb, mut n) = (0.0f64, 0.0f64, 0);
    for (i, &t) in ours.time.iter().enumerate() {
        if !(0.618..=1.853).contains(&t) {
            continue;
        }
        let j = os.time.iter().position(|&u| (u - t).abs() < 1e-4).unwrap();
        s2 += (a[i] - b[j]).powi(2);
        n += 1;
        if a[i].abs() > pa.abs() {
            pa = a[i];
        }
        if b[j].abs() > pb.abs() {
            pb = b[j];
        }
    }
    let rms = (s2 / n as f64).sqrt();
    Some((rms / pb.abs(), pa / pb - 1.0, pa, pb))
}

#[test]
fn leg_moments_match_opensim_3d() {
    for col in [
        "hip_flexion_r_moment",
        "hip_adduction_r_moment",
        "hip_rotation_r_moment",
        "knee_angle_r_moment",
        "ankle_angle_r_moment",
        "subtalar_angle_r_moment",
        "pelvis_tilt_moment",
        "pelvis_ty_force",
        "lumbar_extension_moment",
    ] {
        let Some((rel_rms, rel_peak, pa, pb)) = compare(col) else {
            return;
        };
        eprintln!(
            "{col}: RMS {:.2} % of peak, peak {pa:.2} vs {pb:.2} ({:+.2} %)",
            100.0 * rel_rms,
            100.0 * rel_peak
        );
        // Issue 11 asks for 10 %; the same tree, filter and loads as OpenSim give ~0.01 %
        // (round-off of the 6-decimal .sto and of the 2nd derivative of the knee spline), so
        // 1 % still fails on any modelling difference (axis order, frames, inertias, loads).
        assert!(rel_rms < 0.01, "{col}: RMS {rel_rms}");
        assert!(rel_peak.abs() < 0.01, "{col}: peak {rel_peak}");
    }
}

/// The sagittal moments of the 3-D analysis against the planar analysis of the same trial
/// (planar/subject01.osim with its planar IK, `biped_sizing::human_inverse_dynamics`, itself
/// within 4.8 % of OpenSim's planar run): the issue asks for the difference to be stated.
/// The two differ by the model (3-D joints, oblique ankle axis, subtalar, lumbar 3 DOF) and
/// by the IK (3-D fit of the same markers), so they agree only to a model-difference level;
/// measured 2026-12-15 (docs/validation.md): hip flexion 5.2 %, knee 4.3 %, ankle 0.8 % RMS of
/// the 3-D peak; bound 10 %.
#[test]
fn sagittal_moments_agree_with_the_planar_analysis() {
    let Some(d) = data() else { return };
    let p = d.join("../planar");
    let planar = biped_sizing::human_inverse_dynamics(
        &biped_sizing::HumanInputs::new(
            &p.join("subject01.osim"),
            &p.join("subject01_walk_IK.mot"),
            &p.join("subject01_walk_grf.mot"),
            Some(&p.join("subject01_walk_grf.xml")),
        ),
        0.0,
    )
    .unwrap()
    .opensim_table()
    .unwrap();
    let three = human3_inverse_dynamics(
        &Human3Inputs::new(
            &d.join("subject01_simbody.osim"),
            &d.join("subject01_walk1_ik.mot"),
            &d.join("subject01_walk1_grf.mot"),
            Some(&d.join("subject01_walk1_grf.xml")),
        ),
        0.0,
    )
    .unwrap()
    .opensim_table()
    .unwrap();
    for c in [
        "hip_flexion_r_moment",
        "knee_angle_r_moment",
        "ankle_angle_r_moment",
    ] {
        let (a, b) = (planar.column(c).unwrap(), three.column(c).unwrap());
        let (mut s2, mut n, mut pk_a, mut pk_b) = (0.0, 0, 0.0f64, 0.0f64);
        for (i, &t) in three.time.iter().enumerate() {
            if !(0.618..=1.853).contains(&t) {
                continue;
            }
            let Some(j) = planar.time.iter().position(|&u| (u - t).abs() < 1e-4) else {
                continue;
            };
            s2 += (a[j] - b[i]).powi(2);
            n += 1;
            pk_a = pk_a.max(a[j].abs());
            pk_b = pk_b.max(b[i].abs());
        }
        let rel = (s2 / n as f64).sqrt() / pk_b;
        eprintln!(
            "{c}: 3-D vs planar RMS {:.1} % of the 3-D peak; peaks {pk_b:.1} (3-D) vs {pk_a:.1} (planar) N·m over {n} samples",
            100.0 * rel
        );
        assert!(n > 60 && rel < 0.10, "{c}: {rel}");
    }
}
