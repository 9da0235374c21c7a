//! OpenSim Storage files (`.mot`, `.sto`): reader and writer.
//!
//! Layout (OpenSim `Storage::readHeader`/`print`): a header of free lines and `key=value`
//! entries (`version`, `nRows`, `nColumns`, `inDegrees`; the old format's `name …`,
//! `datacolumns N`, `datarows N`, `range a b` are read too) closed by `endheader`; then one
//! line of column labels, the first being time; then rows of numbers separated by tabs or
//! any whitespace. `nColumns` counts the time column. Where `inDegrees=yes`, the angle
//! columns ([`ColumnKind::Angle`]) are converted to radians; translations (`pelvis_tx`) and
//! forces are never converted. A header without `inDegrees` is read as degrees only when a
//! free line says "Angles are in degrees" (as OpenSim's IK output does), else radians.
//! Every cell must be finite and within ±[`crate::MAX_ABS_VALUE`]; times must increase by
//! at least [`crate::MIN_TIME_STEP_S`] (bounds that keep every later loop and plot finite).

use std::fmt::Write as _;
use std::path::Path;

use crate::error::GaitError;
use crate::table::{Column, ColumnKind, Table};

/// How angles are interpreted on reading.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum DegreesPolicy {
    /// From the header (`inDegrees`, else the "Angles are in degrees" line, else radians).
    #[default]
    FromHeader,
    /// Angle columns are in degrees whatever the header says.
    Degrees,
    /// Values are taken as they are (radians or no angles).
    Radians,
}

/// Options of the Storage and CSV readers.
#[derive(Debug, Clone, Default)]
pub struct ReadOptions {
    /// Degree handling.
    pub degrees: DegreesPolicy,
    /// Labels to treat as angles, overriding [`ColumnKind::from_label`] when non-empty.
    pub angle_columns: Vec<String>,
}

/// Options of the Storage writer.
#[derive(Debug, Clone)]
pub struct WriteOptions {
    /// Write angle columns in degrees with `inDegrees=yes` (OpenSim's GUI expects this for
    /// motions); otherwise radians with `inDegrees=no`.
    pub in_degrees: bool,
    /// Decimal places; `None` writes the shortest text that reads back to the same `f64`.
    pub decimals: Option<usize>,
}

impl Default for WriteOptions {
    fn default() -> Self {
        WriteOptions {
            in_degrees: true,
            decimals: Some(8),
        }
    }
}

struct Declared {
    value: usize,
    line: usize,
}

/// Reads a Storage file.
pub fn read_storage(path: &Path, opts: &ReadOptions) -> Result<Table, GaitError> {
    let text = biped_model::read_text(path).map_err(|source| GaitError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    parse_storage(&text, &path.display().to_string(), opts)
}

/// Parses Storage text; `origin` names it in errors.
pub fn parse_storage(text: &str, origin: &str, opts: &ReadOptions) -> Result<Table, GaitError> {
    let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l));
    let mut header = Vec::new();
    let mut n_rows: Option<Declared> = None;
    let mut n_cols: Option<Declared> = None;
    let mut in_degrees: Option<bool> = None;
    let mut says_degrees = false;
    let mut last_line = 0;
    let mut found_end = false;
    for (ln, raw) in lines.by_ref() {
        last_line = ln;
        let line = raw.trim();
        if line.eq_ignore_ascii_case("endheader") {
            found_end = true;
            break;
        }
        if line.is_empty() {
            continue;
        }
        if line.to_ascii_lowercase().contains("angles are in degrees") {
            says_degrees = true;
        }
        let (key, value) = match line.split_once('=') {
            Some((k, v)) => (k.trim(), v.trim()),
            None => match line.split_once(char::is_whitespace) {
                Some((k, v))
                    if matches!(k, "name" | "datacolumns" | "datarows" | "range" | "version") =>
                {
                    (k, v.trim())
                }
                _ => {
                    header.push((String::new(), line.to_string()));
                    continue;
                }
            },
        };
        let count = |v: &str| {
            v.parse::<usize>().map_err(|_| GaitError::HeaderValue {
                origin: origin.to_string(),
                line: ln,
                key: key.to_string(),
                value: v.to_string(),
                expected: "a non-negative integer".into(),
            })
        };
        match key {
            "nRows" | "datarows" => {
                n_rows = Some(Declared {
                    value: count(value)?,
                    line: ln,
                })
            }
            "nColumns" | "datacolumns" => {
                n_cols = Some(Declared {
                    value: count(value)?,
                    line: ln,
                })
            }
            "inDegrees" => {
                in_degrees = Some(match value.to_ascii_lowercase().as_str() {
                    "yes" | "true" => true,
                    "no" | "false" => false,
                    _ => {
                        return Err(GaitError::HeaderValue {
                            origin: origin.to_string(),
                            line: ln,
                            key: key.into(),
                            value: value.into(),
                            expected: "yes or no".into(),
                        });
                    }
                })
            }
            _ => {}
        }
        header.push((key.to_string(), value.to_string()));
    }
    if !found_end {
        return Err(GaitError::MissingEndheader {
            origin: origin.to_string(),
            line: last_line,
        });
    }
    // Column labels: the first non-empty line after endheader.
    let (label_line, labels) = loop {
        match lines.next() {
            Some((_, l)) if l.trim().is_empty() => continue,
            Some((ln, l)) => break (ln, l.split_whitespace().collect::<Vec<_>>()),
            None => {
                return Err(GaitError::TooFewRows {
                    origin: origin.to_string(),
                    what: "a Storage file (column labels after endheader)".into(),
                    needed: 1,
                    found: 0,
                });
            }
        }
    };
    if let Some(d) = &n_cols
        && d.value != labels.len()
    {
        return Err(GaitError::ColumnCount {
            origin: origin.to_string(),
            line: label_line,
            header_line: d.line,
            declared: d.value,
            found: labels.len(),
        });
    }
    let degrees = match opts.degrees {
        DegreesPolicy::FromHeader => in_degrees.unwrap_or(says_degrees),
        DegreesPolicy::Degrees => true,
        DegreesPolicy::Radians => false,
    };
    let mut table = parse_rows_split(
        lines,
        origin,
        label_line,
        &labels,
        n_cols.as_ref().map(|d| (d.value, d.line)),
        opts,
        degrees,
        |l| l.split_whitespace().collect(),
    )?;
    table.header = header;
    if let Some(d) = &n_rows
        && d.value != table.len()
    {
        return Err(GaitError::RowCount {
            origin: origin.to_string(),
            header_line: d.line,
            declared: d.value,
            found: table.len(),
        });
    }
    Ok(table)
}

#[allow(clippy::too_many_arguments)]
/// Reads the labelled rows shared by Storage and CSV: checks duplicates, numbers, finiteness,
/// row lengths and strictly increasing time; converts angle columns if `degrees`.
/// `n_cols` is the declared (count, header line), if any.
pub(crate) fn parse_rows_split<'a>(
    lines: impl Iterator<Item = (usize, &'a str)>,
    origin: &str,
    label_line: usize,
    labels: &[&str],
    n_cols: Option<(usize, usize)>,
    opts: &ReadOptions,
    degrees: bool,
    split: impl Fn(&'a str) -> Vec<&'a str>,
) -> Result<Table, GaitError> {
    // A hash map, not a scan of the labels before each one: O(n) for a label line of any
    // length (a hostile 10⁵-label line took 5·10⁹ comparisons).
    let mut seen: std::collections::HashMap<&str, usize> =
        std::collections::HashMap::with_capacity(labels.len());
    for (j, name) in labels.iter().enumerate() {
        if let Some(&first) = seen.get(name) {
            return Err(GaitError::DuplicateColumn {
                origin: origin.to_string(),
                line: label_line,
                column: j + 1,
                first_column: first + 1,
                name: name.to_string(),
            });
        }
        seen.insert(name, j);
    }
    if labels.len() < 2 {
        return Err(GaitError::Mismatch {
            message: format!(
                "{origin}: line {label_line}: {} column label(s); expected time and at least \
                 one data column",
                labels.len()
            ),
        });
    }
    let ncol = labels.len();
    let mut data: Vec<Vec<f64>> = vec![Vec::new(); ncol];
    for (ln, line) in lines {
        if line.trim().is_empty() {
            continue;
        }
        let cells = split(line);
        if cells.len() != ncol {
            if let Some((declared, header_line)) = n_cols {
                return Err(GaitError::ColumnCount {
                    origin: origin.to_string(),
                    line: ln,
                    header_line,
                    declared,
                    found: cells.len(),
                });
            }
            return Err(GaitError::RowLength {
                origin: origin.to_string(),
                line: ln,
                expected: ncol,
                found: cells.len(),
            });
        }
        for (j, cell) in cells.iter().enumerate() {
            let cell = cell.trim();
            let v: f64 = cell.parse().map_err(|_| GaitError::BadNumber {
                origin: origin.to_string(),
                line: ln,
                column: j + 1,
                name: labels[j].to_string(),
                text: cell.to_string(),
            })?;
            if !v.is_finite() {
                return Err(GaitError::NonFinite {
                    origin: origin.to_string(),
                    line: ln,
                    column: j + 1,
                    name: labels[j].to_string(),
                    text: cell.to_string(),
                });
            }
            if v.abs() > crate::MAX_ABS_VALUE {
                return Err(GaitError::OutOfRange {
                    origin: origin.to_string(),
                    line: ln,
                    column: j + 1,
                    name: labels[j].to_string(),
                    text: cell.to_string(),
                    limit: crate::MAX_ABS_VALUE,
                });
            }
            if j == 0
                && let Some(&prev) = data[0].last()
            {
                if v <= prev {
                    return Err(GaitError::TimeNotIncreasing {
                        origin: origin.to_string(),
                        line: ln,
                        previous: prev,
                        value: v,
                    });
                }
                if v - prev < crate::MIN_TIME_STEP_S {
                    return Err(GaitError::TimeStepTooSmall {
                        origin: origin.to_string(),
                        line: ln,
                        previous: prev,
                        value: v,
                        step: v - prev,
                        min_step: crate::MIN_TIME_STEP_S,
                    });
                }
            }
            data[j].push(v);
        }
    }
    let mut it = data.into_iter();
    let time = it.next().unwrap_or_default();
    let columns = labels[1..]
        .iter()
        .zip(it)
        .map(|(name, mut values)| {
            let kind = if opts.angle_columns.is_empty() {
                ColumnKind::from_label(name)
            } else if opts.angle_columns.iter().any(|a| a == name) {
                ColumnKind::Angle
            } else {
                match ColumnKind::from_label(name) {
                    ColumnKind::Angle => ColumnKind::Other,
                    k => k,
                }
            };
            if degrees && kind == ColumnKind::Angle {
                values.iter_mut().for_each(|v| *v = v.to_radians());
            }
            Column {
                name: name.to_string(),
                kind,
                values,
            }
        })
        .collect();
    Ok(Table {
        origin: origin.to_string(),
        time_label: labels[0].to_string(),
        time,
        columns,
        header: Vec::new(),
    })
}

/// Formats a number: fixed decimals or the shortest exact text.
pub(crate) fn fmt_num(out: &mut String, v: f64, decimals: Option<usize>) {
    let _ = match decimals {
        Some(d) => write!(out, "{v:.d$}"),
        None => write!(out, "{v}"),
    };
}

/// Storage text for a table (tab-separated, OpenSim's header).
pub fn storage_string(table: &Table, name: &str, opts: &WriteOptions) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "{name}");
    let _ = writeln!(s, "version=1");
    let _ = writeln!(s, "nRows={}", table.len());
    let _ = writeln!(s, "nColumns={}", table.columns.len() + 1);
    let _ = writeln!(
        s,
        "inDegrees={}",
        if opts.in_degrees { "yes" } else { "no" }
    );
    for (k, v) in &table.header {
        if !k.is_empty()
            && !matches!(
                k.as_str(),
                "version"
                    | "nRows"
                    | "nColumns"
                    | "inDegrees"
                    | "name"
                    | "datarows"
                    | "datacolumns"
                    | "range"
            )
        {
            let _ = writeln!(s, "{k}={v}");
        }
    }
    let _ = writeln!(s, "endheader");
    s.push_str(&table.time_label);
    for c in &table.columns {
        s.push('\t');
        s.push_str(&c.name);
    }
    s.push('\n');
    for i in 0..table.len() {
        fmt_num(&mut s, table.time[i], opts.decimals);
        for c in &table.columns {
            s.push('\t');
            let v = if opts.in_degrees && c.kind == ColumnKind::Angle {
                c.values[i].to_degrees()
            } else {
                c.values[i]
            };
            fmt_num(&mut s, v, opts.decimals);
        }
        s.push('\n');
    }
    s
}

/// Writes a table as an OpenSim Storage file (the first header line is the file name).
pub fn write_storage(table: &Table, path: &Path, opts: &WriteOptions) -> Result<(), GaitError> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "table".into());
    write_atomic(path, storage_string(table, &name, opts).as_bytes())
}

/// Writes `bytes` to `path` through a temporary file in the same directory, flushed and
/// renamed over `path`, so an interrupted run never leaves a truncated file behind.
pub(crate) fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), GaitError> {
    use std::io::Write as _;
    use std::sync::atomic::{AtomicU64, Ordering};
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let io = |source| GaitError::Io {
        path: path.to_path_buf(),
        source,
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "table".into());
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => std::path::PathBuf::from("."),
    };
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let tmp = dir.join(format!(".{name}.tmp-{}-{n}", std::process::id()));
    let written = (|| -> std::io::Result<()> {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if let Err(e) = written {
        let _ = std::fs::remove_file(&tmp);
        return Err(io(e));
    }
    Ok(())
}
