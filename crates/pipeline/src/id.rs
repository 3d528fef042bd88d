//! OpenSim's inverse dynamics on an `.osim` model as a library call (`exodyn id --model
//! M.osim`): the model (read and compiled on a second thread beside the other inputs), the
//! coordinates over time (OpenSim IK output, degrees where the header says `inDegrees=yes`) and
//! the external loads (an OpenSim ExternalLoads XML bound to the columns of its data file), then
//! `exodyn_kinetics::coordinate_id` (docs/theory/opensim-id.md). The result holds the
//! generalized forces in OpenSim's `inverse_dynamics.sto` layout and that file's text.
//!
//! Also inverse dynamics on an exodyn model ([`preset_id`], `exodyn id --model PRESET`, a
//! `.toml` or `sample:NAME`): coordinates as `exodyn ik` writes them, ground reactions from a
//! .mot applied to segments, optionally a carried load and every joint's reaction.

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use exodyn_kinetics::configuration_rates::configuration_rates;
use exodyn_kinetics::coordinate_id::{
    CoordinateIdSettings, DerivativeMode, LoadData, coordinate_inverse_dynamics,
};
use exodyn_kinetics::external_loads::ExternalLoadsSpec;
use exodyn_kinetics::model_dynamics::{ExternalLoad, ModelInverseDynamics};
use exodyn_mocap::sto::parse_sto;
use exodyn_mocap::{Table, write_sto};
use exodyn_model::{JointModel, Model};
use exodyn_report::Provenance;
use exodyn_signal::ZeroLag;
use nalgebra::Vector3;

use crate::UsageError;
use crate::body_load::UpperBodyOptions;
use crate::osim_input::read_model_beside;
use crate::toml_input::{is_toml, read_toml_model};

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

/// The .sto text of a reaction table: the ID's provenance lines `id_lines`, the reaction
/// convention, then the table (forces [N], moments [N m] about the joint centre).
pub fn reactions_sto(
    t: &exodyn_kinetics::joint_reactions::ReactionTable,
    id_lines: &[String],
) -> anyhow::Result<String> {
    let mut lines: Vec<String> = id_lines.to_vec();
    lines.push(format!(
        "# reactions: the force [N] and moment [N m] the parent segment (or the ground) applies to the child through each joint, moment about the joint centre (the joint's child frame origin), axes: {} ({}); _fmag, _mmag their magnitudes",
        t.frame.name(),
        match t.frame {
            exodyn_kinetics::joint_reactions::ReactionFrame::Child => "the joint's child frame",
            exodyn_kinetics::joint_reactions::ReactionFrame::Parent => "the parent segment's body frame",
            exodyn_kinetics::joint_reactions::ReactionFrame::World => "the lab frame",
        }
    ));
    Ok(write_sto(&t.to_table()?, &lines)?)
}

/// A table (.mot/.sto, or .csv) read once, with `(path, SHA-256 of its bytes)`.
fn read_table_once(path: &Path) -> anyhow::Result<(Table, (String, String))> {
    let (text, digest) = read_input(path)?;
    let is_csv = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("csv"));
    let table =
        if is_csv { exodyn_mocap::csv::parse_csv(&text, path)? } else { parse_sto(&text, path)? };
    Ok((table, digest))
}

/// A model of the preset ID pipeline: the compiled model, how the provenance names it, and
/// the model file's `(path, SHA-256)` (`None` for the preset).
pub type PipelineModel = (Model, String, Option<(String, String)>);

/// The model of the preset pipeline: the preset `lower_body_3d`, `sample:NAME`, or an exodyn
/// model file (`.toml` read once, `.urdf`).
pub fn load_model(name: &str) -> anyhow::Result<PipelineModel> {
    if is_toml(name) {
        let file = read_toml_model(Path::new(name))?;
        let (describe, digest) = (file.describe(), file.digest());
        return Ok((file.model, describe, Some(digest)));
    }
    if name.starts_with("sample:")
        || Path::new(name).extension().is_some_and(|e| e.eq_ignore_ascii_case("urdf"))
    {
        let m = crate::model_input::load_model(name)?;
        let digest = if Path::new(name).exists() {
            let bytes = std::fs::read(name).with_context(|| format!("reading {name}"))?;
            Some((name.to_string(), exodyn_report::provenance::sha256_hex(&bytes)))
        } else {
            None
        };
        return Ok((m.model, name.to_string(), digest));
    }
    match name {
        "lower_body_3d" => Ok((
            exodyn_kinetics::presets::lower_body_3d().compile()?,
            "lower_body_3d preset (unscaled)".into(),
            None,
        )),
        other => Err(UsageError(format!(
            "--model {other}: the available preset is lower_body_3d; or give sample:NAME, an exodyn model file (.toml, .urdf) or an OpenSim model (.osim)"
        ))
        .into()),
    }
}

/// One load source: a force, its point and a free moment per sample of the GRF file.
struct LoadSeries {
    segment: exodyn_model::SegmentId,
    force: Vec<[f64; 3]>,
    point: Vec<[f64; 3]>,
    moment: Vec<[f64; 3]>,
}

/// Loads of the GRF file mapped to segments by `--apply`, resampled to the coordinate times.
fn read_loads(
    model: &Model,
    path: &Path,
    apply: &[String],
    times: &[f64],
    digests: &mut Vec<(String, String)>,
) -> anyhow::Result<Vec<LoadSeries>> {
    let (t, digest) = read_table_once(path)?;
    digests.push(digest);
    let mut out = Vec::new();
    for a in apply {
        let Some((seg, prefix)) = a.split_once('=') else {
            return Err(UsageError(format!(
                "--apply {a}: give SEGMENT=PREFIX, e.g. foot_r=ground_force_"
            ))
            .into());
        };
        let segment = model
            .segment_id(seg)
            // the model's content is data: exit 1
            .ok_or_else(|| anyhow::anyhow!("--apply {a}: the model has no segment {seg}"))?;
        let col = |s: &str| -> anyhow::Result<Vec<f64>> {
            t.column_by_name(&format!("{prefix}{s}"))
                .with_context(|| format!("{}: no column {prefix}{s}", path.display()))
        };
        let (vx, vy, vz, px, py, pz) =
            (col("vx")?, col("vy")?, col("vz")?, col("px")?, col("py")?, col("pz")?);
        let torque =
            |c: &str| t.column_by_name(&format!("{}torque_{c}", prefix.trim_end_matches("force_")));
        let (tx, ty, tz) = (torque("x"), torque("y"), torque("z"));
        let sample = |k: usize| -> ([f64; 3], [f64; 3], [f64; 3]) {
            let g = |v: &Option<Vec<f64>>| v.as_ref().map_or(0.0, |x| x[k]);
            ([vx[k], vy[k], vz[k]], [px[k], py[k], pz[k]], [g(&tx), g(&ty), g(&tz)])
        };
        // Nearest sample of the load file at each coordinate time.
        let mut s =
            LoadSeries { segment, force: Vec::new(), point: Vec::new(), moment: Vec::new() };
        for &tc in times {
            let k = t.time.partition_point(|x| *x < tc).min(t.n_rows().saturating_sub(1));
            let k = if k > 0 && (t.time[k - 1] - tc).abs() < (t.time[k] - tc).abs() {
                k - 1
            } else {
                k
            };
            let (f, p, m) = sample(k);
            let finite = |v: &[f64; 3]| v.iter().all(|x| x.is_finite());
            s.force.push(if finite(&f) { f } else { [0.0; 3] });
            s.point.push(if finite(&p) { p } else { [0.0; 3] });
            s.moment.push(if finite(&m) { m } else { [0.0; 3] });
        }
        out.push(s);
    }
    Ok(out)
}

/// Options of inverse dynamics on an exodyn model (`exodyn id --model PRESET|FILE.toml`).
#[derive(Debug, Clone, Default)]
pub struct PresetIdOptions {
    /// The model: the preset `lower_body_3d`, `sample:NAME`, or a model file (.toml, .urdf).
    pub model: String,
    /// Generalized coordinates over time (.mot/.sto/.csv), the model's q names, rad and m.
    pub coordinates: PathBuf,
    /// Ground reactions (.mot, OpenSim columns `<prefix>vx..vz` [N], `px..pz` [m], optionally
    /// `<prefix-without-force_>torque_x..z` [N m]), same lab frame as the coordinates.
    pub grf: Option<PathBuf>,
    /// Which load goes to which of the model's segments: `SEGMENT=PREFIX`.
    pub apply: Vec<String>,
    /// Low-pass cut-off for the coordinates [Hz] (4th-order zero-lag Butterworth); none: none.
    pub lowpass_hz: Option<f64>,
    /// First time to give [s] (default: the second sample).
    pub start: Option<f64>,
    /// Last time to give [s] (default: the last but one sample).
    pub end: Option<f64>,
    /// Also compute every joint's reaction, in these axes.
    pub reactions: Option<exodyn_kinetics::joint_reactions::ReactionFrame>,
    /// A load on one body at a moving point (seed 002's upper body on the hip).
    pub upper_body: UpperBodyOptions,
}

/// The result of [`preset_id`].
#[derive(Debug, Clone)]
pub struct PresetId {
    /// The generalized forces along each DOF: time [s], `<dof>_moment` [N m] for rotations,
    /// `<dof>_force` [N] for translations; the floating base's are residuals.
    pub table: Table,
    /// The .sto text of [`PresetId::table`], provenance in its header.
    pub sto: String,
    /// The provenance header lines of [`PresetId::sto`] (for files written beside it).
    pub header_lines: Vec<String>,
    /// Every joint's reaction when [`PresetIdOptions::reactions`] asked for them.
    pub reactions: Option<exodyn_kinetics::joint_reactions::ReactionTable>,
    /// Number of joints of the model.
    pub n_joints: usize,
}

/// Inverse dynamics on an exodyn model: velocities and accelerations by central differences on
/// the joint manifolds, ground reactions (nearest sample) at their centre of pressure, the
/// engine's RNEA; rows from the second to the last but one sample within `start`..`end`.
pub fn preset_id(args: &PresetIdOptions) -> anyhow::Result<PresetId> {
    let (model, model_setting, model_digest) = load_model(&args.model)?;
    if args.grf.is_some() && args.apply.is_empty() {
        return Err(UsageError("--grf needs at least one --apply SEGMENT=PREFIX".into()).into());
    }
    let (coords, digest) = read_table_once(&args.coordinates)?;
    let mut digests = vec![digest];
    let (nq, nv) = (model.nq(), model.nv());
    let idx: Vec<usize> = model
        .q_names()
        .iter()
        .map(|n| {
            coords.column_index(n).with_context(|| {
                format!("{}: no column {n} (the model's coordinates)", args.coordinates.display())
            })
        })
        .collect::<anyhow::Result<_>>()?;
    let n = coords.n_rows();
    if n < 3 {
        bail!("{}: {n} rows; inverse dynamics needs at least 3", args.coordinates.display());
    }
    let h = (coords.time[n - 1] - coords.time[0]) / (n - 1) as f64;
    if !(h.is_finite() && h > 0.0) {
        bail!("{}: time does not increase", args.coordinates.display());
    }
    let mut q: Vec<Vec<f64>> = (0..n)
        .map(|r| idx.iter().map(|&c| coords.get(r, c).unwrap_or(f64::NAN)).collect())
        .collect();
    if let Some(fc) = args.lowpass_hz {
        let mut filt = ZeroLag::lowpass(4, fc, 1.0 / h)
            .map_err(|e| UsageError(format!("--lowpass-hz {fc}: {e}")))?;
        for k in 0..nq {
            let mut x: Vec<f64> = q.iter().map(|r| r[k]).collect();
            filt.filter_in_place(&mut x)
                .with_context(|| format!("filtering {}", model.q_names()[k]))?;
            for (r, v) in q.iter_mut().zip(x) {
                r[k] = v;
            }
        }
        for r in q.iter_mut() {
            model.normalize_q(r);
        }
    }
    let loads = match &args.grf {
        Some(g) => read_loads(&model, g, &args.apply, &coords.time, &mut digests)?,
        None => Vec::new(),
    };
    let cols: Vec<String> = model
        .joints()
        .iter()
        .flat_map(|j| {
            let translational = translational_dofs(&j.model, j.nv);
            (0..j.nv).map(move |k| (j.v_offset + k, translational.get(k).copied().unwrap_or(false)))
        })
        .map(|(d, tr)| format!("{}_{}", model.dof_names()[d], if tr { "force" } else { "moment" }))
        .collect();
    let body = args.upper_body.build(&model, &coords.time, args.lowpass_hz, &mut digests)?;
    let mut body_ws = exodyn_dynamics::Workspace::new(&model);
    let mut reactions = args
        .reactions
        .map(|frame| exodyn_kinetics::joint_reactions::ReactionTable::new(&model, frame));
    let mut solver = exodyn_kinetics::joint_reactions::ModelReactions::new(&model);
    let mut table = exodyn_mocap::Table::new("Inverse Dynamics", cols, false);
    let mut id = ModelInverseDynamics::new(&model);
    let (mut v, mut a) = (vec![0.0; nv], vec![0.0; nv]);
    let mut ext = Vec::with_capacity(loads.len());
    for k in 1..n - 1 {
        let t = coords.time[k];
        if args.start.is_some_and(|s| t < s) || args.end.is_some_and(|e| t > e) {
            continue;
        }
        configuration_rates(&model, &q[k - 1], &q[k], &q[k + 1], h, &mut v, &mut a)?;
        ext.clear();
        for l in &loads {
            let vec = |x: [f64; 3]| Vector3::new(x[0], x[1], x[2]);
            ext.push(ExternalLoad {
                segment: l.segment,
                force: vec(l.force[k]),
                point: vec(l.point[k]),
                moment: vec(l.moment[k]),
            });
        }
        if let Some(b) = &body {
            ext.push(
                b.at(&model, &mut body_ws, k, &q[k], &v, &a)
                    .with_context(|| format!("upper-body load at t = {t} s"))?,
            );
        }
        let tau =
            id.solve(&model, &q[k], &v, &a, &ext).with_context(|| format!("row at t = {t} s"))?;
        table.push_row(t, tau)?;
        if let Some(r) = reactions.as_mut() {
            let f = solver
                .solve(&model, &q[k], &v, &a, &ext, r.frame)
                .with_context(|| format!("reactions at t = {t} s"))?;
            r.push(t, f);
        }
    }
    let mut prov = Provenance::for_this_run()
        .unit("moments", "N m")
        .unit("forces", "N")
        .setting("model", model_setting)
        .setting("coordinate_lowpass", args.lowpass_hz.map_or("none".into(), |f| format!("4th-order zero-lag Butterworth {f} Hz")))
        .setting("apply", args.apply.join(" "))
        .setting("upper_body_load", args.upper_body.describe())
        .convention("generalized forces along each DOF (what the joint applies to the child segment); the floating base's are residuals");
    if let Some((name, digest)) = model_digest {
        prov.add_input_digest(&name, digest);
    }
    for (name, digest) in digests {
        prov.add_input_digest(&name, digest);
    }
    let header_lines = prov.sto_lines();
    let sto = exodyn_mocap::write_sto(&table, &header_lines)?;
    Ok(PresetId { table, sto, header_lines, reactions, n_joints: model.joints().len() })
}

/// Per configuration coordinate of `model`: false for a translation [m], true otherwise (an
/// angle, read in degrees from files that say `inDegrees=yes`); coordinates of joints whose
/// configuration has more entries than their velocity (quaternions) are left true.
pub fn rotational_coordinates(model: &Model) -> Vec<bool> {
    let mut rotational = vec![true; model.nq()];
    for j in model.joints() {
        if j.nq == j.nv {
            let tr = translational_dofs(&j.model, j.nv);
            for k in 0..j.nq {
                rotational[j.q_offset + k] = !tr.get(k).copied().unwrap_or(false);
            }
        }
    }
    rotational
}

/// Per DOF of a joint: true when it is a translation (its generalized force is a force,
/// `_force`), false for a rotation (`_moment`). A custom joint's coordinate is translational
/// when it drives translation axes only.
pub fn translational_dofs(joint: &JointModel, nv: usize) -> Vec<bool> {
    match joint {
        JointModel::Free => vec![true, true, true, false, false, false],
        JointModel::Prismatic { .. } => vec![true],
        JointModel::Planar => vec![true, true, false],
        JointModel::Custom(c) => (0..nv)
            .map(|k| {
                let drives = |axes: &[exodyn_model::TransformAxis]| {
                    axes.iter().any(|a| a.coordinate == Some(k))
                };
                drives(&c.translations) && !drives(&c.rotations)
            })
            .collect(),
        _ => vec![false; nv],
    }
}
