//! Synthesis of the seed 003 leg: link lengths (within bounds) that make the foot point M trace
//! a target path and the hip and knee swing through target ranges, by NSGA-II (crate
//! `exodyn-optim`) on two objectives (docs/theory/linkage.md §7, Eqs. 29–31):
//!
//!   f₁ = min over phase shift, direction and facing of RMS |(M_k − M̄) − (T_k − T̄)|   [m]
//!   f₂ = RMS of the differences of the hip and knee (min, max) from the targets        [rad]
//!   g  = s_min − min_k |sin μ_k| ≤ 0 (every dyad assembles with a transmission margin)
//!
//! The paths are compared up to a translation (centroids aligned, the offset is reported):
//! seed 003's topology does not put M below F anatomically (its frame origin is unknown).

use exodyn_optim::nsga2::{Nsga2Settings, nsga2};
use exodyn_optim::problem::{Problem, Variable};

use crate::compass::compass_search;
use crate::dyad::{DyadSolution, rrr};
use crate::error::LinkageError;
use crate::mechanism::Branch;
use crate::presets::LegGeometry;
use crate::vec2::{Vec2, nearest_angle};

/// Foot path and joint angles of the leg over one crank turn (closed-form dyads only).
#[derive(Debug, Clone, Default)]
pub struct LegPath {
    /// M relative to the hip F, at equal crank steps from crank angle 0 [m].
    pub m: Vec<Vec2>,
    /// Hip angle (joint F, clockwise positive, zero at crank angle 0) [rad].
    pub hip: Vec<f64>,
    /// Knee angle (joint H, clockwise positive, zero at crank angle 0) [rad].
    pub knee: Vec<f64>,
    /// Smallest |sin| of the transmission angle over the three dyads and the turn.
    pub min_sine: f64,
}

/// Solves `geom` at `n` crank positions; `Err(k)` when step `k` does not assemble.
pub fn leg_path(geom: &LegGeometry, n: usize, out: &mut LegPath) -> Result<(), usize> {
    out.m.clear();
    out.hip.clear();
    out.knee.clear();
    out.min_sine = f64::INFINITY;
    let (mut th6_0, mut th7_0, mut th6, mut th7) = (0.0, 0.0, 0.0, 0.0);
    for k in 0..n {
        let phi = std::f64::consts::TAU * k as f64 / n as f64;
        let b = geom.a + Vec2::from_angle(phi) * geom.ab;
        let (e, s1) = solved(rrr(b, geom.d, geom.be, geom.de, Branch::Right)).ok_or(k)?;
        let c = b + ((e - b) * (geom.bc / geom.be)).rotated(geom.coupler_bend);
        let (g, s2) = solved(rrr(c, geom.f, geom.gc, geom.fg, Branch::Left)).ok_or(k)?;
        let h = geom.f + ((g - geom.f) * (geom.fh / geom.fg)).rotated(geom.femur_bend);
        let (i, s3) = solved(rrr(c, h, geom.ci, geom.hi, Branch::Right)).ok_or(k)?;
        let m = i + ((h - i) * (geom.im / geom.hi)).rotated(geom.tibia_bend);
        out.min_sine = out.min_sine.min(s1).min(s2).min(s3);
        // absolute link angles, kept continuous
        let a6 = (g - geom.f).angle();
        let a7 = (i - h).angle();
        if k == 0 {
            (th6_0, th7_0, th6, th7) = (a6, a7, a6, a7);
        } else {
            th6 = nearest_angle(a6, th6);
            th7 = nearest_angle(a7, th7);
        }
        out.m.push(m - geom.f);
        out.hip.push(-(th6 - th6_0));
        out.knee.push(-((th7 - th6) - (th7_0 - th6_0)));
    }
    Ok(())
}

fn solved(s: DyadSolution) -> Option<(Vec2, f64)> {
    match s {
        DyadSolution::Assembled { mid, sine } => Some((mid, sine)),
        DyadSolution::Open { .. } => None,
    }
}

/// How a path matched its target.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathMatch {
    /// RMS distance after aligning the centroids [m].
    pub rmse: f64,
    /// Target index matched to the path's first sample.
    pub shift: usize,
    /// The path runs the other way round (crank turning the other way).
    pub reversed: bool,
    /// The leg faces the other way (path mirrored in x).
    pub mirrored: bool,
    /// Target centroid minus path centroid (after mirroring) [m].
    pub offset: Vec2,
}

/// Best match of `path` against `target` (same length, both centroid-free or not) over cyclic
/// shifts, direction and mirroring in x (Eq. 29).
pub fn match_path(path: &[Vec2], target: &[Vec2]) -> Option<PathMatch> {
    let n = path.len();
    if n == 0 || target.len() != n {
        return None;
    }
    let centroid = |v: &mut dyn Iterator<Item = Vec2>| {
        let mut s = Vec2::ZERO;
        for p in v {
            s += p;
        }
        s * (1.0 / n as f64)
    };
    let tc = centroid(&mut target.iter().copied());
    let mut best: Option<PathMatch> = None;
    for mirrored in [false, true] {
        let fx = if mirrored { -1.0 } else { 1.0 };
        let pc = centroid(&mut path.iter().map(|p| Vec2::new(fx * p.x, p.y)));
        for reversed in [false, true] {
            for shift in 0..n {
                let mut ss = 0.0;
                for k in 0..n {
                    let pk = if reversed { (n - k) % n } else { k };
                    let p = path[pk];
                    let p = Vec2::new(fx * p.x, p.y) - pc;
                    let t = target[(k + shift) % n] - tc;
                    ss += (p - t).norm_sq();
                }
                let rmse = (ss / n as f64).sqrt();
                if best.is_none_or(|b| rmse < b.rmse) {
                    best = Some(PathMatch { rmse, shift, reversed, mirrored, offset: tc - pc });
                }
            }
        }
    }
    best
}

/// Resamples a closed path given at equal time steps to `n` points (periodic linear
/// interpolation).
pub fn resample_closed(path: &[Vec2], n: usize) -> Vec<Vec2> {
    let m = path.len();
    if m == 0 {
        return Vec::new();
    }
    (0..n)
        .map(|k| {
            let u = k as f64 * m as f64 / n as f64;
            let i = u.floor() as usize % m;
            let f = u - u.floor();
            path[i] * (1.0 - f) + path[(i + 1) % m] * f
        })
        .collect()
}

/// What the synthesis aims at.
#[derive(Debug, Clone, PartialEq)]
pub struct SynthesisTarget {
    /// Target foot path relative to the hip over one cycle, equal time steps [m].
    pub path: Vec<Vec2>,
    /// Hip angle (min, max) [rad].
    pub hip_range: (f64, f64),
    /// Knee angle (min, max) [rad].
    pub knee_range: (f64, f64),
}

/// Settings of the synthesis.
#[derive(Debug, Clone, PartialEq)]
pub struct SynthesisSettings {
    /// Each length may vary within nominal·(1 ± bound_fraction).
    pub bound_fraction: f64,
    /// Crank positions per evaluation.
    pub steps: usize,
    /// Smallest allowed |sin| of a dyad's transmission angle.
    pub min_sine: f64,
    /// NSGA-II population.
    pub population: usize,
    /// NSGA-II generations.
    pub generations: usize,
    /// Seed.
    pub seed: u64,
    /// Largest accepted range error when choosing the final design [rad].
    pub range_tolerance: f64,
    /// Weight of the range error in the polish objective f₁ + w f₂ [m/rad].
    pub range_weight: f64,
    /// Evaluations of the compass-search polish of the chosen design (0: none).
    pub polish_evaluations: usize,
}

impl Default for SynthesisSettings {
    fn default() -> Self {
        SynthesisSettings {
            bound_fraction: 0.3,
            steps: 72,
            min_sine: 0.15,
            population: 80,
            generations: 80,
            seed: 1,
            range_tolerance: 3f64.to_radians(),
            range_weight: 0.05,
            polish_evaluations: 3000,
        }
    }
}

/// The leg synthesis as an optimisation problem (variables: the ten Table 1 lengths).
pub struct LegSynthesis {
    base: LegGeometry,
    target: Vec<Vec2>,
    hip_range: (f64, f64),
    knee_range: (f64, f64),
    vars: Vec<Variable>,
    steps: usize,
    min_sine: f64,
}

/// Objectives of one design.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Evaluation {
    /// f₁ [m].
    pub path_rmse: f64,
    /// f₂ [rad].
    pub range_error: f64,
    /// Smallest transmission |sin|.
    pub min_sine: f64,
    /// Hip (min, max) [rad].
    pub hip: (f64, f64),
    /// Knee (min, max) [rad].
    pub knee: (f64, f64),
    /// The best path alignment.
    pub matched: Option<PathMatch>,
}

impl LegSynthesis {
    /// A problem around `base` with the given target and settings.
    pub fn new(
        base: LegGeometry,
        target: &SynthesisTarget,
        s: &SynthesisSettings,
    ) -> Result<Self, LinkageError> {
        if target.path.len() < 3 {
            return Err(LinkageError::Synthesis("the target path needs at least 3 points".into()));
        }
        if !target.path.iter().all(|p| p.is_finite()) {
            return Err(LinkageError::Synthesis("the target path has non-finite points".into()));
        }
        if !(s.bound_fraction > 0.0 && s.bound_fraction < 0.9) || s.steps < 8 {
            return Err(LinkageError::Synthesis(
                "bound fraction must be in (0, 0.9) and steps at least 8".into(),
            ));
        }
        let vars = base
            .lengths()
            .iter()
            .map(|&l| Variable::real(l * (1.0 - s.bound_fraction), l * (1.0 + s.bound_fraction)))
            .collect();
        Ok(LegSynthesis {
            base,
            target: resample_closed(&target.path, s.steps),
            hip_range: target.hip_range,
            knee_range: target.knee_range,
            vars,
            steps: s.steps,
            min_sine: s.min_sine,
        })
    }

    /// The geometry of design `x` (ten lengths [m]).
    pub fn geometry(&self, x: &[f64]) -> LegGeometry {
        let mut l = self.base.lengths();
        for (d, v) in l.iter_mut().zip(x) {
            *d = *v;
        }
        self.base.with_lengths(&l)
    }

    /// Objectives of geometry `g`; `None` when it does not assemble over the whole turn.
    pub fn evaluate_geometry(&self, g: &LegGeometry) -> Option<Evaluation> {
        let mut p = LegPath::default();
        leg_path(g, self.steps, &mut p).ok()?;
        let rng = |v: &[f64]| {
            v.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(*x), b.max(*x)))
        };
        let (hip, knee) = (rng(&p.hip), rng(&p.knee));
        let d = [
            hip.0 - self.hip_range.0,
            hip.1 - self.hip_range.1,
            knee.0 - self.knee_range.0,
            knee.1 - self.knee_range.1,
        ];
        let range_error = (d.iter().map(|v| v * v).sum::<f64>() / 4.0).sqrt();
        let matched = match_path(&p.m, &self.target);
        Some(Evaluation {
            path_rmse: matched.map(|m| m.rmse).unwrap_or(f64::INFINITY),
            range_error,
            min_sine: p.min_sine,
            hip,
            knee,
            matched,
        })
    }
}

impl Problem for LegSynthesis {
    fn variables(&self) -> &[Variable] {
        &self.vars
    }
    fn n_obj(&self) -> usize {
        2
    }
    fn n_con(&self) -> usize {
        1
    }
    fn evaluate(&self, x: &[f64], f: &mut [f64], g: &mut [f64]) {
        match self.evaluate_geometry(&self.geometry(x)) {
            Some(e) => {
                f[0] = e.path_rmse;
                f[1] = e.range_error;
                g[0] = self.min_sine - e.min_sine;
            }
            None => {
                f[0] = f64::NAN;
                f[1] = f64::NAN;
                g[0] = 1.0;
            }
        }
    }
}

/// Result of a synthesis.
#[derive(Debug, Clone)]
pub struct SynthesisResult {
    /// The chosen geometry.
    pub geometry: LegGeometry,
    /// Its objectives.
    pub fitted: Evaluation,
    /// The nominal (base) geometry's objectives, for comparison.
    pub nominal: Option<Evaluation>,
    /// The Pareto front's (path RMSE [m], range error [rad]).
    pub front: Vec<(f64, f64)>,
    /// Objective evaluations spent.
    pub evaluations: usize,
}

/// Runs NSGA-II and picks, among feasible Pareto designs with range error within the tolerance,
/// the one with the smallest path error (else the one with the smallest range error).
pub fn synthesize(
    base: LegGeometry,
    target: &SynthesisTarget,
    s: &SynthesisSettings,
) -> Result<SynthesisResult, LinkageError> {
    let problem = LegSynthesis::new(base, target, s)?;
    let settings = Nsga2Settings {
        pop_size: s.population,
        generations: s.generations,
        seed: s.seed,
        ..Nsga2Settings::default()
    };
    let pop = nsga2(&problem, &settings).map_err(|e| LinkageError::Synthesis(e.to_string()))?;
    let front: Vec<_> = pop.pareto_front().into_iter().filter(|i| i.feasible()).collect();
    if front.is_empty() {
        return Err(LinkageError::Synthesis(
            "no design assembles over a full turn within the bounds; widen the bounds".into(),
        ));
    }
    let within: Vec<_> = front.iter().filter(|i| i.f[1] <= s.range_tolerance).collect();
    let chosen = if within.is_empty() {
        front.iter().min_by(|a, b| a.f[1].total_cmp(&b.f[1]))
    } else {
        within.into_iter().min_by(|a, b| a.f[0].total_cmp(&b.f[0]))
    };
    let chosen = chosen.ok_or_else(|| LinkageError::Synthesis("empty Pareto front".into()))?;
    // polish: compass search on f₁ + w f₂ (Eq. 31) keeping f₂ ≤ max(tolerance, chosen f₂), g ≤ 0
    let range_cap = s.range_tolerance.max(chosen.f[1]);
    let objective = |x: &[f64]| {
        let e = problem.evaluate_geometry(&problem.geometry(x))?;
        (e.range_error <= range_cap && e.min_sine >= s.min_sine)
            .then_some(e.path_rmse + s.range_weight * e.range_error)
    };
    let lower: Vec<f64> = problem.vars.iter().map(|v| v.lower).collect();
    let upper: Vec<f64> = problem.vars.iter().map(|v| v.upper).collect();
    let (x, _, polish_evals) =
        compass_search(&objective, &chosen.x, &lower, &upper, 0.05, 1e-5, s.polish_evaluations);
    let geometry = problem.geometry(&x);
    let fitted = problem
        .evaluate_geometry(&geometry)
        .ok_or_else(|| LinkageError::Synthesis("the chosen design does not assemble".into()))?;
    let mut fr: Vec<(f64, f64)> = front.iter().map(|i| (i.f[0], i.f[1])).collect();
    fr.sort_by(|a, b| a.0.total_cmp(&b.0));
    Ok(SynthesisResult {
        geometry,
        fitted,
        nominal: problem.evaluate_geometry(&base),
        front: fr,
        evaluations: pop.evaluations + polish_evals,
    })
}
