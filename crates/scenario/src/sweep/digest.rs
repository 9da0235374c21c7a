//! What the final tables need from the rows, gathered one row at a time in index order
//! (issue 25), so a shard's tables are written without holding its rows: the counts, the
//! best rows by the objective (only as many as `table.md` shows: a sorted list of at most k
//! rows), the Pareto front (its current non-dominated set, analysis.rs) and, for the Pareto
//! figure, each successful variant's point and colour (≈ 40 bytes a row: the figure draws
//! every variant). The sensitivity needs passes of its own (sensitivity.rs).

use serde_json::Value;

use crate::sweep::analysis::{FrontPoint, ParetoFront};
use crate::sweep::eval::Row;
use crate::sweep::spec::Sweep;
use crate::sweep::table::{
    ParetoAxes, fell, md_value, objective, objective_order, pareto_axes, value_f64,
};

/// Most label classes of the Pareto figure for a colour column of names or booleans.
const MAX_LABELS: usize = 8;

/// The tables' state (module header).
#[derive(Debug, Clone)]
pub struct TableDigest {
    /// Rows seen.
    pub rows: usize,
    /// Successful rows.
    pub ok: usize,
    /// Successful rows whose walk fell.
    pub fell: usize,
    objective: (String, bool),
    k: usize,
    top: Vec<Row>,
    axes: ParetoAxes,
    front: ParetoFront,
    colours: Colours,
}

/// Colours of the figure's points: quartile classes if the colour column is a number in
/// every successful row, else one class per value (the first eight).
#[derive(Debug, Clone, Default)]
struct Colours {
    /// The colour value of every successful row, while all are numbers.
    numbers: Option<Vec<f64>>,
    /// Labels in order of first appearance (at most [`MAX_LABELS`]).
    labels: Vec<String>,
    /// Successful rows with both coordinates: (x, y, colour number or NaN, label or none).
    points: Vec<(f64, f64, f64, Option<u8>)>,
}

impl TableDigest {
    /// An empty digest of `sw` keeping the best `k` rows.
    pub fn new(sw: &Sweep, k: usize) -> Self {
        let axes = pareto_axes(sw);
        TableDigest {
            rows: 0,
            ok: 0,
            fell: 0,
            objective: objective(sw),
            k,
            top: Vec::new(),
            front: ParetoFront::new(&axes.x, &axes.y, axes.x_max, axes.y_max),
            axes,
            colours: Colours {
                numbers: Some(Vec::new()),
                ..Colours::default()
            },
        }
    }

    /// The next row (rows in index order).
    pub fn push(&mut self, r: &Row) {
        self.rows += 1;
        let (col, max) = (&self.objective.0, self.objective.1);
        let at = self
            .top
            .partition_point(|t| objective_order(t, r, col, max).is_lt());
        if at < self.k {
            self.top.insert(at, r.clone());
            self.top.truncate(self.k);
        }
        self.front.push(r);
        if r.status != "ok" {
            return;
        }
        self.ok += 1;
        self.fell += usize::from(fell(r));
        let c = &mut self.colours;
        let (num, label) = match &self.axes.colour {
            None => (f64::NAN, None),
            Some(col) => {
                // The colour's value: a metric, else a parameter (as the table cells).
                let v = r.metrics.get(col).or(r.params.get(col));
                let num = v.and_then(Value::as_f64);
                match (&mut c.numbers, num) {
                    (Some(all), Some(x)) => all.push(x),
                    (n, _) => *n = None,
                }
                let text = format!("{col} = {}", md_value(Some(v.unwrap_or(&Value::Null))));
                let label = match c.labels.iter().position(|l| *l == text) {
                    Some(k) => Some(k as u8),
                    None if c.labels.len() < MAX_LABELS => {
                        c.labels.push(text);
                        Some((c.labels.len() - 1) as u8)
                    }
                    None => None,
                };
                (num.unwrap_or(f64::NAN), label)
            }
        };
        if let (Some(x), Some(y)) = (value_f64(r, &self.axes.x), value_f64(r, &self.axes.y)) {
            c.points.push((x, y, num, label));
        }
    }

    /// The best rows by the objective, best first (at most k).
    pub fn top(&self) -> &[Row] {
        &self.top
    }

    /// The best successful row whose walk (if any) did not fall.
    pub fn best(&self) -> Option<&Row> {
        self.top.first().filter(|r| r.status == "ok" && !fell(r))
    }

    /// The objective column and whether it is maximised.
    pub fn objective(&self) -> (&str, bool) {
        (&self.objective.0, self.objective.1)
    }

    /// The Pareto axes.
    pub fn axes(&self) -> &ParetoAxes {
        &self.axes
    }

    /// The Pareto front, sorted by x.
    pub fn front(&self) -> Vec<FrontPoint> {
        self.front.points()
    }

    /// The figure's point classes: (legend label, points), in legend order.
    pub fn classes(&self) -> Vec<(String, Vec<(f64, f64)>)> {
        let c = &self.colours;
        let Some(col) = &self.axes.colour else {
            return vec![(
                "variants".into(),
                c.points.iter().map(|p| (p.0, p.1)).collect(),
            )];
        };
        if let Some(nums) = c.numbers.as_ref().filter(|n| !n.is_empty()) {
            let mut s = nums.clone();
            s.sort_by(f64::total_cmp);
            let q = |f: f64| s[((s.len() - 1) as f64 * f).round() as usize];
            let edges = [q(0.0), q(0.25), q(0.5), q(0.75), q(1.0)];
            let class = |x: f64| (1..4).filter(|&k| x > edges[k]).count();
            // A class is kept if it holds a variant, drawn or not (a point needs both axes).
            let mut held = [false; 4];
            for &x in nums {
                held[class(x)] = true;
            }
            return (0..4)
                .filter(|&k| held[k])
                .map(|k| {
                    let label = format!("{col} {:.4}…{:.4}", edges[k], edges[k + 1]);
                    let pts = c.points.iter().filter(|p| class(p.2) == k);
                    (label, pts.map(|p| (p.0, p.1)).collect())
                })
                .collect();
        }
        c.labels
            .iter()
            .enumerate()
            .map(|(k, label)| {
                let pts = c.points.iter().filter(|p| p.3 == Some(k as u8));
                (label.clone(), pts.map(|p| (p.0, p.1)).collect())
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use serde_json::{Map, json};

    use super::*;
    use crate::sweep::table::sorted_by_objective;

    fn rows(n: usize) -> Vec<Row> {
        let mut s = 7u64;
        let mut u = move || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 40) % 20
        };
        (0..n)
            .map(|i| {
                let mut m = Map::new();
                // Coarse values: ties in the objective and repeated Pareto points.
                m.insert("workspace.volume_m3".into(), json!(u() as f64 / 4.0));
                m.insert("workspace.x_max_m".into(), json!(u() as f64));
                if i % 5 == 0 {
                    m.insert("walk.completed".into(), json!(i % 10 != 0));
                }
                let mut p = Map::new();
                p.insert("thigh_length_m".into(), json!(u() as f64 / 8.0));
                Row {
                    index: i,
                    id: format!("v{i:06}"),
                    status: if i % 13 == 4 { "failed" } else { "ok" }.into(),
                    error: None,
                    params: p,
                    metrics: m,
                }
            })
            .collect()
    }

    #[test]
    fn a_digest_of_rows_one_at_a_time_equals_the_whole_table() -> Result<(), crate::ScenarioError> {
        let sw = Sweep::from_json_str(
            r#"{"name": "d", "design": {"method": "grid"},
                "parameters": [{"name": "thigh_length_m", "values": [0.3]}],
                "analyses": {"workspace": {"samples": 10}},
                "objective": {"metric": "workspace.volume_m3", "goal": "max"},
                "pareto": {"x": "thigh_length_m", "y": "workspace.volume_m3", "y_goal": "max",
                           "colour": "workspace.x_max_m"}}"#,
            "d.json",
            Path::new("."),
        )?;
        let rows = rows(400);
        let mut d = TableDigest::new(&sw, 25);
        rows.iter().for_each(|r| d.push(r));
        // The best 25 are the first 25 of the whole sorted table; fallen walks after walks.
        let sorted = sorted_by_objective(&sw, &rows);
        let top: Vec<usize> = d.top().iter().map(|r| r.index).collect();
        let want: Vec<usize> = sorted.iter().take(25).map(|r| r.index).collect();
        assert_eq!(top, want);
        let first_fell = sorted.iter().position(|r| fell(r)).unwrap_or(0);
        assert!(sorted[..first_fell].iter().all(|r| r.status == "ok"));
        assert!(
            sorted[first_fell..]
                .iter()
                .all(|r| fell(r) || r.status != "ok")
        );
        assert_eq!(d.best().map(|r| r.index), Some(want[0]));
        assert_eq!(
            (d.rows, d.ok),
            (400, rows.iter().filter(|r| r.status == "ok").count())
        );
        // The front: every successful point no other beats on both (brute force), by x.
        let pt = |r: &Row| {
            let v = |c: &str| value_f64(r, c).unwrap_or(0.0);
            (v("thigh_length_m"), -v("workspace.volume_m3")) // x minimised, y maximised
        };
        let ok: Vec<&Row> = rows.iter().filter(|r| r.status == "ok").collect();
        let mut brute: Vec<(f64, f64, usize)> = ok
            .iter()
            .filter(|a| {
                let (xa, ya) = pt(a);
                !ok.iter().any(|b| {
                    let (xb, yb) = pt(b);
                    xb <= xa && yb <= ya && (xb < xa || yb < ya)
                })
            })
            .map(|r| (pt(r).0, pt(r).1, r.index))
            .collect();
        brute.sort_by(|a, b| {
            a.0.total_cmp(&b.0)
                .then(a.1.total_cmp(&b.1))
                .then(a.2.cmp(&b.2))
        });
        let front: Vec<usize> = d.front().iter().map(|p| p.at).collect();
        assert_eq!(front, brute.iter().map(|b| b.2).collect::<Vec<_>>());
        assert!(front.len() >= 2, "{front:?}");
        // Quartile classes of a numeric colour hold every drawn point once.
        let classes = d.classes();
        assert!(classes.len() >= 3 && classes[0].0.starts_with("workspace.x_max_m 0.0000…"));
        assert_eq!(classes.iter().map(|c| c.1.len()).sum::<usize>(), ok.len());
        Ok(())
    }
}
