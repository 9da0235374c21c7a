//! The Monte Carlo workspace of one robot's leg (report §2.3, eq. 2.6: N uniform samples of
//! the joint box through the DH chain, eq. 2.4/2.5) as a typed result: bounds and the
//! voxel-occupancy volume. The same call serves `cargo xtask workspace`, `reproduce` and a
//! sweep variant; sampling is streamed (bounds and voxels), so memory does not grow with N.

use biped_kin::{Chain, Workspace, WorkspaceConfig, sample_workspace, workspace::default_voxel};
use biped_model::Robot;
use serde::{Deserialize, Serialize};

use crate::error::ScenarioError;

/// What to sample.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WorkspaceRequest {
    /// Number of samples N (report: 30 000).
    #[serde(default = "default_samples")]
    pub samples: usize,
    /// Seed of the ChaCha8 streams.
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// Voxel edge of the volume estimate, m (default: reach / 40).
    #[serde(default)]
    pub voxel_m: Option<f64>,
}

fn default_samples() -> usize {
    30_000
}
fn default_seed() -> u64 {
    1
}

impl Default for WorkspaceRequest {
    fn default() -> Self {
        WorkspaceRequest {
            samples: default_samples(),
            seed: default_seed(),
            voxel_m: None,
        }
    }
}

/// The workspace of a chain.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WorkspaceSummary {
    /// Chain name.
    pub chain: String,
    /// Length unit of the chain (`m` for a robot's leg).
    pub unit: String,
    /// Samples drawn.
    pub samples: usize,
    /// Seed.
    pub seed: u64,
    /// Lower bounds x, y, z (chain unit).
    pub min: [f64; 3],
    /// Upper bounds x, y, z (chain unit).
    pub max: [f64; 3],
    /// Voxel edge (chain unit).
    pub voxel: f64,
    /// Voxels holding a sample.
    pub occupied_voxels: usize,
    /// Occupied volume (chain unit³).
    pub volume: f64,
}

impl WorkspaceSummary {
    /// The summary of a sampled workspace.
    pub fn new(ws: &Workspace, chain: &Chain) -> Self {
        WorkspaceSummary {
            chain: chain.name.clone(),
            unit: chain.unit.as_str().to_string(),
            samples: ws.samples,
            seed: ws.seed,
            min: ws.min,
            max: ws.max,
            voxel: ws.voxel,
            occupied_voxels: ws.occupied_voxels,
            volume: ws.volume,
        }
    }
}

/// Samples `chain` (`keep_points`: keep the first points for figures).
pub fn workspace_of_chain(
    chain: &Chain,
    req: &WorkspaceRequest,
    keep_points: bool,
) -> Result<Workspace, ScenarioError> {
    if req.samples == 0 {
        return Err(ScenarioError::spec(
            "workspace",
            "samples",
            "must be at least 1",
        ));
    }
    let voxel = match req.voxel_m {
        Some(v) if v.is_finite() && v > 0.0 => v,
        Some(v) => {
            return Err(ScenarioError::spec(
                "workspace",
                "voxel_m",
                format!("must be a positive length, got {v}"),
            ));
        }
        None => default_voxel(chain),
    };
    let cfg = WorkspaceConfig {
        samples: req.samples,
        seed: req.seed,
        voxel,
        keep_points,
    };
    Ok(sample_workspace(chain, &cfg)?)
}

/// The workspace of `robot`'s leg chain.
pub fn workspace_of(
    robot: &Robot,
    req: &WorkspaceRequest,
) -> Result<WorkspaceSummary, ScenarioError> {
    let chain = Chain::new(&robot.leg_chain);
    let ws = workspace_of_chain(&chain, req, false)?;
    Ok(WorkspaceSummary::new(&ws, &chain))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_lie_within_the_reach() -> Result<(), ScenarioError> {
        // Closed form: no end point is farther from the hip than |d1| + thigh + shank.
        let robot = Robot::default_robot()?;
        let s = workspace_of(
            &robot,
            &WorkspaceRequest {
                samples: 2000,
                ..Default::default()
            },
        )?;
        let reach = robot.hip_half_width_m + robot.leg_length_m();
        for k in 0..3 {
            assert!(s.min[k] >= -reach - 1e-12 && s.max[k] <= reach + 1e-12);
            assert!(s.max[k] > s.min[k]);
        }
        assert!(s.volume > 0.0);
        Ok(())
    }

    #[test]
    fn zero_samples_is_an_error() -> Result<(), ScenarioError> {
        let robot = Robot::default_robot()?;
        let e = workspace_of(
            &robot,
            &WorkspaceRequest {
                samples: 0,
                ..Default::default()
            },
        );
        assert!(matches!(e, Err(ScenarioError::Spec { .. })));
        Ok(())
    }
}
