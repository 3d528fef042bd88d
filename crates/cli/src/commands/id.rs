//! `exodyn id`: inverse dynamics on generalized coordinates, two model sources in one command.
//!
//! - `--model M.osim`: an OpenSim model, `--coordinates ik.mot` (OpenSim IK output) and
//!   `--external-loads loads.xml` (OpenSim ExternalLoads); writes OpenSim's
//!   `inverse_dynamics.sto` layout (`<coordinate>_moment` [N m], `<coordinate>_force` [N],
//!   OpenSim's column order); `--opensim-compat` mirrors OpenSim's tool exactly
//!   (docs/theory/opensim-id.md).
//! - `--model PRESET` (`lower_body_3d`) or `--model FILE.toml` (an exodyn model file, e.g. the
//!   subject's `lower_body_3d_scaled.toml` that `exodyn analyze` writes; its segments are the
//!   `--apply` targets): coordinates as `exodyn ik` writes them, ground reactions
//!   from `--grf grf.mot` applied with `--apply SEGMENT=PREFIX`: velocities and accelerations by
//!   central differences on the joint manifolds, ground reactions at their centre of pressure,
//!   the engine's RNEA; the floating base's six generalized forces are the residuals.

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use exodyn_kinetics::configuration_rates::configuration_rates;
use exodyn_kinetics::coordinate_id::{
    CoordinateIdSettings, DerivativeMode, coordinate_inverse_dynamics,
};
use exodyn_kinetics::model_dynamics::{ExternalLoad, ModelInverseDynamics};
use exodyn_mocap::sto::parse_sto;
use exodyn_mocap::{Table, write_sto};
use exodyn_model::{JointModel, Model};
use exodyn_report::{Provenance, write_atomic};
use exodyn_signal::ZeroLag;
use nalgebra::Vector3;

use crate::exit::UsageError;
use exodyn_pipeline::id::{OsimIdOptions, osim_id, read_input};
use exodyn_pipeline::toml_input::{is_toml, read_toml_model};

/// Arguments of `exodyn id`.
#[derive(clap::Args)]
pub struct Args {
    /// Model: an OpenSim model file (.osim, OpenSim 3 or 4), the preset `lower_body_3d`, or an
    /// exodyn model file (.toml, e.g. the lower_body_3d_scaled.toml of `exodyn analyze`);
    /// for the last two, coordinates as `exodyn ik` writes them. Required unless --setup names it.
    #[arg(long, default_value = "", hide_default_value = true)]
    pub model: String,
    /// Generalized coordinates over time (.mot/.sto): OpenSim IK output for a .osim model
    /// (degrees if its header says inDegrees=yes), or the preset's q names in rad and m.
    /// Required unless --setup names it.
    #[arg(long, default_value = "", hide_default_value = true, value_parser = super::cli_values::path_or_empty)]
    pub coordinates: PathBuf,
    /// .osim only: OpenSim ExternalLoads XML (forces bound to the columns of its datafile).
    #[arg(long)]
    pub external_loads: Option<PathBuf>,
    /// .osim only: data file of the external loads, overriding the XML's <datafile>.
    #[arg(long)]
    pub external_loads_data: Option<PathBuf>,
    /// .osim only: mirror OpenSim's Inverse Dynamics Tool (odd-reflection padding, 3rd-order
    /// IIR forward and backward, degree-5 GCV splines for q, q̇, q̈, loads interpolated by cubic
    /// GCV splines, unfiltered).
    #[arg(long)]
    pub opensim_compat: bool,
    /// .osim only: low-pass cut-off for the external loads [Hz] in the default mode (default:
    /// the coordinates' cut-off, CONVENTIONS.md; `inf` for none).
    #[arg(long)]
    pub loads_lowpass_hz: Option<f64>,
    /// Preset or .toml only: ground reactions (.mot, OpenSim columns <prefix>vx..vz, px..pz, and
    /// optionally <prefix-without-force_>torque_x..z), same lab frame as the coordinates.
    #[arg(long)]
    pub grf: Option<PathBuf>,
    /// Preset or .toml only: which load goes to which of the model's segments: SEGMENT=PREFIX, e.g.
    /// foot_r=ground_force_ (repeatable).
    #[arg(long)]
    pub apply: Vec<String>,
    /// Low-pass cut-off for the coordinates (and, by default, the loads) [Hz]. Default: none.
    #[arg(long)]
    pub lowpass_hz: Option<f64>,
    /// First time to write [s] (default: first sample).
    #[arg(long)]
    pub start: Option<f64>,
    /// Last time to write [s] (default: last sample).
    #[arg(long)]
    pub end: Option<f64>,
    /// Output .sto. Required unless --setup is given (then: its results_directory and
    /// output_gen_force_file).
    #[arg(short, long, default_value = "", hide_default_value = true, value_parser = super::cli_values::path_or_empty)]
    pub output: PathBuf,
    /// Also write the joint reactions of every joint to this .sto:
    /// <joint>_reaction_fx|fy|fz [N], _mx|my|mz [N m] (the wrench the parent applies to the
    /// child through the joint, moment about the joint centre) and their magnitudes _fmag, _mmag.
    #[arg(long)]
    pub reactions: Option<PathBuf>,
    /// Axes of --reactions: child (the joint's child frame), parent (the parent segment's
    /// frame) or world (the lab; OpenSim's JointReaction "ground").
    #[arg(long, default_value = "child", value_parser = super::r#dyn::parse_reaction_frame)]
    pub reactions_frame: exodyn_kinetics::joint_reactions::ReactionFrame,
    /// Preset, sample or model-file path only: a load on one body at a moving point (seed 002's
    /// upper body on the hip).
    #[command(flatten)]
    pub upper_body: super::body_load_args::UpperBodyArgs,
    /// Replace an existing output file.
    #[arg(long)]
    pub force: bool,
    /// .osim only: hold the model's unlocked coordinates that the coordinates file lacks at
    /// their default value (without it, such a file is refused, listing them).
    #[arg(long)]
    pub allow_missing: bool,
    /// OpenSim Inverse Dynamics tool setup (Setup_InverseDynamics.xml): its model_file,
    /// coordinates_file, external_loads_file, time_range, coordinate cut-off and output file,
    /// each overridden by the option of the same meaning when given. Add --opensim-compat to
    /// mirror OpenSim's numerics too.
    #[arg(long, value_name = "FILE.xml")]
    pub setup: Option<PathBuf>,
}

/// Runs `exodyn id`: the OpenSim pipeline for a `.osim` model, the preset pipeline otherwise.
pub fn run(args: Args) -> anyhow::Result<()> {
    let args = super::id_setup::resolve(args)?;
    let is_osim =
        Path::new(&args.model).extension().is_some_and(|e| e.eq_ignore_ascii_case("osim"));
    if is_osim {
        if args.upper_body.is_given() {
            return Err(UsageError(
                "--upper-body-* options are for exodyn models (presets, sample:NAME, .toml, .urdf); with a .osim model give the load in the --external-loads XML (an ExternalForce on the body, point_expressed_in_body)".into(),
            )
            .into());
        }
        if args.grf.is_some() || !args.apply.is_empty() {
            return Err(UsageError(
                "--grf/--apply are for model presets; with a .osim model give --external-loads loads.xml".into(),
            )
            .into());
        }
        run_osim(args)
    } else {
        if args.external_loads.is_some()
            || args.external_loads_data.is_some()
            || args.opensim_compat
            || args.loads_lowpass_hz.is_some()
        {
            return Err(UsageError(
                "--external-loads, --external-loads-data, --opensim-compat and --loads-lowpass-hz need a .osim model".into(),
            )
            .into());
        }
        run_preset(args)
    }
}

/// `exodyn id` on an OpenSim model with an ExternalLoads XML (OpenSim's Inverse Dynamics Tool,
/// [`exodyn_pipeline::id::osim_id`]).
fn run_osim(args: Args) -> anyhow::Result<()> {
    let started = std::time::Instant::now();
    let options = OsimIdOptions {
        model: PathBuf::from(&args.model),
        coordinates: args.coordinates.clone(),
        external_loads: args.external_loads.clone(),
        external_loads_data: args.external_loads_data.clone(),
        opensim_compat: args.opensim_compat,
        loads_lowpass_hz: args.loads_lowpass_hz,
        lowpass_hz: args.lowpass_hz,
        start: args.start,
        end: args.end,
        allow_missing: args.allow_missing,
        reactions: args.reactions.as_ref().map(|_| args.reactions_frame),
    };
    let r = osim_id(&options)?;
    let elapsed = started.elapsed();
    for n in &r.input_notes {
        eprintln!("note: {n}");
    }
    write_atomic(&args.output, r.sto.as_bytes(), args.force)?;
    if let (Some(path), Some(t)) = (&args.reactions, &r.reactions) {
        write_reactions(path, t, &r.header_lines, args.force)?;
    }
    let time = &r.table.time;
    println!(
        "exodyn id: {} frames ({:.3}–{:.3} s), {} generalized forces, {} external force(s), {} mode, in {:.1} ms",
        time.len(),
        time.first().copied().unwrap_or(0.0),
        time.last().copied().unwrap_or(0.0),
        r.table.columns.len(),
        r.n_forces,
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
    if let Some(s) = &r.skipped {
        println!("  {s}");
    }
    for n in &r.notes {
        println!("  note: {n}");
    }
    println!("  wrote {}", args.output.display());
    if let Some(path) = &args.reactions {
        println!(
            "  wrote {} (joint reactions, {} axes)",
            path.display(),
            args.reactions_frame.name()
        );
    }
    Ok(())
}

/// Writes a reaction table as .sto with the ID's provenance lines and the reaction convention.
fn write_reactions(
    path: &Path,
    t: &exodyn_kinetics::joint_reactions::ReactionTable,
    id_lines: &[String],
    force: bool,
) -> anyhow::Result<()> {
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
    let text = write_sto(&t.to_table()?, &lines)?;
    write_atomic(path, text.as_bytes(), force)?;
    Ok(())
}

/// A table (.mot/.sto, or .csv) read once, with `(path, SHA-256 of its bytes)`.
fn read_table_once(path: &Path) -> anyhow::Result<(Table, (String, String))> {
    let (text, digest) = read_input(path)?;
    let is_csv = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("csv"));
    let table =
        if is_csv { exodyn_mocap::csv::parse_csv(&text, path)? } else { parse_sto(&text, path)? };
    Ok((table, digest))
}

/// A model of `exodyn id`'s gait pipeline: the compiled model, how the provenance names it, and
/// the model file's `(path, SHA-256)` (`None` for the preset).
pub type PipelineModel = (Model, String, Option<(String, String)>);

/// The model named on the command line: the preset `lower_body_3d`, or an exodyn model file
/// (`.toml`, read once).
pub fn load_model(name: &str) -> anyhow::Result<PipelineModel> {
    if is_toml(name) {
        let file = read_toml_model(Path::new(name))?;
        let (describe, digest) = (file.describe(), file.digest());
        return Ok((file.model, describe, Some(digest)));
    }
    if name.starts_with("sample:")
        || Path::new(name).extension().is_some_and(|e| e.eq_ignore_ascii_case("urdf"))
    {
        let m = super::model::load_model(name)?;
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

/// `exodyn id` on a model preset with a GRF .mot and `--apply` (the gait pipeline).
fn run_preset(args: Args) -> anyhow::Result<()> {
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
    let mut reactions = args.reactions.as_ref().map(|_| {
        exodyn_kinetics::joint_reactions::ReactionTable::new(&model, args.reactions_frame)
    });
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
                .solve(&model, &q[k], &v, &a, &ext, args.reactions_frame)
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
    write_atomic(
        &args.output,
        exodyn_mocap::write_sto(&table, &prov.sto_lines())?.as_bytes(),
        args.force,
    )?;
    println!(
        "ID: {} rows, {} generalized forces; wrote {}",
        table.n_rows(),
        table.n_columns(),
        args.output.display()
    );
    if let (Some(path), Some(r)) = (&args.reactions, &reactions) {
        write_reactions(path, r, &prov.sto_lines(), args.force)?;
        println!(
            "  joint reactions of {} joints ({} axes); wrote {}",
            model.joints().len(),
            args.reactions_frame.name(),
            path.display()
        );
    }
    Ok(())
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

/// The demo's pendulum: one OpenSim body on a PinJoint (mass 2 kg, centre of mass 0.6 m below
/// the pin, Izz 0.05 kg m² about it).
const DEMO_OSIM: &str = r#"<OpenSimDocument Version="40000"><Model name="pendulum"><Ground name="ground"/>
<gravity>0 -9.80665 0</gravity>
<BodySet><objects><Body name="rod"><mass>2</mass><mass_center>0 -0.6 0</mass_center>
<inertia>0.05 0.01 0.05 0 0 0</inertia></Body></objects></BodySet>
<JointSet><objects><PinJoint name="pin"><socket_parent_frame>/ground</socket_parent_frame>
<socket_child_frame>/bodyset/rod</socket_child_frame>
<coordinates><Coordinate name="swing"/></coordinates></PinJoint></objects></JointSet>
</Model></OpenSimDocument>
"#;

/// `exodyn demo` part: an OpenSim pendulum swung along q = 30° sin 2πt (100 Hz), through the
/// `.osim` reader and the OpenSim-compatible ID pipeline, against the closed form
/// τ = (I + m l²) q̈ + m g l sin q.
pub fn demo_part(dir: &Path) -> anyhow::Result<String> {
    let model_path = dir.join("pendulum.osim");
    std::fs::write(&model_path, DEMO_OSIM)?;
    let osim = exodyn_model::osim::read(&model_path)?;
    let model = osim.spec.compile()?;
    let w = 2.0 * std::f64::consts::PI;
    let mut coords = Table::new("pendulum_ik", vec!["swing".into()], true);
    for i in 0..=200 {
        let t = i as f64 / 100.0;
        coords.push_row(t, &[30.0 * (w * t).sin()])?;
    }
    let ik_path = dir.join("pendulum_ik.mot");
    write_atomic(&ik_path, write_sto(&coords, &[])?.as_bytes(), true)?;
    let settings = CoordinateIdSettings {
        start: Some(0.5),
        end: Some(1.5),
        mode: DerivativeMode::OpenSimCompat,
        ..Default::default()
    };
    let r = coordinate_inverse_dynamics(&osim, &model, &coords, None, &settings)?;
    let a = 30f64.to_radians();
    let worst = r
        .time
        .iter()
        .zip(&r.values)
        .map(|(t, v)| {
            let (q, qdd) = (a * (w * t).sin(), -a * w * w * (w * t).sin());
            (v - ((0.05 + 2.0 * 0.36) * qdd + 2.0 * 9.80665 * 0.6 * q.sin())).abs()
        })
        .fold(0.0, f64::max);
    let mut table = Table::new("Inverse Dynamics Generalized Forces", r.labels.clone(), false);
    for (t, v) in r.time.iter().zip(&r.values) {
        table.push_row(*t, std::slice::from_ref(v))?;
    }
    let out = dir.join("pendulum_id.sto");
    let prov = Provenance::for_this_run().unit("moment", "N m").setting("mode", "opensim-compat");
    write_atomic(&out, write_sto(&table, &prov.sto_lines())?.as_bytes(), true)?;
    Ok(format!(
        "OpenSim pendulum ({}): {} frames through the .osim reader and the OpenSim-compatible ID; max |τ − closed form| = {worst:.1e} N m; wrote {}",
        model_path.display(),
        r.time.len(),
        out.display()
    ))
}
