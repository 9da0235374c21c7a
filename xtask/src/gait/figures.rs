//! Figures of `cargo xtask gait` and of its reproduce section: report Fig. 4.2 style
//! angles and angular velocities against time (raw and filtered), normalised cycles
//! (mean ± SD) and the robot reference trajectory.

use std::path::Path;

use anyhow::Result;
use biped_gait::{MeanCycle, ReferenceTrajectory, Table, central_difference, derivatives};

use super::{JOINTS, bad};
use crate::plot::{Figure, Panel, Series};

/// Report Fig. 4.2 style: angles (deg) and angular velocities (deg/s) of both legs against
/// time, raw (dots; velocity by raw central differences) and filtered (lines).
pub fn fig_4_2(ik: &Table, cutoff_hz: f64, dir: &Path, stem: &str) -> Result<()> {
    let dt = ik.mean_dt().map_err(bad)?;
    let mut angle_panels = Vec::new();
    let mut vel_panels = Vec::new();
    for j in JOINTS {
        let mut pa = Panel {
            title: format!("{j} (raw dots, {cutoff_hz} Hz zero-lag filtered lines)"),
            x_label: "time (s)".into(),
            y_label: "angle (deg)".into(),
            ..Panel::default()
        };
        let mut pv = Panel {
            title: format!("{j} velocity"),
            x_label: "time (s)".into(),
            y_label: "angular velocity (deg/s)".into(),
            ..Panel::default()
        };
        for (k, side) in ["r", "l"].iter().enumerate() {
            let name = format!("{j}_{side}");
            let raw = ik.column(&name).map_err(bad)?;
            let d = derivatives(raw, dt, cutoff_hz).map_err(bad)?;
            let rv = central_difference(raw, dt);
            let pts = |v: &[f64]| {
                ik.time
                    .iter()
                    .zip(v)
                    .map(|(t, x)| (*t, x.to_degrees()))
                    .collect::<Vec<_>>()
            };
            let leg = if k == 0 { "right" } else { "left" };
            pa.series
                .push(Series::points(format!("{leg} raw"), pts(raw), 2 * k, 2));
            pa.series.push(Series::line(
                format!("{leg} filtered"),
                pts(&d.q),
                2 * k + 1,
            ));
            pv.series.push(Series::points(
                format!("{leg} raw (central diff.)"),
                pts(&rv),
                2 * k,
                2,
            ));
            pv.series.push(Series::line(
                format!("{leg} filtered"),
                pts(&d.qd),
                2 * k + 1,
            ));
        }
        angle_panels.push(pa);
        vel_panels.push(pv);
    }
    angle_panels.extend(vel_panels);
    Figure::grid(angle_panels, 3).save(dir, stem)?;
    Ok(())
}

pub(super) fn cycles_figure(c: &[(String, MeanCycle)], dir: &Path, stem: &str) -> Result<()> {
    let panels = JOINTS
        .iter()
        .map(|j| {
            let mut p = Panel {
                title: format!("{j}: mean ± SD over strides"),
                x_label: "gait cycle (%)".into(),
                y_label: "angle (deg)".into(),
                ..Panel::default()
            };
            for (i, (n, m)) in c.iter().filter(|(n, _)| n.starts_with(j)).enumerate() {
                let line = (0..101)
                    .map(|k| (k as f64, m.mean[k].to_degrees()))
                    .collect();
                let band = (0..101)
                    .map(|k| {
                        (
                            k as f64,
                            (m.mean[k] - m.sd[k]).to_degrees(),
                            (m.mean[k] + m.sd[k]).to_degrees(),
                        )
                    })
                    .collect();
                p.series.push(
                    Series::line(format!("{n} (n = {})", m.n_strides), line, i).with_band(band),
                );
            }
            p
        })
        .collect();
    Figure::grid(panels, 3).save(dir, stem)?;
    Ok(())
}

pub(super) fn reference_figure(r: &ReferenceTrajectory, dir: &Path, stem: &str) -> Result<()> {
    let t_end = 2.5 * r.stride_time_s();
    let n = 600;
    let ts: Vec<f64> = (0..=n).map(|i| t_end * i as f64 / n as f64).collect();
    let ev: Vec<_> = ts.iter().map(|&t| r.eval(t)).collect();
    let names = ["hip", "knee", "ankle"];
    let mut panels = Vec::new();
    for (leg, off) in [("right", 0), ("left", 3)] {
        let mut p = Panel {
            title: format!(
                "{leg} leg reference q (2.5 strides, seam at T = {:.3} s)",
                r.stride_time_s()
            ),
            x_label: "time (s)".into(),
            y_label: "angle (deg)".into(),
            ..Panel::default()
        };
        let mut v = Panel {
            title: format!("{leg} leg reference q̇"),
            x_label: "time (s)".into(),
            y_label: "angular velocity (deg/s)".into(),
            ..Panel::default()
        };
        for (j, name) in names.iter().enumerate() {
            p.series.push(Series::line(
                *name,
                ts.iter()
                    .zip(&ev)
                    .map(|(t, e)| (*t, e.0[off + j].to_degrees()))
                    .collect(),
                j,
            ));
            v.series.push(Series::line(
                *name,
                ts.iter()
                    .zip(&ev)
                    .map(|(t, e)| (*t, e.1[off + j].to_degrees()))
                    .collect(),
                j,
            ));
        }
        panels.push(p);
        panels.push(v);
    }
    if r.has_pelvis() {
        let ps: Vec<_> = ts
            .iter()
            .filter_map(|&t| r.pelvis(t).map(|p| (t, p)))
            .collect();
        let mut p = Panel {
            title: "hip centre: x − v·t and y − mean (mm)".into(),
            x_label: "time (s)".into(),
            y_label: "mm".into(),
            ..Panel::default()
        };
        let ym = ps.iter().map(|(_, p)| p.0[1]).sum::<f64>() / ps.len() as f64;
        p.series.push(Series::line(
            "x − v t",
            ps.iter()
                .map(|(t, p)| (*t, 1000.0 * (p.0[0] - r.speed_mps() * t)))
                .collect(),
            0,
        ));
        p.series.push(Series::line(
            format!("y − {ym:.3} m"),
            ps.iter()
                .map(|(t, p)| (*t, 1000.0 * (p.0[1] - ym)))
                .collect(),
            1,
        ));
        let mut q = Panel {
            title: "trunk pitch (pelvis_tilt)".into(),
            x_label: "time (s)".into(),
            y_label: "angle (deg)".into(),
            ..Panel::default()
        };
        q.series.push(Series::line(
            "pitch",
            ps.iter().map(|(t, p)| (*t, p.0[2].to_degrees())).collect(),
            2,
        ));
        panels.push(p);
        panels.push(q);
    }
    Figure::grid(panels, 2).save(dir, stem)?;
    Ok(())
}
