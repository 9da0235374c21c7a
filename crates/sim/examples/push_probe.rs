//! Study harness for push recovery (docs/walking-notebook.md item 20): `push_probe
//! PARAMS.json (FORCE_N | scan) [SECONDS] [SLOPE_DEG]` replays a tuned set (its plan, QP and
//! fade), pushes the trunk with FORCE_N for 0.1 s at the push test's moment and prints a
//! trace every 20 ms: time, stance, hip speed, trunk pitch, COM ahead of the stance ankle,
//! placement offset, joints, torques and saturation, foot loads and heel strikes, until a
//! fall or SECONDS (default 3) after the push; `scan` runs the push test at eight
//! successive right mid-stances instead and prints each and the minimum. SLOPE_DEG tilts
//! the ground. Arguments, not environment variables (issue 24).
use biped_sim::balance::{
    BalanceSettings, BalanceStep, GroundChoice, Push, PushProtocol, RunOptions, StepObserver,
    WalkerState, push_moment, read_tuned, run_balanced, tuned_walker,
};
use biped_sim::{Workspace, balance::Walker};

struct Trace(f64);

impl StepObserver for Trace {
    fn on_step(&mut self, w: &Walker, s: &WalkerState, info: &BalanceStep, ws: &Workspace) {
        let t = s.dyn_state.t;
        if let Some(leg) = info.strike {
            println!("t {t:5.3} strike {}", ["R", "L"][leg]);
        }
        if t + 1e-9 < self.0 {
            return;
        }
        self.0 += 0.02;
        let q = &s.dyn_state.q;
        let com = biped_dyn::center_of_mass(&w.plant.model, &ws.data);
        let ankle = ws.data.joint_pos_m[2 + 2 * s.stance][0];
        let d = |v: f64| v.to_degrees();
        let tau = info.alloc.tau;
        println!(
            "t {t:5.2} st {} xd {:5.2} p {:5.1} d {:5.2} pl {:5.1} | q {:6.1} {:6.1} {:6.1} {:6.1} {:6.1} {:6.1} | ref {:6.1} {:6.1} {:6.1} {:6.1} {:6.1} {:6.1} | tau {:4.0} {:4.0} {:4.0} {:4.0} {:4.0} {:4.0} sat {:02x} | Fn {:4.0} {:4.0}",
            s.stance,
            s.dyn_state.qd[0],
            d(q[2]),
            com[0] - ankle,
            d(info.placement_rad),
            d(q[3]),
            d(q[4]),
            d(q[5]),
            d(q[6]),
            d(q[7]),
            d(q[8]),
            d(info.q_ref[0]),
            d(info.q_ref[1]),
            d(info.q_ref[2]),
            d(info.q_ref[3]),
            d(info.q_ref[4]),
            d(info.q_ref[5]),
            tau[0],
            tau[1],
            tau[2],
            tau[3],
            tau[4],
            tau[5],
            info.alloc.saturated,
            ws.contact.feet[0].normal_n,
            ws.contact.feet[1].normal_n,
        );
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let usage = "usage: push_probe PARAMS.json (FORCE_N | scan) [SECONDS] [SLOPE_DEG]";
    let path = std::path::Path::new(args.get(1).ok_or(usage)?);
    let number = |i: usize, default: f64| -> Result<f64, String> {
        match args.get(i) {
            None => Ok(default),
            Some(v) => v.parse().map_err(|_| format!("{v:?}: a number; {usage}")),
        }
    };
    let seconds = number(3, 3.0)?;
    let slope_deg = number(4, 0.0)?;
    let file = read_tuned(path)?;
    let robot = biped_model::Robot::default_robot()?;
    let dir = path.parent().unwrap_or(std::path::Path::new("."));
    let w = tuned_walker(
        &robot,
        GroundChoice::RubberSole,
        slope_deg.to_radians(),
        &file,
        dir,
        BalanceSettings::default(),
    )?;
    if args.get(2).map(String::as_str) == Some("scan") {
        let sc = biped_sim::balance::push_scan(
            &w,
            &w.params,
            &w.initial_state(0.2),
            &PushProtocol::default(),
            8,
        )
        .ok_or("fell before the first push moment")?;
        for r in &sc.moments {
            println!(
                "t {:6.2}  forward {:5.1}  backward {:5.1} N s",
                r.push_time_s, r.forward_ns, r.backward_ns
            );
        }
        println!(
            "min {:5.1} / {:5.1}  median {:5.1} / {:5.1}",
            sc.min_ns[0], sc.min_ns[1], sc.median_ns[0], sc.median_ns[1]
        );
        return Ok(());
    }
    let force: f64 = args
        .get(2)
        .ok_or("FORCE_N or scan missing")?
        .parse()
        .map_err(|_| "FORCE_N: a number of newtons, or `scan`")?;
    let proto = PushProtocol::default();
    let snap = push_moment(&w, &w.params, &w.initial_state(0.2), &proto).ok_or("fell first")?;
    let mut opts = RunOptions::plain(seconds);
    opts.settle_s = 0.0;
    opts.push = Some(Push {
        start_s: snap.dyn_state.t,
        duration_s: proto.duration_s,
        force_n: force,
    });
    let run = run_balanced(&w, &snap, &opts, &mut Trace(snap.dyn_state.t));
    println!("fall {:?} diverged {:?}", run.fall, run.diverged);
    Ok(())
}
