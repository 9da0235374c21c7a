//! Our swarm against an independent implementation: pyswarms 1.3.0 `GlobalBestPSO`, run by
//! `tools/pso_pyswarms_reference.py` into `fixtures/pso/pyswarms_reference.json`. The two
//! draw different random numbers, so medians over 20 seeds are compared, not runs.

use biped_pso::{Config, TestFunction, UpdateForm, Variant, VelocityInit, minimize};

fn reference(key: &str) -> serde_json::Value {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/pso/pyswarms_reference.json"
    );
    let text = std::fs::read_to_string(path).expect("fixture present");
    let all: serde_json::Value = serde_json::from_str(&text).expect("valid JSON");
    all[key].clone()
}

fn median_over_seeds(cfg: &Config, f: TestFunction, dim: usize, seeds: u64) -> f64 {
    let mut c: Vec<f64> = (0..seeds)
        .map(|s| {
            minimize(
                |x| f.eval(x),
                f.bounds(dim).expect("dim"),
                cfg.clone().with_seed(s),
            )
            .expect("run")
            .best_cost
        })
        .collect();
    c.sort_by(f64::total_cmp);
    0.5 * (c[c.len() / 2 - 1] + c[c.len() / 2])
}

#[test]
fn constriction_on_12d_sphere_matches_pyswarms() {
    // pyswarms median 1.48e-25 (m = 100, n = 500, 20 seeds); ours within a factor of 10.
    let r = reference("sphere_12d_constriction");
    let theirs = r["median"].as_f64().expect("number");
    let cfg = Variant::Constriction
        .config()
        .with_particles(100)
        .with_max_iters(500);
    let ours = median_over_seeds(&cfg, TestFunction::Sphere, 12, 20);
    assert!(
        (ours / theirs).log10().abs() < 1.0,
        "ours {ours:e}, pyswarms {theirs:e}"
    );
}

#[test]
fn report_constants_stall_in_pyswarms_too() {
    // pyswarms with w = 1, c1 = c2 = 2, clip, no clamp (standard update): median 16.9 on the
    // 12-D sphere after 500 iterations. Ours with the same settings (standard form, v0 ~
    // U(0, 1) in pyswarms ≈ ours ±0.05·range) stalls at the same order of magnitude, and
    // so does the printed form.
    let r = reference("sphere_12d_report_constants");
    let theirs = r["median"].as_f64().expect("number");
    assert!(theirs > 1.0);
    let std = Config {
        update: UpdateForm::Standard,
        velocity_init: VelocityInit::Uniform(0.05),
        ..Variant::Report.config().with_max_iters(500)
    };
    let ours = median_over_seeds(&std, TestFunction::Sphere, 12, 20);
    assert!(
        ours > 1.0 && (ours / theirs).log10().abs() < 0.5,
        "ours {ours}, pyswarms {theirs}"
    );
    let printed = Variant::Report.config().with_max_iters(500);
    let ours = median_over_seeds(&printed, TestFunction::Sphere, 12, 20);
    assert!(
        ours > 1.0 && (ours / theirs).log10().abs() < 0.5,
        "printed {ours}, pyswarms {theirs}"
    );
}

#[test]
fn rastrigin_10d_level_matches_pyswarms() {
    // pyswarms constriction, m = 100, n = 1000, 20 seeds: median 3.98, worst 6.96. Ours
    // (convergence.rs: median 3.5, worst 9.9) within 2 (two Rastrigin basins) in the median.
    let r = reference("rastrigin_10d_constriction");
    let theirs = r["median"].as_f64().expect("number");
    let cfg = Variant::Constriction
        .config()
        .with_particles(100)
        .with_max_iters(1000);
    let ours = median_over_seeds(&cfg, TestFunction::Rastrigin, 10, 20);
    assert!(
        (ours - theirs).abs() <= 2.0,
        "ours {ours}, pyswarms {theirs}"
    );
}
