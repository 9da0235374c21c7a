//! Planar dynamics bindings (report ch. 3, eq. 3.26 D(q) q̈ + C(q, q̇) q̇ + G(q) = Q):
//! `mass_matrix` D(q), `bias` (C q̇, G), `forward_dynamics` q̈ = D⁻¹(Q − C q̇ − G),
//! `inverse_dynamics` Q = D q̈ + C q̇ + G — each at one state (arrays of 9) or over a
//! trajectory (arrays of shape (n, 9)), the trajectory form in parallel without the GIL —
//! and `contact_forces`, the Hunt–Crossley sphere forces of eq. 3.28–3.29 (biped-contact).
//!
//! q is in the report's order (eq. 3.1): x_UB, y_UB, q_UB, q_rh, q_rk, q_ra, q_lh, q_lk,
//! q_la (m, rad); Q has the same order (N, N·m).

use biped_dyn::{Data, Model, NQ};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;

use crate::robot::{Robot, robot_or_default};
use crate::{IntoPy, to_numpy, value_error};

const Q_WHAT: &str = "q in the report's order x_UB, y_UB, q_UB, q_rh, q_rk, q_ra, q_lh, q_lk, q_la";

/// Rows of 9 from `obj` (one state or a trajectory); `None` gives zeros of `like` rows.
fn states(
    obj: Option<&Bound<'_, PyAny>>,
    name: &str,
    what: &str,
) -> PyResult<Option<(Vec<f64>, usize, bool)>> {
    obj.map(|o| crate::rows(o, name, NQ, what)).transpose()
}

/// Checks that every input has the same number of rows and batch form as `q`.
fn same_rows(name: &str, got: &(Vec<f64>, usize, bool), n: usize, batch: bool) -> PyResult<()> {
    if got.1 != n || got.2 != batch {
        let want = if batch {
            format!("({n}, 9)")
        } else {
            "(9,)".into()
        };
        let have = if got.2 {
            format!("({}, 9)", got.1)
        } else {
            "(9,)".into()
        };
        return Err(value_error(format!(
            "{name}: expected shape {want} like q, got shape {have}"
        )));
    }
    Ok(())
}

/// Runs `f(model, data, k, out_row)` for every row k (parallel, without the GIL, one Data
/// per rayon job) and returns the rows.
fn per_state<F>(py: Python<'_>, model: &Model, n: usize, width: usize, f: F) -> PyResult<Vec<f64>>
where
    F: Fn(&Model, &mut Data, usize, &mut [f64]) -> Result<(), String> + Sync,
{
    let mut out = vec![0.0; n * width];
    if n == 1 {
        // One state: no thread hand-off.
        let mut data = Data::new(model);
        f(model, &mut data, 0, &mut out).map_err(value_error)?;
        return Ok(out);
    }
    let res: Result<(), String> = py.detach(|| {
        out.par_chunks_mut(width)
            .enumerate()
            .try_for_each_init(|| Data::new(model), |data, (k, row)| f(model, data, k, row))
    });
    res.map_err(value_error)?;
    Ok(out)
}

fn row(v: &[f64], k: usize) -> [f64; NQ] {
    let mut a = [0.0; NQ];
    a.copy_from_slice(&v[k * NQ..(k + 1) * NQ]);
    a
}

/// The mass matrix D(q) (eq. 3.27): (9, 9) for one q, (n, 9, 9) for a trajectory (n, 9).
#[pyfunction]
#[pyo3(signature = (q, robot = None))]
fn mass_matrix<'py>(
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    robot: Option<&Robot>,
) -> PyResult<Bound<'py, PyAny>> {
    let r = robot_or_default(robot)?;
    let (qv, n, batch) = crate::rows(q, "q", NQ, Q_WHAT)?;
    let out = per_state(py, &r.model, n, NQ * NQ, |m, d, k, o| {
        biped_dyn::kinematics(m, d, &row(&qv, k), &[0.0; NQ]);
        biped_dyn::mass_matrix(m, d);
        for (i, r) in d.mass_matrix_rows().iter().enumerate() {
            o[i * NQ..(i + 1) * NQ].copy_from_slice(r);
        }
        Ok(())
    })?;
    let shape: Vec<usize> = if batch { vec![n, NQ, NQ] } else { vec![NQ, NQ] };
    to_numpy(py, out, &shape)
}

/// The bias forces (C(q, q̇) q̇, G(q)) of eq. 3.17–3.19: a tuple of two arrays of 9 (or of
/// shape (n, 9) for a trajectory). `qd` defaults to zero.
#[pyfunction]
#[pyo3(signature = (q, qd = None, robot = None))]
fn bias<'py>(
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    qd: Option<&Bound<'py, PyAny>>,
    robot: Option<&Robot>,
) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
    let r = robot_or_default(robot)?;
    let (qv, n, batch) = crate::rows(q, "q", NQ, Q_WHAT)?;
    let qd = states(qd, "qd", "q̇, same order as q")?;
    if let Some(x) = &qd {
        same_rows("qd", x, n, batch)?;
    }
    let qdv = qd.map(|x| x.0).unwrap_or_else(|| vec![0.0; n * NQ]);
    let out = per_state(py, &r.model, n, 2 * NQ, |m, d, k, o| {
        biped_dyn::kinematics(m, d, &row(&qv, k), &row(&qdv, k));
        biped_dyn::bias_forces(m, d);
        o[..NQ].copy_from_slice(&d.cqd);
        o[NQ..].copy_from_slice(&d.g);
        Ok(())
    })?;
    let (cqd, g): (Vec<f64>, Vec<f64>) = (
        out.chunks_exact(2 * NQ)
            .flat_map(|c| c[..NQ].to_vec())
            .collect(),
        out.chunks_exact(2 * NQ)
            .flat_map(|c| c[NQ..].to_vec())
            .collect(),
    );
    let shape: &[usize] = if batch { &[n, NQ] } else { &[NQ] };
    Ok((to_numpy(py, cqd, shape)?, to_numpy(py, g, shape)?))
}

/// Generalised forces from `tau`: 6 joint torques (τ_rh, τ_rk, τ_ra, τ_lh, τ_lk, τ_la) or a
/// full Q of 9, per state — the rule of `cargo xtask dyn --tau`.
fn generalised(tau: Option<&Bound<'_, PyAny>>, n: usize, batch: bool) -> PyResult<Vec<f64>> {
    let Some(t) = tau else {
        return Ok(vec![0.0; n * NQ]);
    };
    let a = crate::array(t, "tau")?;
    let width = match (a.shape.as_slice(), batch) {
        ([6], false) => 6,
        ([9], false) => 9,
        ([m, 6], true) if *m == n => 6,
        ([m, 9], true) if *m == n => 9,
        (s, _) => {
            let rows = if batch {
                format!("({n}, 6) or ({n}, 9)")
            } else {
                "(6,) or (9,)".into()
            };
            return Err(value_error(format!(
                "tau: expected 6 joint torques (τ_rh, τ_rk, τ_ra, τ_lh, τ_lk, τ_la) or a full Q of 9 \
                 values per state, shape {rows}, got shape {s:?}"
            )));
        }
    };
    Ok(if width == NQ {
        a.data
    } else {
        a.data
            .chunks_exact(6)
            .flat_map(|t| biped_dyn::joint_torque_vector(&[t[0], t[1], t[2], t[3], t[4], t[5]]))
            .collect()
    })
}

/// Forward dynamics q̈ = D⁻¹ (Q − C q̇ − G) (eq. 3.26) with Q from `tau` (6 joint torques or
/// 9 generalised forces; default zero) — the q̈ of `cargo xtask dyn --json`.
#[pyfunction]
#[pyo3(signature = (q, qd = None, tau = None, robot = None))]
fn forward_dynamics<'py>(
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    qd: Option<&Bound<'py, PyAny>>,
    tau: Option<&Bound<'py, PyAny>>,
    robot: Option<&Robot>,
) -> PyResult<Bound<'py, PyAny>> {
    let r = robot_or_default(robot)?;
    let (qv, n, batch) = crate::rows(q, "q", NQ, Q_WHAT)?;
    let qd = states(qd, "qd", "q̇, same order as q")?;
    if let Some(x) = &qd {
        same_rows("qd", x, n, batch)?;
    }
    let qdv = qd.map(|x| x.0).unwrap_or_else(|| vec![0.0; n * NQ]);
    let qg = generalised(tau, n, batch)?;
    let out = per_state(py, &r.model, n, NQ, |m, d, k, o| {
        let a = biped_dyn::forward_dynamics(m, d, &row(&qv, k), &row(&qdv, k), &row(&qg, k))
            .map_err(|e| {
                if batch {
                    format!("state {k}: {e}")
                } else {
                    e.to_string()
                }
            })?;
        o.copy_from_slice(&a);
        Ok(())
    })?;
    let shape: Vec<usize> = if batch { vec![n, NQ] } else { vec![NQ] };
    to_numpy(py, out, &shape)
}

/// Inverse dynamics Q = D q̈ + C q̇ + G (eq. 3.26): the generalised forces (9, or (n, 9) for
/// a trajectory) that produce `qdd`. Q[0..3] are the trunk forces a free floating base lacks.
#[pyfunction]
#[pyo3(signature = (q, qd, qdd, robot = None))]
fn inverse_dynamics<'py>(
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    qd: &Bound<'py, PyAny>,
    qdd: &Bound<'py, PyAny>,
    robot: Option<&Robot>,
) -> PyResult<Bound<'py, PyAny>> {
    let r = robot_or_default(robot)?;
    let (qv, n, batch) = crate::rows(q, "q", NQ, Q_WHAT)?;
    let qd = crate::rows(qd, "qd", NQ, "q̇, same order as q")?;
    same_rows("qd", &qd, n, batch)?;
    let qdd = crate::rows(qdd, "qdd", NQ, "q̈, same order as q")?;
    same_rows("qdd", &qdd, n, batch)?;
    let (qdv, qddv) = (qd.0, qdd.0);
    let out = per_state(py, &r.model, n, NQ, |m, d, k, o| {
        let f = biped_dyn::inverse_dynamics(m, d, &row(&qv, k), &row(&qdv, k), &row(&qddv, k));
        o.copy_from_slice(&f);
        Ok(())
    })?;
    let shape: Vec<usize> = if batch { vec![n, NQ] } else { vec![NQ] };
    to_numpy(py, out, &shape)
}

/// Contact parameters from an optional dict (keys of biped-contact's `ContactParams`;
/// missing keys keep SCONE H0918M's value).
fn contact_params(d: Option<&Bound<'_, PyDict>>) -> PyResult<biped_contact::ContactParams> {
    let base = biped_contact::ContactParams::scone_h0918m();
    let Some(d) = d else { return Ok(base) };
    let mut v = [
        base.stiffness_n_per_m1_5,
        base.dissipation_s_per_m,
        base.mu_static,
        base.mu_dynamic,
        base.mu_viscous_s_per_m,
        base.transition_speed_mps,
    ];
    const KEYS: [&str; 6] = [
        "stiffness_n_per_m1_5",
        "dissipation_s_per_m",
        "mu_static",
        "mu_dynamic",
        "mu_viscous_s_per_m",
        "transition_speed_mps",
    ];
    for (k, val) in d.iter() {
        let key: String = k.extract()?;
        let i = KEYS.iter().position(|n| *n == key).ok_or_else(|| {
            value_error(format!(
                "params: unknown key {key:?}; expected one of {KEYS:?}"
            ))
        })?;
        v[i] = val
            .extract()
            .map_err(|_| value_error(format!("params[{key:?}]: expected a number")))?;
    }
    biped_contact::ContactParams::new(v[0], v[1], v[2], v[3], v[4], v[5]).py()
}

/// The four Hunt–Crossley sphere contacts (right heel, right toe, left heel, left toe;
/// eq. 3.28–3.29) at one state on a ground plane: returns a dict with per-sphere arrays
/// `depth_m`, `depth_rate_mps`, `normal_n`, `friction_n`, `slip_mps` (4,), `point_m`,
/// `force_n` (4, 2), per-foot `grf_n` (2, 2) and `cop_m` (2, 2, NaN without load), and the
/// generalised force `Q` = J_GRFᵀ F_GRF (9,). `params` overrides SCONE H0918M's values.
#[pyfunction]
#[pyo3(signature = (q, qd = None, robot = None, *, params = None, ground_height_m = 0.0, ground_slope_rad = 0.0))]
#[allow(clippy::too_many_arguments)]
fn contact_forces<'py>(
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    qd: Option<&Bound<'py, PyAny>>,
    robot: Option<&Robot>,
    params: Option<&Bound<'py, PyDict>>,
    ground_height_m: f64,
    ground_slope_rad: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let r = robot_or_default(robot)?;
    let q = crate::vector(q, "q", NQ, Q_WHAT)?;
    let qd = match qd {
        Some(o) => crate::vector(o, "qd", NQ, "q̇, same order as q")?,
        None => vec![0.0; NQ],
    };
    crate::args::finite("ground_height_m", ground_height_m)?;
    crate::args::finite("ground_slope_rad", ground_slope_rad)?;
    let ground = biped_contact::Ground::new(ground_height_m, ground_slope_rad).map_err(|e| {
        value_error(format!(
            "ground_height_m={ground_height_m}, ground_slope_rad={ground_slope_rad}: {e}"
        ))
    })?;
    let cm = biped_contact::ContactModel::new(&r.model, contact_params(params)?, ground).py()?;
    let mut data = Data::new(&r.model);
    biped_dyn::kinematics(&r.model, &mut data, &row(&q, 0), &row(&qd, 0));
    let mut out = biped_contact::ContactData::default();
    let mut qg = [0.0; NQ];
    biped_contact::contact_forces(&cm, &r.model, &data, &mut out, &mut qg);
    let s = &out.spheres;
    let d = PyDict::new(py);
    let four = |f: fn(&biped_contact::SphereForce) -> f64| s.iter().map(f).collect::<Vec<_>>();
    d.set_item("spheres", biped_contact::SPHERE_NAMES.to_vec())?;
    d.set_item("depth_m", to_numpy(py, four(|x| x.depth_m), &[4])?)?;
    d.set_item(
        "depth_rate_mps",
        to_numpy(py, four(|x| x.depth_rate_mps), &[4])?,
    )?;
    d.set_item("normal_n", to_numpy(py, four(|x| x.normal_n), &[4])?)?;
    d.set_item("friction_n", to_numpy(py, four(|x| x.friction_n), &[4])?)?;
    d.set_item("slip_mps", to_numpy(py, four(|x| x.slip_mps), &[4])?)?;
    let pts: Vec<f64> = s.iter().flat_map(|x| x.point_m).collect();
    d.set_item("point_m", to_numpy(py, pts, &[4, 2])?)?;
    let fs: Vec<f64> = s.iter().flat_map(|x| x.force_n).collect();
    d.set_item("force_n", to_numpy(py, fs, &[4, 2])?)?;
    let grf: Vec<f64> = out.feet.iter().flat_map(|f| f.grf_n).collect();
    d.set_item("grf_n", to_numpy(py, grf, &[2, 2])?)?;
    let cop: Vec<f64> = out
        .feet
        .iter()
        .flat_map(|f| f.cop_m.unwrap_or([f64::NAN; 2]))
        .collect();
    d.set_item("cop_m", to_numpy(py, cop, &[2, 2])?)?;
    d.set_item("Q", to_numpy(py, qg.to_vec(), &[NQ])?)?;
    Ok(d)
}

/// Adds the functions to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(mass_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(bias, m)?)?;
    m.add_function(wrap_pyfunction!(forward_dynamics, m)?)?;
    m.add_function(wrap_pyfunction!(inverse_dynamics, m)?)?;
    m.add_function(wrap_pyfunction!(contact_forces, m)?)?;
    Ok(())
}
