//! `walk --mode balanced --robustness` and `--pso-study`: the robustness cases of issue 10
//! (±2° slopes, trunk mass ±20 %, ground stiffness ×0.5 / ×2, 0.5° joint-angle noise) as a
//! Markdown table, and the swarm presets compared on the walking tuning cost (docs/pso.md).

use anyhow::Result;
use biped_sim::balance::{GroundChoice, Quiet, RunOptions, TuneConfig, run_balanced, tune};
use serde_json::{Value, json};

use crate::cli::{self, bad};
use crate::walk::Args;
use crate::walk_balanced::setup;
use crate::walk_setup::{ground_of, with_trunk_mass};

/// One robustness case: name, robot, ground, slope (rad), noise (rad).
struct Case {
    name: &'static str,
    trunk_mass: f64,
    stiffness: f64,
    slope_deg: f64,
    noise_deg: f64,
}

/// `walk --mode balanced --robustness`: 10 s (or `--seconds`) walks of the tuned controller
/// under ±2° slopes, trunk mass ±20 %, ground stiffness ×0.5 / ×2 and 0.5° joint-angle
/// noise; prints a Markdown table (docs/walking.md) and, with `--json`, the summaries.
pub fn robustness(args: &Args) -> Result<Value> {
    let base = setup(args)?;
    let cases = [
        Case {
            name: "nominal",
            trunk_mass: 1.0,
            stiffness: 1.0,
            slope_deg: 0.0,
            noise_deg: 0.0,
        },
        Case {
            name: "slope +2° (uphill)",
            trunk_mass: 1.0,
            stiffness: 1.0,
            slope_deg: 2.0,
            noise_deg: 0.0,
        },
        Case {
            name: "slope −2° (downhill)",
            trunk_mass: 1.0,
            stiffness: 1.0,
            slope_deg: -2.0,
            noise_deg: 0.0,
        },
        Case {
            name: "trunk mass +20 %",
            trunk_mass: 1.2,
            stiffness: 1.0,
            slope_deg: 0.0,
            noise_deg: 0.0,
        },
        Case {
            name: "trunk mass −20 %",
            trunk_mass: 0.8,
            stiffness: 1.0,
            slope_deg: 0.0,
            noise_deg: 0.0,
        },
        Case {
            name: "ground stiffness ×0.5",
            trunk_mass: 1.0,
            stiffness: 0.5,
            slope_deg: 0.0,
            noise_deg: 0.0,
        },
        Case {
            name: "ground stiffness ×2",
            trunk_mass: 1.0,
            stiffness: 2.0,
            slope_deg: 0.0,
            noise_deg: 0.0,
        },
        Case {
            name: "joint-angle noise 0.5° RMS",
            trunk_mass: 1.0,
            stiffness: 1.0,
            slope_deg: 0.0,
            noise_deg: 0.5,
        },
    ];
    let robot0 = match &args.robot {
        Some(p) => biped_model::Robot::from_json_str(
            &biped_model::read_text(p).map_err(|e| bad(format!("--robot {}: {e}", p.display())))?,
            &p.display().to_string(),
        )
        .map_err(bad)?,
        None => biped_model::Robot::default_robot()?,
    };
    let k0 = base.walker.plant.contact.params.stiffness_n_per_m1_5;
    let mut rows = Vec::new();
    let mut table = String::from(
        "| case | result (10 s) | speed after 2 s (m/s) | mean RMS joint error (deg) | joint at limit (max share) | max penetration (mm) |\n|---|---|---|---|---|---|\n",
    );
    for c in &cases {
        let robot = with_trunk_mass(&robot0, c.trunk_mass);
        let ground = if c.stiffness == 1.0 {
            ground_of(&args.ground)?
        } else {
            GroundChoice::Stiffness(k0 * c.stiffness)
        };
        let w = base.walker.on(&robot, ground, c.slope_deg.to_radians())?;
        let start = w.initial_state(0.2);
        let mut opts = RunOptions::plain(args.seconds);
        opts.noise_rad = c.noise_deg.to_radians();
        opts.seed = args.seed;
        let r = run_balanced(&w, &start, &opts, &mut Quiet);
        let m = &r.metrics;
        let rms = m.rms_error_rad().iter().sum::<f64>() / 6.0;
        let lim = m.at_limit_fraction().iter().cloned().fold(0.0, f64::max);
        let verdict = match (&r.fall, &r.diverged) {
            (Some((t, why)), _) => format!("falls at {t:.2} s ({})", why.describe()),
            (None, Some((t, why))) => format!("stops at {t:.2} s: {why}"),
            (None, None) => "walks".into(),
        };
        let speed = m.speed_mps(r.settle_s);
        table.push_str(&format!(
            "| {} | {} | {} | {:.1} | {:.1} % | {:.1} |\n",
            c.name,
            verdict,
            speed
                .map(|v| format!("{v:.3}"))
                .unwrap_or_else(|| "-".into()),
            rms.to_degrees(),
            100.0 * lim,
            m.max_penetration_m * 1e3
        ));
        rows.push(
            json!({"case": c.name, "fell": r.fall.is_some(), "result": verdict,
            "mean_speed_mps": speed.map(cli::num).unwrap_or(Value::Null),
            "mean_rms_deg": cli::num(rms.to_degrees()), "max_at_limit_fraction": cli::num(lim),
            "max_penetration_mm": cli::num(m.max_penetration_m * 1e3)}),
        );
    }
    Ok(
        json!({"seconds": args.seconds, "params_source": base.params_source, "cases": rows, "markdown": table}),
    )
}

/// The swarm presets compared on the walking tuning cost (docs/pso.md): for each preset and
/// seeds 0..n, a reduced tuning (10 particles × 6 iterations, 1.5 s windows from the two
/// snapshots and the two ±200 N pushes, warm-started from the committed parameters as
/// `--tune` is); the table gives the median and quartiles of the best cost reached.
pub fn pso_study(args: &Args, n: u64) -> Result<Value> {
    use biped_pso::Variant;
    if n == 0 || n > 100 {
        return Err(bad(format!("--pso-study {n}: expected 1 to 100 seeds")));
    }
    let base = setup(args)?;
    let variants = [
        Variant::Constriction,
        Variant::Pyswarms,
        Variant::PeriodicRestart,
        Variant::Spso2011,
        Variant::Report,
    ];
    let bar = cli::progress(variants.len() as u64 * n, "PSO study");
    let mut rows = Vec::new();
    let mut md = String::from(
        "| preset | median best cost | quartiles (25 %, 75 %) | seeds |\n|---|---|---|---|\n",
    );
    for v in variants {
        let mut costs = Vec::new();
        for seed in 0..n {
            let mut cfg = TuneConfig::standard(seed);
            cfg.particles = 10;
            cfg.iterations = 6;
            cfg.window_s = 1.5;
            cfg.variant = v;
            cfg.start = base.walker.params;
            let out = tune(&base.walker, &cfg, |_, _| {})?;
            costs.push(out.cost);
            bar.inc(1);
        }
        let mut s = costs.clone();
        s.sort_by(f64::total_cmp);
        let q = |p: f64| {
            let x = p * (s.len() - 1) as f64;
            let (i, f) = (x.floor() as usize, x - x.floor());
            s[i] * (1.0 - f) + s[(i + 1).min(s.len() - 1)] * f
        };
        md.push_str(&format!(
            "| `{}` | {:.4} | {:.4}, {:.4} | {} |\n",
            v.name(),
            q(0.5),
            q(0.25),
            q(0.75),
            n
        ));
        rows.push(json!({"preset": v.name(), "median": q(0.5), "q25": q(0.25), "q75": q(0.75), "costs": costs}));
    }
    bar.finish_and_clear();
    Ok(
        json!({"budget": "10 particles x 6 iterations, 1.5 s windows, 2 snapshots + 2 pushes (+-200 N), warm start = committed parameters", "rows": rows, "markdown": md}),
    )
}
