//! Tests of the dual active-set QP against two independent answers: an exhaustive search
//! over active sets (each solved as an equality-constrained KKT system by nalgebra's LU),
//! and the KKT conditions themselves.

use super::*;
use nalgebra::{DMatrix, DVector};
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{RngCore, SeedableRng};

fn unit(rng: &mut ChaCha8Rng) -> f64 {
    (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
}

/// A random strictly convex QP with `n` unknowns, `ne` equalities, `ni` inequalities.
fn random_qp(rng: &mut ChaCha8Rng, n: usize, ne: usize, ni: usize) -> DenseQp {
    let mut qp = DenseQp::default();
    qp.reset(n);
    // G = MᵀM + 0.1 I.
    let m: Vec<Vec<f64>> = (0..n)
        .map(|_| (0..n).map(|_| unit(rng)).collect())
        .collect();
    for i in 0..n {
        for j in 0..n {
            qp.g[i][j] = (0..n).map(|k| m[k][i] * m[k][j]).sum::<f64>();
        }
        qp.g[i][i] += 0.1;
        qp.c[i] = 3.0 * unit(rng);
    }
    // A random point x0 satisfies every constraint (equalities exactly, inequalities with
    // a random slack), so the problem is feasible.
    let x0: Vec<f64> = (0..n).map(|_| unit(rng)).collect();
    for k in 0..ne + ni {
        let mut row = [0.0; QP_MAX_N];
        for v in row.iter_mut().take(n) {
            *v = unit(rng);
        }
        let ax0: f64 = (0..n).map(|i| row[i] * x0[i]).sum();
        let b = if k < ne {
            ax0
        } else {
            ax0 - 0.5 * unit(rng).abs()
        };
        qp.push(&row, b, k < ne).expect("test setup");
    }
    qp
}

fn objective(qp: &DenseQp, x: &[f64]) -> f64 {
    let n = qp.n;
    let mut f = 0.0;
    for i in 0..n {
        f += qp.c[i] * x[i];
        for j in 0..n {
            f += 0.5 * x[i] * qp.g[i][j] * x[j];
        }
    }
    f
}

/// Exhaustive search: the KKT point of every active set with λ ≥ 0 that is feasible.
fn brute_force(qp: &DenseQp) -> Option<Vec<f64>> {
    let (n, ne, nc) = (qp.n, qp.n_eq, qp.n_c);
    let ni = nc - ne;
    let mut best: Option<(f64, Vec<f64>)> = None;
    for mask in 0u32..(1 << ni) {
        let set: Vec<usize> = (0..ne)
            .chain((0..ni).filter(|k| mask & (1 << k) != 0).map(|k| ne + k))
            .collect();
        let na = set.len();
        if na > n {
            continue;
        }
        let mut k = DMatrix::<f64>::zeros(n + na, n + na);
        let mut rhs = DVector::<f64>::zeros(n + na);
        for i in 0..n {
            for j in 0..n {
                k[(i, j)] = qp.g[i][j];
            }
            rhs[i] = -qp.c[i];
        }
        for (r, &ci) in set.iter().enumerate() {
            for j in 0..n {
                k[(n + r, j)] = qp.a[ci][j];
                k[(j, n + r)] = -qp.a[ci][j];
            }
            rhs[n + r] = qp.b[ci];
        }
        let Some(sol) = k.lu().solve(&rhs) else {
            continue;
        };
        let x: Vec<f64> = (0..n).map(|i| sol[i]).collect();
        let dual_ok = set
            .iter()
            .enumerate()
            .all(|(r, &ci)| ci < ne || sol[n + r] >= -1e-9);
        let primal_ok =
            (ne..nc).all(|ci| (0..n).map(|j| qp.a[ci][j] * x[j]).sum::<f64>() >= qp.b[ci] - 1e-9);
        if dual_ok && primal_ok {
            let f = objective(qp, &x);
            if best.as_ref().is_none_or(|(bf, _)| f < *bf) {
                best = Some((f, x));
            }
        }
    }
    best.map(|(_, x)| x)
}

#[test]
fn matches_an_exhaustive_search_over_active_sets() {
    // 300 random problems, 2–6 unknowns, up to 2 equalities and 8 inequalities; the two
    // methods agree to 1e-7 (both are exact up to round-off; the tolerance covers the
    // conditioning of the random KKT systems).
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let mut with_active = 0;
    for case in 0..300 {
        let n = 2 + case % 5;
        let ne = (case / 5) % 3;
        let ne = ne.min(n - 1);
        let ni = 1 + (case / 15) % 8;
        let qp = random_qp(&mut rng, n, ne, ni);
        let sol = solve_qp(&qp, 100).expect("feasible by construction");
        let reference = brute_force(&qp).expect("a feasible problem has a KKT point");
        for i in 0..n {
            assert!(
                (sol.x[i] - reference[i]).abs() < 1e-7,
                "case {case}: x[{i}] {} vs {}",
                sol.x[i],
                reference[i]
            );
        }
        if sol.n_active > ne {
            with_active += 1;
        }
    }
    // The test means something only if many solutions have active inequalities.
    assert!(
        with_active > 100,
        "only {with_active} problems had an active inequality"
    );
}

#[test]
fn satisfies_the_kkt_conditions() {
    // Stationarity G x + c = Σ u_i a_i over the active set, u ≥ 0 on inequalities,
    // feasibility, complementarity: to 1e-9 on random problems.
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    for case in 0..100 {
        let n = 3 + case % 10;
        let qp = random_qp(&mut rng, n, 1 + case % 2, 6 + case % 20);
        let sol = solve_qp(&qp, 200).expect("feasible by construction");
        let x = &sol.x;
        for i in 0..n {
            let mut g = qp.c[i] + (0..n).map(|j| qp.g[i][j] * x[j]).sum::<f64>();
            for k in 0..sol.n_active {
                g -= sol.multiplier[k] * qp.a[sol.active[k]][i];
            }
            assert!(g.abs() < 1e-9, "case {case}: stationarity {g}");
        }
        for k in 0..sol.n_active {
            let ci = sol.active[k];
            let s = dot(n, &qp.a[ci], x) - qp.b[ci];
            assert!(s.abs() < 1e-9, "case {case}: active {ci} slack {s}");
            if ci >= qp.n_eq {
                assert!(sol.multiplier[k] >= -1e-12, "case {case}: multiplier");
            }
        }
        for ci in qp.n_eq..qp.n_c {
            assert!(
                dot(n, &qp.a[ci], x) - qp.b[ci] > -1e-9,
                "case {case}: infeasible"
            );
        }
    }
}

#[test]
fn closed_form_box_projection() {
    // min ½‖x − p‖² s.t. lo ≤ x ≤ hi is the clamp of p (closed form).
    let mut qp = DenseQp::default();
    qp.reset(3);
    let p = [2.0, -3.0, 0.5];
    for i in 0..3 {
        qp.g[i][i] = 1.0;
        qp.c[i] = -p[i];
        let mut e = [0.0; QP_MAX_N];
        e[i] = 1.0;
        qp.push(&e, -1.0, false).expect("test setup");
        e[i] = -1.0;
        qp.push(&e, -1.0, false).expect("test setup");
    }
    let sol = solve_qp(&qp, 20).expect("test setup");
    for i in 0..3 {
        assert!((sol.x[i] - p[i].clamp(-1.0, 1.0)).abs() < 1e-14);
    }
    assert_eq!(sol.n_active, 2);
}

#[test]
fn infeasible_and_malformed_problems_are_errors() {
    let mut qp = DenseQp::default();
    qp.reset(1);
    qp.g[0][0] = 1.0;
    let mut e = [0.0; QP_MAX_N];
    e[0] = 1.0;
    qp.push(&e, 1.0, false).expect("test setup"); // x ≥ 1
    e[0] = -1.0;
    qp.push(&e, 0.0, false).expect("test setup"); // x ≤ 0
    assert!(matches!(solve_qp(&qp, 20), Err(QpError::Infeasible(_))));
    qp.g[0][0] = -1.0;
    assert!(matches!(
        solve_qp(&qp, 20),
        Err(QpError::NotPositiveDefinite(0))
    ));
    qp.g[0][0] = f64::NAN;
    assert!(solve_qp(&qp, 20).is_err());
    let mut eq_after = DenseQp::default();
    eq_after.reset(1);
    eq_after.push(&e, 0.0, false).expect("test setup");
    assert!(eq_after.push(&e, 0.0, true).is_err());
}
