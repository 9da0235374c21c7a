//! `cargo xtask pso-bench` as a user meets it (issue 12): the JSON names every setting that
//! ran, `--seeds` summarises many runs, and bad input (unknown handler or topology names, a
//! ring with k ≥ swarm size, a non-finite bound, a malformed inertia schedule or restart)
//! is one line on stderr with exit code 2.

mod common;
use common::xtask;

fn assert_bad(args: &[&str], needle: &str) {
    let mut all = vec!["pso-bench"];
    all.extend_from_slice(args);
    common::assert_bad(&all, needle);
}

fn json(args: &[&str]) -> serde_json::Value {
    let mut all = vec!["pso-bench"];
    all.extend_from_slice(args);
    all.push("--json");
    let (code, out, err) = xtask(&all);
    assert_eq!(code, 0, "{args:?}: {err}");
    serde_json::from_str(&out).expect("json")
}

#[test]
fn json_names_every_setting_that_ran() {
    let v = json(&[
        "--function",
        "rastrigin",
        "--dim",
        "4",
        "--particles",
        "10",
        "--iters",
        "30",
        "--variant",
        "pyswarms",
        "--topology",
        "ring:3",
        "--boundary",
        "reflective",
        "--velocity-handler",
        "adjust",
        "--inertia",
        "linear:0.9:0.4",
        "--restart",
        "5:0.3",
    ]);
    let s = &v["settings"];
    assert_eq!(s["function"], "rastrigin");
    assert_eq!(s["variant"], "pyswarms");
    assert_eq!(s["particles"], 10);
    assert_eq!(s["iterations"], 30);
    assert_eq!(s["topology"], "ring:3");
    assert_eq!(s["boundary"], "reflective");
    assert_eq!(s["velocity_handler"], "adjust");
    assert_eq!(s["velocity_init"], "absolute:0:1");
    assert_eq!(s["inertia"]["schedule"], "linear");
    assert_eq!(s["inertia"]["start"], 0.9);
    assert_eq!(s["inertia"]["end"], 0.4);
    assert_eq!(s["restart"]["after"], 5);
    assert_eq!(s["restart"]["fraction"], 0.3);
    assert_eq!(s["c1"], 1.49618);
    assert_eq!(v["evaluations"], 300);
    assert_eq!(v["history"].as_array().map(Vec::len), Some(30));
    // Defaults are named too: the preset's boundary and its own velocity rule.
    let d = json(&["--variant", "spso2011", "--iters", "5"]);
    assert_eq!(d["settings"]["boundary"], "clip-reset-velocity");
    assert_eq!(d["settings"]["velocity_handler"], "invert");
    assert_eq!(d["settings"]["topology"], "star");
    assert!(d["settings"]["restart"].is_null());
}

#[test]
fn seeds_give_median_and_quartiles() {
    let v = json(&[
        "--function",
        "sphere",
        "--dim",
        "3",
        "--particles",
        "10",
        "--iters",
        "20",
        "--seeds",
        "0..5",
    ]);
    let by_seed = v["best_costs_by_seed"].as_array().expect("costs");
    assert_eq!(by_seed.len(), 5);
    let mut c: Vec<f64> = by_seed.iter().filter_map(|x| x.as_f64()).collect();
    c.sort_by(f64::total_cmp);
    // Five values: median = the 3rd, quartiles = the 2nd and 4th (linear interpolation at
    // h = 0.25·4 = 1 and 0.75·4 = 3).
    assert_eq!(v["median"].as_f64(), Some(c[2]));
    assert_eq!(v["q1"].as_f64(), Some(c[1]));
    assert_eq!(v["q3"].as_f64(), Some(c[3]));
    // The first seed is the single run with --seed 0.
    let one = json(&[
        "--function",
        "sphere",
        "--dim",
        "3",
        "--particles",
        "10",
        "--iters",
        "20",
        "--seed",
        "0",
    ]);
    assert_eq!(by_seed[0], one["best_cost"]);
}

#[test]
fn bad_input_is_one_line_and_exit_2() {
    assert_bad(
        &["--boundary", "bounce"],
        "unknown boundary handler \"bounce\"",
    );
    assert_bad(&["--velocity-handler", "stop"], "unknown velocity handler");
    assert_bad(&["--velocity-handler", "invert:3"], "0 <= z <= 1");
    assert_bad(&["--topology", "mesh"], "unknown topology");
    assert_bad(
        &["--topology", "ring:40", "--particles", "40"],
        "1 <= k < number of particles",
    );
    assert_bad(&["--topology", "ring:0"], "ring:0");
    assert_bad(&["--bounds=-inf,5"], "not finite");
    assert_bad(&["--bounds=0,NaN"], "not finite");
    assert_bad(&["--inertia", "linear:0.9"], "malformed");
    assert_bad(&["--inertia", "linear:a:0.4"], "malformed");
    assert_bad(&["--inertia", "linear:1.5:0.4"], "[0, 1]");
    assert_bad(&["--inertia", "linear:0.9:inf"], "[0, 1]");
    assert_bad(&["--restart", "0"], "--restart");
    assert_bad(&["--restart", "10:2"], "--restart");
    assert_bad(&["--seeds", "5..5"], "--seeds");
    assert_bad(
        &["--velocity-init", "gauss"],
        "unknown velocity initialisation",
    );
    assert_bad(&["--variant", "pso"], "unknown PSO variant");
    // A decreasing schedule (Shi-Eberhart) is well formed.
    let (code, _, err) = xtask(&["pso-bench", "--iters", "5", "--inertia", "linear:0.9:0.4"]);
    assert_eq!(code, 0, "{err}");
}
