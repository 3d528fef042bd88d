//! `exodyn scale --setup subject01_Setup_Scale.xml -o scaled.toml`: scales a generic OpenSim
//! model to a subject as OpenSim's Scale tool does (measurement-based factors from a static
//! trial's marker-pair distances, manual factors, `scaling_order`, masses to the subject's mass),
//! writing the scaled model in exodyn's TOML format and a table of scale factors.
//!
//! Paths in the setup are relative to the setup file; `--model`, `--markers`, `--static` and
//! `--mass` override the setup's generic model, marker set, static trial(s) and subject mass.
//! When the setup's `MarkerPlacer` is applied (and `--no-placement` is not given), the markers
//! are then placed as OpenSim's marker placer does: the static pose is fitted to the averaged
//! static frame and every non-fixed marker is moved onto its experimental position; the static
//! pose is written to `<output stem>.static.sto`. Otherwise the markers are the generic ones
//! scaled with their bodies (OpenSim's `ModelScaler` output model).

use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::Context;
use exodyn_kinetics::marker_placement::{
    average_frames, move_markers, solve_static_pose, task_goals,
};
use exodyn_kinetics::scale_factors::{PosedModel, ScaleFactors, scale_factors};
use exodyn_kinetics::scale_setup::ScaleSetup;
use exodyn_mocap::{Table, read_trc, write_sto};
use exodyn_model::ModelSpec;
use exodyn_model::format::toml::write as write_toml;
use exodyn_model::osim;
use exodyn_model::scale::{ScaleOptions, scale_model};
use exodyn_report::{OutputSet, Provenance};

use crate::exit::UsageError;

/// Arguments of `exodyn scale`.
#[derive(clap::Args)]
pub struct Args {
    /// OpenSim Scale tool setup file (<ScaleTool>); its file names are relative to its folder.
    #[arg(long)]
    pub setup: PathBuf,
    /// Generic model (.osim), instead of the setup's GenericModelMaker/model_file.
    #[arg(long)]
    pub model: Option<PathBuf>,
    /// OpenSim MarkerSet file added to the generic model (same-named markers replaced), instead
    /// of the setup's marker_set_file.
    #[arg(long)]
    pub markers: Option<PathBuf>,
    /// Static trial (.trc) for the measurements, instead of the setup's ModelScaler/marker_file.
    #[arg(long = "static")]
    pub static_trial: Option<PathBuf>,
    /// Subject mass [kg], instead of the setup's <mass>; the scaled model's total mass.
    #[arg(long, value_parser = super::cli_values::body_mass)]
    pub mass: Option<f64>,
    /// Output: the scaled model, as OpenSim 4 XML if the name ends in `.osim` (OpenSim opens
    /// it), else in exodyn TOML (provenance in its leading comments). The scale factors go to
    /// `<output stem>.scale.csv` beside it, with a JSON provenance sidecar.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Skip marker placement even if the setup's MarkerPlacer is applied.
    #[arg(long)]
    pub no_placement: bool,
    /// Replace existing output files.
    #[arg(long)]
    pub force: bool,
}

/// Runs `exodyn scale`.
pub fn run(args: Args) -> anyhow::Result<()> {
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
        Some((static_pose, moved, removed, frame.frames))
    } else {
        None
    };

    // outputs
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
    let mut model_text = String::new();
    let is_osim = args.output.extension().is_some_and(|e| e.eq_ignore_ascii_case("osim"));
    if is_osim {
        // OpenSim XML (provenance in its leading comment), which OpenSim 4 opens
        let written = osim::write(
            &scaled,
            &osim::WriteOptions {
                coordinates: &generic.coordinates,
                couplings: &generic.couplings,
                fixed_markers: &fixed,
                comment_lines: &prov.sto_lines(),
            },
        )
        .with_context(|| format!("writing {}", args.output.display()))?;
        for n in &written.notes {
            eprintln!("note: {n}");
        }
        model_text = written.text;
    } else {
        for line in prov.sto_lines() {
            let _ = writeln!(model_text, "# {line}");
        }
        model_text.push_str(&write_toml(&scaled));
    }
    // the model, its factor table with sidecar and the static pose: written together
    let mut out = OutputSet::new(args.force);
    out.add(&args.output, model_text)?;
    let table = args.output.with_extension("scale.csv");
    let factors_csv = factor_table(&factors, &setup);
    let table_sidecar = exodyn_report::sidecar_json(&table, factors_csv.as_bytes(), &prov);
    out.add(&table, factors_csv)?;

    let mut wrote = format!("{} and {} (+ .json)", args.output.display(), table.display());
    if let Some((sp, _, _, _)) = &placement {
        let mut t = Table::new(
            "static pose",
            sp.coordinates.iter().map(|(n, _)| n.clone()).collect(),
            false,
        );
        t.time.push(mp.time_range[0]);
        t.data.extend(sp.coordinates.iter().map(|(_, v)| *v));
        let path = args.output.with_extension("static.sto");
        out.add(&path, write_sto(&t, &prov.sto_lines())?)?;
        wrote =
            format!("{}, {}, {} (+ .json)", args.output.display(), path.display(), table.display());
    }
    // the table's sidecar, renamed last, is the set's commit marker
    out.add(PathBuf::from(format!("{}.json", table.display())), table_sidecar)?;
    out.commit()?;
    print!("{}", summary(&setup, &generic.spec, &scaled, &factors, &scaled_posed, mass));
    match &placement {
        Some((sp, moved, removed, (a, b))) => {
            println!(
                "marker placement: static pose fitted to frames {}..{} ({} markers, {} coordinate tasks), marker error RMS {:.2} mm, max {:.2} mm ({}); {} markers moved{}",
                a + 1,
                b + 1,
                sp.markers_used,
                mp.tasks
                    .iter()
                    .filter(|t| matches!(
                        t,
                        exodyn_kinetics::scale_setup::IkTask::Coordinate { apply: true, .. }
                    ))
                    .count(),
                sp.rms_m * 1e3,
                sp.max_m.0 * 1e3,
                sp.max_m.1,
                moved.len(),
                if removed.is_empty() {
                    String::new()
                } else {
                    format!(", {} not in the trial removed ({})", removed.len(), removed.join(", "))
                }
            );
        }
        None => println!("note: marker placement not done; markers are scaled with their bodies"),
    }
    if placement.is_some() && mp.max_marker_movement >= 0.0 {
        println!(
            "warning: max_marker_movement {} m is not checked (markers were averaged regardless)",
            mp.max_marker_movement
        );
    }
    println!("wrote {wrote}");
    Ok(())
}

/// Where a body's factors came from: the last step of `scaling_order` that set it.
fn source_of(body: &str, factors: &ScaleFactors, setup: &ScaleSetup) -> String {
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
fn factor_table(factors: &ScaleFactors, setup: &ScaleSetup) -> String {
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

/// The stdout summary: factors per body, marker-pair distances before and after, masses.
fn summary(
    setup: &ScaleSetup,
    generic: &ModelSpec,
    scaled: &ModelSpec,
    factors: &ScaleFactors,
    after: &PosedModel,
    mass: Option<f64>,
) -> String {
    let mut s = String::new();
    let total = |m: &ModelSpec| m.segments.iter().map(|x| x.mass).sum::<f64>();
    let _ = writeln!(
        s,
        "scale {} ({} segments, {} markers)",
        setup.name,
        generic.segments.len(),
        generic.frames.len()
    );
    if let Some((a, b)) = factors.frames {
        let [t0, t1] = setup.model_scaler.time_range;
        let _ = writeln!(
            s,
            "static trial: frames {}..{} ({} frames, {t0}–{t1} s)",
            a + 1,
            b + 1,
            b - a + 1
        );
    }
    let _ = writeln!(s, "\nscale factors (x, y, z):");
    for f in &factors.scales {
        let v = f.factors;
        let _ = writeln!(
            s,
            "  {:<10} {:.6} {:.6} {:.6}  {}",
            f.segment,
            v.x,
            v.y,
            v.z,
            source_of(&f.segment, factors, setup)
        );
    }
    let _ = writeln!(
        s,
        "\nmarker-pair distances in the default pose [mm] (error = model − static trial):"
    );
    let _ = writeln!(
        s,
        "  {:<8} {:<24} {:>9} {:>9} {:>8} {:>9} {:>8}",
        "measure", "pair", "trial", "generic", "error", "scaled", "error"
    );
    let (mut rms_before, mut rms_after, mut n) = (0.0, 0.0, 0usize);
    for m in &factors.measurements {
        for p in &m.pairs {
            let [a, b] = &p.markers;
            let after_m = after.distance(a, b).unwrap_or(f64::NAN);
            let (e0, e1) = (p.model_m - p.experimental_m, after_m - p.experimental_m);
            rms_before += e0 * e0;
            rms_after += e1 * e1;
            n += 1;
            let _ = writeln!(
                s,
                "  {:<8} {:<24} {:>9.2} {:>9.2} {:>8.2} {:>9.2} {:>8.2}",
                m.name,
                format!("{a}–{b}"),
                p.experimental_m * 1e3,
                p.model_m * 1e3,
                e0 * 1e3,
                after_m * 1e3,
                e1 * 1e3
            );
        }
    }
    if n > 0 {
        let _ = writeln!(
            s,
            "  RMS error over {n} pairs: generic {:.2} mm, scaled {:.2} mm",
            (rms_before / n as f64).sqrt() * 1e3,
            (rms_after / n as f64).sqrt() * 1e3
        );
    }
    let _ = writeln!(
        s,
        "\nmass: generic {:.4} kg → scaled {:.4} kg{}",
        total(generic),
        total(scaled),
        if mass.is_some() { "" } else { " (no subject mass given: not normalised)" }
    );
    for w in &factors.warnings {
        let _ = writeln!(s, "warning: {w}");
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
