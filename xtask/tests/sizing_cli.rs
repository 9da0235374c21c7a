//! `cargo xtask sizing` for issue 11 as a user meets it: a robot motion file (`--motion`) with
//! `torque_check`, the 3-D sizing (`--3d`), and bad input → one line, exit code 2.

use std::path::PathBuf;
mod common;
use common::xtask;

fn assert_bad(args: &[&str], needle: &str) {
    let err = common::assert_bad(args, needle);
    assert!(!err.contains("NaN"), "{err}");
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("biped_sizing_cli_{}_{name}", std::process::id()));
    std::fs::create_dir_all(&d).expect("scratch dir");
    d
}

/// A supported walk of this project recorded at every step (0.1 ms), sized back: the inverse
/// dynamics of its own motion and contact forces must return the torques the simulation
/// applied (issue 11: ≤ 0.5 N·m RMS per joint) and the support forces it applied to the
/// trunk (base residual ≤ 1 % of the body weight). Independent reference: the simulation's
/// own applied torques and residual forces (`biped-sim`, explicit Euler), which the inverse
/// dynamics never sees.
#[test]
fn torque_check_of_a_simulated_supported_walk_is_near_zero() {
    let d = scratch("walk");
    let dir = d.to_string_lossy().to_string();
    let (code, _, err) = xtask(&[
        "walk",
        "--mode",
        "supported",
        "--seconds",
        "1",
        "--seed",
        "1",
        "--record-every",
        "1",
        "--out",
        &dir,
    ]);
    assert_eq!(code, 0, "{err}");
    let csv = d.join("walk_series.csv").to_string_lossy().to_string();
    let (code, out, err) = xtask(&["sizing", "--motion", &csv, "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    let c = &v["torque_check"];
    assert!(
        v["motion"]["derivation"]
            .as_str()
            .unwrap_or("")
            .contains("backward differences")
    );
    for j in c["joints_nm"].as_array().expect("joints") {
        let rms = j["rms"].as_f64().unwrap_or(f64::NAN);
        assert!(rms <= 0.5, "{}: RMS {rms} N·m", j["name"]);
    }
    assert_eq!(c["file_has_residuals"], true);
    for k in 0..2 {
        let f = c["base_rms_fraction_of_weight"][k]
            .as_f64()
            .unwrap_or(f64::NAN);
        assert!(f <= 0.01, "base {k}: {f} of body weight");
    }
    // The .sto written beside it (angles in degrees) gives the same result.
    let sto = d.join("walk_series.sto").to_string_lossy().to_string();
    let (code, out2, err) = xtask(&["sizing", "--motion", &sto, "--json"]);
    assert_eq!(code, 0, "{err}");
    let w: serde_json::Value = serde_json::from_str(&out2).expect("json");
    let a = c["joints_nm"][1]["rms"].as_f64().unwrap_or(f64::NAN);
    let b = w["torque_check"]["joints_nm"][1]["rms"]
        .as_f64()
        .unwrap_or(f64::NAN);
    // .sto rounding of angles (8 decimals of degrees) changes the knee check by far < 0.1 N·m.
    assert!((a - b).abs() < 0.1, "csv {a} vs sto {b}");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn motion_bad_input_exits_2() {
    let d = scratch("bad");
    let w = |name: &str, text: &str| {
        let p = d.join(name);
        std::fs::write(&p, text).expect("write");
        p.to_string_lossy().to_string()
    };
    let coords = "x_UB,y_UB,q_UB,q_rh,q_rk,q_ra,q_lh,q_lk,q_la";
    let row = |t: f64| format!("{t},0,0.65,0,0,0,0,0,0,0");
    let rows = |ts: &[f64]| ts.iter().map(|&t| row(t)).collect::<Vec<_>>().join("\n");
    // A coordinate missing.
    let f = w("missing.csv", "time,x_UB,y_UB\n0,0,0\n0.01,0,0\n0.02,0,0\n");
    assert_bad(&["sizing", "--motion", &f], "missing column `q_UB`");
    // Time going backwards.
    let f = w(
        "backwards.csv",
        &format!("time,{coords}\n{}\n", rows(&[0.0, 0.01, 0.005, 0.02])),
    );
    assert_bad(&["sizing", "--motion", &f], "time");
    // A foot force without a centre of pressure.
    let f = w(
        "nocop.csv",
        &format!(
            "time,{coords},grf_r_x_N,grf_r_y_N\n{}\n",
            [0.0, 0.01, 0.02, 0.03]
                .iter()
                .map(|&t| format!("{},1,300", row(t)))
                .collect::<Vec<_>>()
                .join("\n")
        ),
    );
    assert_bad(&["sizing", "--motion", &f], "cop_r_x_m");
    // Only some of the rates.
    let f = w(
        "rates.csv",
        &format!(
            "time,{coords},x_UB_dot\n{}\n",
            [0.0, 0.01, 0.02]
                .iter()
                .map(|&t| format!("{},0", row(t)))
                .collect::<Vec<_>>()
                .join("\n")
        ),
    );
    assert_bad(&["sizing", "--motion", &f], "y_UB_dot");
    // No such file.
    assert_bad(
        &["sizing", "--motion", "no/such/motion.csv"],
        "no/such/motion.csv",
    );
    // A 3-D model whose joints cannot be mapped (a BallJoint hip).
    let osim = w(
        "ball.osim",
        r#"<?xml version="1.0"?><OpenSimDocument Version="40000"><Model name="m"><BodySet><objects><Body name="pelvis"><mass>10</mass><mass_center>0 0 0</mass_center><inertia>1 1 1 0 0 0</inertia></Body></objects></BodySet><JointSet><objects><BallJoint name="hip_r"><socket_parent_frame>/ground</socket_parent_frame><socket_child_frame>/bodyset/pelvis</socket_child_frame></BallJoint></objects></JointSet></Model></OpenSimDocument>"#,
    );
    let mot = w(
        "ik.mot",
        "Coordinates\nendheader\ntime\tq\n0\t0\n0.01\t0\n0.02\t0\n",
    );
    assert_bad(
        &[
            "sizing", "--3d", "--osim", &osim, "--ik", &mot, "--grf", &mot,
        ],
        "BallJoint cannot be mapped",
    );
    let _ = std::fs::remove_dir_all(&d);
}

/// `--3d` on the shared 3-D trial: every motor of the leg in the JSON, and an OpenSim-named
/// inverse_dynamics.sto. Skips when `../shared/data` is absent.
#[test]
fn three_d_json_and_sto() {
    let long = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../shared/data/subject01/long"
    ));
    if !long.is_dir() {
        eprintln!("skipping: {} not found", long.display());
        return;
    }
    let d = scratch("3d");
    let dir = d.to_string_lossy().to_string();
    let (code, out, err) = xtask(&["sizing", "--3d", "--json", "--out", &dir]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    for k in ["peaks_nm", "rms_nm", "peak_speed_rad_s", "peak_power_w"] {
        for j in [
            "hip_flex_r",
            "hip_abd_r",
            "hip_rot_r",
            "knee_r",
            "ankle_r",
            "ankle_abd_r",
            "hip_abd_l",
        ] {
            assert!(
                v[k][j].as_f64().is_some_and(|x| x.is_finite() && x > 0.0),
                "{k}.{j}: {}",
                v[k][j]
            );
        }
    }
    assert_eq!(v["motors"]["per_leg"].as_array().map(|a| a.len()), Some(6));
    let sto = std::fs::read_to_string(d.join("inverse_dynamics.sto")).expect("sto");
    for c in [
        "hip_adduction_r_moment",
        "hip_rotation_r_moment",
        "subtalar_angle_r_moment",
        "pelvis_ty_force",
    ] {
        assert!(sto.contains(c), "{c} not in the .sto header");
    }
    let _ = std::fs::remove_dir_all(&d);
}
