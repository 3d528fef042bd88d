//! `exodyn`: motion capture to assistive-device requirements and designs.
//!
//! One file per subcommand under `commands/`. Exit codes (CONVENTIONS.md): 0 success,
//! 1 the input data or model was rejected, 2 usage error.

mod commands;
mod exit;

use clap::{Parser, Subcommand};

/// exodyn: motion capture → joint kinematics and kinetics → assistive-device requirements and designs.
#[derive(Parser)]
#[command(name = "exodyn", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run each capability on built-in data and print a summary.
    Demo(commands::demo::Args),
    /// Inspect a model: `exodyn model show FILE`.
    Model(commands::model::Args),
    /// Gait events, cycles and spatio-temporal parameters of a trial.
    Gait(commands::gait::Args),
    /// End-to-end gait analysis: events, spatio-temporal, sagittal angles, moments, powers, cycles.
    Analyze(commands::analyze::Args),
    /// Least-squares inverse kinematics of a marker trial over a model preset.
    Ik(commands::ik::Args),
    /// Inverse dynamics on coordinates: OpenSim .osim + ExternalLoads (OpenSim's ID tool, faster) or a preset + GRF.
    Id(commands::id::Args),
    /// Rigid-body dynamics on a CSV of states: rnea, crba, aba, bias, fk, energy.
    Dyn(commands::r#dyn::Args),
    /// Time RNEA, CRBA and ABA on the sample models (median ns per call).
    Bench(commands::bench::Args),
}

fn main() {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Demo(a) => commands::demo::run(a),
        Command::Model(a) => commands::model::run(a),
        Command::Gait(a) => commands::gait::run(a),
        Command::Analyze(a) => commands::analyze::run(a),
        Command::Ik(a) => commands::ik::run(a),
        Command::Id(a) => commands::id::run(a),
        Command::Dyn(a) => commands::r#dyn::run(a),
        Command::Bench(a) => commands::bench::run(a),
    };
    std::process::exit(exit::code(result));
}
