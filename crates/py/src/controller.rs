//! `biped.Controller` and `biped.Plant` (issue 23): the sensor-only balance controller of
//! `biped_sim::balance::controller` per control cycle from Python, and our own simulator
//! with the same sensor model, so that one Python loop runs on our plant or on MuJoCo's.
//!
//! A sensors dict has the keys `t` (s), `joint_q`, `joint_qd` (6 each: hip, knee, ankle
//! right then left, rad, rad/s), `imu_pitch`, `imu_pitch_rate` (q₃, q̇₃), `imu_acc` (2: the
//! specific force at the hip centre in the trunk frame, forward and up, m/s²), `foot_force`
//! (2 × 2: per foot, right then left, the ground's force along the sole and normal to it, N)
//! and `foot_cop` (2: the centre of pressure along the sole from the point below the ankle,
//! m). A missing key, a wrong shape or a non-finite value is a `ValueError` naming the key.

use biped_scenario::walk::{RobotSource, Silent, WalkRequest, build_walker};
use biped_sim::balance::{Controller as SimController, SensedPlant, Sensors, Walker, WalkerState};
use biped_sim::{Workspace, detect_fall};
use numpy::{
    PyArray1, PyArray2, PyArrayMethods, PyUntypedArrayMethods, ndarray::Ix1, ndarray::Ix2,
};

use crate::buf::new_array;
use pyo3::exceptions::PyRuntimeError;
use pyo3::intern;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};

use crate::robot::Robot;
use crate::value_error;

/// Reads the finite numbers of key `key` into `out` (a float, a sequence, a numpy array);
/// `shape` says what is expected, for errors. A float64 numpy array of the right shape is
/// read element by element (no copy, none of numpy's borrow bookkeeping: the per-call
/// overhead of issue 23), anything else through the converting path of `crate::array`.
fn fill(
    d: &Bound<'_, PyDict>,
    (interned, key): (&Bound<'_, PyString>, &str),
    out: &mut [f64],
    shape: &str,
) -> PyResult<()> {
    let obj = d
        .get_item(interned)?
        .ok_or_else(|| value_error(format!("sensors: missing key {key:?} ({shape})")))?;
    let n = out.len();
    if n == 1 {
        out[0] = obj
            .extract::<f64>()
            .map_err(|_| value_error(format!("sensors[{key:?}]: expected a number ({shape})")))?;
    } else if let Ok(a) = obj.cast::<PyArray1<f64>>()
        && a.len() == n
    {
        for (i, o) in out.iter_mut().enumerate() {
            *o = a.get_owned([i]).unwrap_or(f64::NAN);
        }
    } else if let Ok(a) = obj.cast::<PyArray2<f64>>()
        && n == 4
        && a.shape() == [2, 2]
    {
        for (i, o) in out.iter_mut().enumerate() {
            *o = a.get_owned([i / 2, i % 2]).unwrap_or(f64::NAN);
        }
    } else {
        let a = crate::real_array(&obj, &format!("sensors[{key:?}]"))?;
        // The documented shape only: (n,), or (2, 2) for the feet's forces — a (2, 3) array
        // of six values is no list of six joint angles.
        let shape_ok = a.shape == [n] || (n == 4 && a.shape == [2, 2]);
        if !shape_ok {
            return Err(value_error(format!(
                "sensors[{key:?}]: expected {shape}, got shape {:?}",
                a.shape
            )));
        }
        out.copy_from_slice(&a.data);
    }
    if let Some(i) = out.iter().position(|v| !v.is_finite()) {
        return Err(value_error(format!(
            "sensors[{key:?}]: value {i} is not finite ({})",
            out[i]
        )));
    }
    Ok(())
}

/// The `Sensors` of a dict (module header); the keys are interned strings (hashed once).
pub fn sensors_of(d: &Bound<'_, PyDict>) -> PyResult<Sensors> {
    let py = d.py();
    let mut s = Sensors::default();
    let mut one = [0.0];
    fill(d, (intern!(py, "t"), "t"), &mut one, "a time, s")?;
    s.t = one[0];
    fill(
        d,
        (intern!(py, "joint_q"), "joint_q"),
        &mut s.joint_q,
        "6 joint angles, rad",
    )?;
    fill(
        d,
        (intern!(py, "joint_qd"), "joint_qd"),
        &mut s.joint_qd,
        "6 joint rates, rad/s",
    )?;
    fill(
        d,
        (intern!(py, "imu_pitch"), "imu_pitch"),
        &mut one,
        "the trunk pitch, rad",
    )?;
    s.imu_pitch = one[0];
    fill(
        d,
        (intern!(py, "imu_pitch_rate"), "imu_pitch_rate"),
        &mut one,
        "the trunk pitch rate, rad/s",
    )?;
    s.imu_pitch_rate = one[0];
    fill(
        d,
        (intern!(py, "imu_acc"), "imu_acc"),
        &mut s.imu_acc,
        "2 values: forward, up, m/s²",
    )?;
    let mut ff = [0.0; 4];
    fill(
        d,
        (intern!(py, "foot_force"), "foot_force"),
        &mut ff,
        "2 × 2: per foot along, normal, N",
    )?;
    s.foot_force = [[ff[0], ff[1]], [ff[2], ff[3]]];
    fill(
        d,
        (intern!(py, "foot_cop"), "foot_cop"),
        &mut s.foot_cop,
        "2 values: per foot, m",
    )?;
    Ok(s)
}

/// A sensors dict of a reading.
fn sensors_dict<'py>(py: Python<'py>, s: &Sensors) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item(intern!(py, "t"), s.t)?;
    d.set_item(intern!(py, "joint_q"), new_array(py, &s.joint_q, Ix1(6))?)?;
    d.set_item(intern!(py, "joint_qd"), new_array(py, &s.joint_qd, Ix1(6))?)?;
    d.set_item(intern!(py, "imu_pitch"), s.imu_pitch)?;
    d.set_item(intern!(py, "imu_pitch_rate"), s.imu_pitch_rate)?;
    d.set_item(intern!(py, "imu_acc"), new_array(py, &s.imu_acc, Ix1(2))?)?;
    let ff = [
        s.foot_force[0][0],
        s.foot_force[0][1],
        s.foot_force[1][0],
        s.foot_force[1][1],
    ];
    d.set_item(intern!(py, "foot_force"), new_array(py, &ff, Ix2(2, 2))?)?;
    d.set_item(intern!(py, "foot_cop"), new_array(py, &s.foot_cop, Ix1(2))?)?;
    Ok(d)
}

/// The walker of a robot and a tuned-parameter file, by the CLI's own builder.
/// `joint_stops`: the plant's joint stops (the robot's ranges, as the exported MJCF limits
/// them; `walk --joint-stops`).
fn walker_of(
    robot: Option<&Robot>,
    params: Option<std::path::PathBuf>,
    joint_stops: bool,
) -> PyResult<Walker> {
    if let Some(p) = &params {
        crate::args::readable_file(p, "params")?;
    }
    let req = WalkRequest {
        robot: robot.map(|r| RobotSource::Inline(Box::new(r.robot.clone()))),
        params,
        joint_stops,
        ..WalkRequest::default()
    };
    build_walker(&req, &mut Silent)
        .map(|b| b.walker)
        .map_err(|e| value_error(e.to_string()))
}

/// The sensor-only balance controller: `Controller(robot=None, params=None)` (the default
/// robot and committed set), `reset(sensors)`, then `step(sensors)` → numpy (6,) torques,
/// N·m (hip, knee, ankle right then left), held until the next call, every `1 / rate_hz` s.
#[pyclass(module = "biped")]
pub struct Controller {
    inner: SimController,
}

#[pymethods]
impl Controller {
    #[new]
    #[pyo3(signature = (robot = None, params = None))]
    fn new(robot: Option<&Robot>, params: Option<std::path::PathBuf>) -> PyResult<Self> {
        Ok(Controller {
            inner: SimController::new(&walker_of(robot, params, false)?, 0.2),
        })
    }

    /// Control cycles per second (the committed sets': 10 kHz).
    #[getter]
    fn rate_hz(&self) -> f64 {
        self.inner.rate_hz()
    }

    /// Starts a walk at this reading (the robot in the walker's start pose).
    fn reset(&mut self, sensors: &Bound<'_, PyDict>) -> PyResult<()> {
        let s = sensors_of(sensors)?;
        self.inner.reset(&s).map_err(|e| value_error(e.to_string()))
    }

    /// One control cycle: the six torques, N·m.
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        sensors: &Bound<'py, PyDict>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let s = sensors_of(sensors)?;
        let tau = self.inner.step(&s).map_err(|e| {
            if e.to_string().contains("before reset") {
                PyRuntimeError::new_err(e.to_string())
            } else {
                value_error(e.to_string())
            }
        })?;
        new_array(py, &tau, Ix1(6))
    }

    /// The estimated q and q̇ of the last cycle (9 each, eq. 3.1; the base position drifts).
    fn estimate<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let (q, qd) = self.inner.estimate();
        Ok((
            crate::to_numpy(py, q.to_vec(), &[9])?,
            crate::to_numpy(py, qd.to_vec(), &[9])?,
        ))
    }
}

/// Our simulator with the controller's sensor model: `Plant(robot=None, params=None,
/// noise_deg=0.0, delay_ms=0.0, seed=1, joint_stops=False)` (`joint_stops`: the leg joints
/// limited to the robot's ranges, as the exported MJCF limits them); `reset()` puts the robot in the walker's start
/// pose, `sensors()` reads the sensors once per step, `step(tau)` advances 0.1 ms with the
/// torques held. Fed by `biped.Controller`, the loop is the one of `walk(estimator="sensors")`.
#[pyclass(module = "biped")]
pub struct Plant {
    walker: Walker,
    ws: Workspace,
    start: WalkerState,
    state: WalkerState,
    sensed: SensedPlant,
    sensor_model: (f64, u64, usize),
    fell: Option<(f64, String)>,
    reading: Option<Sensors>,
}

#[pymethods]
impl Plant {
    #[new]
    #[pyo3(signature = (robot = None, params = None, noise_deg = 0.0, delay_ms = 0.0, seed = 1, joint_stops = false))]
    fn new(
        robot: Option<&Robot>,
        params: Option<std::path::PathBuf>,
        noise_deg: f64,
        delay_ms: f64,
        seed: u64,
        joint_stops: bool,
    ) -> PyResult<Self> {
        crate::args::finite("noise_deg", noise_deg)?;
        crate::args::finite("delay_ms", delay_ms)?;
        if !(0.0..=10.0).contains(&noise_deg) || !(0.0..=10.0).contains(&delay_ms) {
            return Err(value_error(format!(
                "noise_deg={noise_deg}, delay_ms={delay_ms}: each must be in [0, 10]"
            )));
        }
        let walker = walker_of(robot, params, joint_stops)?;
        let start = walker.initial_state(0.2);
        let delay = (delay_ms * 1e-3 / walker.plant.dt()).round() as usize;
        Ok(Plant {
            ws: Workspace::new(&walker.plant),
            sensed: SensedPlant::new(noise_deg.to_radians(), seed, delay),
            sensor_model: (noise_deg.to_radians(), seed, delay),
            start,
            state: start,
            walker,
            fell: None,
            reading: None,
        })
    }

    /// Back to the start pose (time 0).
    fn reset(&mut self) {
        self.state = self.start;
        self.fell = None;
        self.reading = None;
        let (n, seed, delay) = self.sensor_model;
        self.sensed = SensedPlant::new(n, seed, delay);
    }

    /// The sensors at the current state (once per step: the delay ring advances once).
    fn sensors<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = match self.reading {
            Some(s) => s,
            None => {
                let s = self.sensed.read(&self.walker, &mut self.ws, &self.state);
                self.reading = Some(s);
                s
            }
        };
        sensors_dict(py, &s)
    }

    /// One 0.1 ms step with the torques `tau` (6, N·m) and an optional horizontal push
    /// `(fx, fy)` on the trunk COM, N; returns False once the robot fell.
    #[pyo3(signature = (tau, push = None))]
    fn step(
        &mut self,
        py: Python<'_>,
        tau: &Bound<'_, PyAny>,
        push: Option<(f64, f64)>,
    ) -> PyResult<bool> {
        if self.fell.is_some() {
            return Ok(false);
        }
        let mut torques = [0.0; 6];
        crate::buf::vector_into(tau, "tau", "6 torques, N·m", &mut torques)?;
        if self.reading.is_none() {
            self.sensors(py)?;
        }
        let tau = torques;
        self.reading = None;
        match self.sensed.integrate(
            &self.walker,
            &mut self.ws,
            &mut self.state,
            &tau,
            push.map_or([0.0, 0.0], |(fx, fy)| [fx, fy]),
        ) {
            Err(d) => {
                self.fell = Some((d.t, d.describe()));
                Ok(false)
            }
            Ok(()) => {
                let p = &self.walker.plant;
                if let Some(r) = detect_fall(&p.fall, &self.state.dyn_state.q, &p.contact.ground) {
                    self.fell = Some((self.state.dyn_state.t, r.describe()));
                    return Ok(false);
                }
                Ok(true)
            }
        }
    }

    /// Simulated time, s.
    #[getter]
    fn t(&self) -> f64 {
        self.state.dyn_state.t
    }

    /// Hip distance walked since the start, m.
    #[getter]
    fn distance_m(&self) -> f64 {
        self.state.dyn_state.q[0] - self.start.dyn_state.q[0]
    }

    /// The true q and q̇ (9 each, eq. 3.1).
    fn state<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let s = &self.state.dyn_state;
        Ok((
            crate::to_numpy(py, s.q.to_vec(), &[9])?,
            crate::to_numpy(py, s.qd.to_vec(), &[9])?,
        ))
    }

    /// `None`, or (time, reason) of the fall (or divergence).
    #[getter]
    fn fell(&self) -> Option<(f64, String)> {
        self.fell.clone()
    }
}

/// Adds the classes to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Controller>()?;
    m.add_class::<Plant>()?;
    Ok(())
}
