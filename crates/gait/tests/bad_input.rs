//! Every bad input of issue 3 gives a typed error whose message names the file, the line
//! and the column (or the field) and says what would be right.

#![allow(clippy::unwrap_used)]

use biped_gait::*;

const GOOD: &str = "Coordinates\nversion=1\nnRows=3\nnColumns=3\ninDegrees=yes\nendheader\n\
time\tknee_angle_r\tpelvis_tx\n0.0\t-10.0\t0.5\n0.5\t-20.0\t0.6\n1.0\t-30.0\t0.7\n";

fn parse(text: &str) -> Result<Table, GaitError> {
    parse_storage(text, "walk.mot", &ReadOptions::default())
}

fn msg(text: &str) -> String {
    parse(text).unwrap_err().to_string()
}

#[test]
fn good_file_reads_with_degrees_converted_and_translations_kept() {
    let t = parse(GOOD).unwrap();
    approx::assert_relative_eq!(t.column("knee_angle_r").unwrap()[1], (-20f64).to_radians());
    approx::assert_relative_eq!(t.column("pelvis_tx").unwrap()[1], 0.6);
    assert_eq!(t.header_value("nRows"), Some("3"));
    // Header without nRows/nColumns/version/inDegrees: values taken as radians.
    let t = parse("endheader\ntime knee_angle_r\n0 0.1\n1 0.2\n").unwrap();
    approx::assert_relative_eq!(t.column("knee_angle_r").unwrap()[0], 0.1);
}

#[test]
fn missing_endheader() {
    let e = msg("Coordinates\nversion=1\nnRows=1\ntime\tq\n0\t1\n");
    assert!(
        e.contains("walk.mot") && e.contains("line 5") && e.contains("endheader"),
        "{e}"
    );
}

#[test]
fn ncolumns_disagrees_with_rows() {
    let e = msg(&GOOD.replace("nColumns=3", "nColumns=4"));
    assert!(
        e.contains("walk.mot: line 7") && e.contains("nColumns=4") && e.contains("line 4"),
        "{e}"
    );
    // A row with a missing cell.
    let e = msg(&GOOD.replace("0.5\t-20.0\t0.6", "0.5\t-20.0"));
    assert!(e.contains("line 9") && e.contains("2 columns"), "{e}");
    // nRows disagreeing with the data.
    let e = msg(&GOOD.replace("nRows=3", "nRows=5"));
    assert!(
        e.contains("line 3") && e.contains("nRows=5") && e.contains("3 data rows"),
        "{e}"
    );
}

#[test]
fn non_numeric_cell() {
    let e = msg(&GOOD.replace("-20.0", "-2O.0"));
    assert!(
        e.contains("walk.mot: line 9, column 2 (knee_angle_r)")
            && e.contains("\"-2O.0\" is not a number"),
        "{e}"
    );
}

#[test]
fn nan_cell() {
    let e = msg(&GOOD.replace("0.6", "NaN"));
    assert!(
        e.contains("line 9, column 3 (pelvis_tx)") && e.contains("not finite"),
        "{e}"
    );
}

#[test]
fn duplicate_column_names() {
    let e = msg(&GOOD.replace("pelvis_tx", "knee_angle_r"));
    assert!(
        e.contains("line 7, column 3")
            && e.contains("duplicate column name \"knee_angle_r\"")
            && e.contains("column 2"),
        "{e}"
    );
}

#[test]
fn time_not_strictly_increasing() {
    let e = msg(&GOOD.replace("1.0\t-30.0", "0.5\t-30.0"));
    assert!(
        e.contains("line 10, column 1 (time)") && e.contains("strictly increasing"),
        "{e}"
    );
}

#[test]
fn requested_column_missing() {
    let t = parse(GOOD).unwrap();
    let e = t.column("hip_flexion_r").unwrap_err().to_string();
    assert!(
        e.contains("walk.mot")
            && e.contains("\"hip_flexion_r\"")
            && e.contains("available: knee_angle_r, pelvis_tx"),
        "{e}"
    );
}

#[test]
fn fewer_than_two_strides_for_a_cycle() {
    let t = parse(GOOD).unwrap();
    let ev = FootEvents {
        heel_strikes_s: vec![0.0, 1.0],
        toe_offs_s: vec![0.6],
    };
    let st = strides(&ev);
    let e = mean_cycle(
        &t.time,
        t.column("knee_angle_r").unwrap(),
        &st,
        101,
        "knee_angle_r (right)",
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("mean cycle of knee_angle_r (right)") && e.contains("1 complete stride"),
        "{e}"
    );
}

#[test]
fn bad_header_values() {
    let e = msg(&GOOD.replace("inDegrees=yes", "inDegrees=maybe"));
    assert!(e.contains("line 5") && e.contains("yes or no"), "{e}");
    let e = msg(&GOOD.replace("nRows=3", "nRows=three"));
    assert!(
        e.contains("line 3") && e.contains("non-negative integer"),
        "{e}"
    );
}

#[test]
fn csv_errors_name_line_and_column() {
    let e = parse_csv("time,q\n0,1\n1,x\n", "a.csv", &ReadOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("a.csv: line 3, column 2 (q)"), "{e}");
    let e = parse_csv("time,q,q\n0,1,2\n", "a.csv", &ReadOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("line 1, column 3") && e.contains("duplicate"),
        "{e}"
    );
}

#[test]
fn external_loads_errors() {
    let e = LoadMapping::from_xml_str("<ExternalLoads><objects>", "loads.xml")
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("loads.xml: line 1"), "{e}");
    let xml = "<OpenSimDocument>\n<ExternalLoads><objects>\n<ExternalForce name=\"r\">\n\
               <applied_to_body>calcn_r</applied_to_body>\n</ExternalForce>\n</objects></ExternalLoads></OpenSimDocument>";
    let e = LoadMapping::from_xml_str(xml, "loads.xml")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("loads.xml: line 3, column 1") && e.contains("force_identifier"),
        "{e}"
    );
}

#[test]
fn storage_and_csv_round_trip_exactly() {
    let t = parse(GOOD).unwrap();
    let s = storage_string(
        &t,
        "x.sto",
        &WriteOptions {
            in_degrees: false,
            decimals: None,
        },
    );
    let u = parse_storage(&s, "x.sto", &ReadOptions::default()).unwrap();
    assert_eq!(t.columns, u.columns);
    let c = parse_csv(&csv_string(&t), "x.csv", &ReadOptions::default()).unwrap();
    assert_eq!(t.columns, c.columns);
    assert_eq!(t.time, c.time);
}
