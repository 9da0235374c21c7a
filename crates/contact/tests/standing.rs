//! The robot on its four spheres (report §3.5): J_GRFᵀ F_GRF against the power balance
//! Q·q̇ = Σ F·v at the contact points, and a drop-and-stand run whose static state is
//! checked against independent closed forms: the normal forces carry the weight (ΣF_N = Mg),
//! the heel/toe split follows the lever rule about the whole-body COM, and each sphere's
//! penetration is (F/k)^(2/3).
#![allow(clippy::unwrap_used, clippy::needless_range_loop)] // tests: unwrap is the assertion; indices mirror the equations

use approx::assert_relative_eq;
use biped_contact::{
    ContactModel, ContactParams, FootContact, Ground, balanced_stance, contact_forces,
    static_penetration,
};
use biped_dyn::{
    Data, GeneralisedForce, Integrator, Method, Model, NQ, State, center_of_mass, kinematics,
    point_jacobian, point_velocity, step,
};

fn setup() -> (Model, ContactModel, Data) {
    let model = Model::new(&biped_model::Robot::default_robot().unwrap()).unwrap();
    let cm = ContactModel::new(
        &model,
        ContactParams::scone_h0918m(),
        Ground::new(0.05, 0.1).unwrap(),
    )
    .unwrap();
    let data = Data::new(&model);
    (model, cm, data)
}

#[test]
fn generalised_force_matches_contact_power_and_jacobian_transpose() {
    let (model, cm, mut data) = setup();
    let mut q = model.standing_configuration(0.05);
    q[1] -= 0.008; // penetrate a little
    q[2] = 0.05;
    q[5] = -0.1;
    q[8] = 0.15;
    let qd = [0.2, -0.1, 0.3, -0.5, 0.4, 1.0, 0.2, -0.3, -0.7];
    kinematics(&model, &mut data, &q, &qd);
    let mut out = Default::default();
    let mut qg = [0.0; NQ];
    contact_forces(&cm, &model, &data, &mut out, &mut qg);
    let mut power = 0.0;
    let mut jtf = [0.0; NQ];
    let mut loaded = 0;
    for (k, s) in out.spheres.iter().enumerate() {
        if s.normal_n == 0.0 {
            continue;
        }
        loaded += 1;
        let body = cm.spheres[k].body;
        let v = point_velocity(&data, body, s.point_m);
        power += s.force_n[0] * v[0] + s.force_n[1] * v[1];
        let mut j = [[0.0; NQ]; 2];
        point_jacobian(&data, body, s.point_m, &mut j);
        for i in 0..NQ {
            jtf[i] += j[0][i] * s.force_n[0] + j[1][i] * s.force_n[1];
        }
    }
    assert!(loaded >= 2, "test configuration must load spheres");
    let qpow: f64 = (0..NQ).map(|i| qg[i] * qd[i]).sum();
    assert_relative_eq!(qpow, power, max_relative = 1e-12);
    for i in 0..NQ {
        assert_relative_eq!(qg[i], jtf[i], epsilon = 1e-9);
    }
}

#[test]
fn robot_settles_with_static_penetration_of_hunt_crossley() {
    let model = Model::new(&biped_model::Robot::default_robot().unwrap()).unwrap();
    let cm = ContactModel::new(&model, ContactParams::scone_h0918m(), Ground::flat()).unwrap();
    let mut data = Data::new(&model);
    let mut contact = FootContact::new(&cm);
    // Locked joints would tip over: on these soft spheres the support's rotational
    // stiffness Σ k_i a_i² (≈ 340 N·m/rad) is below M·g·h (≈ 440 N·m/rad). So: hips and
    // knees held by a stiff PD at zero, the ankles by an ankle strategy (PD on the shank's
    // absolute angle to the balanced lean) plus a mild joint PD. Dropped from 5 mm.
    let (phi, q0) = balanced_stance(&model, &mut data, 0.005);
    let mut forces =
        |m: &Model, d: &Data, t: f64, q: &[f64; NQ], qd: &[f64; NQ], out: &mut [f64; NQ]| {
            contact.add(m, d, t, q, qd, out);
            for i in [3, 4, 6, 7] {
                out[i] += -3000.0 * q[i] - 30.0 * qd[i];
            }
            for (i, shank) in [(5, 2), (8, 5)] {
                out[i] += 3000.0 * (d.theta[shank] + phi) + 600.0 * d.omega[shank]
                    - 300.0 * (q[i] - phi)
                    - 5.0 * qd[i];
            }
        };
    let mut s = State {
        t: 0.0,
        q: q0,
        qd: [0.0; NQ],
    };
    let integ = Integrator::new(Method::Rk4, 2e-4).unwrap();
    for _ in 0..15_000 {
        step(&model, &mut data, &integ, &mut s, &mut forces).unwrap();
    }
    kinematics(&model, &mut data, &s.q, &s.qd);
    let mut out = Default::default();
    let mut qg = [0.0; NQ];
    contact_forces(&cm, &model, &data, &mut out, &mut qg);
    let weight = model.total_mass_kg * model.gravity_mps2;
    let total: f64 = out.spheres.iter().map(|s| s.normal_n).sum();
    // At rest the ground carries the weight (Newton), to the residual velocity's damping.
    assert_relative_eq!(total, weight, max_relative = 1e-4);
    assert!(
        s.qd.iter().all(|v| v.abs() < 1e-3),
        "not at rest: {:?}",
        s.qd
    );
    let k = cm.params.stiffness_n_per_m1_5;
    for sph in &out.spheres {
        assert!(sph.normal_n > 0.0);
        // Hunt–Crossley at rest: δ = (F/k)^(2/3).
        assert_relative_eq!(
            sph.depth_m,
            static_penetration(&cm.params, sph.normal_n),
            max_relative = 1e-3
        );
        assert_relative_eq!(sph.normal_n, k * sph.depth_m.powf(1.5), max_relative = 1e-3);
    }
    // Lever rule: per foot F_toe/(F_heel+F_toe) = (x_c − x_heel)/(x_toe − x_heel), with the
    // whole-body COM and the contact points (a rigid body on two supports per foot).
    let c = center_of_mass(&model, &data);
    for foot in 0..2 {
        let (h, t) = (&out.spheres[2 * foot], &out.spheres[2 * foot + 1]);
        let share = t.normal_n / (h.normal_n + t.normal_n);
        let lever = (c[0] - h.point_m[0]) / (t.point_m[0] - h.point_m[0]);
        assert_relative_eq!(share, lever, epsilon = 2e-3);
        let cop = out.feet[foot].cop_m.unwrap();
        assert_relative_eq!(cop[0], c[0], epsilon = 1e-3);
        println!(
            "foot {foot}: heel {:.2} N δ {:.3} mm, toe {:.2} N δ {:.3} mm, CoP x {:.4} m, COM x {:.4} m",
            h.normal_n,
            h.depth_m * 1e3,
            t.normal_n,
            t.depth_m * 1e3,
            cop[0],
            c[0]
        );
    }
    // The COM is centred over the feet, so the load is near-equal and the mean penetration
    // is near (Mg/4k)^(2/3) (contact-control-pso.md §1: ≈ 9 mm in double support).
    let mean: f64 = out.spheres.iter().map(|s| s.depth_m).sum::<f64>() / 4.0;
    assert!((0.008..0.010).contains(&mean), "mean penetration {mean} m");
    assert_relative_eq!(
        mean,
        static_penetration(&cm.params, weight / 4.0),
        max_relative = 0.05
    );
}
