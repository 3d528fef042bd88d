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
    /// Inverse dynamics of an OpenSim model on a coordinates file (OpenSim's ID tool, faster).
    Id(commands::id::Args),
}

fn main() {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Demo(a) => commands::demo::run(a),
        Command::Model(a) => commands::model::run(a),
        Command::Id(a) => commands::id::run(a),
    };
    std::process::exit(exit::code(result));
}
