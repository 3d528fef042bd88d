//! `exodyn grf TRIAL.c3d -o grf.mot`: force plates → OpenSim external loads (MOT).
//! The loads are `exodyn_pipeline::grf`; this file parses, calls, writes and prints.

use exodyn_pipeline::grf::{Grf, GrfOptions, grf};
use exodyn_report::write_atomic;
use std::path::PathBuf;

/// Arguments of `exodyn grf`.
#[derive(clap::Args)]
pub struct Args {
    /// The C3D trial with FORCE_PLATFORM parameters.
    pub trial: PathBuf,
    /// Output MOT file (OpenSim external loads).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Vertical force threshold, N: below it COP and free moment are undefined and the row's
    /// loads for that plate are written as 0.
    #[arg(long, default_value_t = 20.0)]
    pub threshold: f64,
    /// Do not subtract the FORCE_PLATFORM:ZERO baseline.
    #[arg(long)]
    pub no_zero: bool,
    /// Overwrite the output if it exists.
    #[arg(long)]
    pub force: bool,
}

/// Runs `exodyn grf`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let r: Grf = grf(&GrfOptions {
        trial: args.trial.clone(),
        threshold: args.threshold,
        no_zero: args.no_zero,
    })?;
    write_atomic(&args.output, r.sto.as_bytes(), args.force)?;
    println!(
        "{}: {} plates, {} samples at {} Hz → {}",
        args.trial.display(),
        r.loads.len(),
        r.n,
        r.rate,
        args.output.display()
    );
    for (k, l) in r.loads.iter().enumerate() {
        let peak = r.peaks[k];
        println!(
            "  plate{} (type {}): peak |F| {peak:.1} N, {} samples above {} N, zero baseline {}",
            k + 1,
            l.plate_type,
            r.loaded[k],
            args.threshold,
            if l.zero_applied { "subtracted" } else { "not applied" }
        );
    }
    for w in &r.warnings {
        println!("  warning: {w}");
    }
    Ok(())
}
