//! `cargo xtask walk` (the free walk, mode `balanced`, the default): the free robot walks on
//! its own (issue 10). The request is built and run by `biped_scenario::walk` (one builder
//! for the CLI, Python, the sweep and `reproduce`); this module keeps the edge: progress
//! bars, the series (CSV, .sto), figures (joint angles over the gait cycle against the human
//! mean ± SD, torques against the limits, filmstrip, push recovery), the tuned-parameter
//! file `--tune --out DIR` writes, and the summary line.

use std::path::Path;

use anyhow::{Context, Result};
use biped_gait::{WriteOptions, write_storage};
use biped_scenario::walk::{FreeWalk, Progress, WalkRequest, build_walker, run_free, studies};
use biped_sim::balance::{PushScan, TunedFile};
use indicatif::ProgressBar;
use serde_json::{Value, json};

use crate::cli;
use crate::walk::Args;
use crate::walk_args::request_error;

/// Progress bars on a terminal (quiet when stderr is piped: `cli::progress`).
#[derive(Default)]
pub struct Bars {
    bar: Option<ProgressBar>,
}

impl Progress for Bars {
    fn start(&mut self, what: &str, total: u64) {
        self.bar = Some(cli::progress(total, what));
    }
    fn set(&mut self, position: u64, message: &str) {
        if let Some(b) = &self.bar {
            b.set_position(position);
            b.set_message(message.to_string());
        }
    }
    fn finish(&mut self) {
        if let Some(b) = self.bar.take() {
            b.finish_and_clear();
        }
    }
}

/// Builds and runs a free-walk request (bars on a terminal, notes on stderr); `file`: the
/// request file errors name, if any.
pub fn simulate(req: &WalkRequest, record: bool, file: Option<&Path>) -> Result<FreeWalk> {
    let built = build_walker(req, &mut Bars::default()).map_err(|e| request_error(e, file))?;
    for n in &built.notes {
        eprintln!("{n}");
    }
    run_free(req, built, record).map_err(|e| request_error(e, file))
}

/// The JSON summary.
pub fn summary(b: &FreeWalk) -> Value {
    b.summary()
}

/// `--push-scan`'s summary for a report cell: smallest / median forward | backward, N·s.
pub fn scan_cell(sc: &PushScan) -> String {
    format!(
        "{:.1} / {:.1} | {:.1} / {:.1}",
        sc.min_ns[0], sc.median_ns[0], sc.min_ns[1], sc.median_ns[1]
    )
}

/// Moments `reproduce` pushes at (`--push-scan`).
pub const REPRODUCE_SCAN: usize = 8;

/// Writes the series and figures with stem `stem`.
pub fn write_outputs(b: &FreeWalk, dir: &Path, stem: &str) -> Result<()> {
    cli::ensure_dir(dir)?;
    let Some(table) = &b.table else {
        return Ok(());
    };
    let csv = format!(
        "# balanced mode (free robot), dt = {} s (biped-sim; SI units, rad)\n{}",
        b.built.walker.plant.dt(),
        biped_gait::csv_string(table)
    );
    cli::write_text(&dir.join(format!("{stem}_series.csv")), &csv)?;
    let mut sto = table.clone();
    sto.header.push(("mode".into(), "balanced".into()));
    write_storage(
        &sto,
        &dir.join(format!("{stem}_series.sto")),
        &WriteOptions::default(),
    )
    .context("writing the .sto series")?;
    crate::walk_balanced_figures::all(b, table, dir, stem)?;
    Ok(())
}

/// `--robustness`: the eight cases as JSON with a Markdown table.
fn robustness(req: &WalkRequest, file: Option<&Path>) -> Result<Value> {
    let built = build_walker(req, &mut Bars::default()).map_err(|e| request_error(e, file))?;
    let ground = req.ground.as_deref().unwrap_or("rubber");
    let rows = studies::robustness(&built, ground, req.seconds, req.seed)
        .map_err(|e| request_error(e, file))?;
    let mut table = String::from(
        "| case | result (10 s) | speed after 2 s (m/s) | mean RMS joint error (deg) | joint at limit (max share) | max penetration (mm) |\n|---|---|---|---|---|---|\n",
    );
    let mut cases = Vec::new();
    for r in &rows {
        table.push_str(&format!(
            "| {} | {} | {} | {:.1} | {:.1} % | {:.1} |\n",
            r.case,
            r.result,
            r.mean_speed_mps
                .map(|v| format!("{v:.3}"))
                .unwrap_or_else(|| "-".into()),
            r.mean_rms_deg,
            100.0 * r.max_at_limit_fraction,
            r.max_penetration_mm
        ));
        cases.push(json!({"case": r.case, "fell": r.fell, "result": r.result,
            "mean_speed_mps": r.mean_speed_mps.map(cli::num).unwrap_or(Value::Null),
            "mean_rms_deg": cli::num(r.mean_rms_deg), "max_at_limit_fraction": cli::num(r.max_at_limit_fraction),
            "max_penetration_mm": cli::num(r.max_penetration_mm)}));
    }
    Ok(
        json!({"seconds": req.seconds, "params_source": built.params_source, "cases": cases, "markdown": table}),
    )
}

/// The tuned-parameter file of a walk that tuned (`--tune --out DIR`).
fn tuned_file(b: &FreeWalk, req: &WalkRequest) -> TunedFile {
    let ground = req.ground.clone().unwrap_or_else(|| "rubber".into());
    biped_scenario::walk::recipe::tuned_file_of(&b.built, &ground, None)
}

/// `cargo xtask walk` in mode balanced, for a validated request.
pub fn run(args: &Args, req: &WalkRequest, file: Option<&Path>) -> Result<()> {
    if args.robustness {
        let v = robustness(req, file)?;
        if args.json {
            cli::print_json(&v)?;
        } else {
            print!("{}", v["markdown"].as_str().unwrap_or(""));
        }
        return Ok(());
    }
    let b = simulate(req, args.out.is_some(), file)?;
    let s = summary(&b);
    if let Some(dir) = &args.out {
        write_outputs(&b, dir, "walk_balanced")?;
        if let Some((plan, summary)) = &b.built.planned {
            crate::walk_plan::write_plan_files(plan, Some(summary), &b.built.walker, dir)?;
        }
        cli::write_json(&dir.join("walk.json"), &s)?;
        if req.tune {
            if let Some(plan) = b.built.walker.plan() {
                cli::write_text(
                    &dir.join("stride_plan.json"),
                    &(serde_json::to_string_pretty(&plan.to_file())? + "\n"),
                )?;
            }
            cli::write_text(
                &dir.join("balanced.json"),
                &(serde_json::to_string_pretty(&tuned_file(&b, req))? + "\n"),
            )?;
        }
    }
    if args.json {
        cli::print_json(&s)?;
    } else {
        print_line(&b, &s);
    }
    Ok(())
}

/// A number of the summary with `digits` decimals and its unit, or "—" where the walk has
/// none (a fall before the settling time has no speed or stride).
fn shown(v: &Value, digits: usize, unit: &str) -> String {
    match v.as_f64() {
        Some(x) => format!("{x:.digits$} {unit}"),
        None => "—".into(),
    }
}

fn print_line(b: &FreeWalk, s: &Value) {
    println!(
        "balanced mode: {}; {:.2} m, speed {}, stride {}; wall {:.3} s",
        match (&b.run.fall, &b.run.diverged) {
            (Some((t, r)), _) => format!("fell at {t:.2} s ({})", r.describe()),
            (None, Some((t, why))) => format!("stopped at {t:.2} s: {why}"),
            (None, None) => "walked without falling".into(),
        },
        b.run.distance_m(),
        shown(&s["mean_speed_mps"], 3, "m/s"),
        shown(&s["stride_time_s"], 3, "s"),
        b.wall_s
    );
    println!("RMS tracking error (deg): {}", s["rms_deg"]);
    if let Some(p) = &b.push {
        println!(
            "push test: survived {:.1} N·s forward, {:.1} N·s backward (0.1 s at {:.2} s)",
            p.forward_ns, p.backward_ns, p.push_time_s
        );
    }
    if let Some(sp) = &b.spread {
        match sp {
            Some(sp) => println!(
                "pushes at {} moments over the stride ({:.3} s): survived {:.0} % forward, {:.0} % backward",
                sp.moments.len(),
                sp.stride_time_s,
                100.0 * sp.share[0],
                100.0 * sp.share[1]
            ),
            None => println!("pushes over the stride: the unpushed walk fell before the last push"),
        }
    }
    if let Some(sc) = &b.scan {
        println!("| push at (s) | forward (N·s) | backward (N·s) |\n|---|---|---|");
        for r in &sc.moments {
            println!(
                "| {:.2} | {:.1} | {:.1} |",
                r.push_time_s, r.forward_ns, r.backward_ns
            );
        }
        println!(
            "| smallest / median | {:.1} / {:.1} | {:.1} / {:.1} |",
            sc.min_ns[0], sc.median_ns[0], sc.min_ns[1], sc.median_ns[1]
        );
    }
}
