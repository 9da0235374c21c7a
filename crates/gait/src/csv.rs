//! Plain CSV time series: a header line of labels (first = time), then comma-separated
//! numbers. Values are SI as written (no unit conversion) unless [`ReadOptions::degrees`]
//! says the angle columns are in degrees. Lines starting with `#` are comments. The writer
//! emits SI values with the shortest exact text, so write → read is exact.

use std::path::Path;

use crate::error::GaitError;
use crate::storage::{DegreesPolicy, ReadOptions, fmt_num, parse_rows_split};
use crate::table::Table;

/// Reads a CSV file.
pub fn read_csv(path: &Path, opts: &ReadOptions) -> Result<Table, GaitError> {
    let text = biped_model::read_text(path).map_err(|source| GaitError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    parse_csv(&text, &path.display().to_string(), opts)
}

/// Parses CSV text; `origin` names it in errors.
pub fn parse_csv(text: &str, origin: &str, opts: &ReadOptions) -> Result<Table, GaitError> {
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l))
        .filter(|(_, l)| !l.trim_start().starts_with('#'));
    let (label_line, labels) = loop {
        match lines.next() {
            Some((_, l)) if l.trim().is_empty() => continue,
            Some((ln, l)) => break (ln, l.split(',').map(str::trim).collect::<Vec<_>>()),
            None => {
                return Err(GaitError::TooFewRows {
                    origin: origin.to_string(),
                    what: "a CSV file (label line)".into(),
                    needed: 1,
                    found: 0,
                });
            }
        }
    };
    let degrees = opts.degrees == DegreesPolicy::Degrees;
    parse_rows_split(
        lines,
        origin,
        label_line,
        &labels,
        None,
        opts,
        degrees,
        |l| l.split(',').collect(),
    )
}

/// CSV text of a table (SI values, shortest exact representation).
pub fn csv_string(table: &Table) -> String {
    let mut s = table.time_label.clone();
    for c in &table.columns {
        s.push(',');
        s.push_str(&c.name);
    }
    s.push('\n');
    for i in 0..table.len() {
        fmt_num(&mut s, table.time[i], None);
        for c in &table.columns {
            s.push(',');
            fmt_num(&mut s, c.values[i], None);
        }
        s.push('\n');
    }
    s
}

/// Writes a table as CSV (atomically: temporary file + rename).
pub fn write_csv(table: &Table, path: &Path) -> Result<(), GaitError> {
    crate::storage::write_atomic(path, csv_string(table).as_bytes())
}
