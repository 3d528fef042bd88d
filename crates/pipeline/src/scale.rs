//! Scaling a generic OpenSim model to a subject as OpenSim's Scale tool does (`exodyn scale
//! --setup subject01_Setup_Scale.xml`): measurement-based factors from a static trial's
//! marker-pair distances, manual factors, `scaling_order`, masses to the subject's mass, then
//! optionally OpenSim's marker placer (the static pose fitted to the averaged static frame,
//! every non-fixed marker moved onto its experimental position). The result holds the scaled
//! model, its TOML text, the factor table and the static pose; the caller writes them.
//!
//! Paths in the setup are relative to the setup file; the options override the setup's
//! generic model, marker set, static trial(s) and subject mass. Lengths in m, masses in kg.

use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::Context;
use exodyn_kinetics::marker_placement::{
    StaticPose, average_frames, move_markers, solve_static_pose, task_goals,
};
use exodyn_kinetics::scale_factors::{PosedModel, ScaleFactors, scale_factors};
use exodyn_kinetics::scale_setup::ScaleSetup;
use exodyn_mocap::{Table, read_trc, write_sto};
use exodyn_model::ModelSpec;
use exodyn_model::format::toml::write as write_toml;
use exodyn_model::osim;
use exodyn_model::scale::{ScaleOptions, scale_model};
use exodyn_report::Provenance;

use crate::UsageError;

/// Options of a scaling run (`exodyn scale`, without its output paths).
#[derive(Debug, Clone, Default)]
pub struct ScaleRunOptions {
    /// OpenSim Scale setup (ScaleTool XML).
    pub setup: PathBuf,
    /// Generic model (.osim), overriding the setup's `GenericModelMaker/model_file`.
    pub model: Option<PathBuf>,
    /// Marker set (.xml), overriding the setup's `marker_set_file`.
    pub markers: Option<PathBuf>,
    /// Static trial (.trc), overriding the setup's `marker_file`s.
    pub static_trial: Option<PathBuf>,
    /// Subject mass [kg], overriding the setup's.
    pub mass: Option<f64>,
    /// Skip the marker placer even when the setup applies it.
    pub no_placement: bool,
}

/// What the marker placer did.
#[derive(Debug, Clone)]
pub struct Placement {
    /// The static pose fitted to the averaged static frame (coordinates in rad and m, marker
    /// errors in m).
    pub pose: StaticPose,
    /// Markers moved onto their experimental positions.
    pub moved: Vec<String>,
    /// Markers not in the trial, removed.
    pub removed: Vec<String>,
    /// First and last frame (0-based) of the static trial averaged.
    pub frames: (usize, usize),
}

/// The result of [`scale`].
pub struct ScaleRun {
    /// The setup read.
    pub setup: ScaleSetup,
    /// The generic model (with the marker set's markers).
    pub generic: ModelSpec,
    /// The scaled model (markers placed when [`ScaleRun::placement`] is `Some`).
    pub scaled: ModelSpec,
    /// The scale factors per body (dimensionless) and the marker-pair measurements [m].
    pub factors: ScaleFactors,
    /// The scaled model (before marker placement) in the default pose, for distances.
    pub scaled_posed: PosedModel,
    /// The subject mass used [kg] (`None`: masses not normalised).
    pub mass: Option<f64>,
    /// The marker placer's result, when it ran.
    pub placement: Option<Placement>,
    /// The provenance of the outputs (every input file digested).
    pub prov: Provenance,
    /// The scaled model as exodyn TOML, provenance as `#` comment lines on top.
    pub model_toml: String,
    /// The factor table, CSV `segment,sx,sy,sz,source`.
    pub factors_csv: String,
    /// The static pose as .sto (one row at the placer's first time), when placement ran.
    pub static_pose_sto: Option<String>,
    /// The generic model's coordinate settings (defaults, ranges, locks), for the .osim writer.
    pub coordinates: Vec<osim::OsimCoordinate>,
    /// The generic model's coordinate couplings, for the .osim writer.
    pub couplings: Vec<exodyn_model::CouplingSpec>,
    /// Markers whose OpenSim `fixed` flag is set (from the model and the marker set).
    pub fixed_markers: Vec<String>,
}

impl ScaleRun {
    /// The scaled model as OpenSim 4 XML (which OpenSim opens), provenance in its leading
    /// comment; the notes name what the writer left out.
    pub fn model_osim(&self) -> anyhow::Result<osim::Written> {
        Ok(osim::write(
            &self.scaled,
            &osim::WriteOptions {
                coordinates: &self.coordinates,
                couplings: &self.couplings,
                fixed_markers: &self.fixed_markers,
                comment_lines: &self.prov.sto_lines(),
            },
        )?)
    }
}

/// Scales the generic model of `args.setup` to the subject (see the module documentation).
pub fn scale(args: &ScaleRunOptions) -> anyhow::Result<ScaleRun> {
    let setup = ScaleSetup::read(&args.setup)?;
    if let Some(m) = args.mass
        && !(m.is_finite() && m > 0.0)
    {
        return Err(UsageError(format!("--mass {m}: give the subject's mass in kg (> 0)")).into());
    }
    let model_path = args.model.clone().or(setup.model_file.clone()).ok_or_else(|| {
        // the setup file's content is data: exit 1
        anyhow::anyhow!(
            "{}: the setup names no generic model (GenericModelMaker/model_file): name it there or pass --model",
            args.setup.display()
        )
    })?;
    let mut generic = osim::read(&model_path)
        .with_context(|| format!("generic model {}", model_path.display()))?;
    let marker_path = args.markers.clone().or(setup.marker_set_file.clone());
    // markers OpenSim's marker placer must not move (`fixed`), from the model and the marker set
    let mut fixed: Vec<String> = match std::fs::read_to_string(&model_path) {
        Ok(text) => osim::parse_marker_set(&text, &model_path.display().to_string())
            .map(|ms| ms.into_iter().filter(|m| m.fixed).map(|m| m.name).collect())
            .unwrap_or_default(),
        Err(_) => Vec::new(),
    };
    if let Some(p) = &marker_path {
        if !p.exists() {
            anyhow::bail!(
                "marker set file {} does not exist (hint: pass --markers FILE with the generic model's marker set)",
                p.display()
            );
        }
        let markers = osim::read_marker_set(p)?;
        osim::update_marker_set(&mut generic.spec, &markers, &p.display().to_string())?;
        for m in &markers {
            fixed.retain(|n| *n != m.name);
            if m.fixed {
                fixed.push(m.name.clone());
            }
        }
    }
    let ms = &setup.model_scaler;
    if !ms.apply {
        anyhow::bail!("{}: ModelScaler/apply is false, nothing to scale", args.setup.display());
    }
    let trial_path = args.static_trial.clone().or(ms.marker_file.clone());
    let trial = match &trial_path {
        Some(p) => Some(read_trc(p).with_context(|| format!("static trial {}", p.display()))?),
        None => None,
    };
    let pose: Vec<(String, f64)> =
        generic.coordinates.iter().map(|c| (c.name.clone(), c.default_value)).collect();
    let posed = PosedModel::new(&generic.spec, &pose)?;
    let factors = scale_factors(
        &generic.spec,
        &posed,
        ms,
        trial.as_ref().map(|(t, meta)| (t, meta.start_time_s)),
    )?;
    let mass = args.mass.or(setup.mass);
    let options = ScaleOptions {
        preserve_mass_distribution: ms.preserve_mass_distribution,
        subject_mass: mass,
    };
    let mut scaled = scale_model(&generic.spec, &factors.scales, &options)?;
    // OpenSim names the scaled model after the tool (the subject)
    if !setup.name.is_empty() {
        scaled.name = setup.name.clone();
    }
    let scaled_posed = PosedModel::new(&scaled, &pose)?;

    // marker placement (OpenSim's MarkerPlacer)
    let mp = &setup.marker_placer;
    let placement_trial = args.static_trial.clone().or(mp.marker_file.clone());
    let placement = if mp.apply && !args.no_placement {
        let p = placement_trial.as_ref().ok_or_else(|| {
            UsageError("the MarkerPlacer is applied but names no marker_file: pass --static or --no-placement".into())
        })?;
        if let Some(c) = &mp.coordinate_file {
            anyhow::bail!(
                "{}: the MarkerPlacer's coordinate_file {} is not supported (hint: empty it, or pass --no-placement)",
                args.setup.display(),
                c.display()
            );
        }
        let (trial, meta) = read_trc(p).with_context(|| format!("static trial {}", p.display()))?;
        let frame = average_frames(&trial, meta.start_time_s, mp.time_range)?;
        let (weights, goals) = task_goals(&mp.tasks, &pose)?;
        let locked: Vec<String> =
            generic.coordinates.iter().filter(|c| c.locked).map(|c| c.name.clone()).collect();
        let static_pose = solve_static_pose(&scaled, &pose, &locked, &frame, &weights, &goals)?;
        let model = scaled.compile().context("compiling the scaled model")?;
        let (placed, moved, removed) =
            move_markers(&scaled, &model, &static_pose.q, &frame, &fixed)?;
        scaled = placed;
        Some(Placement { pose: static_pose, moved, removed, frames: frame.frames })
    } else {
        None
    };

    // provenance of the outputs
    let mut prov = Provenance::for_this_run()
        .unit("length", "m")
        .unit("mass", "kg")
        .unit("inertia", "kg m^2 about the mass centre, segment axes")
        .unit("scale factor", "1")
        .setting("scaling_order", format!("{:?}", ms.scaling_order))
        .setting("time_range_s", format!("{} {}", ms.time_range[0], ms.time_range[1]))
        .setting("preserve_mass_distribution", ms.preserve_mass_distribution)
        .setting("subject_mass_kg", mass.map_or("not given".into(), |m| m.to_string()))
        .setting(
            "marker_placement",
            match &placement {
                Some(_) => format!(
                    "MarkerPlacer: static pose fitted to the trial averaged over {} {} s, non-fixed markers moved onto it",
                    mp.time_range[0], mp.time_range[1]
                ),
                None => "not done (markers scaled with their bodies)".into(),
            },
        )
        .convention("OpenSim ModelScaler semantics: factors along each body's own axes; lengths on a body scale with its factors, custom-joint translation functions with the parent body's");
    let placement_input = placement
        .as_ref()
        .and(placement_trial.as_ref())
        .filter(|p| Some(*p) != trial_path.as_ref());
    for p in [
        Some(&args.setup),
        Some(&model_path),
        marker_path.as_ref(),
        trial_path.as_ref(),
        placement_input,
    ]
    .into_iter()
    .flatten()
    {
        prov.add_input(p).with_context(|| format!("reading {} for provenance", p.display()))?;
    }
    let mut model_toml = String::new();
    for line in prov.sto_lines() {
        let _ = writeln!(model_toml, "# {line}");
    }
    model_toml.push_str(&write_toml(&scaled));
    let factors_csv = factor_table(&factors, &setup);
    let static_pose_sto = match &placement {
        Some(pl) => {
            let sp = &pl.pose;
            let mut t = Table::new(
                "static pose",
                sp.coordinates.iter().map(|(n, _)| n.clone()).collect(),
                false,
            );
            t.time.push(mp.time_range[0]);
            t.data.extend(sp.coordinates.iter().map(|(_, v)| *v));
            Some(write_sto(&t, &prov.sto_lines())?)
        }
        None => None,
    };
    Ok(ScaleRun {
        setup,
        generic: generic.spec.clone(),
        scaled,
        factors,
        scaled_posed,
        mass,
        placement,
        prov,
        model_toml,
        factors_csv,
        static_pose_sto,
        coordinates: generic.coordinates,
        couplings: generic.couplings,
        fixed_markers: fixed,
    })
}

/// Where a body's factors came from: the last step of `scaling_order` that set it.
pub fn source_of(body: &str, factors: &ScaleFactors, setup: &ScaleSetup) -> String {
    use exodyn_kinetics::scale_setup::ScalingStep;
    let mut src = "none".to_string();
    for step in &setup.model_scaler.scaling_order {
        match step {
            ScalingStep::Measurements => {
                for m in setup.model_scaler.measurements.iter().filter(|m| m.apply) {
                    let used =
                        factors.measurements.iter().any(|f| f.name == m.name && f.factor.is_some());
                    if used && m.bodies.iter().any(|b| b.body == body) {
                        src = format!("measurement {}", m.name);
                    }
                }
            }
            ScalingStep::ManualScale => {
                if setup.model_scaler.manual.iter().any(|m| m.apply && m.segment == body) {
                    src = "manual".into();
                }
            }
        }
    }
    src
}

/// CSV of the factors: `segment,sx,sy,sz,source`.
pub fn factor_table(factors: &ScaleFactors, setup: &ScaleSetup) -> String {
    let mut s = String::from("segment,sx,sy,sz,source\n");
    for f in &factors.scales {
        let _ = writeln!(
            s,
            "{},{:?},{:?},{:?},{}",
            f.segment,
            f.factors.x,
            f.factors.y,
            f.factors.z,
            source_of(&f.segment, factors, setup)
        );
    }
    s
}

/// The demo part: a synthetic subject (the `lower_body_3d` preset scaled by known factors) is
/// recorded as a static trial, and the preset is scaled back to it from marker-pair
/// measurements; writes `scale_static.trc` and `scale_subject.toml`.
pub fn demo_part(dir: &std::path::Path) -> anyhow::Result<String> {
    use exodyn_kinetics::presets::lower_body_3d;
    use exodyn_kinetics::scale_setup::{BodyScale, Measurement, ModelScalerSetup, ScalingStep};
    use exodyn_mocap::{LengthUnit, Markers, TrcMeta, Trial, write_trc};
    use exodyn_model::Vec3;
    use exodyn_model::scale::SegmentScale;
    let generic = lower_body_3d();
    let truth = [("pelvis", 1.05), ("thigh", 1.12), ("shank", 0.96), ("foot", 1.03)];
    let segments = |part: &str| -> Vec<String> {
        if part == "pelvis" {
            vec!["pelvis".into()]
        } else {
            vec![format!("{part}_r"), format!("{part}_l")]
        }
    };
    let mut scales = Vec::new();
    for (part, s) in truth {
        for seg in segments(part) {
            scales.push(SegmentScale { segment: seg, factors: Vec3::new(s, s, s) });
        }
    }
    let subject = scale_model(&generic, &scales, &ScaleOptions::default())?;
    // one second of standing at 100 Hz, in mm
    let posed = PosedModel::new(&subject, &[])?;
    let labels: Vec<String> = subject
        .frames
        .iter()
        .filter(|f| f.kind == exodyn_model::FrameKind::Marker)
        .map(|f| f.name.clone())
        .collect();
    let mut xyz = Vec::with_capacity(100 * labels.len() * 3);
    for _ in 0..100 {
        for l in &labels {
            let p = posed.position(l).unwrap_or_else(|| Vec3::new(f64::NAN, f64::NAN, f64::NAN))
                * 1000.0;
            xyz.extend([p.x, p.y, p.z]);
        }
    }
    let trial = Trial {
        rate_hz: 100.0,
        first_frame: 1,
        point_units: LengthUnit::Millimetre,
        markers: Markers { labels, xyz, residuals: Vec::new(), n_frames: 100 },
        analogs: None,
        force_plates: Vec::new(),
        events: Vec::new(),
        subject: Vec::new(),
    };
    std::fs::write(
        dir.join("scale_static.trc"),
        write_trc(&trial, &TrcMeta::for_trial(&trial, "scale_static.trc"))?,
    )?;
    let pairs = [
        ("pelvis", "RASI", "LASI"),
        ("thigh", "RTHI", "RKNE"),
        ("shank", "RTIB", "RANK"),
        ("foot", "RHEE", "RTOE"),
    ];
    let measurements = pairs
        .iter()
        .map(|(part, a, b)| Measurement {
            name: part.to_string(),
            apply: true,
            // one pair across the pelvis, one per side for the legs
            pairs: if *part == "pelvis" {
                vec![[a.to_string(), b.to_string()]]
            } else {
                vec![
                    [a.to_string(), b.to_string()],
                    [a.replacen('R', "L", 1), b.replacen('R', "L", 1)],
                ]
            },
            bodies: segments(part)
                .into_iter()
                .map(|body| BodyScale { body, axes: [true; 3] })
                .collect(),
            line: 0,
        })
        .collect();
    let setup = ModelScalerSetup {
        apply: true,
        scaling_order: vec![ScalingStep::Measurements],
        measurements,
        manual: Vec::new(),
        marker_file: None,
        time_range: [0.0, 0.5],
        preserve_mass_distribution: false,
        output_model_file: None,
        output_scale_file: None,
    };
    let generic_posed = PosedModel::new(&generic, &[])?;
    let factors = scale_factors(&generic, &generic_posed, &setup, Some((&trial, 0.0)))?;
    let scaled = scale_model(
        &generic,
        &factors.scales,
        &ScaleOptions { preserve_mass_distribution: false, subject_mass: None },
    )?;
    std::fs::write(dir.join("scale_subject.toml"), write_toml(&scaled))?;
    let mut out = String::from(
        "lower_body_3d preset scaled to a synthetic subject from marker-pair distances (scale_static.trc):\n",
    );
    let mut worst = 0.0f64;
    for (part, s) in truth {
        let m = factors
            .measurements
            .iter()
            .find(|m| m.name == part)
            .and_then(|m| m.factor)
            .ok_or_else(|| {
                anyhow::anyhow!("demo: measurement {part} not used: {:?}", factors.warnings)
            })?;
        worst = worst.max((m - s).abs());
        let _ = writeln!(out, "  {part:<7} measured {m:.6}  true {s:.6}");
    }
    let _ = write!(
        out,
        "largest factor error {worst:.1e}; scaled model: scale_subject.toml ({:.3} kg)",
        scaled.segments.iter().map(|s| s.mass).sum::<f64>()
    );
    Ok(out)
}
