//! Particle swarm bindings (report §4.1, eq. 4.2–4.3; biped-pso): `minimize` drives
//! biped-pso's ask–tell [`Swarm`] with a Python cost that takes the whole swarm as an
//! (m × d) array and returns m costs (pyswarms' batch convention), or runs a built-in test
//! function through biped-pso's rayon `minimize` without the GIL; `test_function` evaluates
//! a built-in function on an (m × d) array in parallel.

use biped_pso::{Bounds, Config, Outcome, Swarm, TestFunction, UpdateForm, Variant};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use rayon::prelude::*;

use crate::{IntoPy, to_numpy, value_error};

/// Bounds from `(lo, hi)`: two arrays of d values (shape (2, d)).
fn bounds_from(obj: &Bound<'_, PyAny>) -> PyResult<Bounds> {
    let a = crate::array(obj, "bounds")?;
    match a.shape.as_slice() {
        [2, d] => {
            let (lo, hi) = a.data.split_at(*d);
            Bounds::new(lo.to_vec(), hi.to_vec()).py()
        }
        s => Err(value_error(format!(
            "bounds: expected (lo, hi), two arrays of d values, i.e. shape (2, d), got shape {s:?}"
        ))),
    }
}

/// The most values in one swarm's positions (particles × dimensions): 10⁷, 80 MB per copy
/// (positions, velocities and personal bests are each one); larger asks are refused rather
/// than left to fail allocating.
const MAX_SWARM_VALUES: usize = 10_000_000;

/// Checks that `particles` × `dim` stays within [`MAX_SWARM_VALUES`].
fn swarm_size(particles: usize, dim: usize) -> PyResult<()> {
    match particles.checked_mul(dim) {
        Some(n) if n <= MAX_SWARM_VALUES => Ok(()),
        _ => Err(value_error(format!(
            "particles={particles}, dim={dim}: the swarm would hold particles x dim values, at \
             most {MAX_SWARM_VALUES} are allowed"
        ))),
    }
}

/// What a run reports (biped-pso's `Outcome` fields), from an `Outcome` or a finished swarm.
struct Summary {
    best_x: Vec<f64>,
    best_cost: f64,
    iterations: usize,
    evaluations: usize,
    nonfinite_costs: usize,
    boundary_hits: usize,
    restarts: usize,
    stop_reason: String,
    history: biped_pso::History,
}

impl Summary {
    fn from_outcome(o: Outcome) -> Self {
        Summary {
            best_x: o.best_x,
            best_cost: o.best_cost,
            iterations: o.iterations,
            evaluations: o.evaluations,
            nonfinite_costs: o.nonfinite_costs,
            boundary_hits: o.boundary_hits,
            restarts: o.restarts,
            stop_reason: o.stop_reason.to_string(),
            history: o.history,
        }
    }

    fn from_swarm(s: &mut Swarm, reason: biped_pso::StopReason) -> Self {
        Summary {
            best_x: s.best_position().to_vec(),
            best_cost: s.best_cost(),
            iterations: s.iteration(),
            evaluations: s.evaluations(),
            nonfinite_costs: s.nonfinite_costs(),
            boundary_hits: s.boundary_hits(),
            restarts: s.restarts(),
            stop_reason: reason.to_string(),
            history: s.take_history(),
        }
    }
}

fn outcome<'py>(py: Python<'py>, o: Summary) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("best_x", to_numpy(py, o.best_x.clone(), &[o.best_x.len()])?)?;
    d.set_item("best_cost", o.best_cost)?;
    d.set_item("iterations", o.iterations)?;
    d.set_item("evaluations", o.evaluations)?;
    d.set_item("nonfinite_costs", o.nonfinite_costs)?;
    d.set_item("boundary_hits", o.boundary_hits)?;
    d.set_item("restarts", o.restarts)?;
    d.set_item("stop_reason", o.stop_reason)?;
    let h = PyDict::new(py);
    let recs = &o.history.records;
    let col = |f: fn(&biped_pso::IterationRecord) -> f64| recs.iter().map(f).collect::<Vec<_>>();
    h.set_item(
        "best_cost",
        to_numpy(py, col(|r| r.best_cost), &[recs.len()])?,
    )?;
    h.set_item(
        "mean_cost",
        to_numpy(py, col(|r| r.mean_cost), &[recs.len()])?,
    )?;
    h.set_item(
        "iteration_best_cost",
        to_numpy(py, col(|r| r.iteration_best_cost), &[recs.len()])?,
    )?;
    d.set_item("history", h)?;
    Ok(d)
}

fn config(
    variant: &str,
    particles: Option<usize>,
    iters: Option<usize>,
    seed: u64,
    update: Option<&str>,
    target_cost: Option<f64>,
) -> PyResult<Config> {
    let v: Variant = variant.parse().py()?;
    let mut cfg = v.config().with_seed(seed);
    if let Some(m) = particles {
        cfg.particles = m;
    }
    if let Some(n) = iters {
        cfg.max_iters = n;
    }
    if let Some(u) = update {
        cfg.update = match u {
            "printed" => UpdateForm::Printed,
            "standard" => UpdateForm::Standard,
            other => {
                return Err(value_error(format!(
                    "update={other:?}: expected \"printed\" or \"standard\""
                )));
            }
        };
    }
    cfg.target_cost = target_cost;
    cfg.validate().py()?;
    Ok(cfg)
}

/// Minimises `f` over the box `bounds` = (lo, hi) with the particle swarm preset `variant`
/// (report, kennedy-eberhart, shi-eberhart, constriction, spso2011, … as biped-pso names
/// them). `f` is either a callable taking an (m × d) array of positions and returning m
/// costs (non-finite costs count as worst), or the name of a built-in test function
/// (sphere, rosenbrock, rastrigin, ackley, himmelblau, styblinski-tang), which runs in
/// parallel without the GIL; for a name, `bounds` defaults to the function's usual box in
/// `dim` dimensions. Returns {best_x, best_cost, iterations, evaluations, nonfinite_costs,
/// boundary_hits, stop_reason, history: {best_cost, mean_cost, iteration_best_cost}}; the
/// same seed gives the same result as `cargo xtask pso-bench --json`.
#[pyfunction]
#[pyo3(signature = (f, bounds = None, *, dim = None, variant = "constriction", particles = None, iters = None, seed = 0, update = None, target_cost = None))]
#[allow(clippy::too_many_arguments)]
fn minimize<'py>(
    py: Python<'py>,
    f: &Bound<'py, PyAny>,
    bounds: Option<&Bound<'py, PyAny>>,
    #[pyo3(from_py_with = crate::args::dim)] dim: Option<usize>,
    variant: &str,
    #[pyo3(from_py_with = crate::args::particles)] particles: Option<usize>,
    #[pyo3(from_py_with = crate::args::iters)] iters: Option<usize>,
    #[pyo3(from_py_with = crate::args::seed)] seed: u64,
    update: Option<&str>,
    target_cost: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    if let Some(c) = target_cost {
        crate::args::finite("target_cost", c)?;
    }
    let cfg = config(variant, particles, iters, seed, update, target_cost)?;
    if let Ok(name) = f.cast::<PyString>() {
        let tf: TestFunction = name.extract::<String>()?.parse().py()?;
        let b = match (bounds, dim) {
            (Some(b), _) => bounds_from(b)?,
            (None, Some(d)) => {
                swarm_size(cfg.particles, d)?;
                tf.bounds(d).py()?
            }
            (None, None) => {
                return Err(value_error(
                    "bounds or dim: a built-in function needs bounds=(lo, hi) or dim=d",
                ));
            }
        };
        tf.check_dim(b.dim()).py()?;
        swarm_size(cfg.particles, b.dim())?;
        let out = py
            .detach(|| biped_pso::minimize(|x| tf.eval(x), b, cfg))
            .py()?;
        return outcome(py, Summary::from_outcome(out));
    }
    if !f.is_callable() {
        return Err(value_error(format!(
            "f: expected a callable f(X) -> costs or the name of a test function, got {}",
            f.get_type().name()?
        )));
    }
    let b =
        bounds_from(bounds.ok_or_else(|| {
            value_error("bounds: required for a Python cost function, as (lo, hi)")
        })?)?;
    let d = b.dim();
    swarm_size(cfg.particles, d)?;
    let mut swarm = Swarm::new(b, cfg).py()?;
    let m = swarm.config().particles;
    let reason = loop {
        if let Some(r) = swarm.stop_reason() {
            break r;
        }
        let x = to_numpy(py, swarm.ask().as_flat().to_vec(), &[m, d])?;
        let ret = f.call1((x,))?;
        // Real numbers only (a complex cost is refused, not cut to its real part); NaN and
        // infinities are allowed and count as the worst cost.
        let costs = crate::real_array(&ret, "f(X)").map_err(|e| {
            value_error(format!(
                "f: must return {m} costs as real numbers ({})",
                e.value(py)
            ))
        })?;
        if costs.shape != [m] {
            return Err(value_error(format!(
                "f: must return an array of shape ({m},) (one cost per particle), got shape {:?}",
                costs.shape
            )));
        }
        if let Some(r) = swarm.tell(&costs.data).py()? {
            break r;
        }
    };
    outcome(py, Summary::from_swarm(&mut swarm, reason))
}

/// Evaluates the built-in test function `name` on every row of `X` (m × d), in parallel
/// without the GIL; returns m costs.
#[pyfunction]
#[pyo3(name = "test_function")]
#[allow(non_snake_case)]
fn test_function_eval<'py>(
    py: Python<'py>,
    name: &str,
    X: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let tf: TestFunction = name.parse().py()?;
    let a = crate::array(X, "X")?;
    let (m, d) = match a.shape.as_slice() {
        [m, d] if *d > 0 => (*m, *d),
        s => {
            return Err(value_error(format!(
                "X: expected shape (m, d), one position per row, got shape {s:?}"
            )));
        }
    };
    tf.check_dim(d).py()?;
    let data = a.data;
    let out: Vec<f64> = py.detach(|| data.par_chunks(d).map(|x| tf.eval(x)).collect());
    to_numpy(py, out, &[m])
}

/// Names of the built-in test functions and of the swarm presets.
#[pyfunction]
fn pso_names() -> (Vec<&'static str>, Vec<&'static str>) {
    (
        TestFunction::ALL.iter().map(|f| f.name()).collect(),
        Variant::ALL.iter().map(|v| v.name()).collect(),
    )
}

/// Adds the functions to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(minimize, m)?)?;
    m.add_function(wrap_pyfunction!(test_function_eval, m)?)?;
    m.add_function(wrap_pyfunction!(pso_names, m)?)?;
    Ok(())
}
