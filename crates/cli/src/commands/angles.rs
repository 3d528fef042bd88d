//! `exodyn angles TRIAL -o angles.sto`: segment frames from marker triads and their Cardan
//! (or Euler) angles relative to each other, the lab or the progression frame (seed 001).

use crate::exit::UsageError;
use anyhow::{Context, bail};
use exodyn_gait::trial_analysis::{GaitOptions, marker_trajectory};
use exodyn_kinetics::cardan::Sequence;
use exodyn_kinetics::segment_angles::{
    AngleDef, AngleSet, Reference, SegmentDef, SignedAxis, frame_from_points, plug_in_gait,
    progression_frame, relative_angles, seed001,
};
use exodyn_mocap::Table;
use exodyn_report::Provenance;
use nalgebra::{Matrix3, Vector3};
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// Arguments of `exodyn angles`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Trial: .c3d or .trc.
    pub trial: PathBuf,
    /// Output STO: time and three angle columns per angle (`<name>_1_<axis>`, `_2_`, `_3_`), deg.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Segment and angle definitions: `pig` (Plug-in Gait markers), `seed001` (seed 001's Table 1
    /// markers) or a TOML file (docs/file-formats.md, "Segment angle definitions").
    #[arg(long, default_value = "pig", value_name = "pig|seed001|FILE.toml")]
    pub segments: String,
    /// Rotation sequence of every angle (mobile axes, e.g. XYZ, ZXY, XYX); default: each angle's
    /// own (XYZ for the presets, as seed 001).
    #[arg(long)]
    pub sequence: Option<String>,
    /// The lab's vertical (up) axis, for the progression frame. Default: z for C3D, y for TRC.
    #[arg(long, value_name = "x|y|z")]
    pub vertical: Option<String>,
    /// Fill marker gaps of at most N frames with a cubic spline (longer gaps give NaN angles).
    #[arg(long, default_value_t = 10, value_name = "N")]
    pub fill_gaps: usize,
    /// Low-pass cut-off [Hz] of the markers (4th-order zero-lag Butterworth; seed 001: 5 Hz).
    /// Default: no filtering.
    #[arg(long = "lowpass-hz", alias = "filter-hz", value_name = "HZ")]
    pub filter_hz: Option<f64>,
    /// Overwrite the output.
    #[arg(long)]
    pub force: bool,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct DefsToml {
    sequence: Option<String>,
    progression: Option<String>,
    #[serde(default)]
    segment: Vec<SegmentToml>,
    #[serde(default)]
    angle: Vec<AngleToml>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SegmentToml {
    name: String,
    origin: Vec<String>,
    axis: Vec<String>,
    plane: Vec<String>,
    primary: String,
    secondary: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct AngleToml {
    name: String,
    segment: String,
    reference: String,
    sequence: Option<String>,
}

fn sequence(text: &str, what: &str) -> anyhow::Result<Sequence> {
    Sequence::parse(text).ok_or_else(|| {
        anyhow::anyhow!("{what}: unknown rotation sequence `{text}` (hint: XYZ, XZY, YXZ, YZX, ZXY, ZYX, XYX, XZX, YXY, YZY, ZXZ, ZYZ)")
    })
}

/// Reads a definitions file.
fn read_defs(path: &Path) -> anyhow::Result<AngleSet> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("{}: cannot read the segment definitions", path.display()))?;
    let d: DefsToml = toml::from_str(&text).map_err(|e| {
        let (line, col) = e.span().map_or((0, 0), |s| line_col(&text, s.start));
        anyhow::anyhow!("{}:{line}:{col}: {}", path.display(), e.message())
    })?;
    let file = path.display();
    let default_seq = match &d.sequence {
        Some(s) => sequence(s, &format!("{file}: sequence"))?,
        None => Sequence::XYZ,
    };
    let mut segments = Vec::new();
    for s in &d.segment {
        let axis = |t: &str, which: &str| {
            SignedAxis::parse(t).ok_or_else(|| {
                anyhow::anyhow!(
                    "{file}: segment `{}`: {which} `{t}`: give x, y, z, -x, -y or -z",
                    s.name
                )
            })
        };
        for (k, v) in [("origin", &s.origin), ("axis", &s.axis), ("plane", &s.plane)] {
            if v.is_empty() {
                bail!("{file}: segment `{}`: `{k}` lists no marker", s.name);
            }
        }
        segments.push(SegmentDef {
            name: s.name.clone(),
            origin: s.origin.clone(),
            axis_point: s.axis.clone(),
            plane_point: s.plane.clone(),
            primary: axis(&s.primary, "primary")?,
            secondary: axis(&s.secondary, "secondary")?,
        });
    }
    let progression = d.progression.clone().or_else(|| segments.first().map(|s| s.name.clone()));
    let mut angles = Vec::new();
    for a in &d.angle {
        let reference = match a.reference.as_str() {
            "lab" => Reference::Lab,
            "progression" => Reference::Progression(progression.clone().unwrap_or_default()),
            other => Reference::Segment(other.to_string()),
        };
        let seq = match &a.sequence {
            Some(s) => sequence(s, &format!("{file}: angle `{}`", a.name))?,
            None => default_seq,
        };
        angles.push(AngleDef {
            name: a.name.clone(),
            segment: a.segment.clone(),
            reference,
            sequence: seq,
        });
    }
    if angles.is_empty() {
        bail!(
            "{file}: no [[angle]] is defined (hint: add [[angle]] tables naming a segment and a reference)"
        );
    }
    Ok(AngleSet { segments, angles })
}

fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

/// Runs `exodyn angles`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let seq_override = match &args.sequence {
        Some(s) => Some(Sequence::parse(s).ok_or_else(|| {
            UsageError(format!("--sequence {s}: give one of XYZ, XZY, YXZ, YZX, ZXY, ZYX, XYX, XZX, YXY, YZY, ZXZ, ZYZ"))
        })?),
        None => None,
    };
    let mut set = match args.segments.as_str() {
        "pig" => plug_in_gait(Sequence::XYZ),
        "seed001" => seed001(Sequence::XYZ),
        file => read_defs(Path::new(file))?,
    };
    if let Some(s) = seq_override {
        for a in &mut set.angles {
            a.sequence = s;
        }
    }
    for a in &set.angles {
        let known = |n: &str| set.segments.iter().any(|s| s.name == n);
        let reference = match &a.reference {
            Reference::Segment(n) | Reference::Progression(n) => Some(n),
            Reference::Lab => None,
        };
        for n in std::iter::once(&a.segment).chain(reference) {
            if !known(n) {
                bail!(
                    "{}: angle `{}` names segment `{n}`, which is not defined (segments: {})",
                    args.segments,
                    a.name,
                    set.segments.iter().map(|s| s.name.as_str()).collect::<Vec<_>>().join(", ")
                );
            }
        }
    }
    let trial = super::gait::read_any_trial(&args.trial)?;
    let preset = matches!(args.segments.as_str(), "pig" | "seed001");
    let mut dropped = Vec::new();
    if preset {
        // a preset's segments whose markers the trial lacks are left out, with the angles
        // that use them (a lower-body trial has no trunk markers)
        let has = |m: &String| {
            trial.markers.labels.iter().any(|l| {
                l == m || l.rsplit(':').next().is_some_and(|s| s.trim().eq_ignore_ascii_case(m))
            })
        };
        let (keep, drop): (Vec<_>, Vec<_>) = set
            .segments
            .into_iter()
            .partition(|s| s.origin.iter().chain(&s.axis_point).chain(&s.plane_point).all(has));
        set.segments = keep;
        dropped = drop.iter().map(|s| s.name.clone()).collect();
        let known = |n: &str| set.segments.iter().any(|s| s.name == n);
        set.angles.retain(|a| {
            known(&a.segment)
                && match &a.reference {
                    Reference::Segment(n) | Reference::Progression(n) => known(n),
                    Reference::Lab => true,
                }
        });
        if set.angles.is_empty() {
            bail!(
                "{}: the trial has none of the markers of the `{}` preset's segments (markers: {}); give a definitions file with --segments",
                args.trial.display(),
                args.segments,
                trial.markers.labels.join(", ")
            );
        }
    }
    let is_c3d = args.trial.extension().is_some_and(|e| e.eq_ignore_ascii_case("c3d"));
    let up = match args.vertical.as_deref() {
        Some("x") => 0,
        Some("y") => 1,
        Some("z") => 2,
        Some(o) => return Err(UsageError(format!("--vertical {o}: give x, y or z")).into()),
        None if is_c3d => 2,
        None => 1,
    };
    if let Some(f) = args.filter_hz
        && !(f.is_finite() && f > 0.0)
    {
        return Err(UsageError(format!("--filter-hz {f}: give a positive cut-off in Hz")).into());
    }
    let opts = GaitOptions {
        lowpass_hz: args.filter_hz,
        max_gap_frames: args.fill_gaps,
        ..Default::default()
    };
    let n = trial.markers.n_frames;
    // every marker the definitions use, read once (metres, gaps filled, filtered)
    let mut warnings = Vec::new();
    let mut traj: Vec<(String, Vec<[f64; 3]>)> = Vec::new();
    for s in &set.segments {
        for m in s.origin.iter().chain(&s.axis_point).chain(&s.plane_point) {
            if traj.iter().any(|(k, _)| k == m) {
                continue;
            }
            let Some((_, t)) =
                marker_trajectory(&trial, std::slice::from_ref(m), &opts, &mut warnings)?
            else {
                bail!(
                    "{}: marker `{m}` (segment `{}`) is not in the trial (markers: {}); rename it in the definitions or choose another --segments",
                    args.trial.display(),
                    s.name,
                    trial.markers.labels.join(", ")
                );
            };
            traj.push((m.clone(), t));
        }
    }
    let point = |names: &[String], f: usize| -> Vector3<f64> {
        let mut p = Vector3::zeros();
        for nm in names {
            let t = &traj.iter().find(|(k, _)| k == nm).map(|x| &x.1);
            let v = t.map_or([f64::NAN; 3], |t| t[f]);
            p += Vector3::from(v);
        }
        p / names.len() as f64
    };
    let time = |f: usize| (f + trial.first_frame.saturating_sub(1)) as f64 / trial.rate_hz;
    // segment frames per frame
    let mut frames: Vec<Vec<Option<Matrix3<f64>>>> = Vec::with_capacity(set.segments.len());
    for s in &set.segments {
        let mut v = Vec::with_capacity(n);
        for f in 0..n {
            let r = frame_from_points(
                s,
                point(&s.origin, f),
                point(&s.axis_point, f),
                point(&s.plane_point, f),
            )
            .map_err(|e| {
                anyhow::anyhow!(
                    "{}: frame {} (t = {:.4} s): {e}",
                    args.trial.display(),
                    f + trial.first_frame.max(1),
                    time(f)
                )
            })?;
            v.push(r);
        }
        frames.push(v);
    }
    let seg_index = |n: &str| set.segments.iter().position(|s| s.name == n);
    let mut lab_up = Vector3::zeros();
    lab_up[up] = 1.0;
    let mut progression: Vec<(String, Matrix3<f64>)> = Vec::new();
    for a in &set.angles {
        if let Reference::Progression(seg) = &a.reference
            && !progression.iter().any(|(k, _)| k == seg)
        {
            let i = seg_index(seg).unwrap_or(0);
            let s = &set.segments[i];
            let path: Vec<Vector3<f64>> = (0..n).map(|f| point(&s.origin, f)).collect();
            let r = progression_frame(&path, lab_up).ok_or_else(|| {
                anyhow::anyhow!(
                    "{}: the origin of segment `{seg}` does not move horizontally (or has no valid frames), so no progression direction; use angles to the lab",
                    args.trial.display()
                )
            })?;
            progression.push((seg.clone(), r));
        }
    }
    let axis = |k: usize| ["x", "y", "z"][k];
    let mut columns = Vec::new();
    for a in &set.angles {
        let ax = a.sequence.axes();
        for (k, i) in ax.iter().enumerate() {
            columns.push(format!("{}_{}_{}", a.name, k + 1, axis(*i)));
        }
    }
    let mut table = Table::new("Segment angles", columns, true);
    let mut missing = vec![0usize; set.angles.len()];
    #[allow(clippy::needless_range_loop)] // f indexes every segment's frames and the time
    for f in 0..n {
        table.time.push(time(f));
        for (ai, a) in set.angles.iter().enumerate() {
            let distal = seg_index(&a.segment).and_then(|i| frames[i][f].as_ref());
            let refm = match &a.reference {
                Reference::Lab => Some(Matrix3::identity()),
                Reference::Segment(s) => seg_index(s).and_then(|i| frames[i][f]),
                Reference::Progression(s) => progression.iter().find(|(k, _)| k == s).map(|x| x.1),
            };
            let ang = relative_angles(a.sequence, refm.as_ref(), distal);
            if ang[0].is_nan() {
                missing[ai] += 1;
            }
            table.data.extend(ang.iter().map(|x| x.to_degrees()));
        }
    }
    let mut prov = Provenance::for_this_run();
    prov.add_input(&args.trial)
        .with_context(|| format!("{}: cannot read", args.trial.display()))?;
    if !preset {
        prov.add_input(Path::new(&args.segments))
            .with_context(|| format!("{}: cannot read", args.segments))?;
    }
    let mut prov = prov
        .unit("angles", "deg")
        .setting("segments", &args.segments)
        .setting("fill_gaps_frames", args.fill_gaps)
        .setting("filter_hz", args.filter_hz.map_or("none".into(), |f| f.to_string()))
        .setting("vertical", axis(up))
        .convention("angles of the segment relative to the reference: R_rel = R_ref^T R_seg decomposed over mobile axes, R = R_a(1) R_b(2) R_c(3); columns <angle>_<k>_<axis>");
    for s in &set.segments {
        prov = prov.setting(
            &format!("segment.{}", s.name),
            format!(
                "origin {}, {}{} to {}, {}{} towards {}",
                s.origin.join("+"),
                if s.primary.negative { "-" } else { "" },
                axis(s.primary.axis),
                s.axis_point.join("+"),
                if s.secondary.negative { "-" } else { "" },
                axis(s.secondary.axis),
                s.plane_point.join("+")
            ),
        );
    }
    for a in &set.angles {
        let r = match &a.reference {
            Reference::Lab => "lab".to_string(),
            Reference::Segment(s) => s.clone(),
            Reference::Progression(s) => format!("progression (from {s})"),
        };
        prov = prov.setting(
            &format!("angle.{}", a.name),
            format!("{} relative to {r}, {:?}", a.segment, a.sequence),
        );
    }
    for (s, r) in &progression {
        let x = r.column(0);
        prov = prov.setting(
            &format!("progression.{s}"),
            format!("x = ({:.4}, {:.4}, {:.4}) in the lab", x[0], x[1], x[2]),
        );
    }
    let text = exodyn_mocap::write_sto(&table, &prov.sto_lines())?;
    exodyn_report::write_atomic(&args.output, text.as_bytes(), args.force)?;
    for w in &warnings {
        eprintln!("warning: {w}");
    }
    if !dropped.is_empty() {
        eprintln!(
            "note: segments left out (their markers are not in the trial): {}",
            dropped.join(", ")
        );
    }
    println!(
        "{} angles of {} segments over {} frames of {} ({} Hz), deg",
        set.angles.len(),
        set.segments.len(),
        n,
        args.trial.display(),
        trial.rate_hz
    );
    for (a, m) in set.angles.iter().zip(&missing) {
        let r = match &a.reference {
            Reference::Lab => "lab".to_string(),
            Reference::Segment(s) => s.clone(),
            Reference::Progression(_) => "progression".to_string(),
        };
        let note = if *m > 0 { format!(", {m} frames missing") } else { String::new() };
        println!("  {:<20} {} / {r}, {:?}{note}", a.name, a.segment, a.sequence);
    }
    println!("wrote {}", args.output.display());
    Ok(())
}
