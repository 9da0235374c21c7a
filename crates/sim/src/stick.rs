//! Points of a stick figure of the planar robot at a configuration q (eq. 3.1), for the
//! filmstrip of a walk: trunk top, hip centre, and per leg knee, ankle, heel and toe
//! (sphere centres), from `biped-dyn`'s forward kinematics (eq. 3.5, 3.10).

use biped_dyn::{Body, Data, Model, kinematics, point_position};

/// World points of the stick figure, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StickFigure {
    /// Top of the trunk (along the trunk axis, at robot height − standing hip height).
    pub trunk_top: [f64; 2],
    /// Hip centre.
    pub hip: [f64; 2],
    /// Right leg: knee, ankle, heel, toe.
    pub right: [[f64; 2]; 4],
    /// Left leg: knee, ankle, heel, toe.
    pub left: [[f64; 2]; 4],
}

/// The stick figure at `q`; `trunk_length_m` sets the trunk line.
pub fn stick_figure(
    model: &Model,
    data: &mut Data,
    q: &[f64; 9],
    trunk_length_m: f64,
) -> StickFigure {
    kinematics(model, data, q, &[0.0; 9]);
    let leg = |data: &Data, foot: Body, knee: usize, ankle: usize| {
        [
            data.joint_pos_m[knee],
            data.joint_pos_m[ankle],
            point_position(model, data, foot, model.heel_m),
            point_position(model, data, foot, model.toe_m),
        ]
    };
    StickFigure {
        trunk_top: point_position(model, data, Body::Trunk, [0.0, trunk_length_m]),
        hip: data.joint_pos_m[0],
        right: leg(data, Body::RightFoot, 1, 2),
        left: leg(data, Body::LeftFoot, 3, 4),
    }
}
