//! Scratch exploration (to be removed).
use biped_sim::*;
fn main() -> Result<(), SimError> {
    let args: Vec<String> = std::env::args().collect();
    let mode = if args.get(1).map(|s| s.as_str()) == Some("report") { Mode::Report } else { Mode::Supported };
    let secs: f64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1.0);
    let scheme = if args.get(3).map(|s| s.as_str()) == Some("snapshot") { Scheme::Snapshot } else { Scheme::Online };
    let fixed: Option<f64> = args.get(4).and_then(|s| s.parse().ok());
    let plant = Plant::default_robot(mode)?;
    let s0 = plant.initial_state(0.0);
    println!("q0 {:?}\nqd0 {:?}", s0.dyn_state.q, s0.dyn_state.qd);
    let mut cfg = WalkConfig::report(secs, 1);
    cfg.scheme = scheme;
    if let Some(k) = fixed { cfg.fixed_gains = Some(Gains::uniform(k, k / 10.0)); }
    let t = std::time::Instant::now();
    let mut rec = Recorder::new(&plant.target, 100);
    let out = walk(&plant, &cfg, &mut rec)?;
    println!("wall {:.3}s steps {} {}", t.elapsed().as_secs_f64(), out.steps, describe_fall(&out.fall));
    println!("diverged {} live_div {} notes {:?}", out.diverged_particles, out.live_divergences, out.divergence_notes);
    println!("rms deg {:?}", out.stats.rms_error_rad().map(|x| (x.to_degrees()*100.0).round()/100.0));
    println!("max deg {:?}", out.stats.max_error_rad().map(|x| (x.to_degrees()*100.0).round()/100.0));
    println!("clipped {:?}", out.stats.clipped_fraction());
    println!("res rms {:?} peak {:?}", out.stats.rms_residual(), out.stats.peak_residual());
    println!("dist {:.3} speed {:.3}", out.distance_m(), out.mean_speed_mps());
    println!("final gains {:?}", out.final_gains.to_array());
    println!("final q {:?}", out.final_state.dyn_state.q);
    for it in out.iterations.iter().step_by(5) { println!("it t={:.2} best {:.4}", it.t_start_s, it.best_cost); }
    let y = rec.column("y_UB").unwrap(); let p = rec.column("q_UB").unwrap(); let tt = rec.column("time").unwrap();
    let gy = rec.column("grf_r_y_N").unwrap(); let gl = rec.column("grf_l_y_N").unwrap();
    for i in (0..tt.len()).step_by((tt.len()/20).max(1)) { println!("t {:.3} y {:.4} pitch {:.1} grf {:.0} {:.0}", tt[i], y[i], p[i].to_degrees(), gy[i], gl[i]); }
    Ok(())
}
