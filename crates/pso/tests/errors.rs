//! Every bad input gives a typed error (never a panic) whose message says what was wrong and
//! what would be right.

use biped_pso::{
    Bounds, Config, Inertia, PsoError, Stall, Swarm, TestFunction, Variant, VelocityInit, minimize,
};

fn bounds() -> Bounds {
    Bounds::uniform(2, -1.0, 1.0).expect("valid")
}

fn err(cfg: Config) -> PsoError {
    Swarm::new(bounds(), cfg).expect_err("must be rejected")
}

#[test]
fn bad_bounds() {
    assert_eq!(Bounds::new(vec![], vec![]), Err(PsoError::EmptyBounds));
    let e = Bounds::new(vec![0.0, 2.0], vec![1.0, 1.0]).expect_err("inverted");
    assert_eq!(
        e,
        PsoError::InvertedBounds {
            dim: 1,
            lo: 2.0,
            hi: 1.0
        }
    );
    assert!(e.to_string().contains("dimension 1") && e.to_string().contains("inverted"));
    let e = Bounds::uniform(1, 3.0, 3.0).expect_err("empty");
    assert!(e.to_string().contains("empty interval"), "{e}");
    assert!(matches!(
        Bounds::uniform(1, f64::NEG_INFINITY, 0.0),
        Err(PsoError::NonFiniteBound { dim: 0, .. })
    ));
    assert!(matches!(
        Bounds::new(vec![0.0], vec![]),
        Err(PsoError::BoundsLengthMismatch {
            lo_len: 1,
            hi_len: 0
        })
    ));
}

#[test]
fn bad_configuration() {
    let base = Variant::Constriction.config();
    assert_eq!(err(base.clone().with_particles(0)), PsoError::ZeroParticles);
    let cases: Vec<(Config, &str)> = vec![
        (
            Config {
                inertia: Inertia::Constant(f64::NAN),
                ..base.clone()
            },
            "inertia",
        ),
        (
            Config {
                inertia: Inertia::Linear {
                    start: 0.9,
                    end: f64::INFINITY,
                },
                ..base.clone()
            },
            "inertia.end",
        ),
        (
            // A linear schedule's ends must lie in [0, 1] (w > 1 diverges).
            Config {
                inertia: Inertia::Linear {
                    start: 1.5,
                    end: 0.4,
                },
                ..base.clone()
            },
            "inertia.start",
        ),
        (
            Config {
                inertia: Inertia::Linear {
                    start: 0.9,
                    end: -0.1,
                },
                ..base.clone()
            },
            "inertia.end",
        ),
        (
            Config {
                velocity_init: VelocityInit::Absolute { lo: 1.0, hi: 0.0 },
                ..base.clone()
            },
            "velocity_init.hi",
        ),
        (
            Config {
                velocity_handler: Some(biped_pso::VelocityHandler::Invert { z: -1.0 }),
                ..base.clone()
            },
            "velocity_handler.invert.z",
        ),
        (
            Config {
                c1: -1.0,
                ..base.clone()
            },
            "c1",
        ),
        (
            Config {
                c2: f64::NAN,
                ..base.clone()
            },
            "c2",
        ),
        (
            Config {
                velocity_limit: Some(0.0),
                ..base.clone()
            },
            "velocity_limit",
        ),
        (
            Config {
                velocity_limit: Some(f64::NAN),
                ..base.clone()
            },
            "velocity_limit",
        ),
        (
            Config {
                velocity_init: VelocityInit::Uniform(-0.1),
                ..base.clone()
            },
            "velocity_init",
        ),
        (base.clone().with_max_iters(0), "max_iters"),
        (
            Config {
                target_cost: Some(f64::NAN),
                ..base.clone()
            },
            "target_cost",
        ),
        (
            Config {
                stall: Some(Stall {
                    iterations: 0,
                    tolerance: 0.0,
                }),
                ..base.clone()
            },
            "stall.iterations",
        ),
        (
            Config {
                stall: Some(Stall {
                    iterations: 3,
                    tolerance: -1.0,
                }),
                ..base.clone()
            },
            "stall.tolerance",
        ),
    ];
    for (cfg, field) in cases {
        match err(cfg) {
            PsoError::InvalidParameter { name, .. } => assert_eq!(name, field),
            other => panic!("{field}: unexpected {other:?}"),
        }
    }
    // minimize reports the same errors.
    let e = minimize(
        |x| x[0],
        bounds(),
        Config {
            c1: f64::NAN,
            ..base
        },
    )
    .expect_err("bad c1");
    assert!(e.to_string().starts_with("c1: got NaN, expected"), "{e}");
}

#[test]
fn bad_tell() {
    let mut s = Swarm::new(bounds(), Variant::Spso2011.config()).expect("valid");
    let e = s.tell(&[1.0; 3]).expect_err("3 costs for 40 particles");
    assert_eq!(
        e,
        PsoError::CostCountMismatch {
            got: 3,
            expected: 40
        }
    );
    assert!(e.to_string().contains("one per particle (40)"));
    // The failed tell changed nothing.
    assert_eq!((s.iteration(), s.evaluations()), (0, 0));
}

#[test]
fn bad_warm_start() {
    let cfg = Variant::Constriction.config().with_particles(2);
    let e = Swarm::with_warm_start(bounds(), cfg.clone(), &vec![vec![0.0; 2]; 3])
        .expect_err("too many");
    assert_eq!(
        e,
        PsoError::WarmStartTooMany {
            got: 3,
            particles: 2
        }
    );
    let e = Swarm::with_warm_start(bounds(), cfg.clone(), &[vec![0.0; 3]]).expect_err("dim");
    assert_eq!(
        e,
        PsoError::WarmStartDimension {
            particle: 0,
            got: 3,
            expected: 2
        }
    );
    let e = Swarm::with_warm_start(bounds(), cfg.clone(), &[vec![0.0, 0.0], vec![0.5, 1.5]])
        .expect_err("out of bounds");
    assert_eq!(
        e,
        PsoError::WarmStartOutOfBounds {
            particle: 1,
            dim: 1,
            value: 1.5,
            lo: -1.0,
            hi: 1.0
        }
    );
    let e = Swarm::with_warm_start(bounds(), cfg, &[vec![f64::NAN, 0.0]]).expect_err("NaN");
    assert!(matches!(
        e,
        PsoError::WarmStartOutOfBounds {
            particle: 0,
            dim: 0,
            ..
        }
    ));
}

#[test]
fn bad_names_and_dimensions() {
    let e = "pso-2007".parse::<Variant>().expect_err("unknown");
    assert!(e.to_string().contains("constriction"), "{e}");
    let e = "booth".parse::<TestFunction>().expect_err("unknown");
    assert!(e.to_string().contains("styblinski-tang"), "{e}");
    assert_eq!(
        TestFunction::Rosenbrock.bounds(1),
        Err(PsoError::FunctionDimension {
            function: "rosenbrock",
            dim: 1,
            expected: ">= 2"
        })
    );
    assert!(matches!(
        TestFunction::Sphere.bounds(0),
        Err(PsoError::FunctionDimension { .. })
    ));
}

#[test]
fn inertia_schedules_in_either_direction_are_accepted() {
    // Shi & Eberhart's 0.9 -> 0.4 (decreasing) and an increasing 0.4 -> 0.9 are both
    // well-formed schedules.
    for (start, end) in [(0.9, 0.4), (0.4, 0.9), (1.0, 0.0)] {
        let cfg = Config {
            inertia: Inertia::Linear { start, end },
            ..Variant::Constriction.config()
        };
        assert!(cfg.validate().is_ok(), "{start} -> {end}");
    }
}

#[test]
fn configurations_round_trip_through_json() {
    // serde names match the command line's (kebab-case), so a caller can store one.
    for v in Variant::ALL {
        let cfg = v.config();
        let text = serde_json::to_string(&cfg).expect("serialise");
        let back: Config = serde_json::from_str(&text).expect("deserialise");
        assert_eq!(back, cfg, "{v}: {text}");
    }
    let text = serde_json::to_string(&Variant::PeriodicRestart.config()).expect("json");
    assert!(text.contains("\"boundary\":\"periodic\""), "{text}");
    assert!(text.contains("\"topology\":\"star\""), "{text}");
    assert_eq!(
        serde_json::to_string(&Variant::PeriodicRestart).expect("json"),
        "\"periodic-restart\""
    );
}
