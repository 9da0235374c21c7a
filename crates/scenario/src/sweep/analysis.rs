//! What an engineer reads off a sweep:
//!
//! * the **Pareto front** of two minimised columns: the variants no other variant beats in
//!   both (x_j ≤ x_i and y_j ≤ y_i, one strictly);
//! * the **sensitivity** of each metric to each numeric parameter: standardised regression
//!   coefficients SRC_k = b_k σ_k / σ_y of the least-squares fit y = b_0 + Σ b_k x_k over the
//!   successful variants (Saltelli et al. 2008, *Global Sensitivity Analysis*, §1.2.5), with
//!   the fit's R². For a near-linear response (R² close to 1), SRC_k² is the share of the
//!   variance of y due to parameter k; a low R² says the response is not linear and the SRCs
//!   are only a rough ranking.

use serde::Serialize;

use crate::sweep::eval::Row;
use crate::sweep::table::value_f64;

/// Indices (into `rows`) of the Pareto-optimal successful rows for `x` and `y`, each
/// minimised (or maximised with `x_max`, `y_max`), sorted by x.
pub fn pareto_front(rows: &[Row], x: &str, y: &str, x_max: bool, y_max: bool) -> Vec<usize> {
    let sx = if x_max { -1.0 } else { 1.0 };
    let sy = if y_max { -1.0 } else { 1.0 };
    let pts: Vec<(usize, f64, f64)> = rows
        .iter()
        .enumerate()
        .filter(|(_, r)| r.status == "ok")
        .filter_map(|(i, r)| Some((i, sx * value_f64(r, x)?, sy * value_f64(r, y)?)))
        .collect();
    let mut front: Vec<(usize, f64, f64)> = pts
        .iter()
        .filter(|&&(_, xi, yi)| {
            !pts.iter()
                .any(|&(_, xj, yj)| xj <= xi && yj <= yi && (xj < xi || yj < yi))
        })
        .copied()
        .collect();
    front.sort_by(|a, b| {
        a.1.total_cmp(&b.1)
            .then(a.2.total_cmp(&b.2))
            .then(a.0.cmp(&b.0))
    });
    front.into_iter().map(|p| p.0).collect()
}

/// Sensitivity of one metric.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sensitivity {
    /// The metric.
    pub metric: String,
    /// SRC per parameter (same order as the parameters given; `None` for a parameter that
    /// is constant or not numeric).
    pub src: Vec<Option<f64>>,
    /// R² of the linear fit.
    pub r2: f64,
    /// Variants used.
    pub n: usize,
}

/// SRCs of every metric against the numeric parameters (module header). Metrics that are
/// constant or have fewer samples than parameters + 2 are left out.
pub fn sensitivity(rows: &[Row], params: &[String], metrics: &[String]) -> Vec<Sensitivity> {
    let ok: Vec<&Row> = rows.iter().filter(|r| r.status == "ok").collect();
    let mut out = Vec::new();
    for m in metrics {
        let data: Vec<(Vec<Option<f64>>, f64)> = ok
            .iter()
            .filter_map(|r| {
                Some((
                    params.iter().map(|p| value_f64(r, p)).collect(),
                    value_f64(r, m)?,
                ))
            })
            .collect();
        // Columns usable: numeric in every row and not constant.
        let usable: Vec<usize> = (0..params.len())
            .filter(|&k| data.iter().all(|(x, _)| x[k].is_some()))
            .filter(|&k| std_dev(data.iter().map(|(x, _)| x[k].unwrap_or(0.0))) > 0.0)
            .collect();
        let n = data.len();
        if usable.is_empty() || n < usable.len() + 2 {
            continue;
        }
        let sy = std_dev(data.iter().map(|d| d.1));
        if sy.is_nan() || sy <= 0.0 {
            continue;
        }
        let my = mean(data.iter().map(|d| d.1));
        let stats: Vec<(f64, f64)> = usable
            .iter()
            .map(|&k| {
                let col = data.iter().map(|(x, _)| x[k].unwrap_or(0.0));
                (mean(col.clone()), std_dev(col))
            })
            .collect();
        // Normal equations of the standardised fit z_y = Σ β_k z_k (no intercept needed).
        let d = usable.len();
        let mut a = vec![vec![0.0; d + 1]; d];
        for (x, y) in &data {
            let z: Vec<f64> = usable
                .iter()
                .zip(&stats)
                .map(|(&k, (mu, s))| (x[k].unwrap_or(0.0) - mu) / s)
                .collect();
            let zy = (y - my) / sy;
            for i in 0..d {
                for j in 0..d {
                    a[i][j] += z[i] * z[j];
                }
                a[i][d] += z[i] * zy;
            }
        }
        let Some(beta) = solve(a) else { continue };
        // R² = 1 − SS_res / SS_tot on the standardised scale.
        let mut ss_res = 0.0;
        for (x, y) in &data {
            let zy = (y - my) / sy;
            let fit: f64 = usable
                .iter()
                .zip(&stats)
                .zip(&beta)
                .map(|((&k, (mu, s)), b)| b * (x[k].unwrap_or(0.0) - mu) / s)
                .sum();
            ss_res += (zy - fit) * (zy - fit);
        }
        let r2 = 1.0 - ss_res / n as f64;
        let mut src = vec![None; params.len()];
        for (&k, b) in usable.iter().zip(&beta) {
            src[k] = Some(*b);
        }
        out.push(Sensitivity {
            metric: m.clone(),
            src,
            r2,
            n,
        });
    }
    out
}

fn mean(v: impl Iterator<Item = f64> + Clone) -> f64 {
    let n = v.clone().count().max(1) as f64;
    v.sum::<f64>() / n
}

/// Population standard deviation.
fn std_dev(v: impl Iterator<Item = f64> + Clone) -> f64 {
    let m = mean(v.clone());
    let n = v.clone().count().max(1) as f64;
    (v.map(|x| (x - m) * (x - m)).sum::<f64>() / n).sqrt()
}

/// Gaussian elimination with partial pivoting on an augmented d × (d+1) matrix; `None` if
/// singular (collinear parameters).
fn solve(mut a: Vec<Vec<f64>>) -> Option<Vec<f64>> {
    let d = a.len();
    let scale = a
        .iter()
        .map(|r| r[..d].iter().fold(0.0f64, |m, x| m.max(x.abs())))
        .fold(0.0, f64::max);
    for c in 0..d {
        let p = (c..d).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
        if a[p][c].abs() <= 1e-12 * scale.max(1e-300) {
            return None;
        }
        a.swap(c, p);
        for r in c + 1..d {
            let f = a[r][c] / a[c][c];
            let pivot = a[c].clone();
            for (x, p) in a[r].iter_mut().zip(&pivot).skip(c) {
                *x -= f * p;
            }
        }
    }
    let mut x = vec![0.0; d];
    for c in (0..d).rev() {
        let s: f64 = (c + 1..d).map(|k| a[c][k] * x[k]).sum();
        x[c] = (a[c][d] - s) / a[c][c];
    }
    Some(x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::{Map, Value, json};

    fn row(i: usize, p: &[(&str, f64)], m: &[(&str, f64)]) -> Row {
        let to = |v: &[(&str, f64)]| {
            v.iter()
                .map(|(k, x)| ((*k).to_string(), json!(x)))
                .collect::<Map<String, Value>>()
        };
        Row {
            index: i,
            id: format!("v{i}"),
            status: "ok".into(),
            error: None,
            params: to(p),
            metrics: to(m),
        }
    }

    #[test]
    fn src_of_an_exact_linear_response() {
        // Closed form: on a 5 × 5 grid of independent a, b with equal spread, y = 3a + 4b has
        // SRC_a = 3/5, SRC_b = 4/5 (σ_y = 5σ), R² = 1; z = a has SRC_b = 0.
        let mut rows = Vec::new();
        for i in 0..5 {
            for j in 0..5 {
                let (a, b) = (i as f64, j as f64);
                rows.push(row(
                    rows.len(),
                    &[("a", a), ("b", b)],
                    &[("y", 3.0 * a + 4.0 * b), ("z", a)],
                ));
            }
        }
        let s = sensitivity(&rows, &["a".into(), "b".into()], &["y".into(), "z".into()]);
        assert_eq!(s.len(), 2);
        let close = |x: Option<f64>, v: f64| x.is_some_and(|x| (x - v).abs() < 1e-12);
        assert!(
            close(s[0].src[0], 0.6) && close(s[0].src[1], 0.8),
            "{:?}",
            s[0]
        );
        assert!((s[0].r2 - 1.0).abs() < 1e-12);
        assert!(close(s[1].src[0], 1.0) && close(s[1].src[1], 0.0));
    }

    #[test]
    fn pareto_front_keeps_the_non_dominated() {
        // (1,5) (2,3) (3,4) (4,1): (3,4) is dominated by (2,3).
        let pts = [(1.0, 5.0), (2.0, 3.0), (3.0, 4.0), (4.0, 1.0)];
        let rows: Vec<Row> = pts
            .iter()
            .enumerate()
            .map(|(i, &(x, y))| row(i, &[("x", x)], &[("y", y)]))
            .collect();
        assert_eq!(pareto_front(&rows, "x", "y", false, false), vec![0, 1, 3]);
        // Maximising x instead: (4,1) dominates every other point.
        assert_eq!(pareto_front(&rows, "x", "y", true, false), vec![3]);
    }
}
