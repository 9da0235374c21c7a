//! `cargo xtask sizing --motion FILE [--grf FILE]`: sizing of a motion of the robot itself
//! in its own coordinates (the series files `walk` writes, or any table with the same
//! column names: `biped_sizing::motion_file`), and `torque_check` when the file carries
//! applied joint torques (`biped_sizing::torque_check`).

use std::path::Path;

use anyhow::Result;
use biped_gait::{
    DEFAULT_MIN_PHASE_S, ReadOptions, Table, events_from_force, read_csv, read_storage, strides,
};
use biped_model::Robot;
use biped_sizing::{
    RobotMotion, RobotRecord, Sizing, SizingOptions, TorqueCheck, angle_columns, size_robot,
    torque_check,
};
use serde_json::{Value, json};

use super::user;
use crate::cli;

/// What a `--motion` run produced.
pub(crate) struct MotionOutcome {
    /// Planar sizing of the motion.
    pub sizing: Sizing,
    /// The record (for the table).
    pub rec: RobotRecord,
    /// `torque_check` when the file has torques.
    pub check: Option<TorqueCheck>,
    /// Which derivatives ran.
    pub derivation: String,
}

/// Reads a `.csv`, `.sto` or `.mot` table with the motion file's angle columns.
pub(crate) fn read_table(path: &Path) -> Result<Table> {
    let opts = ReadOptions {
        angle_columns: angle_columns(),
        ..ReadOptions::default()
    };
    let is_csv = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("csv"));
    let t = if is_csv {
        read_csv(path, &opts)
    } else {
        read_storage(path, &opts)
    };
    t.map_err(cli::bad)
}

/// Reads, sizes and checks a robot motion file.
pub(crate) fn size_motion(
    robot: &Robot,
    path: &Path,
    grf: Option<&Path>,
    opt: &SizingOptions,
    central: bool,
) -> Result<MotionOutcome> {
    let t = read_table(path)?;
    let forces = grf.map(read_table).transpose()?;
    let m = RobotMotion::from_table(&t, forces.as_ref(), central).map_err(user)?;
    let fy = |l: &Vec<Option<biped_sizing::FootLoad2>>| -> Vec<f64> {
        l.iter().map(|x| x.map_or(0.0, |f| f.force_n[1])).collect()
    };
    let st = |f: Vec<f64>| {
        strides(&events_from_force(
            &m.motion.time,
            &f,
            20.0,
            DEFAULT_MIN_PHASE_S,
        ))
    };
    let rec = RobotRecord {
        motion: m.motion.clone(),
        loads: m.loads.clone(),
        strides_right: st(fy(&m.loads.right)),
        strides_left: st(fy(&m.loads.left)),
        source: format!("robot motion {} ({})", path.display(), m.derivation),
    };
    let sizing = size_robot(robot, &rec, opt).map_err(user)?;
    let check = match m.torques {
        Some(_) => Some(torque_check(robot, &m, 2).map_err(user)?.0),
        None => None,
    };
    Ok(MotionOutcome {
        sizing,
        rec,
        check,
        derivation: m.derivation,
    })
}

/// The `torque_check` block of the JSON result.
pub(crate) fn check_json(c: &TorqueCheck) -> Value {
    let d = |x: &biped_sizing::Diff| json!({"name": x.name, "rms": cli::num(x.rms), "peak": cli::num(x.peak), "reference_peak": cli::num(x.reference_peak)});
    json!({
        "joints_nm": c.joints.iter().map(d).collect::<Vec<_>>(),
        "base": c.base.iter().map(d).collect::<Vec<_>>(),
        "file_has_residuals": c.file_has_residuals,
        "body_weight_n": cli::num(c.body_weight_n),
        "base_rms_fraction_of_weight": c.base_rms_fraction_of_weight.map(cli::num),
        "samples": c.samples,
        "note": "joints: inverse dynamics minus the file's applied torques; base: the generalised forces the motion needs on x, y, pitch minus the file's applied residuals (a supported walk's support forces) when it has them",
    })
}
