//! OpenSim's inverse dynamics on an `.osim` model as a library call (`exodyn id --model
//! M.osim`): the model (read and compiled on a second thread beside the other inputs), the
//! coordinates over time (OpenSim IK output, degrees where the header says `inDegrees=yes`) and
//! the external loads (an OpenSim ExternalLoads XML bound to the columns of its data file), then
//! `exodyn_kinetics::coordinate_id` (docs/theory/opensim-id.md). The result holds the
//! generalized forces in OpenSim's `inverse_dynamics.sto` layout and that file's text.

use std::path::{Path, PathBuf};

use anyhow::Context;
use exodyn_kinetics::coordinate_id::{
    CoordinateIdSettings, DerivativeMode, LoadData, coordinate_inverse_dynamics,
};
use exodyn_kinetics::external_loads::ExternalLoadsSpec;
use exodyn_mocap::sto::parse_sto;
use exodyn_mocap::{Table, write_sto};
use exodyn_report::Provenance;

use crate::UsageError;
use crate::osim_input::read_model_beside;

/// Options of OpenSim inverse dynamics (`exodyn id` with a `.osim` model, without its output).
#[derive(Debug, Clone, Default)]
pub struct OsimIdOptions {
    /// The OpenSim model (.osim, OpenSim 3 or 4).
    pub model: PathBuf,
    /// Generalized coordinates over time (.mot/.sto, OpenSim IK output; degrees if its header
    /// says inDegrees=yes).
    pub coordinates: PathBuf,
    /// OpenSim ExternalLoads XML (forces bound to the columns of its datafile).
    pub external_loads: Option<PathBuf>,
    /// Data file of the external loads, overriding the XML's `<datafile>`.
    pub external_loads_data: Option<PathBuf>,
    /// Mirror OpenSim's Inverse Dynamics Tool (odd-reflection padding, 3rd-order IIR forward
    /// and backward, degree-5 GCV splines for q, q̇, q̈, loads by cubic GCV splines, unfiltered).
    pub opensim_compat: bool,
    /// Low-pass cut-off for the external loads [Hz] in the default mode (default: the
    /// coordinates' cut-off; infinity for none).
    pub loads_lowpass_hz: Option<f64>,
    /// Low-pass cut-off for the coordinates (and, by default, the loads) [Hz]. Default: none.
    pub lowpass_hz: Option<f64>,
    /// First time to give [s] (default: first sample).
    pub start: Option<f64>,
    /// Last time to give [s] (default: last sample).
    pub end: Option<f64>,
    /// Hold the model's unlocked coordinates that the coordinates file lacks at their default
    /// value (`false`: such a file is refused, listing them).
    pub allow_missing: bool,
    /// Also compute every joint's reaction, in these axes ([`OsimId::reactions`]).
    pub reactions: Option<exodyn_kinetics::joint_reactions::ReactionFrame>,
}

/// The result of [`osim_id`].
#[derive(Debug, Clone)]
pub struct OsimId {
    /// The generalized forces: time [s], `<coordinate>_moment` [N m] for rotational and
    /// `<coordinate>_force` [N] for translational and coupled coordinates, in OpenSim's order.
    pub table: Table,
    /// The `inverse_dynamics.sto` text of [`OsimId::table`], provenance in its header.
    pub sto: String,
    /// Coordinates of the model not in the coordinates file (held at their default).
    pub missing: Vec<String>,
    /// Number of external forces applied.
    pub n_forces: usize,
    /// The reader's note on what of the model was skipped, if anything.
    pub skipped: Option<String>,
    /// The reader's other notes.
    pub notes: Vec<String>,
    /// Notes on the inputs (e.g. an ignored kinematics file of the ExternalLoads).
    pub input_notes: Vec<String>,
    /// Every joint's reaction when [`OsimIdOptions::reactions`] asked for them.
    pub reactions: Option<exodyn_kinetics::joint_reactions::ReactionTable>,
    /// The provenance header lines of [`OsimId::sto`] (for files written beside it).
    pub header_lines: Vec<String>,
}

/// Reads a text input once; returns its text (invalid UTF-8 replaced, as the readers do) and
/// `(path, SHA-256 of its bytes)` for the provenance.
pub fn read_input(path: &Path) -> anyhow::Result<(String, (String, String))> {
    let bytes = std::fs::read(path).with_context(|| format!("reading {}", path.display()))?;
    let digest = (path.display().to_string(), exodyn_report::provenance::sha256_hex(&bytes));
    Ok((exodyn_mocap::io::text_from_bytes(bytes), digest))
}

/// What OpenSim ID reads beside the model.
struct CoordinatesAndLoads {
    coords: Table,
    loads_table: Option<Table>,
    bound: Vec<exodyn_kinetics::external_loads::BoundForce>,
    /// `(path, SHA-256)` of each file read, in reading order.
    digests: Vec<(String, String)>,
    notes: Vec<String>,
}

/// Reads the coordinates, the ExternalLoads XML and its data file, and binds the forces.
fn read_coordinates_and_loads(args: &OsimIdOptions) -> anyhow::Result<CoordinatesAndLoads> {
    let (text, digest) = read_input(&args.coordinates)?;
    let coords = parse_sto(&text, &args.coordinates)?;
    let mut digests = vec![digest];
    let mut loads_table: Option<Table> = None;
    let mut bound = Vec::new();
    let mut notes = Vec::new();
    if let Some(xml) = &args.external_loads {
        let (text, digest) = read_input(xml)?;
        let spec = ExternalLoadsSpec::parse_at(&text, xml)?;
        digests.push(digest);
        let data = args.external_loads_data.clone().or(spec.datafile.clone()).ok_or_else(|| {
            anyhow::anyhow!(
                "{}: no <datafile> (hint: give --external-loads-data FILE)",
                xml.display()
            )
        })?;
        let (text, digest) = read_input(&data)?;
        digests.push(digest);
        let table = parse_sto(&text, &data)?;
        bound = spec
            .bind(&table)
            .with_context(|| format!("binding {} to {}", xml.display(), data.display()))?;
        if spec.kinematics_file.is_some() {
            notes.push(format!(
                "{}: external_loads_model_kinematics_file is ignored; points are used as given in their frames",
                xml.display()
            ));
        }
        loads_table = Some(table);
    } else if args.external_loads_data.is_some() {
        return Err(UsageError("--external-loads-data needs --external-loads".into()).into());
    }
    Ok(CoordinatesAndLoads { coords, loads_table, bound, digests, notes })
}

/// OpenSim's inverse dynamics of `args.model` on `args.coordinates` with the external loads.
pub fn osim_id(args: &OsimIdOptions) -> anyhow::Result<OsimId> {
    let model_path = &args.model;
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
    // Each input is read once (its digest is taken from the bytes parsed); the model beside the
    // coordinates and the loads.
    let ((osim, model, model_digest), loads_part) =
        read_model_beside(model_path, || read_coordinates_and_loads(args))?;
    let CoordinatesAndLoads { coords, loads_table, bound, digests, notes: input_notes } =
        loads_part;
    let mut prov = Provenance::for_this_run();
    for (name, digest) in std::iter::once(model_digest).chain(digests) {
        prov.add_input_digest(&name, digest);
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
    let run_id = || match args.reactions {
        Some(frame) => exodyn_kinetics::coordinate_id::coordinate_inverse_dynamics_with_reactions(
            &osim,
            &model,
            &coords,
            loads.clone(),
            &settings,
            frame,
        )
        .map(|(r, t)| (r, Some(t))),
        None => coordinate_inverse_dynamics(&osim, &model, &coords, loads.clone(), &settings)
            .map(|r| (r, None)),
    };
    let (r, reactions) = run_id().with_context(|| match &args.external_loads {
        Some(xml) => format!(
            "inverse dynamics of {} on {} with the loads of {}",
            model_path.display(),
            args.coordinates.display(),
            xml.display()
        ),
        None => format!(
            "inverse dynamics of {} on {}",
            model_path.display(),
            args.coordinates.display()
        ),
    })?;
    // a coordinate the file lacks would be held at its default: refused unless asked for
    let unlocked_missing: Vec<&str> = r
        .missing
        .iter()
        .filter(|m| osim.coordinates.iter().any(|c| &c.name == *m && !c.locked))
        .map(String::as_str)
        .collect();
    if !unlocked_missing.is_empty() && !args.allow_missing {
        anyhow::bail!(
            "{}: no column for the model's coordinate(s) {}; they would be held at their default value: give a coordinates file with every unlocked coordinate, or pass --allow-missing",
            args.coordinates.display(),
            unlocked_missing.join(", ")
        );
    }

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
    let sto = write_sto(&table, &lines)?;
    Ok(OsimId {
        table,
        sto,
        reactions,
        header_lines: lines,
        missing: r.missing,
        n_forces: bound.len(),
        skipped: osim.skipped_note(),
        notes: osim.notes.clone(),
        input_notes,
    })
}
