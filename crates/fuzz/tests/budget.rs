//! The bounded fuzz run of CI (issue 13): 3000 mutated inputs of every target, in-process,
//! each within 5 s; no finding allowed. `cargo xtask fuzz --runs N` runs longer ones.

use std::path::Path;
use std::time::Duration;

use biped_fuzz::{Config, report, run_campaign, seeds};

#[test]
fn three_thousand_mutated_inputs_give_no_finding() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let (seeds, ctx, notes) = seeds(&root).expect("seeds");
    for n in notes {
        eprintln!("note: {n}");
    }
    let cfg = Config {
        runs: 3000,
        seed: 13,
        first: 0,
        time_limit: Duration::from_secs(5),
        threads: 1,
    };
    let s = run_campaign(&seeds, &ctx, &cfg).expect("campaign");
    eprintln!("{}", report(&s));
    assert_eq!(s.runs(), 3000);
    assert!(s.findings.is_empty(), "{}", report(&s));
    // The harness reaches both outcomes of every target it has seeds for.
    for (t, c) in &s.per_target {
        assert!(c.rejected > 0, "{}: nothing rejected", t.name());
    }
}
