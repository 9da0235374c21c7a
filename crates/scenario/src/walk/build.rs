//! The one builder of a free walk (issue 24): a [`WalkRequest`] in, the walker that runs it
//! out — robot, ground and slope, torque limits, parameters, planned stride, QP and swing
//! fade, and the swarm's re-tuning. The CLI, Python, the sweep and `reproduce` all call
//! [`build_walker`], so one request walks the same everywhere.
//!
//! **Torque limits** (first that applies): the request's `torque_limit_nm` (six values, or
//! the `motor`'s peak, or its torque–speed envelope), else the robot file's
//! `torque_limits_nm` (the hardware), else the parameter file's `torque_limit_nm` (the limits
//! it was tuned within), else the report's ±100 N·m (§1.3).
//!
//! **A parameter file's planned stride that does not fit the robot** (it would need a force
//! on this robot's trunk, `plan_fits`): refused with what to do, unless the request says
//! `replan` (then this robot's stride is planned afresh, a few seconds) — the same rule for
//! every entry point. `plan` replaces the file's plan; `plan_stride` plans first.

use std::path::{Path, PathBuf};

use biped_model::Robot;
use biped_sim::balance::{
    BALANCED_JSON, BalanceSettings, TuneConfig, Walker, WbcSettings, balanced_walker,
    embedded_plan, parse_tuned, plan_check_level, plan_fits, read_plan_file, read_tuned,
};
use biped_sim::stride::{PlanSettings, PlanSummary, StridePlan, plan_stride};
use biped_sizing::{Catalogue, Motor};

use crate::error::ScenarioError;
use crate::walk::check::TUNE_WEIGHT_NAMES;
use crate::walk::request::{RobotSource, TorqueLimitChoice, WalkRequest};
use crate::walk::{Progress, ground_of};

/// The motor every joint is checked against by default: the one `cargo xtask sizing`
/// chooses for the default robot from `fixtures/motors.json` (docs/sizing.md).
pub const DEFAULT_MOTOR: &str = "DM-J10010L-2EC (48 V)";

/// Where the embedded committed set came from, as summaries state it.
pub const COMMITTED_SOURCE: &str =
    "fixtures/walk/balanced.json (embedded; tuned for the default robot)";

/// A built free walk: the walker and what the outputs say about how it was built.
#[derive(Clone)]
pub struct BuiltWalker {
    /// The walker (plant, parameters, settings, plan).
    pub walker: Walker,
    /// The robot it walks.
    pub robot: Robot,
    /// Where the parameters came from (file, or the swarm's run).
    pub params_source: String,
    /// The motor of each joint (hip, knee, ankle right, then left), the walk is checked
    /// against and whose peak or envelope `torque_limit_nm: "motor" | "envelope"` takes.
    pub motors: [Motor; 6],
    /// The stride planned for this walk (with `plan_stride` or `replan`), and its summary.
    pub planned: Option<(StridePlan, PlanSummary)>,
    /// Things the caller should tell the user (a re-planned stride, …), one line each.
    pub notes: Vec<String>,
    /// The swarm's best cost, when the request tuned the parameters.
    pub tune_cost: Option<f64>,
}

fn spec(field: &str, m: impl Into<String>) -> ScenarioError {
    ScenarioError::spec("request", field, m)
}

/// The robot of a request.
pub fn request_robot(req: &WalkRequest) -> Result<Robot, ScenarioError> {
    match &req.robot {
        None => Ok(Robot::default_robot()?),
        Some(RobotSource::Inline(r)) => {
            r.validate()?;
            Ok((**r).clone())
        }
        Some(RobotSource::File(p)) => {
            let text = biped_model::read_text(p)
                .map_err(|e| spec("robot", format!("{}: cannot read: {e}", p.display())))?;
            Ok(Robot::from_json_str(&text, &p.display().to_string())?)
        }
    }
}

/// The catalogue motor of a request (`motor`, default [`DEFAULT_MOTOR`]).
pub fn request_motor(req: &WalkRequest) -> Result<Motor, ScenarioError> {
    catalogue_motor(
        &Catalogue::default_catalogue()?,
        "motor",
        req.motor.as_deref(),
    )
}

/// The motor of each joint of a request (hip, knee, ankle right, then left): `motor_hip`,
/// `motor_knee`, `motor_ankle` where given, else `motor`, else [`DEFAULT_MOTOR`].
pub fn request_motors(req: &WalkRequest) -> Result<[Motor; 6], ScenarioError> {
    let cat = Catalogue::default_catalogue()?;
    // The field the name came from: the joint kind's own, else `motor`.
    let pick = |field: &'static str, own: Option<&'_ str>| match own {
        Some(_) => catalogue_motor(&cat, field, own),
        None => catalogue_motor(&cat, "motor", req.motor.as_deref()),
    };
    let hip = pick("motor_hip", req.motor_hip.as_deref())?;
    let knee = pick("motor_knee", req.motor_knee.as_deref())?;
    let ankle = pick("motor_ankle", req.motor_ankle.as_deref())?;
    Ok([hip.clone(), knee.clone(), ankle.clone(), hip, knee, ankle])
}

/// The entry `name` (default [`DEFAULT_MOTOR`]) of `cat`; `field` names the request field
/// in the error.
fn catalogue_motor(
    cat: &Catalogue,
    field: &str,
    name: Option<&str>,
) -> Result<Motor, ScenarioError> {
    let name = name.unwrap_or(DEFAULT_MOTOR);
    cat.motors
        .iter()
        .find(|m| m.name == name)
        .cloned()
        .ok_or_else(|| {
            let names: Vec<&str> = cat.motors.iter().map(|m| m.name.as_str()).collect();
            spec(
                field,
                format!("{name:?}: not in fixtures/motors.json; expected one of {names:?}"),
            )
        })
}

/// Plans the walker's periodic stride within its torque limits (`biped_sim::stride`).
pub fn plan_for(
    walker: &Walker,
    progress: &mut dyn Progress,
) -> Result<(StridePlan, PlanSummary), ScenarioError> {
    let settings = PlanSettings::default();
    let per_stage = settings.solver.max_iterations;
    let plant = &walker.plant;
    progress.start(
        "planning the stride",
        (settings.solver.stages.len() * per_stage) as u64,
    );
    let out = plan_stride(
        &plant.model,
        &plant.contact,
        &plant.target,
        walker.settings.torque_limit_nm,
        &settings,
        &mut |stage, it, cost| {
            progress.set(
                (stage * per_stage + it) as u64,
                &format!("stage {stage} cost {cost:.4e}"),
            );
        },
    );
    progress.finish();
    Ok(out?)
}

/// RMS distance of the plan's joints from the human reference over one stride, degrees.
pub fn plan_deviation_from_human(plan: &StridePlan, walker: &Walker) -> [f64; 6] {
    let m = plan.node_count();
    let mut sum = [0.0; 6];
    for i in 0..m {
        let t = plan.period_s * i as f64 / m as f64;
        let (q, _, _) = plan.joints(t);
        let (h, _, _) = walker.plant.target.joints(t);
        for j in 0..6 {
            sum[j] += (q[j] - h[j]).powi(2);
        }
    }
    sum.map(|v| (v / m as f64).sqrt().to_degrees())
}

/// The one-line note of a planned stride: how far from the human, how consistent.
pub fn plan_note(summary: &PlanSummary) -> String {
    let d = summary.rms_joint_deviation_deg;
    let r = summary.check.base_residual_rms;
    format!(
        "stride plan: RMS from the human hip/knee/ankle R {:.1}/{:.1}/{:.1}, L {:.1}/{:.1}/{:.1} deg; \
         trunk residual RMS {:.2} N, {:.2} N, {:.2} N·m; {:.0} s",
        d[0], d[1], d[2], d[3], d[4], d[5], r[0], r[1], r[2], summary.wall_s
    )
}

fn limits(req: &WalkRequest, settings: &mut BalanceSettings, motors: &[Motor; 6]) {
    let peaks = std::array::from_fn(|j| motors[j].peak_nm);
    match &req.torque_limit_nm {
        None => {}
        Some(TorqueLimitChoice::Values(v)) => settings.torque_limit_nm = *v,
        Some(TorqueLimitChoice::Motor) => settings.torque_limit_nm = peaks,
        Some(TorqueLimitChoice::Envelope) => {
            settings.torque_limit_nm = peaks;
            settings.envelope_no_load_radps =
                Some(std::array::from_fn(|j| motors[j].no_load_speed_rad_s));
        }
    }
}

/// Builds the walker of a free-walk request (module header: precedence and the plan rule).
/// Validates the request first.
pub fn build_walker(
    req: &WalkRequest,
    progress: &mut dyn Progress,
) -> Result<BuiltWalker, ScenarioError> {
    req.validate("request")?;
    let robot = request_robot(req)?;
    let motors = request_motors(req)?;
    let mut settings = BalanceSettings::for_robot(&robot);
    limits(req, &mut settings, &motors);
    settings
        .validate()
        .map_err(|e| spec("torque_limit_nm", e.to_string()))?;
    let mut notes = Vec::new();
    // The parameters file (the embedded default set when none is given): its parameters,
    // its settings, and the planned stride it tracks (if any).
    let (f, dir, source) = match &req.params {
        Some(p) => (
            read_tuned(p).map_err(|e| spec("params", e.to_string()))?,
            p.parent().unwrap_or(Path::new(".")).to_path_buf(),
            p.display().to_string(),
        ),
        None => (
            parse_tuned(BALANCED_JSON, "the embedded fixtures/walk/balanced.json")
                .map_err(|e| spec("params", e.to_string()))?,
            PathBuf::from("."),
            COMMITTED_SOURCE.to_string(),
        ),
    };
    // The file's settings (`TunedFile::settings_over`); the request's limits win over the
    // file's, and its other fields over the file's below.
    let asked_limits = settings.torque_limit_nm;
    settings = f.settings_over(settings, &robot);
    if req.torque_limit_nm.is_some() {
        settings.torque_limit_nm = asked_limits;
    }
    let mut wbc = settings.whole_body_qp;
    let tracked = match &f.plan {
        Some(rel) if req.params.is_some() => {
            let path = dir.join(rel);
            let plan = read_plan_file(&path).map_err(|e| spec("params", e.to_string()))?;
            Some((plan, f.planned_force_share))
        }
        Some(_) => Some((embedded_plan()?, f.planned_force_share)),
        None => None,
    };
    let params = f.params;
    let share = match req.planned_force_share {
        Some(v) => v,
        None => tracked.as_ref().map(|t| t.1).unwrap_or(0.0),
    };
    settings.planned_force_share = share;
    if req.whole_body_qp && wbc.is_none() {
        wbc = Some(WbcSettings::default());
    }
    if let Some(r) = req.qp_torque_rate {
        match wbc.as_mut() {
            Some(w) => w.torque_rate_nm_per_ms = Some(r),
            None => {
                return Err(spec(
                    "qp_torque_rate",
                    "needs the whole-body QP (`whole_body_qp`, or a `params` file with \
                     whole_body_qp settings such as fixtures/walk/balanced_qp.json)",
                ));
            }
        }
    }
    if let Some(r) = req.torque_rate_nm_per_ms {
        settings.torque_rate_nm_per_ms = Some(r);
    }
    settings.whole_body_qp = wbc;
    if let Some(f) = req.shape_swing_fade {
        settings.shape_swing_fade = f;
    }
    settings.joint_stops = req.joint_stops;
    if req.step_timing.is_some() {
        settings.step_timing = req.step_timing;
    }
    if req.flight.is_some() {
        settings.flight = req.flight;
    }
    settings
        .validate()
        .map_err(|e| spec("params", e.to_string()))?;
    let ground =
        ground_of(req.ground.as_deref().unwrap_or("rubber")).map_err(|m| spec("ground", m))?;
    let slope = req.slope_deg.unwrap_or(0.0).to_radians();
    let mut walker = balanced_walker(&robot, ground, slope, params, settings)?;
    let mut planned = None;
    let plan = match (&req.plan, req.plan_stride, tracked) {
        (Some(p), _, _) => Some(read_plan_file(p).map_err(|e| spec("plan", e.to_string()))?),
        (None, true, _) => {
            let (plan, summary) = plan_for(&walker, progress)?;
            notes.push(plan_note(&summary));
            planned = Some((plan.clone(), summary));
            Some(plan)
        }
        (None, false, Some((plan, _))) if plan_fits(&walker, &plan) => Some(plan),
        (None, false, Some((plan, _))) => {
            let c = plan_check_level(&walker, &plan);
            let need = format!(
                "{:.0} N / {:.0} N / {:.1} N·m RMS",
                c.base_residual_rms[0], c.base_residual_rms[1], c.base_residual_rms[2]
            );
            if !req.replan {
                return Err(spec(
                    "params",
                    format!(
                        "{source}: its planned stride was made for another robot: it would need \
                         {need} on this robot's trunk; plan this robot's stride first (`replan`: \
                         the walk plans it, a few seconds; with `tune` and an output folder the \
                         CLI writes a set that tracks it)"
                    ),
                ));
            }
            notes.push(format!(
                "the parameters track a planned stride made for another robot (it would need \
                 {need} on this one's trunk): planning this robot's stride"
            ));
            let (plan, summary) = plan_for(&walker, progress)?;
            notes.push(plan_note(&summary));
            planned = Some((plan.clone(), summary));
            Some(plan)
        }
        (None, false, None) => None,
    };
    if plan.is_none() && share > 0.0 {
        return Err(spec(
            "planned_force_share",
            format!("{share}: needs a planned stride (`plan` or `plan_stride`)"),
        ));
    }
    if let Some(plan) = plan {
        walker = walker.with_plan(plan)?;
    }
    let mut built = BuiltWalker {
        walker,
        robot,
        params_source: source,
        motors,
        planned,
        notes,
        tune_cost: None,
    };
    if req.tune {
        crate::walk::tune::tune_built(req, &mut built, progress)?;
    }
    Ok(built)
}

/// The swarm's configuration of a request with `tune` (the standard one, changed by the
/// request's `tune_*` fields).
pub fn tune_config(req: &WalkRequest, start: biped_sim::balance::BalanceParams) -> TuneConfig {
    let mut cfg = TuneConfig::standard(req.seed);
    cfg.particles = req.tune_particles.unwrap_or(32);
    cfg.iterations = req.tune_iterations.unwrap_or(30);
    cfg.start = start;
    if req.tune_keep_shape {
        let n = biped_sim::balance::NPARAM - biped_sim::balance::shape::NSHAPE;
        cfg.free = (0..biped_sim::balance::NPARAM).map(|i| i < n).collect();
    }
    if let Some(p) = &req.tune_pushes_n {
        cfg.pushes_n = p.clone();
    }
    cfg.pushes_at_mid_stance = req.tune_pushes_mid_stance;
    cfg.push_moments = req.tune_push_moments.unwrap_or(0);
    if let (Some(d), Some(seeds)) = (req.tune_noise_deg, &req.tune_noise_seeds) {
        cfg.noise_rad = d.to_radians();
        cfg.noise_seeds = seeds.clone();
    }
    if let Some(ws) = &req.tune_weights {
        for (k, v) in ws {
            match TUNE_WEIGHT_NAMES.iter().position(|n| n == k) {
                Some(i) if i < 6 => cfg.weights[i] = *v,
                Some(i) => cfg.extra_weights[i - 6] = *v,
                None => {} // refused by validate
            }
        }
    }
    if let Some(w) = req.tune_window_s {
        cfg.window_s = w;
    }
    cfg.init_spread = req.tune_init_spread;
    cfg
}

#[cfg(test)]
mod motor_tests {
    use super::*;

    /// An unknown motor name is refused naming the field it came from: `motor` when it
    /// serves every joint, the joint kind's own field when that one is wrong.
    #[test]
    fn an_unknown_motor_names_the_field_it_was_given_in() {
        let field = |r: &WalkRequest| match request_motors(r) {
            Err(ScenarioError::Spec { field, .. }) => field,
            other => panic!("{other:?}"),
        };
        let mut r = WalkRequest {
            motor: Some("nosuch".into()),
            ..WalkRequest::default()
        };
        assert_eq!(field(&r), "motor");
        r.motor = None;
        r.motor_knee = Some("nosuch".into());
        assert_eq!(field(&r), "motor_knee");
        r.motor_knee = Some(DEFAULT_MOTOR.into());
        assert!(request_motors(&r).is_ok());
    }
}
