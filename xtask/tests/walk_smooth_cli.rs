//! Issue 22 from the command line: the torque-rate bound, the step timing and the
//! unloaded-stance rule as flags (the
//! JSON says what ran and the largest 1 ms torque change stays within the bound), and
//! `walk --tune --recipe` with its bad inputs → one line on stderr and exit code 2.

mod common;
use common::{assert_bad, xtask};

#[test]
fn the_torque_rate_bound_holds_in_the_json_and_the_settings_are_reported() {
    let (code, out, err) = xtask(&[
        "walk",
        "--seconds",
        "3",
        "--torque-rate-nm-per-ms",
        "20",
        "--step-timing",
        "8:2:0.1",
        "--flight",
        "10:0.01",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    assert_eq!(v["torque_rate_nm_per_ms"], 20.0);
    assert_eq!(v["step_timing"]["gain_per_m"], 8.0);
    assert_eq!(v["step_timing"]["deadband_m"], 0.1);
    assert_eq!(v["flight"]["load_n"], 10.0);
    assert_eq!(v["flight"]["min_s"], 0.01);
    // 20 N·m per ms, to round-off over the ten 0.1 ms steps of a millisecond (1e-9).
    for j in ["hip_r", "knee_r", "ankle_r", "hip_l", "knee_l", "ankle_l"] {
        let c = v["torque_change_max_nm_per_ms"][j].as_f64().expect(j);
        assert!(c <= 20.0 + 1e-9, "{j}: {c}");
    }
}

#[test]
fn smooth_and_recipe_flags_bad_input_is_one_line_and_exit_2() {
    assert_bad(
        &["walk", "--torque-rate-nm-per-ms", "0"],
        "--torque-rate-nm-per-ms",
    );
    assert_bad(&["walk", "--step-timing", "fast"], "--step-timing");
    assert_bad(&["walk", "--step-timing", "8:9"], "max_rate");
    assert_bad(&["walk", "--step-timing", "1:2:3:4"], "--step-timing");
    assert_bad(&["walk", "--flight", "soft"], "--flight");
    assert_bad(&["walk", "--flight", "10:2"], "min_s");
    assert_bad(&["walk", "--flight", "10:0:1"], "--flight");
    assert_bad(&["walk", "--mode", "report", "--flight", "10"], "--flight");
    assert_bad(
        &["walk", "--mode", "report", "--torque-rate-nm-per-ms", "20"],
        "--torque-rate-nm-per-ms",
    );
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("recipe_cli");
    std::fs::create_dir_all(&dir).expect("dir");
    let recipe = dir.join("bad.json");
    std::fs::write(
        &recipe,
        "{\"schema_version\": 1, \"name\": \"x\", \"about\": \"\",\n \"start\": \"initial\", \"stages\": [], \"colour\": 1}",
    )
    .expect("write");
    let r = recipe.to_str().expect("utf-8");
    let out = dir.join("out");
    let o = out.to_str().expect("utf-8");
    assert_bad(&["walk", "--recipe", r, "--out", o], "give --tune");
    assert_bad(&["walk", "--tune", "--recipe", r], "needs --out");
    assert_bad(
        &[
            "walk",
            "--tune",
            "--recipe",
            r,
            "--out",
            o,
            "--seconds",
            "3",
        ],
        "--seconds",
    );
    assert_bad(
        &["walk", "--tune", "--recipe", r, "--out", o],
        "line 2, column",
    );
    std::fs::write(
        &recipe,
        "{\"schema_version\": 1, \"name\": \"x\", \"about\": \"\", \"start\": \"initial\", \"stages\": []}",
    )
    .expect("write");
    assert_bad(
        &["walk", "--tune", "--recipe", r, "--out", o],
        "at least one stage",
    );
}
