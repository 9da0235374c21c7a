//! Issue 12: at pyswarms' own settings (GlobalBestPSO, 10-D, 40 particles, 1000
//! iterations, w = 0.7298, c1 = c2 = 1.49618, seeds 0–19) our `pyswarms` variant is no
//! worse than pyswarms 1.3.0's median on each function, the boundary rule is what made
//! `constriction` lose on Rastrigin, and `periodic-restart` beats pyswarms there.
//! pyswarms' figures: `fixtures/pso/pyswarms_settings.json`, written by
//! `tools/pso_pyswarms_settings.py` (its own runs, numpy's random stream). The random
//! streams differ, so medians over the same 20 seeds are compared, never single runs.

use biped_pso::{Boundary, Config, Swarm, TestFunction, Variant};

fn pyswarms(config: &str, function: &str) -> f64 {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/pso/pyswarms_settings.json"
    );
    let text = std::fs::read_to_string(path).expect("fixture present");
    let all: serde_json::Value = serde_json::from_str(&text).expect("valid JSON");
    assert_eq!(all["particles"], 40);
    assert_eq!(all["iterations"], 1000);
    all["results"][config][function]["median"]
        .as_f64()
        .expect("median")
}

/// Median final best cost over seeds 0–19 (sequential ask–tell, same as `minimize`).
fn median(cfg: &Config, f: TestFunction) -> f64 {
    let mut c: Vec<f64> = (0..20)
        .map(|seed| {
            let mut s = Swarm::new(f.bounds(10).expect("10-D"), cfg.clone().with_seed(seed))
                .expect("valid");
            let mut costs = vec![0.0; cfg.particles];
            loop {
                for (c, x) in costs.iter_mut().zip(s.ask().iter()) {
                    *c = f.eval(x);
                }
                if s.tell(&costs).expect("tell").is_some() {
                    return s.best_cost();
                }
            }
        })
        .collect();
    c.sort_by(f64::total_cmp);
    0.5 * (c[9] + c[10])
}

/// `a` no worse than `b`: the same local minimum reached by both (e.g. Rastrigin's level
/// 2.98488 = 3 × 0.99496) differs in the last digits between numpy and us, so it counts
/// as equal within a relative 1e-9.
fn no_worse(a: f64, b: f64) -> bool {
    a <= b + 1e-9 * b.abs()
}

const FUNCTIONS: [TestFunction; 4] = [
    TestFunction::Sphere,
    TestFunction::Rosenbrock,
    TestFunction::Rastrigin,
    TestFunction::Ackley,
];

#[test]
fn pyswarms_variant_is_no_worse_than_pyswarms() {
    let cfg = Variant::Pyswarms.config();
    assert_eq!((cfg.particles, cfg.max_iters), (40, 1000));
    for f in FUNCTIONS {
        let (ours, theirs) = (median(&cfg, f), pyswarms("default", f.name()));
        // Ackley: both reach the same floating-point floor, 3.9968e-15, exactly.
        assert!(
            ours <= theirs,
            "{}: ours {ours:e} > pyswarms {theirs:e}",
            f.name()
        );
    }
}

#[test]
fn the_boundary_rule_decides_rastrigin() {
    let f = TestFunction::Rastrigin;
    let theirs = pyswarms("default", "rastrigin");
    // The observation: constriction (nearest, v0 = 0) loses clearly (> +1, about
    // one local-minimum level of Rastrigin, 0.995).
    let constriction = Variant::Constriction.config();
    assert!(median(&constriction, f) > theirs + 1.0);
    // pyswarms itself, switched to nearest, loses the same way (second method).
    assert!(pyswarms("nearest", "rastrigin") > theirs + 1.0);
    // Periodic alone closes the gap.
    let periodic = Config {
        boundary: Boundary::Periodic,
        ..constriction
    };
    assert!(no_worse(median(&periodic, f), theirs));
}

#[test]
fn periodic_restart_beats_pyswarms_on_rastrigin() {
    // Measured: 1.50 against 2.985 (docs/pso.md); asserted: better by at least half a
    // local-minimum level.
    let ours = median(&Variant::PeriodicRestart.config(), TestFunction::Rastrigin);
    assert!(
        ours <= pyswarms("default", "rastrigin") - 0.5,
        "ours {ours}"
    );
}
