//! Issue 22's regenerable tuning: a recipe replays stage by stage to the same parameters to
//! the last bit (twice, into two folders), each file carries the recipe's fingerprint and
//! stage, `reproduces` compares bit for bit, and a bad recipe is refused naming the file,
//! the line and column or the stage's field.

use std::path::{Path, PathBuf};

use biped_scenario::walk::Silent;
use biped_scenario::walk::recipe::{read_recipe, run_recipe};
use biped_sim::balance::read_tuned;

fn dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

/// A two-stage recipe small enough for a test: 4 particles × 2 iterations over 1 s windows,
/// from the controller's initial parameters, the second stage robust with 30 N·s pushes.
const TINY: &str = r#"{
  "schema_version": 1,
  "name": "tiny",
  "about": "a test's two-stage recipe",
  "start": "initial",
  "request": {"torque_rate_nm_per_ms": 20.0},
  "stages": [
    {"name": "a", "seed": 3, "tune_particles": 4, "tune_iterations": 2, "tune_window_s": 1.0},
    {"name": "b", "seed": 4, "tune_particles": 4, "tune_iterations": 2, "tune_window_s": 1.0,
     "tune_robust": true, "tune_pushes_n": [300.0, -300.0], "tune_weights": {"speed": 3.0}}
  ]
}"#;

#[test]
fn a_recipe_replays_to_the_same_bits_and_stamps_its_files() {
    let d = dir("recipe_twice");
    let path = d.join("tiny.json");
    std::fs::write(&path, TINY).expect("write");
    let l = read_recipe(&path).expect("recipe");
    let a = run_recipe(&l, &d.join("a"), "test", &mut Silent).expect("run a");
    let b = run_recipe(&l, &d.join("b"), "test", &mut Silent).expect("run b");
    let (pa, pb) = (
        read_tuned(&a.product).expect("a"),
        read_tuned(&b.product).expect("b"),
    );
    for (x, y) in pa.params.to_array().iter().zip(pb.params.to_array()) {
        assert_eq!(x.to_bits(), y.to_bits());
    }
    // The swarm moved the parameters (a test that cannot pass by copying the start).
    let start = biped_sim::balance::BalanceParams::default().to_array();
    assert!(pa.params.to_array().iter().zip(start).any(|(x, y)| *x != y));
    let stamp = pa.recipe.expect("stamped");
    assert_eq!(stamp.stage, "b");
    assert_eq!(stamp.fnv1a, l.fnv1a);
    assert_eq!(stamp.commit, "test");
    assert_eq!(pa.torque_rate_nm_per_ms, Some(20.0));
    // Stage b started from stage a's file.
    assert_eq!(a.stages.len(), 2);
    assert!(
        a.stages[1].source.contains("seed 4"),
        "{}",
        a.stages[1].source
    );

    // `reproduces`: the first product is reproduced bit for bit; the start file (the initial
    // parameters) is not.
    let with = TINY.replace(
        "\"stages\"",
        &format!(
            "\"reproduces\": {:?},\n  \"stages\"",
            a.product.display().to_string()
        ),
    );
    std::fs::write(&path, &with).expect("write");
    let l = read_recipe(&path).expect("recipe");
    let c = run_recipe(&l, &d.join("c"), "test", &mut Silent).expect("run c");
    assert_eq!(
        c.reproduces.as_ref().map(|r| r.1.len()),
        Some(0),
        "{:?}",
        c.reproduces
    );
    let other = TINY.replace(
        "\"stages\"",
        &format!(
            "\"reproduces\": {:?},\n  \"stages\"",
            d.join("a").join("start.json").display().to_string()
        ),
    );
    std::fs::write(&path, &other).expect("write");
    let l = read_recipe(&path).expect("recipe");
    let e = run_recipe(&l, &d.join("e"), "test", &mut Silent).expect("run e");
    let diffs = &e.reproduces.as_ref().expect("compared").1;
    assert!(diffs.iter().any(|f| f.starts_with("params.")), "{diffs:?}");
}

#[test]
fn a_bad_recipe_is_refused_naming_where() {
    let d = dir("recipe_bad");
    let settings_stage = |body: &str| {
        TINY.replace(
            "\"tune_weights\": {\"speed\": 3.0}}",
            &format!("\"tune_weights\": {{\"speed\": 3.0}}}},\n    {{\"name\": \"c\", {body}}}"),
        )
    };
    let cases: [(&str, String, &str); 10] = [
        (
            "a spread out of (0, 1]",
            TINY.replace(
                "\"tune_particles\": 4, \"tune_iterations\": 2, \"tune_window_s\": 1.0}",
                "\"tune_particles\": 4, \"tune_iterations\": 2, \"tune_window_s\": 1.0, \"tune_init_spread\": 2.0}",
            ),
            "stages[0].tune_init_spread",
        ),
        (
            "unknown field",
            TINY.replace("\"seed\": 3,", "\"seed\": 3, \"sead\": 1,"),
            "line 8, column",
        ),
        (
            "stage that cannot run",
            TINY.replace(
                "\"tune_particles\": 4, \"tune_iterations\": 2, \"tune_window_s\": 1.0}",
                "\"tune_particles\": 1, \"tune_iterations\": 2, \"tune_window_s\": 1.0}",
            ),
            "stages[0].tune_particles",
        ),
        (
            "a tune field in the shared request",
            TINY.replace(
                "{\"torque_rate_nm_per_ms\": 20.0}",
                "{\"tune_robust\": true}",
            ),
            "request.tune_robust",
        ),
        (
            "no stage",
            {
                let i = TINY.find("\"stages\"").expect("stages");
                format!("{}\"stages\": []\n}}", &TINY[..i])
            },
            "stages",
        ),
        (
            "schema",
            TINY.replace("\"schema_version\": 1", "\"schema_version\": 7"),
            "schema_version",
        ),
        (
            "a tuning stage without a seed",
            TINY.replace("\"seed\": 3, ", ""),
            "stages[0].seed",
        ),
        (
            "a settings stage with a seed",
            settings_stage(
                "\"tune\": false, \"seed\": 1, \"flight\": {\"load_n\": 10.0, \"min_s\": 0.01}",
            ),
            "stages[2].seed",
        ),
        (
            "a settings stage with a swarm field",
            settings_stage(
                "\"tune\": false, \"tune_robust\": true, \"flight\": {\"load_n\": 10.0, \"min_s\": 0.01}",
            ),
            "stages[2].tune",
        ),
        (
            "a settings stage that adds nothing",
            settings_stage("\"tune\": false"),
            "stages[2].tune",
        ),
    ];
    for (what, text, want) in cases {
        let p = d.join("r.json");
        std::fs::write(&p, text).expect("write");
        let e = read_recipe(&p).expect_err(what).to_string();
        assert!(e.contains(want), "{what}: {e}");
        assert!(e.contains("r.json"), "{what}: the file is named: {e}");
    }
    let missing = read_recipe(&d.join("absent.json"))
        .expect_err("missing")
        .to_string();
    assert!(missing.contains("cannot read"), "{missing}");
}

#[test]
fn a_settings_stage_keeps_every_parameter_bit_for_bit_and_adds_the_rule() {
    // Stage c (`"tune": false`) moves no parameter: its file equals stage b's parameters to
    // the bit and carries the unloaded-stance rule; the product is stage c's file.
    let d = dir("recipe_settings");
    let path = d.join("tiny.json");
    let text = TINY.replace(
        "\"tune_weights\": {\"speed\": 3.0}}",
        "\"tune_weights\": {\"speed\": 3.0}},\n    {\"name\": \"c\", \"tune\": false, \"flight\": {\"load_n\": 10.0, \"min_s\": 0.01}}",
    );
    std::fs::write(&path, text).expect("write");
    let l = read_recipe(&path).expect("recipe");
    let o = run_recipe(&l, &d.join("out"), "test", &mut Silent).expect("run");
    assert_eq!(o.stages.len(), 3);
    let b = read_tuned(&o.stages[1].file).expect("b");
    let c = read_tuned(&o.product).expect("product");
    for (x, y) in b.params.to_array().iter().zip(c.params.to_array()) {
        assert_eq!(x.to_bits(), y.to_bits());
    }
    assert_eq!(b.flight, None);
    let f = c.flight.expect("the rule");
    assert_eq!((f.load_n, f.min_s), (10.0, 0.01));
    assert_eq!(c.recipe.expect("stamped").stage, "c");
    assert!(c.obtained.contains("moved no parameter"), "{}", c.obtained);
    assert!(c.obtained.starts_with(&b.obtained), "{}", c.obtained);
}

#[test]
fn the_comparison_is_bit_for_bit_on_the_parameters_and_reads_absent_limits_as_the_reports() {
    // A file without torque limits and the same file naming the report's ±100 N·m walk the
    // same: no difference. One ulp in one gain is one.
    use biped_scenario::walk::recipe::tuned_differences;
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/walk/balanced_qp.json"
    );
    let a = read_tuned(Path::new(path)).expect("the QP set");
    let mut b = a.clone();
    b.torque_limit_nm = Some([100.0; 6]);
    assert!(tuned_differences(&a, &b).is_empty());
    let mut x = b.params.to_array();
    x[1] = f64::from_bits(x[1].to_bits() + 1);
    b.params = biped_sim::balance::BalanceParams::from_slice(&x).expect("params");
    let d = tuned_differences(&a, &b);
    assert_eq!(d.len(), 1, "{d:?}");
    assert!(d[0].starts_with("params."), "{d:?}");
    b.torque_limit_nm = Some([120.0; 6]);
    assert!(
        tuned_differences(&a, &b)
            .iter()
            .any(|f| f == "torque_limit_nm")
    );
}
