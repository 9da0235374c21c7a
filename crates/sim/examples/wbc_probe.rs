//! Study harness for the whole-body QP walker (docs/walking-notebook.md item 18): `wbc_probe
//! SET.json [SECONDS] [PHASE0]` walks the default robot with a tuned-parameter file (its
//! parameters, plan, planned-force share, QP settings and swing fade, read as `walk
//! --params` reads them: `biped_sim::balance::read_tuned` / `tuned_walker`) and prints a
//! trace every 50 ms: state, joints against their targets, torques, foot loads, engaged
//! spheres, planned and measured sphere loads. A study changes a copy of the file (gains,
//! QP weights; remove `whole_body_qp` for computed torque, `plan` for the human reference):
//! settings live in files, not in environment variables (issue 24).
use biped_sim::balance::{
    BalanceSettings, BalanceStep, GroundChoice, RunOptions, StepObserver, WalkerState, read_tuned,
    run_balanced, tuned_walker,
};
use biped_sim::{Workspace, balance::Walker};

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
    let Some(path) = args.get(1).map(std::path::PathBuf::from) else {
        return Err("usage: wbc_probe SET.json [SECONDS] [PHASE0]".into());
    };
    let seconds: f64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(3.0);
    let phase0: f64 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(0.05);
    let file = read_tuned(&path)?;
    let robot = biped_model::Robot::default_robot()?;
    let dir = path.parent().unwrap_or(std::path::Path::new("."));
    let walker = tuned_walker(
        &robot,
        GroundChoice::RubberSole,
        0.0,
        &file,
        dir,
        BalanceSettings::for_robot(&robot),
    )?;
    let start = walker.initial_state(phase0);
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
