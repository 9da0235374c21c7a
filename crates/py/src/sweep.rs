//! Design sweeps (issue 13, `biped_scenario::sweep`): the variants of a spec file and their
//! rows — the same rows `cargo xtask sweep` appends to `results.jsonl` (each through its JSON
//! text, so they equal the CLI's byte for byte). Files, shards' directories, figures and
//! resume are the CLI's; Python gets the table (`pandas.DataFrame(biped.sweep(spec))` works).

use std::path::PathBuf;

use biped_scenario::sweep::{Shard, Sweep, evaluate, through_text, variants};
use pyo3::prelude::*;
use pyo3::types::PyList;
use rayon::prelude::*;

use crate::{IntoPy, json_to_py};

/// The variants of the spec at `spec` (index and parameter values), in index order.
#[pyfunction]
fn sweep_variants<'py>(py: Python<'py>, spec: PathBuf) -> PyResult<Bound<'py, PyList>> {
    crate::args::readable_file(&spec, "spec")?;
    let sw = Sweep::load(&spec).py()?;
    let out = PyList::empty(py);
    for v in variants(&sw) {
        let params: serde_json::Map<String, serde_json::Value> = sw
            .params
            .iter()
            .zip(&v.values)
            .map(|(p, x)| (p.column.clone(), x.clone()))
            .collect();
        out.append(json_to_py(
            py,
            &serde_json::json!({"index": v.index, "params": params}),
        )?)?;
    }
    Ok(out)
}

/// Runs the sweep of the spec at `spec` (all variants, or shard `"I/N"`), variants in
/// parallel without the GIL; returns one dict per variant: `index`, `id`, `status`,
/// `error`, `params`, `metrics` (columns of docs/sweeps.md).
#[pyfunction]
#[pyo3(signature = (spec, *, shard = None))]
fn sweep<'py>(
    py: Python<'py>,
    spec: PathBuf,
    shard: Option<String>,
) -> PyResult<Bound<'py, PyList>> {
    crate::args::readable_file(&spec, "spec")?;
    let sw = Sweep::load(&spec).py()?;
    let shard = match shard {
        Some(s) => Shard::parse(&s).py()?,
        None => Shard::ALL,
    };
    let rows = py
        .detach(|| {
            let vs = variants(&sw);
            vs.par_iter()
                .filter(|v| shard.holds(v.index))
                .map(|v| through_text(&evaluate(&sw, v)))
                .collect::<Result<Vec<_>, _>>()
        })
        .py()?;
    let out = PyList::empty(py);
    for r in rows {
        let v = serde_json::to_value(&r).map_err(|e| crate::value_error(e.to_string()))?;
        out.append(json_to_py(py, &v)?)?;
    }
    Ok(out)
}

/// Adds the functions to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_variants, m)?)?;
    Ok(())
}
