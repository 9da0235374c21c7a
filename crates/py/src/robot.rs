//! `Robot` and `Chain`: the validated robot description of `biped-model` (report §1.2, §2.1,
//! §3.3, §3.5) with the planar `biped_dyn::Model` built from it once, and a DH chain of
//! `biped-kin` (report eq. 2.1–2.4) built once from its description.
//!
//! Both are immutable from Python: change a robot through `to_dict()` → edit →
//! `Robot.from_dict(d)`, which runs the same validation as the CLI's `--robot FILE`.

use std::path::PathBuf;

use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::IntoPy;

/// Serialises a Python dict to JSON text with Python's `json` (indent 1, so that serde's
/// line numbers point at one key per line).
fn dict_to_json(d: &Bound<'_, PyAny>, name: &str) -> PyResult<String> {
    let py = d.py();
    if !d.is_instance_of::<PyDict>() {
        return Err(crate::value_error(format!(
            "{name}: expected a dict (the JSON object of the description), got {}",
            d.get_type().name()?
        )));
    }
    let json = py.import("json")?;
    let kwargs = PyDict::new(py);
    kwargs.set_item("indent", 1)?;
    kwargs.set_item("allow_nan", true)?;
    let text = json
        .call_method("dumps", (d,), Some(&kwargs))
        .map_err(|e| {
            crate::value_error(format!("{name}: not serialisable as JSON: {}", e.value(py)))
        })?;
    text.extract()
}

/// A validated robot description (segments, contact spheres, leg chain) and its planar
/// 9-DOF dynamics model.
#[pyclass(module = "biped", frozen)]
#[derive(Debug, Clone)]
pub struct Robot {
    /// The description.
    pub robot: biped_model::Robot,
    /// The planar model built from it.
    pub model: biped_dyn::Model,
}

impl Robot {
    /// Builds the model from a validated description.
    pub fn new(robot: biped_model::Robot) -> PyResult<Self> {
        let model = biped_dyn::Model::new(&robot).py()?;
        Ok(Robot { robot, model })
    }

    /// The embedded default robot.
    pub fn default_robot() -> PyResult<Self> {
        Self::new(biped_model::Robot::default_robot().py()?)
    }
}

/// The default robot, built once.
static DEFAULT_ROBOT: std::sync::OnceLock<Robot> = std::sync::OnceLock::new();

/// `robot` or, when `None`, the default robot (built once per process).
pub fn robot_or_default(robot: Option<&Robot>) -> PyResult<&Robot> {
    if let Some(r) = robot {
        return Ok(r);
    }
    if let Some(r) = DEFAULT_ROBOT.get() {
        return Ok(r);
    }
    let r = Robot::default_robot()?;
    Ok(DEFAULT_ROBOT.get_or_init(|| r))
}

#[pymethods]
impl Robot {
    /// The embedded default robot (fixtures/robot.json: 1.28 m, 60 kg).
    #[staticmethod]
    #[pyo3(name = "default")]
    fn py_default() -> PyResult<Self> {
        Ok(robot_or_default(None)?.clone())
    }

    /// Loads and validates a robot JSON file (same rules and messages as `--robot FILE`).
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<Self> {
        crate::args::readable_file(&path, "path")?;
        Self::new(biped_model::Robot::from_file(&path).py()?)
    }

    /// Validates a robot from a dict with the fields of fixtures/robot.json; an unknown or
    /// missing field or a value breaking a rule raises ValueError naming the field.
    #[staticmethod]
    fn from_dict(d: &Bound<'_, PyAny>) -> PyResult<Self> {
        let text = dict_to_json(d, "d")?;
        Self::new(biped_model::Robot::from_json_str(&text, "<dict>").py()?)
    }

    /// The description as a dict (the JSON object of fixtures/robot.json).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        py.import("json")?
            .call_method1("loads", (self.robot.to_json_string(),))
    }

    /// Name of the robot.
    #[getter]
    fn name(&self) -> String {
        self.robot.name.clone()
    }

    /// Total mass, kg.
    #[getter]
    fn total_mass_kg(&self) -> f64 {
        self.robot.total_mass_kg
    }

    /// Gravitational acceleration, m/s².
    #[getter]
    fn gravity_mps2(&self) -> f64 {
        self.robot.gravity_mps2
    }

    /// Hip-centre height standing straight with the spheres just touching flat ground, m.
    #[getter]
    fn standing_hip_height_m(&self) -> f64 {
        self.robot.standing_hip_height_m()
    }

    /// The left leg as a DH chain (report Table 2.1, corrected; metres).
    #[getter]
    fn leg_chain(&self) -> Chain {
        Chain::new(self.robot.leg_chain.clone())
    }

    /// The standing configuration q (9 values) with the ground at `ground_m`.
    #[pyo3(signature = (ground_m = 0.0))]
    fn standing_configuration<'py>(
        &self,
        py: Python<'py>,
        ground_m: f64,
    ) -> PyResult<Bound<'py, PyAny>> {
        if !ground_m.is_finite() {
            return Err(crate::value_error(format!(
                "ground_m: must be a finite number, got {ground_m}"
            )));
        }
        crate::to_numpy(
            py,
            self.model.standing_configuration(ground_m).to_vec(),
            &[9],
        )
    }

    /// The planar model as URDF text (same as `cargo xtask export-urdf`).
    fn urdf(&self) -> String {
        biped_dyn::urdf(&self.robot)
    }

    /// The planar model as MuJoCo MJCF text, contact mapped from the free walk's rubber-sole
    /// ground (byte for byte `cargo xtask export-mjcf`; docs/mujoco.md).
    fn mjcf(&self) -> PyResult<String> {
        let ground = biped_sim::balance::GroundChoice::RubberSole
            .mjcf_ground(self.robot.contact.radius_m)
            .py()?;
        biped_dyn::mjcf(&self.robot, &ground).py()
    }

    fn __repr__(&self) -> String {
        format!(
            "Robot(name={:?}, height_m={}, total_mass_kg={})",
            self.robot.name, self.robot.height_m, self.robot.total_mass_kg
        )
    }
}

/// A serial DH chain (revolute joints with offsets and limits).
#[pyclass(module = "biped", frozen)]
#[derive(Debug, Clone)]
pub struct Chain {
    /// The description.
    pub desc: biped_model::ChainDesc,
    /// The chain built from it.
    pub chain: biped_kin::Chain,
}

impl Chain {
    /// Builds the chain from a validated description.
    pub fn new(desc: biped_model::ChainDesc) -> Self {
        let chain = biped_kin::Chain::new(&desc);
        Chain { desc, chain }
    }
}

#[pymethods]
impl Chain {
    /// Loads and validates a DH chain JSON file (e.g. fixtures/report_chain.json).
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<Self> {
        crate::args::readable_file(&path, "path")?;
        Ok(Self::new(biped_model::ChainDesc::from_file(&path).py()?))
    }

    /// Validates a chain from a dict with the fields of a chain file.
    #[staticmethod]
    fn from_dict(d: &Bound<'_, PyAny>) -> PyResult<Self> {
        let text = dict_to_json(d, "d")?;
        Ok(Self::new(
            biped_model::ChainDesc::from_json_str(&text, "<dict>").py()?,
        ))
    }

    /// The description as a dict.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let text =
            serde_json::to_string(&self.desc).map_err(|e| crate::value_error(e.to_string()))?;
        py.import("json")?.call_method1("loads", (text,))
    }

    /// Number of joints.
    #[getter]
    fn dof(&self) -> usize {
        self.chain.dof()
    }

    /// Name of the chain.
    #[getter]
    fn name(&self) -> String {
        self.chain.name.clone()
    }

    /// Joint names, base to tip.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.chain.joints.iter().map(|j| j.name.clone()).collect()
    }

    /// Joint limits as (dof, 2) [min, max], rad.
    #[getter]
    fn limits<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let v: Vec<f64> = self
            .chain
            .joints
            .iter()
            .flat_map(|j| [j.min, j.max])
            .collect();
        crate::to_numpy(py, v, &[self.chain.dof(), 2])
    }

    /// Unit of lengths and of positions returned (`m`, `mm` or `unitless`).
    #[getter]
    fn length_unit(&self) -> &'static str {
        self.chain.unit.as_str()
    }

    fn __repr__(&self) -> String {
        format!(
            "Chain(name={:?}, dof={}, unit={:?})",
            self.chain.name,
            self.chain.dof(),
            self.chain.unit.as_str()
        )
    }
}

/// Adds the classes to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Robot>()?;
    m.add_class::<Chain>()?;
    Ok(())
}
