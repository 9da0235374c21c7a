//! `cargo xtask walk`: the walking simulation of report §4.1/§4.3 — PD tracking of the
//! scaled human joint trajectories with gains tuned online by the report's swarm — in the
//! `report` mode (free trunk, as written) or the `supported` mode (trunk held on the
//! reference path by residual actuators, erratum 10), with the report's online scheme or
//! the snapshot-parallel variant. Writes the time series (CSV and `.sto`), the swarm's
//! gains per iteration, Fig. 4.3 (left-leg angles and rates against the reference),
//! Fig. 4.4 (left-hip K_P, K_D of every particle and the global best against time) and a
//! stick-figure filmstrip (SVG); prints JSON
//! `{"mode", "pso", "pso_update", "fell", "fall_time_s", "distance_m", "mean_speed_mps",
//! "rms_deg": {"hip_r", …}, "diverged_particles", "steps", "wall_s", …}`.
//! Its `reproduce` section puts the report's claims (near-perfect tracking, gains settled
//! within 3 s, 73.57 s wall time) beside ours for both modes.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use biped_gait::{WriteOptions, write_storage};
use biped_scenario::ScenarioError;
use biped_scenario::walk_report::{
    ReportWalk, ReportWalkRequest, gbest_settled_s, near_best_fraction, report_walk,
    report_walk_json,
};
use biped_sim::{JOINT_NAMES, Mode, describe_fall};
use serde_json::Value;

use crate::cli::{self, bad};
use crate::report::Report;
use crate::walk_figures::{fig_4_3, fig_4_4, filmstrip};

/// Flags of `cargo xtask walk`.
#[derive(clap::Args, Debug, Clone)]
pub struct Args {
    /// `report` (free trunk, the report as written) or `supported` (trunk on residual actuators).
    #[arg(long, default_value = "report")]
    pub mode: String,
    /// Gain tuning: `online` (the report's) or `snapshot` (parallel rollouts from one state).
    #[arg(long, default_value = "online")]
    pub pso: String,
    /// Position update of the swarm: `printed` (eq. 4.3, x <- x + v_old) or `standard`.
    #[arg(long, default_value = "printed")]
    pub update: String,
    /// Derivative of the PD law: `fd` (finite difference, the report's) or `measured`.
    #[arg(long, default_value = "fd")]
    pub derivative: String,
    /// Simulated time, s (report: 10).
    #[arg(long, default_value_t = 10.0, allow_hyphen_values = true)]
    pub seconds: f64,
    /// Seed of the swarm.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Window each particle is judged over, ms (report: 2).
    #[arg(long, default_value_t = 2.0)]
    pub window_ms: f64,
    /// Snapshot scheme: live time advanced with the global best per iteration, ms.
    #[arg(long, default_value_t = 200.0)]
    pub advance_ms: f64,
    /// Record every N-th step in the time series (1 = every 0.1 ms).
    #[arg(long, default_value_t = 10)]
    pub record_every: u64,
    /// Output directory for series, gains and figures (none: JSON only).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
    /// Robot description (balanced mode; default: the embedded robot).
    #[arg(long)]
    pub robot: Option<PathBuf>,
    /// Balanced mode: re-tune the balance parameters with the swarm first.
    #[arg(long)]
    pub tune: bool,
    /// Balanced mode, with --tune: also judge every particle on ±2° slopes and trunk mass
    /// ±20 % (the robustness cases; twice the rollouts).
    #[arg(long)]
    pub tune_robust: bool,
    /// Balanced mode: tuned parameters file (default fixtures/walk/balanced.json).
    #[arg(long)]
    pub params: Option<PathBuf>,
    /// Balanced mode: ground, `rubber` (Shore-A 80 sole, default) or `scone` (E = 2e6).
    #[arg(long, default_value = "rubber")]
    pub ground: String,
    /// Balanced mode: ground slope, degrees (+ uphill).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub slope_deg: f64,
    /// Balanced mode: joint-angle sensor noise, degrees RMS.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub noise_deg: f64,
    /// Balanced mode: torque limit per joint, N·m: one value, six (hip, knee, ankle right,
    /// then left), `motor` (the peak torque of `--motor`) or `envelope` (its torque–speed
    /// envelope τ_peak (1 − |ω|/ω₀) at each step's joint rates) [default: the robot file's
    /// `torque_limits_nm`, else 100]
    #[arg(long)]
    pub torque_limit_nm: Option<String>,
    /// Balanced mode: find the largest survived 0.1 s pushes at mid-stance, both ways.
    #[arg(long)]
    pub push_test: bool,
    /// Balanced mode, whole-body QP: bound each joint torque's change to this many N·m per
    /// millisecond (a motor's torque bandwidth; default: the parameter file's, none)
    #[arg(long)]
    pub qp_torque_rate: Option<f64>,
    /// Balanced mode: repeat the push test at this many successive right mid-stances (1–50)
    /// and report each, the smallest and the median (one moment is one sample: the survived
    /// push varies from stride to stride)
    #[arg(long)]
    pub push_scan: Option<usize>,
    /// Balanced mode: run the robustness cases and print their table.
    #[arg(long)]
    pub robustness: bool,
    /// Balanced mode: motor (fixtures/motors.json) the walk's torques and speeds are checked
    /// against (default: the one `sizing` chooses for the default robot).
    #[arg(long, default_value = crate::walk_balanced::DEFAULT_MOTOR)]
    pub motor: String,
    /// Balanced mode: compare the swarm presets on the walking tuning cost over this many
    /// seeds (reduced budget; the docs/pso.md table) and print the table.
    #[arg(long)]
    pub pso_study: Option<u64>,
    /// Balanced mode, with --tune: the horizontal pushes (N, 0.1 s) the swarm judges every
    /// particle's recovery on, from the second snapshot (default "200,-200").
    #[arg(long, default_value = "200,-200", allow_hyphen_values = true)]
    pub tune_pushes_n: String,
    /// Balanced mode, with --tune: apply those pushes at the push test's moment (the first
    /// right mid-stance after one window) instead of at the second snapshot
    #[arg(long)]
    pub tune_pushes_mid_stance: bool,
    /// Balanced mode: track this planned stride (a `stride_plan.json` written by
    /// `--plan-stride --out DIR`) instead of the scaled human reference itself.
    #[arg(long)]
    pub plan: Option<PathBuf>,
    /// Balanced mode: first plan the periodic stride closest to the human that this robot's
    /// dynamics allow within its motors (Levenberg–Marquardt, about a minute), then track it.
    #[arg(long)]
    pub plan_stride: bool,
    /// Balanced mode, with a plan: share (0–1) of the contact force in the computed torque
    /// taken from the plan's sphere forces instead of the measured ones (default: the
    /// parameters' own, 0 without a plan).
    #[arg(long)]
    pub planned_force_share: Option<f64>,
    /// Balanced mode, with --tune: swarm size.
    #[arg(long, default_value_t = 32)]
    pub tune_particles: usize,
    /// Balanced mode, with --tune: swarm iterations.
    #[arg(long, default_value_t = 30)]
    pub tune_iterations: usize,
    /// Balanced mode, with --tune: keep the 12 reshaping coefficients as given (tune only
    /// the gains and the balance parameters; e.g. when tracking a planned stride).
    #[arg(long)]
    pub tune_keep_shape: bool,
    /// Balanced mode: allocate the torques by the whole-body QP (the loaded spheres' forces
    /// chosen with the torques, the base rows exact, torque bounds and friction cones as
    /// constraints) instead of computed torque with the measured force (default: the
    /// parameters' own choice).
    #[arg(long)]
    pub whole_body_qp: bool,
    /// Balanced mode: fade the reshaping of these joint kinds out over the swing
    /// (`hip,knee,ankle`, any of them, or `none`), so that the swing leg tracks the plan or
    /// the human itself (default: the parameter file's own choice, none without one).
    #[arg(long)]
    pub shape_swing_fade: Option<String>,
    /// Balanced mode, with --tune: change cost weights, `name=value` separated by commas
    /// (names: fall, speed, effort, limit, stride_time, pitch, worst_joint, stride_length;
    /// the others keep `TuneConfig::standard`'s).
    #[arg(long)]
    pub tune_weights: Option<String>,
    /// Balanced mode, with --tune: the rollout window, s (default 6; the second snapshot is
    /// one window after the start, so a longer window also judges later steps).
    #[arg(long)]
    pub tune_window_s: Option<f64>,
}

impl Args {
    pub(crate) fn defaults(mode: &str, pso: &str, seconds: f64) -> Self {
        Args {
            mode: mode.into(),
            pso: pso.into(),
            update: "printed".into(),
            derivative: "fd".into(),
            seconds,
            seed: 1,
            window_ms: 2.0,
            advance_ms: 200.0,
            record_every: 10,
            out: None,
            json: false,
            robot: None,
            tune: false,
            tune_robust: false,
            params: None,
            ground: "rubber".into(),
            slope_deg: 0.0,
            noise_deg: 0.0,
            torque_limit_nm: None,
            push_test: false,
            qp_torque_rate: None,
            push_scan: None,
            robustness: false,
            motor: crate::walk_balanced::DEFAULT_MOTOR.into(),
            pso_study: None,
            tune_pushes_n: "200,-200".into(),
            tune_pushes_mid_stance: false,
            plan: None,
            plan_stride: false,
            planned_force_share: None,
            tune_particles: 32,
            tune_iterations: 30,
            tune_keep_shape: false,
            whole_body_qp: false,
            shape_swing_fade: None,
            tune_weights: None,
            tune_window_s: None,
        }
    }
}

/// A finished walk with what it needs for outputs (`biped_scenario::walk_report`).
pub(crate) type Run = ReportWalk;

impl Args {
    /// The library request of these flags.
    fn request(&self) -> ReportWalkRequest {
        ReportWalkRequest {
            mode: self.mode.clone(),
            pso: self.pso.clone(),
            update: self.update.clone(),
            derivative: self.derivative.clone(),
            seconds: self.seconds,
            seed: self.seed,
            window_ms: self.window_ms,
            advance_ms: self.advance_ms,
            record_every: self.record_every,
        }
    }
}

/// Bad flags exit 2; a failure of the simulation itself exits 1.
fn scenario_error(e: ScenarioError) -> anyhow::Error {
    match e {
        ScenarioError::Spec { .. } | ScenarioError::Invalid(_) => bad(e),
        other => anyhow::Error::new(other),
    }
}

fn simulate(args: &Args) -> Result<Run> {
    report_walk(&args.request()).map_err(scenario_error)
}

fn summary(r: &Run) -> Value {
    report_walk_json(r)
}

/// Runs `cargo xtask walk`.
pub fn run(args: &Args) -> Result<()> {
    if args.mode == "balanced" {
        return crate::walk_balanced::run(args);
    }
    // Without --out no series is written: record one row only, so that memory does not grow
    // with the walk's length (issue 13: 630 MB for 600 s before).
    let mut a = args.clone();
    if a.out.is_none() {
        a.record_every = u64::MAX;
    }
    let args = &a;
    let r = simulate(args)?;
    let s = summary(&r);
    if let Some(dir) = &args.out {
        write_outputs(&r, dir, "walk")?;
        cli::write_json(&dir.join("walk.json"), &s)?;
    }
    if args.json {
        cli::print_json(&s)?;
    } else {
        let o = &r.out;
        println!(
            "{} mode, {} PSO ({}): {}; {} steps, {:.2} m at {:.3} m/s; {} diverged particles; wall {:.3} s",
            s["mode"].as_str().unwrap_or(""),
            s["pso"].as_str().unwrap_or(""),
            s["pso_update"].as_str().unwrap_or(""),
            describe_fall(&o.fall),
            o.steps,
            o.distance_m(),
            o.mean_speed_mps(),
            o.diverged_particles,
            r.wall_s
        );
        println!("RMS tracking error (deg): {}", s["rms_deg"]);
    }
    Ok(())
}

pub(crate) fn col<'a>(t: &'a biped_gait::Table, name: &str) -> Result<&'a [f64]> {
    t.column(name)
        .with_context(|| format!("series column {name}"))
}

/// Writes the series (CSV, .sto), the swarm's gains (CSV) and the figures with stem `stem`.
fn write_outputs(r: &Run, dir: &Path, stem: &str) -> Result<()> {
    cli::ensure_dir(dir)?;
    let label = format!(
        "{} mode, {} PSO",
        r.plant.config.mode.name(),
        r.cfg.scheme.name()
    );
    let update = format!("{:?}", r.cfg.update).to_lowercase();
    let csv = format!(
        "# {label}, pso_update = {update}, derivative = {}, dt = {} s (biped-sim; SI units, rad)\n{}",
        r.plant.config.pd.derivative.name(),
        r.plant.dt(),
        biped_gait::csv_string(&r.table)
    );
    cli::write_text(&dir.join(format!("{stem}_series.csv")), &csv)?;
    let mut sto = r.table.clone();
    sto.header
        .push(("mode".into(), r.plant.config.mode.name().into()));
    sto.header.push(("pso".into(), r.cfg.scheme.name().into()));
    sto.header.push(("pso_update".into(), update));
    write_storage(
        &sto,
        &dir.join(format!("{stem}_series.sto")),
        &WriteOptions::default(),
    )?;
    // Gains of every particle per iteration.
    let mut g = String::from("iteration,t_start_s,t_end_s,particle,cost");
    for p in ["kp", "kd"] {
        for n in JOINT_NAMES {
            let _ = write!(g, ",{p}_{n}");
        }
    }
    g.push('\n');
    for (k, it) in r.out.iterations.iter().enumerate() {
        for (i, x) in it.positions.chunks_exact(12).enumerate() {
            let c = if it.costs[i].is_finite() {
                it.costs[i].to_string()
            } else {
                "inf".into()
            };
            let _ = write!(g, "{k},{},{},{i},{c}", it.t_start_s, it.t_end_s);
            for v in x {
                let _ = write!(g, ",{v}");
            }
            g.push('\n');
        }
    }
    cli::write_text(&dir.join(format!("{stem}_gains.csv")), &g)?;
    fig_4_3(r, dir, &format!("{stem}_fig4_3"), &label)?;
    fig_4_4(r, dir, &format!("{stem}_fig4_4"), &label)?;
    filmstrip(r, dir, &format!("{stem}_filmstrip"), &label)?;
    Ok(())
}

/// Adds both modes to `cargo xtask reproduce`.
pub fn reproduce(rep: &mut Report) -> Result<()> {
    let seconds = if rep.quick {
        1.0
    } else {
        rep.number("sim.duration_s")?.f64()?
    };
    let wall_report = rep.number("sim.wall_s")?.f64()?;
    let settle_report = rep.number("sim.gains_settle_s")?.f64()?;
    let settle_from = rep.number("sim.gbest_settled_from_s")?.f64()?;
    let dir = rep.out.clone();
    let mut runs = Vec::new();
    let windows: &[f64] = if rep.quick {
        &[2.0, 20.0]
    } else {
        &[2.0, 20.0, 200.0]
    };
    let bar = cli::progress(3 + windows.len() as u64, "walk");
    for (mode, pso) in [
        ("report", "online"),
        ("supported", "online"),
        ("supported", "snapshot"),
    ] {
        let mut a = Args::defaults(mode, pso, seconds);
        a.record_every = 50; // 5 ms rows keep the reproduce folder small
        let r = simulate(&a)?;
        let stem = format!("walk_{mode}_{pso}");
        write_outputs(&r, &dir, &stem)?;
        rep.summary(&stem, summary(&r));
        runs.push((stem, r));
        bar.inc(1);
    }
    // Window study (snapshot, supported): what the judging window does.
    let mut window_rows = Vec::new();
    for &w in windows {
        let mut a = Args::defaults("supported", "snapshot", seconds);
        a.window_ms = w;
        a.record_every = 1000;
        let r = simulate(&a)?;
        bar.inc(1);
        let rms = r.out.stats.rms_error_rad();
        let mean = rms.iter().sum::<f64>() / 6.0;
        window_rows.push((
            w,
            mean.to_degrees(),
            rms[5].to_degrees(),
            r.out.final_gains,
            r.wall_s,
        ));
    }
    bar.finish_and_clear();
    let quick = rep.quick;
    let s = rep.section("Walking simulation (report §4.1, §4.3): PD tracking with online PSO");
    s.text(format!(
        "Explicit Euler at 0.1 ms, PD of eq. 4.1 with the finite-difference derivative and 100 N·m \
         torque limit, loss eq. 4.4 (six joints, α = 1, β = 0.1), 100 particles × 2 ms, 50 iterations, \
         w = 1, c1 = c2 = 2, gains clipped to [0, 120], eq. 4.3 as printed. {seconds} s simulated{}. \
         `report` = free trunk as written; `supported` = trunk held on the reference path by residual \
         spring-dampers (x, y, pitch), so every supported number is labelled so. Wall times are from \
         this machine (shared 2-core VM), the report's from MATLAB on an i7-12700: different machines.",
        if quick { " (quick run)" } else { "" }
    ));
    s.text(
        "Findings: the free trunk (report mode) tips backwards past 60° within about 1 s in every \
         variant; the joint tracking the report shows is reachable only with the trunk carried \
         (supported mode, residuals below). The global best is set in the first iteration and \
         never changes: the walk starts on the reference, so the first costs are the lowest any \
         particle will see, and the bests remember costs from states that no longer exist. With \
         w = 1, c1 = c2 = 2 the particles pile up on the bounds 0 and 120 instead of converging \
         (erratum 8). Stick-figure filmstrips: `walk_<mode>_<pso>_filmstrip.svg`; series in \
         `walk_<mode>_<pso>_series.{csv,sto}`, every particle's gains in `…_gains.csv`. See \
         docs/walking.md.",
    );
    for (stem, r) in &runs {
        let o = &r.out;
        let rms = o.stats.rms_error_rad().map(f64::to_degrees);
        let tag = format!(
            "{} mode, {} PSO",
            r.plant.config.mode.name(),
            r.cfg.scheme.name()
        );
        s.row(
            format!("tracking, {tag}: RMS error hip/knee/ankle R | L (deg)"),
            "angles \"almost exactly\" follow the reference (Fig. 4.3)",
            format!(
                "{:.2}/{:.2}/{:.2} | {:.2}/{:.2}/{:.2}",
                rms[0], rms[1], rms[2], rms[3], rms[4], rms[5]
            ),
            format!("over {:.2} s simulated", o.simulated_s()),
        );
        s.row(
            format!("fall, {tag}"),
            "not discussed (10 s walk shown)",
            describe_fall(&o.fall),
            "fall = |pitch| > 60° or hip below ½ standing height",
        );
        s.row(
            format!("global best settled, {tag}"),
            format!("between {settle_from} and {settle_report} s (Fig. 4.4)"),
            gbest_settled_s(o).map(|t| format!("{t:.2} s")).unwrap_or_else(|| "-".into()),
            format!(
                "last change of gbest; {:.0} % of particles within ±5 of gbest K_P(left hip) at the end",
                100.0 * near_best_fraction(o).unwrap_or(0.0)
            ),
        );
        s.row(
            format!("wall time, {tag}"),
            format!("{wall_report} s (MATLAB R2024a, i7-12700)"),
            format!("{:.3} s", r.wall_s),
            format!(
                "{} steps, {} threads; different machines",
                o.steps,
                rayon::current_num_threads()
            ),
        );
        s.row(
            format!("diverged particles, {tag}"),
            "not discussed",
            format!("{} (+{} fallen rollouts, {} live)", o.diverged_particles, o.fallen_rollouts, o.live_divergences),
            format!(
                "ankle torque clipped in {:.0} % / {:.0} % of steps (R/L): FD derivative with K_D near 120 is past dt < I/K_D",
                100.0 * o.stats.clipped_fraction()[2],
                100.0 * o.stats.clipped_fraction()[5]
            ),
        );
        if r.plant.config.mode == Mode::Supported {
            let (rr, pk) = (o.stats.rms_residual(), o.stats.peak_residual());
            s.row(
                format!("residuals, {tag}: RMS (peak) x N, y N, pitch N·m"),
                "none (no balance method given)",
                format!(
                    "{:.0} ({:.0}), {:.0} ({:.0}), {:.0} ({:.0})",
                    rr[0], pk[0], rr[1], pk[1], rr[2], pk[2]
                ),
                "supported: the trunk is carried",
            );
        }
        s.figure(
            format!("Fig. 4.3 analogue, {tag}: left hip, knee, ankle"),
            &format!("{stem}_fig4_3"),
        );
        s.figure(
            format!("Fig. 4.4 analogue, {tag}: left-hip gains of every particle"),
            &format!("{stem}_fig4_4"),
        );
    }
    for (w, mean, ankle, g, wall) in &window_rows {
        s.row(
            format!("snapshot window {w} ms, supported: mean RMS (left ankle)"),
            "2 ms",
            format!("{mean:.2}° ({ankle:.2}°)"),
            format!(
                "final K_P left hip {:.0}, K_D left ankle {:.0}; wall {wall:.2} s",
                g.kp[3], g.kd[5]
            ),
        );
    }
    Ok(())
}
