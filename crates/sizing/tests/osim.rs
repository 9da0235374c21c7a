//! The `.osim` reader and the planar human built from it, against independent sources:
//! the segment table of `shared/data/README.md` (read from the file by hand), OpenSim 4.6's
//! own `SimmSpline` values (`fixtures/opensim/knee_spline.json`, `tools/opensim_knee_spline.py`),
//! and the default robot table of `fixtures/robot.json` (issue 2, derived from the same model
//! by scaling 1.28/1.8034 in length and 60/72.6 in mass).

#![allow(clippy::unwrap_used)]

use approx::assert_relative_eq;
use biped_sizing::{
    HumanModel, HumanOptions, KneeChoice, OsimModel, SimmSpline, SizingError, scale_body,
};

const OSIM: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../../shared/data/subject01/planar/subject01.osim"
);

fn model() -> Option<OsimModel> {
    if !std::path::Path::new(OSIM).exists() {
        eprintln!("skipping: {OSIM} not found (the shared data folder is absent)");
        return None;
    }
    Some(OsimModel::from_file(std::path::Path::new(OSIM)).unwrap())
}

#[test]
fn body_parameters_match_the_data_readme_table() {
    let Some(m) = model() else { return };
    // shared/data/README.md, "Segment parameters of planar/subject01.osim" (5 digits).
    let table: [(&str, f64, [f64; 3], [f64; 3]); 7] = [
        (
            "pelvis",
            11.3752,
            [-0.07244, 0.0, 0.0],
            [0.10423, 0.08831, 0.05871],
        ),
        (
            "femur_r",
            8.9840,
            [0.0, -0.19503, 0.0],
            [0.17022, 0.04462, 0.17950],
        ),
        (
            "tibia_r",
            3.5810,
            [0.0, -0.18456, 0.0],
            [0.04757, 0.00481, 0.04823],
        ),
        (
            "talus_r",
            0.0966,
            [0.0, 0.0, 0.0],
            [0.00120, 0.00120, 0.00120],
        ),
        (
            "calcn_r",
            1.2074,
            [0.10271, 0.03081, 0.0],
            [0.00143, 0.00397, 0.00418],
        ),
        (
            "toes_l",
            0.2092,
            [0.03554, 0.00616, 0.01797],
            [0.00010, 0.00020, 0.00010],
        ),
        (
            "torso",
            33.0685,
            [-0.03239, 0.34551, 0.0],
            [1.66031, 0.85071, 1.61178],
        ),
    ];
    for (name, mass, com, inertia) in table {
        let b = m.body(name).unwrap();
        assert_relative_eq!(b.mass_kg, mass, epsilon = 6e-5);
        for k in 0..3 {
            assert_relative_eq!(b.com_m[k], com[k], epsilon = 6e-6);
            assert_relative_eq!(b.inertia_kgm2[k], inertia[k], epsilon = 6e-6);
        }
    }
    // README: 72.6 kg subject (scaling setup); the bodies add up to it.
    assert_relative_eq!(m.total_mass_kg(), 72.6, epsilon = 1e-3);
    // README: hip centre in the pelvis (−0.07244, −0.06772, ±0.08555); ankle in the tibia
    // (0, −0.42507, 0); back joint in the pelvis (−0.10318, 0.08350, 0).
    let hip = m.joint("hip_l").unwrap();
    assert_eq!(hip.kind, "PinJoint");
    assert_eq!(hip.parent.body, "pelvis");
    assert_eq!(hip.child.body, "femur_l");
    assert_relative_eq!(hip.parent.translation_m[1], -0.06772, epsilon = 6e-6);
    assert_relative_eq!(hip.parent.translation_m[2], -0.08555, epsilon = 6e-6);
    assert_relative_eq!(
        m.joint("ankle_r").unwrap().parent.translation_m[1],
        -0.42507,
        epsilon = 6e-6
    );
    assert_relative_eq!(
        m.joint("back").unwrap().parent.translation_m[0],
        -0.10318,
        epsilon = 6e-6
    );
    assert_eq!(m.joint("knee_r").unwrap().kind, "CustomJoint");
    assert_eq!(m.joint("knee_r").unwrap().transform.len(), 6);
    assert_relative_eq!(m.gravity_mps2[1], -9.80665, epsilon = 1e-12);
}

#[test]
fn simm_spline_matches_opensim() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/opensim/knee_spline.json"
    ))
    .unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let angles: Vec<f64> = serde_json::from_value(v["angles_rad"].clone()).unwrap();
    for axis in ["translation1", "translation2"] {
        let a = &v[axis];
        let x: Vec<f64> = serde_json::from_value(a["x"].clone()).unwrap();
        let y: Vec<f64> = serde_json::from_value(a["y"].clone()).unwrap();
        let val: Vec<f64> = serde_json::from_value(a["value"].clone()).unwrap();
        let slope: Vec<f64> = serde_json::from_value(a["slope"].clone()).unwrap();
        let s = SimmSpline::new(x, y).unwrap();
        for (i, &t) in angles.iter().enumerate() {
            // OpenSim 4.6 SimmSpline::calcValue / calcDerivative (tools/opensim_knee_spline.py).
            assert_relative_eq!(s.value(t), val[i], epsilon = 1e-12);
            assert_relative_eq!(s.slope(t), slope[i], epsilon = 1e-10);
        }
    }
}

#[test]
fn scaled_human_reproduces_the_default_robot_table() {
    let Some(m) = model() else { return };
    let h = HumanModel::from_osim(&m, HumanOptions::default()).unwrap();
    let r = scale_body(&h.robot, 1.28, 60.0).unwrap();
    // Issue 2's table (fixtures/robot.json), 4–5 significant digits.
    let s = &r.segments;
    assert_relative_eq!(r.total_mass_kg, 60.0, epsilon = 1e-12);
    assert_relative_eq!(s.trunk.mass_kg, 36.7302, epsilon = 1e-4);
    assert_relative_eq!(s.trunk.com_m[0], -0.03334, epsilon = 1e-5);
    assert_relative_eq!(s.trunk.com_m[1], 0.27463, epsilon = 1e-5);
    assert_relative_eq!(s.trunk.inertia_kgm2, 1.3581, epsilon = 1e-4);
    assert_relative_eq!(s.thigh.mass_kg, 7.4248, epsilon = 1e-4);
    // The table puts the thigh COM on the hip–knee line; we keep the femur frame's COM and
    // turn it by the hinge offset δ ≈ −0.45° (the hinge is 3.6 mm behind the femur axis),
    // which moves it 1.1 mm sideways at robot size.
    assert_relative_eq!(s.thigh.com_m[0], 0.0, epsilon = 1.2e-3);
    assert_relative_eq!(s.thigh.com_m[1], -0.13843, epsilon = 1e-5);
    assert_relative_eq!(s.thigh.inertia_kgm2, 0.07473, epsilon = 1e-5);
    assert_relative_eq!(r.thigh_length_m(), 0.3229, epsilon = 1e-4);
    assert_relative_eq!(s.shank.mass_kg, 2.9595, epsilon = 1e-4);
    assert_relative_eq!(s.shank.com_m[1], -0.13100, epsilon = 1e-5);
    assert_relative_eq!(s.shank.inertia_kgm2, 0.02008, epsilon = 1e-5);
    assert_relative_eq!(r.shank_length_m(), 0.3017, epsilon = 1e-4);
    assert_relative_eq!(s.foot.mass_kg, 1.2506, epsilon = 1e-4);
    assert_relative_eq!(s.foot.com_m[0], 0.04358, epsilon = 1e-5);
    assert_relative_eq!(s.foot.com_m[1], -0.01320, epsilon = 1e-5);
    assert_relative_eq!(s.foot.inertia_kgm2, 0.00352, epsilon = 1e-5);
    // Hip centre mapping: at zero tilt the hip is h_p below/behind the pelvis origin.
    let hc = h.hip_centre(0.0, 0.6, 1.0);
    assert_relative_eq!(hc[0], 0.6 - 0.0724378, epsilon = 1e-7);
    assert_relative_eq!(hc[1], 1.0 - 0.0677247, epsilon = 1e-7);
    // A quarter turn maps (x, y) → (−y, x).
    let hc = h.hip_centre(std::f64::consts::FRAC_PI_2, 0.0, 0.0);
    assert_relative_eq!(hc[0], 0.0677247, epsilon = 1e-7);
    assert_relative_eq!(hc[1], -0.0724378, epsilon = 1e-7);
}

#[test]
fn knee_choice_moves_the_hinge_along_the_spline() {
    let Some(m) = model() else { return };
    let at = |t| {
        HumanModel::from_osim(
            &m,
            HumanOptions {
                knee: KneeChoice::AtAngle(t),
                ..Default::default()
            },
        )
        .unwrap()
    };
    // At the knot −0.174533 rad the hinge is the knot values × 1.14724 (the .osim file).
    let h = at(-0.174533);
    assert_relative_eq!(h.knee_in_femur_m[0], -0.0031 * 1.14724, epsilon = 1e-9);
    assert_relative_eq!(h.knee_in_femur_m[1], -0.3966 * 1.14724, epsilon = 1e-9);
    assert_relative_eq!(
        h.thigh_offset_rad,
        (-0.0031f64).atan2(0.3966),
        epsilon = 1e-12
    );
    // Deeper flexion lengthens the hinge distance (y knots −0.4082 at −70°).
    assert!(at(-1.22173).robot.thigh_length_m() > h.robot.thigh_length_m() + 0.01);
    let mean = HumanModel::from_osim(
        &m,
        HumanOptions {
            knee: KneeChoice::SplineMean,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(mean.knee_in_femur_m[1] < -0.45 && mean.knee_in_femur_m[1] > -0.48);
}

#[test]
fn bad_models_give_clear_errors() {
    let e =
        OsimModel::from_str("<OpenSimDocument><Model name='x'><BodySet", "bad.osim").unwrap_err();
    assert!(matches!(e, SizingError::Xml { line: 1, .. }), "{e}");
    let e = OsimModel::from_str(
        "<OpenSimDocument><Model name='x'><BodySet/></Model></OpenSimDocument>",
        "old.osim",
    )
    .unwrap_err();
    assert!(e.to_string().contains("OpenSim 3"), "{e}");
    let body = "<OpenSimDocument><Model name='x'><BodySet><objects><Body name='pelvis'><mass>abc</mass></Body></objects></BodySet><JointSet><objects/></JointSet></Model></OpenSimDocument>";
    let e = OsimModel::from_str(body, "m.osim").unwrap_err();
    assert!(
        e.to_string().contains("`abc` is not a finite number") && e.to_string().contains("mass"),
        "{e}"
    );
    let ok = "<OpenSimDocument><Model name='x'><BodySet><objects><Body name='pelvis'><mass>1</mass><mass_center>0 0 0</mass_center><inertia>1 1 1 0 0 0</inertia></Body></objects></BodySet><JointSet><objects/></JointSet></Model></OpenSimDocument>";
    let m = OsimModel::from_str(ok, "m.osim").unwrap();
    let e = HumanModel::from_osim(&m, HumanOptions::default()).unwrap_err();
    assert!(
        matches!(&e, SizingError::MissingBody { body, .. } if body == "torso"),
        "{e}"
    );
    assert!(e.to_string().contains("pelvis"), "{e}");
}
