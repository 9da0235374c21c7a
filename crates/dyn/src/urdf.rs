//! The planar model as URDF (ROS conventions: x forward, z up, y to the robot's left), so
//! that Pinocchio, MuJoCo or RViz load exactly the model of this crate (report §3.2–3.3).
//!
//! Mapping: our planar (x, y) is URDF (x, z). Nine joints whose values are exactly q in the
//! report's order and sign (eq. 3.1): `q1_x` (prismatic, axis 1 0 0) and `q2_z` (prismatic,
//! axis 0 0 1) carry two links of negligible mass (1e-9 kg, so that MuJoCo loads the file)
//! to the hip centre, `q3_pitch` turns the trunk, then
//! `q4_hip_r`, `q5_knee_r`, `q6_ankle_r`, `q7_hip_l`, `q8_knee_l`, `q9_ankle_l`. A planar
//! counter-clockwise angle (x towards y) is a rotation about URDF −y, so every revolute axis
//! is `0 -1 0`. The names keep Pinocchio's name-ordered traversal equal to q. Each leg hangs
//! at ±`hip_half_width_m` along y: an offset along the rotation axes changes nothing in the
//! planar dynamics. Inertia tensors: where the robot file gives a segment's 3-D tensor
//! (`inertia_3d_kgm2`, ours x forward, y up, z right → URDF (x, −z, y)) it is written in
//! full, with I_yy (the sagittal axis) the planar `inertia_kgm2` so that the planar motion is
//! exactly this crate's; otherwise diagonal with I_xx = I_yy = I_zz = the sagittal inertia
//! (placeholders satisfying the triangle inequalities). The left leg mirrors the products
//! (ours Ixz, Iyz change sign). Heel and toe spheres are collision geometry of the feet.
//! The leg joints' `effort` is the robot file's `torque_limits_nm` (hip, knee, ankle), else
//! the report's 100 N·m motor, and their `lower`/`upper` the leg chain's `hip_flexion`,
//! `knee`, `ankle_flexion` ranges ([`leg_joint_limits`], as the MJCF); the base's virtual
//! joints carry a 1000 N (N·m) placeholder effort and ±100 m, ±π ranges.

use std::fmt::Write as _;

use biped_model::{Robot, Segment};

/// Writes one `<link>` with inertial data (COM planar (x, y) → URDF (x, 0, y)).
fn link(out: &mut String, name: &str, seg: &Segment, spheres: Option<(&Robot, bool)>) {
    let [cx, cy] = seg.com_m;
    let i = seg.inertia_kgm2;
    // Full tensor (ours → URDF: x → x, y → z, z → −y); the left leg mirrors Ixz, Iyz.
    let (ixx, iyy, izz, ixy, ixz, iyz) = match seg.inertia_3d_kgm2 {
        Some([xx, yy, _zz, xy, xz, yz]) => {
            let m = if name.ends_with("_l") { -1.0 } else { 1.0 };
            (xx, i, yy, -m * xz, xy, -m * yz)
        }
        None => (i, i, i, 0.0, 0.0, 0.0),
    };
    let _ = writeln!(out, "  <link name=\"{name}\">");
    let _ = writeln!(out, "    <inertial>");
    let _ = writeln!(out, "      <origin xyz=\"{cx} 0 {cy}\" rpy=\"0 0 0\"/>");
    let _ = writeln!(out, "      <mass value=\"{}\"/>", seg.mass_kg);
    let _ = writeln!(
        out,
        "      <inertia ixx=\"{ixx}\" ixy=\"{ixy}\" ixz=\"{ixz}\" iyy=\"{iyy}\" iyz=\"{iyz}\" izz=\"{izz}\"/>"
    );
    let _ = writeln!(out, "    </inertial>");
    if let Some((robot, _)) = spheres {
        let c = &robot.contact;
        for (tag, p) in [("heel", c.heel_m), ("toe", c.toe_m)] {
            let _ = writeln!(out, "    <collision name=\"{name}_{tag}\">");
            let _ = writeln!(
                out,
                "      <origin xyz=\"{} 0 {}\" rpy=\"0 0 0\"/>",
                p[0], p[1]
            );
            let _ = writeln!(
                out,
                "      <geometry><sphere radius=\"{}\"/></geometry>",
                c.radius_m
            );
            let _ = writeln!(out, "    </collision>");
        }
    }
    let _ = writeln!(out, "  </link>");
}

/// Mass (kg) and inertia (kg·m²) of the two intermediate links of the planar base. MuJoCo
/// refuses moving bodies lighter than mjMINVAL (1e-15); 1e-9 kg changes D(q) by at most
/// 2e-9 kg in D[0][0] and D[1][1] (relative 3e-11 for the 60 kg robot), and the links never
/// rotate, so their inertia enters nothing.
pub const BASE_LINK_MASS_KG: f64 = 1e-9;

/// Writes one intermediate base link with the negligible [`BASE_LINK_MASS_KG`].
fn base_link(out: &mut String, name: &str) {
    let m = BASE_LINK_MASS_KG;
    let _ = writeln!(out, "  <link name=\"{name}\">");
    let _ = writeln!(
        out,
        "    <inertial><origin xyz=\"0 0 0\" rpy=\"0 0 0\"/><mass value=\"{m}\"/>\
         <inertia ixx=\"{m}\" ixy=\"0\" ixz=\"0\" iyy=\"{m}\" iyz=\"0\" izz=\"{m}\"/></inertial>"
    );
    let _ = writeln!(out, "  </link>");
}

/// `effort` of the planar base's virtual joints (no actuator drives them; a bound no
/// contact or gravity load reaches).
const BASE_EFFORT: f64 = 1000.0;

/// Range (lower, upper) of the planar base's virtual joints: slides ±100 m, pitch ±π.
const BASE_SLIDE_RANGE_M: (f64, f64) = (-100.0, 100.0);
const BASE_PITCH_RANGE_RAD: (f64, f64) = (-std::f64::consts::PI, std::f64::consts::PI);

/// Ranges (min, max) of the planar hip, knee and ankle, rad: the leg chain's `hip_flexion`,
/// `knee` and `ankle_flexion` joints (same signs as our planar angles; the knee's [−π, 0] is
/// flexion negative), or ±π for a chain without that joint name. Used by the URDF and the
/// MJCF export alike.
pub fn leg_joint_limits(robot: &Robot) -> [(f64, f64); 3] {
    let find = |name: &str| {
        robot
            .leg_chain
            .joints
            .iter()
            .find(|j| j.name == name)
            .map(|j| (j.min_rad, j.max_rad))
            .unwrap_or(BASE_PITCH_RANGE_RAD)
    };
    [find("hip_flexion"), find("knee"), find("ankle_flexion")]
}

/// Kind, axis, range and effort of one `<joint>`.
struct JointSpec<'a> {
    kind: &'a str,
    axis: &'a str,
    range: (f64, f64),
    effort: f64,
}

/// Writes one `<joint>`.
fn joint(
    out: &mut String,
    name: &str,
    (parent, child): (&str, &str),
    xyz: [f64; 3],
    spec: JointSpec<'_>,
) {
    let JointSpec {
        kind,
        axis,
        range: (lo, hi),
        effort,
    } = spec;
    let _ = writeln!(out, "  <joint name=\"{name}\" type=\"{kind}\">");
    let _ = writeln!(out, "    <parent link=\"{parent}\"/>");
    let _ = writeln!(out, "    <child link=\"{child}\"/>");
    let _ = writeln!(
        out,
        "    <origin xyz=\"{} {} {}\" rpy=\"0 0 0\"/>",
        xyz[0], xyz[1], xyz[2]
    );
    let _ = writeln!(out, "    <axis xyz=\"{axis}\"/>");
    let _ = writeln!(
        out,
        "    <limit lower=\"{lo}\" upper=\"{hi}\" effort=\"{effort}\" velocity=\"100\"/>"
    );
    let _ = writeln!(out, "  </joint>");
}

/// The URDF text of the planar robot (see the module header for the mapping).
pub fn urdf(robot: &Robot) -> String {
    let s = &robot.segments;
    let lt = robot.thigh_length_m();
    let ls = robot.shank_length_m();
    let w = robot.hip_half_width_m;
    let mut out = String::new();
    let _ = writeln!(out, "<?xml version=\"1.0\"?>");
    let _ = writeln!(
        out,
        "<!-- Planar 9-DOF model of {} exported by biped-dyn (report eq. 3.1): joint values = q \
         = (x_UB, y_UB, q_UB, q_rh, q_rk, q_ra, q_lh, q_lk, q_la). Planar y = URDF z. \
         Gravity {} m/s^2 along -z. -->",
        robot.name, robot.gravity_mps2
    );
    let t = robot.torque_limits_or_report();
    let effort = [t.hip_nm, t.knee_nm, t.ankle_nm];
    let range = leg_joint_limits(robot);
    let base = |kind, axis, range| JointSpec {
        kind,
        axis,
        range,
        effort: BASE_EFFORT,
    };
    let hinge = |k: usize| JointSpec {
        kind: "revolute",
        axis: "0 -1 0",
        range: range[k],
        effort: effort[k],
    };
    let _ = writeln!(out, "<robot name=\"{}\">", robot.name);
    let _ = writeln!(out, "  <link name=\"world\"/>");
    for name in ["base_x", "base_z"] {
        base_link(&mut out, name);
    }
    joint(
        &mut out,
        "q1_x",
        ("world", "base_x"),
        [0.0; 3],
        base("prismatic", "1 0 0", BASE_SLIDE_RANGE_M),
    );
    joint(
        &mut out,
        "q2_z",
        ("base_x", "base_z"),
        [0.0; 3],
        base("prismatic", "0 0 1", BASE_SLIDE_RANGE_M),
    );
    link(&mut out, "trunk", &s.trunk, None);
    joint(
        &mut out,
        "q3_pitch",
        ("base_z", "trunk"),
        [0.0; 3],
        base("revolute", "0 -1 0", BASE_PITCH_RANGE_RAD),
    );
    for (side, y, first) in [("r", -w, 4), ("l", w, 7)] {
        let thigh = format!("thigh_{side}");
        let shank = format!("shank_{side}");
        let foot = format!("foot_{side}");
        link(&mut out, &thigh, &s.thigh, None);
        joint(
            &mut out,
            &format!("q{}_hip_{side}", first),
            ("trunk", &thigh),
            [0.0, y, 0.0],
            hinge(0),
        );
        link(&mut out, &shank, &s.shank, None);
        joint(
            &mut out,
            &format!("q{}_knee_{side}", first + 1),
            (&thigh, &shank),
            [0.0, 0.0, -lt],
            hinge(1),
        );
        link(&mut out, &foot, &s.foot, Some((robot, true)));
        joint(
            &mut out,
            &format!("q{}_ankle_{side}", first + 2),
            (&shank, &foot),
            [0.0, 0.0, -ls],
            hinge(2),
        );
    }
    let _ = writeln!(out, "</robot>");
    out
}
