//! The issue-11 parts of the sizing section of `reproduce`: Fig. 1.4 with every motor of a
//! leg (3-D inverse dynamics of the 3-D trial scaled to the robot), the three-column sizing
//! table (scaled human, the robot's own free walk, a `--motion` file if one is given to
//! `reproduce`), the motor choice with the motor mass against the robot's 60 kg, and the 3-D
//! OpenSim check. Without `../shared/data` only the fixture-based parts run, and the text says so.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use anyhow::Result;
use biped_gait::{ReadOptions, read_storage};
use biped_sizing::{
    Human3Inputs, Sizing, Sizing3, SizingOptions, human3_inverse_dynamics, size_robot3,
};

use super::motion::{MotionOutcome, size_motion};
use super::three_d::{robot3_from_files, shared_long, sizing3_json};
use super::{Args, catalogue, force_strides};
use crate::cli;
use crate::plot::{Figure, Panel, Series};
use crate::report::Report;

static MOTION: OnceLock<PathBuf> = OnceLock::new();

/// A robot motion file for the third column of the sizing table (`reproduce --motion`).
pub fn set_reproduce_motion(path: Option<PathBuf>) {
    if let Some(p) = path {
        let _ = MOTION.set(p);
    }
}

/// The robot's own free walk (`walk --mode balanced`, issue 10, recorded at 1 kHz, its
/// default; each row carries the step's own q̈ and torques, so the rate does not matter).
fn own_walk(rep: &Report, opt: &SizingOptions) -> Result<(MotionOutcome, f64)> {
    let dir = rep.out.join("sizing_walk");
    let seconds = if rep.quick { 2.0 } else { 6.0 };
    let req = biped_scenario::walk::WalkRequest {
        seconds,
        ..Default::default()
    };
    let b = crate::walk_balanced::simulate(&req, true, None)?;
    crate::walk_balanced::write_outputs(&b, &dir, "walk_balanced")?;
    crate::cli::write_json(&dir.join("walk.json"), &b.summary())?;
    let robot = biped_model::Robot::default_robot()?;
    Ok((
        size_motion(
            &robot,
            &dir.join("walk_balanced_series.csv"),
            None,
            opt,
            false,
        )?,
        seconds,
    ))
}

fn col(s: &Sizing, k: usize) -> String {
    let j = |i: usize| s.joints[i].peak_nm.max(s.joints[i + 3].peak_nm);
    let r = |i: usize| s.joints[i].rms_nm.max(s.joints[i + 3].rms_nm);
    format!("{:.1} / {:.1}", j(k), r(k))
}

/// (joint index, title, chosen motor (name, peak), rating multiplier) of one panel.
type PanelSpec<'a> = (usize, &'a str, Option<(String, f64)>, f64);

fn fig_1_4_3d(s: &Sizing3, dir: &Path, stem: &str) -> Result<()> {
    let motor = |k: usize| {
        s.leg
            .choices
            .get(k)
            .map(|c| (c.motor.clone(), c.motor_peak_nm))
    };
    let spec: [PanelSpec; 6] = [
        (0, "hip flexion", motor(0), 1.0),
        (1, "hip abduction", motor(1), 1.0),
        (2, "hip rotation", motor(2), 1.0),
        (3, "knee", motor(3), 1.0),
        (4, "ankle pitch (2 motors)", motor(4), 2.0),
        (5, "ankle abduction (passive)", None, 1.0),
    ];
    let mut panels = Vec::new();
    for (k, title, m, mult) in spec {
        let mut series = Vec::new();
        for (side, j) in [("right", &s.joints[k]), ("left", &s.joints[k + 6])] {
            let c = &j.cycle;
            let pts: Vec<(f64, f64)> = (0..c.mean.len())
                .map(|i| (100.0 * c.fraction(i), c.mean[i]))
                .collect();
            if side == "right" {
                let band = (0..c.mean.len())
                    .map(|i| {
                        (
                            100.0 * c.fraction(i),
                            c.mean[i] - c.sd[i],
                            c.mean[i] + c.sd[i],
                        )
                    })
                    .collect();
                series.push(
                    Series::line(
                        format!("right (mean ± SD, {} strides)", c.n_strides),
                        pts,
                        0,
                    )
                    .with_band(band),
                );
            } else {
                series.push(Series::dashed(
                    format!("left (mean, {} strides)", c.n_strides),
                    pts,
                    1,
                ));
            }
        }
        if let Some((name, peak)) = m {
            let r = peak * mult;
            series.push(Series::dashed(
                format!("{name} peak{}", if mult > 1.0 { " × 2" } else { "" }),
                vec![(0.0, -r), (100.0, -r)],
                3,
            ));
            series.push(Series::dashed("", vec![(0.0, r), (100.0, r)], 3));
        }
        panels.push(Panel {
            title: format!("{title} torque"),
            x_label: "gait cycle (%)".into(),
            y_label: "torque (N·m)".into(),
            series,
            ..Default::default()
        });
    }
    Figure::grid(panels, 3).save(dir, stem)?;
    Ok(())
}

/// 3-D OpenSim check rows: ours vs `fixtures/opensim/subject01_3d_id.sto` over the first
/// right stride (0.618–1.853 s); OpenSim's peaks only where the data are absent.
fn opensim3d_rows() -> Vec<(String, String, String, String)> {
    let Ok(os) = read_storage(
        &cli::fixture("opensim/subject01_3d_id.sto"),
        &ReadOptions::default(),
    ) else {
        return vec![];
    };
    let ours = shared_long().and_then(|f| {
        human3_inverse_dynamics(&Human3Inputs::new(&f[0], &f[1], &f[2], Some(&f[3])), 0.0)
            .ok()?
            .opensim_table()
            .ok()
    });
    let mut rows = Vec::new();
    for c in [
        "hip_flexion_r_moment",
        "hip_adduction_r_moment",
        "hip_rotation_r_moment",
        "knee_angle_r_moment",
        "ankle_angle_r_moment",
        "subtalar_angle_r_moment",
    ] {
        let Ok(b) = os.column(c) else { continue };
        let idx: Vec<usize> = (0..os.time.len())
            .filter(|&i| (0.618..=1.853).contains(&os.time[i]))
            .collect();
        let pk = |x: &[f64], ii: &[usize]| {
            ii.iter()
                .map(|&i| x[i])
                .fold(0.0f64, |m, v| if v.abs() > m.abs() { v } else { m })
        };
        let pb = pk(b, &idx);
        let cell = match ours.as_ref().and_then(|t| t.column(c).ok().map(|a| (t, a))) {
            Some((t, a)) => {
                let pairs: Vec<(usize, usize)> = idx
                    .iter()
                    .filter_map(|&j| {
                        t.time
                            .iter()
                            .position(|&u| (u - os.time[j]).abs() < 1e-4)
                            .map(|i| (i, j))
                    })
                    .collect();
                let rms = (pairs
                    .iter()
                    .map(|&(i, j)| (a[i] - b[j]).powi(2))
                    .sum::<f64>()
                    / pairs.len().max(1) as f64)
                    .sqrt();
                let ii: Vec<usize> = pairs.iter().map(|p| p.0).collect();
                format!(
                    "peak {:.2}; RMS diff {rms:.3} ({:.2} % of OpenSim's peak)",
                    pk(a, &ii),
                    100.0 * rms / pb.abs()
                )
            }
            None => "(../shared/data absent: not run; OpenSim's committed result shown)".into(),
        };
        rows.push((
            format!("OpenSim 3-D check, human, right stride: {c}"),
            format!("OpenSim 4.6 peak {pb:.2}"),
            cell,
            "same inputs, 6 Hz; same joint tree (docs/validation.md)".into(),
        ));
    }
    rows
}

/// Adds the issue-11 rows, table and figure to the sizing section.
pub fn reproduce3(rep: &mut Report, planar: &Sizing) -> Result<()> {
    let args = Args::defaults();
    let opt = SizingOptions {
        safety_factor: args.safety_factor,
        ankle_share: biped_sizing::DEFAULT_ANKLE_SHARE,
        catalogue: catalogue(&args)?,
        fea: super::fea()?,
    };
    let (walk, walk_s) = own_walk(rep, &opt)?;
    let given = match MOTION.get() {
        Some(p) => Some((
            p.clone(),
            size_motion(&biped_model::Robot::default_robot()?, p, None, &opt, false)?,
        )),
        None => None,
    };
    let three = match shared_long() {
        Some(f) => {
            let robot = biped_model::Robot::default_robot()?;
            let (rec, hid) = robot3_from_files(&robot, [&f[0], &f[1], &f[2], &f[3]])?;
            let (r, l) = force_strides(&hid.grf);
            let (r, l) = (
                biped_gait::strides_within(&hid.time, &r),
                biped_gait::strides_within(&hid.time, &l),
            );
            Some(
                size_robot3(
                    &rec,
                    &r,
                    &l,
                    &opt.catalogue,
                    opt.safety_factor,
                    0.5,
                    robot.total_mass_kg,
                )
                .map_err(super::user)?,
            )
        }
        None => None,
    };
    if let Some(s3) = &three {
        fig_1_4_3d(s3, &rep.out, "fig_1_4_all_motors")?;
    }
    let checks = opensim3d_rows();
    let third = given.as_ref().map(|(p, m)| (p.display().to_string(), m));
    let mut table = String::from(
        "| peak / RMS torque (N·m), larger side | scaled human (embedded mean stride) | the robot's own free walk (balanced mode) | ",
    );
    table.push_str(&third.as_ref().map_or(
        "--motion (none given: `cargo xtask reproduce --motion FILE`)".to_string(),
        |t| format!("--motion {}", t.0),
    ));
    table.push_str(" |\n|---|---|---|---|\n");
    for k in 0..3 {
        table.push_str(&format!(
            "| {} | {} | {} | {} |\n",
            ["hip", "knee", "ankle"][k],
            col(planar, k),
            col(&walk.sizing, k),
            third.as_ref().map_or("—".into(), |t| col(&t.1.sizing, k))
        ));
    }
    table.push_str(&format!(
        "| chosen motor (one type, SF {:.1}) | {} | {} | {} |\n",
        opt.safety_factor,
        planar.robot_motor.motor,
        walk.sizing.robot_motor.motor,
        third
            .as_ref()
            .map_or("—".into(), |t| t.1.sizing.robot_motor.motor.clone())
    ));
    let sec = rep.section("Every motor of the leg (issue 11: 3-D inverse dynamics, the robot's own walk, datasheet motors)");
    sec.text(format!(
        "Three motions of the robot, planar inverse dynamics (eq. 3.26):\n\n{table}\nThe robot's own walk: `walk --mode balanced --seconds {walk_s}` (the free robot, issue 10) \
         recorded at its default 1 kHz ({}), sized from its series file like any `--motion`. Each row holds the state at the start of a step with that step's own q̈ and torques, \
         so its `torque_check` is near zero at any recording rate (the supported walk's, whose rows pair an end state with the step's torques, needed every step: test \
         `torque_check_of_a_simulated_supported_walk_is_near_zero`, docs/sizing.md). Its torques reach the controller's 100 N·m limit at heel strikes, so this column's motor need exceeds the \
         scaled human's (docs/walking.md, motor check).",
        walk.derivation
    ));
    if let Some(c) = &walk.check {
        sec.row(
            "torque_check of the free (balanced) walk at 1 kHz, RMS per joint (N·m)",
            "—",
            c.joints
                .iter()
                .map(|d| format!("{} {:.1}", d.name, d.rms))
                .collect::<Vec<_>>()
                .join(", "),
            "aim ≤ 0.5 N·m RMS per joint (issue 11)",
        );
    }
    match &three {
        Some(s3) => {
            sec.text(format!(
                "3-D: recursive Newton–Euler over the robot's 3-D leg (hip flexion, adduction, rotation, knee, ankle pitch, passive ankle abduction; 3-D inertias of `fixtures/robot.json`) walking \
                 subject01's 3-D trial (`../shared/data/subject01/long`, 0.5–4.0 s) scaled to the robot ({}). Motors from the datasheet entries of `fixtures/motors.json` (peak ≥ {:.1} × peak, RMS ≤ rated, \
                 linear torque–speed envelope).",
                s3.source, opt.safety_factor
            ));
            for j in &s3.joints[..6] {
                let left = format!("{}_l", j.joint.trim_end_matches("_r"));
                let l = s3.joints.iter().find(|x| x.joint == left);
                sec.row(
                    format!(
                        "3-D {} peak / RMS torque (N·m), right | left",
                        j.joint.trim_end_matches("_r")
                    ),
                    "—",
                    format!(
                        "{:.1} / {:.1} | {:.1} / {:.1}",
                        j.peak_nm,
                        j.rms_nm,
                        l.map_or(f64::NAN, |x| x.peak_nm),
                        l.map_or(f64::NAN, |x| x.rms_nm)
                    ),
                    if j.joint.starts_with("ankle_abd") {
                        "passive: the load its bearing/stop must hold"
                    } else {
                        ""
                    },
                );
            }
            for c in &s3.leg.choices {
                sec.row(
                    format!("motor: {}", c.joint),
                    "—",
                    format!(
                        "{} ({} N·m peak ≥ {:.1}; RMS {:.1} ≤ rated {}: {}; {} kg)",
                        c.motor,
                        c.motor_peak_nm,
                        c.required_nm,
                        c.rms_nm,
                        c.rated_nm,
                        if c.continuous_ok { "ok" } else { "NOT ok" },
                        c.mass_kg.map_or("?".into(), |m| format!("{m}"))
                    ),
                    if c.joint.starts_with("ankle") {
                        "two motors in series, 0.5 of the ankle torque each"
                    } else {
                        ""
                    },
                );
            }
            sec.row(
                "motor mass, both legs (12 motors)",
                "—",
                format!(
                    "{:.2} kg = {:.1} % of the robot's 60 kg",
                    s3.leg.mass_both_legs_kg,
                    100.0 * s3.motor_mass_fraction
                ),
                "waist motors not sized",
            );
            sec.figure("Fig. 1.4 (ours, 3-D): every motor of a leg over the gait cycle, right mean ± SD and left, with the chosen motors' peak torque", "fig_1_4_all_motors");
        }
        None => {
            sec.text("3-D sizing not run: `../shared/data/subject01/long` is absent (the 3-D trial is not a fixture). The 3-D OpenSim rows below show OpenSim's committed result only.");
        }
    }
    for r in checks {
        sec.row(r.0, r.1, r.2, r.3);
    }
    if let Some(s3) = &three {
        rep.summary("sizing_3d", sizing3_json(s3, opt.safety_factor));
    }
    rep.summary(
        "sizing_own_walk",
        super::to_json(&walk.sizing, opt.safety_factor),
    );
    Ok(())
}
