//! Plans the default robot's consistent stride and prints how it compares with the human.
//! `plan_stride [OUT.json]`; weights from the environment (`PITCH_DEG`, `MARGIN`, `WLIMIT`,
//! `EFFORT_NM`, `KNOTS`, `SAMPLES`, `ITERS`) for studies.
use biped_sim::balance::{GroundChoice, balanced_plant};
use biped_sim::stride::{PlanSettings, plan_stride};

fn env(name: &str) -> Option<f64> {
    std::env::var(name).ok().and_then(|v| v.parse().ok())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let mut s = PlanSettings::default();
    if let Some(v) = env("PITCH_DEG") {
        s.weights.pitch_rad = v.to_radians();
    }
    if let Some(v) = env("MARGIN") {
        s.weights.limit_margin = v;
    }
    if let Some(v) = env("WLIMIT") {
        s.weights.w_limit = v;
    }
    if let Some(v) = env("EFFORT_NM") {
        s.weights.effort_nm = v;
    }
    if let Some(v) = env("KNOTS") {
        s.knots = v as usize;
    }
    if let Some(v) = env("SAMPLES") {
        s.samples = v as usize;
    }
    if let Some(v) = env("ITERS") {
        s.solver.max_iterations = v as usize;
    }
    if let Ok(v) = std::env::var("STAGES") {
        // "wb:wc,wb:wc,…"
        s.solver.stages = v
            .split(',')
            .map(|p| {
                let (a, b) = p.split_once(':').unwrap_or((p, p));
                (a.parse().unwrap_or(1.0), b.parse().unwrap_or(1.0))
            })
            .collect();
    }
    if let Some(v) = env("SLIP") {
        s.weights.slip_mps = v;
    }
    if let Some(v) = env("GAP_MM") {
        s.weights.gap_m = v * 1e-3;
    }
    let robot = biped_model::Robot::default_robot()?;
    let ground = if std::env::var("GROUND").as_deref() == Ok("scone") {
        GroundChoice::Scone
    } else {
        GroundChoice::RubberSole
    };
    let plant = balanced_plant(&robot, ground, 0.0)?;
    let (plan, summary) = plan_stride(
        &plant.model,
        &plant.contact,
        &plant.target,
        [100.0; 6],
        &s,
        &mut |_, _, _| {},
    )?;
    println!("{}", serde_json::to_string(&summary)?);
    if let Some(out) = args.get(1) {
        std::fs::write(out, serde_json::to_string(&plan.to_file())?)?;
    }
    Ok(())
}
