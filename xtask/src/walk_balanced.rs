//! `cargo xtask walk --mode balanced`: the free robot walks on its own (issue 10) — no
//! support, no residual: gravity, the four contact spheres and the six joint torques of the
//! balance controller of `biped_sim::balance` (computed torque with the measured foot forces,
//! trunk held through the stance hip, SIMBICON foot placement, reference phase-locked to the
//! robot's heel strikes). Tuned parameters come from `fixtures/walk/balanced.json` or, with
//! `--tune`, from the swarm (snapshot rollouts in parallel). Writes the series (CSV, .sto),
//! figures (joint angles over the gait cycle against the human mean ± SD, torques against the
//! limits, filmstrip, push recovery) and JSON with the fields.

use std::path::Path;
use std::time::Instant;

use anyhow::{Context, Result};
use biped_gait::{WriteOptions, write_storage};
use biped_sim::balance::{
    BalanceParams, BalanceRecorder, BalanceRun, BalanceSettings, GroundChoice, PushProtocol,
    PushResult, Quiet, RunOptions, TuneConfig, Walker, balanced_walker, push_test, run_balanced,
    tune,
};
use serde::{Deserialize, Serialize};
use serde_json::{Value, json};

use crate::cli::{self, bad};
use crate::walk::Args;

/// The committed tuned parameters (`fixtures/walk/balanced.json`).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TunedFile {
    /// Robot the parameters were tuned for.
    pub robot: String,
    /// Ground they were tuned on.
    pub ground: String,
    /// How they were obtained (command, budget, seed).
    pub obtained: String,
    /// The parameters.
    pub params: BalanceParams,
}

/// Reads a tuned-parameter file.
pub fn read_tuned(path: &Path) -> Result<TunedFile> {
    let text = biped_model::read_text(path)
        .map_err(|e| bad(format!("{}: cannot read: {e}", path.display())))?;
    let f: TunedFile = serde_json::from_str(&text).map_err(|e| {
        bad(format!(
            "{}: line {}, column {}: {e}",
            path.display(),
            e.line(),
            e.column()
        ))
    })?;
    f.params
        .validate()
        .map_err(|e| bad(format!("{}: {e}", path.display())))?;
    Ok(f)
}

fn ground_of(name: &str) -> Result<GroundChoice> {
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
    let mut settings = BalanceSettings::default();
    let limits = cli::parse_list(&args.torque_limit_nm, "--torque-limit-nm")?;
    match limits.len() {
        1 => settings.torque_limit_nm = [limits[0]; 6],
        6 => settings.torque_limit_nm.copy_from_slice(&limits),
        n => {
            return Err(bad(format!(
                "--torque-limit-nm: expected 1 or 6 values, got {n}"
            )));
        }
    }
    settings.validate().map_err(bad)?;
    let (params, source) = match &args.params {
        Some(p) => (read_tuned(p)?.params, p.display().to_string()),
        None => (
            biped_sim::balance::committed_params()?.0,
            "fixtures/walk/balanced.json (embedded; tuned for the default robot)".into(),
        ),
    };
    let ground = ground_of(&args.ground)?;
    let walker = balanced_walker(
        &robot,
        ground,
        args.slope_deg.to_radians(),
        params,
        settings,
    )
    .map_err(bad)?;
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
    if args.tune {
        let mut cfg = TuneConfig::standard(args.seed);
        cfg.start = params;
        cfg.pushes_n = tune_pushes;
        let mut others = Vec::new();
        if args.tune_robust {
            for (slope_deg, trunk) in [(2.0f64, 1.0), (-2.0, 1.0), (0.0, 1.2), (0.0, 0.8)] {
                others.push(balanced_walker(
                    &with_trunk_mass(&robot, trunk),
                    ground,
                    (args.slope_deg + slope_deg).to_radians(),
                    params,
                    settings,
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
            "--tune{}: {} particles × {} iterations, {} s windows from 2 snapshots and pushes {:?} N, seed {}, cost {:.4}, {:.1} s wall",
            if args.tune_robust {
                " --tune-robust (also ±2° slopes, trunk mass ±20 %)"
            } else {
                ""
            },
            cfg.particles,
            cfg.iterations,
            cfg.window_s,
            cfg.pushes_n,
            cfg.seed,
            out.cost,
            t0.elapsed().as_secs_f64()
        );
    }
    Ok(s)
}

/// The motor every joint is checked against by default: the one `cargo xtask sizing`
/// chooses for the default robot from `fixtures/motors.json` (docs/sizing.md).
pub const DEFAULT_MOTOR: &str = "DM-J10010L-2EC (48 V)";

/// Streams the commanded torque and joint speed of every step against one motor's datasheet
/// envelope τ ≤ τ_peak (1 − |ω|/ω_0) (`biped_sizing::Motor::available_torque_nm`) and its
/// rated torque (thermal, RMS).
pub struct MotorCheck {
    motor: biped_sizing::Motor,
    n: u64,
    sum_t2: [f64; 6],
    peak: [f64; 6],
    margin: [f64; 6],
    inner: BalanceRecorder,
    record: bool,
    settle_s: f64,
}

impl biped_sim::balance::StepObserver for MotorCheck {
    fn on_step(
        &mut self,
        w: &Walker,
        s: &biped_sim::balance::WalkerState,
        i: &biped_sim::balance::BalanceStep,
        ws: &biped_sim::Workspace,
    ) {
        if self.record {
            self.inner.on_step(w, s, i, ws);
        }
        if s.dyn_state.t < self.settle_s {
            return;
        }
        self.n += 1;
        for j in 0..6 {
            let t = i.alloc.tau[j].abs();
            let om = s.dyn_state.qd[3 + j];
            self.sum_t2[j] += t * t;
            self.peak[j] = self.peak[j].max(t);
            if t > 0.0 {
                self.margin[j] = self.margin[j].min(self.motor.available_torque_nm(om) / t);
            }
        }
    }
}

impl MotorCheck {
    fn new(
        motor: biped_sizing::Motor,
        inner: BalanceRecorder,
        record: bool,
        settle_s: f64,
    ) -> Self {
        MotorCheck {
            settle_s,
            motor,
            n: 0,
            sum_t2: [0.0; 6],
            peak: [0.0; 6],
            margin: [f64::INFINITY; 6],
            inner,
            record,
        }
    }

    /// JSON: per joint peak, RMS, envelope margin and whether the motor holds.
    pub fn json(&self) -> Value {
        let mut per = serde_json::Map::new();
        let mut all = true;
        for (j, name) in biped_sim::JOINT_NAMES.iter().enumerate() {
            let rms = if self.n > 0 {
                (self.sum_t2[j] / self.n as f64).sqrt()
            } else {
                0.0
            };
            let holds = self.n > 0
                && self.peak[j] <= self.motor.peak_nm
                && rms <= self.motor.rated_nm
                && self.margin[j] >= 1.0;
            all &= holds;
            per.insert(
                (*name).into(),
                json!({"peak_nm": cli::num(self.peak[j]), "rms_nm": cli::num(rms),
                       "envelope_margin": cli::num(self.margin[j]), "holds": holds}),
            );
        }
        json!({"motor": self.motor.name, "peak_nm": self.motor.peak_nm, "rated_nm": self.motor.rated_nm,
               "no_load_speed_rad_s": self.motor.no_load_speed_rad_s, "holds": all,
               "samples": self.n,
               "rule": "after the settling time: peak |τ| ≤ motor peak, RMS τ ≤ rated (thermal), |τ| ≤ τ_peak (1 − |ω|/ω_0) at every step (no safety factor: the robot's own walk as commanded)",
               "joints": per})
    }
}

/// `robot` with its trunk mass × `factor` (the total mass follows), for the robustness cases.
fn with_trunk_mass(robot: &biped_model::Robot, factor: f64) -> biped_model::Robot {
    let mut r = robot.clone();
    let dm = r.segments.trunk.mass_kg * (factor - 1.0);
    r.segments.trunk.mass_kg += dm;
    r.total_mass_kg += dm;
    r
}

/// A finished balanced walk.
pub struct BalancedRun {
    /// The setup.
    pub setup: Setup,
    /// What happened.
    pub run: BalanceRun,
    /// Recorded series (when recording).
    pub table: Option<biped_gait::Table>,
    /// Push test result.
    pub push: Option<PushResult>,
    /// Wall time of the walk, s.
    pub wall_s: f64,
    /// The commanded torques against the chosen motor.
    pub motor: Value,
}

/// Runs the walk (and the push test when asked).
pub fn simulate(args: &Args, record: bool) -> Result<BalancedRun> {
    let setup = setup(args)?;
    let w = &setup.walker;
    let start = w.initial_state(0.2);
    let mut opts = RunOptions::plain(args.seconds);
    opts.noise_rad = args.noise_deg.to_radians();
    opts.seed = args.seed;
    let cat = biped_sizing::Catalogue::default_catalogue()?;
    let motor = cat
        .motors
        .iter()
        .find(|m| m.name == args.motor)
        .cloned()
        .ok_or_else(|| {
            let names: Vec<&str> = cat.motors.iter().map(|m| m.name.as_str()).collect();
            bad(format!(
                "--motor {:?}: not in fixtures/motors.json; expected one of {names:?}",
                args.motor
            ))
        })?;
    let mut check = MotorCheck::new(
        motor,
        BalanceRecorder::new(args.record_every.max(1), &start),
        record,
        opts.settle_s,
    );
    let t0 = Instant::now();
    let run = run_balanced(w, &start, &opts, &mut check);
    let wall_s = t0.elapsed().as_secs_f64();
    let table = if record {
        Some(check.inner.to_table("walk balanced")?)
    } else {
        None
    };
    let motor = check.json();
    let push = if args.push_test {
        push_test(w, &w.params, &start, &PushProtocol::default())
    } else {
        None
    };
    Ok(BalancedRun {
        setup,
        run,
        table,
        push,
        wall_s,
        motor,
    })
}

/// The JSON summary (the fields of the other modes plus issue 10's).
pub fn summary(b: &BalancedRun) -> Value {
    let mut v = biped_sim::balance::summary_json(
        &b.setup.walker,
        &b.run,
        b.push.as_ref(),
        &b.setup.robot_name,
        &b.setup.params_source,
        b.wall_s,
    );
    v["motor_check"] = b.motor.clone();
    v
}

/// Writes the series and figures with stem `stem`.
pub fn write_outputs(b: &BalancedRun, dir: &Path, stem: &str) -> Result<()> {
    cli::ensure_dir(dir)?;
    let Some(table) = &b.table else {
        return Ok(());
    };
    let csv = format!(
        "# balanced mode (free robot), dt = {} s (biped-sim; SI units, rad)\n{}",
        b.setup.walker.plant.dt(),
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

/// `cargo xtask walk --mode balanced`.
pub fn run(args: &Args) -> Result<()> {
    if let Some(n) = args.pso_study {
        let v = pso_study(args, n)?;
        if args.json {
            cli::print_json(&v)?;
        } else {
            print!("{}", v["markdown"].as_str().unwrap_or(""));
        }
        return Ok(());
    }
    if args.robustness {
        let v = robustness(args)?;
        if args.json {
            cli::print_json(&v)?;
        } else {
            print!("{}", v["markdown"].as_str().unwrap_or(""));
        }
        return Ok(());
    }
    let b = simulate(args, args.out.is_some())?;
    let s = summary(&b);
    if let Some(dir) = &args.out {
        write_outputs(&b, dir, "walk_balanced")?;
        cli::write_json(&dir.join("walk.json"), &s)?;
        if args.tune {
            let f = TunedFile {
                robot: b.setup.robot_name.clone(),
                ground: args.ground.clone(),
                obtained: b.setup.params_source.clone(),
                params: b.setup.walker.params,
            };
            cli::write_text(
                &dir.join("balanced.json"),
                &(serde_json::to_string_pretty(&f)? + "\n"),
            )?;
        }
    }
    if args.json {
        cli::print_json(&s)?;
    } else {
        println!(
            "balanced mode: {}; {:.2} m, speed {} m/s, stride {} s; wall {:.3} s",
            match (&b.run.fall, &b.run.diverged) {
                (Some((t, r)), _) => format!("fell at {t:.2} s ({})", r.describe()),
                (None, Some((t, why))) => format!("stopped at {t:.2} s: {why}"),
                (None, None) => "walked without falling".into(),
            },
            b.run.distance_m(),
            s["mean_speed_mps"],
            s["stride_time_s"],
            b.wall_s
        );
        println!("RMS tracking error (deg): {}", s["rms_deg"]);
    }
    Ok(())
}

/// The balanced walk in `cargo xtask reproduce`, beside the report and supported modes.
pub fn reproduce(rep: &mut crate::report::Report) -> Result<()> {
    let quick = rep.quick;
    let claim_s = rep.number("sim.duration_s")?.f64()?;
    let dir = rep.out.clone();
    let mut a = Args::defaults("balanced", "online", if quick { 2.0 } else { claim_s });
    a.record_every = 50;
    a.push_test = !quick;
    let main = simulate(&a, true)?;
    write_outputs(&main, &dir, "walk_balanced")?;
    rep.summary("walk_balanced", summary(&main));
    let mut long = None;
    let mut scone = None;
    if !quick {
        let mut b = Args::defaults("balanced", "online", 60.0);
        b.record_every = 1000;
        let r = simulate(&b, false)?;
        rep.summary("walk_balanced_60s", summary(&r));
        long = Some(r);
        let mut c = Args::defaults("balanced", "online", claim_s);
        c.ground = "scone".into();
        let r = simulate(&c, false)?;
        rep.summary("walk_balanced_scone_ground", summary(&r));
        scone = Some(r);
    }
    let sm = summary(&main);
    let s = rep.section("Free walking (issue 10): the balanced mode");
    s.text(
        "The free robot: no support, no residual — gravity, four contact spheres and six joint \
         torques. The controller tracks the scaled human reference, phase-locked to the robot's \
         own heel strikes, by computed torque with the measured foot forces (feedforward from \
         inverse dynamics, eq. 3.26), within the 100 N·m limits by its own allocation (no \
         actuator clip), holds the trunk through the stance hip and places the swing foot by \
         SIMBICON's law; the human targets carry a small periodic reshaping (12 Fourier \
         coefficients); its 30 parameters were tuned by the project's swarm from snapshots \
         (fixtures/walk/balanced.json). Ground: Shore-A 80 rubber sole on rigid ground (Hertz, \
         k = 2.89e6 N/m^1.5). See docs/walking.md.",
    );
    let verdict = |b: &BalancedRun| match (&b.run.fall, &b.run.diverged) {
        (Some((t, r)), _) => format!("falls at {t:.2} s ({})", r.describe()),
        (None, Some((t, why))) => format!("stops at {t:.2} s: {why}"),
        (None, None) => format!("walks {:.0} s without falling", b.run.last.dyn_state.t),
    };
    s.text(format!(
        "**The report's claim (10 s of PD+PSO walking) for the free robot**: {}{}.",
        verdict(&main),
        if quick { " (quick run: 2 s only)" } else { "" }
    ));
    let f = |k: &str| {
        sm[k]
            .as_f64()
            .map(|v| format!("{v:.3}"))
            .unwrap_or_else(|| "-".into())
    };
    let rms = &sm["rms_deg"];
    s.row(
        "balanced: walk without support",
        format!("{claim_s} s tracked walk (Fig. 4.3)"),
        verdict(&main),
        "free trunk, residual exactly zero",
    );
    s.row(
        "balanced: mean speed after 2 s (m/s)",
        "0.786 (robot speed, §1.3)",
        f("mean_speed_mps"),
        "from the robot's own heel-strike positions",
    );
    s.row(
        "balanced: stride time / length",
        format!(
            "human scaled: {} s / {} m",
            f("reference_stride_time_s"),
            f("reference_stride_length_m")
        ),
        format!("{} s / {} m", f("stride_time_s"), f("stride_length_m")),
        "same-foot heel strikes after 2 s",
    );
    s.row(
        "balanced: RMS error vs the human reference, hip/knee/ankle R | L (deg)",
        "\"almost exactly\"",
        format!(
            "{:.1}/{:.1}/{:.1} | {:.1}/{:.1}/{:.1}",
            rms["hip_r"].as_f64().unwrap_or(f64::NAN),
            rms["knee_r"].as_f64().unwrap_or(f64::NAN),
            rms["ankle_r"].as_f64().unwrap_or(f64::NAN),
            rms["hip_l"].as_f64().unwrap_or(f64::NAN),
            rms["knee_l"].as_f64().unwrap_or(f64::NAN),
            rms["ankle_l"].as_f64().unwrap_or(f64::NAN)
        ),
        "reference re-phased at each heel strike; aim ≤ 5°",
    );
    let shares = |v: &Value| {
        biped_sim::JOINT_NAMES
            .iter()
            .map(|j| format!("{j} {:.1} %", 100.0 * v[*j].as_f64().unwrap_or(f64::NAN)))
            .collect::<Vec<_>>()
            .join(", ")
    };
    s.row(
        "balanced: commanded torque over ±100 N·m (share of steps)",
        "100 N·m motors (§1.3)",
        shares(&sm["commanded_over_limit_fraction"]),
        format!(
            "planned within the limits (no clip); joint held at its limit: {}",
            shares(&sm["at_limit_fraction"])
        ),
    );
    s.row(
        "balanced: max penetration (mm)",
        "spheres of 30 mm",
        f("max_penetration_mm"),
        "aim < 10 mm (a third of the radius)",
    );
    if let Some(p) = main.push {
        s.row(
            "balanced: largest survived 0.1 s push at mid-stance, forward / backward (N·s)",
            "—",
            format!("{:.0} / {:.0}", p.forward_ns, p.backward_ns),
            "SIMBICON on this robot (MuJoCo): 47 / 36",
        );
    }
    let mc = &main.motor;
    s.row(
        format!(
            "balanced: does {} hold the robot's own walk?",
            mc["motor"].as_str().unwrap_or("")
        ),
        "100 N·m motor chosen (§1.3)",
        if mc["holds"].as_bool() == Some(true) {
            "yes".to_string()
        } else {
            "no".to_string()
        },
        format!(
            "per joint (peak ≤ {} N·m, RMS ≤ rated {} N·m, torque–speed envelope): {}",
            mc["peak_nm"],
            mc["rated_nm"],
            biped_sim::JOINT_NAMES
                .iter()
                .map(|j| {
                    let e = &mc["joints"][*j];
                    format!(
                        "{j} {} (RMS {:.0} N·m, margin {:.2})",
                        if e["holds"].as_bool() == Some(true) {
                            "holds"
                        } else {
                            "fails"
                        },
                        e["rms_nm"].as_f64().unwrap_or(f64::NAN),
                        e["envelope_margin"].as_f64().unwrap_or(f64::NAN)
                    )
                })
                .collect::<Vec<_>>()
                .join("; ")
        ),
    );
    if let Some(l) = &long {
        s.row("balanced: 60 s walk", "—", verdict(l), "same parameters");
    }
    if let Some(c) = &scone {
        s.row(
            "balanced on the report-era ground (SCONE E = 2e6)",
            "—",
            verdict(c),
            format!(
                "max penetration {:.1} mm",
                c.run.metrics.max_penetration_m * 1e3
            ),
        );
    }
    s.figure(
        "balanced: joint angles over the gait cycle against the human mean ± SD",
        "walk_balanced_cycle",
    );
    s.figure(
        "balanced: commanded torques and demand against the limits",
        "walk_balanced_torques",
    );
    if main.push.is_some() {
        s.figure("balanced: push recovery", "walk_balanced_push");
    }
    Ok(())
}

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
        let w = balanced_walker(
            &robot,
            ground,
            c.slope_deg.to_radians(),
            base.walker.params,
            base.walker.settings,
        )?;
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
