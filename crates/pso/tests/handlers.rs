//! Boundary and velocity rules against hand-computed cases and against pyswarms 1.3.0's own
//! `BoundaryHandler` on the same inputs (`fixtures/pso/pyswarms_handlers.json`, written by
//! `tools/pso_pyswarms_handlers.py`); names and their errors.

use approx::assert_relative_eq;
use biped_pso::{Boundary, PsoError, VelocityHandler, confine_particle};

/// Confines one particle; returns (positions, velocities, coordinates that were out).
fn run(
    rule: Boundary,
    vh: VelocityHandler,
    x0: &[f64],
    x: &[f64],
    v: &[f64],
    lo: &[f64],
    hi: &[f64],
) -> (Vec<f64>, Vec<f64>, usize) {
    let (mut x, mut v) = (x.to_vec(), v.to_vec());
    let mut draws = [0.25, 0.75, 0.5].into_iter().cycle();
    let n = confine_particle(rule, vh, x0, &mut x, &mut v, lo, hi, &mut || {
        draws.next().unwrap_or(0.5)
    });
    (x, v, n)
}

const U: VelocityHandler = VelocityHandler::Unmodified;

#[test]
fn position_rules_by_hand() {
    // Box [0, 10]; previous position 8 (or 2), moved to 12 (or −3); hand-computed images.
    let (lo, hi) = ([0.0], [10.0]);
    let cases: [(Boundary, f64, f64, f64); 10] = [
        (Boundary::Clip, 8.0, 12.0, 10.0),
        (Boundary::Clip, 2.0, -3.0, 0.0),
        // periodic: lo + (x − hi) mod r, hi − (lo − x) mod r.
        (Boundary::Periodic, 8.0, 12.0, 2.0),
        (Boundary::Periodic, 2.0, -3.0, 7.0),
        (Boundary::Periodic, 8.0, 27.0, 7.0),
        (Boundary::Periodic, 2.0, -10.0, 10.0),
        // reflective: 2·hi − x.
        (Boundary::Reflect, 8.0, 12.0, 8.0),
        (Boundary::Reflect, 8.0, 27.0, 7.0),
        // intermediate: (x0 + bound)/2.
        (Boundary::Intermediate, 8.0, 12.0, 9.0),
        (Boundary::Intermediate, 2.0, -3.0, 1.0),
    ];
    for (rule, x0, x, want) in cases {
        let (got, v, n) = run(rule, U, &[x0], &[x], &[4.0], &lo, &hi);
        assert_relative_eq!(got[0], want, epsilon = 1e-12);
        assert_eq!((v[0], n), (4.0, 1), "{rule}");
    }
    // Inside: untouched, 0 returned.
    let (got, v, n) = run(Boundary::Periodic, U, &[8.0], &[9.0], &[1.0], &lo, &hi);
    assert_eq!((got[0], v[0], n), (9.0, 1.0, 0));
}

#[test]
fn shrink_and_random_move_the_whole_particle() {
    let (lo, hi) = ([0.0, 0.0], [10.0, 10.0]);
    // δ = (4, 2), σ = (10 − 8)/4 = 0.5 → (10, 6).
    let (x, _, n) = run(
        Boundary::Shrink,
        U,
        &[8.0, 5.0],
        &[12.0, 7.0],
        &[4.0, 2.0],
        &lo,
        &hi,
    );
    assert_eq!(n, 1);
    assert_relative_eq!(x[0], 10.0, epsilon = 1e-12);
    assert_relative_eq!(x[1], 6.0, epsilon = 1e-12);
    // Two faces: σ = min(2/4, −2/−8) = 0.25 → (9, 0).
    let (x, _, n) = run(
        Boundary::Shrink,
        U,
        &[8.0, 2.0],
        &[12.0, -6.0],
        &[0.0, 0.0],
        &lo,
        &hi,
    );
    assert_eq!(n, 2);
    assert_relative_eq!(x[0], 9.0, epsilon = 1e-12);
    assert_relative_eq!(x[1], 0.0, epsilon = 1e-12);
    // Random: every coordinate re-drawn, lo + u·range with u = 0.25, 0.75 → (2.5, 2.5) in
    // [0, 10] × [−5, 5].
    let (x, _, _) = run(
        Boundary::Random,
        U,
        &[1.0, 0.0],
        &[11.0, 0.0],
        &[0.0; 2],
        &[0.0, -5.0],
        &[10.0, 5.0],
    );
    assert_relative_eq!(x[0], 2.5);
    assert_relative_eq!(x[1], 2.5);
}

#[test]
fn velocity_rules_by_hand() {
    let (lo, hi) = ([0.0, 0.0], [10.0, 10.0]);
    // Coordinate 0 left (8 → 12, v = 4), coordinate 1 stayed inside (v = 1).
    let moved = [12.0, 6.0];
    for (vh, want0) in [
        (VelocityHandler::Unmodified, 4.0),
        (VelocityHandler::Zero, 0.0),
        (VelocityHandler::Invert { z: 0.5 }, -2.0),
        (VelocityHandler::Invert { z: 1.0 }, -4.0),
        // adjust: the move made, 10 − 8.
        (VelocityHandler::Adjust, 2.0),
    ] {
        let (_, v, _) = run(
            Boundary::Clip,
            vh,
            &[8.0, 5.0],
            &moved,
            &[4.0, 1.0],
            &lo,
            &hi,
        );
        assert_relative_eq!(v[0], want0);
        assert_eq!(v[1], 1.0, "{vh}: a coordinate inside keeps its velocity");
    }
    // Shrink moves the whole particle: adjust sets every coordinate to its move, (2, 0.5).
    let (_, v, _) = run(
        Boundary::Shrink,
        VelocityHandler::Adjust,
        &[8.0, 5.0],
        &moved,
        &[4.0, 1.0],
        &lo,
        &hi,
    );
    assert_relative_eq!(v[0], 2.0, epsilon = 1e-12);
    assert_relative_eq!(v[1], 0.5, epsilon = 1e-12);
    // The default velocity rule of each legacy boundary is unchanged.
    assert_eq!(
        Boundary::Reflect.default_velocity_handler(),
        VelocityHandler::Invert { z: 1.0 }
    );
    assert_eq!(
        Boundary::ClipResetVelocity.default_velocity_handler(),
        VelocityHandler::Invert { z: 0.5 }
    );
    assert_eq!(Boundary::Periodic.default_velocity_handler(), U);
}

#[test]
fn non_finite_positions_land_on_a_bound_for_every_rule() {
    for rule in Boundary::ALL {
        let (x, v, n) = run(
            rule,
            VelocityHandler::Invert { z: 0.5 },
            &[5.0, 5.0],
            &[f64::INFINITY, f64::NAN],
            &[1.0, 1.0],
            &[0.0, 0.0],
            &[10.0, 10.0],
        );
        assert_eq!(
            (x[0], x[1], v[0], v[1], n),
            (10.0, 0.0, 0.0, 0.0, 2),
            "{rule}"
        );
    }
}

fn fixture() -> serde_json::Value {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/pso/pyswarms_handlers.json"
    );
    let text = std::fs::read_to_string(path).expect("fixture present");
    serde_json::from_str(&text).expect("valid JSON")
}

fn rows(v: &serde_json::Value) -> Vec<Vec<f64>> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|r| {
            r.as_array()
                .expect("row")
                .iter()
                .map(|x| x.as_f64().expect("number"))
                .collect()
        })
        .collect()
}

#[test]
fn position_rules_match_pyswarms_handlers() {
    let fx = fixture();
    let lo = rows(&serde_json::json!([fx["lo"]])).remove(0);
    let hi = rows(&serde_json::json!([fx["hi"]])).remove(0);
    let (x0, x) = (rows(&fx["x0"]), rows(&fx["x"]));
    for (name, rule) in [
        ("nearest", Boundary::Clip),
        ("reflective", Boundary::Reflect),
        ("periodic", Boundary::Periodic),
        ("intermediate", Boundary::Intermediate),
        ("shrink", Boundary::Shrink),
    ] {
        let want = rows(&fx["results"][name]);
        for (i, ((a, b), w)) in x0.iter().zip(&x).zip(&want).enumerate() {
            let (got, _, _) = run(rule, U, a, b, &vec![0.0; a.len()], &lo, &hi);
            for j in 0..got.len() {
                assert_relative_eq!(got[j], w[j], epsilon = 1e-12, max_relative = 1e-12);
                assert!(got[j] >= lo[j] && got[j] <= hi[j], "{name} particle {i}");
            }
        }
    }
}

#[test]
fn names_parse_and_bad_names_are_typed_errors() {
    for b in Boundary::ALL {
        assert_eq!(b.name().parse::<Boundary>(), Ok(b));
    }
    assert_eq!("clip".parse::<Boundary>(), Ok(Boundary::Clip));
    assert_eq!("reflect".parse::<Boundary>(), Ok(Boundary::Reflect));
    let e = "bounce".parse::<Boundary>().expect_err("unknown");
    assert!(matches!(e, PsoError::UnknownName { .. }));
    assert!(e.to_string().contains("\"bounce\"") && e.to_string().contains("periodic"));
    for h in ["unmodified", "zero", "invert", "adjust", "invert:0.25"] {
        let parsed: VelocityHandler = h.parse().expect("known");
        assert_eq!(parsed.name(), h);
    }
    assert!(matches!(
        "invert:2".parse::<VelocityHandler>(),
        Err(PsoError::InvalidParameter { .. })
    ));
    assert!(matches!(
        "stop".parse::<VelocityHandler>(),
        Err(PsoError::UnknownName { .. })
    ));
    // serde uses the same names.
    assert_eq!(
        serde_json::to_string(&Boundary::Periodic).expect("json"),
        "\"periodic\""
    );
    assert_eq!(
        serde_json::from_str::<Boundary>("\"clip\"").expect("alias"),
        Boundary::Clip
    );
}
