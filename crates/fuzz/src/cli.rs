//! The command paths, run as a user runs them: the real `xtask` binary as a subprocess on a
//! mutated file, killed at the time limit. Checks (issue 13): exit 0 with JSON on stdout that
//! parses and holds no NaN/infinity spelling, or exit 2 with exactly one line on stderr.
//! Anything else (exit 1, a signal, a panic's exit 101, a timeout) is a problem.

use std::ffi::OsString;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use crate::targets::Problem;

/// What a run of the command gave.
#[derive(Debug, Clone, PartialEq)]
pub enum CliVerdict {
    /// Exit 0, clean JSON.
    Accepted,
    /// Exit 2, one line.
    Rejected(String),
}

/// Runs `bin args…` with a time limit and checks its exit code and output.
pub fn run_cli(bin: &Path, args: &[OsString], limit: Duration) -> Result<CliVerdict, Problem> {
    let line = || {
        let a: Vec<String> = args
            .iter()
            .map(|s| s.to_string_lossy().into_owned())
            .collect();
        format!("{} {}", bin.display(), a.join(" "))
    };
    let mut child = Command::new(bin)
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| Problem {
            kind: "cannot start",
            detail: format!("{}: {e}", line()),
        })?;
    // Read the pipes on threads so a chatty child cannot block on a full pipe.
    let mut so = child.stdout.take();
    let mut se = child.stderr.take();
    let ro = std::thread::spawn(move || {
        let mut s = Vec::new();
        if let Some(p) = so.as_mut() {
            let _ = std::io::Read::read_to_end(p, &mut s);
        }
        s
    });
    let re = std::thread::spawn(move || {
        let mut s = Vec::new();
        if let Some(p) = se.as_mut() {
            let _ = std::io::Read::read_to_end(p, &mut s);
        }
        s
    });
    let t0 = Instant::now();
    let status = loop {
        match child.try_wait() {
            Ok(Some(s)) => break s,
            Ok(None) if t0.elapsed() > limit => {
                let _ = child.kill();
                let _ = child.wait();
                return Err(Problem {
                    kind: "hang",
                    detail: format!("killed after {limit:?}: {}", line()),
                });
            }
            Ok(None) => std::thread::sleep(Duration::from_millis(5)),
            Err(e) => {
                return Err(Problem {
                    kind: "cannot wait",
                    detail: format!("{}: {e}", line()),
                });
            }
        }
    };
    let stdout = String::from_utf8_lossy(&ro.join().unwrap_or_default()).into_owned();
    let stderr = String::from_utf8_lossy(&re.join().unwrap_or_default()).into_owned();
    match status.code() {
        Some(0) => {
            for bad in ["NaN", "inf", "Infinity"] {
                if stdout.contains(bad) {
                    return Err(Problem {
                        kind: "non-finite output",
                        detail: format!("stdout holds {bad:?}: {}", line()),
                    });
                }
            }
            // One JSON document, or JSON lines (`sweep --list`).
            let json_ok = serde_json::from_str::<serde_json::Value>(&stdout).is_ok()
                || stdout
                    .lines()
                    .filter(|l| !l.trim().is_empty())
                    .all(|l| serde_json::from_str::<serde_json::Value>(l).is_ok());
            if stdout.trim_start().starts_with('{') && !json_ok {
                return Err(Problem {
                    kind: "bad JSON",
                    detail: line(),
                });
            }
            Ok(CliVerdict::Accepted)
        }
        Some(2) => {
            let lines: Vec<&str> = stderr.lines().filter(|l| !l.trim().is_empty()).collect();
            if lines.len() == 1 {
                Ok(CliVerdict::Rejected(lines[0].to_string()))
            } else {
                Err(Problem {
                    kind: "exit 2 without one line",
                    detail: format!("{} lines on stderr: {}: {stderr:?}", lines.len(), line()),
                })
            }
        }
        code => Err(Problem {
            kind: "bad exit",
            detail: format!(
                "exit {code:?}: {}: {}",
                line(),
                stderr.lines().last().unwrap_or("")
            ),
        }),
    }
}
