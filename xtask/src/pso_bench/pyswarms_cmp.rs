//! The `reproduce` section "PSO against pyswarms 1.3.0 at its own settings" (issue 12):
//! GlobalBestPSO, 10-D, 40 particles, 1000 iterations, w = 0.7298, c1 = c2 = 1.49618 on
//! Sphere, Rosenbrock, Rastrigin and Ackley. pyswarms' own medians and quartiles over
//! seeds 0–19 are committed (`fixtures/pso/pyswarms_settings.json`, written by
//! `tools/pso_pyswarms_settings.py`); ours are computed here for `--variant pyswarms`
//! (pyswarms' defaults mirrored) and the best preset `periodic-restart`. `--quick`: seeds 0–4 (the
//! full iteration budget, so the medians stay comparable, with a wider spread).

use anyhow::Result;
use serde_json::{Value, json};

use super::parse_flags;
use super::settings::build;
use super::table::{FUNCTIONS, final_costs, fmt, pyswarms_fixture, pyswarms_stat, summarize};
use crate::cli;
use crate::report::Report;

/// The settings compared: label and `pso-bench` flags.
const OURS: [(&str, &str); 2] = [
    ("pyswarms variant", "--variant pyswarms"),
    ("periodic-restart preset", "--variant periodic-restart"),
];

/// Adds the section and returns its JSON.
pub fn section(rep: &mut Report) -> Result<Value> {
    let seeds = if rep.quick { 0..5 } else { 0..20 };
    let fx = pyswarms_fixture()?;
    let mut rows = Vec::new();
    let mut json_fns = serde_json::Map::new();
    for f in FUNCTIONS {
        let (pm, pq1, pq3) = pyswarms_stat(&fx, "default", f.name())
            .ok_or_else(|| anyhow::anyhow!("pyswarms fixture lacks {}", f.name()))?;
        let mut per = serde_json::Map::new();
        per.insert(
            "pyswarms_1_3_0".into(),
            json!({"median": pm, "q1": pq1, "q3": pq3, "seeds": 20}),
        );
        for (label, flags) in OURS {
            let args = parse_flags(&format!(
                "--function {} --dim 10 --particles 40 --iters 1000 {flags}",
                f.name()
            ))?;
            let setup = build(&args)?;
            let s = summarize(&final_costs(&setup, seeds.clone())?);
            rows.push((f, label, pm, pq1, pq3, s.median, s.q1, s.q3));
            per.insert(
                label.replace(' ', "_"),
                json!({"median": cli::num(s.median), "q1": cli::num(s.q1), "q3": cli::num(s.q3),
                       "seeds": seeds.end - seeds.start, "flags": flags}),
            );
        }
        json_fns.insert(f.name().into(), Value::Object(per));
    }
    let n = seeds.end - seeds.start;
    let s = rep.section("PSO against pyswarms 1.3.0 at its own settings (issue 12)");
    s.text(format!(
        "pyswarms' `GlobalBestPSO` with w = 0.7298, c1 = c2 = 1.49618, 40 particles, 1000 \
         iterations, 10-D, every other option its default (boundary `periodic`, initial \
         velocities U(0, 1), no clamp); pyswarms' medians and quartiles over seeds 0–19 come \
         from `fixtures/pso/pyswarms_settings.json` (`tools/pso_pyswarms_settings.py`). Ours: \
         `--variant pyswarms` (the same defaults mirrored) and the `periodic-restart` preset, seeds \
         0–{}. Random streams differ (numpy vs ChaCha8), so only distributions compare. \
         See docs/pso.md for why our `constriction` preset loses on Rastrigin (the boundary \
         rule).",
        n - 1
    ));
    for (f, label, pm, pq1, pq3, m, q1, q3) in &rows {
        // The same local minimum differs in the last digits between numpy and us.
        let verdict = if *m <= pm + 1e-9 * pm.abs() {
            "no worse"
        } else {
            "worse"
        };
        s.row(
            format!("{} 10-D, {label}: final best cost", f.name()),
            format!("pyswarms {} [{}, {}]", fmt(*pm), fmt(*pq1), fmt(*pq3)),
            format!("{} [{}, {}]", fmt(*m), fmt(*q1), fmt(*q3)),
            format!("median [q1, q3], {n} seeds; {verdict} than pyswarms' median"),
        );
    }
    Ok(Value::Object(json_fns))
}
