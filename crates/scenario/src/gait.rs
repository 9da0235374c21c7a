//! Gait analysis of an OpenSim IK record (report §1.3, §4.2): heel strikes and toe-offs from
//! the vertical GRF crossing its threshold (force plates) or, without forces, from Zeni et al.'s
//! (2008) hip–ankle reversal; strides, stance fractions, the mean stride time, and the 101-point
//! normalised cycles (mean ± SD) of each joint. `cargo xtask gait` and the fuzz harness call
//! these; figures and files are the CLI's.

use biped_gait::{
    DEFAULT_MIN_PHASE_S, FootEvents, Grf, LegLengths, MeanCycle, Stride, Table, events_from_force,
    events_from_kinematics, mean_sd_of, normalise_interval, stride_stats, strides, strides_within,
};
use serde_json::{Value, json};

use crate::error::ScenarioError;

/// The joints whose cycles are computed (each with `_r` and `_l`).
pub const JOINTS: [&str; 3] = ["hip_flexion", "knee_angle", "ankle_angle"];

/// Events, strides and statistics of both feet.
pub struct Analysis {
    /// Right then left events.
    pub events: [FootEvents; 2],
    /// Right then left strides (complete, from the events' record).
    pub strides: [Vec<Stride>; 2],
    /// Mean stance fraction per foot, if any stride had a toe-off.
    pub stance: [Option<f64>; 2],
    /// Mean stride time over both feet (s), if any stride.
    pub stride_time_s: Option<f64>,
    /// "force" or "kinematics".
    pub source: &'static str,
}

/// Finds the events (force if given, else kinematics) and their statistics.
pub fn analyse(ik: &Table, grf: Option<&Grf>, cutoff_hz: f64) -> Result<Analysis, ScenarioError> {
    let (events, source) = match grf {
        Some(g) => (
            [
                events_from_force(
                    &g.time,
                    &g.right.vertical_n(),
                    g.threshold_n,
                    DEFAULT_MIN_PHASE_S,
                ),
                events_from_force(
                    &g.time,
                    &g.left.vertical_n(),
                    g.threshold_n,
                    DEFAULT_MIN_PHASE_S,
                ),
            ],
            "force",
        ),
        None => {
            let legs = LegLengths::from_robot(&biped_model::Robot::default_robot()?);
            (
                [
                    events_from_kinematics(ik, "r", &legs, cutoff_hz)?,
                    events_from_kinematics(ik, "l", &legs, cutoff_hz)?,
                ],
                "kinematics",
            )
        }
    };
    let st = [strides(&events[0]), strides(&events[1])];
    let stance = [
        stride_stats(&st[0], "right")
            .ok()
            .map(|s| s.stance_fraction),
        stride_stats(&st[1], "left").ok().map(|s| s.stance_fraction),
    ];
    let all: Vec<f64> = st.iter().flatten().map(Stride::duration_s).collect();
    let stride_time_s = (!all.is_empty()).then(|| all.iter().sum::<f64>() / all.len() as f64);
    Ok(Analysis {
        events,
        strides: st,
        stance,
        stride_time_s,
        source,
    })
}

/// The JSON of the issue: strides, heel strikes, stance fraction, stride time.
pub fn gait_json(a: &Analysis) -> Value {
    let opt = |v: Option<f64>| {
        v.filter(|x| x.is_finite())
            .map_or(Value::Null, |x| json!(x))
    };
    json!({
        "strides": {"right": a.strides[0].len(), "left": a.strides[1].len()},
        "heel_strikes_s": {"right": a.events[0].heel_strikes_s, "left": a.events[1].heel_strikes_s},
        "stance_fraction": {"right": opt(a.stance[0]), "left": opt(a.stance[1])},
        "stride_time_s": opt(a.stride_time_s),
    })
}

/// Normalised cycles (101 points) of each joint over the strides inside the IK record:
/// mean ± SD when at least two, the single stride otherwise.
pub fn cycles(ik: &Table, a: &Analysis) -> Result<Vec<(String, MeanCycle)>, ScenarioError> {
    let mut out = Vec::new();
    for (k, side) in ["r", "l"].iter().enumerate() {
        let inside = strides_within(&ik.time, &a.strides[k]);
        if inside.is_empty() {
            continue;
        }
        for j in JOINTS {
            let name = format!("{j}_{side}");
            let x = ik.column(&name)?;
            let curves: Vec<Vec<f64>> = inside
                .iter()
                .map(|s| normalise_interval(&ik.time, x, s.start_s, s.end_s, 101))
                .collect();
            out.push((name, mean_sd_of(&curves)));
        }
    }
    Ok(out)
}
