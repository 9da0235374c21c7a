//! Building a balanced walker for any robot description: the plant (planar dynamics of
//! report ch. 3, semi-implicit Euler at 0.1 ms), the ground, and the human reference scaled
//! to the robot's height and mass (report §1.3, keep cadence).
//!
//! **The free walk's default ground** ([`GroundChoice::RubberSole`]): a Hertz sphere of the
//! robot's sole rubber on rigid ground (Johnson, *Contact Mechanics*, 1985, §4.2:
//! F = (4/3) E* √R δ^{3/2}, E* = E/(1 − ν²)), with a Shore-A 80 sole, E = 9.35 MPa from
//! Gent's hardness relation E[MPa] = 0.0981 (56 + 7.62336 S) / (0.137505 (254 − 2.54 S))
//! (Gent 1958, *Trans. IRI* 34:46) and ν = 0.5 (rubber): k = 2.89e6 N/m^1.5. A
//! 2.2-body-weight push-off (1295 N) on one 30 mm sphere then sinks (F/k)^{2/3} = 5.9 mm,
//! below a third of the radius; the report-era ground (SCONE's E = 2e6 N/m², k =
//! 1.63e5 N/m^1.5) sinks 39 mm, deeper than the sphere. Damping and friction stay SCONE's
//! (c = 1 s/m, μ 0.9/0.8/0.6, vt = 0.1 m/s).

use biped_contact::{ContactModel, ContactParams, Ground};
use biped_dyn::{Method, Model};
use biped_gait::{ReferenceTrajectory, Scaling, TimeScaling};
use biped_model::Robot;

use crate::balance::control::Walker;
use crate::balance::params::{BalanceParams, BalanceSettings};
use crate::error::SimError;
use crate::plant::{Mode, Plant, PlantConfig};
use crate::target::Target;

/// Shore-A hardness of the default sole.
pub const SOLE_SHORE_A: f64 = 80.0;

/// Young's modulus (Pa) of a rubber of Shore-A hardness `s` (Gent 1958).
pub fn gent_modulus_pa(s: f64) -> f64 {
    1e6 * 0.0981 * (56.0 + 7.62336 * s) / (0.137505 * (254.0 - 2.54 * s))
}

/// Hertz stiffness k = (4/3) E/(1 − ν²) √R of a sphere of modulus `e_pa` and Poisson ratio
/// `nu` on a rigid plane, N/m^1.5.
pub fn hertz_stiffness(e_pa: f64, nu: f64, radius_m: f64) -> f64 {
    4.0 / 3.0 * e_pa / (1.0 - nu * nu) * radius_m.sqrt()
}

/// Which ground the walk is on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GroundChoice {
    /// Shore-A 80 rubber spheres on rigid ground (the free walk's default).
    RubberSole,
    /// SCONE H0918M (E = 2e6 N/m²; the report-era default of `walk`).
    Scone,
    /// A given stiffness, N/m^1.5 (damping and friction as SCONE).
    Stiffness(f64),
}

impl GroundChoice {
    /// Name for outputs.
    pub fn name(&self) -> String {
        match self {
            GroundChoice::RubberSole => "rubber-sole".into(),
            GroundChoice::Scone => "scone".into(),
            GroundChoice::Stiffness(k) => format!("k={k:.4e}"),
        }
    }

    /// The contact parameters for spheres of radius `radius_m`.
    pub fn params(&self, radius_m: f64) -> Result<ContactParams, SimError> {
        let scone = ContactParams::scone_h0918m();
        let k = match self {
            GroundChoice::Scone => return Ok(scone),
            GroundChoice::RubberSole => {
                hertz_stiffness(gent_modulus_pa(SOLE_SHORE_A), 0.5, radius_m)
            }
            GroundChoice::Stiffness(k) => *k,
        };
        ContactParams::new(
            k,
            scone.dissipation_s_per_m,
            scone.mu_static,
            scone.mu_dynamic,
            scone.mu_viscous_s_per_m,
            scone.transition_speed_mps,
        )
        .map_err(|e| SimError::Contact(e.to_string()))
    }
}

impl GroundChoice {
    /// The Hunt–Crossley numbers of this ground for spheres of `radius_m`, as the MJCF
    /// exporter takes them (`biped_dyn::mjcf`; the CLI's `export-mjcf` and Python's
    /// `Robot.mjcf()` alike).
    pub fn mjcf_ground(&self, radius_m: f64) -> Result<biped_dyn::MjcfGround, SimError> {
        let p = self.params(radius_m)?;
        Ok(biped_dyn::MjcfGround {
            name: self.name(),
            stiffness_n_per_m1_5: p.stiffness_n_per_m1_5,
            dissipation_s_per_m: p.dissipation_s_per_m,
            mu_dynamic: p.mu_dynamic,
        })
    }
}

/// The plant of a free walk of `robot` on `ground` inclined by `slope_rad`.
pub fn balanced_plant(
    robot: &Robot,
    ground: GroundChoice,
    slope_rad: f64,
) -> Result<Plant, SimError> {
    let model = Model::new(robot)?;
    let params = ground.params(model.sphere_radius_m)?;
    let plane = Ground::new(0.0, slope_rad).map_err(|e| SimError::Contact(e.to_string()))?;
    let contact =
        ContactModel::new(&model, params, plane).map_err(|e| SimError::Contact(e.to_string()))?;
    let scaling = Scaling::to_robot(robot, TimeScaling::KeepCadence);
    let reference = ReferenceTrajectory::embedded(scaling)?;
    let target = Target::new(&model, reference, 0.0)?;
    let mut config = PlantConfig::report(Mode::Balanced);
    config.method = Method::SemiImplicitEuler;
    Plant::new(model, contact, target, config)
}

/// A walker for `robot` with `params` and the default settings (torque limits from the
/// caller).
pub fn balanced_walker(
    robot: &Robot,
    ground: GroundChoice,
    slope_rad: f64,
    params: BalanceParams,
    settings: BalanceSettings,
) -> Result<Walker, SimError> {
    let mut w = Walker::new(balanced_plant(robot, ground, slope_rad)?, params, settings)?;
    w.joint_ranges = crate::balance::joint_stops::leg_ranges(robot);
    Ok(w)
}

impl Walker {
    /// The same controller — parameters, settings and the tracked plan, if any — on another
    /// robot, ground or slope (a robustness case, a swarm scenario).
    pub fn on(
        &self,
        robot: &Robot,
        ground: GroundChoice,
        slope_rad: f64,
    ) -> Result<Walker, SimError> {
        let w = balanced_walker(robot, ground, slope_rad, self.params, self.settings)?;
        match self.plan() {
            Some(plan) => w.with_plan(plan.clone()),
            None => Ok(w),
        }
    }
}

/// `plan`'s consistency on `walker`'s robot, checked on level ground of the walker's
/// contact law: a plan is the robot's stride on the level (its sphere forces are normal
/// and tangential to a level floor), so the check must not depend on the slope the walker
/// stands on — on a ±2° slope the same forces, read along the slope's normal, would leave
/// m g sin 2° ≈ 20 N on the trunk of a robot the plan does fit.
pub fn plan_check_level(
    walker: &Walker,
    plan: &crate::stride::StridePlan,
) -> crate::stride::PlanCheck {
    let level = ContactModel {
        ground: Ground::flat(),
        ..walker.plant.contact
    };
    plan.check(&walker.plant.model, &level)
}

/// Whether `plan` is consistent for `walker`'s robot ([`plan_check_level`]): its trunk
/// force, recomputed on this robot's model, at most 1 N RMS (x, y) and 0.5 N·m (pitch). A
/// plan made for another robot needs tens of newtons.
pub fn plan_fits(walker: &Walker, plan: &crate::stride::StridePlan) -> bool {
    let c = plan_check_level(walker, plan);
    c.base_residual_rms[0].max(c.base_residual_rms[1]) <= 1.0 && c.base_residual_rms[2] <= 0.5
}
