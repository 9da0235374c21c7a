//! `biped.walk(**request)`: a walk request (`biped_scenario::walk::WalkRequest`, issue 24)
//! built from keywords, run by the same builder and run as `cargo xtask walk` — the free walk
//! (issue 10, the default) or the report's PD + PSO experiment (report ch. 4, eq. 4.1–4.4).
//! Returns a `WalkResult`: the summary dict (the CLI's JSON), the recorded series as numpy
//! arrays and, for the report's modes, every particle's gains per iteration.

use biped_scenario::ScenarioError;
use biped_scenario::walk::{RobotSource, Silent, WalkRequest, Walked};
use biped_sim::Mode;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::robot::Robot;
use crate::{to_numpy, value_error};

/// The modes by name; a new biped-sim mode is one more line here.
const MODES: &[Mode] = &[Mode::Report, Mode::Supported, Mode::Balanced];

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

/// The request of `walk()`'s keywords: every keyword not `None` is a field of
/// `biped_scenario::walk::WalkRequest` (unknown names refused by the request's own
/// `deny_unknown_fields`, naming the field); `robot` may be a `Robot` (inline) or a path;
/// `request` a dict or a path to a request file, then no other keyword may be given.
fn request_of(
    py: Python<'_>,
    robot: Option<&Bound<'_, PyAny>>,
    request: Option<&Bound<'_, PyAny>>,
    fields: &Bound<'_, PyDict>,
) -> PyResult<WalkRequest> {
    let json = py.import("json")?;
    let text: String = match request {
        Some(r) => {
            if fields.len() > 0 || robot.is_some() {
                return Err(value_error(
                    "request: the request holds the whole walk; give no other keyword beside it",
                ));
            }
            if let Ok(d) = r.cast::<PyDict>() {
                json.call_method1("dumps", (d,))?.extract()?
            } else {
                let path: std::path::PathBuf = r.extract().map_err(|_| {
                    PyTypeError::new_err(format!(
                        "request: expected a dict or a path, got {}",
                        crate::args::type_name(r)
                    ))
                })?;
                crate::args::readable_file(&path, "request")?;
                std::fs::read_to_string(&path)
                    .map_err(|e| crate::args::io_error("request", &path, &e))?
            }
        }
        None => json.call_method1("dumps", (fields,))?.extract()?,
    };
    let mut req: WalkRequest = serde_json::from_str(&text).map_err(|e| {
        // Name the argument: the first field that fails on its own (serde's type errors
        // name no field; an unknown field is named by serde itself).
        let all: serde_json::Value = serde_json::from_str(&text).unwrap_or_default();
        let culprit = all.as_object().and_then(|m| {
            m.iter().find_map(|(k, v)| {
                let one = serde_json::json!({ k.as_str(): v });
                serde_json::from_value::<WalkRequest>(one)
                    .err()
                    .map(|e1| format!("{k}={v}: {e1}"))
            })
        });
        value_error(culprit.unwrap_or_else(|| format!("walk(): {e}")))
    })?;
    if let Some(r) = robot {
        req.robot = Some(match r.cast::<Robot>() {
            Ok(rob) => RobotSource::Inline(Box::new(rob.borrow().robot.clone())),
            Err(_) => {
                let path: std::path::PathBuf = r.extract().map_err(|_| {
                    PyTypeError::new_err(format!(
                        "robot: expected a biped.Robot or a path, got {}",
                        crate::args::type_name(r)
                    ))
                })?;
                crate::args::readable_file(&path, "robot")?;
                RobotSource::File(path)
            }
        });
    }
    for (name, path) in [("params", &req.params), ("plan", &req.plan)] {
        if let Some(p) = path {
            crate::args::readable_file(p, name)?;
        }
    }
    if let Some(RobotSource::File(p)) = &req.robot {
        crate::args::readable_file(p, "robot")?;
    }
    req.validate("walk()").map_err(request_error)?;
    Ok(req)
}

/// A request error as Python's `ValueError`: `field: message` (the keyword named).
fn request_error(e: ScenarioError) -> PyErr {
    match e {
        ScenarioError::Spec { field, message, .. } => value_error(format!("{field}: {message}")),
        other => crate::to_py_err(&other),
    }
}

/// Runs the walking simulation of a request (module header) — the same request, builder
/// and run as `cargo xtask walk` and its `--request FILE`, so the summary is the CLI's JSON
/// to the last digit (wall time aside). Every keyword is a request field
/// (docs/walking.md); `None` means the request's default: `mode` `"balanced"` (the free
/// robot walks on its own; `"report"` / `"supported"`: the report's PD + PSO experiment),
/// `seconds` 10, `seed` 1 (the swarm's and the sensor noise's seed: a replay of a committed
/// set without noise or tuning does not draw a random number), `record_every` 10 (series
/// only), `params` the committed set, `slope_deg` 0; `pso`, `update`, `derivative`,
/// `window_ms`, `advance_ms` belong to the report's modes, `params`, `slope_deg` and the
/// `**fields` (`noise_deg`, `torque_limit_nm`, `motor`, `whole_body_qp`, `push_test`, …) to
/// the free walk; a field of the other mode is a `ValueError` naming it. `robot`: a
/// `biped.Robot` or a robot file; `request`: a dict (as `walk --print-request` writes) or
/// the path of a request file, alone.
#[pyfunction]
#[pyo3(signature = (*, mode = None, seconds = None, seed = None, robot = None, pso = None, update = None, derivative = None, window_ms = None, advance_ms = None, record_every = None, params = None, slope_deg = None, request = None, **fields))]
#[allow(clippy::too_many_arguments)]
fn walk(
    py: Python<'_>,
    mode: Option<Bound<'_, PyAny>>,
    seconds: Option<Bound<'_, PyAny>>,
    seed: Option<Bound<'_, PyAny>>,
    robot: Option<Bound<'_, PyAny>>,
    pso: Option<Bound<'_, PyAny>>,
    update: Option<Bound<'_, PyAny>>,
    derivative: Option<Bound<'_, PyAny>>,
    window_ms: Option<Bound<'_, PyAny>>,
    advance_ms: Option<Bound<'_, PyAny>>,
    record_every: Option<Bound<'_, PyAny>>,
    params: Option<Bound<'_, PyAny>>,
    slope_deg: Option<Bound<'_, PyAny>>,
    request: Option<Bound<'_, PyAny>>,
    fields: Option<Bound<'_, PyDict>>,
) -> PyResult<WalkResult> {
    let all = PyDict::new(py);
    if let Some(f) = &fields {
        for (k, v) in f.iter() {
            all.set_item(k, v)?;
        }
    }
    for (name, v) in [
        ("mode", mode),
        ("seconds", seconds),
        ("seed", seed),
        ("pso", pso),
        ("update", update),
        ("derivative", derivative),
        ("window_ms", window_ms),
        ("advance_ms", advance_ms),
        ("record_every", record_every),
        ("slope_deg", slope_deg),
    ] {
        if let Some(v) = v {
            all.set_item(name, v)?;
        }
    }
    if let Some(p) = params {
        let path: std::path::PathBuf = p.extract().map_err(|_| {
            PyTypeError::new_err(format!(
                "params: expected a path, got {}",
                crate::args::type_name(&p)
            ))
        })?;
        all.set_item("params", path.display().to_string())?;
    }
    if let Some(m) = all.get_item("mode")?
        && let Ok(m) = m.extract::<String>()
        && !["balanced", "report", "supported"].contains(&m.as_str())
    {
        return Err(value_error(format!(
            "mode={m:?}: expected one of [\"balanced\", \"report\", \"supported\"]"
        )));
    }
    for name in ["seed", "record_every"] {
        if let Some(v) = all.get_item(name)? {
            crate::args::uint(&v, name)?;
        }
    }
    for name in ["seconds", "slope_deg", "window_ms", "advance_ms"] {
        if let Some(v) = all.get_item(name)?
            && let Ok(x) = v.extract::<f64>()
        {
            crate::args::finite(name, x)?;
        }
    }
    let req = request_of(py, robot.as_ref(), request.as_ref(), &all)?;
    let walked = py
        .detach(|| biped_scenario::walk::walk(&req, true, &mut Silent))
        .map_err(request_error)?;
    let summary = crate::json_to_py(py, &walked.summary())?.cast_into::<PyDict>()?;
    let (table, gains) = match &walked {
        Walked::Free(f) => (f.table.clone(), to_numpy(py, Vec::new(), &[0, 0, 12])?),
        Walked::Report(r) => {
            let its = r.out.iterations.len();
            let flat: Vec<f64> = r
                .out
                .iterations
                .iter()
                .flat_map(|i| i.positions.iter().copied())
                .collect();
            let per = flat.len().checked_div(its).unwrap_or(0) / 12;
            (Some(r.table.clone()), to_numpy(py, flat, &[its, per, 12])?)
        }
    };
    let series = match table {
        Some(t) => crate::storage::table_to_dict(py, &t)?
            .get_item("columns")?
            .ok_or_else(|| value_error("walk: no series"))?
            .cast_into::<PyDict>()?,
        None => PyDict::new(py),
    };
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
