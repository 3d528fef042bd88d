//! Least-squares inverse kinematics over a whole model: Levenberg–Marquardt on weighted marker
//! errors with the engine's analytic point Jacobians, warm-started from the previous frame
//! (theory Eqs. I1–I3):
//!
//! `min_q Σ_m w_m |p_m(q) − x_m|²`, `(JᵀWJ + λ diag(JᵀWJ) + μ I) δ = −JᵀW r`, `q ← q ⊕ δ`
//!
//! with `p_m(q)` the model marker positions (forward kinematics), `x_m` the measured ones (NaN:
//! missing, skipped), `J` the 3 × nv linear rows of each marker's Jacobian, and `⊕` the
//! configuration update on the joint manifolds (quaternions of spherical and free joints).
//! A step is kept when it lowers the cost (λ shrinks), otherwise λ grows.

use exodyn_dynamics::{
    DynamicsError, Workspace, fk_positions, frame_pose, integrate_configuration, point_jacobian,
};
use exodyn_model::{FrameId, Model};
use nalgebra::{DMatrix, DVector, Vector3};

use crate::KineticsError;

/// Settings of the solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkOptions {
    /// Maximum iterations per frame.
    pub max_iterations: usize,
    /// Stop when the step norm falls below this [rad or m].
    pub step_tolerance: f64,
    /// Initial damping λ.
    pub initial_damping: f64,
}

impl Default for IkOptions {
    fn default() -> Self {
        IkOptions { max_iterations: 100, step_tolerance: 1e-10, initial_damping: 1e-3 }
    }
}

/// Outcome of one frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkFrame {
    /// Root-mean-square marker error over the markers used [m].
    pub rms: f64,
    /// Largest marker error [m].
    pub max: f64,
    /// Markers used (finite targets).
    pub used: usize,
    /// Iterations taken.
    pub iterations: usize,
}

/// A marker-driven IK problem: the model's marker frames and their weights. Buffers are
/// allocated once here and reused for every frame.
#[derive(Debug, Clone)]
pub struct MarkerIk {
    frames: Vec<FrameId>,
    weights: Vec<f64>,
    ws: Workspace,
    jtj: DMatrix<f64>,
    jtr: DVector<f64>,
    /// Damped normal matrix, overwritten by its Cholesky factor each trial step.
    h: DMatrix<f64>,
    q_trial: Vec<f64>,
    step: Vec<f64>,
}

fn dyn_err(e: DynamicsError) -> KineticsError {
    KineticsError::InvalidInput {
        what: format!("engine: {e}"),
        hint: "check the model and the configuration".into(),
    }
}

impl MarkerIk {
    /// The problem for `markers` (model frame names) with their `weights` (> 0). Errors on an
    /// unknown marker name.
    pub fn new(model: &Model, markers: &[String], weights: &[f64]) -> Result<Self, KineticsError> {
        if weights.len() != markers.len() {
            return Err(KineticsError::Mismatch {
                what: format!("{} markers but {} weights", markers.len(), weights.len()),
            });
        }
        let frames = markers
            .iter()
            .map(|m| {
                model.frame_id(m).ok_or_else(|| KineticsError::InvalidInput {
                    what: format!("marker {m} is not a frame of model {}", model.name()),
                    hint: "use the model's marker names (see its preset)".into(),
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        if let Some(w) = weights.iter().find(|w| !(w.is_finite() && **w > 0.0)) {
            return Err(KineticsError::InvalidInput {
                what: format!("marker weight {w}"),
                hint: "weights must be positive".into(),
            });
        }
        let nv = model.nv();
        Ok(MarkerIk {
            frames,
            weights: weights.to_vec(),
            ws: Workspace::new(model),
            jtj: DMatrix::zeros(nv, nv),
            jtr: DVector::zeros(nv),
            h: DMatrix::zeros(nv, nv),
            q_trial: vec![0.0; model.nq()],
            step: vec![0.0; nv],
        })
    }

    /// Weighted squared error at `q` (forward kinematics into the workspace).
    fn cost(
        &mut self,
        model: &Model,
        q: &[f64],
        targets: &[Vector3<f64>],
    ) -> Result<(f64, f64, usize), KineticsError> {
        fk_positions(model, &mut self.ws, q).map_err(dyn_err)?;
        let (mut c, mut max, mut used) = (0.0, 0.0f64, 0);
        for ((f, w), x) in self.frames.iter().zip(&self.weights).zip(targets) {
            if !x.iter().all(|v| v.is_finite()) {
                continue;
            }
            let p = frame_pose(model, &self.ws, *f).map_err(dyn_err)?.trans;
            let e = (p - x).norm();
            c += w * e * e;
            max = max.max(e);
            used += 1;
        }
        Ok((c, max, used))
    }

    /// Solves one frame: `q` (warm start in, solution out), `targets` the measured marker
    /// positions [m] in the order given to [`MarkerIk::new`] (NaN: missing).
    pub fn solve(
        &mut self,
        model: &Model,
        q: &mut [f64],
        targets: &[Vector3<f64>],
        opts: &IkOptions,
    ) -> Result<IkFrame, KineticsError> {
        if targets.len() != self.frames.len() {
            return Err(KineticsError::Mismatch {
                what: format!("{} targets for {} markers", targets.len(), self.frames.len()),
            });
        }
        if q.len() != model.nq() {
            return Err(KineticsError::Mismatch {
                what: format!("q has {} values, the model {}", q.len(), model.nq()),
            });
        }
        let nv = model.nv();
        let (mut cost, _, used) = self.cost(model, q, targets)?;
        if used * 3 < nv.min(6) {
            return Err(KineticsError::TooFewMarkers {
                found: used,
                needed: nv.min(6).div_ceil(3),
            });
        }
        let mut lambda = opts.initial_damping;
        let mut iterations = 0;
        while iterations < opts.max_iterations {
            iterations += 1;
            // Normal equations at q (positions in the workspace are those of q).
            fk_positions(model, &mut self.ws, q).map_err(dyn_err)?;
            self.jtj.fill(0.0);
            self.jtr.fill(0.0);
            for ((f, w), x) in self.frames.iter().zip(&self.weights).zip(targets) {
                if !x.iter().all(|v| v.is_finite()) {
                    continue;
                }
                let frame = &model.frames()[f.0]; // ok: ids from model.frame_id
                let p = frame_pose(model, &self.ws, *f).map_err(dyn_err)?.trans;
                let r = p - x;
                let j = point_jacobian(model, &mut self.ws, frame.segment, &frame.pose.trans)
                    .map_err(dyn_err)?;
                // JᵀWJ and JᵀW r over the three linear rows (3..6).
                for a in 0..nv {
                    let ja = Vector3::new(j[(3, a)], j[(4, a)], j[(5, a)]);
                    if ja.norm_squared() == 0.0 {
                        continue;
                    }
                    self.jtr[a] += w * ja.dot(&r);
                    for b in a..nv {
                        let v = w * (ja.x * j[(3, b)] + ja.y * j[(4, b)] + ja.z * j[(5, b)]);
                        self.jtj[(a, b)] += v;
                    }
                }
            }
            for a in 0..nv {
                for b in 0..a {
                    self.jtj[(a, b)] = self.jtj[(b, a)];
                }
            }
            // Damped step; grow λ until the cost falls.
            let mut accepted = false;
            for _ in 0..30 {
                self.h.copy_from(&self.jtj);
                for a in 0..nv {
                    self.h[(a, a)] += lambda * self.jtj[(a, a)] + 1e-12;
                }
                for (s, g) in self.step.iter_mut().zip(self.jtr.iter()) {
                    *s = -g;
                }
                if !cholesky_solve_in_place(&mut self.h, &mut self.step) {
                    lambda *= 10.0;
                    continue;
                }
                integrate_configuration(model, q, &self.step, 1.0, &mut self.q_trial)
                    .map_err(dyn_err)?;
                // Taken out of `self` for the cost evaluation (no copy, no allocation).
                let trial = std::mem::take(&mut self.q_trial);
                let c_new = self.cost(model, &trial, targets);
                self.q_trial = trial;
                let (c_new, _, _) = c_new?;
                if c_new <= cost {
                    q.copy_from_slice(&self.q_trial);
                    cost = c_new;
                    lambda = (lambda / 3.0).max(1e-12);
                    accepted = true;
                    break;
                }
                lambda *= 4.0;
            }
            let step_norm = self.step.iter().map(|v| v * v).sum::<f64>().sqrt();
            if !accepted || step_norm < opts.step_tolerance {
                break;
            }
        }
        let (c, max, used) = self.cost(model, q, targets)?;
        let wsum: f64 = self
            .weights
            .iter()
            .zip(targets)
            .filter(|(_, x)| x.iter().all(|v| v.is_finite()))
            .map(|(w, _)| w)
            .sum();
        Ok(IkFrame { rms: (c / wsum).sqrt(), max, used, iterations })
    }

    /// Model marker positions at `q` [m], in the order given to [`MarkerIk::new`].
    pub fn marker_positions(
        &mut self,
        model: &Model,
        q: &[f64],
        out: &mut [Vector3<f64>],
    ) -> Result<(), KineticsError> {
        fk_positions(model, &mut self.ws, q).map_err(dyn_err)?;
        for (o, f) in out.iter_mut().zip(&self.frames) {
            *o = frame_pose(model, &self.ws, *f).map_err(dyn_err)?.trans;
        }
        Ok(())
    }
}

/// Solves `H x = b` for a symmetric positive-definite `H` in place: `H` is overwritten by its
/// lower Cholesky factor `L` (H = L Lᵀ) and `b` by `x` (forward then back substitution).
/// Returns false when `H` is not positive definite (a pivot ≤ 0 or not finite).
fn cholesky_solve_in_place(h: &mut DMatrix<f64>, b: &mut [f64]) -> bool {
    let n = b.len();
    if h.nrows() != n || h.ncols() != n {
        return false;
    }
    for j in 0..n {
        let mut d = h[(j, j)];
        for k in 0..j {
            d -= h[(j, k)] * h[(j, k)];
        }
        if !(d.is_finite() && d > 0.0) {
            return false;
        }
        let d = d.sqrt();
        h[(j, j)] = d;
        for i in j + 1..n {
            let mut v = h[(i, j)];
            for k in 0..j {
                v -= h[(i, k)] * h[(j, k)];
            }
            h[(i, j)] = v / d;
        }
    }
    // L y = b, then Lᵀ x = y.
    for i in 0..n {
        let mut v = b[i];
        for k in 0..i {
            v -= h[(i, k)] * b[k];
        }
        b[i] = v / h[(i, i)];
    }
    for i in (0..n).rev() {
        let mut v = b[i];
        for k in i + 1..n {
            v -= h[(k, i)] * b[k];
        }
        b[i] = v / h[(i, i)];
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn in_place_cholesky_solve_equals_nalgebra() {
        // A symmetric positive-definite 5×5 (AᵀA + I) and a right-hand side.
        let a = DMatrix::from_fn(5, 5, |i, j| ((i * 7 + j * 3) % 11) as f64 - 4.5);
        let h = a.transpose() * &a + DMatrix::identity(5, 5);
        let b = DVector::from_fn(5, |i, _| i as f64 - 1.5);
        let want = h.clone().cholesky().map(|c| c.solve(&b)).unwrap(); // ok: SPD by construction
        let mut l = h.clone();
        let mut x: Vec<f64> = b.iter().copied().collect();
        assert!(cholesky_solve_in_place(&mut l, &mut x));
        for (x, w) in x.iter().zip(want.iter()) {
            assert!((x - w).abs() < 1e-12 * w.abs().max(1.0), "{x} vs {w}");
        }
        // Not positive definite: refused.
        let mut bad = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 1.0]);
        assert!(!cholesky_solve_in_place(&mut bad, &mut [1.0, 1.0]));
    }
}
