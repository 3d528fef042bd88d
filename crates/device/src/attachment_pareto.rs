//! Two-objective attachment search for the knee linear actuator: NSGA-II (crate `optim`,
//! Deb et al. 2002, constraint domination) over the thigh and shank points within their boxes,
//! minimising the peak force and the peak velocity together (a drive trades one for the other
//! through its gear ratio), subject to the stroke and the moment-arm limit
//! ([`crate::attachment_search`], Eq. 12 of docs/theory/device.md).
//!
//! Variables `(d_x, d_y, e_x, e_y)` [m]; objectives `(max|F|, max|L̇|)`; constraints
//! `g₁ = stroke − stroke_limit ≤ 0` [m] and `g₂ = r_min − min|r| ≤ 0` [m], with `g₂ = 1` when
//! the moment arm changes sign between samples. Seeded: the front depends on the seed alone.

use crate::DeviceError;
use crate::attachment_search::{Candidate, Motion, PointBox, SearchOptions, Verdict};
use crate::prosthesis::KneeActuatorGeometry;
use exodyn_optim::{Nsga2Settings, Problem, Variable, nsga2};

/// The Pareto front found.
#[derive(Debug, Clone, PartialEq)]
pub struct ParetoResult {
    /// Feasible, mutually non-dominated geometries, by increasing peak force.
    pub front: Vec<Candidate>,
    /// Geometries evaluated.
    pub evaluations: usize,
}

struct AttachmentProblem<'a> {
    motion: &'a Motion,
    options: SearchOptions,
    variables: [Variable; 4],
}

fn geometry(x: &[f64]) -> KneeActuatorGeometry {
    let v = |i: usize| x.get(i).copied().unwrap_or(f64::NAN);
    KneeActuatorGeometry { thigh_point: [v(0), v(1)], shank_point: [v(2), v(3)] }
}

impl Problem for AttachmentProblem<'_> {
    fn variables(&self) -> &[Variable] {
        &self.variables
    }
    fn n_obj(&self) -> usize {
        2
    }
    fn n_con(&self) -> usize {
        2
    }
    fn evaluate(&self, x: &[f64], f: &mut [f64], g: &mut [f64]) {
        let c = self.motion.evaluate(&geometry(x), &self.options);
        // a rejected geometry's figures are partial; they only order the infeasible ones
        let finite = |v: f64| if v.is_finite() { v } else { 1e12 };
        f[0] = finite(c.peak_force_n);
        f[1] = finite(c.peak_velocity_m_per_s);
        g[0] = c.stroke_m - self.options.stroke_m;
        g[1] = if c.verdict == Verdict::Singular
            && c.min_moment_arm_m >= self.options.min_moment_arm_m
        {
            1.0 // the moment arm changed sign between two samples
        } else {
            self.options.min_moment_arm_m - c.min_moment_arm_m
        };
        if c.verdict == Verdict::Stroke && g[0] <= 0.0 {
            g[0] = f64::EPSILON; // rejected at the margin of the stroke test
        }
    }
}

/// The Pareto front of (peak force, peak velocity) over the boxes (module docs). Errors when a
/// box has no width or no feasible geometry is found.
pub fn pareto(
    motion: &Motion,
    thigh: &PointBox,
    shank: &PointBox,
    options: &SearchOptions,
    settings: &Nsga2Settings,
) -> Result<ParetoResult, DeviceError> {
    let ranges = [thigh.x, thigh.y, shank.x, shank.y];
    if ranges.iter().any(|r| !(r.0.is_finite() && r.1.is_finite() && r.0 < r.1)) {
        return Err(DeviceError::InvalidInput {
            what: format!(
                "boxes thigh x {:?} y {:?}, shank x {:?} y {:?} m",
                thigh.x, thigh.y, shank.x, shank.y
            ),
            hint: "NSGA-II needs ranges with LOW < HIGH".into(),
        });
    }
    let problem = AttachmentProblem {
        motion,
        options: *options,
        variables: ranges.map(|r| Variable::real(r.0, r.1)),
    };
    let pop = nsga2(&problem, settings).map_err(|e| DeviceError::InvalidInput {
        what: format!("NSGA-II: {e}"),
        hint: "check the population and generation counts".into(),
    })?;
    let mut front: Vec<Candidate> = pop
        .pareto_front()
        .iter()
        .map(|m| motion.evaluate(&geometry(&m.x), options))
        .filter(|c| c.verdict == Verdict::Feasible)
        .collect();
    front.sort_by(|a, b| a.peak_force_n.total_cmp(&b.peak_force_n));
    front.dedup_by(|a, b| a.geometry == b.geometry);
    if front.is_empty() {
        return Err(DeviceError::InvalidInput {
            what: format!("no feasible attachment geometry found by NSGA-II in {} evaluations", pop.evaluations),
            hint: "widen the boxes, move them off the line through the knee centre, or allow a longer stroke".into(),
        });
    }
    Ok(ParetoResult { front, evaluations: pop.evaluations })
}
