//! One way into the walk (issue 24), as a user meets it: `walk` with no `--mode` is the free
//! walk; `--print-request` writes the request the flags built and `--request FILE` runs it
//! to the same JSON (wall time aside); a flag of another mode, a request file with an
//! unknown field or a flag beside `--request` exit 2 with one line naming it.

mod common;

use common::{assert_bad, xtask};
use serde_json::Value;

fn json(args: &[&str]) -> Value {
    let (code, out, err) = xtask(args);
    assert_eq!(code, 0, "{args:?}: {err}");
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("{args:?}: {e}: {out}"))
}

fn without_wall(mut v: Value) -> Value {
    if let Some(o) = v.as_object_mut() {
        o.remove("wall_s");
    }
    v
}

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("biped-request-{}", std::process::id()));
    std::fs::create_dir_all(&d).expect("dir");
    d.join(name)
}

#[test]
fn print_request_then_request_gives_the_flags_own_json() {
    // The QP set on a −1° slope with a torque limit and noise: fields of several kinds.
    let flags = [
        "walk",
        "--seconds",
        "3",
        "--params",
        "fixtures/walk/balanced_qp.json",
        "--slope-deg",
        "-1",
        "--noise-deg",
        "0.2",
        "--seed",
        "4",
        "--torque-limit-nm",
        "110",
    ];
    let req = json(&[&flags[..], &["--print-request"]].concat());
    assert_eq!(req["schema_version"], 1);
    assert_eq!(req["mode"], "balanced");
    assert_eq!(req["slope_deg"], -1.0);
    assert_eq!(req["torque_limit_nm"], 110.0);
    let path = tmp("qp.json");
    std::fs::write(&path, req.to_string()).expect("write");
    let by_flags = without_wall(json(&[&flags[..], &["--json"]].concat()));
    let p = path.display().to_string();
    let by_file = without_wall(json(&["walk", "--request", &p, "--json"]));
    assert_eq!(by_flags, by_file);
    assert_eq!(by_file["settings"]["slope_deg"], -1.0);
    // The report's mode through a request too.
    let r = json(&[
        "walk",
        "--mode",
        "supported",
        "--seconds",
        "0.2",
        "--print-request",
    ]);
    assert_eq!(r["mode"], "supported");
    let path = tmp("sup.json");
    std::fs::write(&path, r.to_string()).expect("write");
    let p = path.display().to_string();
    let a = without_wall(json(&["walk", "--request", &p, "--json"]));
    let b = without_wall(json(&[
        "walk",
        "--mode",
        "supported",
        "--seconds",
        "0.2",
        "--json",
    ]));
    assert_eq!(a, b);
    assert_eq!(a["mode"], "supported");
}

#[test]
fn a_flag_of_another_mode_is_refused_naming_it() {
    assert_bad(&["walk", "--mode", "report", "--tune"], "--tune");
    assert_bad(
        &["walk", "--mode", "report", "--slope-deg", "1"],
        "--slope-deg is a setting of the free walk",
    );
    assert_bad(
        &["walk", "--mode", "supported", "--robustness"],
        "--robustness",
    );
    // The default mode is the free walk: the report's swarm flags are refused there.
    assert_bad(
        &["walk", "--pso", "snapshot"],
        "--pso is a setting of the report's experiment",
    );
    assert_bad(&["walk", "--window-ms", "20"], "--window-ms");
}

#[test]
fn bad_request_files_name_the_file_and_the_field() {
    let path = tmp("typo.json");
    std::fs::write(&path, "{\"schema_version\": 1,\n \"slope_dg\": 2}").expect("write");
    let p = path.display().to_string();
    let e = assert_bad(&["walk", "--request", &p], "slope_dg");
    assert!(e.contains(&p) && e.contains("line 2"), "{e}");
    std::fs::write(&path, "{\"schema_version\": 2}").expect("write");
    assert_bad(&["walk", "--request", &p], "schema_version");
    std::fs::write(&path, "{\"slope_deg\": 45}").expect("write");
    let e = assert_bad(&["walk", "--request", &p], "slope_deg");
    assert!(e.contains(&p), "{e}");
    std::fs::write(&path, "{\"mode\": \"report\", \"tune\": true}").expect("write");
    assert_bad(&["walk", "--request", &p], "tune");
    std::fs::write(&path, "{\"torque_limit_nm\": \"strong\"}").expect("write");
    assert_bad(&["walk", "--request", &p], "\"motor\" or \"envelope\"");
    // The file holds the whole walk: a flag beside it is refused.
    std::fs::write(&path, "{}").expect("write");
    assert_bad(&["walk", "--request", &p, "--seconds", "2"], "--seconds");
    assert_bad(
        &["walk", "--request", "no/such/request.json"],
        "cannot read",
    );
}

#[test]
fn a_plan_for_another_robot_is_refused_unless_replanned() {
    // The QP set's plan on a robot with a 10 % heavier trunk needs tens of newtons on its
    // trunk (docs/walking-notebook.md item 17): refused with what to do, the same rule as
    // Python's and the sweep's (biped_scenario::walk::build_walker).
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../fixtures/robot.json"
    ))
    .expect("robot");
    let mut v: Value = serde_json::from_str(&text).expect("json");
    let m = v["segments"]["trunk"]["mass_kg"].as_f64().expect("mass");
    v["segments"]["trunk"]["mass_kg"] = (1.1 * m).into();
    let total = v["total_mass_kg"].as_f64().expect("total");
    v["total_mass_kg"] = (total + 0.1 * m).into();
    let path = tmp("heavier.json");
    std::fs::write(&path, v.to_string()).expect("write");
    let p = path.display().to_string();
    assert_bad(
        &[
            "walk",
            "--robot",
            &p,
            "--params",
            "fixtures/walk/balanced_qp.json",
        ],
        "--replan",
    );
}
