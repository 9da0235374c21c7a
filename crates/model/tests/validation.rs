//! Every validation rule of the robot description, each checked on a copy of the default
//! robot with one field broken; and the default robot against the derivation table of the
//! foundation issue (subject01.osim scaled by 1.28/1.8034 and 60/72.6).

use approx::assert_relative_eq;
use biped_model::{ChainDesc, ModelError, Robot};
use serde_json::Value;

fn default_json() -> Value {
    serde_json::from_str(biped_model::DEFAULT_ROBOT_JSON).expect("fixture is JSON")
}

fn load(v: &Value) -> Result<Robot, ModelError> {
    Robot::from_json_str(&v.to_string(), "test.json")
}

fn set(v: &mut Value, path: &[&str], x: Value) {
    let mut cur = v;
    for (i, k) in path.iter().enumerate() {
        if i + 1 == path.len() {
            cur[*k] = x;
            return;
        }
        cur = &mut cur[*k];
    }
}

fn err_of(path: &[&str], x: Value) -> String {
    let mut v = default_json();
    set(&mut v, path, x);
    load(&v).expect_err("must be rejected").to_string()
}

/// The numbers of the derivation table (foundation issue, from subject01.osim).
#[test]
fn default_robot_matches_derivation_table() {
    let r = Robot::default_robot().expect("default robot is valid");
    let s = &r.segments;
    assert_relative_eq!(r.total_mass_kg, 60.0);
    assert_relative_eq!(r.height_m, 1.28);
    assert_relative_eq!(r.segment_mass_sum(), 60.0, epsilon = 1e-3);
    assert_relative_eq!(s.trunk.mass_kg, 36.7302);
    assert_relative_eq!(s.trunk.com_m[1], 0.27463);
    assert_relative_eq!(s.thigh.inertia_kgm2, 0.07473);
    assert_relative_eq!(r.thigh_length_m() + r.shank_length_m(), 0.3229 + 0.3017);
    assert_relative_eq!(r.contact.radius_m, 0.03);
    // Standing hip height: leg + ankle-to-sphere-bottom (0.0225 + 0.03).
    assert_relative_eq!(r.standing_hip_height_m(), 0.6246 + 0.0525, epsilon = 1e-12);
}

#[test]
fn non_finite_is_rejected_with_field_name() {
    // JSON cannot carry NaN: a description built in code can, and validate() names it.
    let mut r = Robot::default_robot().expect("default robot");
    r.segments.thigh.mass_kg = f64::NAN;
    let e = r.validate().expect_err("NaN rejected").to_string();
    assert!(
        e.contains("segments.thigh.mass_kg") && e.contains("finite"),
        "{e}"
    );
    let mut r = Robot::default_robot().expect("default robot");
    r.segments.foot.com_m[1] = f64::INFINITY;
    let e = r.validate().expect_err("inf rejected").to_string();
    assert!(e.contains("segments.foot.com_m[1]"), "{e}");
    // An overflowing literal is refused by the parser, with line and column.
    let text = default_json()
        .to_string()
        .replace("\"mass_kg\":7.4248", "\"mass_kg\":1e999");
    assert!(text.contains("1e999"));
    let e = Robot::from_json_str(&text, "t.json")
        .expect_err("overflow")
        .to_string();
    assert!(e.starts_with("t.json: line 1, column"), "{e}");
}

#[test]
fn mass_must_be_positive() {
    let e = err_of(&["segments", "thigh", "mass_kg"], (-1.0).into());
    assert!(
        e.contains("segments.thigh.mass_kg") && e.contains("> 0"),
        "{e}"
    );
}

#[test]
fn inertia_must_be_positive() {
    let e = err_of(&["segments", "shank", "inertia_kgm2"], 0.0.into());
    assert!(e.contains("segments.shank.inertia_kgm2"), "{e}");
}

#[test]
fn length_must_be_positive_and_present() {
    let e = err_of(&["segments", "shank", "length_m"], (-0.3).into());
    assert!(e.contains("segments.shank.length_m"), "{e}");
    let e = err_of(&["segments", "thigh", "length_m"], Value::Null);
    assert!(e.contains("segments.thigh.length_m"), "{e}");
    let e = err_of(&["height_m"], 0.0.into());
    assert!(e.contains("height_m"), "{e}");
}

#[test]
fn masses_must_add_up() {
    let e = err_of(&["total_mass_kg"], 61.0.into());
    assert!(e.contains("total_mass_kg") && e.contains("60.0000"), "{e}");
}

#[test]
fn joint_range_needs_min_below_max() {
    let mut v = default_json();
    v["leg_chain"]["joints"][4]["min_rad"] = 0.5.into();
    v["leg_chain"]["joints"][4]["max_rad"] = 0.5.into();
    let e = load(&v).expect_err("rejected").to_string();
    assert!(
        e.contains("leg_chain.joints[4] (knee)") && e.contains("min < max"),
        "{e}"
    );
}

#[test]
fn unknown_field_and_malformed_json_name_line_and_column() {
    let mut v = default_json();
    v["segments"]["thigh"]["mass_lb"] = 3.0.into();
    let e = load(&v).expect_err("unknown field").to_string();
    assert!(e.contains("unknown field `mass_lb`"), "{e}");
    let e = Robot::from_json_str("{\n  \"name\": \"x\",\n  \"height_m\": ,\n}", "bad.json")
        .expect_err("malformed")
        .to_string();
    assert!(e.starts_with("bad.json: line 3, column"), "{e}");
}

#[test]
fn missing_file_is_an_io_error() {
    let e = Robot::from_file(std::path::Path::new("/no/such/robot.json")).expect_err("io");
    assert!(matches!(e, ModelError::Io { .. }));
    assert!(ChainDesc::from_file(std::path::Path::new("/no/such/chain.json")).is_err());
}

#[test]
fn contact_spheres_are_checked() {
    let e = err_of(&["contact", "radius_m"], 0.0.into());
    assert!(e.contains("contact.radius_m"), "{e}");
    let e = err_of(&["contact", "toe_m"], serde_json::json!([-0.1, -0.0225]));
    assert!(e.contains("contact.toe_m[0]"), "{e}");
}

#[test]
fn empty_chain_and_duplicate_joint_names_are_rejected() {
    let mut v = default_json();
    v["leg_chain"]["joints"] = Value::Array(vec![]);
    assert!(
        load(&v)
            .expect_err("empty")
            .to_string()
            .contains("leg_chain.joints")
    );
    let mut v = default_json();
    v["leg_chain"]["joints"][1]["name"] = "waist_yaw".into();
    assert!(
        load(&v)
            .expect_err("dup")
            .to_string()
            .contains("duplicate joint name")
    );
}

#[test]
fn extreme_but_finite_values_are_refused_as_not_physical() {
    // Issue 13's fuzz finding: a gravity of 1e308 m/s² was accepted and turned the dynamics'
    // outputs into null. Each bound names the field and the range.
    for (path, v, needle) in [
        (&["gravity_mps2"][..], 1e308, "gravity_mps2"),
        (&["height_m"][..], 1e6, "height_m"),
        (
            &["segments", "thigh", "length_m"][..],
            1e9,
            "segments.thigh.length_m",
        ),
        (
            &["segments", "trunk", "com_m"][..],
            f64::NAN,
            "segments.trunk.com_m",
        ),
    ] {
        let e = if path.last() == Some(&"com_m") {
            err_of(path, serde_json::json!([1e300, 0.2]))
        } else {
            err_of(path, v.into())
        };
        assert!(e.contains(needle), "{e}");
        assert!(e.contains("not physical") || e.contains("finite"), "{e}");
    }
}

#[test]
fn torque_limits_are_optional_positive_and_per_joint() {
    // Absent in the default robot (the free walk then uses the report's ±100 N·m).
    assert!(
        Robot::default_robot()
            .expect("robot")
            .torque_limits_nm
            .is_none()
    );
    let mut v = default_json();
    v["torque_limits_nm"] =
        serde_json::json!({"hip_nm": 150.0, "knee_nm": 120.0, "ankle_nm": 90.0});
    let r = load(&v).expect("valid limits");
    let t = r.torque_limits_nm.expect("limits");
    // Order of the simulation's joints: hip, knee, ankle of the right leg, then the left.
    assert_eq!(t.per_joint(), [150.0, 120.0, 90.0, 150.0, 120.0, 90.0]);
    // Round trip through the writer.
    let back = Robot::from_json_str(&r.to_json_string(), "back.json").expect("round trip");
    assert_eq!(back.torque_limits_nm, r.torque_limits_nm);
    let e = err_of(
        &["torque_limits_nm"],
        serde_json::json!({"hip_nm": -5.0, "knee_nm": 120.0, "ankle_nm": 90.0}),
    );
    assert!(e.contains("torque_limits_nm.hip_nm"), "{e}");
    let e = err_of(
        &["torque_limits_nm"],
        serde_json::json!({"hip_nm": 100.0, "knee_nm": 120.0}),
    );
    assert!(e.contains("ankle_nm"), "{e}");
}
