//! `pso-bench` flags → one swarm configuration (report eq. 4.2–4.3 with the chosen
//! preset, topology, boundary and velocity rules, inertia schedule and restart), and the
//! JSON object that names every setting that ran.
//!
//! Bad input is one line, exit 2: unknown names, a ring with k ≥ swarm size, non-finite
//! bounds, a malformed inertia schedule (`linear:START:END` with both ends finite and in
//! [0, 1]; a decreasing schedule such as Shi–Eberhart's 0.9 → 0.4 is the usual case and is
//! accepted, as is an increasing one).

use anyhow::Result;
use biped_pso::{
    Bounds, Config, Inertia, Restart, TestFunction, UpdateForm, Variant, VelocityHandler,
};
use serde_json::{Value, json};

use super::Args;
use crate::cli::{self, bad};

/// A fully resolved run: problem and configuration.
#[derive(Debug, Clone)]
pub struct Setup {
    /// Test function.
    pub function: TestFunction,
    /// Dimension.
    pub dim: usize,
    /// Search box.
    pub bounds: Bounds,
    /// Preset the configuration started from.
    pub variant: Variant,
    /// The configuration (seed of the first run).
    pub config: Config,
}

/// Parses `linear:START:END` or a constant `W`.
pub fn parse_inertia(text: &str) -> Result<Inertia> {
    let malformed = || {
        bad(format!(
            "--inertia: {text:?} is malformed; expected linear:START:END (e.g. linear:0.9:0.4, \
             both ends finite and in [0, 1]) or a constant weight such as 0.7298"
        ))
    };
    let num = |t: &str| t.parse::<f64>().map_err(|_| malformed());
    let parts: Vec<&str> = text.split(':').collect();
    let w = match parts.as_slice() {
        ["linear", a, b] => Inertia::Linear {
            start: num(a)?,
            end: num(b)?,
        },
        [w] => Inertia::Constant(num(w)?),
        _ => return Err(malformed()),
    };
    match w {
        Inertia::Constant(w) if !w.is_finite() => Err(malformed()),
        Inertia::Linear { start, end }
            if ![start, end]
                .iter()
                .all(|w| w.is_finite() && (0.0..=1.0).contains(w)) =>
        {
            Err(bad(format!(
                "--inertia: {text:?}: both ends of a linear schedule must be finite and in \
                 [0, 1] (w > 1 diverges), got start {start}, end {end}"
            )))
        }
        w => Ok(w),
    }
}

/// Parses `--restart N` or `N:FRACTION`.
pub fn parse_restart(text: &str) -> Result<Restart> {
    let malformed = || {
        bad(format!(
            "--restart: {text:?} is malformed; expected N (iterations without improvement, \
             >= 1) or N:FRACTION (share of the swarm re-drawn, in (0, 1])"
        ))
    };
    let (n, frac) = match text.split_once(':') {
        Some((n, f)) => (n, f.parse::<f64>().map_err(|_| malformed())?),
        None => (text, 0.5),
    };
    let after = n.parse::<usize>().map_err(|_| malformed())?;
    if after == 0 || !(frac.is_finite() && frac > 0.0 && frac <= 1.0) {
        return Err(malformed());
    }
    Ok(Restart {
        after,
        fraction: frac,
    })
}

/// Resolves the flags into a [`Setup`] (seed: `--seed`).
pub fn build(args: &Args) -> Result<Setup> {
    let function: TestFunction = args.function.parse().map_err(bad)?;
    let variant: Variant = args.variant.parse().map_err(bad)?;
    let dim = args.dim.unwrap_or(if function == TestFunction::Himmelblau {
        2
    } else {
        12
    });
    function.check_dim(dim).map_err(bad)?;
    let bounds = match &args.bounds {
        None => function.bounds(dim).map_err(bad)?,
        Some(text) => {
            let v = cli::parse_list(text, "--bounds")?;
            if v.len() != 2 {
                return Err(bad(format!(
                    "--bounds: expected two numbers LO,HI, got {} ({text:?})",
                    v.len()
                )));
            }
            Bounds::uniform(dim, v[0], v[1]).map_err(|e| bad(format!("--bounds: {e}")))?
        }
    };
    let mut cfg = variant.config().with_seed(args.seed);
    if let Some(m) = args.particles {
        cfg.particles = m;
    }
    if let Some(n) = args.iters {
        cfg.max_iters = n;
    }
    if let Some(u) = &args.update {
        cfg.update = match u.as_str() {
            "printed" => UpdateForm::Printed,
            "standard" => UpdateForm::Standard,
            other => {
                return Err(bad(format!(
                    "--update: unknown form {other:?}; expected printed or standard"
                )));
            }
        };
    }
    let flag = |name: &str, e: biped_pso::PsoError| bad(format!("{name}: {e}"));
    if let Some(t) = &args.topology {
        cfg.topology = t.parse().map_err(|e| flag("--topology", e))?;
    }
    if let Some(b) = &args.boundary {
        cfg.boundary = b.parse().map_err(|e| flag("--boundary", e))?;
    }
    if let Some(h) = &args.velocity_handler {
        cfg.velocity_handler = Some(h.parse().map_err(|e| flag("--velocity-handler", e))?);
    }
    if let Some(v) = &args.velocity_init {
        cfg.velocity_init = v.parse().map_err(|e| flag("--velocity-init", e))?;
    }
    if let Some(w) = &args.inertia {
        cfg.inertia = parse_inertia(w)?;
    }
    if let Some(r) = &args.restart {
        cfg.restart = Some(parse_restart(r)?);
    }
    cfg.validate().map_err(|e| match e {
        biped_pso::PsoError::TopologySize { .. } => bad(format!("--topology: {e}")),
        e => bad(e),
    })?;
    Ok(Setup {
        function,
        dim,
        bounds,
        variant,
        config: cfg,
    })
}

fn inertia_json(w: Inertia) -> Value {
    match w {
        Inertia::Constant(w) => json!({"schedule": "constant", "w": w}),
        Inertia::Linear { start, end } => {
            json!({"schedule": "linear", "start": start, "end": end,
                   "name": format!("linear:{start}:{end}")})
        }
    }
}

/// Every setting that ran, by name.
pub fn settings_json(s: &Setup) -> Value {
    let c = &s.config;
    let vh: VelocityHandler = c.effective_velocity_handler();
    json!({
        "function": s.function.name(),
        "dim": s.dim,
        "bounds": {"lo": s.bounds.lo()[0], "hi": s.bounds.hi()[0]},
        "variant": s.variant.name(),
        "particles": c.particles,
        "iterations": c.max_iters,
        "inertia": inertia_json(c.inertia),
        "c1": c.c1,
        "c2": c.c2,
        "update": match c.update { UpdateForm::Standard => "standard", UpdateForm::Printed => "printed" },
        "topology": c.topology.name(),
        "boundary": c.boundary.name(),
        "velocity_handler": vh.name(),
        "velocity_init": c.velocity_init.name(),
        "velocity_limit_fraction": c.velocity_limit,
        "restart": c.restart.map(|r| json!({"after": r.after, "fraction": r.fraction})),
    })
}

/// One line naming the settings (for printed output and table footnotes).
pub fn describe(s: &Setup) -> String {
    let c = &s.config;
    let w = match c.inertia {
        Inertia::Constant(w) => format!("w {w}"),
        Inertia::Linear { start, end } => format!("w {start} -> {end}"),
    };
    let restart = c.restart.map_or("no restart".into(), |r| {
        format!("restart after {} ({:.0} %)", r.after, 100.0 * r.fraction)
    });
    format!(
        "{w}, c1 {}, c2 {}, topology {}, boundary {}, velocity handler {}, v0 {}, {}",
        c.c1,
        c.c2,
        c.topology,
        c.boundary,
        c.effective_velocity_handler(),
        c.velocity_init.name(),
        restart
    )
}

/// `A..B` (half-open) or a single seed `A`.
pub fn parse_seeds(text: &str) -> Result<std::ops::Range<u64>> {
    let malformed = || {
        bad(format!(
            "--seeds: {text:?} is malformed; expected A..B with A < B (e.g. 0..20) or one seed"
        ))
    };
    let r = match text.split_once("..") {
        Some((a, b)) => {
            a.trim().parse().map_err(|_| malformed())?..b.trim().parse().map_err(|_| malformed())?
        }
        None => {
            let a: u64 = text.trim().parse().map_err(|_| malformed())?;
            a..a + 1
        }
    };
    if r.is_empty() {
        return Err(malformed());
    }
    Ok(r)
}
