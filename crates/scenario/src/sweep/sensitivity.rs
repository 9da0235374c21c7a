//! Standardised regression coefficients (analysis.rs: SRC_k = b_k σ_k / σ_y of the
//! least-squares fit y = b₀ + Σ b_k x_k, and R²) computed in four passes over the successful
//! rows, so that a sweep's table never holds its rows: (1) counts and sums → means,
//! (2) squared deviations → standard deviations and the usable parameters, (3) the normal
//! equations of the standardised fit z_y = Σ β_k z_k → β by Gaussian elimination, (4) the
//! residuals → R². Every sum runs in row order with the same operations as the two-pass
//! textbook formulas (mean = Σx / n, σ = √(Σ(x − mean)² / n)), so the numbers are the same
//! to the last bit for any row source (test: against those formulas).

use serde::Serialize;

use crate::sweep::eval::Row;
use crate::sweep::table::value_f64;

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
    let replay = |f: &mut dyn FnMut(&[Option<f64>])| -> Result<(), std::convert::Infallible> {
        for r in rows.iter().filter(|r| r.status == "ok") {
            let v: Vec<Option<f64>> = params
                .iter()
                .chain(metrics)
                .map(|c| value_f64(r, c))
                .collect();
            f(&v);
        }
        Ok(())
    };
    match sensitivity_by_passes(params.len(), metrics, replay) {
        Ok(s) => s,
        Err(never) => match never {},
    }
}

/// The fit of one metric as the passes build it.
#[derive(Debug, Clone)]
struct Fit {
    alive: bool,
    n: usize,
    sum_y: f64,
    numeric: Vec<bool>,
    sum_x: Vec<f64>,
    my: f64,
    mu: Vec<f64>,
    ss_y: f64,
    ss_x: Vec<f64>,
    sy: f64,
    /// (parameter, mean, standard deviation) of the usable parameters.
    usable: Vec<(usize, f64, f64)>,
    a: Vec<Vec<f64>>,
    beta: Vec<f64>,
    ss_res: f64,
}

/// SRCs from a row source that can be replayed: each call of `replay(f)` must call `f` once
/// per successful row, in the same order every time, with the row's `n_params` parameter
/// values followed by one value per metric (`None`: missing or not a number).
pub fn sensitivity_by_passes<E>(
    n_params: usize,
    metrics: &[String],
    mut replay: impl FnMut(&mut dyn FnMut(&[Option<f64>])) -> Result<(), E>,
) -> Result<Vec<Sensitivity>, E> {
    let p = n_params;
    // Sums start at −0.0 as `Iterator::sum` does, so even a sum of zeros keeps its sign.
    let mut fits = vec![
        Fit {
            alive: true,
            n: 0,
            sum_y: -0.0,
            numeric: vec![true; p],
            sum_x: vec![-0.0; p],
            my: 0.0,
            mu: vec![0.0; p],
            ss_y: -0.0,
            ss_x: vec![-0.0; p],
            sy: 0.0,
            usable: Vec::new(),
            a: Vec::new(),
            beta: Vec::new(),
            ss_res: 0.0,
        };
        metrics.len()
    ];
    let x_of = |v: &[Option<f64>], k: usize| v[k].unwrap_or(0.0);
    // Pass 1: counts and sums.
    replay(&mut |v| {
        for (m, fit) in fits.iter_mut().enumerate() {
            let Some(y) = v[p + m] else { continue };
            fit.n += 1;
            fit.sum_y += y;
            for k in 0..p {
                fit.numeric[k] &= v[k].is_some();
                fit.sum_x[k] += x_of(v, k);
            }
        }
    })?;
    for fit in &mut fits {
        let n = fit.n.max(1) as f64;
        fit.my = fit.sum_y / n;
        fit.mu = fit.sum_x.iter().map(|s| s / n).collect();
    }
    // Pass 2: squared deviations; the usable parameters (numeric in every row, not constant).
    replay(&mut |v| {
        for (m, fit) in fits.iter_mut().enumerate() {
            let Some(y) = v[p + m] else { continue };
            fit.ss_y += (y - fit.my) * (y - fit.my);
            for k in 0..p {
                let d = x_of(v, k) - fit.mu[k];
                fit.ss_x[k] += d * d;
            }
        }
    })?;
    for fit in &mut fits {
        let n = fit.n.max(1) as f64;
        fit.usable = (0..p)
            .map(|k| (k, fit.mu[k], (fit.ss_x[k] / n).sqrt()))
            .filter(|&(k, _, s)| fit.numeric[k] && s > 0.0)
            .collect();
        fit.sy = (fit.ss_y / n).sqrt();
        let d = fit.usable.len();
        fit.alive = d > 0 && fit.n >= d + 2 && !fit.sy.is_nan() && fit.sy > 0.0;
        fit.a = vec![vec![0.0; d + 1]; d];
    }
    // Pass 3: normal equations of the standardised fit (no intercept needed).
    replay(&mut |v| {
        for (m, fit) in fits.iter_mut().enumerate() {
            let Some(y) = v[p + m].filter(|_| fit.alive) else {
                continue;
            };
            let z: Vec<f64> = fit
                .usable
                .iter()
                .map(|&(k, mu, s)| (x_of(v, k) - mu) / s)
                .collect();
            let zy = (y - fit.my) / fit.sy;
            let d = z.len();
            for i in 0..d {
                for j in 0..d {
                    fit.a[i][j] += z[i] * z[j];
                }
                fit.a[i][d] += z[i] * zy;
            }
        }
    })?;
    for fit in fits.iter_mut().filter(|f| f.alive) {
        match solve(std::mem::take(&mut fit.a)) {
            Some(b) => fit.beta = b,
            None => fit.alive = false,
        }
    }
    // Pass 4: residuals, R² = 1 − SS_res / SS_tot on the standardised scale.
    replay(&mut |v| {
        for (m, fit) in fits.iter_mut().enumerate() {
            let Some(y) = v[p + m].filter(|_| fit.alive) else {
                continue;
            };
            let zy = (y - fit.my) / fit.sy;
            let f: f64 = fit
                .usable
                .iter()
                .zip(&fit.beta)
                .map(|(&(k, mu, s), b)| b * (x_of(v, k) - mu) / s)
                .sum();
            fit.ss_res += (zy - f) * (zy - f);
        }
    })?;
    Ok(metrics
        .iter()
        .zip(fits)
        .filter(|(_, f)| f.alive)
        .map(|(metric, f)| {
            let mut src = vec![None; p];
            for (&(k, _, _), b) in f.usable.iter().zip(&f.beta) {
                src[k] = Some(*b);
            }
            Sensitivity {
                metric: metric.clone(),
                src,
                r2: 1.0 - f.ss_res / f.n as f64,
                n: f.n,
            }
        })
        .collect())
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

    fn mean(v: &[f64]) -> f64 {
        v.iter().sum::<f64>() / v.len().max(1) as f64
    }

    fn std_dev(v: &[f64]) -> f64 {
        let m = mean(v);
        (v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / v.len().max(1) as f64).sqrt()
    }

    /// The textbook computation with every row in memory, one metric at a time: the
    /// reference the passes must equal bit for bit.
    fn reference(rows: &[Row], params: &[String], metric: &str) -> Option<Sensitivity> {
        let data: Vec<(Vec<Option<f64>>, f64)> = rows
            .iter()
            .filter(|r| r.status == "ok")
            .filter_map(|r| {
                let x = params.iter().map(|p| value_f64(r, p)).collect();
                Some((x, value_f64(r, metric)?))
            })
            .collect();
        let col = |k: usize| -> Vec<f64> { data.iter().map(|d| d.0[k].unwrap_or(0.0)).collect() };
        let usable: Vec<usize> = (0..params.len())
            .filter(|&k| data.iter().all(|d| d.0[k].is_some()) && std_dev(&col(k)) > 0.0)
            .collect();
        let ys: Vec<f64> = data.iter().map(|d| d.1).collect();
        let (my, sy) = (mean(&ys), std_dev(&ys));
        if usable.is_empty() || data.len() < usable.len() + 2 || sy.is_nan() || sy <= 0.0 {
            return None;
        }
        let st: Vec<(f64, f64)> = usable
            .iter()
            .map(|&k| (mean(&col(k)), std_dev(&col(k))))
            .collect();
        let d = usable.len();
        let mut a = vec![vec![0.0; d + 1]; d];
        for (x, y) in &data {
            let z: Vec<f64> = usable
                .iter()
                .zip(&st)
                .map(|(&k, (m, s))| (x[k].unwrap_or(0.0) - m) / s)
                .collect();
            for i in 0..d {
                for j in 0..d {
                    a[i][j] += z[i] * z[j];
                }
                a[i][d] += z[i] * ((y - my) / sy);
            }
        }
        let beta = solve(a)?;
        let mut ss = 0.0;
        for (x, y) in &data {
            let f: f64 = usable
                .iter()
                .zip(&st)
                .zip(&beta)
                .map(|((&k, (m, s)), b)| b * (x[k].unwrap_or(0.0) - m) / s)
                .sum();
            ss += ((y - my) / sy - f) * ((y - my) / sy - f);
        }
        let mut src = vec![None; params.len()];
        for (&k, b) in usable.iter().zip(&beta) {
            src[k] = Some(*b);
        }
        Some(Sensitivity {
            metric: metric.into(),
            src,
            r2: 1.0 - ss / data.len() as f64,
            n: data.len(),
        })
    }

    #[test]
    fn the_passes_equal_the_textbook_formulas_bit_for_bit() {
        // Non-linear responses with missing values, a failed row, a constant parameter and a
        // constant metric: every SRC and R² identical to the last bit.
        let mut rows = Vec::new();
        let mut s = 12345u64;
        let mut u = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        for i in 0..500 {
            let (a, b) = (u() * 0.3 + 0.2, u() * 40.0);
            let mut m = Map::new();
            m.insert("y".into(), json!(a.sin() * b + 0.1 * a * a));
            m.insert(
                "w".into(),
                if i % 7 == 0 {
                    Value::Null
                } else {
                    json!(b.sqrt() - 3.0 * a)
                },
            );
            m.insert("k".into(), json!(1.5));
            let mut p = Map::new();
            p.insert("a".into(), json!(a));
            p.insert("b".into(), json!(b));
            p.insert("c".into(), json!(2.0));
            p.insert(
                "d".into(),
                if i % 50 == 3 { json!("x") } else { json!(u()) },
            );
            rows.push(Row {
                index: i,
                id: format!("v{i:06}"),
                status: if i % 97 == 5 {
                    "failed".into()
                } else {
                    "ok".into()
                },
                error: None,
                params: p,
                metrics: m,
            });
        }
        let params: Vec<String> = ["a", "b", "c", "d"].map(String::from).to_vec();
        let metrics: Vec<String> = ["y", "w", "k", "none"].map(String::from).to_vec();
        let got = sensitivity(&rows, &params, &metrics);
        let want: Vec<Sensitivity> = metrics
            .iter()
            .filter_map(|m| reference(&rows, &params, m))
            .collect();
        assert_eq!(got.len(), 2, "{got:?}");
        for (g, w) in got.iter().zip(&want) {
            assert_eq!(g.metric, w.metric);
            assert_eq!(g.n, w.n);
            assert_eq!(g.r2.to_bits(), w.r2.to_bits(), "{}", g.metric);
            let bits =
                |v: &[Option<f64>]| v.iter().map(|x| x.map(f64::to_bits)).collect::<Vec<_>>();
            assert_eq!(bits(&g.src), bits(&w.src), "{}", g.metric);
        }
        // "c" is constant and "d" not numeric in every row: only "a" and "b" are usable.
        let usable: Vec<bool> = got[0].src.iter().map(Option::is_some).collect();
        assert_eq!(usable, [true, true, false, false]);
    }
}
