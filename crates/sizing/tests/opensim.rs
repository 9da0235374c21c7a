//! Validation against OpenSim 4.6's own InverseDynamicsTool on the same inputs
//! (`fixtures/opensim/subject01_planar_id.sto`, made by `tools/opensim_id.py`; its right
//! stride peaks equal `shared/reference/opensim-id-notes.md` point 6), and the robot scaling.
//! Skips (with a message) when `../shared/data` is absent.

#![allow(clippy::unwrap_used)]

use std::path::{Path, PathBuf};

use biped_gait::{ReadOptions, Stride, read_storage};
use biped_sizing::{
    Catalogue, Fea, HumanId, HumanInputs, SizingOptions, embedded_record, human_inverse_dynamics,
    scale_human_record, size_robot,
};

fn data() -> Option<PathBuf> {
    let p = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/data/subject01/planar"
    ));
    if p.is_dir() {
        Some(p)
    } else {
        eprintln!("skipping: {} not found", p.display());
        None
    }
}

fn human(threshold: f64) -> Option<HumanId> {
    let d = data()?;
    let (osim, ik, grf, xml) = (
        d.join("subject01.osim"),
        d.join("subject01_walk_IK.mot"),
        d.join("subject01_walk_grf.mot"),
        d.join("subject01_walk_grf.xml"),
    );
    Some(
        human_inverse_dynamics(&HumanInputs::new(&osim, &ik, &grf, Some(&xml)), threshold).unwrap(),
    )
}

/// (RMS difference, our signed peak, OpenSim's signed peak) over the right stride.
fn compare(col: &str, id: &HumanId) -> (f64, f64, f64) {
    compare_in(col, id, (0.618, 1.853)).0
}

/// As [`compare`] over `window`, plus (our min, OpenSim's min, our max, OpenSim's max).
fn compare_in(col: &str, id: &HumanId, window: (f64, f64)) -> ((f64, f64, f64), [f64; 4]) {
    let ours = id.opensim_table().unwrap();
    let os = read_storage(
        Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../fixtures/opensim/subject01_planar_id.sto"
        )),
        &ReadOptions::default(),
    )
    .unwrap();
    let (a, b) = (ours.column(col).unwrap(), os.column(col).unwrap());
    assert_eq!(ours.time.len(), os.time.len());
    let (mut s2, mut n, mut pa, mut pb) = (0.0, 0, 0.0f64, 0.0f64);
    let mut ext = [
        f64::INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
    ];
    for (i, &t) in ours.time.iter().enumerate() {
        if (window.0..=window.1).contains(&t) {
            ext = [
                ext[0].min(a[i]),
                ext[1].min(b[i]),
                ext[2].max(a[i]),
                ext[3].max(b[i]),
            ];
            s2 += (a[i] - b[i]).powi(2);
            n += 1;
            if a[i].abs() > pa.abs() {
                pa = a[i];
            }
            if b[i].abs() > pb.abs() {
                pb = b[i];
            }
        }
    }
    let rms = (s2 / n as f64).sqrt();
    println!(
        "{col:24} rms {rms:7.2} ({:5.1} % of peak)  peak ours {pa:8.2} opensim {pb:8.2}",
        100.0 * rms / pb.abs()
    );
    ((rms, pa, pb), ext)
}

#[test]
fn joint_moments_match_opensim_within_the_aim() {
    let Some(id) = human(0.0) else { return };
    // Issue 6 aim: RMS difference ≤ 10 % of OpenSim's peak, peaks within 10 %. Reached
    // (docs/validation.md): hip 3.5 %, knee 3.9 %, ankle 0.7 % RMS; peaks within 8 %
    // (the knee's, from the hinge-vs-spline knee). Asserted with the aim's tolerances.
    // Right stride 0.6183–1.8533 s, left 1.2467–2.4600 s (shared/data/README.md); the
    // minimum and the maximum are each compared, within 10 % of OpenSim's |peak|.
    for (leg, window) in [("r", (0.618, 1.853)), ("l", (1.247, 2.46))] {
        for j in ["hip_flexion", "knee_angle", "ankle_angle"] {
            let ((rms, _, pb), [amin, bmin, amax, bmax]) =
                compare_in(&format!("{j}_{leg}_moment"), &id, window);
            assert!(
                rms <= 0.10 * pb.abs(),
                "{j}_{leg}: RMS {rms} > 10 % of {pb}"
            );
            assert!(
                (amin - bmin).abs() <= 0.10 * pb.abs(),
                "{j}_{leg}: min {amin} vs {bmin}"
            );
            assert!(
                (amax - bmax).abs() <= 0.10 * pb.abs(),
                "{j}_{leg}: max {amax} vs {bmax}"
            );
            println!(
                "   min ours {amin:.2} opensim {bmin:.2}; max ours {amax:.2} opensim {bmax:.2}"
            );
        }
    }
}

#[test]
fn lumbar_moment_and_residuals_match_opensim() {
    let Some(id) = human(0.0) else { return };
    // The torso's balance does not involve the knee: it matches to round-off of the
    // different differentiation (spline vs central differences): < 1 % RMS.
    let (rms, _, pb) = compare("lumbar_extension_moment", &id);
    assert!(rms < 0.01 * pb.abs(), "lumbar RMS {rms}");
    // Residuals depend on every body's acceleration, so the knee simplification shows more:
    // reached 12 % (tilt), 9 % (tx), 6 % (ty) of OpenSim's peak; asserted at 15 %.
    for col in ["pelvis_tilt_moment", "pelvis_tx_force", "pelvis_ty_force"] {
        let (rms, _, pb) = compare(col, &id);
        assert!(rms <= 0.15 * pb.abs(), "{col}: RMS {rms} vs peak {pb}");
    }
}

fn options() -> SizingOptions {
    // Report §1.3 (SF 1.4, half the ankle torque per motor), §1.4 (FEA numbers).
    SizingOptions {
        safety_factor: 1.4,
        ankle_share: 0.5,
        catalogue: Catalogue::default_catalogue().unwrap(),
        fea: Fea {
            torque_nm: 80.0,
            hip_stress_mpa: 37.538,
            knee_stress_mpa: 36.991,
        },
    }
}

#[test]
fn scaled_ankle_torque_follows_the_force_times_length_ratio() {
    let Some(id) = human(20.0) else { return };
    let robot = biped_model::Robot::default_robot().unwrap();
    let sr = vec![Stride {
        start_s: 0.6183,
        end_s: 1.8533,
        toe_off_s: None,
    }];
    let sl = vec![Stride {
        start_s: 1.2467,
        end_s: 2.46,
        toe_off_s: None,
    }];
    let rec = scale_human_record(&id, &robot, sr.clone(), sl.clone()).unwrap();
    let s = size_robot(&robot, &rec, &options()).unwrap();
    let h = size_robot(
        &id.human.robot,
        &biped_sizing::RobotRecord {
            motion: id.motion.clone(),
            loads: id.loads.clone(),
            strides_right: sr,
            strides_left: sl,
            source: String::new(),
        },
        &options(),
    )
    .unwrap();
    // Closed form: GRF and gravity torques scale by force × length = μ/λ (inertial ones by
    // μ/λ², small in stance); the push-off ankle peak is GRF-dominated: within 3 %.
    let k = (60.0 / 72.6) / (1.8034 / 1.28);
    for j in [2, 5] {
        let ratio = s.joints[j].peak_nm / h.joints[j].peak_nm;
        assert!(
            (ratio / k - 1.0).abs() < 0.03,
            "{}: ratio {ratio} vs μ/λ {k}",
            s.joints[j].joint
        );
    }
    // Angular speeds are unchanged with the cadence kept.
    approx::assert_relative_eq!(
        s.joints[1].peak_speed_rad_s,
        h.joints[1].peak_speed_rad_s,
        max_relative = 1e-12
    );
    // The embedded mean stride (long trial, 2 strides) is a second source for the same robot:
    // ankle peaks agree within 15 % of the single recorded stride.
    let e = size_robot(
        &robot,
        &embedded_record(&robot, 200.0, 3).unwrap(),
        &options(),
    )
    .unwrap();
    let (pe, pr) = (e.joints[2].peak_nm, s.joints[2].peak_nm);
    assert!(
        (pe / pr - 1.0).abs() < 0.15,
        "embedded ankle {pe} vs recorded {pr}"
    );
    // Ankle per motor is half the ankle peak (report §1.3).
    approx::assert_relative_eq!(
        s.ankle_per_motor_nm,
        0.5 * s.joints[2].peak_nm.max(s.joints[5].peak_nm),
        epsilon = 1e-12
    );
}
