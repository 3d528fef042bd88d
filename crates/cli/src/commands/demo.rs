//! `exodyn demo`: runs the main job of each capability on built-in data and prints a summary.
//! Each capability adds one part here (a function `fn(&Path) -> anyhow::Result<String>` that
//! writes its outputs into the folder and returns its summary lines).

use std::path::{Path, PathBuf};

/// Arguments of `exodyn demo`.
#[derive(clap::Args)]
pub struct Args {
    /// Folder for the demo's output files (created; existing files are overwritten).
    #[arg(short, long, default_value = "exodyn-demo")]
    pub output: PathBuf,
}

type Part = (&'static str, fn(&Path) -> anyhow::Result<String>);

/// The demo parts, in order.
const PARTS: &[Part] = &[
    ("dynamics", super::r#dyn::demo_part),
    ("gait", super::analyze::demo_part),
    ("opensim id", super::id::demo_part),
];

/// Runs every part; stops at the first failure.
pub fn run(args: Args) -> anyhow::Result<()> {
    std::fs::create_dir_all(&args.output)?;
    println!("exodyn {} demo; outputs in {}", env!("CARGO_PKG_VERSION"), args.output.display());
    for (name, part) in PARTS {
        println!("\n== {name} ==");
        println!("{}", part(&args.output)?);
    }
    Ok(())
}
