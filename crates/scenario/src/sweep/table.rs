//! The results table: one JSON line per variant (`results.jsonl`, appended as each variant
//! finishes), its reading with the torn-line rule (a line without its newline or that does not
//! parse is the variant that was running when the process died: dropped, to be redone), the
//! merge of shards (same spec hash, every variant exactly once) and the final files' text:
//! rows sorted by index, so the final table of a sharded run is byte-identical to the
//! unsharded one whatever the shard count, thread count or finishing order.

use serde_json::{Value, json};

use crate::error::ScenarioError;
use crate::sweep::eval::{Row, metric_columns};
use crate::sweep::spec::{Param, Sweep, SweepSpec};
use crate::sweep::stream::{order_checked, scan_log};
use crate::sweep::variant::Shard;

/// One JSON line (with its newline) of a row.
pub fn row_line(row: &Row) -> String {
    // Serialising a struct of strings, numbers and maps cannot fail; an empty line would be
    // dropped as torn on reading.
    serde_json::to_string(row).unwrap_or_default() + "\n"
}

/// The row as it reads back from its line. serde_json's default float parser may land one
/// unit in the last place away from the printed number, so every row passes through its
/// text exactly once before any table is written: a fresh row, a resumed one and a merged
/// one then give the same bytes.
pub fn through_text(row: &Row) -> Result<Row, ScenarioError> {
    serde_json::from_str(&row_line(row)).map_err(|e| ScenarioError::Results {
        path: row.id.clone(),
        message: e.to_string(),
    })
}

/// The complete rows of a `results.jsonl` text and the byte length of its complete prefix
/// (a torn last line is not counted; the caller truncates the file to that length). The
/// streaming form, for logs too large to hold: [`crate::sweep::stream::scan_log`].
pub fn parse_lines(text: &str, path: &str) -> Result<(Vec<Row>, usize), ScenarioError> {
    let mut rows = Vec::new();
    let good = scan_log(text.as_bytes(), path, |r, _, _| {
        rows.push(r);
        Ok(())
    })?;
    Ok((rows, good as usize))
}

/// The manifest (`sweep.json`) of a run or shard.
pub fn manifest(sw: &Sweep, shard: Shard, total: usize) -> Value {
    json!({
        "name": sw.spec.name,
        "hash": sw.hash,
        "variants": total,
        "shard": {"index": shard.index, "count": shard.count},
        "spec": sw.spec,
        "robot": sw.robot,
        "catalogue": sw.catalogue,
    })
}

/// Joins rows of shards: checks that each belongs to `sw` and that every variant of the
/// design appears exactly once; returns them sorted by index. (The CLI applies the same
/// rules to the logs without holding them: [`crate::sweep::stream::RowSet`].)
pub fn merge_rows(total: usize, parts: Vec<(String, Vec<Row>)>) -> Result<Vec<Row>, ScenarioError> {
    let names: Vec<String> = parts.iter().map(|(p, _)| p.clone()).collect();
    let items = parts
        .into_iter()
        .enumerate()
        .flat_map(|(s, (_, rows))| rows.into_iter().map(move |r| (r.index, s, r)))
        .collect();
    order_checked(items, Some(total), &names, |a, b| Ok(a == b))
}

/// The final `results.jsonl` text (sorted rows).
pub fn jsonl_text(rows: &[Row]) -> String {
    rows.iter().map(row_line).collect()
}

fn cell(v: Option<&Value>) -> String {
    match v {
        None | Some(Value::Null) => String::new(),
        Some(Value::String(s)) => csv_quote(s),
        Some(Value::Bool(b)) => b.to_string(),
        Some(x) => x.to_string(),
    }
}

fn csv_quote(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// Column order of the CSV: index, id, status, error, parameters, metrics.
pub fn columns(sw: &Sweep) -> (Vec<String>, Vec<String>) {
    (
        sw.params.iter().map(|p| p.column.clone()).collect(),
        metric_columns(&sw.spec.analyses),
    )
}

/// `results.csv` text.
pub fn csv_text(sw: &Sweep, rows: &[Row]) -> String {
    let (pc, mc) = columns(sw);
    let mut out = csv_header(&pc, &mc);
    for r in rows {
        out.push_str(&csv_row(&pc, &mc, r));
    }
    out
}

/// The header line of `results.csv` (with its newline) for these parameter and metric
/// columns ([`columns`]).
pub fn csv_header(pc: &[String], mc: &[String]) -> String {
    let mut out = String::from("index,id,status,error");
    for c in pc.iter().chain(mc) {
        out.push(',');
        out.push_str(&csv_quote(c));
    }
    out.push('\n');
    out
}

/// One line of `results.csv` (with its newline).
pub fn csv_row(pc: &[String], mc: &[String], r: &Row) -> String {
    let mut out = format!(
        "{},{},{},{}",
        r.index,
        r.id,
        r.status,
        r.error.as_deref().map(csv_quote).unwrap_or_default()
    );
    for c in pc {
        out.push(',');
        out.push_str(&cell(r.params.get(c)));
    }
    for c in mc {
        out.push(',');
        out.push_str(&cell(r.metrics.get(c)));
    }
    out.push('\n');
    out
}

/// A value as a cell of `table.md` (and a label of the Pareto figure): numbers to four
/// decimals, `—` for none, `|` escaped.
pub fn md_value(v: Option<&Value>) -> String {
    match v {
        None | Some(Value::Null) => "—".into(),
        Some(Value::String(s)) => s.replace('|', "\\|"),
        Some(Value::Number(n)) => n
            .as_f64()
            .map_or_else(|| n.to_string(), |x| format!("{x:.4}")),
        Some(x) => x.to_string(),
    }
}

/// The value of a column (parameter or metric) of a row, as a number if it is one.
pub fn value_f64(r: &Row, col: &str) -> Option<f64> {
    r.params
        .get(col)
        .or_else(|| r.metrics.get(col))
        .and_then(Value::as_f64)
}

/// The objective column and its direction (spec, or a default).
pub fn objective(sw: &Sweep) -> (String, bool) {
    if let Some(o) = &sw.spec.objective {
        return (o.metric.clone(), o.goal == "max");
    }
    let a = &sw.spec.analyses;
    if a.sizing.is_some() {
        ("sizing.peak_max_nm".into(), false)
    } else if a.walk.is_some() {
        ("walk.cost_of_transport".into(), false)
    } else {
        ("workspace.volume_m3".into(), true)
    }
}

/// Whether a successful row's walk fell (`walk.completed = false`): a result, not a
/// failure, but its walk metrics (tracking up to the fall, cost of transport of a short
/// walk) do not compare with a full walk's.
pub fn fell(r: &Row) -> bool {
    r.status == "ok" && r.metrics.get("walk.completed") == Some(&Value::Bool(false))
}

/// The order of the sorted table: successful rows with an objective value by it (best
/// first), those whose walk fell after those that walked, failed rows and missing values
/// last, ties by index — a total order, reproducible for any shard count.
pub fn objective_order(a: &Row, b: &Row, col: &str, max: bool) -> std::cmp::Ordering {
    let key = |r: &Row| {
        value_f64(r, col)
            .filter(|_| r.status == "ok")
            .map(|v| (fell(r), v))
    };
    match (key(a), key(b)) {
        (Some((fa, x)), Some((fb, y))) => {
            let o = x.total_cmp(&y);
            fa.cmp(&fb)
                .then(if max { o.reverse() } else { o })
                .then(a.index.cmp(&b.index))
        }
        (Some(_), None) => std::cmp::Ordering::Less,
        (None, Some(_)) => std::cmp::Ordering::Greater,
        (None, None) => a.index.cmp(&b.index),
    }
}

/// Rows sorted by the objective ([`objective_order`]).
pub fn sorted_by_objective<'a>(sw: &Sweep, rows: &'a [Row]) -> Vec<&'a Row> {
    let (col, max) = objective(sw);
    let mut v: Vec<&Row> = rows.iter().collect();
    v.sort_by(|a, b| objective_order(a, b, &col, max));
    v
}

/// The axes of the Pareto front and figure.
#[derive(Debug, Clone, PartialEq)]
pub struct ParetoAxes {
    /// x column.
    pub x: String,
    /// y column.
    pub y: String,
    /// Colour column of the figure.
    pub colour: Option<String>,
    /// x maximised (else minimised).
    pub x_max: bool,
    /// y maximised.
    pub y_max: bool,
}

/// The spec's Pareto axes, or the first parameter against the objective.
pub fn pareto_axes(sw: &Sweep) -> ParetoAxes {
    match &sw.spec.pareto {
        Some(p) => ParetoAxes {
            x: p.x.clone(),
            y: p.y.clone(),
            colour: p.colour.clone(),
            x_max: p.x_goal == "max",
            y_max: p.y_goal == "max",
        },
        None => {
            let (y, y_max) = objective(sw);
            ParetoAxes {
                x: sw
                    .params
                    .first()
                    .map(|p| p.column.clone())
                    .unwrap_or_default(),
                y,
                colour: None,
                x_max: false,
                y_max,
            }
        }
    }
}

/// The objective and Pareto columns exist and their goals are `min` or `max`.
pub(crate) fn check_columns(
    spec: &SweepSpec,
    origin: &str,
    params: &[Param],
) -> Result<(), ScenarioError> {
    let a = &spec.analyses;
    let columns = metric_columns(a);
    let known = |c: &str| params.iter().any(|p| p.column == c) || columns.iter().any(|m| m == c);
    let hint = || {
        format!(
            "a parameter or one of the metric columns ({} …); see docs/sweeps.md",
            columns
                .iter()
                .take(6)
                .cloned()
                .collect::<Vec<_>>()
                .join(", ")
        )
    };
    if let Some(o) = &spec.objective {
        if !known(&o.metric) {
            return Err(ScenarioError::spec(
                origin,
                "objective.metric",
                format!("{:?} is not {}", o.metric, hint()),
            ));
        }
        if o.goal != "min" && o.goal != "max" {
            return Err(ScenarioError::spec(
                origin,
                "objective.goal",
                format!("{:?}: expected \"min\" or \"max\"", o.goal),
            ));
        }
    }
    if let Some(p) = &spec.pareto {
        for (f, g) in [("pareto.x_goal", &p.x_goal), ("pareto.y_goal", &p.y_goal)] {
            if g != "min" && g != "max" {
                return Err(ScenarioError::spec(
                    origin,
                    f,
                    format!("{g:?}: expected \"min\" or \"max\""),
                ));
            }
        }
        for (f, c) in [
            ("pareto.x", Some(&p.x)),
            ("pareto.y", Some(&p.y)),
            ("pareto.colour", p.colour.as_ref()),
        ] {
            if let Some(c) = c
                && !known(c)
            {
                return Err(ScenarioError::spec(
                    origin,
                    f,
                    format!("{c:?} is not {}", hint()),
                ));
            }
        }
    }
    Ok(())
}
