//! Synthesis of the seed 003 leg (`exodyn linkage synth`): its ten link lengths (within
//! bounds) fitted to a target foot path relative to the hip and to hip/knee angle ranges
//! (NSGA-II, then a compass-search polish).

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use exodyn_linkage::Vec2;
use exodyn_linkage::presets::{LegGeometry, LegMasses, seed003_leg};
use exodyn_linkage::synthesis::{SynthesisResult, SynthesisSettings, SynthesisTarget, synthesize};
use exodyn_report::Provenance;

use crate::UsageError;

/// Options of `exodyn linkage synth`.
#[derive(Debug, Clone)]
pub struct SynthOptions {
    /// Target foot path: a CSV with columns x,y [m] (ankle relative to hip), or Winter's
    /// Table A.2 CSV.
    pub target: PathBuf,
    /// Scale factor applied to the target path.
    pub scale: Option<f64>,
    /// The user's leg length [m] (scales the target by it over the target's largest reach).
    pub leg_length: Option<f64>,
    /// Target hip angle range `MIN,MAX` [deg].
    pub hip_range: String,
    /// Target knee angle range `MIN,MAX` [deg].
    pub knee_range: String,
    /// Each length varies within nominal × (1 ± bounds).
    pub bounds: f64,
    /// Crank positions per evaluation.
    pub steps: usize,
    /// NSGA-II population size.
    pub population: usize,
    /// NSGA-II generations.
    pub generations: usize,
    /// Random seed.
    pub seed: u64,
    /// Also make the fitted mechanism's TOML.
    pub save_mechanism: bool,
}

/// A fitted leg.
pub struct Synth {
    /// CSV: parameter, nominal, fitted, lower, upper [m].
    pub csv: String,
    /// Provenance of the CSV.
    pub provenance: Provenance,
    /// The fitted mechanism as TOML, when asked.
    pub mechanism_toml: Option<String>,
    /// Points of the target path.
    pub target_points: usize,
    /// The scale applied to it.
    pub scale: f64,
    /// Its stroke x, y [m] after scaling.
    pub target_stroke_m: (f64, f64),
    /// Nominal link lengths [m] ([`LegGeometry::LENGTH_NAMES`] order).
    pub nominal_lengths: [f64; 10],
    /// Fitted link lengths [m].
    pub fitted_lengths: [f64; 10],
    /// The synthesis' result (objectives of the fitted and nominal legs, evaluations).
    pub result: SynthesisResult,
}

fn parse_range(s: &str, name: &str) -> anyhow::Result<(f64, f64)> {
    let v: Vec<f64> = s
        .split(',')
        .map(|x| x.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| UsageError(format!("{name} must be MIN,MAX in degrees, got \"{s}\"")))?;
    match v.as_slice() {
        [a, b] if a.is_finite() && b.is_finite() && a < b => Ok((a.to_radians(), b.to_radians())),
        _ => Err(UsageError(format!("{name} must be MIN,MAX with MIN < MAX, got \"{s}\"")).into()),
    }
}

/// Reads a target path: plain x,y CSV or Winter Table A.2.
fn read_target(path: &Path) -> anyhow::Result<Vec<Vec2>> {
    let len =
        std::fs::metadata(path).with_context(|| format!("cannot read {}", path.display()))?.len();
    if len > 64 << 20 {
        bail!("{}: {len} bytes is too large for a target path", path.display());
    }
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    let mut out = Vec::new();
    if text.starts_with("TABLE A.2") {
        for (ln, line) in text.lines().enumerate().skip(4) {
            let f: Vec<&str> = line.split(',').collect();
            let Some(frame) = f.get(1).and_then(|s| s.trim().parse::<usize>().ok()) else {
                continue;
            };
            if !(28..97).contains(&frame) {
                continue;
            }
            let v = |i: usize| f.get(i).and_then(|s| s.trim().parse::<f64>().ok());
            match (v(31), v(10), v(34), v(13)) {
                (Some(ax), Some(hx), Some(ay), Some(hy)) => out.push(Vec2::new(ax - hx, ay - hy)),
                _ => bail!("{}: line {}: missing hip or ankle coordinates", path.display(), ln + 1),
            }
        }
    } else {
        let mut lines = text.lines().enumerate();
        let header = lines.next().map(|(_, h)| h).unwrap_or_default();
        let cols: Vec<&str> = header.split(',').map(|c| c.trim()).collect();
        let (Some(ix), Some(iy)) =
            (cols.iter().position(|c| *c == "x"), cols.iter().position(|c| *c == "y"))
        else {
            bail!("{}: line 1: the header needs columns x and y [m]", path.display());
        };
        for (ln, line) in lines {
            if line.trim().is_empty() {
                continue;
            }
            let f: Vec<&str> = line.split(',').collect();
            let v = |i: usize| {
                f.get(i).and_then(|s| s.trim().parse::<f64>().ok()).filter(|v| v.is_finite())
            };
            match (v(ix), v(iy)) {
                (Some(x), Some(y)) => out.push(Vec2::new(x, y)),
                _ => {
                    bail!("{}: line {}: x and y must be finite numbers [m]", path.display(), ln + 1)
                }
            }
        }
    }
    if out.len() < 3 {
        bail!("{}: the target path needs at least 3 points, found {}", path.display(), out.len());
    }
    Ok(out)
}

/// Fits the seed 003 leg to `a`'s target path and angle ranges.
pub fn synth(a: &SynthOptions) -> anyhow::Result<Synth> {
    let hip = parse_range(&a.hip_range, "--hip-range")?;
    let knee = parse_range(&a.knee_range, "--knee-range")?;
    if !(a.bounds > 0.0 && a.bounds < 0.9) {
        return Err(UsageError("--bounds must be in (0, 0.9)".into()).into());
    }
    let populations = 4..=exodyn_optim::nsga2::MAX_POP_SIZE;
    if !populations.contains(&a.population) || a.steps < 8 || a.steps > 100_000 {
        return Err(UsageError(format!(
            "--population in 4…{} and --steps in 8…100000",
            exodyn_optim::nsga2::MAX_POP_SIZE
        ))
        .into());
    }
    let raw = read_target(&a.target)?;
    let reach = raw.iter().fold(0.0_f64, |m, p| m.max(p.norm()));
    let scale = match (a.scale, a.leg_length) {
        (Some(s), _) => s,
        (None, Some(l)) => l / reach,
        (None, None) => 1.0,
    };
    if !(scale.is_finite() && scale > 0.0) {
        return Err(UsageError("the scale must be a positive number".into()).into());
    }
    let target = SynthesisTarget {
        path: raw.iter().map(|p| *p * scale).collect(),
        hip_range: hip,
        knee_range: knee,
    };
    let settings = SynthesisSettings {
        bound_fraction: a.bounds,
        steps: a.steps,
        population: a.population,
        generations: a.generations,
        seed: a.seed,
        ..SynthesisSettings::default()
    };
    let base = LegGeometry::seed003();
    let r = synthesize(base, &target, &settings)?;
    let mut csv = String::from("parameter,nominal,fitted,lower,upper\n");
    let (nom, fit) = (base.lengths(), r.geometry.lengths());
    for (i, name) in LegGeometry::LENGTH_NAMES.iter().enumerate() {
        csv.push_str(&format!(
            "{name},{},{},{},{}\n",
            nom[i],
            fit[i],
            nom[i] * (1.0 - a.bounds),
            nom[i] * (1.0 + a.bounds)
        ));
    }
    let m = r.fitted.matched;
    let prov = {
        let mut p = Provenance::for_this_run()
            .unit("lengths", "m")
            .setting("target_points", raw.len())
            .setting("scale", scale)
            .setting("bounds_fraction", a.bounds)
            .setting("steps", a.steps)
            .setting("population", a.population)
            .setting("generations", a.generations)
            .setting("seed", a.seed)
            .setting("hip_range_deg", &a.hip_range)
            .setting("knee_range_deg", &a.knee_range)
            .setting("fitted_path_rmse_m", r.fitted.path_rmse)
            .setting("fitted_range_error_rad", r.fitted.range_error)
            .setting("evaluations", r.evaluations)
            .convention("path error: RMS distance of M (relative to F) from the target after aligning centroids, best over phase shift, direction and facing (mirror in x)")
            .convention("hip/knee angles: clockwise positive, zero at crank angle 0 (seed003-leg preset)");
        p.add_input(&a.target).with_context(|| format!("cannot read {}", a.target.display()))?;
        if let Some(mm) = m {
            p = p
                .setting("path_offset_m", format!("{},{}", mm.offset.x, mm.offset.y))
                .setting("path_reversed", mm.reversed)
                .setting("path_mirrored", mm.mirrored);
        }
        p
    };
    let mechanism_toml = if a.save_mechanism {
        let spec = seed003_leg(&r.geometry, LegMasses::default())
            .context("the fitted leg does not assemble at crank angle 0")?;
        Some(spec.to_toml())
    } else {
        None
    };
    Ok(Synth {
        csv,
        provenance: prov,
        mechanism_toml,
        target_points: raw.len(),
        scale,
        target_stroke_m: stroke(&target.path),
        nominal_lengths: nom,
        fitted_lengths: fit,
        result: r,
    })
}

fn stroke(p: &[Vec2]) -> (f64, f64) {
    let (mut x0, mut x1, mut y0, mut y1) =
        (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY);
    for v in p {
        x0 = x0.min(v.x);
        x1 = x1.max(v.x);
        y0 = y0.min(v.y);
        y1 = y1.max(v.y);
    }
    (x1 - x0, y1 - y0)
}
