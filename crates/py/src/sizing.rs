//! Motor sizing (report §1.3–1.4, biped-sizing's `size_robot`): inverse dynamics
//! τ = D q̈ + C q̇ + G − J_GRFᵀ F_ext of the robot walking the embedded gait fixture (the
//! subject01 mean stride scaled to the robot, as `cargo xtask sizing` without `--ik`), the
//! per-joint statistics, the motor choice and the bracket stress scaled from the report's FEA.

use std::path::PathBuf;

use biped_sizing::{Catalogue, DEFAULT_SAFETY_FACTOR, SizingOptions, embedded_record, size_robot};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::args::finite;
use crate::robot::{Robot, robot_or_default};
use crate::{IntoPy, to_numpy, value_error};

/// The finest resampling of the gait record, 10 kHz (the embedded mean stride has 101
/// points per cycle of about 1.1 s).
const MAX_SAMPLE_HZ: f64 = 10_000.0;

/// The most strides of a record (each a copy of the same mean stride).
const MAX_STRIDES: u64 = 100;

/// `strides`: 1 ..= [`MAX_STRIDES`] (0 is refused by biped-sizing's own check).
fn strides_arg(obj: &Bound<'_, PyAny>) -> PyResult<usize> {
    crate::args::uint_max(
        obj,
        "strides",
        MAX_STRIDES,
        "each stride is a copy of the same mean stride",
    )
    .map(|v| v as usize)
}

/// Sizes the motors of `robot` (default: the default robot) walking the embedded gait
/// fixture resampled at `sample_hz` over `strides` strides. Returns biped-sizing's `Sizing`
/// as a dict (`joints` with peak/RMS torque, speed, power per joint; `choices` per joint
/// group; `robot_motor`; `hip_bracket`, `knee_bracket`; `residual_peaks`;
/// `ankle_per_motor_nm`), plus `time` (n,) and `generalised` (n, 9): the inverse-dynamics
/// generalised forces in the report's order.
#[pyfunction]
#[pyo3(signature = (robot = None, *, safety_factor = DEFAULT_SAFETY_FACTOR, motors = None, ankle_share = biped_sizing::DEFAULT_ANKLE_SHARE, sample_hz = 200.0, strides = 3))]
fn sizing<'py>(
    py: Python<'py>,
    robot: Option<&Robot>,
    safety_factor: f64,
    motors: Option<PathBuf>,
    ankle_share: f64,
    sample_hz: f64,
    #[pyo3(from_py_with = strides_arg)] strides: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let r = robot_or_default(robot)?;
    finite("safety_factor", safety_factor)?;
    finite("ankle_share", ankle_share)?;
    if finite("sample_hz", sample_hz)? > MAX_SAMPLE_HZ {
        return Err(value_error(format!(
            "sample_hz={sample_hz}: must be at most {MAX_SAMPLE_HZ} Hz (the embedded mean \
             stride has 101 points per cycle; a finer grid only interpolates it)"
        )));
    }
    let catalogue = match &motors {
        Some(p) => {
            crate::args::readable_file(p, "motors")?;
            let text =
                biped_model::read_text(p).map_err(|e| crate::args::io_error("motors", p, &e))?;
            Catalogue::from_json_str(&text, &p.display().to_string()).py()?
        }
        None => Catalogue::default_catalogue().py()?,
    };
    let opt = SizingOptions {
        safety_factor,
        ankle_share,
        catalogue,
        fea: biped_scenario::sizing::report_fea().py()?,
    };
    let (s, time) = py
        .detach(|| -> Result<_, biped_sizing::SizingError> {
            let rec = embedded_record(&r.robot, sample_hz, strides)?;
            let s = size_robot(&r.robot, &rec, &opt)?;
            Ok((s, rec.motion.time.clone()))
        })
        .py()?;
    let v = serde_json::to_value(&s).map_err(|e| value_error(e.to_string()))?;
    let d = crate::json_to_py(py, &v)?.cast_into::<PyDict>()?;
    let n = s.generalised.len();
    let flat: Vec<f64> = s.generalised.iter().flatten().copied().collect();
    d.set_item("generalised", to_numpy(py, flat, &[n, 9])?)?;
    d.set_item("time", to_numpy(py, time.clone(), &[time.len()])?)?;
    d.set_item("safety_factor", safety_factor)?;
    Ok(d)
}

/// Adds the function to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(sizing, m)?)?;
    Ok(())
}
