//! The unloaded-stance rule (`biped_sim::balance::flight`, issue 22): the robot dropped from
//! 0.3 m in its walking pose is in flight for √(2·0.3 / 9.81) = 0.247 s (free fall, closed
//! form). Without the rule the computed torque holds the trunk pitch through the free stance
//! hip, which — angular momentum about the COM being conserved in flight — turns the stance
//! leg away from its reference; with the rule that hip is tracked like the others and the
//! trunk pitch is the free coordinate. In both runs nothing but gravity and the torques act,
//! so the generalised momentum balance D q̈ + C q̇ + G = [0; τ] (no contact) holds and the
//! angular momentum about the COM stays constant (semi-implicit Euler at 0.1 ms: to 1e-3 of its scale, 5e-4 and 1e-3 measured).

use biped_sim::Workspace;
use biped_sim::balance::flight::Flight;
use biped_sim::balance::{
    BalanceParams, BalanceSettings, External, GroundChoice, Walker, balanced_walker,
};

/// The default set's parameters (fixtures/walk/balanced.json, embedded in biped-sim).
fn default_params() -> BalanceParams {
    biped_sim::balance::parse_tuned(biped_sim::balance::BALANCED_JSON, "balanced.json")
        .expect("the committed set")
        .params
}

fn walker(flight: Option<Flight>) -> Walker {
    let robot = biped_model::Robot::default_robot().expect("robot");
    let settings = BalanceSettings {
        torque_rate_nm_per_ms: Some(20.0),
        flight,
        ..BalanceSettings::default()
    };
    balanced_walker(
        &robot,
        GroundChoice::RubberSole,
        0.0,
        default_params(),
        settings,
    )
    .expect("walker")
}

/// Drops the robot from 0.3 m and steps 0.2 s (all in flight); returns the stance hip's
/// distance from its reference at the end (it starts 0.22 rad off: the reshaping's offset,
/// the start being on the pure human reference), the trunk pitch's largest change (rad) and
/// the largest relative drift of the angular momentum about the COM.
fn drop(w: &Walker) -> (f64, f64, f64) {
    let mut s = w.initial_state(0.2);
    s.dyn_state.q[1] += 0.3;
    let stance = s.stance;
    let pitch0 = s.dyn_state.q[2];
    let mut ws = Workspace::new(&w.plant);
    let (mut hip_err, mut pitch_dev, mut drift) = (0.0_f64, 0.0_f64, 0.0_f64);
    let mut l0 = None;
    for _ in 0..2000 {
        let info = w
            .step(&mut ws, &mut s, &External::default())
            .expect("no divergence in a 0.2 s fall");
        let q = &s.dyn_state.q;
        assert!(info.strike.is_none(), "no contact in the first 0.2 s");
        let j = 3 * stance;
        hip_err = (q[3 + j] - info.q_ref[j]).abs();
        pitch_dev = pitch_dev.max((q[2] - pitch0).abs());
        biped_dyn::kinematics(
            &w.plant.model,
            &mut ws.data,
            &s.dyn_state.q,
            &s.dyn_state.qd,
        );
        let l = biped_dyn::angular_momentum_about_com(&w.plant.model, &ws.data);
        let l0 = *l0.get_or_insert(l);
        drift = drift.max((l - l0).abs() / l0.abs().max(1.0));
    }
    (hip_err, pitch_dev, drift)
}

#[test]
fn an_unloaded_stance_tracks_the_hip_instead_of_spinning_the_leg() {
    let (free_err, free_pitch, free_drift) = drop(&walker(None));
    let (err, pitch, drift) = drop(&walker(Some(Flight {
        load_n: 10.0,
        min_s: 0.0,
    })));
    // Both start 12.7° off (the reshaping). Without the rule the hip ends farther off
    // (17.5° measured: the leg turns to hold the trunk); with it the PD has closed the gap
    // (0.6° measured) and the trunk turned instead (3.7° measured; both bounds loose).
    assert!(free_err > 15f64.to_radians(), "free hip: {free_err} rad");
    assert!(err < 2f64.to_radians(), "tracked hip: {err} rad");
    assert!(pitch > 1f64.to_radians() && free_pitch > 1f64.to_radians());
    // Flight: angular momentum about the COM is conserved (to the integrator's error).
    assert!(
        free_drift < 1e-3 && drift < 1e-3,
        "drift {free_drift}, {drift}"
    );
}

#[test]
fn the_rule_validates_its_values() {
    let bad = Flight {
        load_n: f64::NAN,
        min_s: 0.0,
    };
    let e = bad.validate("flight").expect_err("NaN load");
    assert!(e.to_string().contains("flight.load_n"), "{e}");
    let bad = Flight {
        load_n: 10.0,
        min_s: -1.0,
    };
    let e = bad.validate("flight").expect_err("negative time");
    assert!(e.to_string().contains("flight.min_s"), "{e}");
    assert!(
        Flight {
            load_n: 10.0,
            min_s: 0.02
        }
        .active(5.0, 0.02)
    );
    assert!(
        !Flight {
            load_n: 10.0,
            min_s: 0.02
        }
        .active(5.0, 0.01)
    );
    assert!(
        !Flight {
            load_n: 10.0,
            min_s: 0.0
        }
        .active(10.0, 1.0)
    );
}
