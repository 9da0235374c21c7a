//! Issue 22's user-robot variants (`fixtures/robots/`, written by
//! `tools/make_robot_variants.py`): each file is the default robot changed only where its name
//! says, by the amount it says (a closed form against `fixtures/robot.json`, read
//! independently of the script), it validates, and the default set walks it 4 s on the free
//! walk's default request (docs/walking.md, "Your own robot", measured 60 s there).

use std::path::{Path, PathBuf};

use biped_model::Robot;
use biped_scenario::walk::{WalkRequest, walk_of};

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures")
        .join(name)
}

fn variant(name: &str) -> Robot {
    let path = fixture(&format!("robots/{name}.json"));
    Robot::from_file(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn each_variant_changes_what_its_name_says_by_that_much() {
    let base = Robot::default_robot().expect("default robot");
    let (bt, bs) = (&base.segments.trunk, &base.segments.shank);
    for (name, f) in [("trunk_plus15", 1.15), ("trunk_minus15", 0.85)] {
        let r = variant(name);
        let t = &r.segments.trunk;
        // Mass and inertia × f (rounded to 1e-6 kg and 1e-8 kg·m² by the script).
        approx::assert_abs_diff_eq!(t.mass_kg, bt.mass_kg * f, epsilon = 1e-6);
        approx::assert_abs_diff_eq!(t.inertia_kgm2, bt.inertia_kgm2 * f, epsilon = 1e-8);
        assert_eq!(t.com_m, bt.com_m, "{name}: the trunk's COM is unchanged");
        assert_eq!(r.segments.shank.length_m, bs.length_m, "{name}");
        // The total is the segment sum: the default's plus the trunk's change.
        approx::assert_abs_diff_eq!(
            r.total_mass_kg,
            base.total_mass_kg + bt.mass_kg * (f - 1.0),
            epsilon = 1e-5
        );
    }
    for (name, k) in [("shank_plus5", 1.05), ("shank_minus5", 0.95)] {
        let r = variant(name);
        let s = &r.segments.shank;
        let l0 = bs.length_m.expect("shank length");
        let l = s.length_m.expect("shank length");
        approx::assert_abs_diff_eq!(l, l0 * k, epsilon = 1e-6);
        approx::assert_abs_diff_eq!(s.com_m[1], bs.com_m[1] * k, epsilon = 1e-7);
        approx::assert_abs_diff_eq!(s.inertia_kgm2, bs.inertia_kgm2 * k * k, epsilon = 1e-7);
        assert_eq!(
            s.mass_kg, bs.mass_kg,
            "{name}: the shank's mass is unchanged"
        );
        approx::assert_abs_diff_eq!(r.height_m, base.height_m + l - l0, epsilon = 1e-6);
        // The leg chain carries the new length (a5 = −shank length, report Table 2.1).
        let a5 = r
            .leg_chain
            .joints
            .iter()
            .find(|j| j.name == "ankle_abduction")
            .expect("ankle_abduction row")
            .a;
        approx::assert_abs_diff_eq!(a5, -l, epsilon = 1e-12);
        assert_eq!(r.segments.trunk.mass_kg, bt.mass_kg, "{name}");
    }
}

#[test]
fn the_default_set_walks_every_variant() {
    let req = WalkRequest {
        seconds: 4.0,
        ..WalkRequest::default()
    };
    for name in [
        "trunk_plus15",
        "trunk_minus15",
        "shank_plus5",
        "shank_minus5",
    ] {
        let r = variant(name);
        r.validate().expect("valid");
        let w = walk_of(&r, &req).expect("walk");
        assert!(w.completed, "{name}: fell at {:?}", w.stop_time_s);
        let v = w.detail["mean_speed_mps"].as_f64().expect("speed");
        // Measured 0.68–0.82 m/s over 60 s (docs/walking.md); a walk that merely stands
        // would read ≈ 0.
        assert!(v > 0.5, "{name}: {v} m/s");
    }
}
