//! The variant list (a pure function of the spec: grid, Sobol or LHS points mapped onto the
//! parameters' domains), shards (variant i belongs to shard i mod N) and the robot of one
//! variant.
//!
//! Coupled parameters (labelled simplifications, docs/sweeps.md): `thigh_length_m` and
//! `shank_length_m` set the segment length, the DH length of the leg chain (`hip_rotation.d`,
//! `ankle_abduction.a`, as `biped_sizing::human` builds it), scale the segment's COM by the
//! length ratio r and its inertias by r² (same mass, same shape), and change `height_m` by
//! the length difference (the gait scaling λ = H_human/H_robot follows). A pointer edit of a
//! segment mass updates `total_mass_kg` to the new segment sum.

use biped_model::Robot;
use serde_json::Value;

use crate::error::ScenarioError;
use crate::json_num as number;
use crate::sizing::SizingRequest;
use crate::sweep::design::{SobolPoints, grid_count, grid_point, latin_hypercube};
use crate::sweep::spec::{DesignSpec, Domain, Param, Sweep, Target};

/// One variant: its index in the design and one value per parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct Variant {
    /// Index in the full variant list.
    pub index: usize,
    /// Values in the parameters' order (numbers, or strings for motors).
    pub values: Vec<Value>,
}

/// A shard: `index` of `count` (0-based, as SLURM array and Kubernetes indices).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// This shard, 0 ≤ index < count.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl Shard {
    /// The whole sweep.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// Parses `I/N`.
    pub fn parse(s: &str) -> Result<Shard, ScenarioError> {
        let bad = || {
            ScenarioError::spec(
                "--shard",
                s,
                "expected I/N with 0 ≤ I < N (0-based, e.g. $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT)",
            )
        };
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let (i, n) = (
            i.trim().parse::<usize>().map_err(|_| bad())?,
            n.trim().parse::<usize>().map_err(|_| bad())?,
        );
        if n == 0 || i >= n || n > 1_000_000 {
            return Err(bad());
        }
        Ok(Shard { index: i, count: n })
    }

    /// Whether variant `i` belongs to this shard.
    pub fn holds(&self, i: usize) -> bool {
        i % self.count == self.index
    }
}

fn level(d: &Domain, k: usize) -> Value {
    match d {
        Domain::Range { min, max, levels } => {
            let t = if *levels > 1 {
                k as f64 / (*levels - 1) as f64
            } else {
                0.0
            };
            number(if k + 1 == *levels {
                *max
            } else {
                min + t * (max - min)
            })
        }
        Domain::Numbers(v) => number(v[k]),
        Domain::Names(v) => Value::String(v[k].clone()),
    }
}

fn at_unit(d: &Domain, u: f64) -> Value {
    let pick = |n: usize| ((u * n as f64) as usize).min(n - 1);
    match d {
        Domain::Range { min, max, .. } => number(min + u * (max - min)),
        Domain::Numbers(v) => number(v[pick(v.len())]),
        Domain::Names(v) => Value::String(v[pick(v.len())].clone()),
    }
}

/// Every variant of the sweep, in index order.
pub fn variants(sw: &Sweep) -> Vec<Variant> {
    variant_iter(sw).collect()
}

/// Number of variants of the sweep (what [`variants`] would return, without building them).
pub fn variant_count(sw: &Sweep) -> usize {
    match &sw.spec.design {
        DesignSpec::Grid => grid_count(&levels(sw)).unwrap_or(0),
        DesignSpec::Sobol { count, .. } | DesignSpec::Lhs { count, .. } => *count,
    }
}

fn levels(sw: &Sweep) -> Vec<usize> {
    sw.params.iter().map(|p| p.domain.levels()).collect()
}

/// The variants one at a time, in index order: a grid point from its index, a Sobol point
/// from the Gray-code state; only a Latin hypercube is drawn whole (its strata are
/// permutations), as n × d numbers. A shard of 10⁶ variants holds no list of them.
pub struct Variants<'a> {
    sw: &'a Sweep,
    points: Points,
    next: usize,
    count: usize,
}

enum Points {
    Grid(Vec<usize>),
    Sobol(SobolPoints),
    Lhs(Vec<Vec<f64>>),
}

/// The variants of `sw` as an iterator ([`Variants`]).
pub fn variant_iter(sw: &Sweep) -> Variants<'_> {
    let d = sw.params.len();
    let points = match &sw.spec.design {
        DesignSpec::Grid => Points::Grid(levels(sw)),
        DesignSpec::Sobol { count, seed } => {
            Points::Sobol(SobolPoints::new(d, *count, Some(*seed)))
        }
        DesignSpec::Lhs { count, seed } => Points::Lhs(latin_hypercube(d, *count, *seed)),
    };
    Variants {
        sw,
        points,
        next: 0,
        count: variant_count(sw),
    }
}

impl Iterator for Variants<'_> {
    type Item = Variant;

    fn next(&mut self) -> Option<Variant> {
        let index = self.next;
        if index >= self.count {
            return None;
        }
        self.next += 1;
        let params = &self.sw.params;
        let values = match &mut self.points {
            Points::Grid(levels) => grid_point(levels, index)
                .iter()
                .zip(params)
                .map(|(&k, p)| level(&p.domain, k))
                .collect(),
            Points::Sobol(s) => units(&s.next()?, params),
            Points::Lhs(all) => units(all.get(index)?, params),
        };
        Some(Variant { index, values })
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        let left = self.count.saturating_sub(self.next);
        (left, Some(left))
    }
}

fn units(u: &[f64], params: &[Param]) -> Vec<Value> {
    u.iter()
        .zip(params)
        .map(|(&x, p)| at_unit(&p.domain, x))
        .collect()
}

/// Stable id of variant `i` (`v000042`).
pub fn variant_id(i: usize) -> String {
    format!("v{i:06}")
}

/// What a variant changes outside the robot.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Overrides {
    /// Gait speed factor for the sizing.
    pub speed_factor: Option<f64>,
    /// Motor checked by the sizing.
    pub motor: Option<String>,
}

impl Overrides {
    /// The sizing request with these overrides.
    pub fn sizing(&self, base: &SizingRequest) -> SizingRequest {
        let mut r = base.clone();
        if let Some(s) = self.speed_factor {
            r.speed_factor = s;
        }
        if self.motor.is_some() {
            r.motor.clone_from(&self.motor);
        }
        r
    }
}

/// The robot (validated) and overrides of a variant.
pub fn variant_robot(sw: &Sweep, v: &Variant) -> Result<(Robot, Overrides), ScenarioError> {
    let mut json = sw.robot_json.clone();
    let mut ov = Overrides::default();
    let mut lengths = Vec::new();
    let mut mass_edit = false;
    for (p, val) in sw.params.iter().zip(&v.values) {
        match &p.target {
            Target::Pointer(ptr) => {
                let slot = json
                    .pointer_mut(ptr)
                    .ok_or_else(|| ScenarioError::spec(&sw.origin, &p.column, "no such field"))?;
                *slot = val.clone();
                mass_edit |= ptr.ends_with("/mass_kg");
            }
            Target::GaitSpeed => ov.speed_factor = val.as_f64(),
            Target::Motor => ov.motor = val.as_str().map(str::to_string),
            t => lengths.push((t.clone(), val.as_f64().unwrap_or(f64::NAN))),
        }
    }
    let mut robot: Robot = serde_json::from_value(json)
        .map_err(|e| ScenarioError::spec(&sw.origin, "robot", e.to_string()))?;
    for (t, l) in lengths {
        set_length(&mut robot, &t, l)?;
    }
    if mass_edit {
        robot.total_mass_kg = robot.segment_mass_sum();
    }
    robot.validate()?;
    Ok((robot, ov))
}

/// Sets the thigh or shank length with the coupled changes of the module header.
pub fn set_length(robot: &mut Robot, t: &Target, l: f64) -> Result<(), ScenarioError> {
    let (seg, joint) = match t {
        Target::ThighLength => (&mut robot.segments.thigh, "hip_rotation"),
        _ => (&mut robot.segments.shank, "ankle_abduction"),
    };
    let old = seg.length_m.unwrap_or(f64::NAN);
    let r = l / old;
    if !(r.is_finite() && r > 0.0) {
        return Err(ScenarioError::spec(
            "robot",
            joint,
            format!("cannot scale a segment of length {old} m to {l} m"),
        ));
    }
    seg.length_m = Some(l);
    seg.com_m = [seg.com_m[0] * r, seg.com_m[1] * r];
    seg.inertia_kgm2 *= r * r;
    if let Some(i) = seg.inertia_3d_kgm2.as_mut() {
        i.iter_mut().for_each(|x| *x *= r * r);
    }
    robot.height_m += l - old;
    let unit = robot.leg_chain.length_unit.to_metres();
    let j = robot.leg_chain.joints.iter_mut().find(|j| j.name == joint).ok_or_else(|| {
        ScenarioError::spec("robot", "leg_chain", format!("has no joint {joint:?} carrying the segment length; vary the chain's fields by JSON pointer instead"))
    })?;
    if joint == "hip_rotation" {
        j.d = l / unit;
    } else {
        j.a = -l / unit;
    }
    Ok(())
}
