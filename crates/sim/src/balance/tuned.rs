//! A tuned-parameter file (`fixtures/walk/balanced*.json`, written by `walk --mode balanced
//! --tune --out DIR`): the 30 parameters of [`crate::balance::params`] with what the
//! controller needs to replay them — the planned stride they track (a `stride_plan.json`
//! beside the file, module [`crate::stride`]), the share of planned forces in the computed
//! torque, the whole-body QP's settings (module [`crate::balance::wbc`]) and the swing fade
//! of the reshaping (module [`crate::balance::shape`]), and the torque limits it was tuned
//! within (a set tuned at its limits is a controller for those motors: the QP set tuned at
//! ±100 N·m falls with ±150, docs/walking-notebook.md item 20). Shared by the CLI and the Python
//! package, so that both replay a set the same way.
//!
//! Torque limits on replay: the caller's explicit choice (`walk --torque-limit-nm`), else
//! the robot file's `torque_limits_nm` (the hardware), else the file's own, else ±100 N·m.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::balance::control::Walker;
use crate::balance::params::{BalanceParams, BalanceSettings};
use crate::balance::setup::{GroundChoice, balanced_walker, plan_check_level, plan_fits};
use crate::balance::shape::SwingFade;
use crate::balance::wbc::WbcSettings;
use crate::error::SimError;
use crate::stride::{PlanFile, StridePlan};

/// A tuned-parameter file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TunedFile {
    /// Robot the parameters were tuned for.
    pub robot: String,
    /// Ground they were tuned on.
    pub ground: String,
    /// How they were obtained (command, budget, seed).
    pub obtained: String,
    /// The parameters.
    pub params: BalanceParams,
    /// The planned stride they track (a `stride_plan.json` beside this file), if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plan: Option<String>,
    /// With a plan: the share of the planned sphere forces in the computed torque.
    #[serde(default)]
    pub planned_force_share: f64,
    /// The whole-body QP's settings, if the parameters were tuned with it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub whole_body_qp: Option<WbcSettings>,
    /// Which joint kinds' reshaping fades out over the swing (absent: none).
    #[serde(default, skip_serializing_if = "SwingFade::is_none")]
    pub shape_swing_fade: SwingFade,
    /// The torque limits the parameters were tuned within, N·m (hip, knee, ankle right,
    /// then left; absent: the report's ±100 N·m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub torque_limit_nm: Option<[f64; 6]>,
    /// The torque-rate bound the parameters were tuned with, N·m per ms
    /// (`BalanceSettings::torque_rate_nm_per_ms`; absent: none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub torque_rate_nm_per_ms: Option<f64>,
    /// The step-timing adaptation the parameters were tuned with (absent: none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub step_timing: Option<crate::balance::params::StepTiming>,
    /// The unloaded-stance rule the parameters were tuned with (absent: none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub flight: Option<crate::balance::flight::Flight>,
    /// The recipe that wrote the file (`walk --tune --recipe`), if one did.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub recipe: Option<RecipeStamp>,
}

/// What a tuned file says of the recipe that made it (issue 22's regenerable tuning).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecipeStamp {
    /// The recipe's name.
    pub recipe: String,
    /// FNV-1a 64 of the recipe file's bytes (hex).
    pub fnv1a: String,
    /// The stage that wrote the file.
    pub stage: String,
    /// The commit of the code that ran it (`git rev-parse HEAD`; `unknown` outside a checkout).
    pub commit: String,
}

fn bad(origin: &str, message: String) -> SimError {
    SimError::BadSetting {
        field: origin.to_string(),
        message,
    }
}

/// Parses a tuned file's text; `origin` (the path) names it in errors, with the line and
/// column of a JSON error; the parameters are validated.
pub fn parse_tuned(text: &str, origin: &str) -> Result<TunedFile, SimError> {
    let f: TunedFile = serde_json::from_str(text).map_err(|e| {
        bad(
            origin,
            format!("line {}, column {}: {e}", e.line(), e.column()),
        )
    })?;
    f.params
        .validate()
        .map_err(|e| bad(origin, e.to_string()))?;
    if let Some(st) = &f.step_timing {
        st.validate("step_timing")
            .map_err(|e| bad(origin, e.to_string()))?;
    }
    if let Some(fl) = &f.flight {
        fl.validate("flight")
            .map_err(|e| bad(origin, e.to_string()))?;
    }
    if let Some(r) = f.torque_rate_nm_per_ms
        && !(r.is_finite() && r > 0.0 && r <= 1e4)
    {
        return Err(bad(
            origin,
            format!("torque_rate_nm_per_ms: must be a rate in (0, 10000] N·m per ms, got {r}"),
        ));
    }
    if let Some(l) = &f.torque_limit_nm {
        crate::pd::validate_torque_limits(l).map_err(|e| bad(origin, e.to_string()))?;
    }
    Ok(f)
}

/// Reads and parses a tuned file ([`parse_tuned`]).
pub fn read_tuned(path: &Path) -> Result<TunedFile, SimError> {
    let origin = path.display().to_string();
    let text =
        biped_model::read_text(path).map_err(|e| bad(&origin, format!("cannot read: {e}")))?;
    parse_tuned(&text, &origin)
}

/// Reads a planned stride (`stride_plan.json`).
pub fn read_plan_file(path: &Path) -> Result<StridePlan, SimError> {
    let origin = path.display().to_string();
    let text =
        biped_model::read_text(path).map_err(|e| bad(&origin, format!("cannot read: {e}")))?;
    let f: PlanFile = serde_json::from_str(&text).map_err(|e| {
        bad(
            &origin,
            format!("line {}, column {}: {e}", e.line(), e.column()),
        )
    })?;
    StridePlan::from_file(&f).map_err(|e| bad(&origin, e.to_string()))
}

impl TunedFile {
    /// The settings a walk of this file runs with on `robot`, over `base`: the file's
    /// planned-force share, QP settings and swing fade; its torque-rate bound and step
    /// timing, else `base`'s; its torque limits where the robot file has none (else
    /// `base`'s, e.g. [`BalanceSettings::for_robot`]'s). The one place this precedence lives
    /// (the CLI's request builder, [`tuned_walker`] and the tests read it here).
    pub fn settings_over(
        &self,
        base: BalanceSettings,
        robot: &biped_model::Robot,
    ) -> BalanceSettings {
        let mut settings = BalanceSettings {
            planned_force_share: self.planned_force_share,
            whole_body_qp: self.whole_body_qp,
            shape_swing_fade: self.shape_swing_fade,
            torque_rate_nm_per_ms: self.torque_rate_nm_per_ms.or(base.torque_rate_nm_per_ms),
            step_timing: self.step_timing.or(base.step_timing),
            flight: self.flight.or(base.flight),
            ..base
        };
        if let (None, Some(l)) = (&robot.torque_limits_nm, self.torque_limit_nm) {
            settings.torque_limit_nm = l;
        }
        settings
    }
}

/// The walker that replays `file` (read from `dir`, where its plan lies) on `robot`: its
/// parameters, planned-force share, QP settings and swing fade over `base`, tracking its
/// plan. The torque limits: the robot file's where it has them (`base` carries them, e.g.
/// [`BalanceSettings::for_robot`]), else the file's, else `base`'s. A plan made for another
/// robot (it would need a force on this robot's trunk, [`plan_fits`]) is refused with what
/// to do: plan this robot's stride first.
pub fn tuned_walker(
    robot: &biped_model::Robot,
    ground: GroundChoice,
    slope_rad: f64,
    file: &TunedFile,
    dir: &Path,
    base: BalanceSettings,
) -> Result<Walker, SimError> {
    let settings = file.settings_over(base, robot);
    let walker = balanced_walker(robot, ground, slope_rad, file.params, settings)?;
    let Some(rel) = &file.plan else {
        return Ok(walker);
    };
    let path = dir.join(rel);
    let plan = read_plan_file(&path)?;
    if !plan_fits(&walker, &plan) {
        let c = plan_check_level(&walker, &plan);
        return Err(bad(
            &path.display().to_string(),
            format!(
                "planned for another robot: it would need {:.0} N / {:.0} N / {:.1} N·m RMS on \
                 this robot's trunk; plan this robot's stride first (`cargo xtask walk --mode \
                 balanced --robot ROBOT --params FILE --tune --out DIR` re-plans it and \
                 writes a set that tracks it)",
                c.base_residual_rms[0], c.base_residual_rms[1], c.base_residual_rms[2]
            ),
        ));
    }
    walker.with_plan(plan)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fixture(name: &str) -> std::path::PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../fixtures/walk")
            .join(name)
    }

    /// The committed QP set replayed on `robot` (rubber ground, default settings) on a
    /// ground inclined by `slope_deg`.
    fn qp_set_on_slope(robot: &biped_model::Robot, slope_deg: f64) -> Result<Walker, SimError> {
        let f = read_tuned(&fixture("balanced_qp.json")).expect("file");
        let base = BalanceSettings::default();
        let slope = slope_deg.to_radians();
        tuned_walker(
            robot,
            GroundChoice::RubberSole,
            slope,
            &f,
            &fixture(""),
            base,
        )
    }

    fn qp_set_on(robot: &biped_model::Robot) -> Result<Walker, SimError> {
        qp_set_on_slope(robot, 0.0)
    }

    #[test]
    fn the_plan_fits_its_robot_on_a_slope_too() {
        // A plan belongs to the robot, not to the ground's slope: read along a 2° slope's
        // normal its level-ground forces would leave ≈ m g sin 2° ≈ 20 N on the trunk (the
        // check once measured 25 N / 3 N / 16.1 N·m and re-planned), so the check is made on
        // level ground and the QP set walks the slope on its own plan, as the robustness
        // cases do.
        let robot = biped_model::Robot::default_robot().expect("robot");
        for slope in [-2.0, 2.0, 5.0] {
            let w = qp_set_on_slope(&robot, slope).expect("fits on a slope");
            let plan = w.plan().expect("plan");
            let c = plan_check_level(&w, plan);
            assert!(
                c.base_residual_rms[0] <= 1.0,
                "{slope}: {:?}",
                c.base_residual_rms
            );
        }
    }

    #[test]
    fn the_committed_qp_set_replays_with_its_plan_qp_and_fade() {
        // fixtures/walk/balanced_qp.json names stride_plan.json, carries the QP's settings
        // and fades the knees' and ankles' reshaping (docs/walking-notebook.md items 18–19).
        let robot = biped_model::Robot::default_robot().expect("robot");
        let w = qp_set_on(&robot).expect("walker");
        assert!(w.plan().is_some());
        assert!(w.settings.whole_body_qp.is_some());
        assert!(w.settings.shape_swing_fade.knee && w.settings.shape_swing_fade.ankle);
        assert!(!w.settings.shape_swing_fade.hip);
    }

    #[test]
    fn bad_files_name_the_file_and_the_place() {
        let e = parse_tuned("{\"robot\": 1}", "x.json").expect_err("bad");
        let m = e.to_string();
        assert!(m.starts_with("x.json: line 1, column"), "{m}");
        let text = std::fs::read_to_string(fixture("balanced_qp.json")).expect("fixture");
        let typo = text.replace("\"shape_swing_fade\"", "\"shape_swing_fad\"");
        let m = parse_tuned(&typo, "y.json").expect_err("typo").to_string();
        assert!(m.contains("shape_swing_fad"), "{m}");
        let e = read_tuned(Path::new("/nonexistent/set.json")).expect_err("missing");
        assert!(e.to_string().contains("cannot read"), "{e}");
    }

    #[test]
    fn a_plan_for_another_robot_is_refused_with_what_to_do() {
        // The default robot's plan on a robot with a 10 % heavier trunk needs tens of newtons
        // on its trunk (docs/walking-notebook.md item 17: 5 N / 44 N / 2.7 N·m RMS), over the 1 N of
        // plan_fits.
        let mut robot = biped_model::Robot::default_robot().expect("robot");
        let dm = 0.1 * robot.segments.trunk.mass_kg;
        robot.segments.trunk.mass_kg += dm;
        robot.total_mass_kg += dm;
        let e = qp_set_on(&robot).expect_err("another robot");
        assert!(
            e.to_string().contains("plan this robot's stride first"),
            "{e}"
        );
    }

    #[test]
    fn the_limits_a_set_was_tuned_within_replay_unless_the_robot_has_its_own() {
        let text = std::fs::read_to_string(fixture("balanced_qp.json")).expect("fixture");
        let mut v: serde_json::Value = serde_json::from_str(&text).expect("json");
        v["torque_limit_nm"] = serde_json::json!([120.0, 110.0, 90.0, 120.0, 110.0, 90.0]);
        let f = parse_tuned(&v.to_string(), "set.json").expect("limits");
        let limits = |robot: &biped_model::Robot| {
            let base = BalanceSettings::for_robot(robot);
            let dir = fixture("");
            tuned_walker(robot, GroundChoice::RubberSole, 0.0, &f, &dir, base)
                .expect("walker")
                .settings
                .torque_limit_nm
        };
        let mut robot = biped_model::Robot::default_robot().expect("robot");
        assert_eq!(limits(&robot), [120.0, 110.0, 90.0, 120.0, 110.0, 90.0]);
        // The robot file's limits are the hardware's: they win.
        robot.torque_limits_nm = Some(biped_model::TorqueLimits {
            hip_nm: 100.0,
            knee_nm: 100.0,
            ankle_nm: 80.0,
        });
        assert_eq!(limits(&robot), [100.0, 100.0, 80.0, 100.0, 100.0, 80.0]);
        // A non-physical limit in the file is refused, naming the file.
        v["torque_limit_nm"] = serde_json::json!([120.0, -1.0, 90.0, 120.0, 110.0, 90.0]);
        let e = parse_tuned(&v.to_string(), "set.json").expect_err("negative");
        assert!(e.to_string().contains("set.json"), "{e}");
    }

    /// The precedence of [`TunedFile::settings_over`], case by case: the file's rate and
    /// timing over the base's, the base's where the file has none; the file's limits only
    /// where the robot file has none.
    #[test]
    fn a_files_settings_take_precedence_as_documented() {
        let mut f = parse_tuned(crate::balance::summary::BALANCED_JSON, "balanced.json")
            .expect("committed set");
        let robot = biped_model::Robot::default_robot().expect("robot");
        let base = BalanceSettings {
            torque_rate_nm_per_ms: Some(50.0),
            torque_limit_nm: [90.0; 6],
            ..BalanceSettings::default()
        };
        f.torque_limit_nm = Some([110.0; 6]);
        let s = f.settings_over(base, &robot);
        assert_eq!(s.torque_rate_nm_per_ms, Some(20.0), "the file's bound");
        assert_eq!(
            s.torque_limit_nm, [110.0; 6],
            "the robot has none: the file's"
        );
        f.torque_rate_nm_per_ms = None;
        assert_eq!(
            f.settings_over(base, &robot).torque_rate_nm_per_ms,
            Some(50.0),
            "no bound in the file: the base's"
        );
        let mut limited = robot.clone();
        limited.torque_limits_nm = Some(robot.torque_limits_or_report());
        assert_eq!(
            f.settings_over(base, &limited).torque_limit_nm,
            [90.0; 6],
            "the robot file's own limits (carried by the base) win"
        );
    }
}
