//! Checks against the real subject01 recordings in `../shared/data` (skipped with a message
//! when absent). Expected numbers come from `shared/data/README.md`, measured there with
//! another tool (events from the vertical GRF crossing 20 N on the 15 s file).

#![allow(clippy::unwrap_used)]

use std::path::{Path, PathBuf};

use approx::assert_abs_diff_eq;
use biped_gait::*;

fn data() -> Option<PathBuf> {
    let p = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/data"));
    if p.is_dir() {
        Some(p.to_path_buf())
    } else {
        eprintln!("SKIPPED: ../shared/data is absent; tests on the real recordings not run");
        None
    }
}

fn long_grf(d: &Path) -> Grf {
    Grf::from_files(
        &d.join("subject01/long/subject01_walk1_grf.mot"),
        None,
        DEFAULT_THRESHOLD_N,
    )
    .unwrap()
}

#[test]
fn every_storage_file_parses() {
    let Some(d) = data() else { return };
    let mut n = 0;
    for sub in ["planar", "long"] {
        for e in std::fs::read_dir(d.join("subject01").join(sub)).unwrap() {
            let p = e.unwrap().path();
            match p.extension().and_then(|x| x.to_str()) {
                Some("mot" | "sto") => {
                    let t = read_storage(&p, &ReadOptions::default()).unwrap();
                    assert!(t.len() > 100, "{}", p.display());
                    n += 1;
                }
                Some("xml") => {
                    LoadMapping::from_external_loads(&p).unwrap();
                    n += 1;
                }
                _ => {}
            }
        }
    }
    assert_eq!(
        n, 6,
        "4 Storage files and 2 ExternalLoads files expected (README)"
    );
}

#[test]
fn ik_header_and_degrees() {
    let Some(d) = data() else { return };
    let t = read_storage(
        &d.join("subject01/planar/subject01_walk_IK.mot"),
        &ReadOptions::default(),
    )
    .unwrap();
    // README: 0–2.5 s at 60 Hz, 151 rows, 10 data columns.
    assert_eq!(t.len(), 151);
    assert_eq!(t.columns.len(), 10);
    // First row printed as -29.10815989 deg, 0.61213494 m.
    assert_abs_diff_eq!(
        t.column("hip_flexion_r").unwrap()[0],
        (-29.10815989f64).to_radians(),
        epsilon = 1e-12
    );
    assert_abs_diff_eq!(
        t.column("pelvis_tx").unwrap()[0],
        0.61213494,
        epsilon = 1e-12
    );
    assert!(t.is_angle("knee_angle_r") && !t.is_angle("pelvis_ty"));
    // The 3-D IK has no inDegrees line but says "Angles are in degrees."
    let t3 = read_storage(
        &d.join("subject01/long/subject01_walk1_ik.mot"),
        &ReadOptions::default(),
    )
    .unwrap();
    assert_abs_diff_eq!(
        t3.column("hip_flexion_r").unwrap()[0],
        18.81715562f64.to_radians(),
        epsilon = 1e-12
    );
    // Forces are never converted even with inDegrees=yes.
    let g = read_storage(
        &d.join("subject01/planar/subject01_walk_grf.mot"),
        &ReadOptions::default(),
    )
    .unwrap();
    assert_abs_diff_eq!(
        g.column("ground_force_vy").unwrap()[0],
        745.4661142,
        epsilon = 1e-9
    );
}

#[test]
fn round_trip_is_exact_to_printed_precision() {
    let Some(d) = data() else { return };
    let dir = std::env::temp_dir().join(format!("biped-gait-rt-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for rel in [
        "subject01/planar/subject01_walk_IK.mot",
        "subject01/planar/subject01_walk_grf.mot",
        "subject01/long/subject01_walk1_ik.mot",
    ] {
        let src = d.join(rel);
        let a = read_storage(&src, &ReadOptions::default()).unwrap();
        // 8 decimals (the IK files print 8): every value back within half a unit of the
        // 8th decimal, in the file's units (degrees for angles).
        let out = dir.join("rt.mot");
        write_storage(&a, &out, &WriteOptions::default()).unwrap();
        let b = read_storage(&out, &ReadOptions::default()).unwrap();
        assert_eq!(a.names(), b.names());
        for (ca, cb) in a.columns.iter().zip(&b.columns) {
            let unit = if ca.kind == ColumnKind::Angle {
                1f64.to_radians()
            } else {
                1.0
            };
            for (x, y) in ca.values.iter().zip(&cb.values) {
                assert_abs_diff_eq!(x, y, epsilon = 0.5e-8 * unit * 1.0000001);
            }
        }
        // Shortest-exact formatting in radians: bit-identical.
        let exact = WriteOptions {
            in_degrees: false,
            decimals: None,
        };
        write_storage(&a, &out, &exact).unwrap();
        let c = read_storage(&out, &ReadOptions::default()).unwrap();
        assert_eq!(a.time, c.time);
        for (ca, cc) in a.columns.iter().zip(&c.columns) {
            assert_eq!(ca.values, cc.values, "{rel}: {}", ca.name);
        }
        // CSV: exact.
        let csv = dir.join("rt.csv");
        write_csv(&a, &csv).unwrap();
        let e = read_csv(&csv, &ReadOptions::default()).unwrap();
        for (ca, ce) in a.columns.iter().zip(&e.columns) {
            assert_eq!(ca.values, ce.values, "{rel}: {}", ca.name);
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn heel_strikes_stance_and_stride_of_the_15_s_file() {
    let Some(d) = data() else { return };
    let g = long_grf(&d);
    let dt = (g.time[g.time.len() - 1] - g.time[0]) / (g.time.len() - 1) as f64;
    let r = events_from_force(&g.time, &g.right.vertical_n(), 20.0, DEFAULT_MIN_PHASE_S);
    let l = events_from_force(&g.time, &g.left.vertical_n(), 20.0, DEFAULT_MIN_PHASE_S);
    // README: right and left heel strikes (printed to 1 ms).
    let right = [
        0.618, 1.853, 3.078, 4.295, 5.528, 6.743, 7.962, 9.190, 10.398, 11.632, 12.870, 14.122,
    ];
    let left = [
        1.247, 2.460, 3.677, 4.900, 6.147, 7.357, 8.578, 9.803, 11.022, 12.263, 13.492, 14.715,
    ];
    assert_eq!(r.heel_strikes_s.len(), 12, "{:?}", r.heel_strikes_s);
    assert_eq!(l.heel_strikes_s.len(), 12, "{:?}", l.heel_strikes_s);
    // One sample, plus half a unit of the README's last printed digit (1 ms): the README's
    // tool reports the first sample at or above 20 N (e.g. 14.1217 s → "14.122"), ours the
    // interpolated crossing (14.1202 s), which precedes it by less than one sample.
    let tol = dt + 0.0005;
    for (a, b) in r.heel_strikes_s.iter().zip(right) {
        assert_abs_diff_eq!(*a, b, epsilon = tol);
    }
    for (a, b) in l.heel_strikes_s.iter().zip(left) {
        assert_abs_diff_eq!(*a, b, epsilon = tol);
    }
    let sr = stride_stats(&strides(&r), "right").unwrap();
    let sl = stride_stats(&strides(&l), "left").unwrap();
    assert_eq!(sr.count, 11);
    assert_eq!(sl.count, 11);
    // README: stance ≈ 63.8 % right, 63.1 % left (±0.5 %), stride ≈ 1.226 s.
    assert_abs_diff_eq!(sr.stance_fraction, 0.638, epsilon = 0.005);
    assert_abs_diff_eq!(sl.stance_fraction, 0.631, epsilon = 0.005);
    assert_abs_diff_eq!(sr.stride_time_s, 1.226, epsilon = 0.0015);
    assert_abs_diff_eq!(sl.stride_time_s, 1.226, epsilon = 0.0015);
    // README: mean vertical GRF over the 11 strides ≈ 713.6 N.
    let (a, b) = (sr_start(&r), r.heel_strikes_s[11]);
    let (mut sum, mut n) = (0.0, 0);
    for (i, &t) in g.time.iter().enumerate() {
        if t >= a && t < b {
            sum += g.right.force_n[i][1] + g.left.force_n[i][1];
            n += 1;
        }
    }
    assert_abs_diff_eq!(sum / n as f64, 713.6, epsilon = 1.0);
}

fn sr_start(e: &FootEvents) -> f64 {
    e.heel_strikes_s[0]
}

#[test]
fn load_mappings_from_xml_guess_and_explicit_agree() {
    let Some(d) = data() else { return };
    let mot = d.join("subject01/long/subject01_walk1_grf.mot");
    let t = read_storage(&mot, &ReadOptions::default()).unwrap();
    // The 15 s XML names the torque prefix `ground_torque` (no underscore): `_x` is tried.
    let xml = LoadMapping::from_external_loads(&d.join("subject01/long/subject01_walk1_grf.xml"))
        .unwrap();
    assert_eq!(xml.right.body, "calcn_r");
    assert_eq!(xml.left.force, "l_ground_force_v");
    let a = Grf::from_table(&t, &xml, 20.0).unwrap();
    let b = Grf::from_table(&t, &LoadMapping::guess(&t).unwrap(), 20.0).unwrap();
    let c = Grf::from_table(
        &t,
        &LoadMapping::explicit(
            ("ground_force_v", "ground_force_p", "ground_torque_"),
            ("l_ground_force_v", "l_ground_force_p", "l_ground_torque_"),
        ),
        20.0,
    )
    .unwrap();
    assert_eq!(a, b);
    assert_eq!(a, c);
    // Free torques were read (the file's ground_torque_y is non-zero in stance).
    assert!(a.right.torque_nm.iter().any(|m| m[1].abs() > 1.0));
    // The 2.5 s file equals the first 2.5 s of the 15 s file (data README).
    let p = Grf::from_files(
        &d.join("subject01/planar/subject01_walk_grf.mot"),
        None,
        20.0,
    )
    .unwrap();
    for i in 0..p.time.len() {
        assert_eq!(p.right.force_n[i], a.right.force_n[i]);
        assert_eq!(p.left.force_n[i], a.left.force_n[i]);
    }
}

#[test]
fn cop_is_masked_when_unloaded() {
    let Some(d) = data() else { return };
    let g = long_grf(&d);
    for f in [&g.right, &g.left] {
        for (force, cop) in f.force_n.iter().zip(&f.cop_m) {
            assert_eq!(cop.is_some(), force[1] >= 20.0);
        }
        // Loaded CoP lies on the treadmill plate (README: right foot z > 0).
        let n = f.cop_m.iter().flatten().count();
        assert!(n > 1000);
    }
    let zr: f64 = g.right.cop_m.iter().flatten().map(|p| p[2]).sum::<f64>();
    assert!(zr > 0.0);
}

#[test]
fn planar_files_events_and_kinematic_fallback() {
    let Some(d) = data() else { return };
    let g = Grf::from_files(
        &d.join("subject01/planar/subject01_walk_grf.mot"),
        None,
        20.0,
    )
    .unwrap();
    let r = events_from_force(&g.time, &g.right.vertical_n(), 20.0, DEFAULT_MIN_PHASE_S);
    // README: right heel strikes at 0.6183 s and 1.8533 s; left 1.2467 s and 2.4600 s.
    assert_abs_diff_eq!(r.heel_strikes_s[0], 0.6183, epsilon = 1.0 / 600.0);
    assert_abs_diff_eq!(r.heel_strikes_s[1], 1.8533, epsilon = 1.0 / 600.0);
    let ik = read_storage(
        &d.join("subject01/planar/subject01_walk_IK.mot"),
        &ReadOptions::default(),
    )
    .unwrap();
    let legs = LegLengths::subject01();
    let kr = events_from_kinematics(&ik, "r", &legs, 6.0).unwrap();
    let kl = events_from_kinematics(&ik, "l", &legs, 6.0).unwrap();
    eprintln!("kinematic right {:?}\nkinematic left {:?}", kr, kl);
    // Zeni et al. (2008) report heel-strike errors of a few frames against force plates;
    // 50 ms (3 frames at 60 Hz) is the stated tolerance here.
    let near = |ev: &[f64], t: f64| ev.iter().any(|e| (e - t).abs() < 0.05);
    assert!(
        near(&kr.heel_strikes_s, 0.6183) && near(&kr.heel_strikes_s, 1.8533),
        "{kr:?}"
    );
    assert!(near(&kl.heel_strikes_s, 1.2467), "{kl:?}");
}
