//! `exodyn id --model M --coordinates ik.mot [--grf grf.mot --apply SEGMENT=PREFIX ...]
//! [--lowpass-hz F] [--start T --end T] -o id.sto`: model-based inverse dynamics of a trial:
//! velocities and accelerations by central differences on the joint manifolds, ground
//! reactions applied at their centre of pressure to the segment named by `--apply`, the
//! engine's RNEA; output columns `<dof>_moment` (rotational) / `<dof>_force` (translational),
//! the floating base's six being the residuals. Model and load sources are resolved in
//! [`load_model`] and [`read_loads`], so other formats (.osim, ExternalLoads .xml) can be added
//! there.

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use exodyn_kinetics::configuration_rates::configuration_rates;
use exodyn_kinetics::model_dynamics::{ExternalLoad, ModelInverseDynamics};
use exodyn_model::{JointModel, Model};
use exodyn_report::{Provenance, write_atomic};
use exodyn_signal::ZeroLag;
use nalgebra::Vector3;

use crate::exit::UsageError;

/// Arguments of `exodyn id`.
#[derive(clap::Args)]
pub struct Args {
    /// Model: the preset `lower_body_3d` (coordinates as `exodyn ik` writes them).
    #[arg(long)]
    pub model: String,
    /// Coordinates (.mot/.sto with the model's q names, rad and m, as `exodyn ik` writes).
    #[arg(long)]
    pub coordinates: PathBuf,
    /// Ground reactions (.mot, OpenSim columns <prefix>vx..vz, px..pz, and optionally
    /// <prefix-without-force_>torque_x..z), same lab frame as the coordinates.
    #[arg(long)]
    pub grf: Option<PathBuf>,
    /// Which load goes to which segment: SEGMENT=PREFIX, e.g. foot_r=ground_force_ (repeatable).
    #[arg(long)]
    pub apply: Vec<String>,
    /// Low-pass cut-off for the coordinates (and the loads) [Hz]; quaternions are filtered per
    /// component and renormalised. Default: none.
    #[arg(long)]
    pub lowpass_hz: Option<f64>,
    /// First time to write [s].
    #[arg(long)]
    pub start: Option<f64>,
    /// Last time to write [s].
    #[arg(long)]
    pub end: Option<f64>,
    /// Output .sto.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Replace an existing output file.
    #[arg(long)]
    pub force: bool,
}

/// The model named on the command line.
pub fn load_model(name: &str) -> anyhow::Result<Model> {
    match name {
        "lower_body_3d" => Ok(exodyn_kinetics::presets::lower_body_3d().compile()?),
        other => {
            Err(UsageError(format!("--model {other}: the available model is lower_body_3d")).into())
        }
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
) -> anyhow::Result<Vec<LoadSeries>> {
    let t = exodyn_mocap::io::read_table(path)
        .with_context(|| format!("reading {}", path.display()))?;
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
            .ok_or_else(|| UsageError(format!("--apply {a}: the model has no segment {seg}")))?;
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

/// Runs `exodyn id`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let model = load_model(&args.model)?;
    if args.grf.is_some() && args.apply.is_empty() {
        return Err(UsageError("--grf needs at least one --apply SEGMENT=PREFIX".into()).into());
    }
    let coords = exodyn_mocap::io::read_table(&args.coordinates)
        .with_context(|| format!("reading {}", args.coordinates.display()))?;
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
        Some(g) => read_loads(&model, g, &args.apply, &coords.time)?,
        None => Vec::new(),
    };
    let cols: Vec<String> = model
        .joints()
        .iter()
        .flat_map(|j| {
            let translational: Vec<bool> = match j.model {
                JointModel::Free => vec![true, true, true, false, false, false],
                JointModel::Prismatic { .. } => vec![true],
                JointModel::Planar => vec![true, true, false],
                _ => vec![false; j.nv],
            };
            (0..j.nv).map(move |k| (j.v_offset + k, translational.get(k).copied().unwrap_or(false)))
        })
        .map(|(d, tr)| format!("{}_{}", model.dof_names()[d], if tr { "force" } else { "moment" }))
        .collect();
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
        let tau =
            id.solve(&model, &q[k], &v, &a, &ext).with_context(|| format!("row at t = {t} s"))?;
        table.push_row(t, tau)?;
    }
    let mut prov = Provenance::for_this_run()
        .unit("moments", "N m")
        .unit("forces", "N")
        .setting("model", &args.model)
        .setting("coordinate_lowpass", args.lowpass_hz.map_or("none".into(), |f| format!("4th-order zero-lag Butterworth {f} Hz")))
        .setting("apply", args.apply.join(" "))
        .convention("generalized forces along each DOF (what the joint applies to the child segment); the floating base's are residuals");
    prov.add_input(&args.coordinates)?;
    if let Some(g) = &args.grf {
        prov.add_input(g)?;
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
    Ok(())
}
