//! Results logs read as streams (issue 25), so that a shard's memory does not grow with its
//! row count: a log is scanned line by line (the torn-line rule of [`crate::sweep::parse_lines`]:
//! a last line without its newline, or one that does not parse, is the variant that was
//! running when the process died; a bad line in the middle is an error), and only *where*
//! each row lies is kept (variant index, file, byte offset and length: 24 bytes a row).
//! [`RowSet`] sorts those places by variant index, applies the merge rules (every variant of
//! the design exactly once; a variant given twice must carry the same row) and hands the
//! rows back one at a time in index order, each read and parsed from its line again.

use std::collections::HashMap;
use std::fs::File;
use std::io::{BufRead, BufReader, Read, Seek, SeekFrom};
use std::path::{Path, PathBuf};

use crate::error::ScenarioError;
use crate::sweep::eval::Row;

fn io_error(path: &Path, e: &std::io::Error) -> ScenarioError {
    ScenarioError::Results {
        path: path.display().to_string(),
        message: format!("cannot read: {e}"),
    }
}

/// Calls `each(row, offset, len)` for every complete row of a results log, in file order
/// (`offset` and `len`: the line's bytes without its newline); returns the byte length of
/// the complete prefix (the caller may cut a torn tail off at that length).
pub fn scan_log<R: BufRead>(
    mut reader: R,
    path: &str,
    mut each: impl FnMut(Row, u64, usize) -> Result<(), ScenarioError>,
) -> Result<u64, ScenarioError> {
    let io = |e: std::io::Error| ScenarioError::Results {
        path: path.into(),
        message: format!("cannot read: {e}"),
    };
    let mut buf = Vec::new();
    let mut good = 0u64;
    let mut line_no = 0usize;
    loop {
        buf.clear();
        let n = reader.read_until(b'\n', &mut buf).map_err(io)?;
        if n == 0 || buf.last() != Some(&b'\n') {
            return Ok(good); // the end, or a torn line without its newline
        }
        line_no += 1;
        match serde_json::from_slice::<Row>(&buf[..n - 1]) {
            Ok(row) => each(row, good, n - 1)?,
            Err(e) => {
                // Only the last line may be torn; a bad line in the middle is a broken file.
                if rest_is_blank(&mut reader).map_err(io)? {
                    return Ok(good);
                }
                return Err(ScenarioError::Results {
                    path: path.into(),
                    message: format!(
                        "line {line_no}: not a result row ({e}); the file was edited or mixes sweeps"
                    ),
                });
            }
        }
        good += n as u64;
    }
}

fn rest_is_blank<R: Read>(r: &mut R) -> std::io::Result<bool> {
    let mut chunk = [0u8; 8192];
    loop {
        match r.read(&mut chunk)? {
            0 => return Ok(true),
            n if chunk[..n].iter().all(u8::is_ascii_whitespace) => {}
            _ => return Ok(false),
        }
    }
}

/// Where one row's line lies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct RowAt {
    index: usize,
    offset: u64,
    source: u32,
    len: u32,
}

/// The rows of one or more results logs, by variant index (module header).
#[derive(Debug)]
pub struct RowSet {
    paths: Vec<PathBuf>,
    at: Vec<RowAt>,
}

/// Most logs held open at once while rows are read back (a merge of thousands of shards
/// reopens files rather than run out of descriptors).
const OPEN_FILES: usize = 256;

impl RowSet {
    /// Scans the logs at `paths` (a missing file holds no rows). With `total` (a merge), every
    /// variant 0 … total − 1 must appear, none outside; in any case a variant given twice
    /// must carry the same row (it is then kept once).
    pub fn scan(paths: &[PathBuf], total: Option<usize>) -> Result<RowSet, ScenarioError> {
        let mut items = Vec::new();
        for (source, path) in paths.iter().enumerate() {
            if !path.exists() {
                continue;
            }
            let f = File::open(path).map_err(|e| io_error(path, &e))?;
            let name = path.display().to_string();
            scan_log(BufReader::new(f), &name, |row, offset, len| {
                let len = u32::try_from(len).map_err(|_| ScenarioError::Results {
                    path: name.clone(),
                    message: format!("variant {}: a line of more than 4 GB", row.index),
                })?;
                items.push((
                    row.index,
                    source,
                    RowAt {
                        index: row.index,
                        offset,
                        source: source as u32,
                        len,
                    },
                ));
                Ok(())
            })?;
        }
        let names: Vec<String> = paths.iter().map(|p| p.display().to_string()).collect();
        let mut reader = Reader::default();
        let at = order_checked(items, total, &names, |a, b| {
            Ok(reader.row(paths, a)? == reader.row(paths, b)?)
        })?;
        Ok(RowSet {
            paths: paths.to_vec(),
            at,
        })
    }

    /// Number of rows (distinct variants).
    pub fn len(&self) -> usize {
        self.at.len()
    }

    /// Whether there is no row.
    pub fn is_empty(&self) -> bool {
        self.at.is_empty()
    }

    /// Calls `f` with every row in index order, each parsed from its line again.
    pub fn for_each<E: From<ScenarioError>>(
        &self,
        mut f: impl FnMut(Row) -> Result<(), E>,
    ) -> Result<(), E> {
        let mut reader = Reader::default();
        for a in &self.at {
            f(reader.row(&self.paths, a)?)?;
        }
        Ok(())
    }
}

/// Open logs and a line buffer for reading rows back by place.
#[derive(Default)]
struct Reader {
    files: HashMap<u32, File>,
    buf: Vec<u8>,
}

impl Reader {
    fn row(&mut self, paths: &[PathBuf], a: &RowAt) -> Result<Row, ScenarioError> {
        let path = &paths[a.source as usize];
        if !self.files.contains_key(&a.source) {
            if self.files.len() >= OPEN_FILES {
                self.files.clear();
            }
            let f = File::open(path).map_err(|e| io_error(path, &e))?;
            self.files.insert(a.source, f);
        }
        let f = self
            .files
            .get_mut(&a.source)
            .ok_or_else(|| io_error(path, &std::io::Error::other("file not open")))?;
        self.buf.resize(a.len as usize, 0);
        f.seek(SeekFrom::Start(a.offset))
            .and_then(|_| f.read_exact(&mut self.buf))
            .map_err(|e| io_error(path, &e))?;
        serde_json::from_slice(&self.buf).map_err(|e| ScenarioError::Results {
            path: path.display().to_string(),
            message: format!(
                "variant {}: the line read back at byte {} is not the row scanned there ({e}); was the file changed meanwhile?",
                a.index, a.offset
            ),
        })
    }
}

/// The merge rules on (variant index, source, item) triples: sorted by index (stable: a
/// variant given twice keeps its later copy, after `same` says both carry the same row),
/// none at or beyond `total`, and with `total` every variant below it present.
pub(crate) fn order_checked<T>(
    mut items: Vec<(usize, usize, T)>,
    total: Option<usize>,
    names: &[String],
    mut same: impl FnMut(&T, &T) -> Result<bool, ScenarioError>,
) -> Result<Vec<T>, ScenarioError> {
    let name = |s: usize| names.get(s).cloned().unwrap_or_else(|| "merge".into());
    if let Some(total) = total
        && let Some((i, s, _)) = items.iter().find(|(i, _, _)| *i >= total)
    {
        return Err(ScenarioError::Results {
            path: name(*s),
            message: format!("variant {i} is outside this sweep's {total} variants"),
        });
    }
    items.sort_by_key(|(i, _, _)| *i);
    let mut out: Vec<(usize, T)> = Vec::with_capacity(items.len());
    for (i, s, t) in items {
        if let Some(last) = out.last_mut()
            && last.0 == i
        {
            if !same(&last.1, &t)? {
                return Err(ScenarioError::Results {
                    path: name(s),
                    message: format!("variant {i} appears twice with different results"),
                });
            }
            last.1 = t;
            continue;
        }
        out.push((i, t));
    }
    if let Some(total) = total
        && out.len() != total
    {
        let mut have = out.iter().map(|(i, _)| *i).peekable();
        let missing: Vec<usize> = (0..total)
            .filter(|i| {
                if have.peek() == Some(i) {
                    have.next();
                    false
                } else {
                    true
                }
            })
            .take(10)
            .collect();
        return Err(ScenarioError::Results {
            path: "merge".into(),
            message: format!(
                "{} of {total} variants have no result (first: {missing:?}); run or --resume the shards that hold them",
                total - out.len()
            ),
        });
    }
    Ok(out.into_iter().map(|(_, t)| t).collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::table::row_line;

    fn row(i: usize, x: f64) -> Row {
        Row {
            index: i,
            id: format!("v{i:06}"),
            status: "ok".into(),
            error: None,
            params: serde_json::Map::new(),
            metrics: [("m".to_string(), serde_json::json!(x))]
                .into_iter()
                .collect(),
        }
    }

    fn dir(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("biped-stream-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        let _ = std::fs::create_dir_all(&d);
        d
    }

    fn log(path: &Path, rows: &[Row], tail: &str) {
        let text: String = rows.iter().map(row_line).collect::<String>() + tail;
        std::fs::write(path, text).unwrap_or_default();
    }

    fn indices(set: &RowSet) -> Result<Vec<(usize, f64)>, ScenarioError> {
        let mut out = Vec::new();
        set.for_each(|r| -> Result<(), ScenarioError> {
            out.push((r.index, r.metrics["m"].as_f64().unwrap_or(f64::NAN)));
            Ok(())
        })?;
        Ok(out)
    }

    #[test]
    fn rows_come_back_in_index_order_across_logs() -> Result<(), ScenarioError> {
        // Two shards' logs in completion order, one with a torn last line, one variant
        // given twice with the same row: six variants, each once, by index.
        let d = dir("order");
        let (a, b) = (d.join("a.jsonl"), d.join("b.jsonl"));
        log(
            &a,
            &[row(4, 4.5), row(0, 0.5), row(2, 2.5)],
            "{\"index\":6,\"id\"",
        );
        log(
            &b,
            &[row(5, 5.5), row(1, 1.5), row(3, 3.5), row(2, 2.5)],
            "",
        );
        let set = RowSet::scan(&[a.clone(), b.clone(), d.join("none.jsonl")], Some(6))?;
        assert_eq!(set.len(), 6);
        let got = indices(&set)?;
        let want: Vec<(usize, f64)> = (0..6).map(|i| (i, i as f64 + 0.5)).collect();
        assert_eq!(got, want);
        // Without the second log, a merge misses three variants and says which.
        let e = RowSet::scan(std::slice::from_ref(&a), Some(6))
            .map(|_| ())
            .map_err(|e| e.to_string());
        assert_eq!(
            e,
            Err("merge: 3 of 6 variants have no result (first: [1, 3, 5]); run or --resume the shards that hold them".into())
        );
        // A single shard's log needs no total.
        assert_eq!(RowSet::scan(std::slice::from_ref(&a), None)?.len(), 3);
        // A variant outside the design, and one given twice with another result.
        assert!(
            RowSet::scan(&[a.clone(), b.clone()], Some(5))
                .is_err_and(|e| e.to_string().contains("outside this sweep's 5"))
        );
        let c = d.join("c.jsonl");
        log(&c, &[row(1, 9.0)], "");
        let e = RowSet::scan(&[a, b, c.clone()], Some(6)).map_err(|e| e.to_string());
        assert!(
            e.as_ref()
                .is_err_and(|m| m.starts_with(&c.display().to_string())
                    && m.contains("variant 1 appears twice")),
            "{e:?}"
        );
        let _ = std::fs::remove_dir_all(&d);
        Ok(())
    }

    #[test]
    fn a_bad_line_in_the_middle_is_an_error_and_a_torn_tail_is_not() {
        let good = row_line(&row(0, 1.0)) + &row_line(&row(1, 2.0));
        let mut n = 0;
        let scan = |t: &str, n: &mut usize| {
            scan_log(t.as_bytes(), "r.jsonl", |_, _, _| {
                *n += 1;
                Ok(())
            })
        };
        // A complete but unparsable last line followed by blanks is torn, not an error.
        let torn = format!("{good}{{\"index\":2,\"id\":\"v0\n  \n");
        assert_eq!(scan(&torn, &mut n).ok(), Some(good.len() as u64));
        assert_eq!(n, 2);
        let broken = format!(
            "{}garbage\n{}",
            row_line(&row(0, 1.0)),
            row_line(&row(1, 2.0))
        );
        let e = scan(&broken, &mut n).map_err(|e| e.to_string());
        assert!(e.is_err_and(|m| m.starts_with("r.jsonl: line 2: not a result row")));
    }
}
