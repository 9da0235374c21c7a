//! `cargo xtask gait`: gait events, stride and stance statistics, normalised cycles and
//! report-Fig.-4.2-style plots (joint angles and angular velocities against time, raw and
//! filtered) of an OpenSim IK file, with events from a force file when given (vertical GRF
//! crossing 20 N) or from kinematics (Zeni's hip–ankle reversal). `reproduce` adds the
//! section "Gait data and reference trajectory (report §1.3, §4.2)".

use std::path::PathBuf;

use anyhow::Result;
use biped_gait::{
    DEFAULT_MIN_PHASE_S, GaitError, Grf, MEAN_STRIDE_STO, MeanCycle, ReadOptions,
    ReferenceTrajectory, Scaling, StanceGrf, events_from_force, parse_storage, read_storage,
    stride_stats, strides,
};
use serde_json::json;

use biped_scenario::gait::{JOINTS, analyse, cycles, gait_json};

use crate::cli;
use crate::report::Report;

mod figures;

pub use figures::fig_4_2;
use figures::{cycles_figure, reference_figure};

/// Flags of `cargo xtask gait`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// OpenSim IK motion file (`.mot`/`.sto`) with hip_flexion_*, knee_angle_*, ankle_angle_*.
    #[arg(long)]
    pub ik: PathBuf,
    /// Force file (`.mot`); events come from its vertical GRF. Without it: kinematic events.
    #[arg(long)]
    pub grf: Option<PathBuf>,
    /// ExternalLoads `.xml` mapping force columns to feet (default: the `.xml` beside --grf,
    /// else guessed from the labels).
    #[arg(long)]
    pub loads: Option<PathBuf>,
    /// Output directory for figures and CSV.
    #[arg(long, default_value = "target/gait")]
    pub out: PathBuf,
    /// Print the JSON summary on stdout.
    #[arg(long)]
    pub json: bool,
    /// Low-pass cutoff (Hz) for the filtered curves.
    #[arg(long, default_value_t = 6.0)]
    pub cutoff_hz: f64,
    /// Vertical-force threshold (N) for contact.
    #[arg(long, default_value_t = 20.0)]
    pub threshold_n: f64,
}

fn bad(e: GaitError) -> anyhow::Error {
    cli::bad(e)
}

fn cycles_csv(c: &[(String, MeanCycle)]) -> String {
    let mut s = String::from("cycle_pct");
    for (n, _) in c {
        s.push_str(&format!(",{n}_deg,{n}_sd_deg"));
    }
    s.push('\n');
    for k in 0..101 {
        s.push_str(&k.to_string());
        for (_, m) in c {
            s.push_str(&format!(
                ",{:.6},{:.6}",
                m.mean[k].to_degrees(),
                m.sd[k].to_degrees()
            ));
        }
        s.push('\n');
    }
    s
}

/// Runs `cargo xtask gait`.
pub fn run(args: &Args) -> Result<()> {
    let ik = read_storage(&args.ik, &ReadOptions::default()).map_err(bad)?;
    let grf = match &args.grf {
        Some(p) => Some(Grf::from_files(p, args.loads.as_deref(), args.threshold_n).map_err(bad)?),
        None if args.loads.is_some() => return Err(cli::bad("--loads needs --grf")),
        None => None,
    };
    let a = analyse(&ik, grf.as_ref(), args.cutoff_hz).map_err(cli::bad)?;
    cli::ensure_dir(&args.out)?;
    fig_4_2(&ik, args.cutoff_hz, &args.out, "gait_angles_velocities")?;
    let c = cycles(&ik, &a).map_err(cli::bad)?;
    if !c.is_empty() {
        cli::write_atomic(&args.out.join("gait_cycles.csv"), cycles_csv(&c).as_bytes())?;
        cycles_figure(&c, &args.out, "gait_cycles")?;
    }
    let js = gait_json(&a);
    cli::write_atomic(
        &args.out.join("gait.json"),
        (serde_json::to_string_pretty(&js)? + "\n").as_bytes(),
    )?;
    if args.json {
        cli::print_json(&js)?;
    } else {
        println!("events from {}", a.source);
        for (k, leg) in ["right", "left"].iter().enumerate() {
            let hs: Vec<String> = a.events[k]
                .heel_strikes_s
                .iter()
                .map(|t| format!("{t:.3}"))
                .collect();
            println!(
                "{leg}: {} strides, heel strikes [{}] s, stance {}",
                a.strides[k].len(),
                hs.join(", "),
                a.stance[k].map_or("n/a".into(), |f| format!("{:.1} %", 100.0 * f))
            );
        }
        if let Some(t) = a.stride_time_s {
            println!("mean stride time {t:.3} s");
        }
        println!("figures and CSV in {}", args.out.display());
    }
    Ok(())
}

/// Largest jump of q, q̇, q̈ across the stride seam t = T (relative to each signal's range).
fn seam_jump(r: &ReferenceTrajectory) -> [f64; 3] {
    let t = r.stride_time_s();
    let (a, b) = (r.eval(t * (1.0 - 1e-12)), r.eval(t * (1.0 + 1e-12)));
    let mut out = [0.0f64; 3];
    for j in 0..6 {
        out[0] = out[0].max((a.0[j] - b.0[j]).abs());
        out[1] = out[1].max((a.1[j] - b.1[j]).abs());
        out[2] = out[2].max((a.2[j] - b.2[j]).abs());
    }
    out
}

/// Adds "Gait data and reference trajectory (report §1.3, §4.2)".
pub fn reproduce(rep: &mut Report) -> Result<()> {
    let fixture = parse_storage(
        MEAN_STRIDE_STO,
        "fixtures/gait/mean_stride.sto",
        &ReadOptions::default(),
    )?;
    let hv = |k: &str| -> Result<f64> {
        fixture
            .header_value(k)
            .and_then(|v| v.parse().ok())
            .ok_or_else(|| anyhow::anyhow!("fixtures/gait/mean_stride.sto lacks {k}"))
    };
    let long = cli::shared_data()
        .map(|d| d.join("subject01/long/subject01_walk1_grf.mot"))
        .filter(|p| p.is_file());
    let (stance, stride_t, hs_right, note) = match &long {
        Some(p) => {
            let g = Grf::from_files(p, None, 20.0)?;
            let ev = [
                events_from_force(&g.time, &g.right.vertical_n(), 20.0, DEFAULT_MIN_PHASE_S),
                events_from_force(&g.time, &g.left.vertical_n(), 20.0, DEFAULT_MIN_PHASE_S),
            ];
            let sr = stride_stats(&strides(&ev[0]), "right")?;
            let sl = stride_stats(&strides(&ev[1]), "left")?;
            let t = (sr.stride_time_s + sl.stride_time_s) / 2.0;
            (
                [sr.stance_fraction, sl.stance_fraction],
                t,
                Some(ev[0].heel_strikes_s.clone()),
                "measured now on the 15 s force file `subject01/long/subject01_walk1_grf.mot` \
                 (vertical GRF crossing 20 N)"
                    .to_string(),
            )
        }
        None => (
            [hv("stance_fraction_r")?, hv("stance_fraction_l")?],
            hv("stride_time_s")?,
            None,
            "**long-file check skipped** (`../shared/data` absent): stance and stride time are \
             read from the committed fixture `fixtures/gait/mean_stride.sto`"
                .to_string(),
        ),
    };
    let keep = ReferenceTrajectory::default_robot()?;
    let froude = ReferenceTrajectory::embedded(Scaling::froude())?;
    let sc = Scaling::report();
    let human_v = hv("human_speed_mps")?;
    let stance_grf = StanceGrf::embedded(sc)?;
    let peak_fy = stance_grf.fy_n.iter().cloned().fold(f64::MIN, f64::max);
    let jump = seam_jump(&keep);
    reference_figure(&keep, &rep.out, "gait_reference")?;
    let fig42 = match cli::shared_data().map(|d| d.join("subject01/planar/subject01_walk_IK.mot")) {
        Some(p) if p.is_file() => {
            let ik = read_storage(&p, &ReadOptions::default())?;
            fig_4_2(&ik, 6.0, &rep.out, "gait_fig4_2")?;
            true
        }
        _ => false,
    };
    let report_speed = rep.number("scale.robot_speed_mps")?.f64()?;
    let report_ratio = rep.number("scale.length_ratio")?.f64()?;
    let cells = (
        rep.cell("gait.stance_fraction"),
        rep.cell("gait.swing_fraction"),
        rep.cell("scale.length_ratio"),
        rep.cell("scale.robot_speed_mps"),
    );
    let s = rep.section("Gait data and reference trajectory (report §1.3, §4.2)");
    s.text(format!(
        "Human data: OpenSim subject01 treadmill walk (72.6 kg, 1.8034 m; the report's \
         \"simtk.org, 1.80 m\" subject). Gait events and stance fractions: {note}. The \
         reference trajectory is a C² periodic cubic spline through the mean normalised stride \
         of `fixtures/gait/mean_stride.sto` (`cargo xtask make-fixtures`), left leg at phase \
         {:.3} of the right stride, scaled to the robot keeping cadence as the report does \
         (angles unchanged, lengths ÷ {:.4}, GRF × 60/72.6). The OpenSim → robot sign mapping \
         is the identity (robot knee + = extension, as OpenSim's knee_angle).",
        keep.left_phase(),
        sc.length_ratio()
    ));
    if let Some(hs) = &hs_right {
        let list: Vec<String> = hs.iter().map(|t| format!("{t:.3}")).collect();
        s.text(format!("Right heel strikes (s): {}.", list.join(", ")));
    }
    s.row(
        "right heel strikes in the 15 s record",
        "—",
        hs_right
            .as_ref()
            .map_or("skipped".into(), |h| h.len().to_string()),
        "data README: 12",
    );
    s.row(
        "stance fraction, right",
        cells.0.clone(),
        format!("{:.3}", stance[0]),
        "report: ~60 % (textbook); data README: 0.638",
    );
    s.row(
        "stance fraction, left",
        cells.0,
        format!("{:.3}", stance[1]),
        "data README: 0.631",
    );
    s.row(
        "swing fraction, right",
        cells.1,
        format!("{:.3}", 1.0 - stance[0]),
        "1 − stance",
    );
    s.row(
        "stride time (human)",
        "—",
        format!("{stride_t:.3} s"),
        "data README: ≈ 1.226 s",
    );
    s.row(
        "length ratio human/robot",
        cells.2,
        format!("{:.4}", sc.length_ratio()),
        format!("1.8034/1.28; the report rounds to {report_ratio}"),
    );
    s.row(
        "human walking speed",
        format!("{:.2} m/s (0.786 × 1.4)", report_speed * report_ratio),
        format!("{human_v:.3} m/s"),
        "belt speed from the stance ankle's backward speed (IK + planar FK)",
    );
    s.row(
        "robot walking speed (keep cadence)",
        cells.3,
        format!("{:.3} m/s", keep.speed_mps()),
        format!(
            "human speed ÷ {:.4} (with the data README's 1.10 m/s: {:.3} m/s); the report \
             divides 1.10 by 1.4",
            sc.length_ratio(),
            sc.speed(1.10)
        ),
    );
    s.row(
        "robot walking speed (Froude)",
        "—",
        format!("{:.3} m/s", froude.speed_mps()),
        format!(
            "alternative: stride time {:.3} s instead of {:.3} s",
            froude.stride_time_s(),
            keep.stride_time_s()
        ),
    );
    s.row(
        "peak vertical GRF of one stance (robot)",
        "—",
        format!("{peak_fy:.0} N"),
        format!(
            "{:.2} × robot weight; human × 60/72.6",
            peak_fy / (60.0 * 9.80665)
        ),
    );
    s.row(
        "reference seam jump |Δq|, |Δq̇|, |Δq̈|",
        "—",
        format!(
            "{:.1e} rad, {:.1e} rad/s, {:.1e} rad/s²",
            jump[0], jump[1], jump[2]
        ),
        "periodic spline: continuous to rounding",
    );
    s.figure("Robot reference trajectory (scaled subject01 mean stride, 2.5 strides): joint angles, velocities, hip-centre path and trunk pitch", "gait_reference");
    if fig42 {
        s.figure("Report Fig. 4.2 style: subject01 planar IK, raw (dots) and 6 Hz zero-lag filtered (lines) angles and angular velocities", "gait_fig4_2");
    }
    rep.summary(
        "gait",
        json!({
            "long_file_checked": long.is_some(),
            "heel_strikes_right_s": hs_right,
            "stance_fraction": {"right": cli::num(stance[0]), "left": cli::num(stance[1])},
            "stride_time_s": cli::num(stride_t),
            "length_ratio": cli::num(sc.length_ratio()),
            "human_speed_mps": cli::num(human_v),
            "robot_speed_mps": {"keep_cadence": cli::num(keep.speed_mps()), "froude": cli::num(froude.speed_mps())},
            "robot_stride_time_s": {"keep_cadence": cli::num(keep.stride_time_s()), "froude": cli::num(froude.stride_time_s())},
            "peak_vertical_grf_robot_n": cli::num(peak_fy),
            "seam_jump": [cli::num(jump[0]), cli::num(jump[1]), cli::num(jump[2])],
        }),
    );
    Ok(())
}
