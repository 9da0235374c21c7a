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
use std::path::Path;

use anyhow::{Context, Result};
use biped_gait::{WriteOptions, write_storage};
use biped_scenario::walk::{WalkMode, WalkRequest, report_request, request_robot};
use biped_scenario::walk_report::{
    ReportWalk, gbest_settled_s, near_best_fraction, report_walk, report_walk_json,
};
use biped_sim::{JOINT_NAMES, Mode, describe_fall};
use serde_json::Value;

use crate::cli::{self, bad};
use crate::report::Report;
use crate::walk_args::request_error;
use crate::walk_figures::{fig_4_3, fig_4_4, filmstrip};

pub use crate::walk_args::Args;

/// A finished walk with what it needs for outputs (`biped_scenario::walk_report`).
pub(crate) type Run = ReportWalk;

/// The report's experiment of a request.
fn simulate(req: &WalkRequest) -> Result<Run> {
    report_walk(&report_request(req), None).map_err(|e| request_error(e, None))
}

fn summary(r: &Run) -> Value {
    report_walk_json(r)
}

/// Reads a walk request file (`--request`): file, line and column in a JSON error.
fn read_request(path: &Path) -> Result<WalkRequest> {
    let text = biped_model::read_text(path)
        .map_err(|e| bad(format!("--request {}: cannot read: {e}", path.display())))?;
    serde_json::from_str(&text).map_err(|e| {
        bad(format!(
            "--request {}: line {}, column {}: {e}",
            path.display(),
            e.line(),
            e.column()
        ))
    })
}

/// Runs `cargo xtask walk`: the request of the flags (or of `--request FILE`), validated
/// with errors naming the flag (or the file's field), printed (`--print-request`) or run.
pub fn run(args: &Args) -> Result<()> {
    if let Some(recipe) = &args.recipe {
        return crate::walk_recipe::run(args, recipe);
    }
    let (req, file) = match &args.request {
        Some(path) => {
            let given = args.walk_flags_given();
            if let Some(f) = given.first() {
                return Err(bad(format!(
                    "--request {}: the file holds the whole walk; {f} cannot be given beside it \
                     (only --out and --json)",
                    path.display()
                )));
            }
            (read_request(path)?, Some(path.as_path()))
        }
        None => (args.to_request()?, None),
    };
    req.validate("request")
        .map_err(|e| request_error(e, file))?;
    if args.print_request {
        return cli::print_json(&serde_json::to_value(&req)?);
    }
    if req.mode == WalkMode::Balanced {
        return crate::walk_balanced::run(args, &req, file);
    }
    // Without --out no series is written: record one row only, so that memory does not grow
    // with the walk's length (issue 13: 630 MB for 600 s before).
    let mut req = req;
    if args.out.is_none() {
        req.record_every = u64::MAX;
    }
    let robot = match &req.robot {
        Some(_) => Some(request_robot(&req).map_err(|e| request_error(e, file))?),
        None => None,
    };
    let r =
        report_walk(&report_request(&req), robot.as_ref()).map_err(|e| request_error(e, file))?;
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
        let a = WalkRequest {
            mode: if mode == "report" {
                WalkMode::Report
            } else {
                WalkMode::Supported
            },
            pso: Some(pso.into()),
            seconds,
            record_every: 50, // 5 ms rows keep the reproduce folder small
            ..WalkRequest::default()
        };
        let t0 = std::time::Instant::now();
        let r = simulate(&a)?;
        let stem = format!("walk_{mode}_{pso}");
        write_outputs(&r, &dir, &stem)?;
        rep.time(
            format!("walking / {mode} mode, {pso} swarm, with its files"),
            t0,
        );
        rep.summary(&stem, summary(&r));
        runs.push((stem, r));
        bar.inc(1);
    }
    // Window study (snapshot, supported): what the judging window does.
    let mut window_rows = Vec::new();
    for &w in windows {
        let a = WalkRequest {
            mode: WalkMode::Supported,
            pso: Some("snapshot".into()),
            window_ms: Some(w),
            seconds,
            record_every: 1000,
            ..WalkRequest::default()
        };
        let t0 = std::time::Instant::now();
        let r = simulate(&a)?;
        rep.time(format!("walking / snapshot window {w} ms"), t0);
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
