//! `exodyn id`: inverse dynamics of an OpenSim model on a coordinates file (IK `.mot`), with the
//! external loads of an OpenSim `ExternalLoads` XML; writes OpenSim's `inverse_dynamics.sto`
//! layout (`<coordinate>_moment` [N m], `<coordinate>_force` [N], OpenSim's column order).

use crate::exit::UsageError;
use anyhow::Context;
use exodyn_kinetics::coordinate_id::{
    CoordinateIdSettings, DerivativeMode, LoadData, coordinate_inverse_dynamics,
};
use exodyn_kinetics::external_loads::ExternalLoadsSpec;
use exodyn_mocap::{Table, read_sto, write_sto};
use exodyn_report::{Provenance, write_atomic};
use std::path::PathBuf;

/// Arguments of `exodyn id`.
#[derive(clap::Args)]
pub struct Args {
    /// OpenSim model (.osim, OpenSim 3 or 4).
    #[arg(long)]
    pub model: PathBuf,
    /// Generalized coordinates over time (.mot/.sto, e.g. OpenSim IK output; degrees if its
    /// header says inDegrees=yes).
    #[arg(long)]
    pub coordinates: PathBuf,
    /// OpenSim ExternalLoads XML (forces bound to the columns of its datafile).
    #[arg(long)]
    pub external_loads: Option<PathBuf>,
    /// Data file of the external loads, overriding the XML's <datafile>.
    #[arg(long)]
    pub external_loads_data: Option<PathBuf>,
    /// Low-pass cut-off for the coordinates [Hz] (default: no filtering, as OpenSim's -1).
    #[arg(long)]
    pub lowpass_hz: Option<f64>,
    /// Low-pass cut-off for the external loads [Hz] in the default mode (default: the
    /// coordinates' cut-off, CONVENTIONS.md; `inf` for none). Ignored with --opensim-compat
    /// (OpenSim never filters them).
    #[arg(long)]
    pub loads_lowpass_hz: Option<f64>,
    /// First time to report [s] (default: first sample).
    #[arg(long)]
    pub start: Option<f64>,
    /// Last time to report [s] (default: last sample).
    #[arg(long)]
    pub end: Option<f64>,
    /// Mirror OpenSim's Inverse Dynamics Tool: odd-reflection padding, 3rd-order IIR forward and
    /// backward, degree-5 GCV splines for q, q̇, q̈, loads interpolated by cubic GCV splines.
    #[arg(long)]
    pub opensim_compat: bool,
    /// Output .sto file.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Overwrite an existing output file.
    #[arg(long)]
    pub force: bool,
}

/// Runs `exodyn id`.
pub fn run(args: Args) -> anyhow::Result<()> {
    for (name, v) in
        [("--lowpass-hz", args.lowpass_hz), ("--loads-lowpass-hz", args.loads_lowpass_hz)]
    {
        if let Some(f) = v
            && (f.is_nan() || f <= 0.0)
        {
            return Err(UsageError(format!("{name} must be > 0 Hz (got {f})")).into());
        }
    }
    if let (Some(s), Some(e)) = (args.start, args.end)
        && s > e
    {
        return Err(UsageError(format!("--start {s} is after --end {e}")).into());
    }
    let started = std::time::Instant::now();
    let osim = exodyn_model::osim::read(&args.model)?;
    let model = osim.spec.compile().with_context(|| format!("{}", args.model.display()))?;
    let coords = read_sto(&args.coordinates)?;
    let mut prov = Provenance::for_this_run();
    prov.add_input(&args.model).with_context(|| args.model.display().to_string())?;
    prov.add_input(&args.coordinates).with_context(|| args.coordinates.display().to_string())?;

    let mut loads_table: Option<Table> = None;
    let mut bound = Vec::new();
    if let Some(xml) = &args.external_loads {
        let spec = ExternalLoadsSpec::read(xml)?;
        prov.add_input(xml).with_context(|| xml.display().to_string())?;
        let data = args.external_loads_data.clone().or(spec.datafile.clone()).ok_or_else(|| {
            anyhow::anyhow!(
                "{}: no <datafile> (hint: give --external-loads-data FILE)",
                xml.display()
            )
        })?;
        let table = read_sto(&data)?;
        prov.add_input(&data).with_context(|| data.display().to_string())?;
        bound = spec
            .bind(&table)
            .with_context(|| format!("binding {} to {}", xml.display(), data.display()))?;
        if spec.kinematics_file.is_some() {
            eprintln!(
                "note: {}: external_loads_model_kinematics_file is ignored; points are used as given in their frames",
                xml.display()
            );
        }
        loads_table = Some(table);
    } else if args.external_loads_data.is_some() {
        return Err(UsageError("--external-loads-data needs --external-loads".into()).into());
    }

    let mode =
        if args.opensim_compat { DerivativeMode::OpenSimCompat } else { DerivativeMode::Exodyn };
    let settings = CoordinateIdSettings {
        lowpass_hz: args.lowpass_hz,
        start: args.start,
        end: args.end,
        mode,
        loads_lowpass_hz: args.loads_lowpass_hz,
    };
    let loads = loads_table.as_ref().map(|t| LoadData { forces: &bound, table: t });
    let r = coordinate_inverse_dynamics(&osim, &model, &coords, loads, &settings)?;
    let elapsed = started.elapsed();

    let mut table = Table::new("Inverse Dynamics Generalized Forces", r.labels.clone(), false);
    for (i, &t) in r.time.iter().enumerate() {
        let w = r.labels.len();
        table.push_row(t, &r.values[i * w..(i + 1) * w])?;
    }
    let loads_filter = match (args.opensim_compat, args.loads_lowpass_hz.or(args.lowpass_hz)) {
        (true, _) => "none (OpenSim: cubic GCV-spline interpolation of the raw data)".to_string(),
        (false, Some(f)) if f.is_finite() => {
            format!("{f} Hz, 4th-order zero-lag Butterworth, as wrenches about the ground origin")
        }
        (false, _) => "none (linear interpolation)".to_string(),
    };
    let prov = prov
        .unit("moment", "N m")
        .unit("force", "N")
        .unit("time", "s")
        .setting(
            "derivatives",
            if args.opensim_compat {
                "opensim-compat: odd padding n/2, 3rd-order IIR forward+backward (uncorrected cut-off), interpolating degree-5 GCV splines"
            } else {
                "exodyn default: 4th-order zero-lag Butterworth (double-pass corrected), central differences"
            },
        )
        .setting("coordinates_lowpass_hz", args.lowpass_hz.map_or("none".to_string(), |f| f.to_string()))
        .setting("loads_lowpass", loads_filter)
        .setting("gravity", format!("{:?}", model.gravity().as_slice()))
        .convention("generalized forces along each OpenSim coordinate, positive in the coordinate's positive direction (OpenSim's sign convention); internal joint moments/forces acting on the child body")
        .convention("columns in OpenSim's coordinate order: <coordinate>_moment for rotational, <coordinate>_force for translational and coupled coordinates");
    let mut lines = prov.sto_lines();
    if let Some(s) = osim.skipped_note() {
        lines.push(format!("# {s}"));
    }
    let text = write_sto(&table, &lines)?;
    write_atomic(&args.output, text.as_bytes(), args.force)?;

    println!(
        "exodyn id: {} frames ({:.3}–{:.3} s), {} generalized forces, {} external force(s), {} mode, in {:.1} ms",
        r.time.len(),
        r.time.first().copied().unwrap_or(0.0),
        r.time.last().copied().unwrap_or(0.0),
        r.labels.len(),
        bound.len(),
        if args.opensim_compat { "opensim-compat" } else { "default" },
        elapsed.as_secs_f64() * 1e3
    );
    if !r.missing.is_empty() {
        println!(
            "  coordinates not in {} (held at their default): {}",
            args.coordinates.display(),
            r.missing.join(", ")
        );
    }
    if let Some(s) = osim.skipped_note() {
        println!("  {s}");
    }
    for n in &osim.notes {
        println!("  note: {n}");
    }
    println!("  wrote {}", args.output.display());
    Ok(())
}
