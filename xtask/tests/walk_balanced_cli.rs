//! `walk --mode balanced` as a user meets it: the JSON fields of issue 10, and bad input →
//! one line on stderr and exit code 2.

mod common;
use common::{assert_bad, xtask};

#[test]
fn balanced_json_has_the_issue_fields_and_zero_residual() {
    let (code, out, err) = xtask(&["walk", "--mode", "balanced", "--seconds", "3", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    for k in [
        "stride_time_s",
        "stride_length_m",
        "step_count",
        "torque_peak_nm",
        "commanded_over_limit_fraction",
        "trunk_pitch_range_deg",
        "max_penetration_mm",
        "cost_of_transport",
        "mean_speed_mps",
        "rms_deg",
    ] {
        assert!(v.get(k).is_some(), "missing {k}");
    }
    assert_eq!(v["mode"], "balanced");
    assert_eq!(v["fell"], false, "{}", v["fall_reason"]);
    assert_eq!(v["residual"]["rms"]["y_N"], 0.0);
    for j in ["hip_r", "knee_r", "ankle_r", "hip_l", "knee_l", "ankle_l"] {
        assert_eq!(v["commanded_over_limit_fraction"][j], 0.0, "{j}");
        assert!(v["torque_peak_nm"][j].as_f64().expect("peak") <= 100.0 + 1e-9);
    }
}

#[test]
fn balanced_bad_input_is_one_line_and_exit_2() {
    assert_bad(
        &["walk", "--mode", "balanced", "--seconds", "-1"],
        "--seconds",
    );
    assert_bad(
        &["walk", "--mode", "balanced", "--seconds", "NaN"],
        "--seconds",
    );
    assert_bad(
        &["walk", "--mode", "balanced", "--ground", "ice"],
        "--ground",
    );
    assert_bad(
        &["walk", "--mode", "balanced", "--slope-deg", "45"],
        "--slope-deg",
    );
    assert_bad(
        &["walk", "--mode", "balanced", "--noise-deg", "-2"],
        "--noise-deg",
    );
    assert_bad(
        &["walk", "--mode", "balanced", "--torque-limit-nm", "100,100"],
        "--torque-limit-nm",
    );
    assert_bad(
        &["walk", "--mode", "balanced", "--torque-limit-nm", "0"],
        "torque_limit_nm",
    );
    // The rate bound needs the whole-body QP, and a positive rate.
    assert_bad(
        &["walk", "--mode", "balanced", "--qp-torque-rate", "20"],
        "--qp-torque-rate",
    );
    assert_bad(
        &[
            "walk",
            "--mode",
            "balanced",
            "--whole-body-qp",
            "--qp-torque-rate",
            "0",
        ],
        "--qp-torque-rate",
    );
    for n in ["0", "51"] {
        assert_bad(
            &["walk", "--mode", "balanced", "--push-scan", n],
            "--push-scan",
        );
    }
    assert_bad(
        &[
            "walk",
            "--mode",
            "balanced",
            "--robot",
            "no/such/robot.json",
        ],
        "--robot",
    );
    assert_bad(
        &[
            "walk",
            "--mode",
            "balanced",
            "--params",
            "fixtures/robot.json",
        ],
        "fixtures/robot.json",
    );
    assert_bad(&["walk", "--mode", "walking"], "--mode");
    assert_bad(
        &["walk", "--mode", "balanced", "--tune-robust"],
        "--tune-robust needs --tune",
    );
    assert_bad(
        &["walk", "--mode", "balanced", "--motor", "no-such-motor"],
        "--motor",
    );
    assert_bad(&["study", "pso-walk", "--seeds", "0"], "--seeds");
}

#[test]
fn an_unbalanceable_robot_is_refused_or_falls_honestly() {
    // A trunk five times heavier than the default (184 kg on 100 N·m motors): the run either
    // refuses it with one line or reports the fall — never a panic, hang or NaN.
    let dir = std::env::temp_dir().join(format!("biped-heavy-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../fixtures/robot.json"
    ))
    .expect("robot");
    let mut v: serde_json::Value = serde_json::from_str(&text).expect("json");
    let m = v["segments"]["trunk"]["mass_kg"].as_f64().expect("mass");
    v["segments"]["trunk"]["mass_kg"] = serde_json::json!(5.0 * m);
    let total = v["total_mass_kg"].as_f64().expect("total");
    v["total_mass_kg"] = serde_json::json!(total + 4.0 * m);
    let path = dir.join("heavy.json");
    std::fs::write(&path, serde_json::to_string(&v).expect("ser")).expect("write");
    let p = path.to_string_lossy().to_string();
    let (code, out, err) = xtask(&[
        "walk",
        "--mode",
        "balanced",
        "--seconds",
        "3",
        "--robot",
        &p,
        "--json",
    ]);
    assert!(!err.contains("panicked"), "{err}");
    if code == 0 {
        let s: serde_json::Value = serde_json::from_str(&out).expect("json");
        // It must not be reported as a walk: a fall or a stop (the joint-rate runaway test).
        assert_eq!(
            s["completed"], false,
            "a 184 kg trunk on these motors should not walk"
        );
        assert!(s["fell"] == true || s["diverged"].is_string(), "{s}");
        assert!(!out.contains("NaN"));
    } else {
        assert_eq!(code, 2, "{err}");
    }
}

#[test]
fn sizing_the_free_walk_gives_back_its_own_torques() {
    // Issue 11's torque_check on the robot's own free walk (issue 10), recorded at the
    // default 1 kHz: inverse dynamics of the series must return the applied torques and no
    // base force (aim ≤ 0.5 N·m RMS per joint, base ≤ 1 % of the body weight).
    let dir = std::env::temp_dir().join(format!("biped-free-walk-{}", std::process::id()));
    let d = dir.to_string_lossy().to_string();
    let (code, _, err) = xtask(&["walk", "--mode", "balanced", "--seconds", "2", "--out", &d]);
    assert_eq!(code, 0, "{err}");
    let series = dir.join("walk_balanced_series.csv");
    let s = series.to_string_lossy().to_string();
    let (code, out, err) = xtask(&["sizing", "--motion", &s, "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    let tc = &v["torque_check"];
    for j in tc["joints_nm"].as_array().expect("joints") {
        let rms = j["rms"].as_f64().expect("rms");
        assert!(rms <= 0.5, "{}: {rms} N·m RMS", j["name"]);
    }
    for f in tc["base_rms_fraction_of_weight"].as_array().expect("base") {
        assert!(f.as_f64().expect("fraction") <= 0.01, "{f}");
    }
}

#[test]
fn plan_flags_bad_input_is_one_line_and_exit_2() {
    assert_bad(
        &["walk", "--mode", "balanced", "--plan", "no/such/plan.json"],
        "--plan",
    );
    // A robot file is not a plan: the JSON error names the file, line and column.
    assert_bad(
        &[
            "walk",
            "--mode",
            "balanced",
            "--plan",
            "fixtures/robot.json",
        ],
        "line",
    );
    assert_bad(
        &["walk", "--mode", "balanced", "--planned-force-share", "0.5"],
        "needs a planned stride",
    );
    assert_bad(
        &[
            "walk",
            "--mode",
            "balanced",
            "--plan",
            "fixtures/walk/stride_plan.json",
            "--planned-force-share",
            "2",
        ],
        "--planned-force-share",
    );
    assert_bad(
        &[
            "walk",
            "--mode",
            "balanced",
            "--plan",
            "fixtures/walk/stride_plan.json",
            "--plan-stride",
        ],
        "give one",
    );
    assert_bad(
        &["walk", "--mode", "balanced", "--tune-keep-shape"],
        "--tune-keep-shape needs --tune",
    );
    assert_bad(
        &["walk", "--tune-init-spread", "0.1"],
        "--tune-init-spread needs --tune",
    );
    assert_bad(
        &["walk", "--tune", "--tune-init-spread", "1.5"],
        "--tune-init-spread",
    );
    assert_bad(
        &[
            "walk",
            "--mode",
            "balanced",
            "--shape-swing-fade",
            "ankle,elbow",
        ],
        "unknown joint kind \"elbow\"",
    );
    assert_bad(
        &["walk", "--mode", "balanced", "--tune-weights", "speed=2"],
        "--tune-weights needs --tune",
    );
    assert_bad(
        &[
            "walk",
            "--mode",
            "balanced",
            "--tune",
            "--tune-weights",
            "speed=2,sped=1",
        ],
        "unknown weight \"sped\"",
    );
    assert_bad(
        &[
            "walk",
            "--mode",
            "balanced",
            "--tune",
            "--tune-weights",
            "speed=-1",
        ],
        "must be finite and in [0, 1e6]",
    );
    assert_bad(
        &[
            "walk",
            "--mode",
            "balanced",
            "--tune",
            "--tune-window-s",
            "0.1",
        ],
        "the rollout window must be 0.5–30 s",
    );
    assert_bad(
        &[
            "walk",
            "--mode",
            "balanced",
            "--tune",
            "--tune-particles",
            "1",
        ],
        "--tune-particles",
    );
}

#[test]
fn a_plan_with_a_share_of_its_forces_is_tracked() {
    // `--plan FILE --planned-force-share S` (the retired planned set's settings, on the
    // default set): the walk tracks the plan and says so; the share is echoed.
    let (code, out, err) = common::xtask(&[
        "walk",
        "--seconds",
        "2",
        "--plan",
        "fixtures/walk/stride_plan.json",
        "--planned-force-share",
        "0.5",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    assert_eq!(v["tracks"], "planned stride (biped_sim::stride)");
    assert_eq!(v["planned_force_share"], 0.5);
}

#[test]
fn whole_body_qp_settings_in_a_params_file_are_checked() {
    // A tuned-parameter file carrying whole-body QP settings: a friction coefficient below
    // zero and a misspelt field are each refused with one line naming the field.
    let dir = std::env::temp_dir().join(format!("biped-wbc-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let text = std::fs::read_to_string("../fixtures/walk/balanced.json")
        .or_else(|_| std::fs::read_to_string("fixtures/walk/balanced.json"))
        .expect("fixture");
    let mut v: serde_json::Value = serde_json::from_str(&text).expect("json");
    let mut wbc = serde_json::json!({
        "w_joint": 1.0, "w_pitch": 10.0, "w_contact": 1000.0, "w_landing": 1000.0,
        "landing_kp": 2500.0, "landing_kd": 100.0, "engage_n": 50.0, "w_com": 10.0,
        "com_kp": 10.0, "com_kd": 5.0, "w_force": 1e-4, "friction": -1.0,
        "flat_from": 0.05, "flat_to": 0.4, "every_steps": 1
    });
    // Writes `v` with these QP settings and expects one line naming `needle`.
    let refused = |v: &mut serde_json::Value, wbc: &serde_json::Value, name: &str, needle: &str| {
        v["whole_body_qp"] = wbc.clone();
        let path = dir.join(name);
        std::fs::write(&path, v.to_string()).expect("write");
        let p = path.display().to_string();
        assert_bad(
            &[
                "walk",
                "--mode",
                "balanced",
                "--seconds",
                "1",
                "--params",
                &p,
            ],
            needle,
        );
    };
    refused(&mut v, &wbc, "bad_friction.json", "wbc.friction");
    wbc["friction"] = 0.7.into();
    wbc["frction"] = 0.7.into();
    refused(&mut v, &wbc, "typo.json", "frction");
    // A misspelt joint kind in the swing fade is refused too.
    wbc = serde_json::json!(null);
    v["shape_swing_fade"] = serde_json::json!({"ankel": true});
    refused(&mut v, &wbc, "fade_typo.json", "ankel");
}

#[test]
fn the_qp_set_walks_with_the_human_stride_and_no_fallback() {
    // fixtures/walk/balanced_qp.json carries the whole-body QP's settings and the swing fade
    // of the knees' and ankles' reshaping: the walk uses the QP (no step falls back to
    // computed torque), plans within ±100 N·m, its stride time is the human's within 10 %
    // and every joint's RMS error against the human is within issue 10's 5° (the committed
    // run over 10 s: 1.202 s against 1.226 s; RMS 3.6–4.8°).
    let v = walk_for("fixtures/walk/balanced_qp.json", "10");
    assert_eq!(v["fell"], false, "{}", v["fall_reason"]);
    assert_eq!(v["allocation"], "whole-body QP (biped_sim::balance::wbc)");
    assert_eq!(v["fallback_steps"], 0);
    assert_eq!(v["whole_body_qp"]["every_steps"], 10);
    assert_eq!(v["shape_swing_fade"]["knee"], true);
    assert_eq!(v["shape_swing_fade"]["ankle"], true);
    assert_eq!(v["shape_swing_fade"]["hip"], false);
    for (j, f) in v["commanded_over_limit_fraction"].as_object().expect("map") {
        assert_eq!(f.as_f64(), Some(0.0), "{j}");
    }
    for (j, e) in v["rms_deg"].as_object().expect("map") {
        let e = e.as_f64().expect("rms");
        assert!(
            e <= 5.0,
            "{j}: {e} deg RMS against the human (issue 10: <= 5)"
        );
    }
    assert_human_stride_time(&v);
}

/// A 6 s balanced walk of a committed set, its JSON summary.
/// A balanced walk of a committed set for `seconds`, its JSON summary.
fn walk_for(params: &str, seconds: &str) -> serde_json::Value {
    let (code, out, err) = xtask(&[
        "walk",
        "--mode",
        "balanced",
        "--seconds",
        seconds,
        "--params",
        params,
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    serde_json::from_str(&out).expect("json")
}

/// The stride time within 10 % of the human's (issue 10's aim).
fn assert_human_stride_time(v: &serde_json::Value) {
    let st = v["stride_time_s"].as_f64().expect("stride");
    let reference = v["reference_stride_time_s"].as_f64().expect("reference");
    assert!(
        (st - reference).abs() <= 0.1 * reference,
        "{st} vs {reference}"
    );
}

#[test]
fn torque_limits_come_from_the_flag_the_motor_or_the_robot_file() {
    let limits = |args: &[&str]| -> Vec<f64> {
        let mut a = vec!["walk", "--mode", "balanced", "--seconds", "0.5", "--json"];
        a.extend_from_slice(args);
        let (code, out, err) = xtask(&a);
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&out).expect("json");
        ["hip_r", "knee_r", "ankle_r", "hip_l", "knee_l", "ankle_l"]
            .iter()
            .map(|j| v["torque_limit_nm"][j].as_f64().expect("limit"))
            .collect()
    };
    // The report's ±100 N·m without anything else.
    assert_eq!(limits(&[]), vec![100.0; 6]);
    // `motor`: the peak of the motor `sizing` chooses, DM-J10010L-2EC, 120 N·m
    // (fixtures/motors.json, Seeed Studio's table).
    assert_eq!(limits(&["--torque-limit-nm", "motor"]), vec![120.0; 6]);
    // `envelope`: the same peak on the motor's torque–speed line (no-load 20.944 rad/s):
    // the walk's own motor check then finds every commanded torque on or under the line
    // (margin ≥ 0.99: the check reads the rates after the step, the allocation before it).
    let (code, out, err) = xtask(&[
        "walk",
        "--mode",
        "balanced",
        "--seconds",
        "3",
        "--json",
        "--torque-limit-nm",
        "envelope",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    assert_eq!(
        v["torque_speed_envelope_no_load_radps"],
        serde_json::json!(vec![20.944; 6])
    );
    for (j, e) in v["motor_check"]["joints"].as_object().expect("joints") {
        let m = e["envelope_margin"].as_f64().expect("margin");
        assert!(m >= 0.99, "{j}: envelope margin {m}");
    }
    // A robot file's torque_limits_nm, unless the flag overrides it.
    let dir = std::env::temp_dir().join(format!("biped-limits-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../fixtures/robot.json"
    ))
    .expect("robot");
    let mut v: serde_json::Value = serde_json::from_str(&text).expect("json");
    v["torque_limits_nm"] =
        serde_json::json!({"hip_nm": 130.0, "knee_nm": 110.0, "ankle_nm": 90.0});
    let path = dir.join("limits.json");
    std::fs::write(&path, serde_json::to_string(&v).expect("ser")).expect("write");
    let p = path.to_string_lossy().to_string();
    assert_eq!(
        limits(&["--robot", &p]),
        vec![130.0, 110.0, 90.0, 130.0, 110.0, 90.0]
    );
    assert_eq!(
        limits(&["--robot", &p, "--torque-limit-nm", "100"]),
        vec![100.0; 6]
    );
    v["torque_limits_nm"]["knee_nm"] = serde_json::json!(0.0);
    std::fs::write(&path, serde_json::to_string(&v).expect("ser")).expect("write");
    assert_bad(
        &["walk", "--mode", "balanced", "--robot", &p],
        "torque_limits_nm.knee_nm",
    );
    assert_bad(
        &[
            "walk",
            "--mode",
            "balanced",
            "--torque-limit-nm",
            "motor",
            "--motor",
            "no such motor",
        ],
        "--motor",
    );
}
