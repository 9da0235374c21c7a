//! Bad input gives a typed error, never a panic: a non-physical robot, a wrong-length q, a
//! non-finite state (with its time), a step size ≤ 0, an energy runaway.
#![allow(clippy::unwrap_used, clippy::needless_range_loop)] // tests: unwrap is the assertion; indices mirror the equations

use biped_dyn::{DynError, Integrator, Method, Model, NQ, State, step, to_array};

fn model() -> Model {
    Model::new(&biped_model::Robot::default_robot().unwrap()).unwrap()
}

#[test]
fn non_physical_robot_is_refused_with_the_field() {
    let mut robot = biped_model::Robot::default_robot().unwrap();
    robot.segments.shank.inertia_kgm2 = -0.02;
    let err = Model::new(&robot).unwrap_err();
    assert!(matches!(err, DynError::Model(_)));
    assert!(
        err.to_string().contains("segments.shank.inertia_kgm2"),
        "{err}"
    );
    let mut robot = biped_model::Robot::default_robot().unwrap();
    robot.segments.thigh.mass_kg = f64::NAN;
    assert!(Model::new(&robot).is_err());
}

#[test]
fn wrong_length_q_is_refused() {
    let err = to_array("q", &[0.0; 7]).unwrap_err();
    assert!(
        matches!(
            err,
            DynError::WrongLength {
                got: 7,
                expected: 9,
                ..
            }
        ),
        "{err}"
    );
    let err = State::from_slices(0.0, &[0.0; 9], &[0.0; 10]).unwrap_err();
    assert!(err.to_string().contains("qd"), "{err}");
}

#[test]
fn non_finite_state_reports_coordinate_and_time() {
    let m = model();
    let mut data = biped_dyn::Data::new(&m);
    let integ = Integrator::new(Method::ExplicitEuler, 1e-4).unwrap();
    let mut q = m.standing_configuration(0.0);
    q[4] = f64::NAN;
    let mut s = State {
        t: 0.25,
        q,
        qd: [0.0; NQ],
    };
    let err = step(&m, &mut data, &integ, &mut s, &mut biped_dyn::NoForce).unwrap_err();
    match err {
        DynError::NonFinite { index, name, t, .. } => {
            assert_eq!((index, name), (4, "q_rk"));
            assert_eq!(t, 0.25);
        }
        e => panic!("unexpected {e}"),
    }
    assert!(State::from_slices(0.0, &[f64::INFINITY; 9], &[0.0; 9]).is_err());
    // A non-finite generalised force is caught too.
    let mut s = State {
        t: 0.0,
        q: m.standing_configuration(0.0),
        qd: [0.0; NQ],
    };
    let mut bad =
        |_: &Model, _: &biped_dyn::Data, _: f64, _: &[f64; 9], _: &[f64; 9], o: &mut [f64; 9]| {
            o[5] = f64::NAN
        };
    let err = step(&m, &mut data, &integ, &mut s, &mut bad).unwrap_err();
    assert!(
        matches!(
            err,
            DynError::NonFinite {
                what: "Q",
                index: 5,
                ..
            }
        ),
        "{err}"
    );
}

#[test]
fn step_size_must_be_positive() {
    for dt in [0.0, -1e-4, f64::NAN, f64::INFINITY] {
        let err = Integrator::new(Method::Rk4, dt).unwrap_err();
        assert!(matches!(err, DynError::BadStep { .. }), "{err}");
    }
    assert!(
        Integrator::new(Method::Rk4, 1e-4)
            .unwrap()
            .with_max_kinetic_energy(-1.0)
            .is_err()
    );
}

#[test]
fn diverging_pd_reports_energy_runaway_with_time() {
    // Explicit Euler on a stiff ankle damper: dt·Kd/I ≫ 2 diverges (contact-control-pso.md
    // §2); the step must stop with a typed error instead of producing NaN.
    let m = model();
    let mut data = biped_dyn::Data::new(&m);
    let integ = Integrator::new(Method::ExplicitEuler, 1e-3)
        .unwrap()
        .with_max_kinetic_energy(1e4)
        .unwrap();
    let mut s = State {
        t: 0.0,
        q: m.standing_configuration(1.0),
        qd: [0.0; NQ],
    };
    s.qd[5] = 0.1;
    let mut pd =
        |_: &Model, _: &biped_dyn::Data, _: f64, q: &[f64; 9], qd: &[f64; 9], o: &mut [f64; 9]| {
            for i in 3..9 {
                o[i] -= 100.0 * q[i] + 500.0 * qd[i];
            }
        };
    let mut last = Ok(());
    for _ in 0..10_000 {
        last = step(&m, &mut data, &integ, &mut s, &mut pd);
        if last.is_err() {
            break;
        }
    }
    let err = last.unwrap_err();
    assert!(
        matches!(
            err,
            DynError::EnergyRunaway { .. } | DynError::NonFinite { .. }
        ),
        "{err}"
    );
    assert!(
        s.q.iter().all(|v| v.is_finite()),
        "state kept at the last good step"
    );
    println!("{err}");
}
