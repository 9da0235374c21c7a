//! The `reproduce` section "PSO (report §4.1, Table 4.1)": the report's Table 4.1 settings
//! beside ours, convergence of the report's preset against standard presets on the 12-D
//! sphere and Rastrigin (best cost per iteration, median over seeds with the min–max band,
//! log scale), the table of final costs, a stand-in for Fig. 4.4 (every particle's left-hip
//! K_P over the iterations) that shows what the report's constants do (errata 6 and 8), and
//! the comparison with pyswarms 1.3.0 at its own settings (issue 12; [`super::pyswarms_cmp`]).

use anyhow::Result;
use biped_pso::{Bounds, Config, Swarm, TestFunction, Variant, minimize, run as run_swarm};
use serde_json::{Value, json};

use crate::cli;
use crate::plot::{Figure, Panel, Series};
use crate::report::Report;

/// Variants compared in the report section: the report's, the report's constants with a
/// velocity limit, and two standard presets.
const COMPARED: [Variant; 4] = [
    Variant::Report,
    Variant::KennedyEberhart,
    Variant::Constriction,
    Variant::Spso2011,
];

/// Median, min and max of a sample.
fn stats(v: &[f64]) -> (f64, f64, f64) {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let n = s.len();
    let med = if n % 2 == 1 {
        s[n / 2]
    } else {
        0.5 * (s[n / 2 - 1] + s[n / 2])
    };
    (med, s[0], s[n - 1])
}

/// Best-cost histories of `seeds` runs: `out[seed][iteration]`.
fn histories(v: Variant, f: TestFunction, m: usize, n: usize, seeds: u64) -> Result<Vec<Vec<f64>>> {
    let bounds = f.bounds(12)?;
    (0..seeds)
        .map(|s| {
            let cfg = v.config().with_particles(m).with_max_iters(n).with_seed(s);
            Ok(minimize(|x| f.eval(x), bounds.clone(), cfg)?
                .history
                .best_costs())
        })
        .collect()
}

/// Adds the section "PSO (report §4.1, Table 4.1)".
pub fn reproduce(rep: &mut Report) -> Result<()> {
    let m = rep.number("pso.particles")?.f64()? as usize;
    let n_report = rep.number("pso.iterations")?.f64()? as usize;
    let (n, seeds) = if rep.quick { (150, 3) } else { (500, 10) };
    let functions = [TestFunction::Sphere, TestFunction::Rastrigin];
    let mut panels = Vec::new();
    let mut table = Vec::new();
    let mut summary = serde_json::Map::new();
    for f in functions {
        let mut series = Vec::new();
        let mut per_fn = serde_json::Map::new();
        for (ci, v) in COMPARED.into_iter().enumerate() {
            let h = histories(v, f, m, n, seeds)?;
            let mut med = Vec::with_capacity(n);
            let mut band = Vec::with_capacity(n);
            for k in 0..n {
                let col: Vec<f64> = h.iter().map(|r| r[k]).collect();
                let (md, lo, hi) = stats(&col);
                med.push((k as f64 + 1.0, md));
                band.push((k as f64 + 1.0, lo, hi));
            }
            let at = |k: usize| stats(&h.iter().map(|r| r[k - 1]).collect::<Vec<_>>());
            let (fin, fin_lo, fin_hi) = at(n);
            let (r50, _, _) = at(n_report.min(n));
            series.push(Series::line(v.name(), med, ci).with_band(band));
            table.push((f, v, fin, fin_lo, fin_hi, r50));
            per_fn.insert(
                v.name().into(),
                json!({
                    "median_final": cli::num(fin), "min_final": cli::num(fin_lo),
                    "max_final": cli::num(fin_hi), "median_at_report_budget": cli::num(r50),
                    "seeds": seeds, "particles": m, "iterations": n,
                }),
            );
        }
        summary.insert(f.name().into(), Value::Object(per_fn));
        panels.push(Panel {
            title: format!(
                "{} 12-D, m = {m}, median of {seeds} seeds (band: min-max)",
                f.name()
            ),
            x_label: "iteration".into(),
            y_label: "best cost".into(),
            log_y: true,
            series,
            ..Panel::default()
        });
    }
    Figure::grid(panels, 2).save(&rep.out, "pso_convergence")?;
    let (fig44, clustering) = fig_4_4_standin(rep, m, n_report)?;
    let k3 = (3.0 / rep.number("pso.iteration_s")?.f64()?).round() as usize;

    let cells: Vec<(String, String)> = [
        "pso.dim",
        "pso.particles",
        "pso.iterations",
        "pso.w",
        "pso.c1",
        "pso.c2",
    ]
    .iter()
    .map(|id| (id.to_string(), rep.cell(id)))
    .collect();
    let (gmin, gmax) = (rep.cell("pso.gain_min"), rep.cell("pso.gain_max"));
    let s = rep.section("PSO (report §4.1, Table 4.1)");
    s.text(format!(
        "The report tunes its 12 PD gains with a global-best PSO (eq. 4.2, and eq. 4.3 *as \
         printed*: x(k+1) = x(k) + v(k), erratum 6) with w = 1, c1 = c2 = 2, positions \
         clipped to the gain box and no velocity limit. Our `report` preset is exactly that; \
         `kennedy-eberhart` adds a velocity limit of 0.2 of the range (standard update); \
         `constriction` (Clerc–Kennedy 2002) and `spso2011` (SPSO-2011 constants) are the \
         standard convergent sets. All runs: m = {m} particles, {n} iterations (the report's \
         budget is {n_report}), seeds 0–{}, 12-D sphere and Rastrigin on ±5.12.",
        seeds - 1
    ));
    let sphere_median = |v: Variant| {
        table
            .iter()
            .find(|r| r.0 == TestFunction::Sphere && r.1 == v)
            .map_or(f64::NAN, |r| r.2)
    };
    s.text(format!(
        "**Erratum 8 confirmed**: on the 12-D sphere the report's preset stalls within a few \
         iterations (median best {:.2e} after {n} iterations) with most coordinates pinned on \
         the box faces; the velocity limit alone (kennedy-eberhart) reaches {:.2e}; \
         constriction {:.2e} and SPSO-2011 {:.2e}. The printed update form is unstable for \
         every usual parameter set (its one-particle recurrence has |λ|² = w + φ̄ > 1; \
         `crates/pso/tests/report_variant.rs`), so what the report's Fig. 4.4 shows — nearly \
         all particles settled on the global best after 3 s — cannot come from the algorithm \
         as printed: it needs something the report does not describe (a velocity limit, \
         constriction, a decreasing inertia, or the standard update). See docs/pso.md.",
        sphere_median(Variant::Report),
        sphere_median(Variant::KennedyEberhart),
        sphere_median(Variant::Constriction),
        sphere_median(Variant::Spso2011),
    ));
    for (id, cell) in &cells {
        let ours = match id.as_str() {
            "pso.dim" => "12 (test functions); 12 gains in the walking run".to_string(),
            "pso.particles" => format!("{m}"),
            "pso.iterations" => format!("{n_report} (report preset), {n} in the comparison"),
            "pso.w" => "1 (report), 0.7298 (constriction), 0.7213 (spso2011)".into(),
            _ => "2 (report), 1.49618 (constriction), 1.1931 (spso2011)".into(),
        };
        s.row(
            id.as_str(),
            cell.as_str(),
            ours,
            "preset `report` = Table 4.1",
        );
    }
    s.row(
        "gain box",
        format!("[{gmin}, {gmax}]"),
        "[0, 120] in the walking run; ±5.12 here",
        "positions clipped (report); reflect and clip + v ← −0.5 v also offered",
    );
    s.row(
        "position update (eq. 4.3)",
        "x ← x + v(k) as printed",
        "printed (report preset) and standard (all others)",
        "erratum 6: selectable, and every result says which ran",
    );
    s.row(
        "velocity limit",
        "none stated",
        "none (report), 0.2·range (kennedy-eberhart)",
        "erratum 8",
    );
    for (f, v, fin, lo, hi, r50) in &table {
        s.row(
            format!("{} 12-D, {}: best cost", f.name(), v.name()),
            "—",
            format!("{fin:.3e} median [{lo:.2e}, {hi:.2e}] at {n}; {r50:.3e} at {n_report}"),
            format!("{seeds} seeds, m = {m}"),
        );
    }
    for c in &clustering {
        s.row(
            format!("Fig. 4.4 stand-in, {}: particles within 5 % of the range of the global best (gain 4)", c.variant.name()),
            "nearly all after 3 s",
            format!(
                "{:.0} % at iteration {k3} (3 s), {:.0} % at {n_report}; {:.0} % of all coordinates on a bound at the end",
                100.0 * c.near_at_3s, 100.0 * c.near_at_end, 100.0 * c.pinned
            ),
            "quadratic stand-in cost on [0, 120]^12, seed 0 (not the walking loss)",
        );
    }
    s.figure(
        "Best cost against iteration (log scale): report preset vs velocity-limited and standard presets",
        "pso_convergence",
    );
    s.figure(&fig44, "pso_fig44_standin");
    let cmp = super::pyswarms_cmp::section(rep)?;
    summary.insert("pyswarms_comparison".into(), cmp);
    rep.summary("pso", Value::Object(summary));
    Ok(())
}

/// How tightly the swarm gathers around its global best (stand-in for Fig. 4.4).
struct Clustering {
    variant: Variant,
    /// Share of particles within 5 % of the range of the global best in gain 4, after 3 s
    /// of the report's online scheme (15 iterations of 0.2 s).
    near_at_3s: f64,
    /// The same after the last iteration.
    near_at_end: f64,
    /// Share of all coordinates exactly on a bound after the last iteration.
    pinned: f64,
}

/// Stand-in for the report's Fig. 4.4: coordinate 4 (left-hip K_P in the report's gain
/// order) of every particle per iteration, on the gain box [0, 120]¹² with a quadratic
/// cost centred at 40 (not the walking loss), for the report preset and constriction.
fn fig_4_4_standin(rep: &Report, m: usize, n: usize) -> Result<(String, Vec<Clustering>)> {
    let k3 = ((3.0 / rep.number("pso.iteration_s")?.f64()?).round() as usize).clamp(1, n);
    let bounds = Bounds::uniform(12, 0.0, 120.0)?;
    let cost = |x: &[f64]| x.iter().map(|g| (g - 40.0).powi(2)).sum::<f64>();
    let mut panels = Vec::new();
    let mut clustering = Vec::new();
    for v in [Variant::Report, Variant::Constriction] {
        let cfg = Config {
            record_positions: true,
            ..v.config().with_particles(m).with_max_iters(n).with_seed(0)
        };
        let mut swarm = Swarm::new(bounds.clone(), cfg)?;
        let out = run_swarm(&mut swarm, cost)?;
        let coord = out
            .history
            .coordinate(3)
            .ok_or_else(|| anyhow::anyhow!("positions were not recorded"))?;
        let near = |k: usize| {
            let g = out.history.records[k - 1].best_x[3];
            coord[k - 1]
                .iter()
                .filter(|&&x| (x - g).abs() <= 6.0)
                .count() as f64
                / m as f64
        };
        let last = swarm.ask();
        let pinned = last
            .as_flat()
            .iter()
            .filter(|&&x| x == 0.0 || x == 120.0)
            .count() as f64
            / last.as_flat().len() as f64;
        clustering.push(Clustering {
            variant: v,
            near_at_3s: near(k3),
            near_at_end: near(coord.len()),
            pinned,
        });
        let pts: Vec<(f64, f64)> = coord
            .iter()
            .enumerate()
            .flat_map(|(k, xs)| xs.iter().map(move |&x| (k as f64 + 1.0, x)))
            .collect();
        let best: Vec<(f64, f64)> = out
            .history
            .records
            .iter()
            .map(|r| (r.iteration as f64 + 1.0, r.best_x[3]))
            .collect();
        panels.push(Panel {
            title: format!(
                "{}: all {m} particles, coordinate 4 (left-hip K_P)",
                v.name()
            ),
            x_label: "iteration".into(),
            y_label: "gain".into(),
            series: vec![
                Series::points("particles", pts, 0, 1),
                Series::line("global best", best, 1),
            ],
            ..Panel::default()
        });
    }
    Figure::grid(panels, 2).save(&rep.out, "pso_fig44_standin")?;
    let caption = format!(
        "Stand-in for Fig. 4.4: every particle's 4th gain over {n} iterations on [0, 120]^12 \
         with a quadratic cost centred at 40 (not the walking loss)"
    );
    Ok((caption, clustering))
}
