//! `step_with_terms` (the step of a caller that evaluated the terms first) is `step` to the
//! last bit: same state after a step from a generic state with a state-dependent force, for
//! both one-evaluation methods; RK4 and a non-finite force are refused with the state kept.

use biped_dyn::{
    Data, DynError, Integrator, Method, Model, State, compute_terms, step, step_with_terms,
};

fn setup() -> (Model, State) {
    let robot = biped_model::Robot::default_robot().expect("robot");
    let model = Model::new(&robot).expect("model");
    let mut q = model.standing_configuration(0.0);
    // A generic state: every coordinate off its standing value, every rate non-zero.
    for (i, x) in q.iter_mut().enumerate() {
        *x += 0.03 * (i as f64 + 1.0).sin();
    }
    let qd: [f64; 9] = std::array::from_fn(|i| 0.2 * (i as f64 + 0.5).cos());
    (model, State { t: 0.25, q, qd })
}

/// A force that depends on the data (the kinematics at the state), as a controller's does.
fn force(data: &Data) -> [f64; 9] {
    std::array::from_fn(|i| 5.0 * data.g[i].signum() + 0.1 * data.cqd[i])
}

#[test]
fn one_step_equals_step_bit_for_bit() {
    for method in [Method::SemiImplicitEuler, Method::ExplicitEuler] {
        let (model, s0) = setup();
        let integ = Integrator::new(method, 1e-4).expect("integrator");
        let mut a = s0;
        let mut da = Data::new(&model);
        step(
            &model,
            &mut da,
            &integ,
            &mut a,
            &mut |_: &Model, d: &Data, _: f64, _: &[f64; 9], _: &[f64; 9], out: &mut [f64; 9]| {
                let f = force(d);
                for i in 0..9 {
                    out[i] += f[i];
                }
            },
        )
        .expect("step");
        let mut b = s0;
        let mut db = Data::new(&model);
        compute_terms(&model, &mut db, &b.q, &b.qd);
        let f = force(&db);
        let mut qf = [0.0; 9];
        for i in 0..9 {
            qf[i] += f[i];
        }
        step_with_terms(&model, &mut db, &integ, &mut b, &qf).expect("step_with_terms");
        assert_eq!(a, b, "{method:?}");
        assert_eq!(da.qdd, db.qdd);
    }
}

#[test]
fn rk4_and_a_non_finite_force_are_refused_with_the_state_kept() {
    let (model, s0) = setup();
    let mut d = Data::new(&model);
    compute_terms(&model, &mut d, &s0.q, &s0.qd);
    let rk4 = Integrator::new(Method::Rk4, 1e-4).expect("integrator");
    let mut s = s0;
    let e = step_with_terms(&model, &mut d, &rk4, &mut s, &[0.0; 9]).expect_err("rk4");
    assert!(
        matches!(
            e,
            DynError::BadSetting {
                field: "method",
                ..
            }
        ),
        "{e}"
    );
    assert_eq!(s, s0);
    let euler = Integrator::new(Method::SemiImplicitEuler, 1e-4).expect("integrator");
    let mut qf = [0.0; 9];
    qf[4] = f64::NAN;
    let e = step_with_terms(&model, &mut d, &euler, &mut s, &qf).expect_err("nan");
    assert!(e.to_string().contains("Q[4]"), "{e}");
    assert_eq!(s, s0);
}
