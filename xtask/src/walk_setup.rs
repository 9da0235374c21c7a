//! `walk --mode balanced`'s setup from the flags (issue 10): robot, ground, slope and
//! torque limits; the parameters (the committed set, a `--params` file and the planned
//! stride it names, or the swarm's with `--tune`); the plan (`--plan`, `--plan-stride`,
//! or re-planned when the parameters' plan does not fit the robot).

use std::path::Path;
use std::time::Instant;

use anyhow::Result;
use biped_sim::balance::{BalanceSettings, GroundChoice, TuneConfig, Walker, balanced_walker};

use crate::cli::{self, bad};
use crate::walk::Args;

pub use biped_sim::balance::TunedFile;

/// Reads a tuned-parameter file (`biped_sim::balance::read_tuned`: file, line and column
/// in the message).
pub fn read_tuned(path: &Path) -> Result<TunedFile> {
    biped_sim::balance::read_tuned(path).map_err(bad)
}

/// `--tune-weights name=value,…`: overrides of the swarm's cost weights.
fn set_tune_weights(cfg: &mut TuneConfig, list: &str) -> Result<()> {
    const NAMES: [&str; 8] = [
        "fall",
        "speed",
        "effort",
        "limit",
        "stride_time",
        "pitch",
        "worst_joint",
        "stride_length",
    ];
    for item in list.split(',').map(str::trim) {
        let parsed = item
            .split_once('=')
            .and_then(|(k, v)| Some((k.trim(), v.trim().parse::<f64>().ok()?)));
        let Some((key, value)) = parsed else {
            return Err(bad(format!(
                "--tune-weights {list:?}: {item:?} is not name=number"
            )));
        };
        if !(value.is_finite() && (0.0..=1e6).contains(&value)) {
            return Err(bad(format!(
                "--tune-weights {list:?}: {key} = {value}: a weight must be finite and in [0, 1e6]"
            )));
        }
        match NAMES.iter().position(|n| *n == key) {
            Some(i) if i < 6 => cfg.weights[i] = value,
            Some(i) => cfg.extra_weights[i - 6] = value,
            None => {
                return Err(bad(format!(
                    "--tune-weights {list:?}: unknown weight {key:?}; expected one of {}",
                    NAMES.join(", ")
                )));
            }
        }
    }
    Ok(())
}

/// `--shape-swing-fade`: joint kinds (hip, knee, ankle) separated by commas, or `none`.
fn parse_swing_fade(list: &str) -> Result<biped_sim::balance::SwingFade> {
    let mut f = biped_sim::balance::SwingFade::default();
    if list.trim() == "none" {
        return Ok(f);
    }
    for kind in list.split(',').map(str::trim) {
        match kind {
            "hip" => f.hip = true,
            "knee" => f.knee = true,
            "ankle" => f.ankle = true,
            other => {
                return Err(bad(format!(
                    "--shape-swing-fade {list:?}: unknown joint kind {other:?}; expected hip, knee, ankle (comma-separated) or none"
                )));
            }
        }
    }
    Ok(f)
}

pub(crate) fn ground_of(name: &str) -> Result<GroundChoice> {
    biped_scenario::walk::ground_of(name).map_err(|m| bad(format!("--ground {m}")))
}

/// Everything a balanced run needs, from the flags.
pub struct Setup {
    /// The walker (plant, parameters, settings).
    pub walker: Walker,
    /// Robot name.
    pub robot_name: String,
    /// Where the parameters came from.
    pub params_source: String,
}

/// Builds the walker from the flags (robot, ground, slope, limits, parameters, tuning).
pub fn setup(args: &Args) -> Result<Setup> {
    if !(args.seconds.is_finite() && args.seconds > 0.0 && args.seconds <= 3600.0) {
        return Err(bad(format!(
            "--seconds {}: must be in (0, 3600]",
            args.seconds
        )));
    }
    if !(args.slope_deg.is_finite() && args.slope_deg.abs() <= 20.0) {
        return Err(bad(format!(
            "--slope-deg {}: must be within ±20°",
            args.slope_deg
        )));
    }
    if !(args.noise_deg.is_finite() && (0.0..=10.0).contains(&args.noise_deg)) {
        return Err(bad(format!(
            "--noise-deg {}: must be in [0, 10]",
            args.noise_deg
        )));
    }
    let robot = match &args.robot {
        Some(p) => {
            let text = biped_model::read_text(p)
                .map_err(|e| bad(format!("--robot {}: cannot read: {e}", p.display())))?;
            biped_model::Robot::from_json_str(&text, &p.display().to_string()).map_err(bad)?
        }
        None => biped_model::Robot::default_robot()?,
    };
    // Torque limits: the flag, else the robot file's, else the params file's (below), else
    // the report's ±100 N·m.
    let mut settings = BalanceSettings::for_robot(&robot);
    match args.torque_limit_nm.as_deref() {
        None => {}
        Some(which @ ("motor" | "envelope")) => {
            let cat = biped_sizing::Catalogue::default_catalogue()?;
            let m = cat
                .motors
                .iter()
                .find(|m| m.name == args.motor)
                .ok_or_else(|| {
                    bad(format!(
                        "--torque-limit-nm {which}: --motor {:?} is not in fixtures/motors.json",
                        args.motor
                    ))
                })?;
            settings.torque_limit_nm = [m.peak_nm; 6];
            if which == "envelope" {
                settings.envelope_no_load_radps = Some(m.no_load_speed_rad_s);
            }
        }
        Some(list) => {
            let limits = cli::parse_list(list, "--torque-limit-nm")?;
            match limits.len() {
                1 => settings.torque_limit_nm = [limits[0]; 6],
                6 => settings.torque_limit_nm.copy_from_slice(&limits),
                n => {
                    return Err(bad(format!(
                        "--torque-limit-nm: expected 1 or 6 values (N·m), `motor` or `envelope`, got {n}"
                    )));
                }
            }
        }
    }
    settings.validate().map_err(bad)?;
    // The parameters, and the planned stride they track (if any).
    let mut wbc = None;
    let (params, source, tracked) = match &args.params {
        Some(p) => {
            let f = read_tuned(p)?;
            wbc = f.whole_body_qp;
            settings.shape_swing_fade = f.shape_swing_fade;
            if let (None, None, Some(l)) = (
                &args.torque_limit_nm,
                &robot.torque_limits_nm,
                f.torque_limit_nm,
            ) {
                settings.torque_limit_nm = l;
            }
            let plan = match &f.plan {
                Some(rel) => {
                    let path = p.parent().unwrap_or(Path::new(".")).join(rel);
                    Some((crate::walk_plan::read_plan(&path)?, f.planned_force_share))
                }
                None => None,
            };
            (f.params, p.display().to_string(), plan)
        }
        None => (
            biped_sim::balance::committed_params()?.0,
            "fixtures/walk/balanced.json (embedded; tuned for the default robot)".into(),
            None,
        ),
    };
    let share = match args.planned_force_share {
        Some(v) => v,
        None => tracked.as_ref().map(|t| t.1).unwrap_or(0.0),
    };
    settings.planned_force_share = share;
    if args.whole_body_qp && wbc.is_none() {
        wbc = Some(biped_sim::balance::WbcSettings::default());
    }
    if let Some(r) = args.qp_torque_rate {
        if !(r.is_finite() && (0.1..=1e4).contains(&r)) {
            return Err(bad(format!(
                "--qp-torque-rate {r}: the torque rate bound must be 0.1–10000 N·m per ms"
            )));
        }
        match wbc.as_mut() {
            Some(w) => w.torque_rate_nm_per_ms = Some(r),
            None => {
                return Err(bad(
                    "--qp-torque-rate: needs the whole-body QP (--whole-body-qp, or a --params \
                     file with whole_body_qp settings such as fixtures/walk/balanced_qp.json)",
                ));
            }
        }
    }
    settings.whole_body_qp = wbc;
    if let Some(list) = &args.shape_swing_fade {
        settings.shape_swing_fade = parse_swing_fade(list)?;
    }
    settings.validate().map_err(bad)?;
    let ground = ground_of(&args.ground)?;
    let mut walker = balanced_walker(
        &robot,
        ground,
        args.slope_deg.to_radians(),
        params,
        settings,
    )
    .map_err(bad)?;
    if args.plan.is_some() && args.plan_stride {
        return Err(bad("--plan and --plan-stride: give one"));
    }
    let plan = match (&args.plan, args.plan_stride, tracked) {
        (Some(p), _, _) => Some(crate::walk_plan::read_plan(p)?),
        (None, true, _) => Some(crate::walk_plan::plan_for(&walker, args.out.as_deref())?),
        (None, false, Some((plan, _))) => {
            // A plan made for another robot needs forces on this one's trunk: plan afresh.
            if !biped_sim::balance::plan_fits(&walker, &plan) {
                let c = biped_sim::balance::plan_check_level(&walker, &plan);
                eprintln!(
                    "the parameters track a planned stride made for another robot (it would need \
                     {:.0} N / {:.0} N / {:.1} N·m RMS on this one's trunk): planning this robot's stride",
                    c.base_residual_rms[0], c.base_residual_rms[1], c.base_residual_rms[2]
                );
                Some(crate::walk_plan::plan_for(&walker, args.out.as_deref())?)
            } else {
                Some(plan)
            }
        }
        (None, false, None) => None,
    };
    if plan.is_none() && share > 0.0 {
        return Err(bad(format!(
            "--planned-force-share {share}: needs a planned stride (--plan FILE or --plan-stride)"
        )));
    }
    if let Some(plan) = &plan {
        walker = walker.with_plan(plan.clone()).map_err(bad)?;
    }
    let mut s = Setup {
        walker,
        robot_name: robot.name.clone(),
        params_source: source,
    };
    let tune_pushes = cli::parse_list(&args.tune_pushes_n, "--tune-pushes-n")?;
    if tune_pushes.len() > 8 || tune_pushes.iter().any(|f| f.abs() > 5000.0) {
        return Err(bad(format!(
            "--tune-pushes-n {:?}: at most 8 pushes of at most 5000 N each",
            args.tune_pushes_n
        )));
    }
    if args.tune_robust && !args.tune {
        return Err(bad("--tune-robust needs --tune"));
    }
    if args.tune_weights.is_some() && !args.tune {
        return Err(bad("--tune-weights needs --tune"));
    }
    if args.tune_pushes_mid_stance && !args.tune {
        return Err(bad("--tune-pushes-mid-stance needs --tune"));
    }
    if args.tune_window_s.is_some() && !args.tune {
        return Err(bad("--tune-window-s needs --tune"));
    }
    if args.tune_keep_shape && !args.tune {
        return Err(bad("--tune-keep-shape needs --tune"));
    }
    if args.tune {
        if !(2..=1000).contains(&args.tune_particles)
            || !(1..=10_000).contains(&args.tune_iterations)
        {
            return Err(bad(format!(
                "--tune-particles {} / --tune-iterations {}: need 2–1000 particles and 1–10000 iterations",
                args.tune_particles, args.tune_iterations
            )));
        }
        let mut cfg = TuneConfig::standard(args.seed);
        cfg.particles = args.tune_particles;
        cfg.iterations = args.tune_iterations;
        cfg.start = params;
        if args.tune_keep_shape {
            let n = biped_sim::balance::NPARAM - biped_sim::balance::shape::NSHAPE;
            cfg.free = (0..biped_sim::balance::NPARAM).map(|i| i < n).collect();
        }
        cfg.pushes_n = tune_pushes;
        cfg.pushes_at_mid_stance = args.tune_pushes_mid_stance;
        if let Some(list) = &args.tune_weights {
            set_tune_weights(&mut cfg, list)?;
        }
        if let Some(w) = args.tune_window_s {
            if !(w.is_finite() && (0.5..=30.0).contains(&w)) {
                return Err(bad(format!(
                    "--tune-window-s {w}: the rollout window must be 0.5–30 s"
                )));
            }
            cfg.window_s = w;
        }
        let mut others = Vec::new();
        if args.tune_robust {
            for (slope_deg, trunk) in [(2.0f64, 1.0), (-2.0, 1.0), (0.0, 1.2), (0.0, 0.8)] {
                others.push(s.walker.on(
                    &with_trunk_mass(&robot, trunk),
                    ground,
                    (args.slope_deg + slope_deg).to_radians(),
                )?);
            }
        }
        let bar = cli::progress(cfg.iterations as u64, "tuning");
        let t0 = Instant::now();
        let out = biped_sim::balance::tune_on(&s.walker, &others, &cfg, |_, c| {
            bar.set_message(format!("best cost {c:.4}"));
            bar.inc(1);
        })?;
        bar.finish_and_clear();
        s.walker = s.walker.with_params(out.params)?;
        s.params_source = format!(
            "--tune{}{}: {} particles × {} iterations, {} s windows from 2 snapshots and pushes {:?} N{}, seed {}, cost {:.4}, {:.1} s wall",
            if args.tune_robust {
                " --tune-robust (also ±2° slopes, trunk mass ±20 %)"
            } else {
                ""
            },
            match &args.tune_weights {
                Some(w) => format!(" --tune-weights {w}"),
                None => String::new(),
            },
            cfg.particles,
            cfg.iterations,
            cfg.window_s,
            cfg.pushes_n,
            if cfg.pushes_at_mid_stance {
                " at the first right mid-stance after one window"
            } else {
                ""
            },
            cfg.seed,
            out.cost,
            t0.elapsed().as_secs_f64()
        );
    }
    Ok(s)
}

/// `robot` with its trunk mass × `factor` (the total mass follows), for the robustness cases.
pub(crate) fn with_trunk_mass(robot: &biped_model::Robot, factor: f64) -> biped_model::Robot {
    let mut r = robot.clone();
    let dm = r.segments.trunk.mass_kg * (factor - 1.0);
    r.segments.trunk.mass_kg += dm;
    r.total_mass_kg += dm;
    r
}
