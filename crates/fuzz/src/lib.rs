//! # biped-fuzz — inputs that can never hang or crash biped (issue 13)
//!
//! A seeded, deterministic mutation fuzzer on stable Rust (no cargo-fuzz, no nightly):
//!
//! - [`mutate`]: AFL-style stacked edits aware of numbers, lines and columns (bit flips,
//!   token swaps, extreme numbers `1e308`, `-0`, `NaN`, `1e999999999`, very long lines,
//!   truncation, duplicated columns and lines, swapped lines = non-monotonic time);
//! - [`targets`]: every parser (robot JSON, DH chain JSON, `.mot`/`.sto`, CSV, ExternalLoads
//!   XML, `.osim`) and the library path behind its command (FK, Jacobian, workspace, dynamics
//!   at the standing pose, filter and derivatives, gait events, strides, mean cycles, the
//!   reference trajectory, GRF events, the human model), with the checks: finite outputs or
//!   a one-line typed error;
//! - [`campaign`]: in-process runs under `catch_unwind` on a worker thread with a deadline
//!   per input (no panic, no hang), reproducible from (seed, index);
//! - [`cli`]: the real command line as a subprocess, killed at a time limit, exit 0 with
//!   clean JSON or exit 2 with one line.
//!
//! `cargo xtask fuzz --runs N` drives it; `tests/budget.rs` is the bounded CI run.

pub mod campaign;
pub mod cli;
mod error;
pub mod mutate;
mod seeds;
mod sweep_target;
pub mod targets;

pub use campaign::{Config, Counts, Finding, Summary, input, run_campaign};
pub use cli::{CliVerdict, run_cli};
pub use error::FuzzError;
pub use seeds::seeds;
pub use targets::{Context, Problem, Seed, Target, Verdict};

/// A printable table of a campaign's counts and findings.
pub fn report(s: &Summary) -> String {
    let mut out = String::from(
        "| target | inputs | accepted | rejected (one line) | findings |\n|---|---|---|---|---|\n",
    );
    for (t, c) in &s.per_target {
        out.push_str(&format!(
            "| {} | {} | {} | {} | {} |\n",
            t.name(),
            c.runs,
            c.accepted,
            c.rejected,
            c.findings
        ));
    }
    out.push_str(&format!(
        "\n{} inputs in {:.1} s, slowest {:.1} ms (input {}), {} findings\n",
        s.runs(),
        s.seconds,
        1e3 * s.slowest.0,
        s.slowest.1,
        s.findings.len()
    ));
    // Distinct problems: findings grouped by target, kind and message with numbers removed.
    let mut groups: std::collections::BTreeMap<(String, &str, String), (usize, u64)> =
        std::collections::BTreeMap::new();
    for f in &s.findings {
        let shape: String = f
            .problem
            .detail
            .chars()
            .filter(|c| !c.is_ascii_digit())
            .take(120)
            .collect();
        let e = groups
            .entry((f.target.name().to_string(), f.problem.kind, shape))
            .or_insert((0, f.index));
        e.0 += 1;
    }
    if !groups.is_empty() {
        out.push_str(&format!("{} distinct problems:\n", groups.len()));
    }
    for ((t, k, shape), (n, first)) in &groups {
        out.push_str(&format!(
            "- {t}: {k}: {shape} ({n}×, first input {first})\n"
        ));
    }
    for f in s.findings.iter().take(20) {
        out.push_str(&format!(
            "- input {} ({} from {}): {}: {}\n",
            f.index,
            f.target.name(),
            f.seed_name,
            f.problem.kind,
            f.problem.detail.chars().take(300).collect::<String>()
        ));
    }
    out
}
