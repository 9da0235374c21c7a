//! The walking experiment of report §4.1/§4.3 on the report's robot: PD tracking of the
//! scaled human joint trajectories with the gains tuned by the report's swarm (eq. 4.2–4.4),
//! in the `report` mode (free trunk, as written) or the `supported` mode (trunk held on the
//! reference path by residual actuators, erratum 10), with the report's online scheme or the
//! snapshot-parallel variant. `cargo xtask walk --mode report|supported` and `reproduce` call
//! [`report_walk`] and print [`report_walk_json`]; figures are the CLI's.

use std::time::Instant;

use biped_pso::UpdateForm;
use biped_sim::{
    Derivative, JOINT_NAMES, Mode, Plant, PlantConfig, Recorder, Scheme, WalkConfig, WalkOutcome,
    walk,
};
use serde_json::{Value, json};

use crate::error::ScenarioError;
use crate::json_num as num;

/// The settings of one walk (the CLI's flags).
#[derive(Debug, Clone, PartialEq)]
pub struct ReportWalkRequest {
    /// `report` or `supported`.
    pub mode: String,
    /// `online` or `snapshot`.
    pub pso: String,
    /// `printed` (eq. 4.3 as printed) or `standard`.
    pub update: String,
    /// `fd` or `measured`.
    pub derivative: String,
    /// Simulated time, s.
    pub seconds: f64,
    /// Seed of the swarm.
    pub seed: u64,
    /// Window of each particle, ms.
    pub window_ms: f64,
    /// Snapshot scheme: live advance per iteration, ms.
    pub advance_ms: f64,
    /// Record every N-th step (`u64::MAX`: one row).
    pub record_every: u64,
}

/// A finished walk with what its outputs need.
pub struct ReportWalk {
    /// The plant that ran.
    pub plant: Plant,
    /// The walk's settings.
    pub cfg: WalkConfig,
    /// What happened.
    pub out: WalkOutcome,
    /// The recorded series.
    pub table: biped_gait::Table,
    /// Wall time of the walk, s.
    pub wall_s: f64,
}

fn bad(m: impl std::fmt::Display) -> ScenarioError {
    ScenarioError::Invalid(m.to_string())
}

fn parse(args: &ReportWalkRequest) -> Result<(PlantConfig, WalkConfig), ScenarioError> {
    let mode = match args.mode.as_str() {
        "report" => Mode::Report,
        "supported" => Mode::Supported,
        m => {
            return Err(bad(format!(
                "--mode {m:?}: expected `report`, `supported` or `balanced`"
            )));
        }
    };
    let scheme = match args.pso.as_str() {
        "online" => Scheme::Online,
        "snapshot" => Scheme::Snapshot,
        p => return Err(bad(format!("--pso {p:?}: expected `online` or `snapshot`"))),
    };
    let update = match args.update.as_str() {
        "printed" => UpdateForm::Printed,
        "standard" => UpdateForm::Standard,
        u => {
            return Err(bad(format!(
                "--update {u:?}: expected `printed` or `standard`"
            )));
        }
    };
    let mut pc = PlantConfig::report(mode);
    pc.pd.derivative = match args.derivative.as_str() {
        "fd" => Derivative::FiniteDifference,
        "measured" => Derivative::Measured,
        d => {
            return Err(bad(format!(
                "--derivative {d:?}: expected `fd` or `measured`"
            )));
        }
    };
    let cfg = WalkConfig {
        scheme,
        update,
        window_s: args.window_ms * 1e-3,
        advance_s: args.advance_ms * 1e-3,
        ..WalkConfig::report(args.seconds, args.seed)
    };
    cfg.validate(pc.dt_s).map_err(bad)?;
    if args.record_every == 0 {
        return Err(bad("--record-every must be >= 1"));
    }
    Ok((pc, cfg))
}

/// Runs one walk, on the report's robot or on `robot` (the embedded human reference scaled
/// to its height and mass, keeping cadence; the report's contact).
pub fn report_walk(
    args: &ReportWalkRequest,
    robot: Option<&biped_model::Robot>,
) -> Result<ReportWalk, ScenarioError> {
    let (pc, cfg) = parse(args)?;
    let plant = match robot {
        None => Plant::with_config(pc)?,
        Some(r) => {
            let model = biped_sim::Model::new(r).map_err(biped_sim::SimError::from)?;
            let scaling = biped_gait::Scaling::to_robot(r, biped_gait::TimeScaling::KeepCadence);
            let reference = biped_gait::ReferenceTrajectory::embedded(scaling)?;
            let target = biped_sim::Target::new(&model, reference, pc.sink_m)?;
            let contact = biped_sim::default_contact(&model)?;
            Plant::new(model, contact, target, pc)?
        }
    };
    let mut rec = Recorder::new(&plant.target, args.record_every);
    let t0 = Instant::now();
    let out = walk(&plant, &cfg, &mut rec)?;
    let wall_s = t0.elapsed().as_secs_f64();
    let table = rec.to_table("walk")?;
    drop(rec);
    Ok(ReportWalk {
        plant,
        cfg,
        out,
        table,
        wall_s,
    })
}

/// Time after which the global best no longer changed (end of the last iteration that
/// moved it), s; `None` without iterations.
pub fn gbest_settled_s(out: &WalkOutcome) -> Option<f64> {
    let its = &out.iterations;
    let first = its.first()?;
    let mut t = first.t_end_s;
    for w in its.windows(2) {
        if w[1].best_x != w[0].best_x {
            t = w[1].t_end_s;
        }
    }
    Some(t)
}

/// Fraction of the last iteration's particles whose left-hip K_P is within 5 of the global best.
pub fn near_best_fraction(out: &WalkOutcome) -> Option<f64> {
    let last = out.iterations.last()?;
    let g = last.best_x[3];
    let n = last
        .positions
        .chunks_exact(12)
        .filter(|x| (x[3] - g).abs() <= 5.0)
        .count();
    Some(n as f64 / (last.positions.len() / 12) as f64)
}

/// The JSON summary of `walk --mode report|supported --json`.
pub fn report_walk_json(r: &ReportWalk) -> Value {
    let o = &r.out;
    let rms = o.stats.rms_error_rad();
    let rms_rate = o.stats.rms_rate_error_radps();
    let clip = o.stats.clipped_fraction();
    let per_joint = |v: [f64; 6], f: fn(f64) -> f64| {
        let mut m = serde_json::Map::new();
        for (n, x) in JOINT_NAMES.iter().zip(v) {
            m.insert((*n).into(), num(f(x)));
        }
        Value::Object(m)
    };
    let res_rms = o.stats.rms_residual();
    let res_peak = o.stats.peak_residual();
    json!({
        "mode": r.plant.config.mode.name(),
        "pso": r.cfg.scheme.name(),
        "pso_update": match r.cfg.update { UpdateForm::Printed => "printed", UpdateForm::Standard => "standard" },
        "fell": o.fall.is_some(),
        "fall_time_s": o.fall.map(|f| num(f.0)).unwrap_or(Value::Null),
        "fall_reason": o.fall.map(|f| Value::String(f.1.describe())).unwrap_or(Value::Null),
        "distance_m": num(o.distance_m()),
        "mean_speed_mps": num(o.mean_speed_mps()),
        "reference_speed_mps": num(r.plant.target.reference().speed_mps()),
        "rms_deg": per_joint(rms, f64::to_degrees),
        "max_deg": per_joint(o.stats.max_error_rad(), f64::to_degrees),
        "rms_rate_degps": per_joint(rms_rate, f64::to_degrees),
        "torque_clipped_fraction": per_joint(clip, |x| x),
        "diverged_particles": o.diverged_particles,
        "fallen_rollouts": o.fallen_rollouts,
        "live_divergences": o.live_divergences,
        "divergence_notes": o.divergence_notes,
        "aborted": o.aborted,
        "steps": o.steps,
        "simulated_s": num(o.simulated_s()),
        "wall_s": num(r.wall_s),
        "iterations": o.iterations.len(),
        "gbest_settled_s": gbest_settled_s(o).map(num).unwrap_or(Value::Null),
        "near_best_fraction_left_hip_kp": near_best_fraction(o).map(num).unwrap_or(Value::Null),
        "final_gains": { "kp": o.final_gains.kp.to_vec(), "kd": o.final_gains.kd.to_vec() },
        "best_cost": o.iterations.last().map(|i| num(i.best_cost)).unwrap_or(Value::Null),
        "mean_loss": num(o.stats.mean_loss()),
        "residual": if r.plant.config.mode == Mode::Supported { json!({
            "rms": { "x_N": num(res_rms[0]), "y_N": num(res_rms[1]), "pitch_Nm": num(res_rms[2]) },
            "peak": { "x_N": num(res_peak[0]), "y_N": num(res_peak[1]), "pitch_Nm": num(res_peak[2]) },
        }) } else { Value::Null },
        "settings": {
            "dt_s": r.plant.dt(), "integrator": format!("{:?}", r.plant.config.method),
            "derivative": r.plant.config.pd.derivative.name(),
            "torque_limit_nm": r.plant.config.pd.torque_limit_nm[0],
            "loss_alpha": r.plant.config.loss.alpha, "loss_beta": r.plant.config.loss.beta,
            "particles": r.cfg.particles, "iteration_budget": r.cfg.iterations,
            "window_s": r.cfg.window_s, "advance_s": r.cfg.advance_s, "seed": r.cfg.seed,
            "threads": rayon::current_num_threads(),
        },
    })
}
