//! The command line as the tests meet it: run the built `xtask` binary from the repository
//! root, and check that bad input gives exit code 2 with one line on stderr.

use std::process::Command;

/// Runs `xtask ARGS` from the repository root: (exit code, stdout, stderr).
pub fn xtask(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args(args)
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
        .output()
        .expect("run xtask");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Bad input: exit code 2, one line on stderr containing `needle`, no panic. Returns stderr.
pub fn assert_bad(args: &[&str], needle: &str) -> String {
    let (code, _, err) = xtask(args);
    assert_eq!(code, 2, "exit code for {args:?}; stderr: {err}");
    assert!(
        err.contains(needle),
        "stderr for {args:?} lacks {needle:?}: {err}"
    );
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "one line expected: {err}");
    err
}
