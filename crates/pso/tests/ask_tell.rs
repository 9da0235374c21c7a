//! The ask–tell core: bests, history, stopping rules, warm start, bound handling, velocity
//! limit, non-finite costs. Expected values are hand-computed from the update rules in
//! `src/swarm.rs` (report eq. 4.2–4.3) or follow from the definitions.

use approx::assert_relative_eq;
use biped_pso::{
    Boundary, Bounds, Config, Stall, StopReason, Swarm, TestFunction, UpdateForm, Variant,
    minimize, minimize_with,
};

fn sphere_bounds(d: usize) -> Bounds {
    TestFunction::Sphere.bounds(d).expect("valid")
}

#[test]
fn tell_updates_personal_and_global_bests() {
    let cfg = Variant::Constriction
        .config()
        .with_particles(3)
        .with_seed(1);
    let mut s = Swarm::new(sphere_bounds(2), cfg).expect("valid");
    let x0 = s.ask().to_vecs();
    s.tell(&[5.0, 2.0, f64::NAN]).expect("tell");
    assert_eq!(s.best_cost(), 2.0);
    assert_eq!(s.best_position(), x0[1].as_slice());
    assert_eq!(s.personal_best_costs(), &[5.0, 2.0, f64::INFINITY]);
    assert_eq!(s.nonfinite_costs(), 1);
    // Worse costs leave the bests alone; an equal one does not replace (strict <).
    let x1 = s.ask().to_vecs();
    s.tell(&[6.0, 2.0, 1.0]).expect("tell");
    assert_eq!(s.personal_best_costs(), &[5.0, 2.0, 1.0]);
    assert_eq!(s.personal_best_positions().get(1), Some(x0[1].as_slice()));
    assert_eq!(s.best_position(), x1[2].as_slice());
    let h = s.history();
    assert_eq!(h.best_costs(), vec![2.0, 1.0]);
    assert_relative_eq!(h.records[0].mean_cost, 3.5); // mean of the finite costs 5 and 2
    assert_relative_eq!(h.records[1].mean_cost, 3.0);
    assert_eq!(h.records[0].nonfinite, 1);
    assert_eq!(h.records[0].iteration_best_cost, 2.0);
    assert_eq!(s.evaluations(), 6);
}

#[test]
fn first_move_matches_hand_computation() {
    // One particle, standard form, zero initial velocity: after the first tell p = g = x, so
    // v' = w·0 + c1 r1 (x − x) + c2 r2 (x − x) = 0 and x stays. Printed form moves by v_old.
    for update in [UpdateForm::Standard, UpdateForm::Printed] {
        let cfg = Config {
            update,
            ..Variant::Report.config().with_particles(1)
        };
        let mut s = Swarm::new(sphere_bounds(3), cfg).expect("valid");
        let x0 = s.ask().to_vecs();
        s.tell(&[1.0]).expect("tell");
        assert_eq!(s.ask().to_vecs(), x0);
        assert!(s.velocities().as_flat().iter().all(|&v| v == 0.0));
    }
}

#[test]
fn printed_form_moves_by_the_old_velocity() {
    // Two particles; after the first tell particle 0 (cost 1) is the global best and
    // particle 1 (cost 2) is pulled towards it. Standard: x1 moves by v'; printed: by v = 0.
    let run = |update| {
        let cfg = Config {
            update,
            ..Variant::Report.config().with_particles(2).with_seed(5)
        };
        let mut s = Swarm::new(sphere_bounds(2), cfg).expect("valid");
        let x0 = s.ask().to_vecs();
        s.tell(&[1.0, 2.0]).expect("tell");
        (x0, s.ask().to_vecs(), s.velocities().to_vecs())
    };
    let (x0, x_std, v_std) = run(UpdateForm::Standard);
    for j in 0..2 {
        let moved = (x0[1][j] + v_std[1][j]).clamp(-5.12, 5.12);
        assert_relative_eq!(x_std[1][j], moved, epsilon = 1e-15);
        // v' = c2 r2 (g − x) has the sign of g − x.
        assert!(v_std[1][j] * (x0[0][j] - x0[1][j]) >= 0.0);
    }
    let (x0p, x_pr, v_pr) = run(UpdateForm::Printed);
    assert_eq!(x0p, x0);
    assert_eq!(x_pr, x0, "printed form: first move uses v_old = 0");
    assert_eq!(v_pr, v_std, "same random stream, same new velocity");
}

#[test]
fn every_boundary_rule_keeps_particles_in_the_box() {
    // Every rule, with its own and two other velocity rules, under the report's diverging
    // constants (positions up to 1e48 and beyond, non-finite ones included).
    let handlers = [
        None,
        Some(biped_pso::VelocityHandler::Zero),
        Some(biped_pso::VelocityHandler::Adjust),
    ];
    for (boundary, velocity_handler) in Boundary::ALL
        .into_iter()
        .flat_map(|b| handlers.map(|h| (b, h)))
    {
        for update in [UpdateForm::Standard, UpdateForm::Printed] {
            let cfg = Config {
                boundary,
                velocity_handler,
                update,
                ..Variant::Report
                    .config()
                    .with_particles(20)
                    .with_max_iters(100)
            };
            let b = Bounds::new(vec![0.0, -1.0, 10.0], vec![120.0, 1.0, 11.0]).expect("valid");
            let mut s = Swarm::new(b.clone(), cfg).expect("valid");
            while s.stop_reason().is_none() {
                for x in s.ask().iter() {
                    assert!(b.contains(x), "{boundary:?} {update:?}: {x:?}");
                }
                let costs: Vec<f64> = s.ask().iter().map(|x| (x[0] - 60.0).powi(2)).collect();
                s.tell(&costs).expect("tell");
            }
            assert!(s.boundary_hits() > 0, "w = 1, c = 2 must hit the walls");
        }
    }
}

#[test]
fn velocity_limit_is_a_fraction_of_each_range() {
    let cfg = Variant::KennedyEberhart
        .config()
        .with_particles(10)
        .with_max_iters(50);
    let b = Bounds::new(vec![0.0, -1.0], vec![120.0, 1.0]).expect("valid");
    let mut s = Swarm::new(b, cfg).expect("valid");
    assert_eq!(s.velocity_limit(), Some([24.0, 0.4].as_slice())); // 0.2 · (120, 2)
    while s.stop_reason().is_none() {
        for v in s.velocities().iter() {
            assert!(v[0].abs() <= 24.0 && v[1].abs() <= 0.4, "{v:?}");
        }
        let costs: Vec<f64> = s.ask().iter().map(|x| x[0] + x[1]).collect();
        s.tell(&costs).expect("tell");
    }
}

#[test]
fn stopping_rules() {
    let f = TestFunction::Sphere;
    // Target: stops as soon as the best is ≤ 1e-3, well before the budget.
    let mut cfg = Variant::Constriction.config().with_max_iters(1000);
    cfg.target_cost = Some(1e-3);
    let out = minimize(|x| f.eval(x), sphere_bounds(4), cfg).expect("run");
    assert_eq!(out.stop_reason, StopReason::Target);
    assert!(out.best_cost <= 1e-3 && out.iterations < 1000);
    assert!(out.history.records[out.iterations - 2].best_cost > 1e-3);
    // Stall: a constant cost never improves after the first iteration → stops after k more.
    let mut cfg = Variant::Constriction.config().with_max_iters(1000);
    cfg.stall = Some(Stall {
        iterations: 7,
        tolerance: 0.0,
    });
    let out = minimize(|_| 1.0, sphere_bounds(2), cfg).expect("run");
    assert_eq!((out.stop_reason, out.iterations), (StopReason::Stall, 8));
    // Budget; and tell after the stop is an error.
    let cfg = Variant::Spso2011.config().with_max_iters(3);
    let mut s = Swarm::new(sphere_bounds(2), cfg).expect("valid");
    let out = biped_pso::run(&mut s, |x| f.eval(x)).expect("run");
    assert_eq!(
        (out.stop_reason, out.iterations, out.evaluations),
        (StopReason::Budget, 3, 120)
    );
    assert!(matches!(
        s.tell(&[0.0; 40]),
        Err(biped_pso::PsoError::Finished {
            reason: StopReason::Budget
        })
    ));
}

#[test]
fn warm_start_places_the_first_particles() {
    let f = TestFunction::Sphere;
    let cfg = Variant::Constriction
        .config()
        .with_particles(5)
        .with_max_iters(1)
        .with_seed(9);
    let cold = Swarm::new(sphere_bounds(3), cfg.clone()).expect("valid");
    let starts = [vec![0.0, 0.0, 0.0], vec![1.0, -1.0, 0.5]];
    let mut warm = Swarm::with_warm_start(sphere_bounds(3), cfg, &starts).expect("valid");
    assert_eq!(warm.ask().get(0), Some(starts[0].as_slice()));
    assert_eq!(warm.ask().get(1), Some(starts[1].as_slice()));
    // The random particles are the same as without the warm start.
    assert_eq!(warm.ask().get(4), cold.ask().get(4));
    let out = biped_pso::run(&mut warm, |x| f.eval(x)).expect("run");
    assert_eq!(out.best_cost, 0.0);
}

#[test]
fn record_positions_for_fig_4_4() {
    let mut cfg = Variant::Report.config().with_particles(8).with_max_iters(5);
    cfg.record_positions = true;
    let mut s = Swarm::new(Bounds::uniform(12, 0.0, 120.0).expect("valid"), cfg).expect("valid");
    let first = s.ask().to_vecs();
    let out = biped_pso::run(&mut s, |x| x.iter().map(|g| (g - 40.0).powi(2)).sum()).expect("run");
    let kp_left_hip = out.history.coordinate(3).expect("recorded");
    assert_eq!((kp_left_hip.len(), kp_left_hip[0].len()), (5, 8));
    for i in 0..8 {
        assert_eq!(kp_left_hip[0][i], first[i][3]);
    }
    assert_eq!(out.history.coordinate(12), None);
}

#[test]
fn per_worker_state_is_reused_and_results_match() {
    // A cost that needs a scratch buffer: with minimize_with the buffer is made per rayon job.
    let f = TestFunction::Rastrigin;
    let cfg = Variant::Spso2011.config().with_max_iters(20).with_seed(2);
    let a = minimize(|x| f.eval(x), f.bounds(4).expect("4-D"), cfg.clone()).expect("run");
    let b = minimize_with(
        || vec![0.0; 4],
        |buf: &mut Vec<f64>, x: &[f64]| {
            buf.copy_from_slice(x);
            f.eval(buf)
        },
        f.bounds(4).expect("4-D"),
        cfg,
    )
    .expect("run");
    assert_eq!(a, b);
}

#[test]
fn nan_and_infinite_costs_are_worst_and_counted() {
    let cfg = Variant::Constriction
        .config()
        .with_max_iters(30)
        .with_seed(4);
    // Costs are NaN in the left half-space and +∞ on a strip: never chosen as best.
    let cost = |x: &[f64]| {
        if x[0] < 0.0 {
            f64::NAN
        } else if x[1] > 4.0 {
            f64::INFINITY
        } else {
            (x[0] - 1.0).powi(2) + x[1] * x[1]
        }
    };
    let out = minimize(cost, sphere_bounds(2), cfg).expect("run");
    assert!(out.nonfinite_costs > 0);
    let counted: usize = out.history.records.iter().map(|r| r.nonfinite).sum();
    assert_eq!(counted, out.nonfinite_costs);
    assert!(out.best_cost.is_finite() && out.best_x[0] >= 0.0 && out.best_x[1] <= 4.0);
    // All costs NaN: the run completes with an infinite best, never panics.
    let cfg = Variant::Report.config().with_particles(4).with_max_iters(3);
    let out = minimize(|_| f64::NAN, sphere_bounds(2), cfg).expect("run");
    assert_eq!((out.best_cost, out.nonfinite_costs), (f64::INFINITY, 12));
    assert!(out.history.records[0].mean_cost.is_nan());
}
