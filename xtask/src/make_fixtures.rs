//! `cargo xtask make-fixtures`: derives the small gait fixtures under `fixtures/gait/` from
//! the subject01 recordings in `../shared/data` (report §1.3, §4.2 data):
//!
//! * `mean_stride.sto` — mean ± SD over the complete strides of the 3-D IK
//!   (`long/subject01_walk1_ik.mot`, 0.5–4.0 s, two strides per leg) of the sagittal
//!   angles of both legs (each leg normalised on its own heel strikes), `pelvis_tilt` and
//!   the right hip centre's path (pelvis origin + R(tilt)·(−0.07244, −0.06772) m, sagittal,
//!   from `planar/subject01.osim`; x with its stride mean removed), each stride low-passed
//!   at 6 Hz and resampled by Hermite interpolation, at 0…100 % of the
//!   right stride; header: mean stride time, left heel-strike phase and stance fractions
//!   from the 15 s force file (events at 20 N), and the belt speed estimated from the
//!   stance ankle's backward speed (15–45 % of the cycle).
//! * `stance_grf.sto` — mean ± SD right-foot force over the 11 complete stances of the 15 s
//!   force file at 0…100 % of stance; the CoP's forward offset from the ankle (planar FK,
//!   [`LegLengths::subject01`]) over the stances covered by the IK.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, anyhow};
use biped_gait::{
    DEFAULT_CUTOFF_HZ, DEFAULT_MIN_PHASE_S, DEFAULT_THRESHOLD_N, FootEvents, Grf, LegLengths,
    ReadOptions, Stride, Table, WriteOptions, events_from_force, mean_sd_of, normalise_interval,
    normalise_interval_smooth, read_storage, storage_string, stride_stats, strides, strides_within,
};

use crate::cli;

/// Flags of `cargo xtask make-fixtures`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Output directory (default `fixtures/gait` of the workspace).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// The shared data directory (default `../shared/data`).
    #[arg(long)]
    pub data: Option<PathBuf>,
}

/// Hip centre in the pelvis frame (m), `planar/subject01.osim` (README of the data).
const HIP_IN_PELVIS_M: [f64; 2] = [-0.0724378, -0.0677247];

/// Right hip-centre (x, y) in ground from the pelvis coordinates.
pub fn hip_centre(tilt: f64, tx: f64, ty: f64) -> [f64; 2] {
    let (s, c) = tilt.sin_cos();
    let [px, py] = HIP_IN_PELVIS_M;
    [tx + c * px - s * py, ty + s * px + c * py]
}

/// Ankle x in ground for one leg at sample i.
fn ankle_x(ik: &Table, side: &str, i: usize, legs: &LegLengths) -> Result<f64> {
    let tilt = ik.column("pelvis_tilt")?[i];
    let hip = hip_centre(tilt, ik.column("pelvis_tx")?[i], ik.column("pelvis_ty")?[i]);
    let a = legs.ankle_from_hip(
        tilt,
        ik.column(&format!("hip_flexion_{side}"))?[i],
        ik.column(&format!("knee_angle_{side}"))?[i],
    );
    Ok(hip[0] + a[0])
}

fn events(grf: &Grf) -> (FootEvents, FootEvents) {
    (
        events_from_force(
            &grf.time,
            &grf.right.vertical_n(),
            DEFAULT_THRESHOLD_N,
            DEFAULT_MIN_PHASE_S,
        ),
        events_from_force(
            &grf.time,
            &grf.left.vertical_n(),
            DEFAULT_THRESHOLD_N,
            DEFAULT_MIN_PHASE_S,
        ),
    )
}

/// Left heel strike as a fraction of the enclosing right stride, mean over strides.
pub fn left_phase(right: &[Stride], left: &FootEvents) -> Option<f64> {
    let v: Vec<f64> = right
        .iter()
        .filter_map(|s| {
            left.heel_strikes_s
                .iter()
                .find(|&&t| t > s.start_s && t < s.end_s)
                .map(|t| (t - s.start_s) / s.duration_s())
        })
        .collect();
    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
}

/// Least-squares slope of (t, x).
fn slope(t: &[f64], x: &[f64]) -> f64 {
    let n = t.len() as f64;
    let (mt, mx) = (t.iter().sum::<f64>() / n, x.iter().sum::<f64>() / n);
    let num: f64 = t.iter().zip(x).map(|(a, b)| (a - mt) * (b - mx)).sum();
    let den: f64 = t.iter().map(|a| (a - mt).powi(2)).sum();
    num / den
}

/// Belt speed (m/s): minus the stance ankle's mean forward speed at 15–45 % of each stride.
pub fn belt_speed(ik: &Table, side: &str, strides: &[Stride], legs: &LegLengths) -> Result<f64> {
    let mut v = Vec::new();
    for s in strides {
        let (a, b) = (
            s.start_s + 0.15 * s.duration_s(),
            s.start_s + 0.45 * s.duration_s(),
        );
        let idx: Vec<usize> = (0..ik.len())
            .filter(|&i| ik.time[i] >= a && ik.time[i] <= b)
            .collect();
        if idx.len() < 3 {
            continue;
        }
        let t: Vec<f64> = idx.iter().map(|&i| ik.time[i]).collect();
        let x = idx
            .iter()
            .map(|&i| ankle_x(ik, side, i, legs))
            .collect::<Result<Vec<_>>>()?;
        v.push(-slope(&t, &x));
    }
    if v.is_empty() {
        return Err(anyhow!(
            "no stance inside the IK record to estimate the belt speed"
        ));
    }
    Ok(v.iter().sum::<f64>() / v.len() as f64)
}

/// Mean ± SD of the strides of `x`, each low-passed at 6 Hz (OpenSim's ID cutoff for this
/// trial) and resampled by Hermite interpolation with its filtered derivative.
fn mean_of(time: &[f64], x: &[f64], st: &[Stride]) -> Result<(Vec<f64>, Vec<f64>)> {
    let curves = st
        .iter()
        .map(|s| normalise_interval_smooth(time, x, DEFAULT_CUTOFF_HZ, s.start_s, s.end_s, 101))
        .collect::<Result<Vec<_>, _>>()?;
    let m = mean_sd_of(&curves);
    Ok((m.mean, m.sd))
}

/// Mean ± SD of raw (unfiltered) strides, linear resampling (forces at 600 Hz).
fn mean_raw(time: &[f64], x: &[f64], st: &[Stride]) -> (Vec<f64>, Vec<f64>) {
    let curves: Vec<Vec<f64>> = st
        .iter()
        .map(|s| normalise_interval(time, x, s.start_s, s.end_s, 101))
        .collect();
    let m = mean_sd_of(&curves);
    (m.mean, m.sd)
}

fn fmt(v: f64) -> String {
    format!("{v:.6}")
}

/// Writes both fixtures; returns their paths.
pub fn make(data: &Path, out: &Path) -> Result<Vec<PathBuf>> {
    let ik_path = data.join("subject01/long/subject01_walk1_ik.mot");
    let grf_path = data.join("subject01/long/subject01_walk1_grf.mot");
    let ik = read_storage(&ik_path, &ReadOptions::default())
        .with_context(|| format!("reading {}", ik_path.display()))?;
    let grf = Grf::from_files(&grf_path, None, DEFAULT_THRESHOLD_N)?;
    let (er, el) = events(&grf);
    let (sr, sl) = (strides(&er), strides(&el));
    let (str_, stl) = (stride_stats(&sr, "right")?, stride_stats(&sl, "left")?);
    let stride_time = (str_.stride_time_s * sr.len() as f64 + stl.stride_time_s * sl.len() as f64)
        / (sr.len() + sl.len()) as f64;
    let lphase =
        left_phase(&sr, &el).ok_or_else(|| anyhow!("no left heel strike inside a right stride"))?;
    let ir = strides_within(&ik.time, &sr);
    let il = strides_within(&ik.time, &sl);
    if ir.len() < 2 || il.len() < 2 {
        return Err(anyhow!(
            "{}: need two strides per leg inside the IK record, found {} right, {} left",
            ik_path.display(),
            ir.len(),
            il.len()
        ));
    }
    let legs = LegLengths::subject01();
    let speed = 0.5 * (belt_speed(&ik, "r", &ir, &legs)? + belt_speed(&ik, "l", &il, &legs)?);

    // Mean stride table.
    let pct: Vec<f64> = (0..101).map(|k| k as f64).collect();
    let mut t = Table::new("mean_stride.sto", pct.clone())?;
    let mut sds: Vec<(String, Vec<f64>)> = Vec::new();
    for (side, st) in [("r", &ir), ("l", &il)] {
        for j in ["hip_flexion", "knee_angle", "ankle_angle"] {
            let name = format!("{j}_{side}");
            let (m, sd) = mean_of(&ik.time, ik.column(&name)?, st)?;
            t.push(&name, m)?;
            sds.push((format!("{name}_sd"), sd));
        }
    }
    let (m, sd) = mean_of(&ik.time, ik.column("pelvis_tilt")?, &ir)?;
    t.push("pelvis_tilt", m)?;
    sds.push(("pelvis_tilt_sd".into(), sd));
    let hips: Vec<[f64; 2]> = (0..ik.len())
        .map(|i| {
            Ok(hip_centre(
                ik.column("pelvis_tilt")?[i],
                ik.column("pelvis_tx")?[i],
                ik.column("pelvis_ty")?[i],
            ))
        })
        .collect::<Result<_>>()?;
    let hx: Vec<f64> = hips.iter().map(|h| h[0]).collect();
    let hy: Vec<f64> = hips.iter().map(|h| h[1]).collect();
    let (mut mx, sdx) = mean_of(&ik.time, &hx, &ir)?;
    let mean_x = mx[..100].iter().sum::<f64>() / 100.0;
    mx.iter_mut().for_each(|v| *v -= mean_x);
    t.push("hip_tx", mx)?;
    let (my, sdy) = mean_of(&ik.time, &hy, &ir)?;
    t.push("hip_ty", my)?;
    sds.push(("hip_tx_sd".into(), sdx));
    sds.push(("hip_ty_sd".into(), sdy));
    for (n, v) in sds {
        let kind = if n.starts_with("hip_t") {
            biped_gait::ColumnKind::Other
        } else {
            biped_gait::ColumnKind::Angle
        };
        t.push_kind(&n, kind, v)?;
    }
    t.time_label = "cycle_pct".into();
    t.header = vec![
        ("source".into(), "subject01 long/subject01_walk1_ik.mot + subject01_walk1_grf.mot (cargo xtask make-fixtures)".into()),
        ("strides_r".into(), ir.len().to_string()),
        ("strides_l".into(), il.len().to_string()),
        ("stride_time_s".into(), fmt(stride_time)),
        ("left_phase".into(), fmt(lphase)),
        ("stance_fraction_r".into(), fmt(str_.stance_fraction)),
        ("stance_fraction_l".into(), fmt(stl.stance_fraction)),
        ("force_strides_r".into(), sr.len().to_string()),
        ("force_strides_l".into(), sl.len().to_string()),
        ("human_speed_mps".into(), fmt(speed)),
        ("human_mass_kg".into(), "72.6".into()),
        ("human_height_m".into(), "1.8034".into()),
    ];
    let opts = WriteOptions {
        in_degrees: true,
        decimals: Some(6),
    };
    cli::ensure_dir(out)?;
    let p1 = out.join("mean_stride.sto");
    cli::write_text(&p1, &storage_string(&t, "mean_stride.sto", &opts))?;

    // Stance GRF (right foot).
    let stances: Vec<Stride> = sr
        .iter()
        .filter_map(|s| {
            s.toe_off_s.map(|to| Stride {
                start_s: s.start_s,
                end_s: to,
                toe_off_s: Some(to),
            })
        })
        .collect();
    let fx: Vec<f64> = grf.right.force_n.iter().map(|f| f[0]).collect();
    let fy = grf.right.vertical_n();
    let (mfx, sfx) = mean_raw(&grf.time, &fx, &stances);
    let (mfy, sfy) = mean_raw(&grf.time, &fy, &stances);
    // CoP minus ankle x, on the GRF grid, for the stances inside the IK record.
    let ik_stances = strides_within(&ik.time, &stances);
    let mut cop_curves = Vec::new();
    for s in &ik_stances {
        let curve = (0..101)
            .map(|k| {
                let tk = s.start_s + k as f64 / 100.0 * (s.end_s - s.start_s);
                let i = grf
                    .time
                    .partition_point(|&x| x < tk)
                    .min(grf.time.len() - 1);
                let cop = grf.right.cop_m[i]
                    .or_else(|| grf.right.cop_m[i.saturating_sub(1)])
                    .or_else(|| grf.right.cop_m[(i + 1).min(grf.time.len() - 1)])
                    .ok_or_else(|| anyhow!("CoP masked at {tk:.4} s inside a stance"))?;
                let tilt = ik.interpolate("pelvis_tilt", tk)?;
                let hip = hip_centre(
                    tilt,
                    ik.interpolate("pelvis_tx", tk)?,
                    ik.interpolate("pelvis_ty", tk)?,
                );
                let a = legs.ankle_from_hip(
                    tilt,
                    ik.interpolate("hip_flexion_r", tk)?,
                    ik.interpolate("knee_angle_r", tk)?,
                );
                Ok(cop[0] - (hip[0] + a[0]))
            })
            .collect::<Result<Vec<f64>>>()?;
        cop_curves.push(curve);
    }
    if cop_curves.is_empty() {
        return Err(anyhow!("no right stance inside the IK record for the CoP"));
    }
    let mc = mean_sd_of(&cop_curves);
    let mut g = Table::new("stance_grf.sto", pct)?;
    g.push("fx_n", mfx)?;
    g.push("fy_n", mfy)?;
    g.push("cop_x_from_ankle_m", mc.mean)?;
    g.push("fx_sd_n", sfx)?;
    g.push("fy_sd_n", sfy)?;
    g.push("cop_x_sd_m", mc.sd)?;
    g.time_label = "stance_pct".into();
    let stance_time =
        stances.iter().map(|s| s.end_s - s.start_s).sum::<f64>() / stances.len() as f64;
    g.header = vec![
        (
            "source".into(),
            "subject01 long/subject01_walk1_grf.mot right foot (cargo xtask make-fixtures)".into(),
        ),
        ("stances".into(), stances.len().to_string()),
        ("cop_stances".into(), ik_stances.len().to_string()),
        ("stance_time_s".into(), fmt(stance_time)),
        ("human_mass_kg".into(), "72.6".into()),
    ];
    let p2 = out.join("stance_grf.sto");
    cli::write_text(&p2, &storage_string(&g, "stance_grf.sto", &opts))?;
    Ok(vec![p1, p2])
}

/// Runs `cargo xtask make-fixtures`.
pub fn run(args: &Args) -> Result<()> {
    let data = match &args.data {
        Some(d) => d.clone(),
        None => cli::shared_data().ok_or_else(|| {
            cli::bad("../shared/data not found beside the checkout; pass --data DIR")
        })?,
    };
    let out = args.out.clone().unwrap_or_else(|| cli::fixture("gait"));
    for p in make(&data, &out)? {
        eprintln!("wrote {}", p.display());
    }
    Ok(())
}
