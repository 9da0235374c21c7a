//! The `reproduce` section of the co-design sweep (issue 25; `fixtures/sweeps/codesign_4.json`:
//! the default legs, four trunk masses): per design the motors that hold its own walk, their
//! mass, and the push the walk on them survives, through the same `sweep` command a user runs.
//! With `--quick` the walks are 2 s without the push test (the pipeline, not the numbers).

use anyhow::{Context, Result};
use biped_scenario::sweep::Row;
use serde_json::Value;

use crate::cli;

/// The `reproduce` section, into `sweep_codesign/`.
pub fn reproduce(rep: &mut crate::report::Report) -> Result<()> {
    let dir = rep.out.join("sweep_codesign");
    if dir.exists() {
        std::fs::remove_dir_all(&dir).with_context(|| format!("cannot clear {}", dir.display()))?;
    }
    cli::ensure_dir(&dir)?;
    let mut spec = cli::fixture("sweeps/codesign_4.json");
    if rep.quick {
        let mut v: Value = serde_json::from_str(&biped_model::read_text(&spec)?)?;
        v["analyses"]["motors"]["walk"]["seconds"] = 2.0.into();
        v["analyses"]["motors"]["walk"]["push_test"] = false.into();
        // A small per-design tuning (the full budget, 12 x 8 of 6 s windows, is 97 % of
        // --quick's time): the same path, a cheaper swarm.
        v["analyses"]["motors"]["tune"] =
            serde_json::json!({"particles": 6, "iterations": 3, "window_s": 2.0, "seed": 1});
        v["pareto"] = Value::Null;
        v["objective"] = serde_json::json!({"metric": "motors.mass_kg", "goal": "min"});
        spec = dir.join("codesign_quick.json");
        std::fs::write(&spec, serde_json::to_string_pretty(&v)?)?;
    }
    let out = dir.join("sweep");
    let args = crate::sweep::Args {
        cmd: None,
        spec: Some(spec),
        out: Some(out.clone()),
        shard: None,
        resume: false,
        max_variants: None,
        list: false,
    };
    crate::sweep::run(&args)?;
    let rows = crate::sweep::read_log(&out.join("results.jsonl"))?;
    let quick = rep.quick;
    let s = rep.section(
        "Co-design: the motors each design's own walk needs (issue 25; not in the report)",
    );
    s.text(
        "`cargo xtask sweep --spec fixtures/sweeps/codesign_4.json`: the default legs with the trunk mass −20 … +20 %. Per design (docs/sweeps.md, `analyses.motors`): start from the lightest catalogue motors that hold the human gait per joint kind (report §1.3's three checks), walk the design's own free walk on those motors' torque–speed envelopes, and take the next motor up (by peak, then mass) for each joint kind whose own walk fails peak, envelope or RMS ≤ rated, until all hold and the walk keeps ≥ 0.7 of its reference's speed, no joint on its envelope more than 10 % of the walk. Each walk carries its motors: their mass on the trunk (hips), thigh (knee) and shank (ankle), their geared rotor inertia as joint armature where the datasheet gives it. A design the committed set does not walk on its motors is re-tuned, warm, with a short swarm (12 × 8 of 6 s windows; at most once per motor set, three in all). The report sizes one motor type for all joints on the human gait alone; this asks what the robot's own walk needs. Simplifications: one motor per planar ankle joint; the start is sized on the design without motors. Table: `sweep_codesign/sweep/table.md`.",
    );
    if quick {
        s.text("`--quick`: 2 s walks without the push test, the mass objective alone, and re-tuning with 6 particles × 3 iterations of 2 s windows instead of 12 × 8 of 6 s.");
    }
    let get = |r: &Row, c: &str| r.metrics.get(c).cloned().unwrap_or(Value::Null);
    let short = |v: Value| {
        v.as_str().map_or("—".to_string(), |n| {
            n.split(" (").next().unwrap_or(n).to_string()
        })
    };
    for r in &rows {
        let trunk = r
            .params
            .get("segments.trunk.mass_kg")
            .and_then(Value::as_f64)
            .unwrap_or(f64::NAN);
        let f = |c: &str| get(r, c).as_f64().unwrap_or(f64::NAN);
        s.row(
            format!("trunk {trunk:.1} kg: motors hip / knee / ankle"),
            "one 100 N·m type (§1.3)",
            format!(
                "{} / {} / {}: {:.2} kg for six",
                short(get(r, "motors.hip")),
                short(get(r, "motors.knee")),
                short(get(r, "motors.ankle")),
                f("motors.mass_kg")
            ),
            format!(
                "{}; {} walks, {} tunings; design {:.1} kg with motors; RMS margins {:.2} / {:.2} / {:.2}; {}; CoT {:.3}",
                get(r, "motors.outcome").as_str().unwrap_or("—"),
                get(r, "motors.rounds"),
                get(r, "motors.tunings"),
                f("motors.design_mass_kg"),
                f("motors.hip_rms_margin"),
                f("motors.knee_rms_margin"),
                f("motors.ankle_rms_margin"),
                if quick {
                    "no push test (--quick)".to_string()
                } else {
                    format!(
                        "pushes survived {:.0} / {:.0} N·s forward / backward",
                        f("motors.push_forward_ns"),
                        f("motors.push_backward_ns")
                    )
                },
                f("motors.cost_of_transport"),
            ),
        );
    }
    if !quick {
        s.figure(
            "Co-design: the six motors' mass against the forward push the design's walk survives on them, coloured by cost of transport; the Pareto front",
            "sweep_codesign/sweep/pareto",
        );
    }
    let summary: Value = serde_json::from_str(&biped_model::read_text(out.join("summary.json"))?)?;
    rep.summary("sweep_codesign", summary);
    Ok(())
}
