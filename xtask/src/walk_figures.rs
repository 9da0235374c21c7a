//! Figures of `cargo xtask walk` (module `walk`): Fig. 4.3 of the report (left hip, knee,
//! ankle angle and rate against the reference), Fig. 4.4 (left-hip K_P and K_D of every
//! particle against time, with the global best), and the stick-figure filmstrip of the gait
//! (a static SVG with a figure every 0.1 s, and an animated SVG in real time).

use std::fmt::Write as _;
use std::path::Path;

use anyhow::Result;
use biped_sim::{describe_fall, stick_figure};

use crate::cli;
use crate::plot::{Figure, Panel, Series};
use crate::walk::{Run, col};

/// Fig. 4.3: left hip, knee, ankle angle and rate against the reference.
pub(crate) fn fig_4_3(r: &Run, dir: &Path, stem: &str, label: &str) -> Result<()> {
    let t = &r.table.time;
    let mut panels = Vec::new();
    for (rate, unit) in [(false, "deg"), (true, "deg/s")] {
        for (j, name) in [(6, "hip_l"), (7, "knee_l"), (8, "ankle_l")] {
            let sfx = if rate { "_dot" } else { "" };
            let q = col(&r.table, &format!("{}{sfx}", biped_dyn_name(j)))?;
            let qr = col(&r.table, &format!("ref_{name}{sfx}"))?;
            let pts = |v: &[f64]| t.iter().zip(v).map(|(a, b)| (*a, b.to_degrees())).collect();
            panels.push(Panel {
                title: format!("{name} {} ({label})", if rate { "rate" } else { "angle" }),
                x_label: "t (s)".into(),
                y_label: format!("{name} ({unit})"),
                series: vec![
                    Series::dashed("reference", pts(qr), 1),
                    Series::line("robot", pts(q), 0),
                ],
                ..Panel::default()
            });
        }
    }
    Figure::grid(panels, 3).save(dir, stem)?;
    Ok(())
}

fn biped_dyn_name(i: usize) -> &'static str {
    [
        "x_UB", "y_UB", "q_UB", "q_rh", "q_rk", "q_ra", "q_lh", "q_lk", "q_la",
    ][i]
}

/// Fig. 4.4: left-hip K_P and K_D of every particle per iteration, and the global best.
pub(crate) fn fig_4_4(r: &Run, dir: &Path, stem: &str, label: &str) -> Result<()> {
    let mut panels = Vec::new();
    for (idx, name) in [(3usize, "K_P left hip"), (9, "K_D left hip")] {
        let mut cloud = Vec::new();
        let mut best = Vec::new();
        for it in &r.out.iterations {
            for x in it.positions.chunks_exact(12) {
                cloud.push((it.t_start_s, x[idx]));
            }
            best.push((it.t_end_s, it.best_x[idx]));
        }
        panels.push(Panel {
            title: format!("{name}: every particle and the global best ({label})"),
            x_label: "t (s)".into(),
            y_label: name.into(),
            series: vec![
                Series::points("particles", cloud, 0, 2),
                Series::line("global best", best, 3),
            ],
            ..Panel::default()
        });
    }
    Figure::grid(panels, 2).save(dir, stem)?;
    Ok(())
}

/// A stick-figure filmstrip (SVG): one figure every 0.1 s, at its true x, and an animated
/// figure (SMIL) replaying the walk.
pub(crate) fn filmstrip(r: &Run, dir: &Path, stem: &str, label: &str) -> Result<()> {
    let fall = describe_fall(&r.out.fall);
    filmstrip_of(&r.plant.model, &r.table, &fall, dir, stem, label)
}

/// The filmstrip of any series table with the nine coordinates (see [`filmstrip`]).
pub(crate) fn filmstrip_of(
    model: &biped_sim::Model,
    table: &biped_gait::Table,
    fall: &str,
    dir: &Path,
    stem: &str,
    label: &str,
) -> Result<()> {
    let t = &table.time;
    let q: Vec<&[f64]> = (0..9)
        .map(|i| col(table, biped_dyn_name(i)))
        .collect::<Result<_>>()?;
    let mut data = biped_dyn_data(model);
    let trunk = 1.28 - model.standing_hip_height_m;
    let every = ((0.1
        / (t.get(1).copied().unwrap_or(0.1) - t.first().copied().unwrap_or(0.0)).max(1e-9))
    .round() as usize)
        .max(1);
    let frames: Vec<usize> = (0..t.len()).step_by(every).collect();
    let figs: Vec<_> = frames
        .iter()
        .map(|&k| {
            let qq: [f64; 9] = std::array::from_fn(|i| q[i][k]);
            stick_figure(model, &mut data, &qq, trunk)
        })
        .collect();
    let (mut xmin, mut xmax) = (f64::INFINITY, f64::NEG_INFINITY);
    for f in &figs {
        for p in [f.trunk_top, f.hip]
            .iter()
            .chain(f.right.iter())
            .chain(f.left.iter())
        {
            xmin = xmin.min(p[0]);
            xmax = xmax.max(p[0]);
        }
    }
    if !xmin.is_finite() {
        (xmin, xmax) = (0.0, 1.0);
    }
    let scale = 300.0; // px per m
    let (w, h) = (((xmax - xmin + 0.4) * scale).max(400.0), 1.6 * scale);
    let px = |p: [f64; 2]| ((p[0] - xmin + 0.2) * scale, (1.45 - p[1]) * scale);
    let mut s = String::new();
    let _ = writeln!(
        s,
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.0} {h:.0}"><rect width="100%" height="100%" fill="white"/><text x="10" y="20" font-family="sans-serif" font-size="14">Stick figures every 0.1 s: {label}. {}</text><line x1="0" y1="{:.1}" x2="{w:.0}" y2="{:.1}" stroke="#444"/>"##,
        fall,
        px([0.0, 0.0]).1,
        px([0.0, 0.0]).1
    );
    let poly = |pts: &[[f64; 2]], color: &str, op: f64| {
        let p: Vec<String> = pts
            .iter()
            .map(|&p| {
                let (x, y) = px(p);
                format!("{x:.1},{y:.1}")
            })
            .collect();
        format!(
            r#"<polyline points="{}" fill="none" stroke="{color}" stroke-width="2" stroke-opacity="{op:.2}"/>"#,
            p.join(" ")
        )
    };
    for f in &figs {
        s.push_str(&poly(&[f.trunk_top, f.hip], "#333", 0.5));
        let leg = |l: &[[f64; 2]; 4]| [f.hip, l[0], l[1], l[2], l[3], l[1]];
        s.push_str(&poly(&leg(&f.right), "#d62728", 0.5));
        s.push_str(&poly(&leg(&f.left), "#1f77b4", 0.5));
        s.push('\n');
    }
    s.push_str("</svg>\n");
    cli::write_text(&dir.join(format!("{stem}.svg")), &s)?;
    animation(model, table, fall, dir, &format!("{stem}_anim"), label, &q)?;
    Ok(())
}

/// An animated stick figure (SVG with SMIL `<animate>`), one frame per 20 ms in real time,
/// seen from a camera following the hip (ground ticks every 0.1 m show the motion).
fn animation(
    model: &biped_sim::Model,
    table: &biped_gait::Table,
    fall: &str,
    dir: &Path,
    stem: &str,
    label: &str,
    q: &[&[f64]],
) -> Result<()> {
    let t = &table.time;
    if t.len() < 2 {
        return Ok(());
    }
    let mut data = biped_dyn_data(model);
    let trunk = 1.28 - model.standing_hip_height_m;
    let every = ((0.02 / (t[1] - t[0])).round() as usize).max(1);
    let frames: Vec<usize> = (0..t.len()).step_by(every).collect();
    let dur = (t[t.len() - 1] - t[0]).max(0.02);
    let scale = 300.0;
    let (w, h) = (600.0, 480.0);
    let mut trunk_pts = Vec::new();
    let mut right_pts = Vec::new();
    let mut left_pts = Vec::new();
    let mut ticks = Vec::new();
    for &k in &frames {
        let qq: [f64; 9] = std::array::from_fn(|i| q[i][k]);
        let f = stick_figure(model, &mut data, &qq, trunk);
        let cx = f.hip[0];
        let px = |p: [f64; 2]| {
            format!(
                "{:.1},{:.1}",
                (p[0] - cx) * scale + w / 2.0,
                (1.45 - p[1]) * scale
            )
        };
        trunk_pts.push(format!("{} {}", px(f.trunk_top), px(f.hip)));
        let leg = |l: &[[f64; 2]; 4]| {
            [f.hip, l[0], l[1], l[2], l[3], l[1]]
                .iter()
                .map(|p| px(*p))
                .collect::<Vec<_>>()
                .join(" ")
        };
        right_pts.push(leg(&f.right));
        left_pts.push(leg(&f.left));
        // Ground ticks every 0.1 m, shifted with the camera.
        let off = (cx * 10.0).fract() * 0.1 * scale;
        ticks.push(format!("{:.1}", -off));
    }
    let ground = (1.45 * scale) as i32;
    let mut s = String::new();
    let _ = writeln!(
        s,
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}"><rect width="100%" height="100%" fill="white"/><text x="10" y="20" font-family="sans-serif" font-size="13">{label}, real time ({dur:.2} s). {fall}</text><line x1="0" y1="{ground}" x2="{w}" y2="{ground}" stroke="#444"/>"##
    );
    let _ = write!(
        s,
        r##"<g><animateTransform attributeName="transform" type="translate" values="{}" dur="{dur:.3}s" repeatCount="indefinite" calcMode="discrete"/>"##,
        ticks
            .iter()
            .map(|x| format!("{x},0"))
            .collect::<Vec<_>>()
            .join(";")
    );
    for i in 0..70 {
        let x = i as f64 * 0.1 * scale - 0.5 * scale;
        let _ = write!(
            s,
            r##"<line x1="{x:.1}" y1="{ground}" x2="{:.1}" y2="{}" stroke="#999"/>"##,
            x - 8.0,
            ground + 10
        );
    }
    s.push_str("</g>\n");
    for (pts, color) in [
        (&trunk_pts, "#333"),
        (&right_pts, "#d62728"),
        (&left_pts, "#1f77b4"),
    ] {
        let _ = writeln!(
            s,
            r##"<polyline points="{}" fill="none" stroke="{color}" stroke-width="3"><animate attributeName="points" values="{}" dur="{dur:.3}s" repeatCount="indefinite" calcMode="discrete"/></polyline>"##,
            pts[0],
            pts.join(";")
        );
    }
    s.push_str("</svg>\n");
    cli::write_text(&dir.join(format!("{stem}.svg")), &s)?;
    Ok(())
}

fn biped_dyn_data(model: &biped_sim::Model) -> biped_sim::Data {
    biped_sim::Data::new(model)
}
