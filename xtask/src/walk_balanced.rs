//! `cargo xtask walk --mode balanced`: the free robot walks on its own (issue 10) — no
//! support, no residual: gravity, the four contact spheres and the six joint torques of the
//! balance controller of `biped_sim::balance` (computed torque with the measured foot forces,
//! trunk held through the stance hip, SIMBICON foot placement, reference phase-locked to the
//! robot's heel strikes). The setup from the flags (parameters, plan, tuning) is in
//! [`crate::walk_setup`]. Writes the series (CSV, .sto),
//! figures (joint angles over the gait cycle against the human mean ± SD, torques against the
//! limits, filmstrip, push recovery) and JSON with the fields.

use std::path::Path;
use std::time::Instant;

use anyhow::{Context, Result};
use biped_gait::{WriteOptions, write_storage};
use biped_sim::balance::{
    BalanceRecorder, BalanceRun, PushProtocol, PushResult, RunOptions, Walker, push_scan,
    push_test, run_balanced,
};
use serde_json::{Value, json};

use crate::cli::{self, bad};
use crate::walk::Args;
pub use crate::walk_setup::{Setup, TunedFile, setup};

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
    /// The push test at successive mid-stances (`--push-scan`), when asked and reached.
    pub scan: Option<biped_sim::balance::PushScan>,
    /// Wall time of the walk, s.
    pub wall_s: f64,
    /// The commanded torques against the chosen motor.
    pub motor: Value,
}

/// Runs the walk (and the push test when asked).
pub fn simulate(args: &Args, record: bool) -> Result<BalancedRun> {
    if let Some(n) = args.push_scan
        && !(1..=50).contains(&n)
    {
        return Err(bad(format!(
            "--push-scan {n}: the number of mid-stances to push at must be 1–50"
        )));
    }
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
    let scan = args
        .push_scan
        .and_then(|n| push_scan(w, &w.params, &start, &PushProtocol::default(), n));
    Ok(BalancedRun {
        setup,
        run,
        table,
        push,
        scan,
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
    if let Some(sc) = &b.scan {
        v["push_scan"] = scan_json(sc);
    }
    v
}

/// `--push-scan`'s summary for a report cell: smallest / median forward | backward, N·s.
pub fn scan_cell(sc: &biped_sim::balance::PushScan) -> String {
    format!(
        "{:.1} / {:.1} | {:.1} / {:.1}",
        sc.min_ns[0], sc.median_ns[0], sc.min_ns[1], sc.median_ns[1]
    )
}

/// Moments `reproduce` pushes at (`--push-scan`).
pub const REPRODUCE_SCAN: usize = 8;

/// `--push-scan`'s result: every moment, the smallest and the median each way.
fn scan_json(sc: &biped_sim::balance::PushScan) -> Value {
    let moments: Vec<Value> = sc
        .moments
        .iter()
        .map(|r| json!({"push_time_s": r.push_time_s, "forward_Ns": r.forward_ns, "backward_Ns": r.backward_ns}))
        .collect();
    json!({
        "protocol": "the push test (0.1 s on the trunk COM, survived = 5 s walking after) at successive right mid-stances from 5 s on",
        "moments": moments,
        "min_Ns": {"forward": sc.min_ns[0], "backward": sc.min_ns[1]},
        "median_Ns": {"forward": sc.median_ns[0], "backward": sc.median_ns[1]},
    })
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
        let v = crate::walk_balanced_studies::pso_study(args, n)?;
        if args.json {
            cli::print_json(&v)?;
        } else {
            print!("{}", v["markdown"].as_str().unwrap_or(""));
        }
        return Ok(());
    }
    if args.robustness {
        let v = crate::walk_balanced_studies::robustness(args)?;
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
            let w = &b.setup.walker;
            if let Some(plan) = w.plan() {
                cli::write_text(
                    &dir.join("stride_plan.json"),
                    &(serde_json::to_string_pretty(&plan.to_file())? + "\n"),
                )?;
            }
            let f = TunedFile {
                robot: b.setup.robot_name.clone(),
                ground: args.ground.clone(),
                obtained: b.setup.params_source.clone(),
                params: w.params,
                plan: w.plan().map(|_| "stride_plan.json".to_string()),
                planned_force_share: w.settings.planned_force_share,
                whole_body_qp: w.settings.whole_body_qp,
                shape_swing_fade: w.settings.shape_swing_fade,
                torque_limit_nm: Some(w.settings.torque_limit_nm),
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
        if let Some(p) = &b.push {
            println!(
                "push test: survived {:.1} N·s forward, {:.1} N·s backward (0.1 s at {:.2} s)",
                p.forward_ns, p.backward_ns, p.push_time_s
            );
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
    Ok(())
}
