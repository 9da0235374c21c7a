//! Shared command-line plumbing: bad-input errors (exit 2), number-list parsing, paths,
//! JSON output, progress bars that stay quiet when stderr is not a terminal.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Result;
use indicatif::{ProgressBar, ProgressStyle};

/// An error caused by the user's input (file, flag, value): exit code 2, one line.
#[derive(Debug)]
pub struct BadInput(pub String);

impl std::fmt::Display for BadInput {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for BadInput {}

/// Wraps any displayable error as bad input.
pub fn bad(msg: impl std::fmt::Display) -> anyhow::Error {
    anyhow::Error::new(BadInput(msg.to_string()))
}

/// Prints one line for the error chain and picks the exit code (2 for bad input).
pub fn report_error(e: &anyhow::Error) -> ExitCode {
    let is_bad = e.chain().any(|c| c.is::<BadInput>());
    let mut line = String::new();
    for (i, c) in e.chain().enumerate() {
        if i > 0 {
            line.push_str(": ");
        }
        line.push_str(&c.to_string());
    }
    // One line whatever the messages hold (a key or value quoted from a file may carry a
    // line break).
    let line = line.replace('\r', "\\r").replace('\n', "\\n");
    eprintln!("error: {line}");
    if is_bad {
        ExitCode::from(2)
    } else {
        ExitCode::from(1)
    }
}

/// Parses a comma- or whitespace-separated list of finite numbers; `what` names the flag.
pub fn parse_list(text: &str, what: &str) -> Result<Vec<f64>> {
    let mut out = Vec::new();
    for (i, tok) in text
        .split(|c: char| c == ',' || c.is_whitespace())
        .filter(|t| !t.is_empty())
        .enumerate()
    {
        let v: f64 = tok.parse().map_err(|_| {
            bad(format!(
                "{what}: value {} ({tok:?}) is not a number; expected e.g. \"0,1.05,0\"",
                i + 1
            ))
        })?;
        if !v.is_finite() {
            return Err(bad(format!(
                "{what}: value {} ({tok}) is not finite",
                i + 1
            )));
        }
        out.push(v);
    }
    Ok(out)
}

/// The workspace root (the directory holding `fixtures/`).
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."))
}

/// A file under `fixtures/`.
pub fn fixture(rel: &str) -> PathBuf {
    root().join("fixtures").join(rel)
}

/// The shared reference data directory (`../shared/data` beside the checkout), if present.
pub fn shared_data() -> Option<PathBuf> {
    let p = root().join("..").join("shared").join("data");
    p.is_dir().then_some(p)
}

/// Creates `dir` (and parents).
pub fn ensure_dir(dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir)
        .map_err(|e| anyhow::anyhow!("cannot create output directory {}: {e}", dir.display()))
}

/// Writes `bytes` to `path` atomically: a temporary file in the same directory
/// (`.<name>.tmp-<pid>-<n>`), flushed to disk, then renamed over `path` (rename within one
/// file system is atomic on POSIX and Windows), so a killed run leaves either the old file
/// or the complete new one, never a half-written file that looks complete.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    use std::io::Write as _;
    use std::sync::atomic::{AtomicU64, Ordering};
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let name = path
        .file_name()
        .ok_or_else(|| anyhow::anyhow!("cannot write {}: not a file path", path.display()))?;
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let tmp = dir.join(format!(
        ".{}.tmp-{}-{n}",
        name.to_string_lossy(),
        std::process::id()
    ));
    let written = (|| -> std::io::Result<()> {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if let Err(e) = written {
        let _ = std::fs::remove_file(&tmp);
        return Err(anyhow::anyhow!("cannot write {}: {e}", path.display()));
    }
    Ok(())
}

/// Reads a JSON file into `T` (size-capped by `biped_model::read_text`); an unreadable file
/// or a parse error is bad input naming `what` and the path (and line, column).
pub fn read_json<T: serde::de::DeserializeOwned>(path: &Path, what: &str) -> Result<T> {
    let text = biped_model::read_text(path)
        .map_err(|e| bad(format!("{what}{}: cannot read: {e}", path.display())))?;
    serde_json::from_str(&text).map_err(|e| {
        bad(format!(
            "{what}{}: line {}, column {}: {e}",
            path.display(),
            e.line(),
            e.column()
        ))
    })
}

/// Writes pretty JSON to `path` (atomically, [`write_atomic`]).
pub fn write_json(path: &Path, value: &serde_json::Value) -> Result<()> {
    let text = serde_json::to_string_pretty(value)?;
    write_atomic(path, (text + "\n").as_bytes())
}

/// Writes a text file (atomically, [`write_atomic`]).
pub fn write_text(path: &Path, text: &str) -> Result<()> {
    write_atomic(path, text.as_bytes())
}

/// Prints JSON to stdout; a closed pipe (`… --json | head`) ends the output quietly.
pub fn print_json(value: &serde_json::Value) -> Result<()> {
    use std::io::Write as _;
    let text = serde_json::to_string_pretty(value)?;
    let mut out = std::io::stdout().lock();
    match writeln!(out, "{text}").and_then(|_| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(anyhow::anyhow!("cannot write to stdout: {e}"))
        }
        _ => Ok(()),
    }
}

/// A progress bar on a terminal; hidden when stderr is piped (CI stays clean).
pub fn progress(len: u64, what: &str) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let pb = ProgressBar::new(len);
    if let Ok(style) =
        ProgressStyle::with_template("{msg:>14} [{bar:40}] {pos}/{len} ({elapsed}, eta {eta})")
    {
        pb.set_style(style.progress_chars("=> "));
    }
    pb.set_message(what.to_string());
    pb
}

/// Replaces a non-finite number by `null` in JSON (no NaN ever reaches an output file).
pub fn num(v: f64) -> serde_json::Value {
    if v.is_finite() {
        serde_json::json!(v)
    } else {
        serde_json::Value::Null
    }
}
