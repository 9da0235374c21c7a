//! Issue 13: a DH chain with extreme but finite numbers (the values the fuzz harness of
//! `crates/fuzz` puts in: a = 1e308 overflows the FK sum; limits ±1e308 make max − min = ∞
//! and q = ∞) gave infinite or NaN positions downstream. The chain validation rejects them,
//! naming the field.

#![allow(clippy::unwrap_used)]

use biped_model::{ChainDesc, MAX_CHAIN_ANGLE_RAD, MAX_CHAIN_LENGTH};
use serde_json::Value;

fn chain_json() -> Value {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/report_chain.json"
    );
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn err(field: &str, x: f64) -> String {
    let mut v = chain_json();
    v["joints"][1][field] = serde_json::json!(x);
    ChainDesc::from_json_str(&v.to_string(), "chain.json")
        .unwrap_err()
        .to_string()
}

#[test]
fn the_fixture_is_accepted() {
    // Table 2.1 of the report: seven joints, the worked example's d1 = −5 (fixtures/README.md).
    let c = ChainDesc::from_json_str(&chain_json().to_string(), "chain.json").unwrap();
    assert_eq!(c.joints.len(), 7);
    assert_eq!(c.joints[1].d, -5.0);
}

#[test]
fn huge_lengths_and_angles_are_rejected_with_the_field() {
    for (field, x) in [
        ("a", 1e308),
        ("d", -1e10),
        ("alpha_rad", 1e300),
        ("offset_rad", -2e4),
        ("max_rad", 1e308),
    ] {
        let e = err(field, x);
        assert!(
            e.contains(&format!("joints[1].{field}")) && e.contains("out of range"),
            "{field}: {e}"
        );
    }
    // min_rad −1e308 with max_rad 3.14: the range check alone would accept it.
    let e = err("min_rad", -1e308);
    assert!(e.contains("joints[1].min_rad") && e.contains("±1e4"), "{e}");
}

#[test]
fn values_at_the_bounds_are_accepted() {
    let mut v = chain_json();
    v["joints"][1]["a"] = serde_json::json!(MAX_CHAIN_LENGTH);
    v["joints"][1]["min_rad"] = serde_json::json!(-MAX_CHAIN_ANGLE_RAD);
    let c = ChainDesc::from_json_str(&v.to_string(), "chain.json").unwrap();
    // Kept as given, not clamped.
    assert_eq!(c.joints[1].a, MAX_CHAIN_LENGTH);
    assert_eq!(c.joints[1].min_rad, -MAX_CHAIN_ANGLE_RAD);
}

#[test]
fn a_json_error_quoting_a_line_break_stays_one_line() {
    // Fuzz finding (seed 2026, input 844948): a key holding the escape `\n`, which serde
    // decodes to a line break and quotes in its message.
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/report_chain.json"
    ))
    .unwrap()
    .replacen("\"min_rad\"", "\"m\\n_rad\"", 1);
    let e = ChainDesc::from_json_str(&text, "chain.json")
        .unwrap_err()
        .to_string();
    assert!(e.contains("unknown field") && !e.contains('\n'), "{e}");
}
