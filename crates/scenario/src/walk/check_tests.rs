//! Tests of the walk request's rules (module `check`).

use super::*;
use crate::walk::request::{RobotSource, TorqueLimitChoice};

/// A request with every field given (values within their rules, mode aside).
fn full() -> WalkRequest {
    WalkRequest {
        pso: Some("snapshot".into()),
        update: Some("standard".into()),
        derivative: Some("measured".into()),
        window_ms: Some(20.0),
        advance_ms: Some(100.0),
        robot: Some(RobotSource::File("r.json".into())),
        params: Some("p.json".into()),
        ground: Some("scone".into()),
        slope_deg: Some(1.0),
        noise_deg: Some(0.5),
        joint_stops: true,
        estimator: Some("sensors".into()),
        sensor_delay_ms: Some(1.0),
        torque_limit_nm: Some(TorqueLimitChoice::Values([
            120.0, 110.0, 90.0, 120.0, 110.0, 90.0,
        ])),
        motor: Some("m".into()),
        motor_hip: Some("h".into()),
        motor_knee: Some("k".into()),
        motor_ankle: Some("a".into()),
        plan: Some("plan.json".into()),
        plan_stride: true,
        replan: true,
        planned_force_share: Some(0.5),
        whole_body_qp: true,
        qp_torque_rate: Some(20.0),
        torque_rate_nm_per_ms: Some(20.0),
        step_timing: Some(biped_sim::balance::params::StepTiming {
            gain_per_m: 8.0,
            max_rate: 2.0,
            deadband_m: 0.1,
        }),
        flight: Some(biped_sim::balance::flight::Flight {
            load_n: 10.0,
            min_s: 0.01,
        }),
        shape_swing_fade: Some(Default::default()),
        tune: true,
        tune_robust: true,
        tune_particles: Some(8),
        tune_iterations: Some(2),
        tune_keep_shape: true,
        tune_weights: Some([("speed".to_string(), 2.0)].into()),
        tune_window_s: Some(2.0),
        tune_pushes_n: Some(vec![100.0]),
        tune_pushes_mid_stance: true,
        tune_push_moments: Some(4),
        tune_noise_deg: Some(0.5),
        tune_noise_seeds: Some(vec![1, 2]),
        tune_init_spread: Some(0.1),
        push_test: true,
        push: Some(vec![crate::walk::request::PushSpec {
            force_n: 100.0,
            start_s: 5.0,
            duration_s: 0.1,
        }]),
        push_random: Some(24),
        push_ns: Some(30.0),
        push_scan: Some(3),
        ..WalkRequest::default()
    }
}

#[test]
fn fields_lists_every_serialized_field_and_the_request_round_trips() {
    let r = full();
    let v = serde_json::to_value(&r).expect("json");
    let mut keys: Vec<&str> = v
        .as_object()
        .expect("object")
        .keys()
        .map(|k| k.as_str())
        .collect();
    keys.sort();
    let mut fields = WalkRequest::FIELDS.to_vec();
    fields.sort();
    assert_eq!(keys, fields);
    let back: WalkRequest = serde_json::from_value(v).expect("round trip");
    assert_eq!(back, r);
    // Every field but the six common ones belongs to exactly one mode.
    let modes = r.free_fields_given().len() + r.report_fields_given().len();
    // (the robot is common: the report's experiment runs on another robot too)
    assert_eq!(modes, WalkRequest::FIELDS.len() - 6);
}

#[test]
fn the_default_is_the_free_walk_and_validates() {
    let r = WalkRequest::default();
    assert_eq!(r.mode, WalkMode::Balanced);
    assert_eq!((r.seconds, r.seed, r.record_every), (10.0, 1, 10));
    r.validate("t").expect("default validates");
    // Defaults are not written: a default request is its four common fields and the
    // schema version.
    let v = serde_json::to_value(&r).expect("json");
    assert_eq!(v.as_object().expect("object").len(), 5);
}

#[test]
fn each_rule_names_its_field() {
    let field = |r: &WalkRequest| match r.validate("t") {
        Err(ScenarioError::Spec { field, .. }) => field,
        other => panic!("{other:?}"),
    };
    let mut r = full();
    // The report's fields in the free walk, and the other way round.
    assert_eq!(field(&r), "pso");
    r.mode = WalkMode::Report;
    assert_eq!(field(&r), "params");
    fn with(f: fn(&mut WalkRequest)) -> WalkRequest {
        let mut r = WalkRequest::default();
        f(&mut r);
        r
    }
    type Case = (fn(&mut WalkRequest), &'static str);
    let cases: [Case; 12] = [
        (|r| r.slope_deg = Some(45.0), "slope_deg"),
        (
            |r| {
                r.flight = Some(biped_sim::balance::flight::Flight {
                    load_n: -1.0,
                    min_s: 0.0,
                })
            },
            "flight",
        ),
        (
            |r| r.torque_rate_nm_per_ms = Some(f64::NAN),
            "torque_rate_nm_per_ms",
        ),
        (
            |r| {
                r.tune = true;
                r.tune_push_moments = Some(25);
            },
            "tune_push_moments",
        ),
        (|r| r.tune_push_moments = Some(2), "tune_push_moments"),
        (|r| r.noise_deg = Some(-1.0), "noise_deg"),
        (|r| r.seconds = f64::NAN, "seconds"),
        (|r| r.push_scan = Some(0), "push_scan"),
        (|r| r.qp_torque_rate = Some(0.0), "qp_torque_rate"),
        (|r| r.tune_robust = true, "tune_robust"),
        (|r| r.schema_version = 2, "schema_version"),
        (
            |r| {
                r.plan = Some("p.json".into());
                r.plan_stride = true;
            },
            "plan_stride",
        ),
    ];
    for (f, name) in cases {
        assert_eq!(field(&with(f)), name);
    }
    let mut r = WalkRequest {
        tune: true,
        tune_weights: Some([("sped".to_string(), 1.0)].into()),
        ..WalkRequest::default()
    };
    assert_eq!(field(&r), "tune_weights");
    r.tune_weights = Some([("speed".to_string(), f64::INFINITY)].into());
    assert_eq!(field(&r), "tune_weights");
    // The noise scenarios: both fields or neither, a noise in (0, 5]°, 1–8 seeds, and only
    // with `tune`.
    let noisy = |deg: Option<f64>, seeds: Option<Vec<u64>>| WalkRequest {
        tune: true,
        tune_noise_deg: deg,
        tune_noise_seeds: seeds,
        ..WalkRequest::default()
    };
    assert!(noisy(Some(0.5), Some(vec![1, 2])).validate("t").is_ok());
    for (deg, seeds, name) in [
        (Some(0.5), None, "tune_noise_deg"),
        (None, Some(vec![1]), "tune_noise_seeds"),
        (Some(f64::NAN), Some(vec![1]), "tune_noise_deg"),
        (Some(0.0), Some(vec![1]), "tune_noise_deg"),
        (Some(6.0), Some(vec![1]), "tune_noise_deg"),
        (Some(0.5), Some(vec![]), "tune_noise_seeds"),
        (Some(0.5), Some((0..9).collect()), "tune_noise_seeds"),
    ] {
        assert_eq!(field(&noisy(deg, seeds)), name);
    }
    let mut untuned = noisy(Some(0.5), Some(vec![1]));
    untuned.tune = false;
    assert_eq!(field(&untuned), "tune_noise_deg");
    // The local starts' spread: in (0, 1], only with `tune`.
    let spread = |r: f64, tune: bool| WalkRequest {
        tune,
        tune_init_spread: Some(r),
        ..WalkRequest::default()
    };
    assert!(spread(0.1, true).validate("t").is_ok());
    assert!(spread(1.0, true).validate("t").is_ok());
    for r in [0.0, -0.1, 1.01, f64::NAN, f64::INFINITY] {
        assert_eq!(field(&spread(r, true)), "tune_init_spread", "{r}");
    }
    assert_eq!(field(&spread(0.1, false)), "tune_init_spread");
}

#[test]
fn torque_limits_read_a_number_six_numbers_or_a_name() {
    let p = |s: &str| serde_json::from_str::<TorqueLimitChoice>(s);
    assert_eq!(
        p("120").expect("one"),
        TorqueLimitChoice::Values([120.0; 6])
    );
    assert_eq!(
        p("[1,2,3,4,5,6]").expect("six"),
        TorqueLimitChoice::Values([1.0, 2.0, 3.0, 4.0, 5.0, 6.0])
    );
    assert_eq!(p("\"motor\"").expect("motor"), TorqueLimitChoice::Motor);
    assert_eq!(p("\"envelope\"").expect("e"), TorqueLimitChoice::Envelope);
    let e = p("[1,2]").expect_err("two").to_string();
    assert!(e.contains("six numbers"), "{e}");
    assert!(p("\"strong\"").is_err());
}
