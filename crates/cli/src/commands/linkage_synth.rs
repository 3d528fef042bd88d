//! `exodyn linkage synth`: fits the seed 003 leg's ten link lengths (within bounds) to a target
//! foot path relative to the hip and to hip/knee angle ranges (NSGA-II, then a compass-search
//! polish). Writes the fitted geometry as CSV (+ JSON sidecar) and optionally the fitted
//! mechanism as TOML.

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use exodyn_linkage::Vec2;
use exodyn_linkage::presets::{LegGeometry, LegMasses, seed003_leg};
use exodyn_linkage::synthesis::{SynthesisSettings, SynthesisTarget, synthesize};
use exodyn_report::Provenance;

use crate::exit::UsageError;

/// `println!` that returns an error instead of panicking when stdout is closed (e.g. `| head`).
macro_rules! say {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        writeln!(std::io::stdout(), $($t)*)?;
    }};
}

/// Arguments of `exodyn linkage synth`.
#[derive(clap::Args)]
pub struct SynthArgs {
    /// Target foot path: a CSV with columns x,y [m] (ankle relative to hip, one cycle at equal
    /// time steps), or Winter's Table A.2 CSV (winter/csv/A2.Filtered_Marker_Kinematics.csv:
    /// lateral malleolus − greater trochanter over the right stride, frames 28–97).
    #[arg(long)]
    pub target: PathBuf,
    /// Scale factor applied to the target path.
    #[arg(long, conflicts_with = "leg_length")]
    pub scale: Option<f64>,
    /// The user's leg length [m]: scales the target by leg_length / (largest hip–ankle distance
    /// of the target).
    #[arg(long)]
    pub leg_length: Option<f64>,
    /// Target hip angle range MIN,MAX [deg] (seed 003 §5.2: -7,27).
    #[arg(long, default_value = "-7,27", allow_hyphen_values = true)]
    pub hip_range: String,
    /// Target knee angle range MIN,MAX [deg] (seed 003 §5.2: -2,48).
    #[arg(long, default_value = "-2,48", allow_hyphen_values = true)]
    pub knee_range: String,
    /// Each length varies within nominal × (1 ± bounds).
    #[arg(long, default_value_t = 0.3)]
    pub bounds: f64,
    /// Crank positions per evaluation.
    #[arg(long, default_value_t = 72)]
    pub steps: usize,
    /// NSGA-II population size.
    #[arg(long, default_value_t = 80)]
    pub population: usize,
    /// NSGA-II generations.
    #[arg(long, default_value_t = 80)]
    pub generations: usize,
    /// Random seed (NSGA-II is deterministic for a seed).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Write the fitted mechanism as TOML here.
    #[arg(long)]
    pub save_mechanism: Option<PathBuf>,
    /// Output CSV of the fitted geometry (JSON sidecar `<file>.json` beside it).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Overwrite existing outputs.
    #[arg(long)]
    pub force: bool,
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

/// Runs `exodyn linkage synth`.
pub fn run(a: SynthArgs) -> anyhow::Result<()> {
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
    // the table, the mechanism and the sidecar (renamed last) are one output set
    let mut out = exodyn_report::OutputSet::new(a.force);
    let side = exodyn_report::sidecar_json(&a.output, csv.as_bytes(), &prov);
    out.add(&a.output, csv)?;
    if let Some(p) = &a.save_mechanism {
        let spec = seed003_leg(&r.geometry, LegMasses::default())
            .context("the fitted leg does not assemble at crank angle 0")?;
        out.add(p, spec.to_toml())?;
    }
    let mut side_path = a.output.as_os_str().to_os_string();
    side_path.push(".json");
    out.add(std::path::PathBuf::from(side_path), side)?;
    out.commit()?;
    let deg = f64::to_degrees;
    say!(
        "target: {} points, scale {scale:.4} (stroke {:.1} × {:.1} mm)",
        raw.len(),
        stroke(&target.path).0 * 1e3,
        stroke(&target.path).1 * 1e3
    );
    if let Some(n) = r.nominal {
        say!(
            "nominal seed 003 leg: path error {:.2} mm, range error {:.2}°",
            n.path_rmse * 1e3,
            deg(n.range_error)
        );
    }
    say!(
        "fitted: path error {:.2} mm, range error {:.2}°; hip {:.1}…{:.1}°, knee {:.1}…{:.1}°; smallest transmission |sin| {:.3}; {} evaluations",
        r.fitted.path_rmse * 1e3,
        deg(r.fitted.range_error),
        deg(r.fitted.hip.0),
        deg(r.fitted.hip.1),
        deg(r.fitted.knee.0),
        deg(r.fitted.knee.1),
        r.fitted.min_sine,
        r.evaluations
    );
    say!("  parameter   nominal [mm]  fitted [mm]");
    for (i, name) in LegGeometry::LENGTH_NAMES.iter().enumerate() {
        say!("  {name:<10} {:>12.1} {:>12.1}", nom[i] * 1e3, fit[i] * 1e3);
    }
    say!("wrote {}", a.output.display());
    Ok(())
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
