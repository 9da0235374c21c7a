//! The stride planner (`biped_sim::stride`): its Jacobian against finite differences of the
//! whole residual, the plan's consistency recomputed from its own splines, bad input, and
//! (issue 26, module `same_plan`) the full planner from the human start against the
//! committed plan within stated tolerances, the plan's optimality conditions, the warm
//! start.

use biped_sim::balance::{GroundChoice, balanced_plant};
use biped_sim::stride::{
    NF, NR, PlanFile, PlanSettings, PlanSummary, SampleRows, StridePlan, StrideProblem, StrideWork,
    plan_stride,
};

fn problem_parts() -> biped_sim::Plant {
    let robot = biped_model::Robot::default_robot().expect("robot");
    balanced_plant(&robot, GroundChoice::RubberSole, 0.0).expect("plant")
}

/// All residuals at (z, f), by the solver's own cost evaluation.
fn residuals(p: &StrideProblem, z: &[f64], f: &[f64]) -> Vec<f64> {
    let mut r = vec![0.0; p.samples() * NR];
    biped_sim::stride::solve::cost_at(p, z, f, &mut r);
    r
}

/// A short, coarse plan of the default robot: `knots` knots, `samples` samples, at most
/// `iterations` per stage of `stages`.
fn short_plan(
    plant: &biped_sim::Plant,
    knots: usize,
    samples: usize,
    iterations: usize,
    stages: Vec<(f64, f64)>,
) -> (StridePlan, PlanSummary) {
    let mut s = PlanSettings {
        knots,
        samples,
        ..PlanSettings::default()
    };
    s.solver.max_iterations = iterations;
    s.solver.stages = stages;
    plan_stride(
        &plant.model,
        &plant.contact,
        &plant.target,
        [100.0; 6],
        &s,
        &mut |_, _, _| {},
    )
    .expect("plan")
}

#[test]
fn sample_jacobian_matches_finite_differences_of_the_whole_residual() {
    let plant = problem_parts();
    let p = StrideProblem::new(
        &plant.model,
        &plant.contact,
        &plant.target,
        8,
        16,
        [100.0; 6],
    )
    .expect("problem");
    let n = p.motion_unknowns();
    let m = p.samples();
    // A non-trivial point: a small correction on every coordinate, the first-guess forces.
    let z: Vec<f64> = (0..n).map(|k| 1e-3 * ((k as f64) * 0.37).sin()).collect();
    let mut w = StrideWork::new(p.model);
    let f: Vec<f64> = (0..m)
        .flat_map(|i| p.initial_forces(&z, i, &mut w))
        .collect();
    let mut checked = 0;
    for i in [0usize, 5, 11] {
        let mut r = vec![0.0f64; NR];
        let mut jz = vec![0.0f64; NR * n];
        let mut jf = vec![0.0f64; NR * NF];
        let rows = SampleRows {
            r: &mut r,
            jz: &mut jz,
            jf: &mut jf,
        };
        p.sample_jacobian(&z, &f[i * NF..(i + 1) * NF], i, &mut w, rows);
        // Second method: central differences of the full residual vector in one unknown
        // of the motion (through the basis, the base and the dynamics together).
        for col in [3usize, n / 3 + 2, 2 * n / 3 + 5, n - 1] {
            let h = 1e-6;
            let mut zp = z.clone();
            let mut zm = z.clone();
            zp[col] += h;
            zm[col] -= h;
            let rp = residuals(&p, &zp, &f);
            let rm = residuals(&p, &zm, &f);
            for row in 0..NR {
                let fd = (rp[i * NR + row] - rm[i * NR + row]) / (2.0 * h);
                let an = jz[row * n + col];
                // Both are differences of the same smooth function away from the hinge
                // kinks; they agree to 1e-4 of the larger (plus 1e-3 absolute: the residuals
                // are O(1e2–1e4) and the inner steps are 1e-7 in q).
                let tol = 1e-3 + 1e-4 * fd.abs().max(an.abs());
                assert!(
                    (fd - an).abs() <= tol,
                    "sample {i} row {row} col {col}: {an} vs {fd}"
                );
                checked += 1;
            }
        }
        // The force columns (differences that shift Q by −h J_GRFᵀ e_c instead of
        // re-evaluating the dynamics) against differences of the whole residual in one force
        // unknown, with the same 1 mN step (so a hinge straddled by one is by both).
        for c in 0..NF {
            let h = 1e-3;
            let mut fp = f.clone();
            let mut fm = f.clone();
            fp[i * NF + c] += h;
            fm[i * NF + c] -= h;
            let rp = residuals(&p, &z, &fp);
            let rm = residuals(&p, &z, &fm);
            for row in 0..NR {
                let fd = (rp[i * NR + row] - rm[i * NR + row]) / (2.0 * h);
                let an = jf[row * NF + c];
                assert!(
                    (fd - an).abs() <= 1e-9 + 1e-9 * fd.abs(),
                    "sample {i} row {row} force {c}: {an} vs {fd}"
                );
                checked += 1;
            }
        }
    }
    assert_eq!(checked, 3 * (4 + NF) * NR);
}

#[test]
fn a_plan_file_with_bad_numbers_is_refused_with_the_field() {
    let good = PlanFile {
        period_s: 1.2,
        speed_mps: 0.8,
        left_phase: 0.5,
        nodes: vec![vec![0.0; 4]; 9],
        forces_n: vec![[0.0; NF]; 4],
    };
    // The good file reads back to its own period and phase (a round trip, not only Ok).
    let plan = StridePlan::from_file(&good).unwrap_or_else(|e| panic!("good plan refused: {e}"));
    assert_eq!(plan.period_s, good.period_s);
    assert_eq!(plan.to_file().left_phase, good.left_phase);
    let mut bad = good.clone();
    bad.period_s = f64::NAN;
    let e = StridePlan::from_file(&bad)
        .expect_err("nan period")
        .to_string();
    assert!(e.contains("period_s"), "{e}");
    let mut bad = good.clone();
    bad.nodes.pop();
    assert!(
        StridePlan::from_file(&bad)
            .expect_err("8 coords")
            .to_string()
            .contains("nodes")
    );
    let mut bad = good.clone();
    bad.forces_n[2][3] = f64::INFINITY;
    assert!(
        StridePlan::from_file(&bad)
            .expect_err("inf")
            .to_string()
            .contains("forces_n")
    );
    let mut bad = good;
    bad.nodes[4][1] = f64::NAN;
    assert!(StridePlan::from_file(&bad).is_err());
}

#[test]
fn a_short_plan_removes_most_of_the_trunk_force_the_human_stride_needs() {
    let plant = problem_parts();
    let (plan, summary) = short_plan(&plant, 10, 50, 15, vec![(1.0, 1.0), (10.0, 3.0)]);
    // The human stride needs 88 N / 108 N / 46 N·m RMS on the trunk with the human's own GRF
    // (issue 10, from the sizing work); the bounds are about a tenth of that, and the
    // plan, recomputed from its own splines (`StridePlan::check`), measures 0.024 / 0.006 N
    // and 0.0015 N·m.
    let c = summary.check;
    eprintln!(
        "plan check {c:?}, deviation {:?}",
        summary.rms_joint_deviation_deg
    );
    assert!(
        c.base_residual_rms[0] < 10.0 && c.base_residual_rms[1] < 10.0,
        "{c:?}"
    );
    assert!(c.base_residual_rms[2] < 2.0, "{c:?}");
    // It stays near the human: measured 1.6–2.9° per joint for this coarse, short solve (the
    // full plan: 1.1–2.0°); 20° would mean it ran away from the human start.
    for d in summary.rms_joint_deviation_deg {
        assert!(d < 20.0, "{d}");
    }
    // The stride time and the left strike are the reference's; a file round trip keeps it.
    approx::assert_abs_diff_eq!(plan.period_s, plant.target.reference().stride_time_s());
    let back = StridePlan::from_file(&plan.to_file()).expect("round trip");
    assert_eq!(back, plan);
}

#[test]
fn a_plan_for_another_stride_is_refused_by_the_walker() {
    use biped_sim::balance::{BalanceSettings, balanced_walker, committed_params};
    let robot = biped_model::Robot::default_robot().expect("robot");
    let (params, _) = committed_params().expect("params");
    let w = balanced_walker(
        &robot,
        GroundChoice::RubberSole,
        0.0,
        params,
        BalanceSettings::default(),
    )
    .expect("walker");
    let other = PlanFile {
        period_s: 1.0,
        speed_mps: 0.8,
        left_phase: 0.5,
        nodes: vec![vec![0.0; 4]; 9],
        forces_n: vec![[0.0; NF]; 4],
    };
    let plan = StridePlan::from_file(&other).expect("plan");
    let e = w.with_plan(plan).expect_err("other stride").to_string();
    assert!(e.contains("plan it for this robot"), "{e}");
}

/// The committed plan (`fixtures/walk/stride_plan.json`, embedded).
fn committed_plan() -> StridePlan {
    biped_sim::balance::embedded_plan().expect("plan")
}

#[test]
fn on_the_plan_the_allocation_with_planned_forces_gives_the_plans_own_torques() {
    // Two code paths: the planner's inverse dynamics minus the sphere forces (eval_sample)
    // and the controller's active-set allocation (Gaussian elimination on the rows without
    // an actuator). On a consistent plan, with the plan's accelerations for the tracked
    // coordinates and its forces, the allocation must return the plan's joint torques.
    use biped_sim::balance::{AllocInput, allocate_torques};
    let plant = problem_parts();
    let plan = committed_plan();
    let check = plan.check(&plant.model, &plant.contact);
    // The committed plan is consistent: its trunk force is below 0.1 N / 0.1 N·m RMS.
    assert!(
        check.base_residual_rms.iter().all(|r| *r < 0.1),
        "{check:?}"
    );
    let mut w = StrideWork::new(&plant.model);
    let mut data = biped_dyn::Data::new(&plant.model);
    let m = plan.node_count();
    let mut worst: f64 = 0.0;
    for i in (0..m).step_by(7) {
        let t = plan.period_s * i as f64 / m as f64;
        let (q, qd, qdd) = plan.state(t);
        let e = biped_sim::stride::eval_sample(
            &plant.model,
            &plant.contact,
            &mut w,
            &q,
            &qd,
            &qdd,
            plan.forces_at(i),
        );
        let id = biped_dyn::inverse_dynamics(&plant.model, &mut data, &q, &qd, &qdd);
        let mut q_contact = [0.0; 9];
        let mut h = [0.0; 9];
        for r in 0..9 {
            q_contact[r] = id[r] - e.q_net[r];
            h[r] = data.cqd[r] + data.g[r];
        }
        let phase = t / plan.period_s;
        let stance = if phase < plan.left_phase { 0 } else { 1 };
        let mut acc = qdd;
        acc[0] = f64::NAN;
        acc[1] = f64::NAN;
        acc[3 + 3 * stance] = f64::NAN;
        let out = allocate_torques(&AllocInput {
            d: &data.d,
            h,
            q_contact,
            acc,
            limit: [1e4; 6],
            stance_hip: Some(3 * stance),
            band: None,
        });
        assert!(!out.singular);
        for j in 0..6 {
            let err = (out.tau[j] - e.q_net[3 + j]).abs();
            // The plan's trunk residual (≤ 0.1 N, 0.01 N·m peak) is what the allocation
            // absorbs through the free coordinates; times levers below 1 m it moves the
            // torques by at most about as much (measured: 4e-5 N·m).
            assert!(
                err < 1e-2,
                "node {i} joint {j}: {} vs {}",
                out.tau[j],
                e.q_net[3 + j]
            );
            worst = worst.max(err);
        }
    }
    eprintln!("largest torque difference {worst:.3e} N·m");
}

#[test]
fn the_committed_plan_fits_the_default_robot_and_not_a_heavier_one() {
    use biped_sim::balance::{BalanceSettings, balanced_walker, committed_params, plan_fits};
    let robot = biped_model::Robot::default_robot().expect("robot");
    let (params, _) = committed_params().expect("params");
    let walker = |r: &biped_model::Robot| {
        balanced_walker(
            r,
            GroundChoice::RubberSole,
            0.0,
            params,
            BalanceSettings::default(),
        )
        .expect("walker")
    };
    let plan = committed_plan();
    assert!(plan_fits(&walker(&robot), &plan));
    // Trunk +20 % (7.3 kg): the plan's forces carry the default weight, so the heavier
    // robot's trunk would need ≈ 7.35 kg × 9.807 m/s² = 72 N more: far over the 1 N of
    // `plan_fits`.
    let mut heavy = robot.clone();
    let dm = 0.2 * heavy.segments.trunk.mass_kg;
    heavy.segments.trunk.mass_kg += dm;
    heavy.total_mass_kg += dm;
    let w = walker(&heavy);
    assert!(!plan_fits(&w, &plan));
    // Closed form: the extra vertical force is dm (g + a_y) with a_y the trunk COM's
    // vertical acceleration, whose mean over a periodic stride is zero (the node moments of
    // a periodic cubic spline sum to zero; the pitch's centripetal part is small): the mean
    // of the y residual over the nodes is dm·g.
    let m = plan.node_count();
    let mean_y = plan
        .net_forces(&w.plant.model, &w.plant.contact)
        .iter()
        .map(|q| q[1])
        .sum::<f64>()
        / m as f64;
    // Measured: 72.0411 N against dm·g = 72.0400 N (1.4e-5 relative): the bound leaves room
    // for the pitch's centripetal part only.
    approx::assert_relative_eq!(mean_y, dm * w.plant.model.gravity_mps2, max_relative = 1e-3);
}

#[test]
fn the_plan_is_identical_on_one_and_two_threads() {
    let plant = problem_parts();
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("pool")
            .install(|| short_plan(&plant, 8, 32, 6, vec![(1.0, 1.0), (10.0, 2.0)]).0)
    };
    // Bit-identical: every sample writes its own rows and every sum runs in sample order.
    assert_eq!(run(1), run(2));
}

#[path = "stride/same_plan.rs"]
mod same_plan;
