//! Figures of the balanced walk (issue 10), each titled "balanced": the six joint angles
//! over the gait cycle against the human mean ± SD band (Fig. 4.3 style; robot strides cut
//! at its own heel strikes after the settling time, time-normalised to 0–100 %), the
//! commanded torques and the unconstrained demand against the limits, the stick-figure
//! filmstrip (static and animated SVG), and the push recovery (hip speed and trunk pitch
//! after the largest survived push each way).

use std::path::Path;

use anyhow::Result;
use biped_gait::{MEAN_STRIDE_STO, ReadOptions, Table, parse_storage};
use biped_sim::JOINT_NAMES;
use biped_sim::balance::{BalanceRecorder, PushProtocol, RunOptions, push_moment, run_balanced};

use crate::plot::{Figure, Panel, Series};
use crate::walk::col;
use biped_scenario::walk::FreeWalk;

pub(crate) const HUMAN: [&str; 6] = [
    "hip_flexion_r",
    "knee_angle_r",
    "ankle_angle_r",
    "hip_flexion_l",
    "knee_angle_l",
    "ankle_angle_l",
];
const COORD: [&str; 6] = ["q_rh", "q_rk", "q_ra", "q_lh", "q_lk", "q_la"];

/// Strides of one foot (start, end row indices) from the `stance_leg` column after `t0`.
fn strides(table: &Table, foot: usize, t0: f64) -> Result<Vec<(usize, usize)>> {
    let st = col(table, "stance_leg")?;
    let mut strikes = Vec::new();
    for i in 1..st.len() {
        if st[i] as usize == foot && st[i - 1] as usize != foot && table.time[i] >= t0 {
            strikes.push(i);
        }
    }
    Ok(strikes.windows(2).map(|w| (w[0], w[1])).collect())
}

/// Mean of a column over strides, 101 points of the cycle (None without strides).
fn cycle_mean(table: &Table, name: &str, foot: usize, t0: f64) -> Result<Option<Vec<f64>>> {
    let v = col(table, name)?;
    let ss = strides(table, foot, t0)?;
    if ss.is_empty() {
        return Ok(None);
    }
    let mut acc = vec![0.0; 101];
    for &(a, b) in &ss {
        for (k, slot) in acc.iter_mut().enumerate() {
            let x = a as f64 + (b - a) as f64 * k as f64 / 100.0;
            let i = (x.floor() as usize).min(b - 1);
            let f = x - i as f64;
            *slot += v[i] * (1.0 - f) + v[(i + 1).min(b)] * f;
        }
    }
    Ok(Some(acc.iter().map(|s| s / ss.len() as f64).collect()))
}

fn cycle_figure(b: &FreeWalk, table: &Table, dir: &Path, stem: &str) -> Result<()> {
    let human = parse_storage(MEAN_STRIDE_STO, "mean_stride.sto", &ReadOptions::default())?;
    let settle = b.run.settle_s;
    let mut panels = Vec::new();
    for j in 0..6 {
        let foot = j / 3;
        let mean = human.column(HUMAN[j])?;
        let sd = human.column(&format!("{}_sd", HUMAN[j]))?;
        let x = human.time.clone();
        let band: Vec<(f64, f64, f64)> = x
            .iter()
            .zip(mean.iter().zip(sd))
            .map(|(t, (m, s))| (*t, (m - s).to_degrees(), (m + s).to_degrees()))
            .collect();
        let mut series = vec![
            Series::dashed(
                "human mean ± SD (scaled reference)",
                x.iter()
                    .zip(mean)
                    .map(|(t, m)| (*t, m.to_degrees()))
                    .collect(),
                1,
            )
            .with_band(band),
        ];
        if let Some(r) = cycle_mean(table, COORD[j], foot, settle)? {
            series.push(Series::line(
                "robot (mean over its strides)",
                r.iter()
                    .enumerate()
                    .map(|(k, v)| (k as f64, v.to_degrees()))
                    .collect(),
                0,
            ));
        }
        panels.push(Panel {
            title: format!("balanced: {} over the gait cycle", JOINT_NAMES[j]),
            x_label: "gait cycle (%)".into(),
            y_label: format!("{} (deg)", JOINT_NAMES[j]),
            series,
            ..Panel::default()
        });
    }
    Figure::grid(panels, 3).save(dir, stem)?;
    Ok(())
}

fn torque_figure(b: &FreeWalk, table: &Table, dir: &Path, stem: &str) -> Result<()> {
    let t = &table.time;
    let mut panels = Vec::new();
    for (j, name) in JOINT_NAMES.iter().enumerate() {
        let tau = col(table, &format!("tau_{name}_Nm"))?;
        let dem = col(table, &format!("demand_{name}_Nm"))?;
        let lim = b.built.walker.settings.torque_limit_nm[j];
        let (t0, t1) = (
            t.first().copied().unwrap_or(0.0),
            t.last().copied().unwrap_or(1.0),
        );
        let clip = |v: f64| v.clamp(-3.0 * lim, 3.0 * lim);
        panels.push(Panel {
            title: format!("balanced: {name} torque (demand clipped at ±3× limit for display)"),
            x_label: "t (s)".into(),
            y_label: "N·m".into(),
            series: vec![
                Series::line(
                    "unconstrained demand",
                    t.iter().zip(dem).map(|(a, v)| (*a, clip(*v))).collect(),
                    7,
                ),
                Series::line(
                    "commanded",
                    t.iter().zip(tau).map(|(a, v)| (*a, *v)).collect(),
                    0,
                ),
                Series::dashed("+limit", vec![(t0, lim), (t1, lim)], 3),
                Series::dashed("−limit", vec![(t0, -lim), (t1, -lim)], 3),
            ],
            ..Panel::default()
        });
    }
    Figure::grid(panels, 3).save(dir, stem)?;
    Ok(())
}

fn push_figure(b: &FreeWalk, dir: &Path, stem: &str) -> Result<()> {
    let Some(p) = b.push else {
        return Ok(());
    };
    let w = &b.built.walker;
    let proto = PushProtocol::default();
    let Some(snap) = push_moment(w, &w.params, &w.initial_state(0.2), &proto) else {
        return Ok(());
    };
    let mut speed = Vec::new();
    let mut pitch = Vec::new();
    for (k, ns) in [(0usize, p.forward_ns), (1, -p.backward_ns)] {
        let mut opts = RunOptions::plain(proto.duration_s + proto.hold_s);
        opts.settle_s = 0.0;
        opts.push = Some(biped_sim::balance::Push {
            start_s: snap.dyn_state.t,
            duration_s: proto.duration_s,
            force_n: ns / proto.duration_s,
        });
        let mut rec = BalanceRecorder::new(100, &snap);
        let _ = run_balanced(w, &snap, &opts, &mut rec);
        let t = rec.to_table("push")?;
        let xd = col(&t, "x_UB_dot")?;
        let q = col(&t, "q_UB")?;
        let label = if k == 0 {
            format!("forward {:.0} N·s", p.forward_ns)
        } else {
            format!("backward {:.0} N·s", p.backward_ns)
        };
        speed.push(Series::line(
            label.clone(),
            t.time.iter().zip(xd).map(|(a, v)| (*a, *v)).collect(),
            k,
        ));
        pitch.push(Series::line(
            label,
            t.time
                .iter()
                .zip(q)
                .map(|(a, v)| (*a, v.to_degrees()))
                .collect(),
            k,
        ));
    }
    let panels = vec![
        Panel {
            title: "balanced: hip speed after the largest survived pushes (0.1 s, mid-stance)"
                .into(),
            x_label: "t (s)".into(),
            y_label: "ẋ_UB (m/s)".into(),
            series: speed,
            ..Panel::default()
        },
        Panel {
            title: "balanced: trunk pitch after the pushes".into(),
            x_label: "t (s)".into(),
            y_label: "q_UB (deg)".into(),
            series: pitch,
            ..Panel::default()
        },
    ];
    Figure::grid(panels, 2).save(dir, stem)?;
    Ok(())
}

/// Every figure of a balanced walk.
pub fn all(b: &FreeWalk, table: &Table, dir: &Path, stem: &str) -> Result<()> {
    cycle_figure(b, table, dir, &format!("{stem}_cycle"))?;
    torque_figure(b, table, dir, &format!("{stem}_torques"))?;
    let fall = match b.run.fall {
        Some((t, r)) => format!("fell at {t:.2} s ({})", r.describe()),
        None => "no fall".into(),
    };
    crate::walk_figures::filmstrip_of(
        &b.built.walker.plant.model,
        table,
        &fall,
        dir,
        &format!("{stem}_filmstrip"),
        "balanced (free robot)",
    )?;
    push_figure(b, dir, &format!("{stem}_push"))?;
    Ok(())
}
