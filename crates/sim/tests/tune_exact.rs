//! Tuning is exact (issue 26, "tuning twice as fast"): the swarm's work-saving rules (a
//! particle's rollouts stop once its cost provably cannot beat its personal best, module
//! `biped_sim::balance::tune::cost`) leave the result bit for bit what the plain evaluation
//! of every rollout gives. Three independent checks on a small run (10 particles × 8
//! iterations, 2 s windows, the four standard scenarios, seed 7, the committed parameters
//! as the warm start on the default robot; its best cost improves once, at iteration 4):
//! - against `tests/data/tune_small.json`, recorded by the code *before* the saving rules
//!   existed (every rollout run to its end, the flat job list; recorded on 2026-12-22 with
//!   `BIPED_RECORD_TUNE_SMALL`, below), every number as its IEEE-754 bit pattern;
//! - 1 thread against 2 threads (on a smaller run);
//! - the rules on against the rules off (`tune_on_every_rollout`), in the same build.
//!
//! `BIPED_RECORD_TUNE_SMALL=FILE` writes the run's outcome to FILE instead of comparing
//! (how the committed file was made, with the code before the speed-up).

use biped_sim::balance::tune::tune_on_every_rollout;
use biped_sim::balance::{
    BalanceParams, BalanceSettings, GroundChoice, TuneConfig, TuneOutcome, Walker, balanced_walker,
    tune,
};

/// The stage-8 set (`fixtures/walk/balanced_stage8.json`, the default when the recorded
/// result was made): the recording's start, whatever the default is today.
fn walker() -> Walker {
    let robot = biped_model::Robot::default_robot().expect("robot");
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/walk/balanced_stage8.json"
    );
    let p = biped_sim::balance::read_tuned(std::path::Path::new(path))
        .expect("fixtures/walk/balanced_stage8.json")
        .params;
    balanced_walker(
        &robot,
        GroundChoice::RubberSole,
        0.0,
        p,
        BalanceSettings::default(),
    )
    .expect("walker")
}

fn small(start: BalanceParams) -> TuneConfig {
    let mut cfg = TuneConfig::standard(7);
    cfg.particles = 10;
    cfg.iterations = 8;
    cfg.window_s = 2.0;
    cfg.start = start;
    cfg
}

/// `small` with another budget (the smaller runs below keep the tests' time down).
fn sized(start: BalanceParams, particles: usize, iterations: usize, window_s: f64) -> TuneConfig {
    TuneConfig {
        particles,
        iterations,
        window_s,
        ..small(start)
    }
}

fn on_threads(threads: usize, f: impl FnOnce() -> TuneOutcome + Send) -> TuneOutcome {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("pool")
        .install(f)
}

/// The outcome as JSON: every f64 as the hex of its bits (a decimal print and parse is not
/// guaranteed to round-trip), then the values in decimal for a reader.
fn as_json(o: &TuneOutcome) -> serde_json::Value {
    let bits =
        |v: &[f64]| -> Vec<String> { v.iter().map(|x| format!("{:016x}", x.to_bits())).collect() };
    let p = o.params.to_array();
    serde_json::json!({
        "params_bits": bits(&p),
        "cost_bits": bits(&[o.cost]),
        "best_history_bits": bits(&o.best_history),
        "evaluations": o.evaluations,
        "params": p.to_vec(),
        "cost": o.cost,
        "best_history": o.best_history,
    })
}

fn bits_of(v: &serde_json::Value) -> serde_json::Value {
    serde_json::json!({
        "params_bits": v["params_bits"],
        "cost_bits": v["cost_bits"],
        "best_history_bits": v["best_history_bits"],
    })
}

#[test]
fn the_small_tuning_run_replays_the_result_recorded_before_the_speed_up() {
    let w = walker();
    let cfg = small(w.params);
    let out = on_threads(2, || tune(&w, &cfg, |_, _| {}).expect("tune"));
    let got = as_json(&out);
    if let Ok(path) = std::env::var("BIPED_RECORD_TUNE_SMALL") {
        let text = serde_json::to_string_pretty(&got).expect("json");
        std::fs::write(&path, text + "\n").expect("write");
        return;
    }
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/tune_small.json");
    let text = std::fs::read_to_string(path).expect("tests/data/tune_small.json");
    let want: serde_json::Value = serde_json::from_str(&text).expect("json");
    assert_eq!(bits_of(&got), bits_of(&want), "got {got:#}");
    assert_eq!(got["evaluations"], want["evaluations"]);
    // One thread against two: the same outcome, the work included (on a smaller run, 6 × 4
    // × 1 s, to keep the test's time down; the thread count decides nothing in either).
    let tiny = sized(w.params, 6, 4, 1.0);
    let two = on_threads(2, || tune(&w, &tiny, |_, _| {}).expect("tune"));
    let one = on_threads(1, || tune(&w, &tiny, |_, _| {}).expect("tune"));
    assert_eq!(one, two);
    // Without the cut, in this build: the same result; the cut only saves steps.
    let every = on_threads(2, || {
        tune_on_every_rollout(&w, &[], &cfg, |_, _| {}).expect("every rollout")
    });
    assert_eq!(bits_of(&as_json(&every)), bits_of(&got));
    assert_eq!(every.evaluations, out.evaluations);
    println!(
        "steps: cut {} of {} ({:.3})",
        out.steps,
        every.steps,
        out.steps as f64 / every.steps as f64
    );
    assert!(out.steps < every.steps, "{} vs {}", out.steps, every.steps);
}

/// The noise scenarios (issue 22): one more rollout per seed and particle, judged with the
/// walk's own band-limited noise. Checked by counting (the rollouts rise by exactly
/// particles × iterations × seeds), by effect (3° of noise moves the best cost) and by the
/// neutral case (a zero noise with seeds adds no scenario: the outcome bit for bit).
#[test]
fn noise_scenarios_add_one_rollout_per_seed_and_are_judged() {
    let w = walker();
    let cfg = sized(w.params, 4, 2, 1.0);
    let plain = tune(&w, &cfg, |_, _| {}).expect("plain");
    let mut noisy = cfg.clone();
    noisy.noise_rad = 3.0_f64.to_radians();
    noisy.noise_seeds = vec![1, 2];
    let with = tune(&w, &noisy, |_, _| {}).expect("noisy");
    assert_eq!(
        with.evaluations,
        plain.evaluations + cfg.particles * cfg.iterations * 2,
        "two noise scenarios per particle and iteration"
    );
    assert_ne!(with.cost, plain.cost, "the noise scenarios enter the cost");
    let mut off = noisy.clone();
    off.noise_rad = 0.0;
    let zero = tune(&w, &off, |_, _| {}).expect("zero noise");
    assert_eq!(
        zero, plain,
        "no noise: no scenario, the same outcome bit for bit"
    );
}

/// Local starts (issue 26, `TuneConfig::init_spread`): deterministic whatever the thread
/// count, and a spread changes the search (another outcome than the bounds-wide draw).
/// Out-of-range spreads are refused naming the field.
#[test]
fn local_starts_are_deterministic_and_move_the_search() {
    let w = walker();
    let cfg = sized(w.params, 6, 3, 1.0);
    let wide = tune(&w, &cfg, |_, _| {}).expect("wide");
    let mut local = cfg.clone();
    local.init_spread = Some(0.1);
    let two = on_threads(2, || tune(&w, &local, |_, _| {}).expect("local, 2 threads"));
    let one = on_threads(1, || tune(&w, &local, |_, _| {}).expect("local, 1 thread"));
    assert_eq!(one, two);
    assert_ne!(two, wide, "the spread moves where the swarm starts");
    for bad in [0.0, -0.1, 1.5, f64::NAN] {
        let mut b = cfg.clone();
        b.init_spread = Some(bad);
        let e = tune(&w, &b, |_, _| {}).expect_err("refused").to_string();
        assert!(e.contains("tune_init_spread"), "{e}");
    }
}
