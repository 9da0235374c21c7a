//! The consistent stride and the walk that tracks it in `cargo xtask reproduce` (issue 10):
//! the plan of the default robot (planned afresh in the full run, the committed one checked
//! in `--quick`) against the collocation numbers, and the named alternative set
//! (`fixtures/walk/balanced_qp.json`, the whole-body QP) walking on it. (The computed-torque
//! set that tracked the plan with half its forces was retired in issue 22: no recipe makes
//! it, and the default and the QP set each do better what it did.)

use anyhow::Result;

use crate::cli;
use crate::walk_balanced_report::{number_cell, rms_cell, verdict};
use crate::walk_plan::{read_plan, write_plan_files};

/// `fixtures/walk/stride_plan.json`: the committed plan of the default robot on the
/// default ground (made by `cargo xtask walk --mode balanced --plan-stride --out DIR`).
pub const COMMITTED_PLAN: &str = "walk/stride_plan.json";

/// `reproduce`: the dynamically consistent stride of the default robot. The full run plans
/// it afresh (a few seconds) and compares with the committed plan; `--quick` checks the
/// committed plan only.
pub fn reproduce(rep: &mut crate::report::Report) -> Result<()> {
    let robot = biped_model::Robot::default_robot()?;
    let (params, _) = biped_sim::balance::committed_params()?;
    let walker = biped_sim::balance::balanced_walker(
        &robot,
        biped_sim::balance::GroundChoice::RubberSole,
        0.0,
        params,
        biped_sim::balance::BalanceSettings::default(),
    )?;
    let committed = read_plan(&cli::fixture(COMMITTED_PLAN))?;
    let t0 = std::time::Instant::now();
    let (plan, summary) = if rep.quick {
        (committed.clone(), None)
    } else {
        let (p, s) =
            biped_scenario::walk::plan_for(&walker, &mut crate::walk_balanced::Bars::default())?;
        (p, Some(s))
    };
    rep.time("consistent stride / the stride plan", t0);
    let dir = rep.out.clone();
    write_plan_files(&plan, summary.as_ref(), &walker, &dir)?;
    let plant = &walker.plant;
    let check = plan.check(&plant.model, &plant.contact);
    let dev = biped_scenario::walk::plan_deviation_from_human(&plan, &walker);
    let mean = dev.iter().sum::<f64>() / 6.0;
    rep.summary(
        "stride_plan",
        serde_json::json!({
            "rms_joint_deviation_deg": dev,
            "check": check,
            "summary": summary,
            "planned_afresh": !rep.quick,
        }),
    );
    let quick = rep.quick;
    let s = rep.section("Free walking (issue 10): the dynamically consistent stride");
    s.text(
        "The periodic stride closest to the scaled human one that this robot can make with \
         its six joint torques alone: every coordinate is the human's plus a periodic spline \
         correction, the sphere forces are unknowns, and Levenberg–Marquardt minimises the \
         trunk force the motion would need (it must vanish), the torque over ±100 N·m, the \
         distance from the human angles and the contact conditions (force only on the ground, \
         no sliding, Coulomb cone). `biped_sim::stride`, docs/walking.md.",
    );
    if quick {
        s.text("Quick run: the committed plan (fixtures/walk/stride_plan.json) is checked, not re-planned.");
    }
    s.row(
        "plan: RMS from the human, hip/knee/ankle R | L (deg)",
        "collocation (OpenSim Moco, issue 10): 0.9–1.9 per joint",
        format!(
            "{:.1}/{:.1}/{:.1} | {:.1}/{:.1}/{:.1}",
            dev[0], dev[1], dev[2], dev[3], dev[4], dev[5]
        ),
        "the plan at its 200 nodes against the scaled human reference",
    );
    s.row(
        "plan: mean RMS from the human (deg)",
        "1.44 (Moco, ±100 N·m)",
        format!("{mean:.2}"),
        "our contact: rigid ground with penalised complementarity; Moco's: compliant spheres",
    );
    s.row(
        "plan: trunk force it still needs, RMS x / y / pitch",
        "0 (no actuator on the trunk)",
        format!(
            "{:.1e} N / {:.1e} N / {:.1e} N·m",
            check.base_residual_rms[0], check.base_residual_rms[1], check.base_residual_rms[2]
        ),
        "recomputed from the plan's own splines and forces",
    );
    let tp = check.torque_peak_nm;
    s.row(
        "plan: joint-torque peaks hip/knee/ankle R | L (N·m)",
        "±100 (motors)",
        format!(
            "{:.0}/{:.0}/{:.0} | {:.0}/{:.0}/{:.0}",
            tp[0], tp[1], tp[2], tp[3], tp[4], tp[5]
        ),
        "penalised above the limit",
    );
    s.row(
        "plan: contact conditions",
        "—",
        format!(
            "loaded gap ≤ {:.1} mm, penetration ≤ {:.1} mm, slip ≤ {:.3} m/s, |f_t|/f_n ≤ {:.2}, f_n ≥ {:.1} N",
            check.loaded_gap_mm,
            check.penetration_mm,
            check.loaded_slip_mps,
            check.max_friction_ratio,
            check.min_normal_n
        ),
        "penalties, not hard constraints: the residual violations are shown",
    );
    if !quick {
        // The banded planner reaches the committed plan (made by the dense one) within 1e-6°
        // per joint (crates/sim/tests/stride/same_plan.rs): compare within 0.1°.
        let m = plan.node_count();
        let mut worst: f64 = 0.0;
        for i in 0..m {
            let t = plan.period_s * i as f64 / m as f64;
            let (a, _, _) = plan.joints(t);
            let (b, _, _) = committed.joints(t);
            for j in 0..6 {
                worst = worst.max((a[j] - b[j]).abs().to_degrees());
            }
        }
        s.row(
            "plan: planned afresh vs fixtures/walk/stride_plan.json (largest joint difference)",
            "—",
            format!("{worst:.2e}°"),
            if worst <= 0.1 {
                "the same plan (within 0.1°); the solve is deterministic for any thread count"
            } else {
                "differs from the committed plan by more than 0.1°"
            },
        );
    }
    if let Some(sm) = &summary {
        s.row(
            "plan: wall time",
            "—",
            format!("{:.0} s", sm.wall_s),
            "Levenberg–Marquardt, 3 stages, Jacobian rows in parallel",
        );
    }
    s.figure(
        "The planned stride: joint angles against the human mean ± SD, joint torques, sphere forces",
        "stride_plan",
    );
    Ok(())
}

/// A committed set that `reproduce` walks in a section of its own.
pub struct CommittedWalk {
    /// Fixture path (under `fixtures/`).
    pub set: &'static str,
    /// Row label prefix ("planned set").
    pub label: &'static str,
    /// Section title.
    pub title: &'static str,
    /// Section text.
    pub text: &'static str,
    /// Output file prefix and summary key ("walk_planned").
    pub prefix: &'static str,
}

/// `fixtures/walk/balanced_qp.json`: the third committed set, tracking the plan with the
/// whole-body QP.
pub const QP_WALK: CommittedWalk = CommittedWalk {
    set: "walk/balanced_qp.json",
    label: "QP set",
    title: "Free walking (issue 10): the whole-body QP on the consistent stride",
    text: "The third committed set (fixtures/walk/balanced_qp.json): the planned stride \
         tracked by a whole-body QP at 1 kHz that chooses the joint torques and the forces of \
         the loaded spheres together (base rows exact, torque bounds and friction cones as \
         constraints, the loaded spheres held on the ground, the stance foot landed flat in \
         mid-stance), so that the push-off in double support is the controller's decision \
         rather than a 50/50 blend of planned and measured forces; the swarm's reshaping of \
         the knee and ankle targets acts in stance only (faded out over the swing, so the \
         swing leg tracks the plan itself). Tuned by the swarm. The set that tracks every \
         joint within 5° of the human. docs/walking-notebook.md items 18–19.",
    prefix: "walk_qp",
};

/// `reproduce`: the third committed set (whole-body QP).
pub fn reproduce_qp(rep: &mut crate::report::Report) -> Result<()> {
    committed_walk(rep, &QP_WALK)
}

/// `reproduce`: the free walk of a committed set (10 s with its figures; in the full run
/// also 60 s and the push test).
pub fn committed_walk(rep: &mut crate::report::Report, cw: &CommittedWalk) -> Result<()> {
    use crate::walk_balanced::{simulate, summary, write_outputs};
    let quick = rep.quick;
    let claim_s = rep.number("sim.duration_s")?.f64()?;
    let a = biped_scenario::walk::WalkRequest {
        seconds: if quick { 2.0 } else { claim_s },
        params: Some(cli::fixture(cw.set)),
        record_every: 50,
        push_test: !quick,
        push_scan: (!quick).then_some(crate::walk_balanced::REPRODUCE_SCAN),
        ..Default::default()
    };
    let t0 = std::time::Instant::now();
    let main = simulate(&a, true, None)?;
    rep.time(
        format!("{} / the walk, its push test and push scan", cw.prefix),
        t0,
    );
    let t0 = std::time::Instant::now();
    write_outputs(&main, &rep.out.clone(), cw.prefix)?;
    rep.time(format!("{} / figures and series", cw.prefix), t0);
    let sm = summary(&main);
    rep.summary(cw.prefix, sm.clone());
    let long = if quick {
        None
    } else {
        let mut b = a.clone();
        b.seconds = 60.0;
        b.push_test = false;
        b.push_scan = None;
        b.record_every = 1000;
        let t0 = std::time::Instant::now();
        let r = simulate(&b, false, None)?;
        rep.time(format!("{} / 60 s walk", cw.prefix), t0);
        rep.summary(&format!("{}_60s", cw.prefix), summary(&r));
        Some(r)
    };
    let f = |k: &str| number_cell(&sm, k);
    let l = cw.label;
    let s = rep.section(cw.title);
    s.text(cw.text);
    s.row(
        format!("{l}: walk"),
        format!("{claim_s} s"),
        verdict(&main),
        "free robot, residual zero",
    );
    s.row(
        format!("{l}: mean speed (m/s)"),
        "0.786",
        f("mean_speed_mps"),
        "after 2 s",
    );
    s.row(
        format!("{l}: stride time / length"),
        format!(
            "{} s / {} m",
            f("reference_stride_time_s"),
            f("reference_stride_length_m")
        ),
        format!("{} s / {} m", f("stride_time_s"), f("stride_length_m")),
        "same-foot heel strikes after 2 s",
    );
    s.row(
        format!("{l}: RMS error vs the human, hip/knee/ankle R | L (deg)"),
        "≤ 5 (issue 10's aim)",
        rms_cell(&sm),
        "against the human reference, not the plan",
    );
    if let Some(p) = &main.push {
        s.row(
            format!("{l}: largest survived push forward / backward (N·s)"),
            "≥ 50 (aim)",
            format!("{:.0} / {:.0}", p.forward_ns, p.backward_ns),
            "0.1 s at mid-stance",
        );
    }
    if let Some(sc) = &main.scan {
        s.row(
            format!(
                "{l}: pushes at {} successive mid-stances, smallest / median, forward | backward (N·s)",
                sc.moments.len()
            ),
            "≥ 50 (aim)",
            crate::walk_balanced::scan_cell(sc),
            "docs/walking-notebook.md item 20",
        );
    }
    if let Some(r) = &long {
        s.row(
            format!("{l}: 60 s walk"),
            "—",
            verdict(r),
            "same parameters",
        );
    }
    s.figure(
        format!("{l}: joint angles over the gait cycle against the human mean ± SD"),
        &format!("{}_cycle", cw.prefix),
    );
    Ok(())
}
