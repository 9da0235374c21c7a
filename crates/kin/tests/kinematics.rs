//! Kinematics against independent references: the report's worked example (eq. 2.4/2.5),
//! the closed form of a 2-link planar arm in both conventions, and central finite
//! differences for the geometric Jacobian.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_3, PI};
use std::path::PathBuf;

use approx::assert_relative_eq;
use biped_kin::{Chain, KinError, geometric_jacobian};
use biped_model::{ChainDesc, DhConvention, JointDesc, LengthUnit};

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures")
        .join(name)
}

fn load(name: &str) -> Chain {
    Chain::new(&ChainDesc::from_file(&fixture(name)).expect("fixture chain parses"))
}

/// Report eq. 2.4 (confirmed there by MATLAB RTB `fkine`, eq. 2.5):
/// q = [0, π/3, 0, 0, π/3, 0, 0] gives T = [[1,0,0,8.66],[0,−1,0,5],[0,0,−1,−15]].
/// The corrected table (docs/errata.md, erratum 11) reproduces it.
#[test]
fn report_example_corrected_table_gives_eq_2_4() {
    let chain = load("report_chain.json");
    let q = [0.0, FRAC_PI_3, 0.0, 0.0, FRAC_PI_3, 0.0, 0.0];
    let t = chain.fk(&q).expect("fk").to_rows();
    let expected = [
        [1.0, 0.0, 0.0, 5.0 * 3f64.sqrt()], // 8.66 printed = 10·sin(60°)
        [0.0, -1.0, 0.0, 5.0],
        [0.0, 0.0, -1.0, -15.0],
        [0.0, 0.0, 0.0, 1.0],
    ];
    for i in 0..4 {
        for j in 0..4 {
            assert_relative_eq!(t[i][j], expected[i][j], epsilon = 1e-12);
        }
    }
}

/// Table 2.1 as printed gives a different pose; the value below was computed with Robotics
/// Toolbox for Python, Pinocchio, MuJoCo and numpy, which agree to 1e-14
/// (`../shared/reference/report-en.md`, erratum 11).
#[test]
fn report_example_printed_table_gives_the_other_pose() {
    let chain = load("report_chain_printed.json");
    let q = [0.0, FRAC_PI_3, 0.0, 0.0, FRAC_PI_3, 0.0, 0.0];
    let t = chain.fk(&q).expect("fk").to_rows();
    let s3 = 3f64.sqrt() / 2.0; // 0.866…
    let expected = [
        [-0.5, 0.0, -s3, -10.0 * 3f64.sqrt()], // −17.3205
        [0.0, -1.0, 0.0, -5.0],
        [-s3, 0.0, 0.5, 0.0],
    ];
    for i in 0..3 {
        for j in 0..4 {
            assert_relative_eq!(t[i][j], expected[i][j], epsilon = 1e-12);
        }
    }
}

/// The example's knee value π/3 is outside Table 2.1's knee range −π…0 (erratum 12): FK
/// accepts it, the limit check names it.
#[test]
fn example_knee_is_outside_its_range() {
    let chain = load("report_chain.json");
    let q = [0.0, FRAC_PI_3, 0.0, 0.0, FRAC_PI_3, 0.0, 0.0];
    // FK itself accepts it (the pose is finite; the range is a separate check).
    let pose = chain
        .fk(&q)
        .unwrap_or_else(|e| panic!("fk refused the example: {e}"));
    assert!(
        pose.translation
            .iter()
            .chain(pose.rotation.iter())
            .all(|x| x.is_finite()),
        "{pose:?}"
    );
    let v = chain.limit_violations(&q);
    assert_eq!(v.len(), 1);
    assert_eq!(v[0].index, 4);
    match chain.check_limits(&q) {
        Err(KinError::OutOfLimits { index, max, .. }) => {
            assert_eq!(index, 4);
            assert_relative_eq!(max, 0.0);
        }
        other => panic!("expected OutOfLimits, got {other:?}"),
    }
}

fn planar_2link(convention: DhConvention, l1: f64, l2: f64) -> Chain {
    let joint = |name: &str, a: f64| JointDesc {
        name: name.into(),
        a,
        alpha_rad: 0.0,
        d: 0.0,
        offset_rad: 0.0,
        min_rad: -PI,
        max_rad: PI,
    };
    // Standard DH puts a_i after joint i; modified puts a(i−1) before it, so the modified
    // chain needs a third (fixed, q = 0) frame to carry l2 to the tip.
    let joints = match convention {
        DhConvention::Standard => vec![joint("j1", l1), joint("j2", l2)],
        DhConvention::Modified => vec![joint("j1", 0.0), joint("j2", l1), joint("tip", l2)],
    };
    Chain::new(&ChainDesc {
        name: "planar2".into(),
        convention,
        length_unit: LengthUnit::Metre,
        note: String::new(),
        joints,
    })
}

/// Closed form of a planar 2-link arm: x = l1 cos q1 + l2 cos(q1+q2), y = l1 sin q1 +
/// l2 sin(q1+q2), orientation q1 + q2, in both conventions.
#[test]
fn planar_two_link_closed_form_both_conventions() {
    let (l1, l2) = (0.7, 0.4);
    for &(q1, q2) in &[(0.3f64, -1.1f64), (2.0, 0.5), (-0.8, 1.7)] {
        let x = l1 * q1.cos() + l2 * (q1 + q2).cos();
        let y = l1 * q1.sin() + l2 * (q1 + q2).sin();
        for conv in [DhConvention::Standard, DhConvention::Modified] {
            let chain = planar_2link(conv, l1, l2);
            let q: Vec<f64> = match conv {
                DhConvention::Standard => vec![q1, q2],
                DhConvention::Modified => vec![q1, q2, 0.0],
            };
            let t = chain.fk(&q).expect("fk");
            assert_relative_eq!(t.translation.x, x, epsilon = 1e-14);
            assert_relative_eq!(t.translation.y, y, epsilon = 1e-14);
            assert_relative_eq!(t.translation.z, 0.0, epsilon = 1e-14);
            assert_relative_eq!(
                t.rotation[(1, 0)].atan2(t.rotation[(0, 0)]),
                (q1 + q2).sin().atan2((q1 + q2).cos()),
                epsilon = 1e-12
            );
        }
    }
}

/// Linear rows of the geometric Jacobian against central differences of the end position
/// (step 1e-6, tolerance 1e-8 ≈ h² · |third derivative|); angular rows against the
/// finite-difference rotation rate ω̂ = Ṙ Rᵀ.
#[test]
fn jacobian_matches_finite_differences() {
    for (name, q) in [
        (
            "report_chain.json",
            vec![0.1, 0.4, -0.3, 0.2, -0.9, 0.15, -0.25],
        ),
        (
            "report_chain_printed.json",
            vec![-0.2, 1.0, 0.5, -0.4, -1.5, 0.3, 0.6],
        ),
        ("robot.json", vec![0.0; 0]),
    ] {
        let chain = if name == "robot.json" {
            let robot = biped_model::Robot::default_robot().expect("default robot");
            Chain::new(&robot.leg_chain)
        } else {
            load(name)
        };
        let q = if q.is_empty() {
            vec![0.3, -0.2, 0.7, 0.1, -1.2, 0.2, -0.1]
        } else {
            q
        };
        let jac = geometric_jacobian(&chain, &q).expect("jacobian");
        let h = 1e-6;
        for i in 0..chain.dof() {
            let mut qp = q.clone();
            let mut qm = q.clone();
            qp[i] += h;
            qm[i] -= h;
            let tp = chain.fk(&qp).expect("fk");
            let tm = chain.fk(&qm).expect("fk");
            let dp = (tp.translation - tm.translation) / (2.0 * h);
            let t0 = chain.fk(&q).expect("fk");
            let dr = (tp.rotation - tm.rotation) / (2.0 * h);
            let w = dr * t0.rotation.transpose();
            let omega = [w[(2, 1)], w[(0, 2)], w[(1, 0)]];
            let scale = chain
                .joints
                .iter()
                .map(|j| j.a.abs() + j.d.abs())
                .sum::<f64>()
                .max(1.0);
            for r in 0..3 {
                assert_relative_eq!(jac[(r, i)], dp[r], epsilon = 1e-8 * scale);
                assert_relative_eq!(jac[(r + 3, i)], omega[r], epsilon = 1e-8);
            }
        }
    }
}

/// A wrong number of joint values and a NaN are typed errors, not panics.
#[test]
fn bad_joint_values_are_errors() {
    let chain = load("report_chain.json");
    assert!(matches!(
        chain.fk(&[0.0; 6]),
        Err(KinError::WrongJointCount {
            expected: 7,
            got: 6,
            ..
        })
    ));
    let mut q = [0.0; 7];
    q[2] = f64::NAN;
    assert!(matches!(
        chain.fk(&q),
        Err(KinError::NonFinite { index: 2, .. })
    ));
    assert!(geometric_jacobian(&chain, &[FRAC_PI_2]).is_err());
}

/// The expanded product of `fk_unchecked` equals the plain product of link transforms
/// (std `sin_cos`, 3×3 multiplications) in both conventions, to 1e-14.
#[test]
fn expanded_fk_equals_plain_product() {
    let robot = biped_model::Robot::default_robot().expect("default robot");
    let mut desc = robot.leg_chain.clone();
    for conv in [DhConvention::Modified, DhConvention::Standard] {
        desc.convention = conv;
        let chain = Chain::new(&desc);
        for s in 0..50 {
            let q: Vec<f64> = (0..7)
                .map(|i| ((s * 7 + i) as f64 * 0.7931).sin() * 3.0)
                .collect();
            let mut t = biped_kin::Pose::IDENTITY;
            for (jd, &qi) in desc.joints.iter().zip(&q) {
                t = t.compose(&biped_kin::link_transform(
                    conv,
                    jd.a,
                    jd.alpha_rad,
                    jd.d,
                    qi + jd.offset_rad,
                ));
            }
            let f = chain.fk_unchecked(&q);
            assert_relative_eq!(f.rotation, t.rotation, epsilon = 1e-14);
            assert_relative_eq!(f.translation, t.translation, epsilon = 1e-14);
            let p = chain.end_position_unchecked(&q);
            assert_relative_eq!(p[0], t.translation.x, epsilon = 1e-14);
        }
    }
}
