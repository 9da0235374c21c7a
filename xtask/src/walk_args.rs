//! `cargo xtask walk`'s flags and the walk request they build (issue 24): every flag is a
//! field of `biped_scenario::walk::WalkRequest` (`--slope-deg` ↔ `slope_deg`), so
//! `--print-request` writes what `--request FILE` reads, and the library's errors name the
//! flag (`--slope-deg 45: must be within ±20°`). A flag of another mode exits 2 naming it.

use std::path::PathBuf;

use anyhow::Result;
use biped_scenario::ScenarioError;
use biped_scenario::walk::{PushSpec, RobotSource, TorqueLimitChoice, WalkMode, WalkRequest};
use biped_sim::balance::SwingFade;

use crate::cli::{self, bad};

/// Flags of `cargo xtask walk`.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct Args {
    /// Which walk: `balanced` (default): the free robot walks on its own (issue 10);
    /// `report`: report §4.3 as written (PD with online PSO gains, free trunk: falls within
    /// 1 s); `supported`: the report's experiment with the trunk carried by residuals.
    #[arg(long)]
    pub mode: Option<String>,
    /// Simulated time, s [default: 10].
    #[arg(long, allow_hyphen_values = true)]
    pub seconds: Option<f64>,
    /// Seed of the swarm and of the sensor noise [default: 1].
    #[arg(long)]
    pub seed: Option<u64>,
    /// Record every N-th 0.1 ms step in the series written by --out [default: 10].
    #[arg(long)]
    pub record_every: Option<u64>,
    /// Output directory for series and figures (none: JSON and a summary line only).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print the JSON summary.
    #[arg(long)]
    pub json: bool,
    /// Run the walk request in this JSON file (as --print-request writes) instead of flags.
    #[arg(long)]
    pub request: Option<PathBuf>,
    /// With --tune: replay this tuning recipe (fixtures/walk/recipes/*.json) stage by stage
    /// into --out, from its start to its product, and compare with the file it reproduces.
    #[arg(long)]
    pub recipe: Option<PathBuf>,
    /// Print the walk request the flags build (JSON, schema_version 1) and exit.
    #[arg(long)]
    pub print_request: bool,

    /// `online` (the report's) or `snapshot` (parallel rollouts from one state).
    #[arg(long, help_heading = "Modes report and supported")]
    pub pso: Option<String>,
    /// Position update of the swarm: `printed` (eq. 4.3, x <- x + v_old) or `standard`.
    #[arg(long, help_heading = "Modes report and supported")]
    pub update: Option<String>,
    /// Derivative of the PD law: `fd` (the report's finite difference) or `measured`.
    #[arg(long, help_heading = "Modes report and supported")]
    pub derivative: Option<String>,
    /// Window each particle is judged over, ms [default: 2, the report's].
    #[arg(long, help_heading = "Modes report and supported")]
    pub window_ms: Option<f64>,
    /// Snapshot scheme: live time advanced with the global best per iteration, ms [default: 200].
    #[arg(long, help_heading = "Modes report and supported")]
    pub advance_ms: Option<f64>,

    /// Robot description [default: the embedded robot].
    #[arg(long, help_heading = "Free walk (mode balanced)")]
    pub robot: Option<PathBuf>,
    /// Tuned parameters file [default: the embedded fixtures/walk/balanced.json].
    #[arg(long, help_heading = "Free walk (mode balanced)")]
    pub params: Option<PathBuf>,
    /// Ground: `rubber` (Shore-A 80 sole) or `scone` (E = 2e6) [default: rubber].
    #[arg(long, help_heading = "Free walk (mode balanced)")]
    pub ground: Option<String>,
    /// Ground slope, degrees (+ uphill).
    #[arg(
        long,
        allow_hyphen_values = true,
        help_heading = "Free walk (mode balanced)"
    )]
    pub slope_deg: Option<f64>,
    /// Joint-angle sensor noise, degrees RMS.
    #[arg(
        long,
        allow_hyphen_values = true,
        help_heading = "Free walk (mode balanced)"
    )]
    pub noise_deg: Option<f64>,
    /// The plant's joint stops: the leg joints limited to the robot's ranges (as the MJCF).
    #[arg(long, help_heading = "Free walk (mode balanced)")]
    pub joint_stops: bool,
    /// The controller's state: `oracle` (the plant's true state) or `sensors` (estimated
    /// from joint encoders, the trunk IMU and the sole force sensors alone) [default: oracle].
    #[arg(long, help_heading = "Free walk (mode balanced)")]
    pub estimator: Option<String>,
    /// With `--estimator sensors`: the sensors' delay, ms [default: 0].
    #[arg(long, help_heading = "Free walk (mode balanced)")]
    pub sensor_delay_ms: Option<f64>,
    /// Torque limit per joint, N·m: one value, six (hip, knee, ankle right, then left),
    /// `motor` (the peak of --motor) or `envelope` (its torque–speed line at each step's
    /// rates) [default: the robot file's torque_limits_nm, else the --params file's, else 100]
    #[arg(long, help_heading = "Free walk (mode balanced)")]
    pub torque_limit_nm: Option<String>,
    /// Motor (fixtures/motors.json) the walk is checked against [default: the one `sizing`
    /// chooses for the default robot, DM-J10010L-2EC (48 V)].
    #[arg(long, help_heading = "Free walk (mode balanced)")]
    pub motor: Option<String>,
    /// The hips' motor, where it differs from --motor (its peak, envelope and ratings).
    #[arg(long, help_heading = "Free walk (mode balanced)")]
    pub motor_hip: Option<String>,
    /// The knees' motor, where it differs from --motor.
    #[arg(long, help_heading = "Free walk (mode balanced)")]
    pub motor_knee: Option<String>,
    /// The ankles' motor, where it differs from --motor.
    #[arg(long, help_heading = "Free walk (mode balanced)")]
    pub motor_ankle: Option<String>,
    /// Track this planned stride (a stride_plan.json) instead of the parameters' own.
    #[arg(long, help_heading = "Free walk (mode balanced)")]
    pub plan: Option<PathBuf>,
    /// First plan the periodic stride closest to the human that the robot allows (1–3 s).
    #[arg(long, help_heading = "Free walk (mode balanced)")]
    pub plan_stride: bool,
    /// A --params file's plan made for another robot is planned afresh (default: refused).
    #[arg(long, help_heading = "Free walk (mode balanced)")]
    pub replan: bool,
    /// With a plan: share (0–1) of the planned sphere forces in the computed torque.
    #[arg(long, help_heading = "Free walk (mode balanced)")]
    pub planned_force_share: Option<f64>,
    /// Allocate torques and contact forces by the whole-body QP.
    #[arg(long, help_heading = "Free walk (mode balanced)")]
    pub whole_body_qp: bool,
    /// Whole-body QP: bound each torque's change to this many N·m per millisecond.
    #[arg(long, help_heading = "Free walk (mode balanced)")]
    pub qp_torque_rate: Option<f64>,
    /// Bound each torque's change to this many N·m per millisecond, in computed torque and
    /// (unless --qp-torque-rate) the whole-body QP [default: the --params file's]
    #[arg(long, help_heading = "Free walk (mode balanced)")]
    pub torque_rate_nm_per_ms: Option<f64>,
    /// Step-timing adaptation: `GAIN_PER_M[:MAX_RATE[:DEADBAND_M]]` (the clock runs at
    /// 1 + GAIN·max(|DCM error| − DEADBAND, 0), at most MAX_RATE, over the swing; defaults 2, 0.1)
    /// [default: the --params file's, else none]
    #[arg(long, help_heading = "Free walk (mode balanced)")]
    pub step_timing: Option<String>,
    /// The unloaded stance: `LOAD_N[:MIN_S]` — with the stance foot's load below LOAD_N for
    /// MIN_S (default 0), the stance hip is tracked and the trunk pitch left free
    /// (computed torque) [default: the --params file's, else none]
    #[arg(long, help_heading = "Free walk (mode balanced)")]
    pub flight: Option<String>,
    /// Fade the reshaping of these joint kinds over the swing: `hip,knee,ankle` (any) or `none`.
    #[arg(long, help_heading = "Free walk (mode balanced)")]
    pub shape_swing_fade: Option<String>,
    /// Re-tune the balance parameters with the swarm first (≈ 2 min).
    #[arg(long, help_heading = "Free walk (mode balanced)")]
    pub tune: bool,
    /// With --tune: also judge every particle on ±2° slopes and trunk mass ±20 %.
    #[arg(long, help_heading = "Free walk (mode balanced)")]
    pub tune_robust: bool,
    /// With --tune: swarm size [default: 32].
    #[arg(long, help_heading = "Free walk (mode balanced)")]
    pub tune_particles: Option<usize>,
    /// With --tune: swarm iterations [default: 30].
    #[arg(long, help_heading = "Free walk (mode balanced)")]
    pub tune_iterations: Option<usize>,
    /// With --tune: keep the 12 reshaping coefficients as given.
    #[arg(long, help_heading = "Free walk (mode balanced)")]
    pub tune_keep_shape: bool,
    /// With --tune: cost weights `name=value,…` (fall, speed, effort, limit, stride_time,
    /// pitch, worst_joint, stride_length).
    #[arg(long, help_heading = "Free walk (mode balanced)")]
    pub tune_weights: Option<String>,
    /// With --tune: the rollout window, s [default: 6].
    #[arg(long, help_heading = "Free walk (mode balanced)")]
    pub tune_window_s: Option<f64>,
    /// With --tune: start the other particles within ± this share of each parameter's range
    /// around the start set, in (0, 1] [default: over the whole bounds].
    #[arg(long, help_heading = "Free walk (mode balanced)")]
    pub tune_init_spread: Option<f64>,
    /// Find the largest survived 0.1 s pushes at mid-stance, both ways.
    #[arg(long, help_heading = "Free walk (mode balanced)")]
    pub push_test: bool,
    /// A push on the trunk COM, `FORCE_N@START_S[:DURATION_S]` (+ forward; duration 0.1 s
    /// by default); repeatable, at most 8.
    #[arg(
        long,
        allow_hyphen_values = true,
        help_heading = "Free walk (mode balanced)"
    )]
    pub push: Vec<String>,
    /// Pushes of --push-ns at this many moments spread over one stride, both ways (issue
    /// 22's protocol: from 4 s, 0.1 s each, survived = no fall within 4 s): the share survived.
    #[arg(long, help_heading = "Free walk (mode balanced)")]
    pub push_random: Option<usize>,
    /// With --push-random: each push's impulse, N·s.
    #[arg(long, help_heading = "Free walk (mode balanced)")]
    pub push_ns: Option<f64>,
    /// Repeat the push test at this many successive right mid-stances (1–50).
    #[arg(long, help_heading = "Free walk (mode balanced)")]
    pub push_scan: Option<usize>,
    /// Walk the eight robustness cases and print their table.
    #[arg(long, help_heading = "Free walk (mode balanced)")]
    pub robustness: bool,
}

/// `--shape-swing-fade`: joint kinds (hip, knee, ankle) separated by commas, or `none`.
fn parse_swing_fade(list: &str) -> Result<SwingFade> {
    let mut f = SwingFade::default();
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

/// `--step-timing GAIN_PER_M[:MAX_RATE[:DEADBAND_M]]`.
fn parse_step_timing(text: &str) -> Result<biped_sim::balance::params::StepTiming> {
    let parts: Vec<&str> = text.split(':').map(str::trim).collect();
    let num = |i: usize, default: f64| -> Result<f64> {
        match parts.get(i) {
            None => Ok(default),
            Some(s) => s.parse::<f64>().map_err(|_| {
                bad(format!(
                    "--step-timing {text:?}: {s:?} is not a number; expected GAIN_PER_M[:MAX_RATE[:DEADBAND_M]], e.g. 8:2:0.1"
                ))
            }),
        }
    };
    if parts.len() > 3 || parts[0].is_empty() {
        return Err(bad(format!(
            "--step-timing {text:?}: expected GAIN_PER_M[:MAX_RATE[:DEADBAND_M]], e.g. 8:2:0.1"
        )));
    }
    Ok(biped_sim::balance::params::StepTiming {
        gain_per_m: num(0, 0.0)?,
        max_rate: num(1, 2.0)?,
        deadband_m: num(2, 0.1)?,
    })
}

/// `--flight LOAD_N[:MIN_S]`.
fn parse_flight(text: &str) -> Result<biped_sim::balance::flight::Flight> {
    let usage = "expected LOAD_N[:MIN_S], e.g. 10 or 10:0.02";
    let parts: Vec<&str> = text.split(':').map(str::trim).collect();
    if parts.len() > 2 || parts[0].is_empty() {
        return Err(bad(format!("--flight {text:?}: {usage}")));
    }
    let num = |i: usize| -> Result<f64> {
        match parts.get(i) {
            None => Ok(0.0),
            Some(s) => s
                .parse::<f64>()
                .map_err(|_| bad(format!("--flight {text:?}: {s:?} is not a number; {usage}"))),
        }
    };
    Ok(biped_sim::balance::flight::Flight {
        load_n: num(0)?,
        min_s: num(1)?,
    })
}

/// `--tune-weights name=value,…`.
fn parse_weights(list: &str) -> Result<std::collections::BTreeMap<String, f64>> {
    let mut m = std::collections::BTreeMap::new();
    for item in list.split(',').map(str::trim) {
        let parsed = item
            .split_once('=')
            .and_then(|(k, v)| Some((k.trim(), v.trim().parse::<f64>().ok()?)));
        let Some((key, value)) = parsed else {
            return Err(bad(format!(
                "--tune-weights {list:?}: {item:?} is not name=number"
            )));
        };
        m.insert(key.to_string(), value);
    }
    Ok(m)
}

/// `--push FORCE_N@START_S[:DURATION_S]`.
fn parse_push(text: &str) -> Result<PushSpec> {
    let wrong = || {
        bad(format!(
            "--push {text:?}: expected FORCE_N@START_S[:DURATION_S], e.g. 150@5.2 or -200@6:0.2"
        ))
    };
    let (f, rest) = text.split_once('@').ok_or_else(wrong)?;
    let (t, d) = match rest.split_once(':') {
        Some((t, d)) => (t, Some(d)),
        None => (rest, None),
    };
    let num = |x: &str| x.trim().parse::<f64>().map_err(|_| wrong());
    Ok(PushSpec {
        force_n: num(f)?,
        start_s: num(t)?,
        duration_s: d.map(num).transpose()?.unwrap_or(0.1),
    })
}

/// `--torque-limit-nm`: one value, six, `motor` or `envelope`.
fn parse_limits(text: &str) -> Result<TorqueLimitChoice> {
    match text {
        "motor" => Ok(TorqueLimitChoice::Motor),
        "envelope" => Ok(TorqueLimitChoice::Envelope),
        list => {
            let v = cli::parse_list(list, "--torque-limit-nm")?;
            match v.len() {
                1 => Ok(TorqueLimitChoice::Values([v[0]; 6])),
                6 => Ok(TorqueLimitChoice::Values(std::array::from_fn(|i| v[i]))),
                n => Err(bad(format!(
                    "--torque-limit-nm: expected 1 or 6 values (N·m), `motor` or `envelope`, got {n}"
                ))),
            }
        }
    }
}

fn mode_of(name: &str) -> Result<WalkMode> {
    match name {
        "balanced" => Ok(WalkMode::Balanced),
        "report" => Ok(WalkMode::Report),
        "supported" => Ok(WalkMode::Supported),
        m => Err(bad(format!(
            "--mode {m:?}: expected `balanced` (the free walk, default), `report` or `supported`"
        ))),
    }
}

impl Args {
    /// The walk request of these flags (not yet validated: [`request_error`] names the flag).
    pub fn to_request(&self) -> Result<WalkRequest> {
        let mut r = WalkRequest {
            mode: self
                .mode
                .as_deref()
                .map(mode_of)
                .transpose()?
                .unwrap_or_default(),
            pso: self.pso.clone(),
            update: self.update.clone(),
            derivative: self.derivative.clone(),
            window_ms: self.window_ms,
            advance_ms: self.advance_ms,
            robot: self.robot.clone().map(RobotSource::File),
            params: self.params.clone(),
            ground: self.ground.clone(),
            slope_deg: self.slope_deg,
            noise_deg: self.noise_deg,
            joint_stops: self.joint_stops,
            estimator: self.estimator.clone(),
            sensor_delay_ms: self.sensor_delay_ms,
            torque_limit_nm: self
                .torque_limit_nm
                .as_deref()
                .map(parse_limits)
                .transpose()?,
            motor: self.motor.clone(),
            motor_hip: self.motor_hip.clone(),
            motor_knee: self.motor_knee.clone(),
            motor_ankle: self.motor_ankle.clone(),
            plan: self.plan.clone(),
            plan_stride: self.plan_stride,
            replan: self.replan,
            planned_force_share: self.planned_force_share,
            whole_body_qp: self.whole_body_qp,
            qp_torque_rate: self.qp_torque_rate,
            torque_rate_nm_per_ms: self.torque_rate_nm_per_ms,
            step_timing: self
                .step_timing
                .as_deref()
                .map(parse_step_timing)
                .transpose()?,
            flight: self.flight.as_deref().map(parse_flight).transpose()?,
            shape_swing_fade: self
                .shape_swing_fade
                .as_deref()
                .map(parse_swing_fade)
                .transpose()?,
            tune: self.tune,
            tune_robust: self.tune_robust,
            tune_particles: self.tune_particles,
            tune_iterations: self.tune_iterations,
            tune_keep_shape: self.tune_keep_shape,
            tune_weights: self
                .tune_weights
                .as_deref()
                .map(parse_weights)
                .transpose()?,
            tune_window_s: self.tune_window_s,
            tune_init_spread: self.tune_init_spread,
            push_test: self.push_test,
            push_scan: self.push_scan,
            push: if self.push.is_empty() {
                None
            } else {
                Some(
                    self.push
                        .iter()
                        .map(|p| parse_push(p))
                        .collect::<Result<_>>()?,
                )
            },
            push_random: self.push_random,
            push_ns: self.push_ns,
            ..WalkRequest::default()
        };
        if let Some(s) = self.seconds {
            r.seconds = s;
        }
        if let Some(s) = self.seed {
            r.seed = s;
        }
        if let Some(n) = self.record_every {
            r.record_every = n;
        }
        if self.robustness && r.mode != WalkMode::Balanced {
            return Err(bad(format!(
                "--robustness is a setting of the free walk (mode balanced), not of mode {}",
                r.mode.name()
            )));
        }
        Ok(r)
    }

    /// Flags given beside `--request` (which holds the whole walk): their names.
    pub fn walk_flags_given(&self) -> Vec<String> {
        let mut f = Vec::new();
        let mut given = |name: &str, g: bool| {
            if g {
                f.push(name.to_string());
            }
        };
        given("--mode", self.mode.is_some());
        given("--seconds", self.seconds.is_some());
        given("--seed", self.seed.is_some());
        given("--record-every", self.record_every.is_some());
        given("--print-request", self.print_request);
        if let Ok(r) = self.to_request() {
            for x in r
                .report_fields_given()
                .into_iter()
                .chain(r.free_fields_given())
            {
                given(&flag_name(x), true);
            }
        }
        given("--robustness", self.robustness);
        f
    }
}

/// The flag of a request field (`slope_deg` → `--slope-deg`).
fn flag_name(field: &str) -> String {
    format!("--{}", field.replace('_', "-"))
}

/// A field path of a request error as the CLI shows it: `slope_deg` → `--slope-deg`, and
/// every `` `field` `` quoted in the message likewise.
fn flagged(message: &str) -> String {
    let mut out = String::new();
    let mut parts = message.split('`');
    if let Some(first) = parts.next() {
        out.push_str(first);
    }
    for (i, p) in parts.enumerate() {
        if i % 2 == 0 && WalkRequest::FIELDS.contains(&p) {
            out.push_str(&flag_name(p));
        } else if i % 2 == 0 {
            out.push('`');
            out.push_str(p);
            out.push('`');
        } else {
            out.push_str(p);
        }
    }
    out
}

/// A library error of a request as one CLI line, exit 2: from flags, the field becomes its
/// flag; from a request file, the file and the field are named.
pub fn request_error(e: ScenarioError, file: Option<&std::path::Path>) -> anyhow::Error {
    match (e, file) {
        (ScenarioError::Spec { field, message, .. }, None) => {
            bad(format!("{} {}", flag_name(&field), flagged(&message)))
        }
        (ScenarioError::Spec { field, message, .. }, Some(f)) => {
            bad(format!("{}: {field}: {message}", f.display()))
        }
        (other, _) => bad(other),
    }
}
