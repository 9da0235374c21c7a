//! Issue 26: the planner (banded normal equations, forces eliminated per sample, envelope
//! Cholesky) from the human start reaches the committed plan (`fixtures/walk/stride_plan.json`)
//! within the tolerances of "the same plan" — every joint and the trunk pitch within 0.1°,
//! the trunk within 1 mm, every sphere force within 1 N, the trunk residual
//! Q_0..2 = [D q̈ + C q̇ + G − J_GRFᵀ F]_0..2 (eq. 3.26) within 1 N (1 N·m) RMS, every joint
//! torque within 1 N·m — and satisfies its optimality conditions (‖Jᵀr‖ small against the
//! human start, no damped step left that lowers the cost); the warm start stays on it.
//! The full problem (40 knots, 200 samples, three stages) runs here: ≈ 3 s in the test
//! profile.

use std::sync::OnceLock;

use biped_sim::stride::{
    NR, PlanSettings, PlanSummary, StridePlan, StrideProblem, StrideWork, plan_stride,
};

use super::{committed_plan, problem_parts};

/// "The same plan" (issue 26): the largest differences between two plans of the same stride,
/// node by node.
#[derive(Debug, Clone, Copy)]
struct PlanDifference {
    /// Largest joint-angle difference, degrees (six joints, every node).
    joint_deg: f64,
    /// Largest trunk-pitch difference, degrees.
    pitch_deg: f64,
    /// Largest trunk x (deviation) / y difference, m.
    trunk_m: f64,
    /// Largest sphere-force difference, N.
    force_n: f64,
    /// RMS over the nodes of the difference of the trunk residual Q_0..2 (N, N, N·m), as
    /// each plan's own splines give it (`StridePlan::net_forces`).
    trunk_residual_rms: [f64; 3],
    /// Largest joint-torque difference, N·m.
    torque_nm: f64,
}

fn plan_difference(a: &StridePlan, b: &StridePlan, plant: &biped_sim::Plant) -> PlanDifference {
    let (fa, fb) = (a.to_file(), b.to_file());
    assert_eq!(a.node_count(), b.node_count());
    let max_diff = |c: usize| {
        fa.nodes[c]
            .iter()
            .zip(&fb.nodes[c])
            .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
    };
    let qa = a.net_forces(&plant.model, &plant.contact);
    let qb = b.net_forces(&plant.model, &plant.contact);
    let m = qa.len() as f64;
    let mut rms = [0.0; 3];
    let mut torque: f64 = 0.0;
    for (x, y) in qa.iter().zip(&qb) {
        for k in 0..3 {
            rms[k] += (x[k] - y[k]).powi(2) / m;
        }
        for k in 3..9 {
            torque = torque.max((x[k] - y[k]).abs());
        }
    }
    PlanDifference {
        joint_deg: (3..9).map(max_diff).fold(0.0, f64::max).to_degrees(),
        pitch_deg: max_diff(2).to_degrees(),
        trunk_m: max_diff(0).max(max_diff(1)),
        force_n: fa
            .forces_n
            .iter()
            .flatten()
            .zip(fb.forces_n.iter().flatten())
            .fold(0.0f64, |m, (x, y)| m.max((x - y).abs())),
        trunk_residual_rms: rms.map(f64::sqrt),
        torque_nm: torque,
    }
}

/// The tolerances of "the same plan": every joint and the pitch within 0.1°, the trunk
/// within 1 mm, every sphere force within 1 N, the trunk residual within 1 N (1 N·m) RMS,
/// every joint torque within 1 N·m of the committed plan.
fn assert_same_plan(d: &PlanDifference) {
    assert!(d.joint_deg <= 0.1 && d.pitch_deg <= 0.1, "{d:?}");
    assert!(d.trunk_m <= 1e-3, "{d:?}");
    assert!(d.force_n <= 1.0, "{d:?}");
    assert!(d.trunk_residual_rms.iter().all(|r| *r <= 1.0), "{d:?}");
    assert!(d.torque_nm <= 1.0, "{d:?}");
}

/// The full planner from the human start with the default settings (what
/// `cargo xtask walk --plan-stride` and `biped_scenario::walk::plan_for` run), once per
/// test binary.
fn full_plan() -> &'static (StridePlan, PlanSummary) {
    static PLAN: OnceLock<(StridePlan, PlanSummary)> = OnceLock::new();
    PLAN.get_or_init(|| {
        let plant = problem_parts();
        plan_stride(
            &plant.model,
            &plant.contact,
            &plant.target,
            [100.0; 6],
            &PlanSettings::default(),
            &mut |_, _, _| {},
        )
        .expect("plan")
    })
}

#[test]
fn the_planner_from_the_human_start_reaches_the_committed_plan() {
    let plant = problem_parts();
    let (plan, summary) = full_plan();
    let d = plan_difference(plan, &committed_plan(), &plant);
    eprintln!(
        "new plan against the committed one: {d:?}; {:?}",
        summary.profile
    );
    assert_same_plan(&d);
    // The three stages ran as the committed plan's did (40, 36, 30 iterations).
    let its: Vec<usize> = summary.stages.iter().map(|s| s.2).collect();
    eprintln!("iterations per stage {its:?}");
    assert!(!summary.profile.warm_start);
}

/// First-order optimality of (z, f) in problem `p`: ‖Jᵀr‖, and the best relative cost
/// decrease of the damped steps the solver would try from there (λ = 1e-3 · 4^k, k < 14)
/// with that step's largest |δz|.
fn optimality(p: &StrideProblem, z: &[f64], f: &[f64], ridge: f64) -> (f64, f64, f64) {
    use biped_sim::stride::{cost_at, normal_at};
    let mut r = vec![0.0; p.samples() * NR];
    let cost = cost_at(p, z, f, &mut r);
    let normal = normal_at(p, z, f);
    let mut scratch = normal.scratch();
    let (mut best_gain, mut step_z) = (f64::NEG_INFINITY, 0.0);
    let mut lambda = 1e-3;
    for _ in 0..14 {
        if let Some((dz, df)) = normal.step(lambda, ridge, &mut scratch) {
            let zt: Vec<f64> = z.iter().zip(&dz).map(|(a, b)| a + b).collect();
            let ft: Vec<f64> = f.iter().zip(&df).map(|(a, b)| a + b).collect();
            let gain = (cost - cost_at(p, &zt, &ft, &mut r)) / cost;
            if gain > best_gain {
                best_gain = gain;
                step_z = dz.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            }
        }
        lambda *= 4.0;
    }
    (normal.gradient_norm(), best_gain, step_z)
}

#[test]
fn the_plan_satisfies_the_optimality_conditions() {
    use biped_sim::stride::plan_unknowns;
    let plant = problem_parts();
    let (plan, _) = full_plan();
    let s = PlanSettings::default();
    let mut p = StrideProblem::new(
        &plant.model,
        &plant.contact,
        &plant.target,
        s.knots,
        s.samples,
        [100.0; 6],
    )
    .expect("problem");
    // The problem the plan solves: the last stage's weights.
    let (wb, wc) = *s.solver.stages.last().expect("stages");
    p.weights.w_base = wb;
    p.weights.w_contact = wc;
    let ridge = s.solver.ridge;
    // The human start: z = 0, the first-guess forces.
    let z0 = vec![0.0; p.motion_unknowns()];
    let mut w = StrideWork::new(p.model);
    let f0: Vec<f64> = (0..p.samples())
        .flat_map(|i| p.initial_forces(&z0, i, &mut w))
        .collect();
    let (g_human, gain_human, _) = optimality(&p, &z0, &f0, ridge);
    // The plan, read back from its file form (a second path to the unknowns, not the
    // solver's own state).
    let (z, f) = plan_unknowns(&p, plan).expect("unknowns");
    let (g, gain, step_z) = optimality(&p, &z, &f, ridge);
    // Control: the plan with one joint moved by 0.05° at every knot (inside the 0.1°
    // tolerance of "the same plan", but not a minimum).
    let mut zp = z.clone();
    let k = s.knots;
    for j in 0..k {
        zp[4 * k + j] += 0.05f64.to_radians();
    }
    let (g_off, gain_off, _) = optimality(&p, &zp, &f, ridge);
    eprintln!(
        "gradient: human {g_human:.3e}, plan {g:.3e} (ratio {:.3e}), perturbed {g_off:.3e}; \
         best LM gain: human {gain_human:.3e}, plan {gain:.3e} (|dz| {step_z:.3e}), \
         perturbed {gain_off:.3e}",
        g / g_human
    );
    // Stationary: ‖Jᵀr‖ at the plan is below 1e-6 of its value at the human start, same
    // weights (measured 7.2e4 against 5.9e12: 1.2e-8).
    assert!(g <= 1e-6 * g_human, "{g} vs {g_human}");
    // Converged: no damped step lowers the cost by 1e-4 of it (measured 5.9e-6: the solver
    // stops below 1e-6 per step), and the best moves no node by 1e-4 rad or m (0.006°;
    // measured 1.5e-6).
    assert!(gain < 1e-4 && step_z < 1e-4, "{gain} {step_z}");
    // Both conditions tell the control apart (measured: gradient 1.1e10, a step lowers the
    // cost by 99 %: 0.05° is far from consistent at the trunk weight 100).
    assert!(gain_off > 0.5 && g_off > 1e4 * g, "{gain_off} {g_off}");
}

#[test]
fn a_warm_start_from_the_committed_plan_stays_on_it() {
    let plant = problem_parts();
    let committed = committed_plan();
    let s = PlanSettings {
        warm_start: Some(committed.clone()),
        ..PlanSettings::default()
    };
    let (plan, summary) = plan_stride(
        &plant.model,
        &plant.contact,
        &plant.target,
        [100.0; 6],
        &s,
        &mut |_, _, _| {},
    )
    .expect("warm plan");
    let d = plan_difference(&plan, &committed, &plant);
    eprintln!(
        "warm start: {d:?}; stages {:?}; {:?}",
        summary.stages, summary.profile
    );
    assert_same_plan(&d);
    assert!(summary.profile.warm_start);
    // A plan of another stride time is refused, naming the setting.
    let mut other = committed.to_file();
    other.period_s *= 1.1;
    let s = PlanSettings {
        warm_start: Some(StridePlan::from_file(&other).expect("plan")),
        ..PlanSettings::default()
    };
    let e = plan_stride(
        &plant.model,
        &plant.contact,
        &plant.target,
        [100.0; 6],
        &s,
        &mut |_, _, _| {},
    )
    .expect_err("other stride time")
    .to_string();
    assert!(e.contains("warm_start"), "{e}");
}
