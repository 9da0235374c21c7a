//! The balanced free walk in `cargo xtask reproduce` (issue 10), beside the report and
//! supported modes: 10 s with its figures and the push test, 60 s and the report-era ground
//! in the full run; one line on whether the report's claim (10 s of PD+PSO walking) is met by
//! the free robot.

use anyhow::Result;
use serde_json::Value;

use biped_scenario::walk::{FreeWalk, TorqueLimitChoice, WalkRequest};

use crate::walk_balanced::{simulate, summary, write_outputs};

/// The balanced walk in `cargo xtask reproduce`, beside the report and supported modes.
pub fn reproduce(rep: &mut crate::report::Report) -> Result<()> {
    let quick = rep.quick;
    let claim_s = rep.number("sim.duration_s")?.f64()?;
    let dir = rep.out.clone();
    let a = WalkRequest {
        seconds: if quick { 2.0 } else { claim_s },
        record_every: 50,
        push_test: !quick,
        push_scan: (!quick).then_some(crate::walk_balanced::REPRODUCE_SCAN),
        ..WalkRequest::default()
    };
    let t0 = std::time::Instant::now();
    let main = simulate(&a, true, None)?;
    rep.time("free walking / the walk, its push test and push scan", t0);
    let t0 = std::time::Instant::now();
    write_outputs(&main, &dir, "walk_balanced")?;
    rep.time("free walking / figures and series", t0);
    rep.summary("walk_balanced", summary(&main));
    let mut long = None;
    let mut scone = None;
    let mut motor = None;
    let mut spread = Vec::new();
    if !quick {
        // Issue 22's protocol: 0.1 s pushes at 24 moments over the stride, 30 and 50 N·s.
        for ns in [30.0, 50.0] {
            let q = WalkRequest {
                seconds: claim_s,
                push_random: Some(24),
                push_ns: Some(ns),
                ..WalkRequest::default()
            };
            let t0 = std::time::Instant::now();
            let r = simulate(&q, false, None)?;
            rep.time(
                format!("free walking / {ns:.0} N·s pushes at 24 moments"),
                t0,
            );
            rep.summary(&format!("walk_balanced_pushes_{ns:.0}ns"), summary(&r));
            spread.push((ns, summary(&r)));
        }
        // The same set with the torque limits of the motor `sizing` chose (its peak).
        let m = WalkRequest {
            seconds: claim_s,
            torque_limit_nm: Some(TorqueLimitChoice::Motor),
            push_scan: Some(crate::walk_balanced::REPRODUCE_SCAN),
            ..WalkRequest::default()
        };
        let t0 = std::time::Instant::now();
        let r = simulate(&m, false, None)?;
        rep.time(
            "free walking / within the motor's peak, with its push scan",
            t0,
        );
        rep.summary("walk_balanced_motor_limits", summary(&r));
        motor = Some(r);
        let b = WalkRequest {
            seconds: 60.0,
            record_every: 1000,
            ..WalkRequest::default()
        };
        let t0 = std::time::Instant::now();
        let r = simulate(&b, false, None)?;
        rep.time("free walking / 60 s walk", t0);
        rep.summary("walk_balanced_60s", summary(&r));
        long = Some(r);
        let c = WalkRequest {
            seconds: claim_s,
            ground: Some("scone".into()),
            ..WalkRequest::default()
        };
        let t0 = std::time::Instant::now();
        let r = simulate(&c, false, None)?;
        rep.time("free walking / SCONE ground", t0);
        rep.summary("walk_balanced_scone_ground", summary(&r));
        scone = Some(r);
    }
    let sm = summary(&main);
    let s = rep.section("Free walking (issue 10): the balanced mode");
    s.text(
        "The free robot: no support, no residual — gravity, four contact spheres and six joint \
         torques. The controller tracks the scaled human reference, phase-locked to the robot's \
         own heel strikes, by computed torque with the measured foot forces (feedforward from \
         inverse dynamics, eq. 3.26), within the 100 N·m limits by its own allocation (no \
         actuator clip) and each torque within 20 N·m per ms of the last, holds the trunk \
         through the stance hip and places the swing foot by SIMBICON's law; the human targets \
         carry a small periodic reshaping (12 Fourier coefficients); its 30 parameters were \
         tuned by the project's swarm from snapshots (fixtures/walk/balanced.json, regenerated \
         by `cargo xtask walk --tune --recipe fixtures/walk/recipes/default.json`). Ground: Shore-A 80 rubber sole on rigid ground (Hertz, \
         k = 2.89e6 N/m^1.5). See docs/walking.md.",
    );
    s.text(format!(
        "**The report's claim (10 s of PD+PSO walking) for the free robot**: {}{}.",
        verdict(&main),
        if quick { " (quick run: 2 s only)" } else { "" }
    ));
    let f = |k: &str| number_cell(&sm, k);
    s.row(
        "balanced: walk without support",
        format!("{claim_s} s tracked walk (Fig. 4.3)"),
        verdict(&main),
        "free trunk, residual exactly zero",
    );
    s.row(
        "balanced: mean speed after 2 s (m/s)",
        "0.786 (robot speed, §1.3)",
        f("mean_speed_mps"),
        "from the robot's own heel-strike positions",
    );
    s.row(
        "balanced: stride time / length",
        format!(
            "human scaled: {} s / {} m",
            f("reference_stride_time_s"),
            f("reference_stride_length_m")
        ),
        format!("{} s / {} m", f("stride_time_s"), f("stride_length_m")),
        "same-foot heel strikes after 2 s",
    );
    s.row(
        "balanced: RMS error vs the human reference, hip/knee/ankle R | L (deg)",
        "\"almost exactly\"",
        rms_cell(&sm),
        "reference re-phased at each heel strike; aim ≤ 4° (issue 22); the collocation optimum of the same robot (OpenSim Moco, periodic, ±100 N·m) tracks at 0.9–1.9°",
    );
    let shares = |v: &Value| {
        biped_sim::JOINT_NAMES
            .iter()
            .map(|j| format!("{j} {:.1} %", 100.0 * v[*j].as_f64().unwrap_or(f64::NAN)))
            .collect::<Vec<_>>()
            .join(", ")
    };
    s.row(
        "balanced: commanded torque over ±100 N·m (share of steps)",
        "100 N·m motors (§1.3)",
        shares(&sm["commanded_over_limit_fraction"]),
        format!(
            "planned within the limits (no clip); joint held at its limit: {}",
            shares(&sm["at_limit_fraction"])
        ),
    );
    s.row(
        "balanced: max penetration (mm)",
        "spheres of 30 mm",
        f("max_penetration_mm"),
        "aim < 10 mm (a third of the radius)",
    );
    if let Some(p) = main.push {
        s.row(
            "balanced: largest survived 0.1 s push at mid-stance, forward / backward (N·s)",
            "—",
            format!("{:.0} / {:.0}", p.forward_ns, p.backward_ns),
            "SIMBICON on this robot (MuJoCo): 47 / 36",
        );
    }
    if let Some(sc) = &main.scan {
        s.row(
            format!(
                "balanced: pushes at {} successive mid-stances, smallest / median, forward | backward (N·s)",
                sc.moments.len()
            ),
            "≥ 50 (issue 10's aim)",
            crate::walk_balanced::scan_cell(sc),
            "one moment is one sample of a quantity that varies stride to stride (docs/walking-notebook.md item 20)",
        );
    }
    for (ns, v) in &spread {
        let sh = &v["push_spread"]["share_survived"];
        let pct = |k: &str| {
            sh[k]
                .as_f64()
                .map_or("—".to_string(), |x| format!("{:.0} %", 100.0 * x))
        };
        s.row(
            format!("balanced: {ns:.0} N·s pushes (0.1 s) at 24 moments over the stride, survived forward / backward"),
            if *ns < 40.0 { "≥ 23 of 24 (96 %) both ways (issue 22)" } else { "≥ 20 of 24 (83 %) both ways (issue 22)" },
            format!("{} / {}", pct("forward"), pct("backward")),
            "t_k = 4 s + (k + ½)·T/24, no fall within 4 s after the push (docs/walking.md)",
        );
    }
    s.row(
        "balanced: largest torque change within 1 ms (N·m), hip/knee/ankle R | L",
        "≤ 20 (issue 22)",
        {
            let c = &sm["torque_change_max_nm_per_ms"];
            let g = |j: &str| c[j].as_f64().map_or("—".to_string(), |x| format!("{x:.1}"));
            format!(
                "{}/{}/{} | {}/{}/{}",
                g("hip_r"), g("knee_r"), g("ankle_r"), g("hip_l"), g("knee_l"), g("ankle_l")
            )
        },
        format!(
            "a bound of {} N·m per ms in the allocation, not a filter (`torque_rate_nm_per_ms`); the collocation optimum changes by ≤ 5 N·m per ms",
            sm["torque_rate_nm_per_ms"]
        ),
    );
    let mc = &main.motor_check.json();
    s.row(
        format!(
            "balanced: does {} hold the robot's own walk?",
            mc["motor"].as_str().unwrap_or("")
        ),
        "100 N·m motor chosen (§1.3)",
        if mc["holds"].as_bool() == Some(true) {
            "yes".to_string()
        } else {
            "no".to_string()
        },
        format!(
            "per joint (peak ≤ {} N·m, RMS ≤ rated {} N·m, torque–speed envelope): {}",
            mc["peak_nm"],
            mc["rated_nm"],
            biped_sim::JOINT_NAMES
                .iter()
                .map(|j| {
                    let e = &mc["joints"][*j];
                    format!(
                        "{j} {} (RMS {:.0} N·m, margin {:.2})",
                        if e["holds"].as_bool() == Some(true) {
                            "holds"
                        } else {
                            "fails"
                        },
                        e["rms_nm"].as_f64().unwrap_or(f64::NAN),
                        e["envelope_margin"].as_f64().unwrap_or(f64::NAN)
                    )
                })
                .collect::<Vec<_>>()
                .join("; ")
        ),
    );
    if let Some(l) = &long {
        s.row("balanced: 60 s walk", "—", verdict(l), "same parameters");
    }
    if let (Some(m), Some(sc)) = (&motor, motor.as_ref().and_then(|m| m.scan.as_ref())) {
        s.row(
            format!(
                "balanced within the chosen motor's peak ({} N·m): walk; pushes at {} mid-stances, smallest / median, forward | backward (N·s)",
                m.built.walker.settings.torque_limit_nm[0],
                sc.moments.len()
            ),
            "≥ 50 (issue 10's aim)",
            format!("{}; {}", verdict(m), crate::walk_balanced::scan_cell(sc)),
            "`--torque-limit-nm motor`: the limits of the motor `sizing` chose instead of the report's 100 N·m (docs/walking-notebook.md item 20)",
        );
    }
    if let Some(c) = &scone {
        s.row(
            "balanced on the report-era ground (SCONE E = 2e6)",
            "—",
            verdict(c),
            format!(
                "max penetration {:.1} mm",
                c.run.metrics.max_penetration_m * 1e3
            ),
        );
    }
    s.figure(
        "balanced: joint angles over the gait cycle against the human mean ± SD",
        "walk_balanced_cycle",
    );
    s.figure(
        "balanced: commanded torques and demand against the limits",
        "walk_balanced_torques",
    );
    if main.push.is_some() {
        s.figure("balanced: push recovery", "walk_balanced_push");
    }
    Ok(())
}

/// One line on how a walk ended: the fall, the stop, or the time walked.
pub(crate) fn verdict(b: &FreeWalk) -> String {
    match (&b.run.fall, &b.run.diverged) {
        (Some((t, r)), _) => format!("falls at {t:.2} s ({})", r.describe()),
        (None, Some((t, why))) => format!("stops at {t:.2} s: {why}"),
        (None, None) => format!("walks {:.0} s without falling", b.run.last.dyn_state.t),
    }
}

/// A number of a walk summary with three decimals, `-` where it is absent.
pub(crate) fn number_cell(sm: &Value, key: &str) -> String {
    sm[key]
        .as_f64()
        .map(|v| format!("{v:.3}"))
        .unwrap_or_else(|| "-".into())
}

/// The RMS errors of a walk summary, hip/knee/ankle right | left, degrees.
pub(crate) fn rms_cell(sm: &Value) -> String {
    let g = |j: &str| sm["rms_deg"][j].as_f64().unwrap_or(f64::NAN);
    format!(
        "{:.1}/{:.1}/{:.1} | {:.1}/{:.1}/{:.1}",
        g("hip_r"),
        g("knee_r"),
        g("ankle_r"),
        g("hip_l"),
        g("knee_l"),
        g("ankle_l")
    )
}
