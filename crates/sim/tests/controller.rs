//! The sensor-only controller (issue 23): the sensor model against closed forms, the
//! estimator's kinematic velocity against a state whose stance point is at rest, the
//! controller's refusals, and the committed default set walking on its sensors alone.

use biped_contact::{ContactData, SphereForce};
use biped_dyn::{Data, compute_terms, point_velocity};
use biped_sim::balance::estimator::KinematicEstimator;
use biped_sim::balance::sensors::{FEET, SensorModel, Sensors, read_sensors, sole_frame};
use biped_sim::balance::{
    BalanceSettings, Controller, EstimatorChoice, GroundChoice, Quiet, RunOptions, Walker,
    balanced_walker, committed_params, run_balanced,
};

/// The committed default set with its own settings (its torque-rate bound), as `walk` runs it.
fn walker() -> Walker {
    let robot = biped_model::Robot::default_robot().expect("robot");
    let f = biped_sim::balance::parse_tuned(biped_sim::balance::BALANCED_JSON, "balanced.json")
        .expect("the committed set");
    let settings = f.settings_over(BalanceSettings::for_robot(&robot), &robot);
    balanced_walker(
        &robot,
        GroundChoice::RubberSole,
        0.0,
        committed_params().expect("params").0,
        settings,
    )
    .expect("walker")
}

#[test]
fn the_imu_reads_gravity_at_rest_and_the_cop_is_the_moment_balance() {
    let w = walker();
    let (model, contact) = (&w.plant.model, &w.plant.contact);
    let q = model.standing_configuration(0.0);
    let mut data = Data::new(model);
    compute_terms(model, &mut data, &q, &[0.0; 9]);
    // Closed forms: at rest upright the accelerometer reads (0, +g) in the trunk frame.
    let mut cd = ContactData::default();
    // Right foot: 300 N on the heel, 100 N on the toe, straight up at each sphere's lowest
    // point: the CoP is their force-weighted mean along the sole, 3/4 of the way to the heel.
    let bottom = |k: usize| {
        let s = &contact.spheres[k];
        let c = biped_dyn::point_position(model, &data, s.body, s.center_local_m);
        [c[0], c[1] - s.radius_m]
    };
    for (k, f) in [(0usize, 300.0), (1, 100.0)] {
        cd.spheres[k] = SphereForce {
            normal_n: f,
            force_n: [0.0, f],
            point_m: bottom(k),
            ..SphereForce::default()
        };
    }
    let s = read_sensors(
        model,
        contact,
        (&data, &cd),
        (&q, &[0.0; 9], &[0.0; 9]),
        1.5,
    );
    approx::assert_relative_eq!(s.imu_acc[0], 0.0, epsilon = 1e-12);
    approx::assert_relative_eq!(s.imu_acc[1], model.gravity_mps2, max_relative = 1e-12);
    let (o, u, _) = sole_frame(model, contact, &data, 0);
    let along = |p: [f64; 2]| (p[0] - o[0]) * u[0] + (p[1] - o[1]) * u[1];
    let expect = 0.75 * along(bottom(0)) + 0.25 * along(bottom(1));
    approx::assert_relative_eq!(s.foot_cop[0], expect, epsilon = 1e-12);
    // The standing foot is flat: the whole 400 N is normal to the sole, none along it.
    approx::assert_relative_eq!(s.foot_force[0][1], 400.0, max_relative = 1e-9);
    assert!(s.foot_force[0][0].abs() < 1e-6, "{:?}", s.foot_force[0]);
    // The unloaded left foot reads nothing, and a finite CoP.
    assert_eq!(s.foot_force[1], [0.0, 0.0]);
    assert!(s.foot_cop[1].is_finite());
    assert_eq!(s.joint_q, std::array::from_fn(|j| q[3 + j]));
}

#[test]
fn the_kinematic_velocity_is_the_base_velocity_when_the_stance_point_rests() {
    // A state whose right-foot CoP point is at rest (the base velocity solved for it): the
    // estimator's first update (no IMU history) gives back that base velocity.
    let w = walker();
    let (model, contact) = (&w.plant.model, &w.plant.contact);
    let mut q = model.standing_configuration(0.0);
    q[2] = 0.05;
    q[3] = 0.2;
    q[4] = -0.3;
    q[5] = 0.1;
    let mut qd = [0.0, 0.0, 0.3, -0.5, 0.8, 0.2, 0.4, -0.1, 0.6];
    let mut data = Data::new(model);
    compute_terms(model, &mut data, &q, &qd);
    let cop = 0.04;
    let (o, u, _) = sole_frame(model, contact, &data, 0);
    let p = [o[0] + cop * u[0], o[1] + cop * u[1]];
    let vp = point_velocity(&data, FEET[0], p);
    qd[0] = -vp[0];
    qd[1] = -vp[1];
    let mut e = KinematicEstimator::new(model);
    let s = Sensors {
        t: 0.0,
        joint_q: std::array::from_fn(|j| q[3 + j]),
        joint_qd: std::array::from_fn(|j| qd[3 + j]),
        imu_pitch: q[2],
        imu_pitch_rate: qd[2],
        imu_acc: [0.0, model.gravity_mps2],
        foot_force: [[0.0, 500.0], [0.0, 0.0]],
        foot_cop: [cop, 0.0],
    };
    let v = e.update(model, contact, &s);
    approx::assert_relative_eq!(v.qd[0], qd[0], epsilon = 1e-12);
    approx::assert_relative_eq!(v.qd[1], qd[1], epsilon = 1e-12);
    // And the stance point is indeed at rest at the estimate (its base position is the
    // estimator's own: the same point of the foot, elsewhere in the world).
    let (o, u, _) = sole_frame(model, contact, v.data, 0);
    let p = [o[0] + cop * u[0], o[1] + cop * u[1]];
    let vp = point_velocity(v.data, FEET[0], p);
    assert!(vp[0].abs() < 1e-12 && vp[1].abs() < 1e-12, "{vp:?}");
}

#[test]
fn a_delay_returns_the_reading_that_many_steps_old() {
    let mut m = SensorModel::new(0.0, 1, 3);
    let at = |t: f64| Sensors {
        t,
        ..Sensors::default()
    };
    let got: Vec<f64> = (0..8).map(|k| m.measure(at(k as f64)).t).collect();
    // The oldest until the delay has filled, then exactly three steps old.
    assert_eq!(got, vec![0.0, 0.0, 0.0, 0.0, 1.0, 2.0, 3.0, 4.0]);
}

#[test]
fn the_controller_refuses_a_step_before_reset_and_a_non_finite_reading() {
    let mut c = Controller::new(&walker(), 0.2);
    let s = Sensors::default();
    let e = c.step(&s).expect_err("before reset");
    assert!(e.to_string().contains("before reset"), "{e}");
    let mut bad = s;
    bad.imu_acc[1] = f64::NAN;
    let e = c.reset(&bad).expect_err("nan");
    assert!(e.to_string().contains("sensors.imu_acc"), "{e}");
    c.reset(&s).expect("reset");
    bad = s;
    bad.foot_cop[0] = f64::INFINITY;
    let e = c.step(&bad).expect_err("inf");
    assert!(e.to_string().contains("sensors.foot_cop"), "{e}");
    assert_eq!(c.rate_hz(), 10_000.0);
    // Time: a reading at the reset's time is taken, an older one refused, naming `t`.
    let mut later = s;
    later.t = 1.0;
    c.reset(&later).expect("reset at 1 s");
    c.step(&later).expect("the same time");
    let e = c.step(&s).expect_err("back to 0 s");
    assert!(e.to_string().contains("sensors.t"), "{e}");
    assert!(e.to_string().contains("backwards"), "{e}");
}

#[test]
fn the_committed_set_walks_ten_seconds_on_its_sensors_alone() {
    // The default set, its controller fed only by the sensor model of our plant (no true
    // state): it walks 10 s, and the estimator's trunk-velocity error stays small next to
    // the walking speed (≈ 0.8 m/s).
    let w = walker();
    let start = w.initial_state(0.2);
    let mut opts = RunOptions::plain(10.0);
    opts.estimator = EstimatorChoice::Sensors { delay_steps: 0 };
    let r = run_balanced(&w, &start, &opts, &mut Quiet);
    assert!(r.survived(), "{:?} {:?}", r.fall, r.diverged);
    let e = r.estimator_error.expect("sensed run");
    assert_eq!(e.n, r.last.steps);
    let rms = e.rms_mps();
    assert!(rms[0] < 0.1 && rms[1] < 0.1, "{rms:?}");
    let v = r.metrics.speed_mps(r.settle_s).expect("speed");
    assert!((v - 0.786).abs() < 0.1 * 0.786, "speed {v}");
}
