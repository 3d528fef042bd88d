//! The knee linear actuator of a prosthesis (`exodyn device prosthesis`; seed 004): length,
//! velocity, moment arm and force over the window for given attachment points, or the points
//! found by a search (grid + compass refinement, or NSGA-II's Pareto front;
//! docs/theory/device.md).

use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::Context;
use exodyn_device::attachment_pareto::pareto;
use exodyn_device::attachment_search::{Objective, PointBox, SearchOptions, search};
use exodyn_device::prosthesis::{KneeActuatorGeometry, ProsthesisPlan, plan};
use exodyn_report::Provenance;

use super::table::provenance;
use super::window::{Analysis, Want, Window, input_paths, inputs, select, source_name};
use crate::UsageError;

/// Objective of the attachment search.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SearchObjective {
    /// Peak |force| [N].
    PeakForce,
    /// Peak |force| x peak |velocity| [W].
    PeakPower,
    /// NSGA-II Pareto front of peak |force| and peak |velocity|; the plan is the front member
    /// with the lowest rated power.
    Pareto,
}

/// Options of `exodyn device prosthesis`.
#[derive(Debug, Clone)]
pub struct ProsthesisOptions {
    /// Input table with the knee moment (and angle) columns (CSV/STO); or `window.analysis`.
    pub input: Option<PathBuf>,
    /// Table with the angle column, if not in `input` (same rows and times).
    pub angles: Option<PathBuf>,
    /// Analysis folder and window.
    pub window: Window,
    /// Column of the knee flexion angle (default with an analysis: `<joint>_<side>`).
    pub angle: Option<String>,
    /// Column of the internal knee moment [N m] (default with an analysis:
    /// `<joint>_<side>_moment`).
    pub moment: Option<String>,
    /// The knee joint's name in an analysis.
    pub joint: String,
    /// CSV angles are in degrees (an STO/MOT header's inDegrees decides for it).
    pub degrees: bool,
    /// Attachment point D on the thigh, x,y [m] from the knee centre (x anterior, y proximal).
    pub thigh_point: Option<[f64; 2]>,
    /// Attachment point E on the shank, x,y [m] from the knee centre.
    pub shank_point: Option<[f64; 2]>,
    /// Search the attachment points in these (thigh, shank) boxes [m] instead.
    pub search: Option<(PointBox, PointBox)>,
    /// What the search minimises.
    pub objective: SearchObjective,
    /// Grid points per coordinate of the search (2..=60).
    pub grid: usize,
    /// Seed of NSGA-II (objective Pareto).
    pub seed: u64,
    /// Available stroke [m].
    pub stroke: f64,
    /// Smallest accepted moment arm [m].
    pub min_moment_arm: f64,
}

/// The search's ranked candidates.
pub struct Candidates {
    /// CSV: rank, points [m], stroke [m], peak force [N], peak velocity [m/s], rated power
    /// [W], min moment arm [m], objective.
    pub csv: String,
    /// What the search did, said in one line.
    pub said: String,
}

/// A knee actuator plan.
pub struct Prosthesis {
    /// CSV: time [s], knee_angle [rad], knee_moment [N m], length [m], velocity [m/s],
    /// moment_arm [m], force [N] (mean cycle: also percent and the SDs).
    pub csv: String,
    /// Provenance of the CSVs.
    pub provenance: Provenance,
    /// The search's candidates, when searched.
    pub candidates: Option<Candidates>,
    /// The window, said.
    pub window: String,
    /// The attachment points planned.
    pub geometry: KneeActuatorGeometry,
    /// Time of each sample [s].
    pub time: Vec<f64>,
    /// The plan.
    pub plan: ProsthesisPlan,
}

/// The knee actuator plan of `o` over the window (with the attachment search when asked).
pub fn prosthesis(o: &ProsthesisOptions) -> anyhow::Result<Prosthesis> {
    if o.stroke.is_nan() || o.stroke <= 0.0 || o.min_moment_arm.is_nan() || o.min_moment_arm < 0.0 {
        return Err(UsageError(format!(
            "--stroke {} must be > 0 and --min-moment-arm {} >= 0 (m)",
            o.stroke, o.min_moment_arm
        ))
        .into());
    }
    let boxes = o.search;
    if boxes.is_some() && !(2..=60).contains(&o.grid) {
        return Err(
            UsageError(format!("--grid {}: give 2..=60 points per coordinate", o.grid)).into()
        );
    }
    let analysis = Analysis::open(&o.window)?;
    let (min, ain) = inputs(&o.input, &o.angles, analysis.as_ref())?;
    let scale = ain.angle_scale(o.degrees)?;
    let (angle_col, moment_col) = match (&analysis, &o.angle, &o.moment) {
        (_, Some(a), Some(m)) => (a.clone(), m.clone()),
        (Some(an), a, m) => (
            a.clone().unwrap_or_else(|| format!("{}_{}", o.joint, an.suffix())),
            m.clone().unwrap_or_else(|| format!("{}_{}_moment", o.joint, an.suffix())),
        ),
        _ => return Err(UsageError("give --angle and --moment columns".into()).into()),
    };
    let sel = select(
        &[
            Want { input: &ain, name: angle_col.clone(), scale, kinetics: false },
            Want { input: &min, name: moment_col.clone(), scale: 1.0, kinetics: true },
        ],
        &o.window,
        analysis.as_ref(),
    )?;
    let source = source_name(&o.input, analysis.as_ref());
    let (time, angle, moment) = (&sel.time, &sel.values[0], &sel.values[1]);
    let options = SearchOptions {
        stroke_m: o.stroke,
        min_moment_arm_m: o.min_moment_arm,
        objective: match o.objective {
            SearchObjective::PeakForce => Objective::PeakForce,
            SearchObjective::PeakPower => Objective::PeakPower,
            SearchObjective::Pareto => Objective::PeakForce,
        },
        grid: o.grid,
        ..SearchOptions::default()
    };
    let (g, found) = match (boxes, o.thigh_point, o.shank_point) {
        (Some((tb, sb)), _, _) => {
            let motion = exodyn_device::attachment_search::Motion::new(time, angle, moment)
                .with_context(|| format!("{source}: knee actuator"))?;
            let found = if o.objective == SearchObjective::Pareto {
                let settings = exodyn_optim::Nsga2Settings {
                    pop_size: 100,
                    generations: 100,
                    seed: o.seed,
                    ..Default::default()
                };
                let r = pareto(&motion, &tb, &sb, &options, &settings)
                    .with_context(|| format!("{source}: attachment search (NSGA-II)"))?;
                // the plan: the front member a drive sizes smallest (peak force x velocity)
                let rated = |c: &exodyn_device::attachment_search::Candidate| {
                    c.peak_force_n * c.peak_velocity_m_per_s
                };
                let best = r.front.iter().copied().min_by(|a, b| rated(a).total_cmp(&rated(b)));
                let best = best.context("empty Pareto front")?;
                let how = format!(
                    "NSGA-II (population 100, 100 generations, seed {}) of peak force and peak velocity over thigh x {:?} y {:?}, shank x {:?} y {:?} m; the plan is the front member with the lowest rated power",
                    o.seed, tb.x, tb.y, sb.x, sb.y
                );
                let said = format!(
                    "attachment search (NSGA-II): {} geometries evaluated; {} on the Pareto front of peak force and peak velocity; the plan is the one with the lowest rated power ({:.1} W)",
                    r.evaluations,
                    r.front.len(),
                    rated(&best)
                );
                (best, r.front, how, said)
            } else {
                let r = search(&motion, &tb, &sb, &options)
                    .with_context(|| format!("{source}: attachment search"))?;
                let how = format!(
                    "thigh x {:?} y {:?}, shank x {:?} y {:?} m; grid {}^4 then compass refinement from the best {} to {} m (docs/theory/device.md)",
                    tb.x, tb.y, sb.x, sb.y, options.grid, options.starts, options.tolerance_m
                );
                let said = format!(
                    "attachment search: {} geometries evaluated ({}^4 grid + refinement); grid rejected {} for the stroke, {} as singular (|moment arm| < {} m or a sign change); {} feasible ranked",
                    r.evaluated,
                    options.grid,
                    r.rejected_stroke,
                    r.rejected_singular,
                    o.min_moment_arm,
                    r.ranked.len()
                );
                (r.best, r.ranked, how, said)
            };
            (found.0.geometry, Some(found))
        }
        (None, Some(t), Some(e)) => (KneeActuatorGeometry { thigh_point: t, shank_point: e }, None),
        _ => {
            return Err(UsageError(
                "give --thigh-point and --shank-point, or --search thigh=... shank=...".into(),
            )
            .into());
        }
    };
    let p = plan(&g, time, angle, moment, o.stroke, o.min_moment_arm)
        .with_context(|| format!("{source}: knee actuator"))?;
    let mean = sel.mean.as_ref();
    let mut out = String::from("time,knee_angle,knee_moment,length,velocity,moment_arm,force");
    if mean.is_some() {
        out.push_str(",percent,knee_angle_sd,knee_moment_sd");
    }
    out.push('\n');
    for i in 0..time.len() {
        let _ = write!(
            out,
            "{},{},{},{},{},{},{}",
            time[i], angle[i], moment[i], p.length[i], p.velocity[i], p.moment_arm[i], p.force[i]
        );
        if let Some((pct, sd)) = mean {
            let _ = write!(out, ",{},{},{}", pct[i], sd[0][i], sd[1][i]);
        }
        out.push('\n');
    }
    let ins = input_paths(&o.input, &o.angles, analysis.as_ref());
    let mut prov = provenance(&ins.iter().map(PathBuf::as_path).collect::<Vec<_>>())?
        .setting("thigh_point_m", format!("{},{}", g.thigh_point[0], g.thigh_point[1]))
        .setting("shank_point_m", format!("{},{}", g.shank_point[0], g.shank_point[1]))
        .setting("stroke_limit_m", o.stroke)
        .setting("min_moment_arm_m", o.min_moment_arm)
        .setting("angle_column", &angle_col)
        .setting("moment_column", &moment_col)
        .setting("input_angles_in", if scale != 1.0 { "deg (converted to rad)" } else { "rad" })
        .setting("window", &sel.describe)
        .unit("length", "m")
        .unit("velocity", "m/s")
        .unit("moment_arm", "m (dL/dtheta)")
        .unit("force", "N")
        .unit("knee_angle", "rad")
        .unit("knee_moment", "N m")
        .unit("time", "s")
        .convention("points relative to the knee centre in segment axes: x anterior, y proximal")
        .convention(
            "knee flexion positive; force = moment / moment_arm, positive pushing (lengthening)",
        );
    if mean.is_some() {
        prov = prov.unit("percent", "% gait cycle").convention(
            "mean cycle: time = percent x mean cycle duration; *_sd = sample SD across the cycles",
        );
    }
    let mut candidates = None;
    if let Some((_, ranked, how, said)) = &found {
        prov = prov.setting("search", how).setting("objective", format!("{:?}", o.objective));
        let mut c = String::from(
            "rank,thigh_x,thigh_y,shank_x,shank_y,stroke,peak_force,peak_velocity,rated_power,min_moment_arm,objective\n",
        );
        for (k, x) in ranked.iter().enumerate() {
            let _ = writeln!(
                c,
                "{},{},{},{},{},{},{},{},{},{},{}",
                k + 1,
                x.geometry.thigh_point[0],
                x.geometry.thigh_point[1],
                x.geometry.shank_point[0],
                x.geometry.shank_point[1],
                x.stroke_m,
                x.peak_force_n,
                x.peak_velocity_m_per_s,
                x.peak_force_n * x.peak_velocity_m_per_s,
                x.min_moment_arm_m,
                x.objective
            );
        }
        candidates = Some(Candidates { csv: c, said: said.clone() });
    }
    Ok(Prosthesis {
        csv: out,
        provenance: prov,
        candidates,
        window: sel.describe.clone(),
        geometry: g,
        time: time.clone(),
        plan: p,
    })
}
