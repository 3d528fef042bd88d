//! Attachment-point search for the knee linear actuator (seed 004 §4; docs/theory/device.md,
//! "Attachment search"): the thigh point D and the shank point E are searched within two
//! rectangles (segment axes, m from the knee centre) for the geometry that fits the stroke with
//! the lowest objective, rejecting geometries whose line of action passes through (or near) the
//! knee centre at some instant of the motion.
//!
//! For each geometry `(D, E)` and each sample `θ_i` the actuator vector is
//! `p_i = R(−θ_i) e − d`, its length `L_i = |p_i|` (the law of cosines of the triangle knee–D–E)
//! and its moment arm `r_i = p_i·(dp/dθ)_i / L_i` exactly as [`crate::prosthesis`] computes
//! them; the force is `F_i = M_i / r_i`. A geometry is **feasible** when
//! `max L − min L ≤ stroke`, `|r_i| ≥ r_min` at every sample and `r` keeps one sign over the
//! motion (a sign change between two samples means the line of action swept through the knee
//! centre, where the force is unbounded). Objectives:
//! - `PeakForce`: `max_i |F_i|`;
//! - `PeakPower`: the rated power of the actuator, `max_i |F_i| · max_i |L̇_i|` with
//!   `L̇_i = r_i θ̇_i` — the force and speed a drive must both reach. (The instantaneous power
//!   `F_i L̇_i = M_i θ̇_i` is the joint's power whatever the geometry, so it cannot be minimised.)
//!
//! The search is an exhaustive grid of `grid` points per axis over the four coordinates
//! (`grid⁴` geometries), then a compass (pattern) search from the best `starts` feasible grid
//! points: each coordinate stepped by ±h inside its box, a step accepted when it is feasible and
//! lowers the objective, h halved when no step helps, down to `tolerance_m`. The sine and cosine
//! of every sample are computed once; evaluating a geometry allocates nothing.

use crate::DeviceError;
use crate::actuator::{check_time, derivative};
use crate::error::{check_finite, check_len};
use crate::prosthesis::KneeActuatorGeometry;

/// A rectangle of candidate attachment points in a segment's axes [m].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointBox {
    /// x range (anterior), `x.0 ≤ x.1` [m].
    pub x: (f64, f64),
    /// y range (proximal), `y.0 ≤ y.1` [m].
    pub y: (f64, f64),
}

/// What the search minimises.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Objective {
    /// Peak absolute actuator force [N].
    PeakForce,
    /// Rated power: peak |force| × peak |velocity| [W].
    PeakPower,
}

/// Search settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchOptions {
    /// Stroke available [m].
    pub stroke_m: f64,
    /// Smallest accepted |moment arm| [m].
    pub min_moment_arm_m: f64,
    /// What to minimise.
    pub objective: Objective,
    /// Grid points per coordinate (≥ 2): `grid⁴` geometries are evaluated.
    pub grid: usize,
    /// Feasible grid points the local refinement starts from.
    pub starts: usize,
    /// Smallest compass step [m].
    pub tolerance_m: f64,
}

impl Default for SearchOptions {
    fn default() -> Self {
        SearchOptions {
            stroke_m: crate::prosthesis::SEED004_STROKE_M,
            min_moment_arm_m: crate::prosthesis::DEFAULT_MIN_MOMENT_ARM_M,
            objective: Objective::PeakForce,
            grid: 10,
            starts: 8,
            tolerance_m: 1e-5,
        }
    }
}

/// Why a geometry was rejected, or its figures when it is feasible.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Verdict {
    /// Feasible.
    Feasible,
    /// The stroke needed exceeds the stroke available.
    Stroke,
    /// |moment arm| below the minimum, or a sign change of the moment arm (singular).
    Singular,
}

/// One evaluated geometry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Candidate {
    /// The attachment points.
    pub geometry: KneeActuatorGeometry,
    /// Stroke used, `max L − min L` [m].
    pub stroke_m: f64,
    /// Peak |force| [N] (infinite when singular).
    pub peak_force_n: f64,
    /// Peak |velocity| [m/s].
    pub peak_velocity_m_per_s: f64,
    /// Smallest |moment arm| over the motion [m].
    pub min_moment_arm_m: f64,
    /// The objective's value (infinite when not feasible).
    pub objective: f64,
    /// Feasibility.
    pub verdict: Verdict,
}

/// The search's outcome.
#[derive(Debug, Clone, PartialEq)]
pub struct SearchResult {
    /// Feasible candidates, best first: the refined optima, then the feasible grid points.
    pub ranked: Vec<Candidate>,
    /// The best feasible geometry.
    pub best: Candidate,
    /// Geometries evaluated (grid and refinement).
    pub evaluated: usize,
    /// Grid geometries rejected for the stroke.
    pub rejected_stroke: usize,
    /// Grid geometries rejected as singular.
    pub rejected_singular: usize,
}

/// The motion, prepared once: sin/cos of each sample, the angular velocity and the moment.
#[derive(Debug, Clone)]
pub struct Motion {
    sin: Vec<f64>,
    cos: Vec<f64>,
    omega: Vec<f64>,
    moment: Vec<f64>,
}

impl Motion {
    /// Prepares `time` [s], knee flexion `angle` [rad] and internal knee `moment` [N m].
    pub fn new(time: &[f64], angle: &[f64], moment: &[f64]) -> Result<Motion, DeviceError> {
        let n = time.len();
        check_time(time, 3)?;
        check_len("knee angle", angle, n)?;
        check_len("knee moment", moment, n)?;
        check_finite("knee angle", angle)?;
        check_finite("knee moment", moment)?;
        let omega = derivative(time, angle)?;
        // R(−θ): sin(−θ) = −sin θ
        let sin = angle.iter().map(|t| (-t).sin()).collect();
        let cos = angle.iter().map(|t| t.cos()).collect();
        Ok(Motion { sin, cos, omega, moment: moment.to_vec() })
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.sin.len()
    }

    /// Whether there are no samples (never, after [`Motion::new`]).
    pub fn is_empty(&self) -> bool {
        self.sin.is_empty()
    }

    /// Evaluates one geometry (no allocation). A geometry is rejected at the first sample
    /// that makes it singular or exceeds the stroke; a rejected candidate's figures are those
    /// of the samples up to there.
    pub fn evaluate(&self, g: &KneeActuatorGeometry, options: &SearchOptions) -> Candidate {
        let [dx, dy] = g.thigh_point;
        let [ex, ey] = g.shank_point;
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        let (mut fmax, mut vmax, mut rmin) = (0.0f64, 0.0f64, f64::INFINITY);
        let mut sign = 0.0f64;
        let mut singular = false;
        // the stroke with a margin of 1e-12 of it: the plan recomputed from the chosen
        // geometry (prosthesis::plan, hypot instead of sqrt) must fit despite rounding
        let stroke_max = options.stroke_m * (1.0 - 1e-12);
        let r_min = options.min_moment_arm_m;
        for i in 0..self.sin.len() {
            let (s, c) = (self.sin[i], self.cos[i]);
            let (rx, ry) = (c * ex - s * ey, s * ex + c * ey);
            let (px, py) = (rx - dx, ry - dy);
            let l = (px * px + py * py).sqrt();
            // dp/dθ = (ry, −rx)
            let r = if l > 0.0 { (px * ry - py * rx) / l } else { 0.0 };
            lo = lo.min(l);
            hi = hi.max(l);
            let ra = r.abs();
            rmin = rmin.min(ra);
            if ra < r_min || r == 0.0 || r * sign < 0.0 {
                singular = true;
                break;
            }
            sign = r;
            fmax = fmax.max(self.moment[i].abs() / ra);
            vmax = vmax.max((r * self.omega[i]).abs());
            if hi - lo > stroke_max {
                break;
            }
        }
        let stroke = hi - lo;
        let verdict = if singular {
            Verdict::Singular
        } else if stroke > stroke_max {
            Verdict::Stroke
        } else {
            Verdict::Feasible
        };
        let objective = match (verdict, options.objective) {
            (Verdict::Feasible, Objective::PeakForce) => fmax,
            (Verdict::Feasible, Objective::PeakPower) => fmax * vmax,
            _ => f64::INFINITY,
        };
        Candidate {
            geometry: *g,
            stroke_m: stroke,
            peak_force_n: if singular { f64::INFINITY } else { fmax },
            peak_velocity_m_per_s: vmax,
            min_moment_arm_m: rmin,
            objective,
            verdict,
        }
    }
}

fn check_box(name: &str, b: &PointBox) -> Result<(), DeviceError> {
    let ok = |r: (f64, f64)| r.0.is_finite() && r.1.is_finite() && r.0 <= r.1;
    if ok(b.x) && ok(b.y) {
        Ok(())
    } else {
        Err(DeviceError::InvalidInput {
            what: format!("{name} box x {:?}, y {:?} m", b.x, b.y),
            hint: "give finite ranges X0:X1,Y0:Y1 with X0 <= X1 and Y0 <= Y1 (m)".into(),
        })
    }
}

fn grid_value(r: (f64, f64), k: usize, n: usize) -> f64 {
    if n < 2 { r.0 } else { r.0 + (r.1 - r.0) * k as f64 / (n - 1) as f64 }
}

/// Searches the attachment points (module docs). Errors when an input is invalid, or when no
/// grid geometry is feasible (the error says how many were rejected for the stroke and as
/// singular).
pub fn search(
    motion: &Motion,
    thigh: &PointBox,
    shank: &PointBox,
    options: &SearchOptions,
) -> Result<SearchResult, DeviceError> {
    check_box("thigh", thigh)?;
    check_box("shank", shank)?;
    let o = options;
    if !(o.stroke_m > 0.0 && o.min_moment_arm_m >= 0.0 && o.tolerance_m > 0.0)
        || o.grid < 2
        || o.grid > 200
        || o.starts == 0
    {
        return Err(DeviceError::InvalidInput {
            what: format!(
                "stroke {} m, minimum moment arm {} m, grid {}, starts {}, tolerance {} m",
                o.stroke_m, o.min_moment_arm_m, o.grid, o.starts, o.tolerance_m
            ),
            hint: "stroke > 0, minimum arm >= 0, 2 <= grid <= 200, starts >= 1, tolerance > 0"
                .into(),
        });
    }
    let n = o.grid;
    let boxes = [thigh.x, thigh.y, shank.x, shank.y];
    let mut feasible: Vec<Candidate> = Vec::new();
    let (mut rejected_stroke, mut rejected_singular) = (0usize, 0usize);
    for a in 0..n {
        for b in 0..n {
            for c in 0..n {
                for d in 0..n {
                    let g = KneeActuatorGeometry {
                        thigh_point: [grid_value(boxes[0], a, n), grid_value(boxes[1], b, n)],
                        shank_point: [grid_value(boxes[2], c, n), grid_value(boxes[3], d, n)],
                    };
                    let cand = motion.evaluate(&g, o);
                    match cand.verdict {
                        Verdict::Feasible => feasible.push(cand),
                        Verdict::Stroke => rejected_stroke += 1,
                        Verdict::Singular => rejected_singular += 1,
                    }
                }
            }
        }
    }
    let mut evaluated = n.pow(4);
    if feasible.is_empty() {
        return Err(DeviceError::InvalidInput {
            what: format!(
                "no feasible attachment geometry among {evaluated} ({rejected_stroke} need more than the {} m stroke, {rejected_singular} pass through a moment arm below {} m)",
                o.stroke_m, o.min_moment_arm_m
            ),
            hint: "widen the boxes, move them off the line through the knee centre, or allow a longer stroke".into(),
        });
    }
    feasible.sort_by(|x, y| x.objective.total_cmp(&y.objective));
    let step0 = boxes.map(|r| (r.1 - r.0) / (n - 1) as f64 / 2.0);
    let mut refined: Vec<Candidate> = Vec::with_capacity(o.starts);
    for start in feasible.iter().take(o.starts) {
        let (best, evals) = compass(motion, start, &boxes, step0, o);
        evaluated += evals;
        if !refined.iter().any(|r| same_geometry(&r.geometry, &best.geometry)) {
            refined.push(best);
        }
    }
    refined.sort_by(|x, y| x.objective.total_cmp(&y.objective));
    let best = refined[0]; // ok: at least one feasible start was refined
    let mut ranked = refined;
    ranked.extend(feasible);
    Ok(SearchResult { ranked, best, evaluated, rejected_stroke, rejected_singular })
}

fn same_geometry(a: &KneeActuatorGeometry, b: &KneeActuatorGeometry) -> bool {
    a.thigh_point
        .iter()
        .chain(&a.shank_point)
        .zip(b.thigh_point.iter().chain(&b.shank_point))
        .all(|(x, y)| (x - y).abs() < 1e-9)
}

/// Compass search from `start` inside the boxes; returns the best candidate and the number of
/// evaluations.
fn compass(
    motion: &Motion,
    start: &Candidate,
    boxes: &[(f64, f64); 4],
    step0: [f64; 4],
    o: &SearchOptions,
) -> (Candidate, usize) {
    let mut best = *start;
    let mut step = step0;
    let mut evals = 0usize;
    let coords = |g: &KneeActuatorGeometry| {
        [g.thigh_point[0], g.thigh_point[1], g.shank_point[0], g.shank_point[1]]
    };
    while step.iter().any(|h| *h >= o.tolerance_m) {
        let mut improved = false;
        for k in 0..4 {
            if step[k] < o.tolerance_m {
                continue;
            }
            for dir in [-1.0, 1.0] {
                let mut x = coords(&best.geometry);
                x[k] = (x[k] + dir * step[k]).clamp(boxes[k].0, boxes[k].1);
                let g =
                    KneeActuatorGeometry { thigh_point: [x[0], x[1]], shank_point: [x[2], x[3]] };
                if same_geometry(&g, &best.geometry) {
                    continue;
                }
                let c = motion.evaluate(&g, o);
                evals += 1;
                if c.verdict == Verdict::Feasible && c.objective < best.objective {
                    best = c;
                    improved = true;
                }
            }
        }
        if !improved {
            for h in step.iter_mut() {
                *h /= 2.0;
            }
        }
    }
    (best, evals)
}
