//! The URDF export (docs/model.md): well-formed XML, nine joints whose order, types and axes
//! make the joint values exactly q (report eq. 3.1), masses adding up to the robot's total,
//! four contact spheres. (Loading in Pinocchio and MuJoCo: tools/check_urdf.py.)
#![allow(clippy::unwrap_used)] // tests: unwrap is the assertion

use approx::assert_relative_eq;

#[test]
fn urdf_has_nine_joints_in_q_order_and_the_robot_mass() {
    let robot = biped_model::Robot::default_robot().unwrap();
    let text = biped_dyn::urdf(&robot);
    let doc = roxmltree::Document::parse(&text).unwrap();
    let joints: Vec<_> = doc
        .descendants()
        .filter(|n| n.has_tag_name("joint"))
        .collect();
    let names: Vec<_> = joints
        .iter()
        .map(|j| j.attribute("name").unwrap())
        .collect();
    assert_eq!(
        names,
        [
            "q1_x",
            "q2_z",
            "q3_pitch",
            "q4_hip_r",
            "q5_knee_r",
            "q6_ankle_r",
            "q7_hip_l",
            "q8_knee_l",
            "q9_ankle_l"
        ]
    );
    // Pinocchio orders siblings by name: the sorted names are the same sequence.
    let mut sorted = names.clone();
    sorted.sort();
    assert_eq!(sorted, names);
    for (i, j) in joints.iter().enumerate() {
        let axis = j
            .children()
            .find(|c| c.has_tag_name("axis"))
            .unwrap()
            .attribute("xyz")
            .unwrap();
        let kind = j.attribute("type").unwrap();
        let expected = match i {
            0 => ("prismatic", "1 0 0"),
            1 => ("prismatic", "0 0 1"),
            _ => ("revolute", "0 -1 0"),
        };
        assert_eq!((kind, axis), expected, "joint {}", names[i]);
    }
    let mass: f64 = doc
        .descendants()
        .filter(|n| n.has_tag_name("mass"))
        .map(|n| n.attribute("value").unwrap().parse::<f64>().unwrap())
        .sum();
    assert_relative_eq!(mass, robot.total_mass_kg, max_relative = 1e-4);
    let spheres = doc
        .descendants()
        .filter(|n| n.has_tag_name("sphere"))
        .count();
    assert_eq!(spheres, 4);
}

#[test]
fn urdf_leg_efforts_are_the_robot_files_torque_limits() {
    // Without torque_limits_nm: the report's 100 N·m motor (§1.3) on the six leg joints;
    // with them, hip/knee/ankle on both legs.
    let efforts = |robot: &biped_model::Robot| -> Vec<f64> {
        let text = biped_dyn::urdf(robot);
        let doc = roxmltree::Document::parse(&text).unwrap();
        doc.descendants()
            .filter(|n| n.has_tag_name("joint"))
            .skip(3)
            .map(|j| {
                j.children()
                    .find(|c| c.has_tag_name("limit"))
                    .unwrap()
                    .attribute("effort")
                    .unwrap()
                    .parse::<f64>()
                    .unwrap()
            })
            .collect()
    };
    let mut robot = biped_model::Robot::default_robot().unwrap();
    assert_eq!(efforts(&robot), vec![100.0; 6]);
    robot.torque_limits_nm = Some(biped_model::TorqueLimits {
        hip_nm: 150.0,
        knee_nm: 120.0,
        ankle_nm: 90.0,
    });
    assert_eq!(
        efforts(&robot),
        vec![150.0, 120.0, 90.0, 150.0, 120.0, 90.0]
    );
}
