//! Issue 11's bad inputs at the library level: typed errors naming what is wrong and where
//! (the CLI turns them into one line and exit code 2, `xtask/tests/sizing_cli.rs`).

#![allow(clippy::unwrap_used)]

use biped_gait::{ColumnKind, Table};
use biped_model::Robot;
use biped_sizing::{OsimModel, RobotMotion, SizingError, tree_from_osim};

const COORDS: [&str; 9] = [
    "x_UB", "y_UB", "q_UB", "q_rh", "q_rk", "q_ra", "q_lh", "q_lk", "q_la",
];

fn table(time: &[f64], cols: &[(&str, f64)]) -> Table {
    let mut t = Table::new("motion.csv", time.to_vec()).unwrap();
    for (n, v) in cols {
        t.push_kind(n, ColumnKind::Other, vec![*v; time.len()])
            .unwrap();
    }
    t
}

fn coords() -> Vec<(&'static str, f64)> {
    COORDS.iter().map(|c| (*c, 0.1)).collect()
}

#[test]
fn motion_without_a_coordinate_names_it() {
    let t = table(&[0.0, 0.01, 0.02, 0.03], &coords()[..4]);
    let e = RobotMotion::from_table(&t, None, false).unwrap_err();
    assert!(
        matches!(&e, SizingError::MissingColumn { column, .. } if column == "q_rk"),
        "{e}"
    );
}

#[test]
fn uneven_time_is_refused() {
    let t = table(&[0.0, 0.01, 0.02, 0.05], &coords());
    let e = RobotMotion::from_table(&t, None, false)
        .unwrap_err()
        .to_string();
    assert!(e.contains("evenly spaced") && e.contains("time"), "{e}");
}

#[test]
fn foot_force_without_cop_is_refused() {
    let mut c = coords();
    c.push(("grf_l_x_N", 1.0));
    c.push(("grf_l_y_N", 300.0));
    let t = table(&[0.0, 0.01, 0.02, 0.03], &c);
    let e = RobotMotion::from_table(&t, None, false)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("cop_l_x_m") && e.contains("no centre of pressure"),
        "{e}"
    );
}

#[test]
fn some_but_not_all_rates_is_refused() {
    let mut c = coords();
    c.push(("x_UB_dot", 0.0));
    let t = table(&[0.0, 0.01, 0.02, 0.03], &c);
    let e = RobotMotion::from_table(&t, None, false).unwrap_err();
    assert!(
        matches!(&e, SizingError::MissingColumn { column, .. } if column == "y_UB_dot"),
        "{e}"
    );
}

#[test]
fn a_loaded_foot_with_a_nan_cop_is_refused() {
    let mut c = coords();
    c.extend([
        ("grf_r_x_N", 1.0),
        ("grf_r_y_N", 300.0),
        ("cop_r_x_m", f64::NAN),
    ]);
    let t = table(&[0.0, 0.01, 0.02, 0.03], &c);
    let e = RobotMotion::from_table(&t, None, false)
        .unwrap_err()
        .to_string();
    assert!(e.contains("foot r") && e.contains("not finite"), "{e}");
}

#[test]
fn unmappable_3d_joint_names_the_joint() {
    let xml = r#"<?xml version="1.0"?><OpenSimDocument Version="40000"><Model name="m"><BodySet><objects>
        <Body name="pelvis"><mass>10</mass><mass_center>0 0 0</mass_center><inertia>1 1 1 0 0 0</inertia></Body>
        </objects></BodySet><JointSet><objects>
        <UniversalJoint name="odd"><socket_parent_frame>/ground</socket_parent_frame><socket_child_frame>/bodyset/pelvis</socket_child_frame></UniversalJoint>
        </objects></JointSet></Model></OpenSimDocument>"#;
    let m = OsimModel::from_str(xml, "odd.osim").unwrap();
    let e = tree_from_osim(&m).unwrap_err().to_string();
    assert!(
        e.contains("odd.osim")
            && e.contains("odd")
            && e.contains("UniversalJoint cannot be mapped"),
        "{e}"
    );
}

#[test]
fn an_impossible_3d_inertia_names_the_field() {
    // Ixx > Iyy + Izz: no rigid body has this inertia (triangle inequality).
    let mut r = Robot::default_robot().unwrap();
    r.segments.thigh.inertia_3d_kgm2 = Some([1.0, 0.1, 0.1, 0.0, 0.0, 0.0]);
    let e = r.validate().unwrap_err().to_string();
    assert!(
        e.contains("segments.thigh.inertia_3d_kgm2") && e.contains("Ixx"),
        "{e}"
    );
    r.segments.thigh.inertia_3d_kgm2 = Some([0.1, 0.1, 0.1, 0.2, 0.0, 0.0]);
    let e = r.validate().unwrap_err().to_string();
    assert!(e.contains("positive definite"), "{e}");
    // Older files without the field still load: the embedded robot's JSON minus the tensors.
    let text = r#"{"trunk":{"mass_kg":1.0,"com_m":[0.0,0.0],"inertia_kgm2":1.0,"length_m":null}}"#;
    let s: serde_json::Value = serde_json::from_str(text).unwrap();
    let seg: biped_model::Segment = serde_json::from_value(s["trunk"].clone()).unwrap();
    assert_eq!(seg.inertia_3d_kgm2, None);
}
