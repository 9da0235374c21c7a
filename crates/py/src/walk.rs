//! The walking simulation (report ch. 4, biped-sim's `walk`): PD tracking (eq. 4.1) of the
//! scaled human joint trajectories with the twelve gains tuned online by the report's swarm
//! (Table 4.1, loss eq. 4.4), in one of biped-sim's [`Mode`]s. Returns a `WalkResult` with
//! the summary as a dict (the main fields of `cargo xtask walk --json`) and the recorded
//! series (biped-sim's `Recorder` columns) as numpy arrays.

use biped_pso::UpdateForm;
use biped_sim::{
    Derivative, JOINT_NAMES, Mode, Plant, PlantConfig, Recorder, Scheme, Target, WalkConfig,
    WalkOutcome, default_contact, walk as sim_walk,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::robot::Robot;
use crate::{IntoPy, to_numpy, value_error};

/// The modes by name; a new biped-sim mode is one more line here.
const MODES: &[Mode] = &[Mode::Report, Mode::Supported, Mode::Balanced];

fn pick<T: Copy>(name: &str, value: &str, options: &[(&str, T)]) -> PyResult<T> {
    options
        .iter()
        .find(|(n, _)| *n == value)
        .map(|(_, v)| *v)
        .ok_or_else(|| {
            let names: Vec<&str> = options.iter().map(|(n, _)| *n).collect();
            value_error(format!("{name}={value:?}: expected one of {names:?}"))
        })
}

/// The result of a walk.
#[pyclass(module = "biped", frozen)]
pub struct WalkResult {
    /// Summary dict.
    summary: Py<PyDict>,
    /// Series dict (name → array).
    series: Py<PyDict>,
    /// Gains per iteration: (iterations, particles, 12).
    gains: Py<PyAny>,
}

#[pymethods]
impl WalkResult {
    /// The summary: mode, pso, fell, fall_time_s, fall_reason, distance_m, mean_speed_mps,
    /// rms_deg / max_deg per joint, final_gains, steps, simulated_s, iterations, settings…
    #[getter]
    fn summary(&self, py: Python<'_>) -> Py<PyDict> {
        self.summary.clone_ref(py)
    }

    /// The recorded series: `time`, q (`x_UB` … `q_la`), q̇ (`…_dot`), references
    /// (`ref_…`), joint torques (`tau_hip_r_Nm` …), residuals, gains, GRF and CoP per foot.
    #[getter]
    fn series(&self, py: Python<'_>) -> Py<PyDict> {
        self.series.clone_ref(py)
    }

    /// Every particle's gains per swarm iteration, shape (iterations, particles, 12).
    #[getter]
    fn gains(&self, py: Python<'_>) -> Py<PyAny> {
        self.gains.clone_ref(py)
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        let s = self.summary.bind(py);
        let get = |k: &str| {
            s.get_item(k)
                .ok()
                .flatten()
                .map(|v| v.to_string())
                .unwrap_or_default()
        };
        format!(
            "WalkResult(mode={}, fell={}, distance_m={}, steps={})",
            get("mode"),
            get("fell"),
            get("distance_m"),
            get("steps")
        )
    }
}

fn per_joint<'py>(py: Python<'py>, v: [f64; 6], f: fn(f64) -> f64) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (n, x) in JOINT_NAMES.iter().zip(v) {
        d.set_item(*n, f(x))?;
    }
    Ok(d)
}

fn summary<'py>(
    py: Python<'py>,
    plant: &Plant,
    cfg: &WalkConfig,
    o: &WalkOutcome,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("mode", plant.config.mode.name())?;
    d.set_item("pso", cfg.scheme.name())?;
    d.set_item(
        "pso_update",
        match cfg.update {
            UpdateForm::Printed => "printed",
            UpdateForm::Standard => "standard",
        },
    )?;
    d.set_item("fell", o.fall.is_some())?;
    d.set_item("fall_time_s", o.fall.map(|f| f.0))?;
    d.set_item("fall_reason", o.fall.map(|f| f.1.describe()))?;
    d.set_item("distance_m", o.distance_m())?;
    d.set_item("mean_speed_mps", o.mean_speed_mps())?;
    d.set_item("reference_speed_mps", plant.target.reference().speed_mps())?;
    d.set_item(
        "rms_deg",
        per_joint(py, o.stats.rms_error_rad(), f64::to_degrees)?,
    )?;
    d.set_item(
        "max_deg",
        per_joint(py, o.stats.max_error_rad(), f64::to_degrees)?,
    )?;
    d.set_item(
        "rms_rate_degps",
        per_joint(py, o.stats.rms_rate_error_radps(), f64::to_degrees)?,
    )?;
    d.set_item(
        "torque_clipped_fraction",
        per_joint(py, o.stats.clipped_fraction(), |x| x)?,
    )?;
    d.set_item("diverged_particles", o.diverged_particles)?;
    d.set_item("fallen_rollouts", o.fallen_rollouts)?;
    d.set_item("live_divergences", o.live_divergences)?;
    d.set_item("divergence_notes", o.divergence_notes.clone())?;
    d.set_item("aborted", o.aborted)?;
    d.set_item("steps", o.steps)?;
    d.set_item("simulated_s", o.simulated_s())?;
    d.set_item("iterations", o.iterations.len())?;
    let g = PyDict::new(py);
    g.set_item("kp", o.final_gains.kp.to_vec())?;
    g.set_item("kd", o.final_gains.kd.to_vec())?;
    d.set_item("final_gains", g)?;
    d.set_item("best_cost", o.iterations.last().map(|i| i.best_cost))?;
    d.set_item("mean_loss", o.stats.mean_loss())?;
    if plant.config.mode == Mode::Supported {
        let (rms, peak) = (o.stats.rms_residual(), o.stats.peak_residual());
        let res = PyDict::new(py);
        for (k, v) in [("rms", rms), ("peak", peak)] {
            let e = PyDict::new(py);
            e.set_item("x_N", v[0])?;
            e.set_item("y_N", v[1])?;
            e.set_item("pitch_Nm", v[2])?;
            res.set_item(k, e)?;
        }
        d.set_item("residual", res)?;
    } else {
        d.set_item("residual", py.None())?;
    }
    let s = PyDict::new(py);
    s.set_item("dt_s", plant.dt())?;
    s.set_item("integrator", format!("{:?}", plant.config.method))?;
    s.set_item("derivative", plant.config.pd.derivative.name())?;
    s.set_item("torque_limit_nm", plant.config.pd.torque_limit_nm[0])?;
    s.set_item("loss_alpha", plant.config.loss.alpha)?;
    s.set_item("loss_beta", plant.config.loss.beta)?;
    s.set_item("particles", cfg.particles)?;
    s.set_item("iteration_budget", cfg.iterations)?;
    s.set_item("window_s", cfg.window_s)?;
    s.set_item("advance_s", cfg.advance_s)?;
    s.set_item("seed", cfg.seed)?;
    d.set_item("settings", s)?;
    Ok(d)
}

/// Runs the walking simulation for `seconds` of simulated time with the swarm seeded by
/// `seed`. `mode`: one of biped-sim's modes (`report`: free trunk as written; `supported`:
/// trunk on residual spring-dampers); `pso`: `online` (the report's) or `snapshot`;
/// `update`: `printed` (eq. 4.3) or `standard`; `derivative`: `fd` or `measured`; `robot`:
/// another robot (the embedded reference scaled to its height and mass, keeping cadence;
/// default: the default robot with the report's scaling, as the CLI). Records every
/// `record_every`-th 0.1 ms step; `params` (balanced mode): a tuned-parameter file such
/// as `fixtures/walk/balanced_qp.json`, replayed with its plan, QP settings and swing fade
/// as by the CLI's `--params` (default: the embedded committed set); `slope_deg`
/// (balanced mode): the ground's slope, degrees, + uphill, as `--slope-deg`. Same defaults as
/// `cargo xtask walk`.
#[pyfunction]
#[pyo3(signature = (*, mode = "report", seconds = 10.0, seed = 1, robot = None, pso = "online", update = "printed", derivative = "fd", window_ms = 2.0, advance_ms = 200.0, record_every = 10, params = None, slope_deg = 0.0))]
#[allow(clippy::too_many_arguments)]
fn walk(
    py: Python<'_>,
    mode: &str,
    seconds: f64,
    seed: u64,
    robot: Option<&Robot>,
    pso: &str,
    update: &str,
    derivative: &str,
    window_ms: f64,
    advance_ms: f64,
    record_every: u64,
    params: Option<std::path::PathBuf>,
    slope_deg: f64,
) -> PyResult<WalkResult> {
    let modes: Vec<(&str, Mode)> = MODES.iter().map(|m| (m.name(), *m)).collect();
    let mode = pick("mode", mode, &modes)?;
    if mode == Mode::Balanced {
        return walk_balanced(
            py,
            seconds,
            robot,
            record_every,
            params.as_deref(),
            slope_deg,
        );
    }
    if params.is_some() {
        return Err(value_error(
            "params: a tuned-parameter file is for mode=\"balanced\" only",
        ));
    }
    if slope_deg != 0.0 {
        return Err(value_error(
            "slope_deg: a sloped ground is for mode=\"balanced\" only",
        ));
    }
    let scheme = pick(
        "pso",
        pso,
        &[("online", Scheme::Online), ("snapshot", Scheme::Snapshot)],
    )?;
    let update = pick(
        "update",
        update,
        &[
            ("printed", UpdateForm::Printed),
            ("standard", UpdateForm::Standard),
        ],
    )?;
    let mut pc = PlantConfig::report(mode);
    pc.pd.derivative = pick(
        "derivative",
        derivative,
        &[
            ("fd", Derivative::FiniteDifference),
            ("measured", Derivative::Measured),
        ],
    )?;
    if record_every == 0 {
        return Err(value_error("record_every: must be >= 1"));
    }
    let cfg = WalkConfig {
        scheme,
        update,
        window_s: window_ms * 1e-3,
        advance_s: advance_ms * 1e-3,
        ..WalkConfig::report(seconds, seed)
    };
    cfg.validate(pc.dt_s).py()?;
    let plant = match robot {
        None => Plant::with_config(pc).py()?,
        Some(r) => {
            let scaling =
                biped_gait::Scaling::to_robot(&r.robot, biped_gait::TimeScaling::KeepCadence);
            let reference = biped_gait::ReferenceTrajectory::embedded(scaling).py()?;
            let target = Target::new(&r.model, reference, pc.sink_m).py()?;
            let contact = default_contact(&r.model).py()?;
            Plant::new(r.model.clone(), contact, target, pc).py()?
        }
    };
    let (out, table) = py
        .detach(|| -> Result<_, biped_sim::SimError> {
            let mut rec = Recorder::new(&plant.target, record_every);
            let out = sim_walk(&plant, &cfg, &mut rec)?;
            let table = rec.to_table("walk")?;
            Ok((out, table))
        })
        .py()?;
    let summary = summary(py, &plant, &cfg, &out)?;
    let series = crate::storage::table_to_dict(py, &table)?
        .get_item("columns")?
        .ok_or_else(|| value_error("walk: no series"))?
        .cast_into::<PyDict>()?;
    let its = out.iterations.len();
    let flat: Vec<f64> = out
        .iterations
        .iter()
        .flat_map(|i| i.positions.iter().copied())
        .collect();
    let per = flat.len().checked_div(its).unwrap_or(0) / 12;
    let gains = to_numpy(py, flat, &[its, per, 12])?;
    Ok(WalkResult {
        summary: summary.unbind(),
        series: series.unbind(),
        gains: gains.unbind(),
    })
}

/// The free walk (issue 10, `biped_sim::balance`) with the committed parameters, or with
/// the tuned-parameter file `params` (its plan, QP settings and swing fade as the CLI's
/// `--params`): same summary as `cargo xtask walk --mode balanced --json`, series as numpy
/// arrays.
fn walk_balanced(
    py: Python<'_>,
    seconds: f64,
    robot: Option<&Robot>,
    record_every: u64,
    params: Option<&std::path::Path>,
    slope_deg: f64,
) -> PyResult<WalkResult> {
    use biped_sim::balance::{
        BalanceRecorder, BalanceSettings, GroundChoice, RunOptions, balanced_walker,
        committed_params, read_tuned, run_balanced, summary_json, tuned_walker,
    };
    if !(seconds.is_finite() && seconds > 0.0 && seconds <= 3600.0) {
        return Err(value_error(format!(
            "seconds={seconds}: must be in (0, 3600]"
        )));
    }
    if record_every == 0 {
        return Err(value_error("record_every: must be >= 1"));
    }
    // The CLI's bound (`--slope-deg`).
    if !(slope_deg.is_finite() && slope_deg.abs() <= 20.0) {
        return Err(value_error(format!(
            "slope_deg={slope_deg}: must be within ±20 (degrees, + uphill)"
        )));
    }
    let slope = slope_deg.to_radians();
    let default_robot;
    let (r, name) = match robot {
        Some(r) => (&r.robot, r.robot.name.clone()),
        None => {
            default_robot = biped_model::Robot::default_robot().py()?;
            (&default_robot, default_robot.name.clone())
        }
    };
    let (w, source) = match params {
        Some(path) => {
            let f = read_tuned(path).py()?;
            let dir = path.parent().unwrap_or(std::path::Path::new("."));
            let w = tuned_walker(
                r,
                GroundChoice::RubberSole,
                slope,
                &f,
                dir,
                BalanceSettings::for_robot(r),
            )
            .py()?;
            (w, path.display().to_string())
        }
        None => {
            let (p, _) = committed_params().py()?;
            let w = balanced_walker(
                r,
                GroundChoice::RubberSole,
                slope,
                p,
                BalanceSettings::for_robot(r),
            )
            .py()?;
            (w, "fixtures/walk/balanced.json (embedded)".to_string())
        }
    };
    let (run, table, wall) = py
        .detach(|| -> Result<_, biped_sim::SimError> {
            let start = w.initial_state(0.2);
            let mut rec = BalanceRecorder::new(record_every, &start);
            let t0 = std::time::Instant::now();
            let run = run_balanced(&w, &start, &RunOptions::plain(seconds), &mut rec);
            let wall = t0.elapsed().as_secs_f64();
            Ok((run, rec.to_table("walk balanced")?, wall))
        })
        .py()?;
    let v = summary_json(&w, &run, None, &name, &source, wall);
    let summary = crate::json_to_py(py, &v)?.cast_into::<PyDict>()?;
    let series = crate::storage::table_to_dict(py, &table)?
        .get_item("columns")?
        .ok_or_else(|| value_error("walk: no series"))?
        .cast_into::<PyDict>()?;
    let gains = to_numpy(py, Vec::new(), &[0, 0, 12])?;
    Ok(WalkResult {
        summary: summary.unbind(),
        series: series.unbind(),
        gains: gains.unbind(),
    })
}

/// Names of the walk modes biped-sim offers.
#[pyfunction]
fn walk_modes() -> Vec<&'static str> {
    MODES.iter().map(|m| m.name()).collect()
}

/// Adds the function and class to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<WalkResult>()?;
    m.add_function(wrap_pyfunction!(walk, m)?)?;
    m.add_function(wrap_pyfunction!(walk_modes, m)?)?;
    Ok(())
}
