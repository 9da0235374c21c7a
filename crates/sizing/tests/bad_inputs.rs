//! Bad inputs of issue 6 give typed, clear errors: force and motion records that do not
//! overlap, a force file with no mapping to feet, missing columns, an `.osim` without the
//! bodies needed (tests/osim.rs), bad catalogue values (src/motor.rs).

#![allow(clippy::unwrap_used)]

use std::path::PathBuf;

use biped_gait::{Grf, ReadOptions, read_storage};
use biped_sizing::{HumanModel, HumanOptions, OsimModel, SizingError, foot_mapping, run_human};

fn dir() -> Option<PathBuf> {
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

fn tmp(name: &str, text: &str) -> PathBuf {
    let p = std::env::temp_dir().join(format!("biped-sizing-{}-{name}", std::process::id()));
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn records_that_do_not_overlap() {
    let Some(d) = dir() else { return };
    let human = HumanModel::from_osim(
        &OsimModel::from_file(&d.join("subject01.osim")).unwrap(),
        HumanOptions::default(),
    )
    .unwrap();
    let ik = read_storage(&d.join("subject01_walk_IK.mot"), &ReadOptions::default()).unwrap();
    let mut grf = Grf::from_files(
        &d.join("subject01_walk_grf.mot"),
        Some(&d.join("subject01_walk_grf.xml")),
        0.0,
    )
    .unwrap();
    for t in &mut grf.time {
        *t += 10.0;
    }
    let e = run_human(human, &ik, grf, 6.0).unwrap_err();
    assert!(matches!(e, SizingError::NoOverlap { .. }), "{e}");
    assert!(e.to_string().contains("10 .. 12.5 s"), "{e}");
}

#[test]
fn forces_not_on_feet() {
    let on_pelvis = "<OpenSimDocument><ExternalLoads><objects><ExternalForce name=\"push\"><applied_to_body>pelvis</applied_to_body><force_identifier>f</force_identifier><point_identifier>p</point_identifier><torque_identifier>t</torque_identifier></ExternalForce></objects></ExternalLoads></OpenSimDocument>";
    let e = foot_mapping(&tmp("pelvis.xml", on_pelvis)).unwrap_err();
    assert!(
        matches!(&e, SizingError::NotAFoot { body, .. } if body == "pelvis"),
        "{e}"
    );
    let none = "<OpenSimDocument><ExternalLoads><objects/></ExternalLoads></OpenSimDocument>";
    let e = foot_mapping(&tmp("none.xml", none)).unwrap_err();
    assert!(matches!(e, SizingError::NoFootForces { .. }), "{e}");
}

#[test]
fn missing_coordinate_column() {
    let Some(d) = dir() else { return };
    let human = HumanModel::from_osim(
        &OsimModel::from_file(&d.join("subject01.osim")).unwrap(),
        HumanOptions::default(),
    )
    .unwrap();
    let text = std::fs::read_to_string(d.join("subject01_walk_IK.mot"))
        .unwrap()
        .replace("knee_angle_r", "knee_r_renamed");
    let ik = read_storage(&tmp("ik.mot", &text), &ReadOptions::default()).unwrap();
    let grf = Grf::from_files(
        &d.join("subject01_walk_grf.mot"),
        Some(&d.join("subject01_walk_grf.xml")),
        0.0,
    )
    .unwrap();
    let e = run_human(human, &ik, grf, 6.0).unwrap_err();
    assert!(
        matches!(&e, SizingError::MissingColumn { column, .. } if column == "knee_angle_r"),
        "{e}"
    );
    assert!(e.to_string().contains("knee_r_renamed"), "{e}");
}
