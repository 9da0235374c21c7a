//! `cargo xtask sizing`: motor sizing from gait data (report §1.3–1.4) — planar inverse
//! dynamics τ = Dq̈ + Cq̇ + G − J_GRFᵀF_ext (eq. 3.26) of the robot (default: the default
//! robot walking the embedded gait fixture) or of an OpenSim model (`--osim`), peak torques,
//! motor choice, bracket stress scaled from the report's FEA; and the report section with
//! Fig. 1.4 and the OpenSim validation.

use std::path::{Path, PathBuf};

use anyhow::Result;
use biped_gait::{
    DEFAULT_MIN_PHASE_S, Grf, Stride, Table, WriteOptions, events_from_force, strides,
    write_storage,
};
use biped_model::Robot;
use biped_sizing::{
    Catalogue, DEFAULT_SAFETY_FACTOR, Fea, HumanInputs, RobotRecord, Sizing, SizingError,
    SizingOptions, embedded_record, human_inverse_dynamics, scale_human_record, size_robot,
};
use serde_json::{Value, json};

use crate::cli;
use crate::plot::{Figure, Panel, Series};
use crate::report::Report;

/// Flags of `cargo xtask sizing`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Robot description (JSON); default: the embedded default robot.
    #[arg(long, conflicts_with = "osim")]
    pub robot: Option<PathBuf>,
    /// OpenSim model (.osim): size the human itself, output in OpenSim's names and signs.
    #[arg(long)]
    pub osim: Option<PathBuf>,
    /// IK coordinates (.mot); default: the embedded gait fixture.
    #[arg(long, requires = "grf")]
    pub ik: Option<PathBuf>,
    /// Ground reaction forces (.mot).
    #[arg(long, requires = "ik")]
    pub grf: Option<PathBuf>,
    /// ExternalLoads .xml mapping the force columns to feet.
    #[arg(long, requires = "grf")]
    pub loads: Option<PathBuf>,
    /// Motor catalogue (JSON); default: fixtures/motors.json.
    #[arg(long)]
    pub motors: Option<PathBuf>,
    /// Safety factor on the peak torque (report: 100/70 ≈ 1.4).
    #[arg(long, default_value_t = DEFAULT_SAFETY_FACTOR)]
    pub safety_factor: f64,
    /// Output directory: writes inverse_dynamics.sto and sizing.json.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print the JSON result on stdout.
    #[arg(long)]
    pub json: bool,
}

/// Input errors (files, columns, mappings) are the user's: exit 2.
fn user(e: SizingError) -> anyhow::Error {
    cli::bad(e)
}

fn fea(rep: Option<&Report>) -> Result<Fea> {
    Ok(match rep {
        Some(r) => Fea {
            torque_nm: r.number("fea.torque_nm")?.f64()?,
            hip_stress_mpa: r.number("fea.hip_stress_mpa")?.f64()?,
            knee_stress_mpa: r.number("fea.knee_stress_mpa")?.f64()?,
        },
        // Report §1.4 (fixtures/report_numbers.json fea.*).
        None => {
            let text = std::fs::read_to_string(cli::fixture("report_numbers.json"))?;
            let v: Vec<Value> = serde_json::from_str(&text)?;
            let get = |id: &str| {
                v.iter()
                    .find(|n| n["id"] == id)
                    .and_then(|n| n["value"].as_f64())
                    .ok_or_else(|| anyhow::anyhow!("report_numbers.json lacks {id}"))
            };
            Fea {
                torque_nm: get("fea.torque_nm")?,
                hip_stress_mpa: get("fea.hip_stress_mpa")?,
                knee_stress_mpa: get("fea.knee_stress_mpa")?,
            }
        }
    })
}

/// Strides of each foot from the vertical force (20 N threshold).
fn force_strides(grf: &Grf) -> (Vec<Stride>, Vec<Stride>) {
    let s = |f: &biped_gait::FootLoad| {
        strides(&events_from_force(
            &grf.time,
            &f.vertical_n(),
            20.0,
            DEFAULT_MIN_PHASE_S,
        ))
    };
    (s(&grf.right), s(&grf.left))
}

/// What one run produced.
pub struct Outcome {
    /// The sizing numbers.
    pub sizing: Sizing,
    /// Generalised forces as an OpenSim-named table.
    pub table: Table,
}

fn robot_table(rec: &RobotRecord, s: &Sizing) -> Result<Table> {
    let names = [
        "pelvis_tx_force",
        "pelvis_ty_force",
        "pelvis_tilt_moment",
        "hip_flexion_r_moment",
        "knee_angle_r_moment",
        "ankle_angle_r_moment",
        "hip_flexion_l_moment",
        "knee_angle_l_moment",
        "ankle_angle_l_moment",
    ];
    let mut t = Table::new("inverse_dynamics.sto", rec.motion.time.clone())?;
    for (k, n) in names.iter().enumerate() {
        t.push_kind(
            n,
            biped_gait::ColumnKind::Other,
            s.generalised.iter().map(|g| g[k]).collect(),
        )?;
    }
    Ok(t)
}

/// Runs one sizing (no printing).
pub fn compute(args: &Args, rep: Option<&Report>) -> Result<Outcome> {
    let catalogue = match &args.motors {
        Some(p) => Catalogue::from_json_str(
            &std::fs::read_to_string(p)
                .map_err(|e| cli::bad(format!("cannot read {}: {e}", p.display())))?,
            &p.display().to_string(),
        )
        .map_err(user)?,
        None => Catalogue::default_catalogue()?,
    };
    let opt = SizingOptions {
        safety_factor: args.safety_factor,
        ankle_share: 0.5,
        catalogue,
        fea: fea(rep)?,
    };
    if let Some(osim) = &args.osim {
        let (Some(ik), Some(grf)) = (&args.ik, &args.grf) else {
            return Err(cli::bad(
                "--osim needs --ik FILE and --grf FILE (the motion and the forces of that model)",
            ));
        };
        let hid =
            human_inverse_dynamics(&HumanInputs::new(osim, ik, grf, args.loads.as_deref()), 0.0)
                .map_err(user)?;
        let (r, l) = force_strides(&hid.grf);
        let rec = RobotRecord {
            motion: hid.motion.clone(),
            loads: hid.loads.clone(),
            strides_right: r,
            strides_left: l,
            source: format!("OpenSim model {} with {}", osim.display(), ik.display()),
        };
        let mut sizing = size_robot(&hid.human.robot, &rec, &opt).map_err(user)?;
        sizing.generalised.clone_from(&hid.generalised);
        let table = hid.opensim_table()?;
        return Ok(Outcome { sizing, table });
    }
    let robot = match &args.robot {
        Some(p) => Robot::from_file(p).map_err(cli::bad)?,
        None => Robot::default_robot()?,
    };
    let rec = match (&args.ik, &args.grf) {
        (Some(ik), Some(grf)) => {
            let osim = cli::shared_data()
                .map(|d| d.join("subject01/planar/subject01.osim"))
                .filter(|p| p.is_file())
                .ok_or_else(|| cli::bad("scaling a recorded walk to the robot needs the subject's model: ../shared/data/subject01/planar/subject01.osim was not found (or size the human with --osim)"))?;
            let hid = human_inverse_dynamics(
                &HumanInputs::new(&osim, ik, grf, args.loads.as_deref()),
                20.0,
            )
            .map_err(user)?;
            let (r, l) = force_strides(&hid.grf);
            scale_human_record(&hid, &robot, r, l).map_err(user)?
        }
        _ => embedded_record(&robot, 200.0, 3).map_err(user)?,
    };
    let sizing = size_robot(&robot, &rec, &opt).map_err(user)?;
    let table = robot_table(&rec, &sizing)?;
    Ok(Outcome { sizing, table })
}

/// The JSON result of issue 6.
pub fn to_json(s: &Sizing, sf: f64) -> Value {
    let peaks: serde_json::Map<String, Value> = s
        .joints
        .iter()
        .map(|j| (j.joint.clone(), cli::num(j.peak_nm)))
        .collect();
    let mut peaks = peaks;
    peaks.insert("ankle_per_motor".into(), cli::num(s.ankle_per_motor_nm));
    let m = &s.robot_motor;
    json!({
        "source": s.source,
        "peaks_nm": peaks,
        "residuals_peak": {"pelvis_tx_force_n": cli::num(s.residual_peaks[0]), "pelvis_ty_force_n": cli::num(s.residual_peaks[1]), "trunk_moment_nm": cli::num(s.residual_peaks[2])},
        "motor": {"name": m.motor, "peak_nm": cli::num(m.motor_peak_nm), "required_nm": cli::num(m.required_nm), "envelope_margin": cli::num(m.envelope_margin), "continuous_ok": m.continuous_ok,
                  "per_joint": s.choices.iter().map(|c| json!({"joint": c.joint, "motor": c.motor, "peak_nm": cli::num(c.motor_peak_nm), "required_nm": cli::num(c.required_nm)})).collect::<Vec<_>>()},
        "safety_factor": cli::num(sf),
        "bracket_stress_mpa": {"hip": cli::num(s.hip_bracket.stress_mpa), "knee": cli::num(s.knee_bracket.stress_mpa), "proof_strength_316_mpa": biped_sizing::PROOF_STRENGTH_316_MPA,
                               "hip_safety_factor": cli::num(s.hip_bracket.safety_factor), "knee_safety_factor": cli::num(s.knee_bracket.safety_factor),
                               "note": "linear scaling of the report's finite-element result (80 N·m → 37.538 / 36.991 MPa), not a new analysis"},
        "joints": s.joints.iter().map(|j| json!({"joint": j.joint, "peak_nm": cli::num(j.peak_nm), "peak_signed_nm": cli::num(j.peak_signed_nm), "rms_nm": cli::num(j.rms_nm), "peak_speed_rad_s": cli::num(j.peak_speed_rad_s), "peak_power_w": cli::num(j.peak_power_w), "strides": j.cycle.n_strides})).collect::<Vec<_>>(),
    })
}

/// `cargo xtask sizing`.
pub fn run(args: &Args) -> Result<()> {
    let o = compute(args, None)?;
    let v = to_json(&o.sizing, args.safety_factor);
    if let Some(dir) = &args.out {
        cli::ensure_dir(dir)?;
        write_storage(
            &o.table,
            &dir.join("inverse_dynamics.sto"),
            &WriteOptions {
                in_degrees: false,
                decimals: Some(6),
            },
        )?;
        cli::write_json(&dir.join("sizing.json"), &v)?;
    }
    if args.json {
        cli::print_json(&v)?;
    } else {
        let s = &o.sizing;
        println!("{}", s.source);
        for j in &s.joints {
            println!(
                "{:8} peak {:7.1} N·m  rms {:6.1} N·m  |ω| {:5.2} rad/s  power {:6.1} W",
                j.joint, j.peak_signed_nm, j.rms_nm, j.peak_speed_rad_s, j.peak_power_w
            );
        }
        println!(
            "ankle per motor {:.1} N·m; motor {} ({} N·m peak ≥ {:.1} N·m = {:.2} × peak)",
            s.ankle_per_motor_nm,
            s.robot_motor.motor,
            s.robot_motor.motor_peak_nm,
            s.robot_motor.required_nm,
            args.safety_factor
        );
        println!(
            "brackets (linear scaling of the report's FEA): hip {:.1} MPa, knee {:.1} MPa vs 205 MPa",
            s.hip_bracket.stress_mpa, s.knee_bracket.stress_mpa
        );
    }
    Ok(())
}

fn fig_1_4(s: &Sizing, dir: &Path, stem: &str) -> Result<()> {
    let mut panels = Vec::new();
    for (k, name) in ["hip", "knee", "ankle"].iter().enumerate() {
        let mut series = Vec::new();
        for (side, j) in [("right", &s.joints[k]), ("left", &s.joints[k + 3])] {
            let c = &j.cycle;
            let pts: Vec<(f64, f64)> = (0..c.mean.len())
                .map(|i| (100.0 * c.fraction(i), c.mean[i]))
                .collect();
            let band: Vec<(f64, f64, f64)> = (0..c.mean.len())
                .map(|i| {
                    (
                        100.0 * c.fraction(i),
                        c.mean[i] - c.sd[i],
                        c.mean[i] + c.sd[i],
                    )
                })
                .collect();
            let label = if side == "right" {
                format!("right (mean ± SD, {} strides)", c.n_strides)
            } else {
                format!("left (mean, {} strides)", c.n_strides)
            };
            series.push(if side == "right" {
                Series::line(label, pts, 0).with_band(band)
            } else {
                Series::dashed(label, pts, 1)
            });
        }
        let rating = if k == 2 {
            s.robot_motor.motor_peak_nm / 0.5
        } else {
            s.robot_motor.motor_peak_nm
        };
        let what = if k == 2 {
            "2 × motor peak (two motors)"
        } else {
            "motor peak"
        };
        series.push(Series::dashed(
            format!("{} {what}", s.robot_motor.motor),
            vec![(0.0, -rating), (100.0, -rating)],
            3,
        ));
        series.push(Series::dashed("", vec![(0.0, rating), (100.0, rating)], 3));
        panels.push(Panel {
            title: format!("{name} torque"),
            x_label: "gait cycle (%)".into(),
            y_label: "torque (N·m)".into(),
            series,
            ..Default::default()
        });
    }
    Figure::grid(panels, 3).save(dir, stem)?;
    Ok(())
}

/// Adds "Motor sizing (report §1.3–1.4)" to the report.
pub fn reproduce(rep: &mut Report) -> Result<()> {
    let args = Args {
        robot: None,
        osim: None,
        ik: None,
        grf: None,
        loads: None,
        motors: None,
        safety_factor: DEFAULT_SAFETY_FACTOR,
        out: None,
        json: false,
    };
    let o = compute(&args, Some(rep))?;
    let s = &o.sizing;
    fig_1_4(s, &rep.out, "fig_1_4_sizing")?;
    let peak = |k: usize| s.joints[k].peak_nm.max(s.joints[k + 3].peak_nm);
    let (knee_cell, motor_cell) = (
        rep.cell("sizing.knee_peak_nm"),
        rep.cell("sizing.motor_peak_nm"),
    );
    let share_cell = rep.cell("sizing.ankle_motor_share");
    let (hip_cell, knee_s_cell) = (
        rep.cell("fea.hip_stress_mpa"),
        rep.cell("fea.knee_stress_mpa"),
    );
    // Validation against OpenSim: run when the data are present, else the fixture's peaks.
    let validation = validation_rows();
    let sec = rep.section("Motor sizing (report §1.3–1.4)");
    sec.text(format!(
        "Planar inverse dynamics τ = Dq̈ + Cq̇ + G − J_GRFᵀF_ext (eq. 3.26) of the default robot (1.28 m, 60 kg) walking the embedded \
         subject01 mean stride (lengths ÷ λ, cadence kept, GRF × weight ratio, CoP on the robot's foot; 3 strides at 200 Hz, \
         coordinates through the same 6 Hz zero-lag filter as OpenSim). Source: {}. Motor rule: smallest catalogue motor \
         (`fixtures/motors.json`, entries marked \"example\") with peak ≥ {:.2} × peak |τ| whose linear torque–speed envelope covers \
         every (τ, ω) of the gait. Bracket stresses are a **linear scaling of the report's finite-element result**, not a new analysis.",
        s.source, DEFAULT_SAFETY_FACTOR
    ));
    sec.row("largest joint", "knee", largest(s), "ours: hip/knee/ankle-per-motor peak; the human's largest is the ankle too (OpenSim: −130 N·m ankle vs −65 knee)");
    sec.row(
        "knee peak torque (N·m)",
        knee_cell,
        format!("{:.1}", peak(1)),
        "robot-scaled torques scale by μ/λ ≈ 0.59 from the human's",
    );
    sec.row("hip peak torque (N·m)", "—", format!("{:.1}", peak(0)), "");
    sec.row(
        "ankle peak torque (N·m)",
        "—",
        format!("{:.1}", peak(2)),
        "",
    );
    sec.row(
        "ankle torque per motor (share)",
        share_cell,
        format!("{:.1} N·m (0.5)", s.ankle_per_motor_nm),
        "two motors in series share the ankle pitch torque",
    );
    sec.row(
        "chosen motor peak torque (N·m)",
        motor_cell,
        format!(
            "{:.0} ({})",
            s.robot_motor.motor_peak_nm, s.robot_motor.motor
        ),
        format!("needs ≥ {:.1} N·m", s.robot_motor.required_nm),
    );
    sec.row(
        "hip bracket stress (MPa)",
        format!("{hip_cell} at 80 N·m"),
        format!(
            "{:.2} at {:.1} N·m (margin {:.1} vs 205 MPa)",
            s.hip_bracket.stress_mpa, s.hip_bracket.torque_nm, s.hip_bracket.safety_factor
        ),
        "linear scaling of the report's FEA",
    );
    sec.row(
        "knee bracket stress (MPa)",
        format!("{knee_s_cell} at 80 N·m"),
        format!(
            "{:.2} at {:.1} N·m (margin {:.1} vs 205 MPa)",
            s.knee_bracket.stress_mpa, s.knee_bracket.torque_nm, s.knee_bracket.safety_factor
        ),
        "linear scaling of the report's FEA",
    );
    sec.row(
        "base residuals, peak |Fx|, |Fy|, |M|",
        "—",
        format!(
            "{:.0} N, {:.0} N, {:.0} N·m",
            s.residual_peaks[0], s.residual_peaks[1], s.residual_peaks[2]
        ),
        "forces the data need that no joint provides",
    );
    for r in &validation {
        sec.row(r.0.clone(), r.1.clone(), r.2.clone(), r.3.clone());
    }
    sec.figure("Fig. 1.4 (ours): joint torque over the gait cycle, right mean ± SD and left, with the chosen motor's peak torque", "fig_1_4_sizing");
    rep.summary("sizing", to_json(s, DEFAULT_SAFETY_FACTOR));
    Ok(())
}

fn largest(s: &Sizing) -> String {
    let c = [
        ("hip", s.joints[0].peak_nm.max(s.joints[3].peak_nm)),
        ("knee", s.joints[1].peak_nm.max(s.joints[4].peak_nm)),
        ("ankle", s.joints[2].peak_nm.max(s.joints[5].peak_nm)),
    ];
    let m = c
        .iter()
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map_or("", |x| x.0);
    format!(
        "{m} (hip {:.1}, knee {:.1}, ankle {:.1} N·m)",
        c[0].1, c[1].1, c[2].1
    )
}

type Row = (String, String, String, String);

/// OpenSim comparison rows over the right stride 0.618–1.853 s.
fn validation_rows() -> Vec<Row> {
    let fixture = cli::fixture("opensim/subject01_planar_id.sto");
    let Ok(os) = biped_gait::read_storage(&fixture, &biped_gait::ReadOptions::default()) else {
        return vec![];
    };
    let cols = [
        "hip_flexion_r_moment",
        "knee_angle_r_moment",
        "ankle_angle_r_moment",
        "pelvis_tilt_moment",
        "pelvis_tx_force",
        "pelvis_ty_force",
    ];
    let ours = cli::shared_data()
        .map(|d| d.join("subject01/planar"))
        .filter(|d| d.is_dir())
        .and_then(|d| {
            let (o, ik, g, x) = (
                d.join("subject01.osim"),
                d.join("subject01_walk_IK.mot"),
                d.join("subject01_walk_grf.mot"),
                d.join("subject01_walk_grf.xml"),
            );
            human_inverse_dynamics(&HumanInputs::new(&o, &ik, &g, Some(&x)), 0.0)
                .ok()?
                .opensim_table()
                .ok()
        });
    let mut rows = Vec::new();
    for c in cols {
        let Ok(b) = os.column(c) else { continue };
        let idx: Vec<usize> = (0..os.time.len())
            .filter(|&i| (0.618..=1.853).contains(&os.time[i]))
            .collect();
        let pk_b = idx
            .iter()
            .map(|&i| b[i])
            .fold(0.0f64, |m, v| if v.abs() > m.abs() { v } else { m });
        let ours_cell = match ours.as_ref().and_then(|t| t.column(c).ok()) {
            Some(a) => {
                let rms = (idx.iter().map(|&i| (a[i] - b[i]).powi(2)).sum::<f64>()
                    / idx.len().max(1) as f64)
                    .sqrt();
                let pk_a = idx
                    .iter()
                    .map(|&i| a[i])
                    .fold(0.0f64, |m, v| if v.abs() > m.abs() { v } else { m });
                format!(
                    "peak {pk_a:.1}; RMS diff {rms:.2} ({:.1} % of OpenSim's peak)",
                    100.0 * rms / pk_b.abs()
                )
            }
            None => "(../shared/data absent: not run)".into(),
        };
        rows.push((
            format!("OpenSim check, human, right stride: {c}"),
            format!("OpenSim 4.6 peak {pk_b:.1}"),
            ours_cell,
            "same inputs, 6 Hz; knee: hinge vs spline joint (docs/validation.md)".into(),
        ));
    }
    rows
}
