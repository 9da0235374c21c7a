//! The sweep spec target: a mutated spec is either rejected with one line naming the field,
//! or accepted — then its variant list is built (when it has at most 5 000 variants; a valid
//! spec may describe 10^6, which is the sweep's job, not the fuzzer's) and the robots of the
//! first eight variants are made, each a validated robot or a one-line error. The analyses
//! themselves are the other targets' (robot JSON runs the dynamics and the workspace).

use std::path::Path;

use biped_scenario::sweep::spec::DesignSpec;
use biped_scenario::sweep::{Sweep, variant_robot, variants};
use serde_json::Value;

use crate::targets::{Problem, Verdict, rejected};

/// Runs one sweep spec text (module header); relative files resolve against `dir`.
pub fn sweep_spec(text: &str, dir: &Path) -> Result<Verdict, Problem> {
    let sw = match Sweep::from_json_str(text, "spec.json", dir) {
        Ok(s) => s,
        Err(e) => return rejected(e),
    };
    let count = match &sw.spec.design {
        DesignSpec::Grid => sw
            .params
            .iter()
            .map(|p| p.domain.levels())
            .product::<usize>(),
        DesignSpec::Sobol { count, .. } | DesignSpec::Lhs { count, .. } => *count,
    };
    if count > 5_000 {
        return Ok(Verdict::Accepted);
    }
    let vs = variants(&sw);
    if vs.len() != count {
        return Err(Problem {
            kind: "variant count",
            detail: format!("the design gives {} variants, the spec {count}", vs.len()),
        });
    }
    for v in vs.iter().take(8) {
        if let Some(x) = v
            .values
            .iter()
            .find(|x| matches!(x, Value::Null) || x.as_f64().is_some_and(|f| !f.is_finite()))
        {
            return Err(Problem {
                kind: "non-finite output",
                detail: format!("variant {}: parameter value {x}", v.index),
            });
        }
        if let Err(e) = variant_robot(&sw, v) {
            rejected(e)?;
        }
    }
    Ok(Verdict::Accepted)
}
