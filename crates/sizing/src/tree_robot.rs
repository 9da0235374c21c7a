//! The robot as a [`Tree`] for the 3-D inverse dynamics ([`crate::rnea3`]).
//!
//! - [`tree_from_dh`]: any DH chain of `biped-kin`'s tables (report eq. 2.1, Table 2.1):
//!   modified `T = Rx(α₍ᵢ₋₁₎)·Tx(a₍ᵢ₋₁₎)·Rz(θᵢ)·Tz(dᵢ)` = pre `Rx(α)·Tx(a)·Tz(d)` then a
//!   rotation about z by `q + offset` (Rz and Tz commute); standard `Rz(θ)·Tz(d)·Tx(a)·Rx(α)` =
//!   rotation then post `Tz(d)·Tx(a)·Rx(α)`. Lengths in metres (the chain's unit converted).
//! - [`planar_tree`]: the planar 9-DOF model of `biped-dyn` (report eq. 3.1) as a tree: base
//!   x, y translations and pitch, hips, knees, ankles about the lateral axis, the sagittal
//!   inertia `inertia_kgm2` on all three axes (as the URDF export did); the legs at
//!   z = ±`hip_half_width_m` (right leg +z, OpenSim's frame: x forward, y up, z right).
//! - [`robot_tree3`]: the robot's 3-D leg for sizing every motor: base 6 DOF at the hip
//!   centre (OpenSim's pelvis order: translations, then tilt z, list x, rotation y), then per
//!   leg hip flexion (z), adduction (x), rotation (y), knee (z), ankle pitch (z) and the
//!   passive ankle abduction (x), with OpenSim's coordinate names and signs (right leg; the
//!   left leg's adduction and rotation axes are mirrored, −x and −y, as OpenSim's left leg).
//!   Link lengths are the robot's (hip half-width d1, thigh d3, shank a5 of Table 2.1);
//!   inertias the robot file's 3-D tensors (`segments.*.inertia_3d_kgm2`) or, where absent,
//!   the sagittal inertia on all three axes (a placeholder, said in the result's note).
//!
//! Why not the DH table's own axes: the corrected Table 2.1 (`docs/errata.md`, erratum 11)
//! at q = 0 has joint axes, in frame {0}, vertical (J0), lateral (J1 "hip abduction"),
//! forward (J2 "hip flexion"), vertical (J3), lateral (J4), lateral (J5 "ankle abduction"),
//! vertical (J6 "ankle flexion"): J1/J2 and J5/J6 carry each other's names and J6 is a yaw in
//! the straight posture (it reproduces eq. 2.4, not the robot's anatomy). The sizing leg
//! keeps the report's joint set and lengths with the axes of Fig. 1.3 (`docs/sizing.md`).

use biped_model::{ChainDesc, DhConvention, Robot, Segment};

use crate::osim::AxisFunction;
use crate::rnea3::{Frame3, Inertia3, Iso, JointKind, Tree, rot};
use nalgebra::Vector3;

/// Base coordinates of the robot trees (OpenSim's pelvis names), in Q's order.
pub const BASE3: [&str; 6] = [
    "pelvis_tx",
    "pelvis_ty",
    "pelvis_tz",
    "pelvis_tilt",
    "pelvis_list",
    "pelvis_rotation",
];

/// Leg coordinates of [`robot_tree3`] per side (`_r`/`_l` appended).
pub const LEG3: [&str; 6] = [
    "hip_flexion",
    "hip_adduction",
    "hip_rotation",
    "knee_angle",
    "ankle_angle",
    "subtalar_angle",
];

// One frame of the robot trees: every field of `Frame3` but `post` (identity) is an input.
#[allow(clippy::too_many_arguments)]
fn frame(
    name: String,
    parent: Option<usize>,
    pre: Iso,
    kind: JointKind,
    axis: [f64; 3],
    coordinate: Option<usize>,
    function: AxisFunction,
    body: Option<Inertia3>,
) -> Frame3 {
    Frame3 {
        name,
        parent,
        pre,
        kind,
        axis,
        coordinate,
        function,
        post: Iso::identity(),
        body,
    }
}

const LIN: AxisFunction = AxisFunction::Linear { a: 1.0, b: 0.0 };

/// A DH chain as a tree hanging from `parent` (module header); `bodies[i]` is carried by
/// joint i's frame (DH frame {i}). Coordinates are appended to `tree.coordinates`.
pub fn tree_from_dh(
    tree: &mut Tree,
    chain: &ChainDesc,
    parent: Option<usize>,
    bodies: &[Option<Inertia3>],
) {
    let s = chain.length_unit.to_metres();
    let mut prev = parent;
    for (i, j) in chain.joints.iter().enumerate() {
        let (a, d) = (j.a * s, j.d * s);
        let rx = rot(Vector3::x(), j.alpha_rad);
        let fixed = Iso {
            r: rx,
            p: rx * Vector3::new(a, 0.0, d),
        };
        let k = tree.coordinates.len();
        tree.coordinates.push(j.name.clone());
        let (pre, post) = match chain.convention {
            DhConvention::Modified => (fixed, Iso::identity()),
            DhConvention::Standard => (
                Iso::identity(),
                Iso {
                    r: rx,
                    p: Vector3::new(a, 0.0, d),
                },
            ),
        };
        tree.frames.push(Frame3 {
            name: j.name.clone(),
            parent: prev,
            pre,
            kind: JointKind::Revolute,
            axis: [0.0, 0.0, 1.0],
            coordinate: Some(k),
            function: AxisFunction::Linear {
                a: 1.0,
                b: j.offset_rad,
            },
            post,
            body: bodies.get(i).copied().flatten(),
        });
        prev = Some(tree.frames.len() - 1);
    }
}

/// A planar segment as a 3-D body: COM (x, y, 0); inertia the 3-D tensor if given and
/// `use_3d`, else the sagittal one on all axes; `mirror` for the left leg (−Ixz, −Iyz).
pub fn segment_inertia(s: &Segment, mirror: bool, use_3d: bool) -> Inertia3 {
    let i = s.inertia_3d_kgm2.filter(|_| use_3d).unwrap_or([
        s.inertia_kgm2,
        s.inertia_kgm2,
        s.inertia_kgm2,
        0.0,
        0.0,
        0.0,
    ]);
    let m = if mirror { -1.0 } else { 1.0 };
    Inertia3::from_osim(
        s.mass_kg,
        [s.com_m[0], s.com_m[1], 0.0],
        [i[0], i[1], i[2], i[3], m * i[4], m * i[5]],
    )
}

/// The planar 9-DOF model as a tree (module header); coordinates in `biped_dyn`'s q order.
pub fn planar_tree(robot: &Robot) -> Tree {
    let g = robot.gravity_mps2;
    let mut t = Tree {
        frames: Vec::new(),
        coordinates: biped_dyn::COORD_NAMES
            .iter()
            .map(|s| s.to_string())
            .collect(),
        gravity_mps2: [0.0, -g, 0.0],
    };
    let s = &robot.segments;
    let id = Iso::identity;
    t.frames.push(frame(
        "x".into(),
        None,
        id(),
        JointKind::Prismatic,
        [1.0, 0.0, 0.0],
        Some(0),
        LIN,
        None,
    ));
    t.frames.push(frame(
        "y".into(),
        Some(0),
        id(),
        JointKind::Prismatic,
        [0.0, 1.0, 0.0],
        Some(1),
        LIN,
        None,
    ));
    t.frames.push(frame(
        "pitch".into(),
        Some(1),
        id(),
        JointKind::Revolute,
        [0.0, 0.0, 1.0],
        Some(2),
        LIN,
        Some(segment_inertia(&s.trunk, false, false)),
    ));
    for (side, z, k0) in [("r", 1.0, 3), ("l", -1.0, 6)] {
        let w = robot.hip_half_width_m * z;
        let hip = t.frames.len();
        t.frames.push(frame(
            format!("hip_{side}"),
            Some(2),
            Iso::translation([0.0, 0.0, w]),
            JointKind::Revolute,
            [0.0, 0.0, 1.0],
            Some(k0),
            LIN,
            Some(segment_inertia(&s.thigh, z < 0.0, false)),
        ));
        t.frames.push(frame(
            format!("knee_{side}"),
            Some(hip),
            Iso::translation([0.0, -robot.thigh_length_m(), 0.0]),
            JointKind::Revolute,
            [0.0, 0.0, 1.0],
            Some(k0 + 1),
            LIN,
            Some(segment_inertia(&s.shank, z < 0.0, false)),
        ));
        t.frames.push(frame(
            format!("ankle_{side}"),
            Some(hip + 1),
            Iso::translation([0.0, -robot.shank_length_m(), 0.0]),
            JointKind::Revolute,
            [0.0, 0.0, 1.0],
            Some(k0 + 2),
            LIN,
            Some(segment_inertia(&s.foot, z < 0.0, false)),
        ));
    }
    t
}

/// The robot's 3-D tree for sizing every motor (module header). Frame names: `trunk`,
/// `thigh_r`, `shank_r`, `foot_r`, … (the last frame of each segment).
pub fn robot_tree3(robot: &Robot) -> Tree {
    let g = robot.gravity_mps2;
    let mut t = Tree {
        frames: Vec::new(),
        coordinates: BASE3.iter().map(|s| s.to_string()).collect(),
        gravity_mps2: [0.0, -g, 0.0],
    };
    let s = &robot.segments;
    let id = Iso::identity;
    let axes = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    for k in 0..3 {
        t.frames.push(frame(
            BASE3[k].into(),
            k.checked_sub(1),
            id(),
            JointKind::Prismatic,
            axes[k],
            Some(k),
            LIN,
            None,
        ));
    }
    for (k, ax) in [(3, 2), (4, 0), (5, 1)] {
        let body = (k == 5).then(|| segment_inertia(&s.trunk, false, true));
        let name = if k == 5 {
            "trunk".to_string()
        } else {
            BASE3[k].to_string()
        };
        t.frames.push(frame(
            name,
            Some(k - 1),
            id(),
            JointKind::Revolute,
            axes[ax],
            Some(k),
            LIN,
            body,
        ));
    }
    for (side, z) in [("r", 1.0), ("l", -1.0)] {
        let m = z < 0.0;
        let k0 = t.coordinates.len();
        for n in LEG3 {
            t.coordinates.push(format!("{n}_{side}"));
        }
        let w = robot.hip_half_width_m * z;
        let mut add = |name: String, pre: Iso, axis: [f64; 3], k: usize, body: Option<Inertia3>| {
            let parent = if k == 0 { 5 } else { t.frames.len() - 1 };
            t.frames.push(frame(
                name,
                Some(parent),
                pre,
                JointKind::Revolute,
                axis,
                Some(k0 + k),
                LIN,
                body,
            ));
        };
        add(
            format!("hip_flexion_{side}"),
            Iso::translation([0.0, 0.0, w]),
            [0.0, 0.0, 1.0],
            0,
            None,
        );
        add(
            format!("hip_adduction_{side}"),
            id(),
            [z, 0.0, 0.0],
            1,
            None,
        );
        add(
            format!("thigh_{side}"),
            id(),
            [0.0, z, 0.0],
            2,
            Some(segment_inertia(&s.thigh, m, true)),
        );
        add(
            format!("shank_{side}"),
            Iso::translation([0.0, -robot.thigh_length_m(), 0.0]),
            [0.0, 0.0, 1.0],
            3,
            Some(segment_inertia(&s.shank, m, true)),
        );
        add(
            format!("ankle_angle_{side}"),
            Iso::translation([0.0, -robot.shank_length_m(), 0.0]),
            [0.0, 0.0, 1.0],
            4,
            None,
        );
        add(
            format!("foot_{side}"),
            id(),
            [z, 0.0, 0.0],
            5,
            Some(segment_inertia(&s.foot, m, true)),
        );
    }
    t
}
