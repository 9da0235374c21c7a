//! The 3-D recursive Newton–Euler (`biped_sizing::rnea3`) checked three independent ways:
//! 1. Lagrange's equations `τ = d/dt ∂T/∂q̇ − ∂T/∂q + ∂V/∂q`, with T and V from the forward
//!    kinematics alone (no backward pass) and every derivative a central difference, on seeded
//!    random DH chains (modified and standard, random twists, lengths, offsets, masses, COMs
//!    and full inertia tensors) on a moving base of three prismatic joints;
//! 2. closed forms of the static two-link arm under gravity and a tip force;
//! 3. the planar special case: the planar 9-DOF robot as a tree against `biped-dyn`'s planar
//!    inverse dynamics with foot loads (`biped_sizing::inverse_dynamics_with_loads`), and the
//!    robot's 3-D sizing tree in a sagittal motion against the same.

#![allow(clippy::unwrap_used)]

use approx::assert_relative_eq;
use biped_dyn::{Data, Model, NQ};
use biped_model::{ChainDesc, DhConvention, JointDesc, LengthUnit, Robot};
use biped_sizing::{
    AxisFunction, FootLoad2, Frame3, Inertia3, Iso, JointKind, Tree, TreeData, Wrench3, energies3,
    inverse_dynamics_with_loads, planar_tree, rnea3, robot_tree3, tree_from_dh,
};
use rand_chacha::ChaCha8Rng;
use rand_core::{RngCore, SeedableRng};

fn uni(r: &mut ChaCha8Rng, a: f64, b: f64) -> f64 {
    a + (b - a) * (r.next_u64() >> 11) as f64 / (1u64 << 53) as f64
}

/// A random physical inertia: R diag(principal) Rᵀ with triangle-valid principal moments.
fn random_body(r: &mut ChaCha8Rng) -> Inertia3 {
    let (a, b) = (uni(r, 0.01, 0.1), uni(r, 0.01, 0.1));
    let c = uni(r, (a - b).abs() + 0.001, a + b);
    let axis = nalgebra::Vector3::new(uni(r, -1.0, 1.0), uni(r, -1.0, 1.0), uni(r, -1.0, 1.0));
    let rm = biped_sizing::rnea3::rot(axis, uni(r, -3.0, 3.0));
    let i =
        rm * nalgebra::Matrix3::from_diagonal(&nalgebra::Vector3::new(a, b, c)) * rm.transpose();
    Inertia3 {
        mass_kg: uni(r, 0.5, 5.0),
        com_m: [uni(r, -0.2, 0.2), uni(r, -0.2, 0.2), uni(r, -0.2, 0.2)],
        inertia_kgm2: [
            [i[(0, 0)], i[(0, 1)], i[(0, 2)]],
            [i[(1, 0)], i[(1, 1)], i[(1, 2)]],
            [i[(2, 0)], i[(2, 1)], i[(2, 2)]],
        ],
    }
}

fn random_tree(seed: u64, convention: DhConvention) -> Tree {
    let mut r = ChaCha8Rng::seed_from_u64(seed);
    let mut t = Tree {
        frames: Vec::new(),
        coordinates: Vec::new(),
        gravity_mps2: [0.3, -9.81, 0.2],
    };
    // Moving base: three prismatic joints along skewed axes, the last carrying a body.
    for k in 0..3usize {
        let ax = nalgebra::Vector3::new(
            uni(&mut r, -1.0, 1.0),
            uni(&mut r, -1.0, 1.0),
            uni(&mut r, -1.0, 1.0),
        )
        .normalize();
        t.coordinates.push(format!("base{k}"));
        t.frames.push(Frame3 {
            name: format!("base{k}"),
            parent: k.checked_sub(1),
            pre: Iso::identity(),
            kind: JointKind::Prismatic,
            axis: [ax[0], ax[1], ax[2]],
            coordinate: Some(k),
            function: AxisFunction::Linear { a: 1.0, b: 0.0 },
            post: Iso::identity(),
            body: (k == 2).then(|| random_body(&mut r)),
        });
    }
    let joints = (0..5)
        .map(|i| JointDesc {
            name: format!("j{i}"),
            a: uni(&mut r, -0.4, 0.4),
            alpha_rad: uni(&mut r, -3.0, 3.0),
            d: uni(&mut r, -0.4, 0.4),
            offset_rad: uni(&mut r, -1.0, 1.0),
            min_rad: -3.0,
            max_rad: 3.0,
        })
        .collect();
    let chain = ChainDesc {
        name: "random".into(),
        convention,
        length_unit: LengthUnit::Metre,
        note: String::new(),
        joints,
    };
    let bodies: Vec<Option<Inertia3>> = (0..5).map(|_| Some(random_body(&mut r))).collect();
    tree_from_dh(&mut t, &chain, Some(2), &bodies);
    t.validate().unwrap();
    t
}

/// Generalised forces from Lagrange's equations by central differences of T and V.
fn lagrange(t: &Tree, q: &[f64], qd: &[f64], qdd: &[f64]) -> Vec<f64> {
    let n = q.len();
    let d = std::cell::RefCell::new(TreeData::new(t));
    let te = |q: &[f64], qd: &[f64]| energies3(t, &mut d.borrow_mut(), q, qd).unwrap();
    // p_k(q, q̇) = ∂T/∂q̇_k (T is quadratic in q̇: the central difference is exact).
    let p = |q: &[f64], qd: &[f64], k: usize| {
        let h = 1e-3;
        let (mut a, mut b) = (qd.to_vec(), qd.to_vec());
        a[k] += h;
        b[k] -= h;
        (te(q, &a).0 - te(q, &b).0) / (2.0 * h)
    };
    let mut out = vec![0.0; n];
    let ht = 1e-4;
    for k in 0..n {
        let at = |s: f64| -> (Vec<f64>, Vec<f64>) {
            (
                (0..n)
                    .map(|i| q[i] + qd[i] * s + 0.5 * qdd[i] * s * s)
                    .collect(),
                (0..n).map(|i| qd[i] + qdd[i] * s).collect(),
            )
        };
        let (q1, v1) = at(ht);
        let (q0, v0) = at(-ht);
        let dp = (p(&q1, &v1, k) - p(&q0, &v0, k)) / (2.0 * ht);
        let hq = 1e-6;
        let (mut a, mut b) = (q.to_vec(), q.to_vec());
        a[k] += hq;
        b[k] -= hq;
        let (ta, va) = te(&a, qd);
        let (tb, vb) = te(&b, qd);
        out[k] = dp - (ta - tb) / (2.0 * hq) + (va - vb) / (2.0 * hq);
    }
    out
}

#[test]
fn rnea_equals_lagrange_on_random_chains() {
    for (seed, conv) in [
        (1, DhConvention::Modified),
        (2, DhConvention::Standard),
        (3, DhConvention::Modified),
        (4, DhConvention::Standard),
    ] {
        let t = random_tree(seed, conv);
        let mut r = ChaCha8Rng::seed_from_u64(100 + seed);
        let n = t.coordinates.len();
        let q: Vec<f64> = (0..n).map(|_| uni(&mut r, -1.5, 1.5)).collect();
        let qd: Vec<f64> = (0..n).map(|_| uni(&mut r, -2.0, 2.0)).collect();
        let qdd: Vec<f64> = (0..n).map(|_| uni(&mut r, -3.0, 3.0)).collect();
        let mut d = TreeData::new(&t);
        let mut tau = vec![0.0; n];
        rnea3(&t, &mut d, &q, &qd, &qdd, &[], &mut tau).unwrap();
        let lag = lagrange(&t, &q, &qd, &qdd);
        let scale = tau.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for k in 0..n {
            // Finite-difference error ~ (1e-4)² × third derivatives: well below 1e-5 × scale.
            assert!(
                (tau[k] - lag[k]).abs() < 1e-5 * scale,
                "seed {seed} q{k}: RNEA {} vs Lagrange {}",
                tau[k],
                lag[k]
            );
        }
    }
}

#[test]
fn static_two_link_closed_form() {
    // Planar two-link arm in the x-y plane (rotations about z), gravity −y, COMs at lc on the
    // links' x axes, tip force F at the end of link 2:
    // τ1 = g[m1 lc1 c1 + m2 (l1 c1 + lc2 c12)] − (J_tipᵀ F)_1, τ2 = g m2 lc2 c12 − (J_tipᵀ F)_2.
    let (m1, m2, l1, l2, lc1, lc2, g) = (2.0, 1.5, 0.5, 0.4, 0.2, 0.15, 9.81);
    let body = |m: f64, lc: f64| {
        Some(Inertia3 {
            mass_kg: m,
            com_m: [lc, 0.0, 0.0],
            inertia_kgm2: [[0.01, 0.0, 0.0], [0.0, 0.02, 0.0], [0.0, 0.0, 0.03]],
        })
    };
    let joints = vec![
        JointDesc {
            name: "j1".into(),
            a: 0.0,
            alpha_rad: 0.0,
            d: 0.0,
            offset_rad: 0.0,
            min_rad: -3.0,
            max_rad: 3.0,
        },
        JointDesc {
            name: "j2".into(),
            a: l1,
            alpha_rad: 0.0,
            d: 0.0,
            offset_rad: 0.0,
            min_rad: -3.0,
            max_rad: 3.0,
        },
    ];
    let chain = ChainDesc {
        name: "arm".into(),
        convention: DhConvention::Modified,
        length_unit: LengthUnit::Metre,
        note: String::new(),
        joints,
    };
    let mut t = Tree {
        frames: Vec::new(),
        coordinates: Vec::new(),
        gravity_mps2: [0.0, -g, 0.0],
    };
    tree_from_dh(&mut t, &chain, None, &[body(m1, lc1), body(m2, lc2)]);
    let (q1, q2) = (0.4f64, -0.9f64);
    let (c1, c12, s1, s12) = (q1.cos(), (q1 + q2).cos(), q1.sin(), (q1 + q2).sin());
    let tip = [l1 * c1 + l2 * c12, l1 * s1 + l2 * s12, 0.0];
    let f = [3.0, -7.0, 0.0];
    let mut d = TreeData::new(&t);
    let mut tau = [0.0; 2];
    let load = Wrench3 {
        frame: 1,
        force_n: f,
        point_m: tip,
        moment_nm: [0.0; 3],
    };
    rnea3(
        &t,
        &mut d,
        &[q1, q2],
        &[0.0; 2],
        &[0.0; 2],
        &[load],
        &mut tau,
    )
    .unwrap();
    // J_tip columns: z × (tip − o_i).
    let jt1 = -tip[1] * f[0] + tip[0] * f[1];
    let (ox, oy) = (l1 * c1, l1 * s1);
    let jt2 = -(tip[1] - oy) * f[0] + (tip[0] - ox) * f[1];
    assert_relative_eq!(
        tau[0],
        g * (m1 * lc1 * c1 + m2 * (l1 * c1 + lc2 * c12)) - jt1,
        epsilon = 1e-12
    );
    assert_relative_eq!(tau[1], g * m2 * lc2 * c12 - jt2, epsilon = 1e-12);
}

fn random_planar_state(seed: u64) -> ([f64; NQ], [f64; NQ], [f64; NQ], FootLoad2, FootLoad2) {
    let mut r = ChaCha8Rng::seed_from_u64(seed);
    let q: [f64; NQ] = std::array::from_fn(|i| {
        if i < 2 {
            uni(&mut r, -0.5, 1.0)
        } else {
            uni(&mut r, -1.0, 1.0)
        }
    });
    let qd: [f64; NQ] = std::array::from_fn(|_| uni(&mut r, -2.0, 2.0));
    let qdd: [f64; NQ] = std::array::from_fn(|_| uni(&mut r, -5.0, 5.0));
    let mut load = || FootLoad2 {
        force_n: [uni(&mut r, -100.0, 100.0), uni(&mut r, 0.0, 600.0)],
        cop_m: [uni(&mut r, -0.5, 0.5), uni(&mut r, -0.1, 0.1)],
        free_moment_nm: uni(&mut r, -5.0, 5.0),
    };
    let (a, b) = (load(), load());
    (q, qd, qdd, a, b)
}

fn wrench(frame: usize, l: &FootLoad2) -> Wrench3 {
    Wrench3 {
        frame,
        force_n: [l.force_n[0], l.force_n[1], 0.0],
        point_m: [l.cop_m[0], l.cop_m[1], 0.0],
        moment_nm: [0.0, 0.0, l.free_moment_nm],
    }
}

#[test]
fn planar_special_case_equals_planar_inverse_dynamics() {
    let robot = Robot::default_robot().unwrap();
    let model = Model::new(&robot).unwrap();
    let mut data = Data::new(&model);
    let t = planar_tree(&robot);
    // The 3-D sizing tree of the same robot without its 3-D tensors (so Izz is the planar one).
    let mut flat = robot.clone();
    for seg in [
        &mut flat.segments.trunk,
        &mut flat.segments.thigh,
        &mut flat.segments.shank,
        &mut flat.segments.foot,
    ] {
        seg.inertia_3d_kgm2 = None;
    }
    let t3 = robot_tree3(&flat);
    let (mut d, mut d3) = (TreeData::new(&t), TreeData::new(&t3));
    let (foot_r, foot_l) = (t.frame("ankle_r").unwrap(), t.frame("ankle_l").unwrap());
    let (f3r, f3l) = (t3.frame("foot_r").unwrap(), t3.frame("foot_l").unwrap());
    for seed in 0..5 {
        let (q, qd, qdd, lr, ll) = random_planar_state(seed);
        let planar =
            inverse_dynamics_with_loads(&model, &mut data, &q, &qd, &qdd, Some(&lr), Some(&ll));
        let mut tau = vec![0.0; NQ];
        rnea3(
            &t,
            &mut d,
            &q,
            &qd,
            &qdd,
            &[wrench(foot_r, &lr), wrench(foot_l, &ll)],
            &mut tau,
        )
        .unwrap();
        for k in 0..NQ {
            assert_relative_eq!(tau[k], planar[k], epsilon = 1e-9, max_relative = 1e-11);
        }
        // The 3-D sizing tree with only the sagittal coordinates moving (its lateral offsets
        // do not enter the sagittal moments).
        let n3 = t3.coordinates.len();
        let map = |x: &[f64; NQ]| {
            let mut v = vec![0.0; n3];
            let ix = |n: &str| t3.coordinate(n).unwrap();
            v[ix("pelvis_tx")] = x[0];
            v[ix("pelvis_ty")] = x[1];
            v[ix("pelvis_tilt")] = x[2];
            for (k, n) in [
                "hip_flexion_r",
                "knee_angle_r",
                "ankle_angle_r",
                "hip_flexion_l",
                "knee_angle_l",
                "ankle_angle_l",
            ]
            .iter()
            .enumerate()
            {
                v[ix(n)] = x[3 + k];
            }
            v
        };
        let mut tau3 = vec![0.0; n3];
        rnea3(
            &t3,
            &mut d3,
            &map(&q),
            &map(&qd),
            &map(&qdd),
            &[wrench(f3r, &lr), wrench(f3l, &ll)],
            &mut tau3,
        )
        .unwrap();
        let back = map(&std::array::from_fn(|k| k as f64));
        for (i, v) in back.iter().enumerate() {
            if *v > 0.0 || i == t3.coordinate("pelvis_tx").unwrap() {
                let k = *v as usize;
                assert_relative_eq!(tau3[i], planar[k], epsilon = 1e-9, max_relative = 1e-11);
            }
        }
    }
}
