//! Peak-memory probe of the streaming workspace (docs/performance.md): samples the default
//! robot's leg N times (N from the command line, default 1e6) with 20 mm voxels and prints
//! the result. Measure with `/usr/bin/time -v cargo run --release -p biped-kin --example
//! workspace_mem -- 100000000` ("Maximum resident set size").

use biped_kin::{Chain, WorkspaceConfig, sample_workspace};
use biped_model::Robot;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let n: usize = match std::env::args().nth(1) {
        Some(a) => a.parse::<f64>()? as usize,
        None => 1_000_000,
    };
    let keep = std::env::args().nth(2).is_some_and(|a| a == "keep");
    let chain = Chain::new(&Robot::default_robot()?.leg_chain);
    let cfg = WorkspaceConfig {
        samples: n,
        seed: 1,
        voxel: 0.02,
        keep_points: keep,
    };
    let t = std::time::Instant::now();
    let ws = sample_workspace(&chain, &cfg)?;
    println!(
        "N = {n}: min {:?} max {:?} volume {:.6} m³ ({} voxels), {} points kept, {:.2} s",
        ws.min,
        ws.max,
        ws.volume,
        ws.occupied_voxels,
        ws.points.len(),
        t.elapsed().as_secs_f64()
    );
    Ok(())
}
