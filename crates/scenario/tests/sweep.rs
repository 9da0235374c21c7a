//! The sweep library against independent references: scipy's Sobol points, closed-form
//! properties of shards and designs, the spec's error messages, the coupled length change
//! and the results table's rules (torn lines, merge).

use std::path::Path;

use biped_scenario::ScenarioError;
use biped_scenario::sweep::design::sobol;
use biped_scenario::sweep::{
    Row, Shard, Sweep, evaluate, merge_rows, parse_lines, row_line, variant_count, variant_iter,
    variant_robot, variants,
};
use serde_json::Value;

fn spec(text: &str) -> Result<Sweep, ScenarioError> {
    Sweep::from_json_str(text, "test.json", Path::new("."))
}

const LEGS: &str = include_str!("../../../fixtures/sweeps/legs.json");

#[test]
fn sobol_matches_scipy() -> Result<(), Box<dyn std::error::Error>> {
    // Reference: scipy.stats.qmc.Sobol(d=12, scramble=False).random(64), scipy 1.17.1
    // (tools/sobol_reference.py); both use the Joe–Kuo direction numbers. Exact: the points
    // are dyadic rationals k / 2^6.
    let v: Value = serde_json::from_str(include_str!("data/sobol_scipy.json"))?;
    let refp = v["points"].as_array().ok_or("points")?;
    let ours = sobol(12, 64, None);
    for (i, (a, b)) in ours.iter().zip(refp).enumerate() {
        for j in 0..12 {
            assert_eq!(
                a[j],
                b[j].as_f64().ok_or("num")?,
                "point {i}, dimension {j}"
            );
        }
    }
    Ok(())
}

#[test]
fn legs_fixture_is_a_5_by_5_grid() -> Result<(), ScenarioError> {
    let sw = spec(LEGS)?;
    let vs = variants(&sw);
    assert_eq!(vs.len(), 25);
    // First parameter slowest; the levels end exactly on min and max as written.
    assert_eq!(vs[0].values[0].as_f64(), Some(0.2583));
    assert_eq!(vs[4].values[1].as_f64(), Some(0.3620));
    assert_eq!(vs[24].values[0].as_f64(), Some(0.3875));
    Ok(())
}

#[test]
fn shards_partition_the_variants() -> Result<(), ScenarioError> {
    for n in [1, 2, 3, 4, 7, 30] {
        let mut seen = vec![0; 25];
        for i in 0..n {
            let s = Shard::parse(&format!("{i}/{n}"))?;
            for k in (0..25).filter(|&k| s.holds(k)) {
                seen[k] += 1;
            }
        }
        assert!(seen.iter().all(|&c| c == 1), "N = {n}: {seen:?}");
    }
    for bad in ["4/4", "1/0", "a/3", "3", "-1/2"] {
        assert!(Shard::parse(bad).is_err(), "{bad}");
    }
    Ok(())
}

#[test]
fn thigh_length_moves_the_chain_the_com_and_the_height() -> Result<(), ScenarioError> {
    let sw = spec(LEGS)?;
    let vs = variants(&sw);
    let base = &sw.robot;
    let (r, _) = variant_robot(&sw, &vs[24])?;
    let ratio = 0.3875 / base.thigh_length_m();
    assert_eq!(r.thigh_length_m(), 0.3875);
    let hip_rot = r
        .leg_chain
        .joints
        .iter()
        .find(|j| j.name == "hip_rotation")
        .map(|j| j.d);
    assert_eq!(hip_rot, Some(0.3875));
    let ank = r
        .leg_chain
        .joints
        .iter()
        .find(|j| j.name == "ankle_abduction")
        .map(|j| j.a);
    assert_eq!(ank, Some(-0.3620));
    assert!((r.segments.thigh.com_m[1] - base.segments.thigh.com_m[1] * ratio).abs() < 1e-15);
    assert!(
        (r.segments.thigh.inertia_kgm2 - base.segments.thigh.inertia_kgm2 * ratio * ratio).abs()
            < 1e-15
    );
    let dh = (0.3875 - base.thigh_length_m()) + (0.3620 - base.shank_length_m());
    assert!((r.height_m - base.height_m - dh).abs() < 1e-12);
    assert_eq!(r.total_mass_kg, base.total_mass_kg);
    Ok(())
}

#[test]
fn a_mass_edit_updates_the_total_and_a_bad_variant_is_a_row() -> Result<(), ScenarioError> {
    let text = r#"{"name": "m", "design": {"method": "grid"},
        "parameters": [{"name": "/segments/trunk/mass_kg", "values": [40.0, -1.0]}],
        "analyses": {"workspace": {"samples": 500}}}"#;
    let sw = spec(text)?;
    let vs = variants(&sw);
    let (r, _) = variant_robot(&sw, &vs[0])?;
    assert!(
        (r.total_mass_kg - (sw.robot.total_mass_kg + 40.0 - sw.robot.segments.trunk.mass_kg)).abs()
            < 1e-12
    );
    let row = evaluate(&sw, &vs[1]);
    assert_eq!(row.status, "failed");
    let e = row.error.unwrap_or_default();
    assert!(e.contains("segments.trunk.mass_kg"), "{e}");
    let ok = evaluate(&sw, &vs[0]);
    assert_eq!(ok.status, "ok");
    assert!(
        ok.metrics["workspace.volume_m3"]
            .as_f64()
            .is_some_and(|v| v > 0.0)
    );
    Ok(())
}

#[test]
fn a_motor_torque_sweep_starts_from_the_reports_limits() -> Result<(), ScenarioError> {
    // The default robot has no torque_limits_nm: a hip-torque parameter starts from the
    // report's ±100 N·m on every joint and changes only the hips (docs/sweeps.md).
    let text = r#"{"name": "hip", "design": {"method": "grid"},
        "parameters": [{"name": "/torque_limits_nm/hip_nm", "values": [120.0, -5.0]}],
        "analyses": {"workspace": {"samples": 200}}}"#;
    let sw = spec(text)?;
    let vs = variants(&sw);
    let (r, _) = variant_robot(&sw, &vs[0])?;
    let t = r.torque_limits_nm.expect("limits");
    assert_eq!(t.per_joint(), [120.0, 100.0, 100.0, 120.0, 100.0, 100.0]);
    // A non-physical torque is the variant's failure, naming the field.
    let e = variant_robot(&sw, &vs[1])
        .expect_err("negative torque")
        .to_string();
    assert!(e.contains("torque_limits_nm.hip_nm"), "{e}");
    // The committed motor sweep: 4 hip × 3 knee torques, first parameter slowest; its
    // fifth variant is 120 / 120 N·m at hips and knees, the ankles at the report's 100.
    let m = Sweep::from_json_str(
        include_str!("../../../fixtures/sweeps/motor_torque.json"),
        "fixtures/sweeps/motor_torque.json",
        Path::new("."),
    )?;
    let mv = variants(&m);
    assert_eq!(mv.len(), 12);
    let (r, _) = variant_robot(&m, &mv[4])?;
    assert_eq!(
        r.torque_limits_nm.expect("limits").per_joint(),
        [120.0, 120.0, 100.0, 120.0, 120.0, 100.0]
    );
    // Another pointer into a missing object is still an error of the spec.
    let e = err_of(
        r#"{"name": "x", "design": {"method": "grid"},
        "parameters": [{"name": "/no_such/field", "values": [1.0, 2.0]}],
        "analyses": {"workspace": {"samples": 200}}}"#,
    );
    assert!(e.contains("no such field"), "{e}");
    Ok(())
}

#[test]
fn a_motor_parameter_sets_the_walks_torque_limits() -> Result<(), ScenarioError> {
    // The two DM-J10010 variants of fixtures/motors.json (Seeed Studio's table: 120 and
    // 150 N·m peak): the default set's hips and knees reach their limit in a 3 s walk, so
    // the peaks are the motors' peaks exactly.
    let text = r#"{"name": "m", "design": {"method": "grid"},
        "parameters": [{"name": "motor", "values": ["DM-J10010L-2EC (48 V)", "DM-J10010-2EC (48 V)"]}],
        "analyses": {"walk": {"mode": "balanced", "seconds": 3, "seed": 1}}}"#;
    let sw = spec(text)?;
    let vs = variants(&sw);
    for (v, peak) in vs.iter().zip([120.0, 150.0]) {
        let row = evaluate(&sw, v);
        assert_eq!(row.status, "ok", "{:?}", row.error);
        let hip = row.metrics["walk.torque_peak_hip_r_nm"]
            .as_f64()
            .expect("peak");
        assert!(
            (hip - peak).abs() < 1e-9,
            "hip peak {hip} with a {peak} N·m motor"
        );
    }
    // Without a walk or a sizing the motor acts on nothing.
    let e = err_of(
        r#"{"name": "m", "design": {"method": "grid"},
        "parameters": [{"name": "motor", "values": ["DM-J10010L-2EC (48 V)"]}],
        "analyses": {"workspace": {"samples": 200}}}"#,
    );
    assert!(e.contains("analyses.walk"), "{e}");
    Ok(())
}

fn err_of(text: &str) -> String {
    match spec(text) {
        Err(e) => e.to_string(),
        Ok(_) => String::from("accepted"),
    }
}

#[test]
fn spec_errors_name_the_field() {
    let base = |params: &str, rest: &str| {
        format!(
            r#"{{"name": "t", "design": {{"method": "grid"}}, "parameters": [{params}], "analyses": {{"sizing": {{}}}}{rest}}}"#
        )
    };
    let cases = [
        ("{\"name\": 3", "line 1 column"),
        (
            &base(r#"{"name": "thigh_length_m", "min": 0.3, "max": 0.4}"#, ""),
            "parameters[0].levels",
        ),
        (
            &base(r#"{"name": "knee_width", "values": [1]}"#, ""),
            "parameters[0].name",
        ),
        (
            &base(r#"{"name": "/segments/trunk", "values": [1]}"#, ""),
            "is a object",
        ),
        (
            &base(
                r#"{"name": "/segments/nothing/mass_kg", "values": [1]}"#,
                "",
            ),
            "no such field",
        ),
        (
            &base(r#"{"name": "motor", "values": ["no such motor"]}"#, ""),
            "parameters[0].values[0]",
        ),
        (
            &base(r#"{"name": "thigh_length_m", "values": [0.3, "x"]}"#, ""),
            "parameters[0].values[1]",
        ),
        (
            &base(
                r#"{"name": "thigh_length_m", "min": 0.4, "max": 0.3, "levels": 3}"#,
                "",
            ),
            "parameters[0].min",
        ),
        (
            &base(r#"{"name": "gait_speed_factor", "values": [9]}"#, ""),
            "outside [0.25, 4]",
        ),
        (
            &base(
                r#"{"name": "/height_m", "min": 1, "max": 2, "levels": 1001}, {"name": "/hip_half_width_m", "min": 0.05, "max": 0.07, "levels": 1001}"#,
                "",
            ),
            "more than 1000000",
        ),
        (
            &base(
                r#"{"name": "thigh_length_m", "values": [0.3]}"#,
                r#", "objective": {"metric": "sizing.nothing"}"#,
            ),
            "objective.metric",
        ),
        (
            &base(
                r#"{"name": "thigh_length_m", "values": [0.3]}"#,
                r#", "surprise": 1"#,
            ),
            "unknown field",
        ),
        (
            r#"{"name": "t", "design": {"method": "sobol", "count": 0, "seed": 1}, "parameters": [{"name": "thigh_length_m", "min": 0.3, "max": 0.4}], "analyses": {"sizing": {}}}"#,
            "design.count",
        ),
        (
            r#"{"name": "t", "design": {"method": "grid"}, "parameters": [{"name": "thigh_length_m", "values": [0.3]}], "analyses": {}}"#,
            "analyses",
        ),
        (
            r#"{"name": "t", "design": {"method": "grid"}, "parameters": [{"name": "gait_speed_factor", "values": [1.2]}], "analyses": {"workspace": {}}}"#,
            "add `analyses.sizing`",
        ),
        (
            r#"{"name": "t", "design": {"method": "grid"}, "parameters": [{"name": "thigh_length_m", "values": [0.3]}], "analyses": {"walk": {"mode": "report"}}}"#,
            "walk.mode",
        ),
    ];
    for (text, needle) in cases {
        let e = err_of(text);
        assert!(e.contains(needle), "{text}\n→ {e}\n(expected {needle:?})");
        assert!(e.starts_with("test.json"), "{e}");
        assert!(!e.contains('\n'), "one line: {e}");
    }
}

fn row(i: usize, x: f64) -> Row {
    Row {
        index: i,
        id: format!("v{i:06}"),
        status: "ok".into(),
        error: None,
        params: serde_json::Map::new(),
        metrics: [("m".to_string(), serde_json::json!(x))]
            .into_iter()
            .collect(),
    }
}

#[test]
fn torn_last_line_is_dropped_and_a_bad_middle_line_is_an_error() -> Result<(), ScenarioError> {
    let good = row_line(&row(0, 1.5)) + &row_line(&row(1, 2.5));
    let torn = format!("{good}{{\"index\":2,\"id\":\"v0");
    let (rows, n) = parse_lines(&torn, "r.jsonl")?;
    assert_eq!((rows.len(), n), (2, good.len()));
    let broken = format!(
        "{}garbage\n{}",
        row_line(&row(0, 1.0)),
        row_line(&row(1, 2.0))
    );
    assert!(parse_lines(&broken, "r.jsonl").is_err());
    Ok(())
}

#[test]
fn merge_needs_every_variant_once() {
    let a = vec![row(0, 1.0), row(2, 3.0)];
    let b = vec![row(1, 2.0)];
    let merged = merge_rows(3, vec![("a".into(), a.clone()), ("b".into(), b.clone())]);
    assert!(merged.is_ok_and(|m| m.iter().map(|r| r.index).collect::<Vec<_>>() == vec![0, 1, 2]));
    assert!(merge_rows(4, vec![("a".into(), a.clone()), ("b".into(), b.clone())]).is_err());
    let clash = vec![row(1, 9.0)];
    assert!(
        merge_rows(
            3,
            vec![("a".into(), a), ("b".into(), b), ("c".into(), clash)]
        )
        .is_err()
    );
}

#[test]
fn variants_one_at_a_time_equal_the_whole_list() -> Result<(), ScenarioError> {
    // The run generates variants lazily (issue 25); the list, the count and the iterator
    // must agree for every design.
    let designs = [
        LEGS.to_string(),
        r#"{"name": "s", "design": {"method": "sobol", "count": 37, "seed": 4},
            "parameters": [{"name": "thigh_length_m", "min": 0.3, "max": 0.35},
                           {"name": "motor", "values": ["DM-J10010L-2EC (48 V)", "DM-J10010-2EC (48 V)"]}],
            "analyses": {"sizing": {}}}"#
            .to_string(),
        r#"{"name": "l", "design": {"method": "lhs", "count": 23, "seed": 2},
            "parameters": [{"name": "thigh_length_m", "min": 0.3, "max": 0.35},
                           {"name": "/segments/trunk/mass_kg", "min": 30, "max": 40}],
            "analyses": {"workspace": {"samples": 100}}}"#
            .to_string(),
    ];
    for text in designs {
        let sw = spec(&text)?;
        let all = variants(&sw);
        assert_eq!(variant_count(&sw), all.len());
        assert_eq!(variant_iter(&sw).size_hint(), (all.len(), Some(all.len())));
        let one_by_one: Vec<_> = variant_iter(&sw).collect();
        assert_eq!(one_by_one, all, "{}", sw.spec.name);
        assert!(all.iter().enumerate().all(|(i, v)| v.index == i));
    }
    Ok(())
}
