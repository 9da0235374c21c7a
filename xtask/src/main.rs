//! `cargo xtask` — biped's command line.
//!
//! Every scenario is a module with an `Args` struct (parsed by clap), a `run` function for
//! its own subcommand and, where it belongs in the report, a `reproduce` function that adds
//! its rows, figures and JSON to [`report::Report`]. `reproduce` runs them all in the
//! report's order. Bad input exits with code 2 and one clear line; other failures exit 1.

#![recursion_limit = "256"]

mod cli;
mod dynamics;
mod fk;
mod fuzz;
mod gait;
mod make_fixtures;
mod mjcf;
mod plot;
mod pso_bench;
mod report;
mod reproduce;
mod sizing;
mod study;
mod sweep;
mod sweep_out;
mod walk;
mod walk_args;
mod walk_balanced;
mod walk_balanced_figures;
mod walk_balanced_report;
mod walk_figures;
mod walk_plan;
mod walk_plan_report;
mod walk_recipe;
mod workspace;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// biped: design tools for a planar/3-D bipedal humanoid (kinematics, dynamics, contact,
/// gait-tracking control with PSO, motor sizing) that reproduce its design report.
#[derive(Parser)]
#[command(name = "cargo xtask", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Run every reproduction scenario and write report.md, summary.json and figures.
    Reproduce(reproduce::Args),
    /// Forward kinematics of a DH chain (report eq. 2.4/2.5).
    Fk(fk::Args),
    /// Monte Carlo workspace of a DH chain or of the robot's leg (report eq. 2.6, Fig. 2.3).
    Workspace(workspace::Args),
    /// Planar dynamics at one state: D, C q̇, G and q̈ (report eq. 3.26).
    Dyn(dynamics::Args),
    /// Export the planar 9-DOF model as URDF (docs/model.md).
    ExportUrdf(dynamics::UrdfArgs),
    /// Export the planar model as MuJoCo MJCF: limits, floor, contacts, motors, standing keyframe, sensors (docs/mujoco.md).
    ExportMjcf(mjcf::Args),
    /// Gait events, stance/stride statistics, cycles and Fig. 4.2 plots of an OpenSim IK file.
    Gait(gait::Args),
    /// One PSO run on a benchmark function (report §4.1, eq. 4.2-4.3, Table 4.1 presets).
    PsoBench(pso_bench::Args),
    /// Derive fixtures/gait/* (mean stride, stance GRF) from ../shared/data.
    MakeFixtures(make_fixtures::Args),
    /// Motor sizing by inverse dynamics of gait data (report §1.3-1.4), checked against OpenSim.
    Sizing(sizing::Args),
    /// Fuzz every parser and command path with mutated real inputs (issue 13).
    Fuzz(fuzz::Args),
    /// Design sweep over robot variants: grid/Sobol/LHS, shards, resume, merge (docs/sweeps.md).
    Sweep(sweep::Args),
    /// Walk: the free robot on its own (default), or the report's PD + PSO experiment (--mode report|supported).
    Walk(Box<walk::Args>),
    /// Studies behind the docs' tables (not a user's walk): the swarm presets on the walking cost.
    Study(study::Args),
}

fn main() -> ExitCode {
    let parsed = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            // clap prints help/version on stdout with exit 0; usage errors exit 2.
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    let result = match parsed.cmd {
        Cmd::Reproduce(a) => reproduce::run(&a),
        Cmd::Fk(a) => fk::run(&a),
        Cmd::Workspace(a) => workspace::run(&a),
        Cmd::Dyn(a) => dynamics::run(&a),
        Cmd::ExportUrdf(a) => dynamics::run_export_urdf(&a),
        Cmd::ExportMjcf(a) => mjcf::run(&a),
        Cmd::Gait(a) => gait::run(&a),
        Cmd::PsoBench(a) => pso_bench::run(&a),
        Cmd::MakeFixtures(a) => make_fixtures::run(&a),
        Cmd::Sizing(a) => sizing::run(&a),
        Cmd::Walk(a) => walk::run(&a),
        Cmd::Study(a) => study::run(&a),
        Cmd::Fuzz(a) => fuzz::run(&a),
        Cmd::Sweep(a) => sweep::run(&a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => cli::report_error(&e),
    }
}
