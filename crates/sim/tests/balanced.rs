//! The balanced free walk (issue 10): only gravity, contact and the six joint torques act;
//! the committed parameters walk; tuning is identical for any thread count; bad parameters
//! are refused with the field named.

use biped_contact::{ContactData, contact_forces};
use biped_dyn::{Data, inverse_dynamics};
use biped_sim::balance::{
    BalanceParams, BalanceRecorder, BalanceSettings, GroundChoice, RunOptions, TuneConfig, Walker,
    balanced_walker, run_balanced, tune,
};

fn committed() -> BalanceParams {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/walk/balanced.json"
    );
    let text = std::fs::read_to_string(path).expect("fixtures/walk/balanced.json");
    let v: serde_json::Value = serde_json::from_str(&text).expect("json");
    serde_json::from_value(v["params"].clone()).expect("params")
}

/// The committed set's settings (its torque-rate bound and step timing, as the walk reads
/// them from the file).
fn committed_settings() -> BalanceSettings {
    let f = biped_sim::balance::parse_tuned(biped_sim::balance::BALANCED_JSON, "balanced.json")
        .expect("the committed set");
    let robot = biped_model::Robot::default_robot().expect("robot");
    f.settings_over(BalanceSettings::default(), &robot)
}

fn walker(p: BalanceParams) -> Walker {
    let robot = biped_model::Robot::default_robot().expect("robot");
    balanced_walker(
        &robot,
        GroundChoice::RubberSole,
        0.0,
        p,
        committed_settings(),
    )
    .expect("walker")
}

#[test]
fn only_gravity_contact_and_the_six_joint_torques_act() {
    // Second method: biped-dyn's inverse dynamics of every recorded row, minus the contact
    // force recomputed by biped-contact at that state, must leave exactly the six recorded
    // torques on the joints and nothing on the base (x, y, pitch): no residual exists.
    let w = walker(committed());
    let start = w.initial_state(0.2);
    let mut rec = BalanceRecorder::new(1, &start);
    let r = run_balanced(&w, &start, &RunOptions::plain(1.0), &mut rec);
    assert!(r.survived(), "{:?}", r.fall);
    let t = rec.to_table("test").expect("table");
    let names = biped_dyn::COORD_NAMES;
    let col = |n: &str| t.column(n).expect(n).to_vec();
    let q: Vec<Vec<f64>> = names.iter().map(|n| col(n)).collect();
    let qd: Vec<Vec<f64>> = names.iter().map(|n| col(&format!("{n}_dot"))).collect();
    let qdd: Vec<Vec<f64>> = names.iter().map(|n| col(&format!("{n}_ddot"))).collect();
    let tau: Vec<Vec<f64>> = biped_sim::JOINT_NAMES
        .iter()
        .map(|n| col(&format!("tau_{n}_Nm")))
        .collect();
    let model = &w.plant.model;
    let mut data = Data::new(model);
    let mut worst_base: f64 = 0.0;
    let mut worst_joint: f64 = 0.0;
    for k in (0..t.len()).step_by(7) {
        let qq: [f64; 9] = std::array::from_fn(|i| q[i][k]);
        let vv: [f64; 9] = std::array::from_fn(|i| qd[i][k]);
        let aa: [f64; 9] = std::array::from_fn(|i| qdd[i][k]);
        let id = inverse_dynamics(model, &mut data, &qq, &vv, &aa);
        let mut qc = [0.0; 9];
        let mut cd = ContactData::default();
        contact_forces(&w.plant.contact, model, &data, &mut cd, &mut qc);
        for i in 0..3 {
            worst_base = worst_base.max((id[i] - qc[i]).abs());
        }
        for j in 0..6 {
            worst_joint = worst_joint.max((id[3 + j] - qc[3 + j] - tau[j][k]).abs());
        }
    }
    // Round-off of a 9×9 solve with forces of ~1e3 N: 1e-6 N (N·m).
    assert!(worst_base < 1e-6, "base residual {worst_base}");
    assert!(worst_joint < 1e-6, "joint mismatch {worst_joint}");
}

#[test]
fn the_committed_parameters_walk_ten_seconds() {
    // Issue 10's first claim on the default robot (the value is the simulation's own).
    let w = walker(committed());
    let r = run_balanced(
        &w,
        &w.initial_state(0.2),
        &RunOptions::plain(10.0),
        &mut biped_sim::balance::Quiet,
    );
    assert!(r.survived(), "fell: {:?} {:?}", r.fall, r.diverged);
    // A walk, not a stand or a shuffle: at least 38 % of the reference's 0.786 m/s over the
    // 10 s (report §1.3), i.e. 3 m.
    assert!(r.distance_m() > 3.0, "distance {}", r.distance_m());
    for (j, f) in r.metrics.commanded_over_limit_fraction().iter().enumerate() {
        assert_eq!(*f, 0.0, "joint {j} commanded over its limit");
    }
    // Contact you can believe: below a third of the 30 mm sphere radius.
    assert!(
        r.metrics.max_penetration_m < 0.010,
        "{}",
        r.metrics.max_penetration_m
    );
}

#[test]
fn the_committed_parameters_walk_sixty_seconds_and_recover_from_a_push() {
    let w = walker(committed());
    let start = w.initial_state(0.2);
    let r = run_balanced(
        &w,
        &start,
        &RunOptions::plain(60.0),
        &mut biped_sim::balance::Quiet,
    );
    assert!(r.survived(), "fell: {:?} {:?}", r.fall, r.diverged);
    // Steady walking: at least the scaled human's cadence (two heel strikes per 1.226 s
    // stride, fixtures/gait/mean_stride.sto: 98 in 60 s), and a speed of at least 38 % of the
    // reference's 0.786 m/s (report §1.3) from the strike positions.
    assert!(r.metrics.strikes.len() >= 98, "{}", r.metrics.strikes.len());
    assert!(r.metrics.speed_mps(2.0).expect("speed") > 0.3);
    // Issue 10's speed target: the reference's own speed (gait::Reference, 0.788 m/s for
    // subject01) within ±5 %, after the first 2 s.
    let v_ref = w.plant.target.reference().speed_mps();
    let v = r.metrics.speed_mps(2.0).expect("speed");
    assert!((v - v_ref).abs() <= 0.05 * v_ref, "speed {v} vs {v_ref}");
    // The push protocol brackets a survivable push both ways (bisection from one snapshot):
    // a zero push survives by the 60 s walk above, so each bound is ≥ 0 and finite.
    let p = biped_sim::balance::push_test(&w, &w.params, &start, &Default::default())
        .expect("push moment reached");
    assert!(p.forward_ns > 0.0 && p.backward_ns > 0.0, "{p:?}");
    // 200 N·s would change the 60 kg robot's speed by 3.3 m/s: beyond any stepping recovery
    // (SIMBICON on this robot: 47 / 36 N·s, simbicon-anchor.md), so a larger bound is a bug.
    assert!(p.forward_ns < 200.0 && p.backward_ns < 200.0, "{p:?}");
}

#[test]
fn tuning_is_identical_for_one_and_two_threads() {
    let w = walker(committed());
    let mut cfg = TuneConfig::standard(7);
    cfg.particles = 4;
    cfg.iterations = 2;
    cfg.window_s = 0.3;
    cfg.start = committed();
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("pool")
            .install(|| tune(&w, &cfg, |_, _| {}).expect("tune"))
    };
    let (a, b) = (run(1), run(2));
    assert_eq!(a.params, b.params);
    assert_eq!(a.best_history, b.best_history);
    // With another plant in the scenarios (a 2° slope), the same holds.
    let robot = biped_model::Robot::default_robot().expect("robot");
    let slope = balanced_walker(
        &robot,
        GroundChoice::RubberSole,
        2f64.to_radians(),
        committed(),
        BalanceSettings::default(),
    )
    .expect("slope walker");
    let run_on = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("pool")
            .install(|| {
                biped_sim::balance::tune_on(&w, std::slice::from_ref(&slope), &cfg, |_, _| {})
                    .expect("tune_on")
            })
    };
    let (c, d) = (run_on(1), run_on(2));
    assert_eq!(c.params, d.params);
    // Scenarios per particle: 2 snapshots + 2 pushes (TuneConfig::standard) + the slope.
    assert_eq!(c.evaluations, cfg.particles * cfg.iterations * 5);
}

#[test]
fn bad_parameters_are_refused_with_their_name() {
    let mut x = committed().to_array();
    x[1] = f64::NAN;
    let e = BalanceParams::from_slice(&x).expect_err("NaN");
    assert!(e.to_string().contains("kp_right_knee"), "{e}");
    let e = BalanceParams::from_slice(&x[..5]).expect_err("short");
    // 12 joint gains, 6 balance parameters, 12 reshaping coefficients (params.rs).
    assert!(e.to_string().contains("expected 30"), "{e}");
    // A file without the reshaping (an older tuned set) reads as the pure human reference.
    let mut v: serde_json::Value = serde_json::to_value(committed()).expect("json");
    v.as_object_mut().expect("object").remove("shape");
    let old: BalanceParams = serde_json::from_value(v).expect("without shape");
    assert_eq!(old.shape, [0.0; 12]);
    let mut s = BalanceSettings::default();
    s.torque_limit_nm[2] = 0.0;
    let robot = biped_model::Robot::default_robot().expect("robot");
    let e = balanced_walker(&robot, GroundChoice::RubberSole, 0.0, committed(), s)
        .expect_err("zero limit");
    assert!(e.to_string().contains("ankle_r"), "{e}");
}

#[test]
fn the_push_scan_tests_successive_strides_the_same_for_any_thread_count() {
    use biped_sim::balance::{PushProtocol, push_scan, push_test};
    let w = walker(committed());
    let start = w.initial_state(0.2);
    // A cheaper protocol than the default (2 s hold, 20 N steps) keeps the test short; the
    // properties do not depend on it.
    let p = PushProtocol {
        hold_s: 2.0,
        tol_n: 20.0,
        max_n: 1000.0,
        ..PushProtocol::default()
    };
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("pool")
            .install(|| push_scan(&w, &w.params, &start, &p, 3).expect("moments reached"))
    };
    let (a, b) = (run(1), run(2));
    assert_eq!(a, b, "the scan depends on the thread count");
    assert_eq!(a.moments.len(), 3);
    // The first moment is the single push test's (the same protocol, the same snapshot).
    let single = push_test(&w, &w.params, &start, &p).expect("moment");
    assert_eq!(a.moments[0], single);
    // One moment per right stance: successive moments one stride apart (the robot's stride
    // here is 0.94 s against the reference's 1.226 s; half to one and a half of the
    // reference's stride brackets it).
    let period = w.stride_time_s();
    for pair in a.moments.windows(2) {
        let dt = pair[1].push_time_s - pair[0].push_time_s;
        assert!(dt > 0.5 * period && dt < 1.5 * period, "{dt} s apart");
    }
    assert!(a.moments[0].push_time_s >= p.after_s);
    // Summary: the minimum is one of the moments', the median lies between min and max.
    for k in 0..2 {
        let v: Vec<f64> = a
            .moments
            .iter()
            .map(|r| [r.forward_ns, r.backward_ns][k])
            .collect();
        let max = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        assert!(v.contains(&a.min_ns[k]));
        assert!(a.min_ns[k] <= a.median_ns[k] && a.median_ns[k] <= max);
    }
}

#[test]
#[allow(clippy::needless_range_loop)] // joints by index, as the metric sums them
fn a_walk_that_falls_before_settling_reports_its_tracking_up_to_the_fall() {
    // A trunk five times heavier on the default set and ±100 N·m falls within 1 s, before
    // the 2 s settling time: the summary gives the RMS over the steps walked (finite, not
    // the 0.0 of no sample), equal to a second computation from the recorded series, and
    // says which window it is.
    let mut robot = biped_model::Robot::default_robot().expect("robot");
    let dm = 4.0 * robot.segments.trunk.mass_kg;
    robot.segments.trunk.mass_kg += dm;
    robot.total_mass_kg += dm;
    let w = balanced_walker(
        &robot,
        GroundChoice::RubberSole,
        0.0,
        committed(),
        BalanceSettings::for_robot(&robot),
    )
    .expect("walker");
    // Second computation through the public observer: every step's joints against the
    // human reference at the controller's clock (the metric's definition, module run.rs).
    struct Sum {
        e2: [f64; 6],
        n: u64,
    }
    impl biped_sim::balance::StepObserver for Sum {
        fn on_step(
            &mut self,
            w: &Walker,
            s: &biped_sim::balance::WalkerState,
            _: &biped_sim::balance::BalanceStep,
            _: &biped_sim::Workspace,
        ) {
            let (qr, _, _) = w.plant.target.joints(s.clock_s);
            for j in 0..6 {
                self.e2[j] += (qr[j] - s.dyn_state.q[3 + j]).powi(2);
            }
            self.n += 1;
        }
    }
    let start = w.initial_state(0.2);
    let mut sum = Sum { e2: [0.0; 6], n: 0 };
    let r = run_balanced(&w, &start, &RunOptions::plain(5.0), &mut sum);
    let (t_fall, _) = r.fall.expect("falls");
    assert!(t_fall < r.settle_s, "fell at {t_fall}");
    assert_eq!(r.metrics.n, 0);
    let (rms, window) = r.metrics.rms_error_reported();
    assert!(window.contains("up to the fall"), "{window}");
    assert_eq!(sum.n, r.metrics.n_all);
    for j in 0..6 {
        let second = (sum.e2[j] / sum.n as f64).sqrt();
        assert!(rms[j].is_finite() && rms[j] > 0.0, "{j}: {}", rms[j]);
        approx::assert_relative_eq!(rms[j], second, max_relative = 1e-12);
    }
    let v = biped_sim::balance::summary_json(&w, &r, None, "heavy", "test", 0.0);
    assert_eq!(v["rms_deg_window"], window);
    assert!(v["rms_deg"]["knee_r"].as_f64().expect("finite") > 0.0);
}
