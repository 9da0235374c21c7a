//! The batch-engine files of docs/sweeps.md run as written: the SLURM array script (with the
//! variables SLURM sets), the Kubernetes Indexed Job's container command (with
//! JOB_COMPLETION_INDEX) and, where GNU parallel is installed, parallel.sh — each as four
//! concurrent shard processes, then merge.sh; the merged table equals the unsharded run.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/..");
const SPEC: &str = "fixtures/sweeps/legs.json";

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("biped-engines-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn cmd(program: &str, out: &Path) -> Command {
    let mut c = Command::new(program);
    c.current_dir(ROOT)
        .env("SPEC", SPEC)
        .env("OUT", out)
        .env("BIN", env!("CARGO_BIN_EXE_xtask"))
        .env("RAYON_NUM_THREADS", "1")
        .stdout(Stdio::null());
    c
}

fn unsharded(name: &str) -> PathBuf {
    let d = tmp(&format!("whole-{name}"));
    let ok = Command::new(env!("CARGO_BIN_EXE_xtask"))
        .current_dir(ROOT)
        .stdout(Stdio::null())
        .args(["sweep", "--spec", SPEC, "--out", &d.display().to_string()])
        .status()
        .map(|s| s.success());
    assert_eq!(ok.ok(), Some(true));
    d
}

fn run_four(make: impl Fn(usize) -> Command, out: &Path) {
    let children: Vec<_> = (0..4).map(|i| make(i).spawn()).collect();
    for c in children {
        let ok = c.and_then(|mut c| c.wait()).map(|s| s.success());
        assert_eq!(ok.ok(), Some(true));
    }
    let ok = cmd("bash", out)
        .arg("tools/sweeps/merge.sh")
        .status()
        .map(|s| s.success());
    assert_eq!(ok.ok(), Some(true));
}

fn same(a: &Path, b: &Path) {
    for f in [
        "results.jsonl",
        "results.csv",
        "table.md",
        "sensitivity.csv",
        "summary.json",
    ] {
        let x = std::fs::read(a.join(f)).unwrap_or_default();
        assert!(!x.is_empty(), "{f}");
        assert!(
            x == std::fs::read(b.join(f)).unwrap_or_default(),
            "{f} differs"
        );
    }
}

#[test]
fn slurm_array_script_runs_as_written() {
    let whole = unsharded("slurm");
    let out = tmp("slurm");
    run_four(
        |i| {
            let mut c = cmd("bash", &out);
            c.arg("tools/sweeps/slurm.sbatch")
                .env("SLURM_ARRAY_TASK_ID", i.to_string())
                .env("SLURM_ARRAY_TASK_COUNT", "4")
                .env("SLURM_SUBMIT_DIR", ROOT)
                .env("SLURM_CPUS_PER_TASK", "1");
            c
        },
        &out,
    );
    same(&whole, &out.join("merged"));
}

#[test]
fn kubernetes_indexed_job_command_runs_as_written() {
    let yaml = std::fs::read_to_string(Path::new(ROOT).join("tools/sweeps/k8s-indexed-job.yaml"))
        .unwrap_or_default();
    // The container's command: ["sh", "-c", "<script>"].
    let line = yaml
        .lines()
        .find(|l| l.trim_start().starts_with("command: [\"sh\", \"-c\", "))
        .unwrap_or_default();
    let script = line
        .trim()
        .trim_start_matches("command: [\"sh\", \"-c\", \"")
        .trim_end_matches("\"]")
        .replace("\\\"", "\"");
    assert!(script.contains("$JOB_COMPLETION_INDEX"), "{line}");
    let whole = unsharded("k8s");
    let out = tmp("k8s");
    run_four(
        |i| {
            let mut c = cmd("sh", &out);
            c.args(["-c", &script])
                .env("JOB_COMPLETION_INDEX", i.to_string());
            c
        },
        &out,
    );
    same(&whole, &out.join("merged"));
}

#[test]
fn gnu_parallel_script_runs_as_written() {
    if Command::new("parallel").arg("--version").output().is_err() {
        eprintln!("skipped: GNU parallel is not installed (tools/sweeps/parallel.sh needs it)");
        return;
    }
    let whole = unsharded("parallel");
    let out = tmp("parallel");
    let ok = cmd("bash", &out)
        .arg("tools/sweeps/parallel.sh")
        .env("N", "4")
        .status()
        .map(|s| s.success());
    assert_eq!(ok.ok(), Some(true));
    same(&whole, &out.join("merged"));
}
