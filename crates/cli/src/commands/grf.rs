//! `exodyn grf TRIAL.c3d -o grf.mot`: force plates → OpenSim external loads (MOT).

use anyhow::Context;
use exodyn_mocap::c3d::read_c3d;
use exodyn_mocap::forceplate::{PlateOptions, all_plate_loads};
use exodyn_mocap::sto::{Table, write_sto};
use exodyn_report::{Provenance, write_atomic};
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
    if !(args.threshold.is_finite() && args.threshold >= 0.0) {
        return Err(crate::exit::UsageError(format!(
            "--threshold {} must be a non-negative number of newtons",
            args.threshold
        ))
        .into());
    }
    let f = read_c3d(&args.trial)?;
    let t = &f.trial;
    if t.force_plates.is_empty() {
        anyhow::bail!(
            "{} has no force plates of type 1–4 (FORCE_PLATFORM:USED is 0 or missing)",
            args.trial.display()
        );
    }
    let opts = PlateOptions { threshold_n: args.threshold, subtract_zero: !args.no_zero };
    let (loads, mut warnings) =
        all_plate_loads(t, &opts).with_context(|| format!("{}", args.trial.display()))?;
    warnings.extend(f.warnings.iter().cloned());
    let mut columns = Vec::new();
    for k in 1..=loads.len() {
        for q in ["force_vx", "force_vy", "force_vz", "force_px", "force_py", "force_pz"] {
            columns.push(format!("plate{k}_{q}"));
        }
        for q in ["torque_x", "torque_y", "torque_z"] {
            columns.push(format!("plate{k}_{q}"));
        }
    }
    let mut table = Table::new("ExternalLoads", columns, false);
    let n = loads.first().map_or(0, |l| l.force_n.len());
    let rate = loads.first().map_or(t.rate_hz, |l| l.rate_hz);
    let t0 = (t.first_frame.max(1) - 1) as f64 / t.rate_hz;
    let mut row = vec![0.0; loads.len() * 9];
    let mut loaded = vec![0usize; loads.len()];
    for s in 0..n {
        for (k, l) in loads.iter().enumerate() {
            let r = &mut row[k * 9..k * 9 + 9];
            let cop = l.cop_m[s];
            if cop[0].is_nan() {
                // Below the threshold: no contact, no load.
                r.fill(0.0);
                continue;
            }
            loaded[k] += 1;
            // PlateLoads give the ground reaction on the body (see exodyn_mocap::forceplate).
            r[0..3].copy_from_slice(&l.force_n[s]);
            r[3..6].copy_from_slice(&cop);
            r[6..9].copy_from_slice(&l.free_moment_nm[s]);
        }
        table.push_row(t0 + s as f64 / rate, &row)?;
    }
    let mut prov = Provenance::for_this_run()
        .unit("force", "N")
        .unit("point", "m")
        .unit("torque", "N m")
        .setting("threshold_N", args.threshold)
        .setting("zero_baseline", !args.no_zero)
        .setting("rate_Hz", rate)
        .convention(
            "lab frame of the C3D file; force = ground reaction on the body (upward when standing)",
        )
        .convention(
            "point = centre of pressure; torque = free moment about the COP along the plate normal",
        )
        .convention(
            "below the vertical-force threshold a plate's force, point and torque are written as 0",
        );
    prov.add_input(&args.trial).with_context(|| format!("cannot hash {}", args.trial.display()))?;
    let text = write_sto(&table, &prov.sto_lines())?;
    write_atomic(&args.output, text.as_bytes(), args.force)?;
    println!(
        "{}: {} plates, {n} samples at {rate} Hz → {}",
        args.trial.display(),
        loads.len(),
        args.output.display()
    );
    for (k, l) in loads.iter().enumerate() {
        let peak = l.force_n.iter().map(|f| f[0].hypot(f[1]).hypot(f[2])).fold(0.0, f64::max);
        println!(
            "  plate{} (type {}): peak |F| {peak:.1} N, {} samples above {} N, zero baseline {}",
            k + 1,
            l.plate_type,
            loaded[k],
            args.threshold,
            if l.zero_applied { "subtracted" } else { "not applied" }
        );
    }
    for w in &warnings {
        println!("  warning: {w}");
    }
    Ok(())
}
