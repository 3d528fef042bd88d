//! Force plates of a C3D trial as OpenSim external loads (`exodyn grf TRIAL.c3d`): per plate
//! the ground reaction on the body [N], its centre of pressure [m] and the free moment about it
//! [N m], in the lab frame of the file, zero below a vertical-force threshold.

use anyhow::Context;
use exodyn_mocap::c3d::read_c3d;
use exodyn_mocap::forceplate::{PlateLoads, PlateOptions, all_plate_loads};
use exodyn_mocap::sto::{Table, write_sto};
use exodyn_report::Provenance;
use std::path::PathBuf;

/// Options of `exodyn grf`.
#[derive(Debug, Clone)]
pub struct GrfOptions {
    /// The C3D trial.
    pub trial: PathBuf,
    /// Vertical-force threshold [N] below which a plate is unloaded.
    pub threshold: f64,
    /// Keep the plates' baseline (do not subtract the zero-load offset).
    pub no_zero: bool,
    /// Write forces, points and torques in OpenSim's ground instead of the lab frame.
    pub frame: Option<crate::lab_frame::FrameRequest>,
}

/// The result of [`grf`].
#[derive(Debug, Clone)]
pub struct Grf {
    /// `plate<k>_force_vx..vz` [N], `_force_px..pz` [m], `_torque_x..z` [N m] per sample.
    pub table: Table,
    /// The .mot text of [`Grf::table`], provenance in its header.
    pub sto: String,
    /// Each plate's loads as computed.
    pub loads: Vec<PlateLoads>,
    /// Samples above the threshold, per plate.
    pub loaded: Vec<usize>,
    /// Peak |F| per plate [N].
    pub peaks: Vec<f64>,
    /// Sampling rate of the loads [Hz].
    pub rate: f64,
    /// Samples.
    pub n: usize,
    /// Warnings of the plate computation and the C3D reader.
    pub warnings: Vec<String>,
    /// The frame rotation applied (`--frame opensim`), described; `None` in the lab frame.
    pub frame_description: Option<String>,
    /// The provenance of the .mot (for files written beside it, e.g. ExternalLoads XML).
    pub prov: Provenance,
}

/// The external loads of `args.trial`'s force plates (a trial without plates is rejected).
pub fn grf(args: &GrfOptions) -> anyhow::Result<Grf> {
    if !(args.threshold.is_finite() && args.threshold >= 0.0) {
        return Err(crate::UsageError(format!(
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
    let (mut loads, mut warnings) =
        all_plate_loads(t, &opts).with_context(|| format!("{}", args.trial.display()))?;
    let frame = match &args.frame {
        Some(req) => Some(req.resolve(t).with_context(|| format!("{}", args.trial.display()))?),
        None => None,
    };
    if let Some(fr) = &frame {
        crate::lab_frame::rotate_loads(&mut loads, fr);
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
    let frame_description = frame.as_ref().map(|fr| fr.describe());
    if let Some(d) = &frame_description {
        prov = prov.convention(d);
    }
    prov.add_input(&args.trial).with_context(|| format!("cannot hash {}", args.trial.display()))?;
    let sto = write_sto(&table, &prov.sto_lines())?;
    let peaks = loads
        .iter()
        .map(|l| l.force_n.iter().map(|f| f[0].hypot(f[1]).hypot(f[2])).fold(0.0, f64::max))
        .collect();
    Ok(Grf { table, sto, loads, loaded, peaks, rate, n, warnings, frame_description, prov })
}
