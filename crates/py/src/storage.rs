//! OpenSim Storage files (`.mot`, `.sto`; biped-gait): `read_storage(path)` returns the
//! columns as numpy arrays (angles in rad after `inDegrees=yes`, as biped-gait reads them)
//! with the header; `write_storage(path, columns, ...)` writes one.

use std::path::PathBuf;

use biped_gait::{ColumnKind, ReadOptions, Table, WriteOptions};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::{IntoPy, to_numpy, value_error};

fn kind_name(k: ColumnKind) -> &'static str {
    match k {
        ColumnKind::Angle => "angle",
        ColumnKind::Translation => "translation",
        _ => "other",
    }
}

/// A table as the dict returned by `read_storage` (also used for the walk series).
pub fn table_to_dict<'py>(py: Python<'py>, t: &Table) -> PyResult<Bound<'py, PyDict>> {
    let cols = PyDict::new(py);
    cols.set_item(
        &t.time_label,
        to_numpy(py, t.time.clone(), &[t.time.len()])?,
    )?;
    let kinds = PyDict::new(py);
    for c in &t.columns {
        cols.set_item(&c.name, to_numpy(py, c.values.clone(), &[c.values.len()])?)?;
        kinds.set_item(&c.name, kind_name(c.kind))?;
    }
    let header = PyDict::new(py);
    for (k, v) in &t.header {
        header.set_item(k, v)?;
    }
    let d = PyDict::new(py);
    d.set_item("columns", cols)?;
    d.set_item("header", header)?;
    d.set_item("kinds", kinds)?;
    d.set_item("time_label", &t.time_label)?;
    d.set_item("origin", &t.origin)?;
    Ok(d)
}

/// Reads an OpenSim Storage file: returns {"columns": {time, name: array, ...}, "header":
/// {key: value}, "kinds": {name: "angle" | "translation" | "other"}, "time_label", "origin"}.
/// Angles are in radians (converted from degrees when the header says `inDegrees=yes`).
#[pyfunction]
fn read_storage<'py>(py: Python<'py>, path: PathBuf) -> PyResult<Bound<'py, PyDict>> {
    crate::args::readable_file(&path, "path")?;
    let t = biped_gait::read_storage(&path, &ReadOptions::default()).py()?;
    table_to_dict(py, &t)
}

/// The most decimals written per value: 17 significant digits hold every f64, and a larger
/// count only writes zeros (and lets a typo ask for gigabytes per cell).
const MAX_DECIMALS: u64 = 20;

/// `decimals`: None (the shortest text that reads back exactly) or 0 ..= [`MAX_DECIMALS`].
fn decimals_arg(obj: &Bound<'_, PyAny>) -> PyResult<Option<usize>> {
    if obj.is_none() {
        return Ok(None);
    }
    let v = crate::args::uint_max(
        obj,
        "decimals",
        MAX_DECIMALS,
        "or None for the shortest text that reads back exactly",
    )?;
    Ok(Some(v as usize))
}

/// Writes an OpenSim Storage file from `columns` (a dict of 1-D arrays, one of them the
/// time column `time_label`, strictly increasing). Columns named in `angles` (default: by
/// OpenSim's naming rules) are angles in rad, written in degrees when `in_degrees`.
#[pyfunction]
#[pyo3(
    signature = (path, columns, *, time_label = "time", angles = None, in_degrees = true, decimals = Some(8), header = None),
    // As the signature; written out because pyo3 renders the default `Some(8)` as `...`.
    text_signature = "(path, columns, *, time_label='time', angles=None, in_degrees=True, decimals=8, header=None)"
)]
#[allow(clippy::too_many_arguments)]
fn write_storage(
    path: PathBuf,
    columns: &Bound<'_, PyDict>,
    time_label: &str,
    angles: Option<Vec<String>>,
    in_degrees: bool,
    #[pyo3(from_py_with = decimals_arg)] decimals: Option<usize>,
    header: Option<&Bound<'_, PyDict>>,
) -> PyResult<()> {
    let time_obj = columns.get_item(time_label)?.ok_or_else(|| {
        value_error(format!(
            "columns: no time column {time_label:?} (pass time_label= to name another)"
        ))
    })?;
    let time = crate::array(&time_obj, &format!("columns[{time_label:?}]"))?;
    if time.shape.len() != 1 {
        return Err(value_error(format!(
            "columns[{time_label:?}]: expected a 1-D array, got shape {:?}",
            time.shape
        )));
    }
    let n = time.data.len();
    let origin = path.display().to_string();
    let mut t = Table::new(&origin, time.data).py()?;
    t.time_label = time_label.to_string();
    for (k, v) in columns.iter() {
        let name: String = k
            .extract()
            .map_err(|_| value_error("columns: every key must be a column name (str)"))?;
        if name == time_label {
            continue;
        }
        let a = crate::array(&v, &format!("columns[{name:?}]"))?;
        if a.shape != [n] {
            return Err(value_error(format!(
                "columns[{name:?}]: expected shape ({n},) like the time column, got {:?}",
                a.shape
            )));
        }
        let kind = match &angles {
            Some(list) if list.contains(&name) => ColumnKind::Angle,
            Some(_) => ColumnKind::Other,
            None => ColumnKind::from_label(&name),
        };
        t.push_kind(&name, kind, a.data).py()?;
    }
    if let Some(h) = header {
        for (k, v) in h.iter() {
            t.header.push((k.str()?.to_string(), v.str()?.to_string()));
        }
    }
    biped_gait::write_storage(
        &t,
        &path,
        &WriteOptions {
            in_degrees,
            decimals,
        },
    )
    .py()
}

/// Adds the functions to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(read_storage, m)?)?;
    m.add_function(wrap_pyfunction!(write_storage, m)?)?;
    Ok(())
}
