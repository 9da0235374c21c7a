//! What an engineer reads off a sweep:
//!
//! * the **Pareto front** of two minimised columns: the variants no other variant beats in
//!   both (x_j ≤ x_i and y_j ≤ y_i, one strictly), kept as rows arrive ([`ParetoFront`]:
//!   only the current non-dominated set is held — a point dominated now stays dominated,
//!   since whatever dominates it is on the front or dominated by a point that is);
//! * the **sensitivity** of each metric to each numeric parameter: standardised regression
//!   coefficients SRC_k = b_k σ_k / σ_y of the least-squares fit y = b_0 + Σ b_k x_k over the
//!   successful variants (Saltelli et al. 2008, *Global Sensitivity Analysis*, §1.2.5), with
//!   the fit's R². For a near-linear response (R² close to 1), SRC_k² is the share of the
//!   variance of y due to parameter k; a low R² says the response is not linear and the SRCs
//!   are only a rough ranking. Computed in passes over the rows (`sensitivity.rs`), so the
//!   rows need not be held.

use crate::sweep::eval::Row;
use crate::sweep::table::value_f64;

pub use crate::sweep::sensitivity::{Sensitivity, sensitivity, sensitivity_by_passes};

/// Indices (into `rows`) of the Pareto-optimal successful rows for `x` and `y`, each
/// minimised (or maximised with `x_max`, `y_max`), sorted by x.
pub fn pareto_front(rows: &[Row], x: &str, y: &str, x_max: bool, y_max: bool) -> Vec<usize> {
    let mut f = ParetoFront::new(x, y, x_max, y_max);
    for (i, r) in rows.iter().enumerate() {
        f.push_at(i, r);
    }
    f.points().into_iter().map(|p| p.at).collect()
}

/// A point of the front.
#[derive(Debug, Clone, PartialEq)]
pub struct FrontPoint {
    /// Position of the row in the order the rows were given (for a table: its index order).
    pub at: usize,
    /// Variant id.
    pub id: String,
    /// x value as in the table.
    pub x: f64,
    /// y value as in the table.
    pub y: f64,
}

/// The Pareto front of rows given one at a time (module header): O(front) memory.
#[derive(Debug, Clone)]
pub struct ParetoFront {
    x: String,
    y: String,
    sx: f64,
    sy: f64,
    /// (both coordinates minimised, the point).
    front: Vec<(f64, f64, FrontPoint)>,
    seen: usize,
}

impl ParetoFront {
    /// An empty front of columns `x`, `y`.
    pub fn new(x: &str, y: &str, x_max: bool, y_max: bool) -> Self {
        ParetoFront {
            x: x.into(),
            y: y.into(),
            sx: if x_max { -1.0 } else { 1.0 },
            sy: if y_max { -1.0 } else { 1.0 },
            front: Vec::new(),
            seen: 0,
        }
    }

    /// The next row (position: the count of rows pushed before).
    pub fn push(&mut self, r: &Row) {
        self.push_at(self.seen, r);
    }

    fn push_at(&mut self, at: usize, r: &Row) {
        self.seen = at + 1;
        if r.status != "ok" {
            return;
        }
        let (Some(x), Some(y)) = (value_f64(r, &self.x), value_f64(r, &self.y)) else {
            return;
        };
        let (xi, yi) = (self.sx * x, self.sy * y);
        let dominates =
            |xj: f64, yj: f64, xi: f64, yi: f64| xj <= xi && yj <= yi && (xj < xi || yj < yi);
        if self
            .front
            .iter()
            .any(|&(xj, yj, _)| dominates(xj, yj, xi, yi))
        {
            return;
        }
        self.front.retain(|&(xj, yj, _)| !dominates(xi, yi, xj, yj));
        let id = r.id.clone();
        self.front.push((xi, yi, FrontPoint { at, id, x, y }));
    }

    /// The front, sorted by x (then y, then position), as the goals order them.
    pub fn points(&self) -> Vec<FrontPoint> {
        let mut f = self.front.clone();
        f.sort_by(|a, b| {
            a.0.total_cmp(&b.0)
                .then(a.1.total_cmp(&b.1))
                .then(a.2.at.cmp(&b.2.at))
        });
        f.into_iter().map(|p| p.2).collect()
    }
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
