//! The command line as a user meets it: JSON shapes, and bad input → one line on stderr and
//! exit code 2 (no panic, no backtrace).

mod common;
use common::{assert_bad, xtask};

/// Report eq. 2.4 through the CLI (degrees at the edge).
#[test]
fn fk_json_reproduces_the_report_example() {
    let (code, out, _) = xtask(&[
        "fk",
        "--chain",
        "fixtures/report_chain.json",
        "--q",
        "0,60,0,0,60,0,0",
        "--deg",
        "--json",
    ]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    let p = v["position"].as_array().expect("position");
    // eq. 2.4: (8.66, 5, −15); 8.66 is 5√3 rounded.
    let want = [5.0 * 3f64.sqrt(), 5.0, -15.0];
    for (a, b) in p.iter().zip(want) {
        assert!((a.as_f64().unwrap_or(f64::NAN) - b).abs() < 1e-12);
    }
    assert_eq!(v["pose"].as_array().map(|r| r.len()), Some(4));
}

#[test]
fn fk_bad_input_exits_2() {
    assert_bad(
        &["fk", "--chain", "no/such.json", "--q", "0"],
        "no/such.json",
    );
    assert_bad(
        &[
            "fk",
            "--chain",
            "fixtures/report_chain.json",
            "--q",
            "0,0,0",
        ],
        "7 joints, but 3",
    );
    assert_bad(
        &[
            "fk",
            "--chain",
            "fixtures/report_chain.json",
            "--q",
            "0,a,0,0,0,0,0",
        ],
        "not a number",
    );
    assert_bad(
        &[
            "fk",
            "--chain",
            "fixtures/report_chain.json",
            "--q",
            "0,60,0,0,60,0,0",
            "--deg",
            "--check-limits",
        ],
        "knee",
    );
    assert_bad(
        &["fk", "--chain", "fixtures/README.md", "--q", "0"],
        "line 1, column",
    );
}

#[test]
fn workspace_json_shape_and_bad_input() {
    let (code, out, _) = xtask(&["workspace", "--samples", "2000", "--seed", "5", "--json"]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    assert_eq!(v["samples"], 2000);
    assert_eq!(v["seed"], 5);
    assert_eq!(v["min"].as_array().map(|a| a.len()), Some(3));
    assert!(v["volume"].as_f64().unwrap_or(0.0) > 0.0);
    assert_bad(&["workspace", "--samples", "0"], "--samples");
    assert_bad(
        &["workspace", "--robot", "fixtures/report_chain.json"],
        "unknown field `convention`",
    );
}
