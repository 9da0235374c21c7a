//! Issue 13: one extreme but finite value in a motion file made `cargo xtask gait` run
//! forever (1e308° in `hip_flexion_r` → a velocity plot range that overflows to ∞ → the
//! plotting library's tick search never ends). The reader now rejects such values with the
//! file, line and column, so every later loop (filter padding, derivatives, event search,
//! resampling, plot ranges) only sees bounded numbers. Each test here checks an error, so it
//! fails (rather than hangs) without the fix.

#![allow(clippy::unwrap_used)]

use biped_gait::*;

const GOOD: &str = "Coordinates\nversion=1\nnRows=3\nnColumns=3\ninDegrees=yes\nendheader\n\
time\thip_flexion_r\tpelvis_tx\n0.0\t-10.0\t0.5\n0.5\t-20.0\t0.6\n1.0\t-30.0\t0.7\n";

fn msg(text: &str) -> String {
    parse_storage(text, "walk.mot", &ReadOptions::default())
        .unwrap_err()
        .to_string()
}

#[test]
fn a_huge_finite_angle_is_rejected_with_line_and_column() {
    for huge in ["1e308", "-1.7e308", "5e307", "1e18", "1000000001"] {
        let e = msg(&GOOD.replace("-20.0", huge));
        assert!(
            e.contains("walk.mot: line 9, column 2 (hip_flexion_r)")
                && e.contains(huge)
                && e.contains("out of range")
                && e.contains("1e9"),
            "{e}"
        );
    }
    // The bound itself is accepted (values within ±1e9 in the file's units).
    let t = parse_storage(
        &GOOD.replace("-20.0", "1e9"),
        "walk.mot",
        &ReadOptions::default(),
    )
    .unwrap();
    approx::assert_relative_eq!(t.column("hip_flexion_r").unwrap()[1], 1e9f64.to_radians());
}

#[test]
fn a_huge_time_or_translation_is_rejected() {
    let e = msg(&GOOD.replace("1.0\t-30.0", "1e300\t-30.0"));
    assert!(e.contains("line 10, column 1 (time)"), "{e}");
    let e = msg(&GOOD.replace("0.6", "-1e20"));
    assert!(e.contains("line 9, column 3 (pelvis_tx)"), "{e}");
}

#[test]
fn csv_cells_are_bounded_too() {
    let e = parse_csv(
        "time,hip_flexion_r\n0,0.1\n0.01,1e300\n",
        "walk.csv",
        &ReadOptions::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("walk.csv: line 3, column 2 (hip_flexion_r)"),
        "{e}"
    );
}

#[test]
fn time_steps_below_a_tenth_of_a_microsecond_are_rejected() {
    // dt = 1e-300 s would make q̈ = Δq/dt² overflow to ∞ even for bounded angles.
    let e = msg(&GOOD.replace("0.5\t-20.0", "1e-300\t-20.0"));
    assert!(
        e.contains("line 9, column 1 (time)") && e.contains("at least 1e-7 s apart"),
        "{e}"
    );
}

#[test]
fn derivatives_that_overflow_are_an_error_not_infinity() {
    // Called directly (not through a file) with values past the reader's bound: the
    // reflect-and-negate padding of a step from 1e308 to −1e308 is 2·x_end − x = ±3e308 → ∞.
    let x: Vec<f64> = (0..40)
        .map(|i| if i < 20 { 1e308 } else { -1e308 })
        .collect();
    let e = derivatives(&x, 1e-3, 6.0).unwrap_err().to_string();
    assert!(e.contains("not finite"), "{e}");
}

#[test]
fn the_reported_case_on_the_real_recording() {
    // The hostile-user case of issue 13: 1e308 in hip_flexion_r of the planar IK record.
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data/subject01/planar/subject01_walk_IK.mot");
    let Ok(text) = std::fs::read_to_string(&path) else {
        eprintln!("skipped: {} not found", path.display());
        return;
    };
    let lines: Vec<&str> = text.lines().collect();
    let end = lines
        .iter()
        .position(|l| l.trim().eq_ignore_ascii_case("endheader"))
        .unwrap();
    let row = end + 32; // 0-based index of a data row (the 31st)
    let mut cells: Vec<String> = lines[row].split('\t').map(str::to_string).collect();
    cells[4] = "1e308".into();
    let mut out: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
    out[row] = cells.join("\t");
    let e = parse_storage(&out.join("\n"), "ik.mot", &ReadOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains(&format!(
            "ik.mot: line {}, column 5 (hip_flexion_r)",
            row + 1
        )),
        "{e}"
    );
}

#[test]
fn a_very_wide_label_line_is_linear() {
    // 200 000 labels: the duplicate check compared each with all before it (2·10¹⁰
    // comparisons, minutes); now one hash-map pass. A repeated label is still found.
    let n = 200_000;
    let labels: Vec<String> = (0..n).map(|i| format!("c{i}")).collect();
    let row = vec!["0"; n].join("\t");
    let text = format!("endheader\ntime\t{}\n{row}\n", labels[1..].join("\t"));
    let t = parse_storage(&text, "wide.sto", &ReadOptions::default()).unwrap();
    assert_eq!(t.columns.len(), n - 1);
    let text = format!(
        "endheader\ntime\t{}\tc7\n{row}\t0\n",
        labels[1..].join("\t")
    );
    let e = parse_storage(&text, "wide.sto", &ReadOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("duplicate column name \"c7\" (first at column 8)"),
        "{e}"
    );
}

#[test]
fn a_denormal_stride_time_is_rejected_not_nan() {
    // Fuzz finding (seed 2026, input 150178): `stride_time_s=1e-320` in the mean-stride
    // header gave t/T = ∞ and NaN reference values.
    let text = MEAN_STRIDE_STO.replace("stride_time_s=1.225987", "stride_time_s=1e-320");
    assert_ne!(text, MEAN_STRIDE_STO);
    let e = ReferenceTrajectory::from_fixture_str(&text, "mean.sto", Scaling::report())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("stride_time_s") && e.contains("between 0.001 and 1000 s"),
        "{e}"
    );
}

#[test]
fn an_xml_error_quoting_a_line_break_stays_one_line() {
    // Fuzz finding (seed 2026, input 89476): roxmltree's "expected '>' not '\n'".
    let e = LoadMapping::from_xml_str("<a\n<b>", "loads.xml")
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("loads.xml: line ") && !e.contains('\n'),
        "{e}"
    );
}
