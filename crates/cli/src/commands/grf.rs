//! `exodyn grf TRIAL.c3d -o grf.mot`: force plates → OpenSim external loads (MOT).

use anyhow::Context;
use exodyn_mocap::c3d::read_c3d;
use exodyn_mocap::forceplate::{PlateOptions, all_plate_loads};
use exodyn_mocap::sto::{Table, write_sto};
use exodyn_report::Provenance;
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
    /// Frame of the written forces, points and torques: `lab` (the C3D's) or `opensim` (y up,
    /// x forward along the detected progression, z right), so that they match a TRC written
    /// by `exodyn convert --frame opensim` of the same trial.
    #[arg(long, value_enum, default_value_t = super::lab_frame_args::FrameArg::Lab)]
    pub frame: super::lab_frame_args::FrameArg,
    /// With --frame opensim: the lab's vertical axis (x, y or z). Default: z (C3D).
    #[arg(long, value_name = "AXIS")]
    pub vertical: Option<String>,
    /// With --frame opensim: the lab's forward axis (+x, -y, …) instead of the progression
    /// detected from the markers (needed for treadmill and standing trials).
    #[arg(long, value_name = "AXIS", allow_hyphen_values = true)]
    pub forward: Option<String>,
    /// Also write an OpenSim ExternalLoads XML binding the plates to bodies (needs --apply);
    /// OpenSim's Inverse Dynamics tool and `exodyn id --external-loads` read it.
    #[arg(long, value_name = "FILE.xml")]
    pub external_loads: Option<PathBuf>,
    /// With --external-loads: which plate acts on which body, BODY=PLATE (PLATE is plate1,
    /// plate2, … or the plate number), e.g. --apply calcn_r=plate1 (repeatable).
    #[arg(long, value_name = "BODY=PLATE")]
    pub apply: Vec<String>,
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
    let bindings = super::grf_loads_xml::bindings(&args.apply, args.external_loads.is_some())?;
    let f = read_c3d(&args.trial)?;
    let t = &f.trial;
    if t.force_plates.is_empty() {
        anyhow::bail!(
            "{} has no force plates of type 1–4 (FORCE_PLATFORM:USED is 0 or missing)",
            args.trial.display()
        );
    }
    let opts = PlateOptions { threshold_n: args.threshold, subtract_zero: !args.no_zero };
    let (mut loads, mut warnings) =
        all_plate_loads(t, &opts).with_context(|| format!("{}", args.trial.display()))?;
    let frame = super::lab_frame_args::frame_for(
        t,
        args.frame,
        args.vertical.as_deref(),
        args.forward.as_deref(),
    )
    .with_context(|| format!("{}", args.trial.display()))?;
    if let Some(fr) = &frame {
        super::grf_loads_xml::rotate_loads(&mut loads, fr);
    }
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
    if let Some(fr) = &frame {
        prov = prov.convention(&fr.describe());
    }
    prov.add_input(&args.trial).with_context(|| format!("cannot hash {}", args.trial.display()))?;
    let text = write_sto(&table, &prov.sto_lines())?;
    let xml = match &args.external_loads {
        Some(x) => Some(super::grf_loads_xml::external_loads(
            x,
            &args.output,
            &bindings,
            loads.len(),
            &prov,
        )?),
        None => None,
    };
    let mut out = exodyn_report::OutputSet::new(args.force);
    out.add(&args.output, text)?;
    if let (Some(x), Some(body)) = (&args.external_loads, xml) {
        out.add(x, body)?;
    }
    out.commit()?;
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
    if let Some(fr) = &frame {
        println!("  {}", fr.describe());
    }
    if let Some(x) = &args.external_loads {
        println!("  wrote {} (OpenSim ExternalLoads: {})", x.display(), args.apply.join(", "));
    }
    for w in &warnings {
        println!("  warning: {w}");
    }
    Ok(())
}
