//! Study harness for the whole-body QP walker (docs/walking-notebook.md item 18): `wbc_probe
//! PARAMS.json [SECONDS]` walks the default robot on the committed plan with the QP
//! settings of the file (or the defaults) and prints a trace every 50 ms: state, joints
//! against their targets, torques, foot loads, engaged spheres, planned and measured sphere
//! loads. Overrides from the environment: `KP`, `KD` (all joints), `TKP`, `TKD` (trunk),
//! `CD`, `CV`, `FOOT`, `NOSHAPE`; QP settings `WJ`, `WP`, `WC`, `WL`, `LKP`, `LKD`, `ENG`,
//! `WCOM`, `CKP`, `CKD`, `WF`, `FF`, `FT`, `EVERY`; `NOQP` (computed torque), `NOPLAN`.
use biped_sim::balance::{
    BalanceParams, BalanceSettings, BalanceStep, GroundChoice, RunOptions, StepObserver,
    WalkerState, WbcSettings, balanced_walker, embedded_plan, run_balanced,
};
use biped_sim::{Workspace, balance::Walker};

fn env(name: &str) -> Option<f64> {
    std::env::var(name).ok().and_then(|v| v.parse().ok())
}

struct Trace(f64);

impl StepObserver for Trace {
    fn on_step(&mut self, _w: &Walker, s: &WalkerState, info: &BalanceStep, ws: &Workspace) {
        let t = s.dyn_state.t;
        if t + 1e-9 >= self.0 {
            self.0 += 0.05;
            let q = &s.dyn_state.q;
            let deg = |v: f64| v.to_degrees();
            println!(
                "t {t:5.2} st {} x {:5.2} y {:5.3} p {:5.1} | q {:6.1} {:6.1} {:6.1} {:6.1} {:6.1} {:6.1} | ref {:6.1} {:6.1} {:6.1} {:6.1} {:6.1} {:6.1} | tau {:5.0} {:5.0} {:5.0} {:5.0} {:5.0} {:5.0} sat {:02x}{} | Fn {:4.0} {:4.0} | c {:04b} qp {:4.0} {:4.0} {:4.0} {:4.0} meas {:4.0} {:4.0} {:4.0} {:4.0}",
                s.stance,
                q[0],
                q[1],
                deg(q[2]),
                deg(q[3]),
                deg(q[4]),
                deg(q[5]),
                deg(q[6]),
                deg(q[7]),
                deg(q[8]),
                deg(info.q_ref[0]),
                deg(info.q_ref[1]),
                deg(info.q_ref[2]),
                deg(info.q_ref[3]),
                deg(info.q_ref[4]),
                deg(info.q_ref[5]),
                info.alloc.tau[0],
                info.alloc.tau[1],
                info.alloc.tau[2],
                info.alloc.tau[3],
                info.alloc.tau[4],
                info.alloc.tau[5],
                info.alloc.saturated,
                if info.alloc.singular { " FALLBACK" } else { "" },
                ws.contact.feet[0].normal_n,
                ws.contact.feet[1].normal_n,
                info.wbc.0,
                info.wbc.1[0],
                info.wbc.1[2],
                info.wbc.1[4],
                info.wbc.1[6],
                ws.contact.spheres[0].normal_n,
                ws.contact.spheres[1].normal_n,
                ws.contact.spheres[2].normal_n,
                ws.contact.spheres[3].normal_n,
            );
        }
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let text = std::fs::read_to_string(&args[1])?;
    let v: serde_json::Value = serde_json::from_str(&text)?;
    let mut params: BalanceParams = serde_json::from_value(v["params"].clone())?;
    let seconds: f64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(3.0);
    if let Some(k) = env("KP") {
        params.kp = [k; 6];
    }
    if let Some(k) = env("KD") {
        params.kd = [k; 6];
    }
    if let Some(k) = env("TKP") {
        params.trunk_kp = k;
    }
    if let Some(k) = env("TKD") {
        params.trunk_kd = k;
    }
    if let Some(k) = env("CD") {
        params.c_d = k;
    }
    if let Some(k) = env("CV") {
        params.c_v = k;
    }
    if env("NOSHAPE").is_some() {
        params.shape = Default::default();
    }
    if let Some(k) = env("FOOT") {
        params.foot_gain = k;
    }
    let mut w: WbcSettings = match v.get("whole_body_qp") {
        Some(x) if !x.is_null() => serde_json::from_value(x.clone())?,
        _ => WbcSettings::default(),
    };
    if let Some(e) = env("EVERY") {
        w.every_steps = e as u32;
    }
    for (name, field) in [
        ("WJ", &mut w.w_joint),
        ("WP", &mut w.w_pitch),
        ("WC", &mut w.w_contact),
        ("WCOM", &mut w.w_com),
        ("CKP", &mut w.com_kp),
        ("CKD", &mut w.com_kd),
        ("WF", &mut w.w_force),
        ("WL", &mut w.w_landing),
        ("ENG", &mut w.engage_n),
        ("FF", &mut w.flat_from),
        ("FT", &mut w.flat_to),
        ("LKP", &mut w.landing_kp),
        ("LKD", &mut w.landing_kd),
    ] {
        if let Some(x) = env(name) {
            *field = x;
        }
    }
    let mut settings = BalanceSettings {
        planned_force_share: v["planned_force_share"].as_f64().unwrap_or(0.0),
        ..BalanceSettings::default()
    };
    if let Some(f) = v.get("shape_swing_fade") {
        settings.shape_swing_fade = serde_json::from_value(f.clone())?;
    }
    if env("NOQP").is_none() {
        settings.whole_body_qp = Some(w);
    }
    let robot = biped_model::Robot::default_robot()?;
    let mut walker = balanced_walker(&robot, GroundChoice::RubberSole, 0.0, params, settings)?;
    if env("NOPLAN").is_none() {
        walker = walker.with_plan(embedded_plan()?)?;
    }
    let start = walker.initial_state(0.05);
    let run = run_balanced(
        &walker,
        &start,
        &RunOptions::plain(seconds),
        &mut Trace(0.0),
    );
    let m = &run.metrics;
    let rms: Vec<String> = m
        .rms_error_rad()
        .iter()
        .map(|r| format!("{:.1}", r.to_degrees()))
        .collect();
    println!(
        "fall {:?} diverged {:?} speed {:?} stride {:?} rms {}",
        run.fall,
        run.diverged,
        m.speed_mps(2.0),
        m.stride(2.0),
        rms.join("/")
    );
    Ok(())
}
