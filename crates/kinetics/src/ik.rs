//! Least-squares inverse kinematics over a whole model: Levenberg–Marquardt on weighted marker
//! errors with the engine's analytic point Jacobians, warm-started from the previous frame
//! (theory Eqs. I1–I3; the normal equations formed and solved on the kinematic tree,
//! docs/theory/opensim-ik.md Eqs. IK5–IK6):
//!
//! `min_q Σ_m w_m |p_m(q) − x_m|²`, `(JᵀWJ + λ diag(JᵀWJ) + μ I) δ = −JᵀW r`, `q ← q ⊕ δ`
//!
//! with `p_m(q)` the model marker positions (forward kinematics), `x_m` the measured ones (NaN:
//! missing, skipped), `J` the 3 × nv linear rows of each marker's Jacobian, and `⊕` the
//! configuration update on the joint manifolds (quaternions of spherical and free joints).
//! A step is kept when it lowers the cost (λ shrinks), otherwise λ grows.
//!
//! OpenSim's IK problem adds weighted coordinate tasks `Σ_c w_c (q_c − q_c,ref)²`, locked and
//! clamped scalar coordinates (docs/theory/opensim-ik.md, Eqs. IK1–IK4; bound to an `.osim`
//! model and a setup by [`crate::osim_ik`]).

use exodyn_dynamics::{
    DynamicsError, Motion, Workspace, dof_motions_world, fk_positions, frame_pose,
    integrate_configuration,
};
use exodyn_model::{DofId, FrameId, Model};
use exodyn_spatial::{Mat3, Vec3};
use nalgebra::{DMatrix, DVector, Vector3};

use crate::KineticsError;
use crate::tree_ldl::tree_ldl_solve_in_place;

/// Settings of the solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkOptions {
    /// Maximum iterations per frame.
    pub max_iterations: usize,
    /// Stop when the step norm falls below this [rad or m].
    pub step_tolerance: f64,
    /// Initial damping λ.
    pub initial_damping: f64,
    /// Stop when an accepted step lowers the cost by less than this fraction of it (0: only
    /// the step tolerance stops).
    pub cost_tolerance: f64,
}

impl Default for IkOptions {
    fn default() -> Self {
        IkOptions {
            max_iterations: 100,
            step_tolerance: 1e-10,
            initial_damping: 1e-3,
            cost_tolerance: 0.0,
        }
    }
}

/// Outcome of one frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkFrame {
    /// Weighted root-mean-square marker error over the markers used,
    /// `√(Σ w_m |e_m|² / Σ w_m)` [m] (the plain RMS with unit weights).
    pub rms: f64,
    /// Largest marker error [m].
    pub max: f64,
    /// Markers used (finite targets).
    pub used: usize,
    /// Iterations taken.
    pub iterations: usize,
    /// The minimised cost `Σ w_m |e_m|² + Σ w_c (q_c − q_c,ref)²` [m² and rad², weighted].
    pub cost: f64,
    /// Unweighted `Σ |e_m|²` over the markers used [m²] (OpenSim's `total_squared_error`).
    pub squared_error: f64,
}

/// A weighted coordinate task: `weight · (q − target)²` added to the cost.
#[derive(Debug, Clone, Copy, PartialEq)]
struct CoordinateTask {
    dof: usize,
    q: usize,
    weight: f64,
    target: f64,
}

/// A marker-driven IK problem: the model's marker frames and their weights, and optionally
/// OpenSim's coordinate settings (weighted coordinate tasks, locked and clamped coordinates,
/// docs/theory/opensim-ik.md Eqs. IK1–IK4). Buffers are allocated once here and reused for every frame.
///
/// Clamped coordinates are kept in `[min, max]` by a bounded Levenberg–Marquardt step: a DOF at
/// a bound whose cost gradient points out of the range is held (active set) for that
/// iteration, and the trial configuration is projected onto the range before its cost is
/// evaluated, so every accepted iterate is feasible and lowers the cost.
#[derive(Debug, Clone)]
pub struct MarkerIk {
    frames: Vec<FrameId>,
    weights: Vec<f64>,
    ws: Workspace,
    /// `JᵀWJ`, upper triangle only (what the tree solve reads; the lower triangle stays 0).
    jtj: DMatrix<f64>,
    jtr: DVector<f64>,
    /// Damped normal matrix, overwritten by its tree `LᵀDL` factor each trial step (Eq. IK6).
    h: DMatrix<f64>,
    q_trial: Vec<f64>,
    step: Vec<f64>,
    /// Per DOF: its index in `q` when its joint has scalar coordinates (nq = nv).
    scalar_q: Vec<Option<usize>>,
    /// Per DOF: the value it is locked at.
    locked: Vec<Option<f64>>,
    /// Per DOF: its range `[min, max]` when clamped.
    bounds: Vec<Option<[f64; 2]>>,
    tasks: Vec<CoordinateTask>,
    /// Per DOF, per iteration: held (locked, or at a bound the gradient pushes past).
    held: Vec<bool>,
    /// Per marker: its world position at the configuration last evaluated [m].
    positions: Vec<Vector3<f64>>,
    /// Per marker: its segment's index.
    marker_segment: Vec<usize>,
    /// Per segment: its parent's index (segments are ordered parents first).
    parent: Vec<Option<usize>>,
    /// Per segment: the DOFs of its joint and of its ancestors' joints (the DOFs that move it).
    segment_dofs: Vec<Vec<usize>>,
    /// Per DOF: the segment its joint moves.
    dof_segment: Vec<usize>,
    /// Per DOF: its parent DOF on the tree, `λ(k) < k` (Eq. IK6).
    dof_parent: Vec<Option<usize>>,
    /// Per marker: its position in its segment's frame [m].
    marker_local: Vec<Vec3>,
    /// Per DOF: its unit motion in world coordinates about the reference point (scratch).
    dof_motions: Vec<Motion>,
    /// Per segment: the weighted marker sums of its subtree (scratch, Eq. IK5).
    sums: Vec<MarkerSums>,
}

/// Weighted sums over a set of markers at positions `p` (relative to a reference point) with
/// residuals `r` (docs/theory/opensim-ik.md Eq. IK5): `m = Σ w`, `h = Σ w p`, `P = Σ w p pᵀ`,
/// `f_ang = Σ w p × r`, `f_lin = Σ w r`. The markers' Gauss–Newton blocks `Σ w J_pᵀ J_p` form a
/// point-mass spatial inertia `(m, h, P)`, their gradient the force `(f_ang, f_lin)`.
#[derive(Debug, Clone, Copy)]
struct MarkerSums {
    m: f64,
    h: Vec3,
    p: Mat3,
    f_ang: Vec3,
    f_lin: Vec3,
}

impl MarkerSums {
    const ZERO: MarkerSums = MarkerSums {
        m: 0.0,
        h: Vec3::new(0.0, 0.0, 0.0),
        p: Mat3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
        f_ang: Vec3::new(0.0, 0.0, 0.0),
        f_lin: Vec3::new(0.0, 0.0, 0.0),
    };

    fn add(&mut self, o: &MarkerSums) {
        self.m += o.m;
        self.h += o.h;
        self.p += o.p;
        self.f_ang += o.f_ang;
        self.f_lin += o.f_lin;
    }

    /// `Σ w J_pᵀ J_p c` for the motion `c = (ω, v)`: with `u = v + ω × p` the markers'
    /// velocities, `(Σ w p × u, Σ w u) = (h × v + tr(P) ω − P ω, m v + ω × h)`.
    fn apply(&self, c: &Motion) -> Motion {
        let tr = self.p.trace();
        Motion::new(
            self.h.cross(&c.lin) + c.ang * tr - self.p * c.ang,
            c.lin * self.m + c.ang.cross(&self.h),
        )
    }
}

fn dyn_err(e: DynamicsError) -> KineticsError {
    KineticsError::InvalidInput {
        what: format!("engine: {e}"),
        hint: "check the model and the configuration".into(),
    }
}

/// Marker part of the cost at the configuration in the workspace.
struct MarkerCost {
    /// Σ w_m |e_m|².
    weighted: f64,
    /// Σ |e_m|².
    squared: f64,
    /// Largest |e_m| [m].
    max: f64,
    /// Markers with finite targets.
    used: usize,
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
        let mut scalar_q = vec![None; nv];
        for j in model.joints() {
            if j.nq == j.nv {
                for k in 0..j.nv {
                    if let Some(s) = scalar_q.get_mut(j.v_offset + k) {
                        *s = Some(j.q_offset + k);
                    }
                }
            }
        }
        let n = model.n_segments();
        let parent: Vec<Option<usize>> =
            model.segments().iter().map(|seg| seg.parent.map(|p| p.0)).collect();
        if parent.iter().enumerate().any(|(i, p)| p.is_some_and(|p| p >= i)) {
            return Err(KineticsError::InvalidInput {
                what: format!("model {}: a segment comes before its parent", model.name()),
                hint: "compiled models list parents first; rebuild the model".into(),
            });
        }
        let mut dof_segment = vec![0; nv];
        let mut segment_dofs: Vec<Vec<usize>> = Vec::with_capacity(n);
        for (i, j) in model.joints().iter().enumerate() {
            let mut dofs: Vec<usize> =
                parent.get(i).copied().flatten().map_or(Vec::new(), |p| segment_dofs[p].clone());
            for k in j.v_offset..j.v_offset + j.nv {
                if let Some(d) = dof_segment.get_mut(k) {
                    *d = i;
                }
                dofs.push(k);
            }
            segment_dofs.push(dofs);
        }
        let marker_segment = frames.iter().map(|f| model.frames()[f.0].segment.0).collect(); // ok: ids from model.frame_id
        let marker_local = frames.iter().map(|f| model.frames()[f.0].pose.trans).collect(); // ok: as above
        // λ(k): the previous DOF of k's joint, else the last DOF of the nearest ancestor joint
        // (the last of the parent segment's chain).
        let mut dof_parent = vec![None; nv];
        for (i, j) in model.joints().iter().enumerate() {
            let above =
                parent.get(i).copied().flatten().and_then(|p| segment_dofs[p].last().copied()); // ok: p < i
            for k in j.v_offset..j.v_offset + j.nv {
                if let Some(d) = dof_parent.get_mut(k) {
                    *d = if k > j.v_offset { Some(k - 1) } else { above };
                }
            }
        }
        if dof_parent.iter().enumerate().any(|(k, p)| p.is_some_and(|p| p >= k)) {
            return Err(KineticsError::InvalidInput {
                what: format!("model {}: a DOF comes before its parent DOF", model.name()),
                hint: "compiled models number DOFs parents first; rebuild the model".into(),
            });
        }
        Ok(MarkerIk {
            positions: vec![Vector3::zeros(); frames.len()],
            marker_segment,
            parent,
            segment_dofs,
            dof_segment,
            dof_parent,
            marker_local,
            dof_motions: vec![Motion::zero(); nv],
            sums: vec![MarkerSums::ZERO; n],
            frames,
            weights: weights.to_vec(),
            ws: Workspace::new(model),
            jtj: DMatrix::zeros(nv, nv),
            jtr: DVector::zeros(nv),
            h: DMatrix::zeros(nv, nv),
            q_trial: vec![0.0; model.nq()],
            step: vec![0.0; nv],
            scalar_q,
            locked: vec![None; nv],
            bounds: vec![None; nv],
            tasks: Vec::new(),
            held: vec![false; nv],
        })
    }

    /// The q index of a scalar DOF, or an error naming it.
    fn scalar(&self, model: &Model, dof: DofId, what: &str) -> Result<usize, KineticsError> {
        let name = model.dof_names().get(dof.index()).map_or("?", String::as_str);
        self.scalar_q.get(dof.index()).copied().flatten().ok_or_else(|| {
            KineticsError::InvalidInput {
                what: format!("DOF {} ({name}) cannot be {what}", dof.index()),
                hint: "only scalar coordinates (hinge, slider, custom-joint axes) can; spherical and free joints cannot".into(),
            }
        })
    }

    /// Holds DOF `dof` at `value` [rad or m] (an OpenSim locked coordinate): it is set to the
    /// value before every solve and never moved.
    pub fn lock_coordinate(
        &mut self,
        model: &Model,
        dof: DofId,
        value: f64,
    ) -> Result<(), KineticsError> {
        self.scalar(model, dof, "locked")?;
        if !value.is_finite() {
            return Err(KineticsError::InvalidInput {
                what: format!("locked value {value}"),
                hint: "give a finite value".into(),
            });
        }
        self.locked[dof.index()] = Some(value); // ok: scalar() checked the index
        Ok(())
    }

    /// Keeps DOF `dof` in `[min, max]` [rad or m] (an OpenSim clamped coordinate).
    pub fn clamp_coordinate(
        &mut self,
        model: &Model,
        dof: DofId,
        min: f64,
        max: f64,
    ) -> Result<(), KineticsError> {
        self.scalar(model, dof, "clamped")?;
        if min.is_nan() || max.is_nan() || min > max {
            return Err(KineticsError::InvalidInput {
                what: format!("range [{min}, {max}]"),
                hint: "give min ≤ max".into(),
            });
        }
        self.bounds[dof.index()] = Some([min, max]); // ok: scalar() checked the index
        Ok(())
    }

    /// Adds `weight · (q_dof − target)²` to the cost (an OpenSim `IKCoordinateTask`); returns
    /// the task's index for [`MarkerIk::set_coordinate_target`].
    pub fn add_coordinate_task(
        &mut self,
        model: &Model,
        dof: DofId,
        weight: f64,
        target: f64,
    ) -> Result<usize, KineticsError> {
        let q = self.scalar(model, dof, "a coordinate task")?;
        if !(weight.is_finite() && weight > 0.0 && target.is_finite()) {
            return Err(KineticsError::InvalidInput {
                what: format!("coordinate task weight {weight}, target {target}"),
                hint: "weights must be positive and targets finite".into(),
            });
        }
        self.tasks.push(CoordinateTask { dof: dof.index(), q, weight, target });
        Ok(self.tasks.len() - 1)
    }

    /// Changes the target [rad or m] of coordinate task `task` (e.g. per frame, from a file).
    pub fn set_coordinate_target(&mut self, task: usize, target: f64) -> Result<(), KineticsError> {
        let n = self.tasks.len();
        let t = self.tasks.get_mut(task).ok_or_else(|| KineticsError::Mismatch {
            what: format!("coordinate task {task} of {n}"),
        })?;
        t.target = target;
        Ok(())
    }

    /// Locks and clamps applied to `q` in place (what every solve starts from).
    fn make_feasible(&self, q: &mut [f64]) {
        for ((s, l), b) in self.scalar_q.iter().zip(&self.locked).zip(&self.bounds) {
            let Some(Some(x)) = s.map(|i| q.get_mut(i)) else { continue };
            if let Some(v) = l {
                *x = *v;
            } else if let Some([lo, hi]) = b {
                *x = x.clamp(*lo, *hi);
            }
        }
    }

    /// Marker errors at the configuration whose positions are in the workspace.
    /// The model marker positions are kept in `positions`.
    fn marker_cost(&mut self, targets: &[Vector3<f64>]) -> Result<MarkerCost, KineticsError> {
        let mut m = MarkerCost { weighted: 0.0, squared: 0.0, max: 0.0, used: 0 };
        let poses = self.ws.pose_world();
        for ((((&seg, local), w), x), pos) in self
            .marker_segment
            .iter()
            .zip(&self.marker_local)
            .zip(&self.weights)
            .zip(targets)
            .zip(&mut self.positions)
        {
            if !x.iter().all(|v| v.is_finite()) {
                continue;
            }
            let Some(pose) = poses.get(seg) else {
                return Err(dyn_err(DynamicsError::BadId { what: "segment", id: seg }));
            };
            let p = pose.transform_point(local);
            *pos = p;
            let e = (p - x).norm();
            m.weighted += w * e * e;
            m.squared += e * e;
            m.max = m.max.max(e);
            m.used += 1;
        }
        Ok(m)
    }

    /// Σ w_c (q_c − q_c,ref)² of the coordinate tasks.
    fn task_cost(&self, q: &[f64]) -> f64 {
        self.tasks
            .iter()
            .map(|t| {
                let e = q.get(t.q).map_or(0.0, |v| v - t.target);
                t.weight * e * e
            })
            .sum()
    }

    /// Weighted cost at `q` (forward kinematics into the workspace) and the marker part.
    fn evaluate(
        &mut self,
        model: &Model,
        q: &[f64],
        targets: &[Vector3<f64>],
    ) -> Result<(f64, MarkerCost), KineticsError> {
        fk_positions(model, &mut self.ws, q).map_err(dyn_err)?;
        let m = self.marker_cost(targets)?;
        Ok((m.weighted + self.task_cost(q), m))
    }

    /// The cost this problem minimises, `Σ w_m |p_m(q) − x_m|² + Σ w_c (q_c − q_c,ref)²`, at any
    /// `q` (missing targets skipped; locks and clamps not applied): compares solutions.
    pub fn cost(
        &mut self,
        model: &Model,
        q: &[f64],
        targets: &[Vector3<f64>],
    ) -> Result<f64, KineticsError> {
        self.check(model, q, targets)?;
        Ok(self.evaluate(model, q, targets)?.0)
    }

    fn check(
        &self,
        model: &Model,
        q: &[f64],
        targets: &[Vector3<f64>],
    ) -> Result<(), KineticsError> {
        if targets.len() != self.frames.len() {
            return Err(KineticsError::Mismatch {
                what: format!("{} targets for {} markers", targets.len(), self.frames.len()),
            });
        }
        if q.len() != model.nq() || self.step.len() != model.nv() {
            return Err(KineticsError::Mismatch {
                what: format!("q has {} values, the model {}", q.len(), model.nq()),
            });
        }
        Ok(())
    }

    /// `JᵀWJ` and `JᵀW r` of the marker and coordinate tasks (Eqs. IK2, IK5) into `jtj`, `jtr`,
    /// from the workspace's positions and `positions` at `q`. Per segment, the weighted sums of
    /// the markers of its subtree (one backward pass); then per DOF `b` moving segment `i`,
    /// `F_b = M_i c_b` and `H_ab = c_a · F_b` for every DOF `a` of `i`'s chain, `g_b = c_b · f_i`
    /// (`c` the DOF's world motion about the reference point). `H_ab = 0` off the chains.
    fn normal_equations(
        &mut self,
        model: &Model,
        q: &[f64],
        targets: &[Vector3<f64>],
    ) -> Result<(), KineticsError> {
        let nv = self.step.len();
        dof_motions_world(model, &self.ws, &mut self.dof_motions).map_err(dyn_err)?;
        // Reference point: the root segment's origin (small lever arms, no cancellation).
        let o = self.ws.pose_world().first().map_or(Vec3::zeros(), |x| x.trans);
        for c in &mut self.dof_motions {
            c.lin += c.ang.cross(&o);
        }
        self.sums.fill(MarkerSums::ZERO);
        for (((&seg, w), x), pos) in
            self.marker_segment.iter().zip(&self.weights).zip(targets).zip(&self.positions)
        {
            if !x.iter().all(|v| v.is_finite()) {
                continue;
            }
            let (p, r) = (pos - o, pos - x);
            if let Some(s) = self.sums.get_mut(seg) {
                s.m += w;
                s.h += p * *w;
                s.p += (p * *w) * p.transpose();
                s.f_ang += p.cross(&r) * *w;
                s.f_lin += r * *w;
            }
        }
        for i in (1..self.sums.len()).rev() {
            if let Some(p) = self.parent[i] {
                let (head, tail) = self.sums.split_at_mut(i);
                head[p].add(&tail[0]); // ok: p < i checked in new()
            }
        }
        let jtj = self.jtj.as_mut_slice();
        jtj.fill(0.0);
        for (b, (cb, &seg)) in self.dof_motions.iter().zip(&self.dof_segment).enumerate() {
            let sums = &self.sums[seg]; // ok: segment indices of the model
            self.jtr[b] = cb.ang.dot(&sums.f_ang) + cb.lin.dot(&sums.f_lin);
            if sums.m == 0.0 {
                continue; // no marker moved by b
            }
            let f = sums.apply(cb);
            // The chain is ascending: its DOFs up to b are b's ancestors and b's joint's DOFs
            // before it (upper triangle, row a ≤ column b).
            let col = &mut jtj[b * nv..(b + 1) * nv];
            for &a in self.segment_dofs[seg].iter().take_while(|&&a| a <= b) {
                let ca = &self.dof_motions[a]; // ok: a < nv
                col[a] = ca.ang.dot(&f.ang) + ca.lin.dot(&f.lin); // ok: a ≤ b < nv
            }
        }
        // Coordinate tasks (Eq. IK2): residual q_c − q_c,ref, Jacobian the unit row e_c.
        for t in &self.tasks {
            self.jtj[(t.dof, t.dof)] += t.weight;
            self.jtr[t.dof] += t.weight * (q[t.q] - t.target); // ok: indices checked on add
        }
        Ok(())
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
        self.check(model, q, targets)?;
        let nv = model.nv();
        self.make_feasible(q);
        let (mut cost, mut m) = self.evaluate(model, q, targets)?;
        let free = self.locked.iter().filter(|l| l.is_none()).count();
        let need = free.min(6).saturating_sub(self.tasks.len());
        if m.used * 3 < need {
            return Err(KineticsError::TooFewMarkers { found: m.used, needed: need.div_ceil(3) });
        }
        let mut lambda = opts.initial_damping;
        let mut iterations = 0;
        let mut ws_at_q = true; // evaluate() just ran at q
        while iterations < opts.max_iterations {
            iterations += 1;
            // Normal equations at q (the workspace and `positions` hold q's unless the last
            // trial step was rejected).
            if !ws_at_q {
                self.evaluate(model, q, targets)?;
            }
            self.normal_equations(model, q, targets)?;
            // Active set (Eq. IK3): locked DOFs, and clamped DOFs at a bound the descent
            // direction −g would cross.
            for k in 0..nv {
                let g = self.jtr[k];
                self.held[k] = self.locked[k].is_some()
                    || match (self.bounds[k], self.scalar_q[k].and_then(|i| q.get(i))) {
                        (Some([lo, hi]), Some(&x)) => (x <= lo && g > 0.0) || (x >= hi && g < 0.0),
                        _ => false,
                    };
            }
            // Damped step; grow λ until the cost falls.
            let mut accepted = false;
            let mut decrease = 0.0;
            for _ in 0..30 {
                let (h, jtj) = (self.h.as_mut_slice(), self.jtj.as_slice());
                h.copy_from_slice(jtj);
                for d in (0..nv).map(|a| a * (nv + 1)) {
                    h[d] += lambda * jtj[d] + 1e-12; // ok: d < nv²
                }
                for (s, g) in self.step.iter_mut().zip(self.jtr.iter()) {
                    *s = -g;
                }
                // Held DOFs: their rows and columns become the identity, their step 0.
                for k in 0..nv {
                    if self.held[k] {
                        for b in 0..nv {
                            self.h[(k, b)] = 0.0;
                            self.h[(b, k)] = 0.0;
                        }
                        self.h[(k, k)] = 1.0;
                        self.step[k] = 0.0;
                    }
                }
                if !tree_ldl_solve_in_place(self.h.as_mut_slice(), &self.dof_parent, &mut self.step)
                {
                    lambda *= 10.0;
                    continue;
                }
                integrate_configuration(model, q, &self.step, 1.0, &mut self.q_trial)
                    .map_err(dyn_err)?;
                // Projection onto the ranges; the step becomes the move actually made.
                for k in 0..nv {
                    if let (Some([lo, hi]), Some(i)) = (self.bounds[k], self.scalar_q[k])
                        && let (Some(x), Some(x0)) = (self.q_trial.get_mut(i), q.get(i))
                    {
                        *x = x.clamp(lo, hi);
                        self.step[k] = *x - x0;
                    }
                }
                // Taken out of `self` for the cost evaluation (no copy, no allocation).
                let trial = std::mem::take(&mut self.q_trial);
                let c_new = self.evaluate(model, &trial, targets);
                self.q_trial = trial;
                let (c_new, m_new) = c_new?;
                ws_at_q = c_new <= cost;
                if ws_at_q {
                    q.copy_from_slice(&self.q_trial);
                    m = m_new;
                    decrease = cost - c_new;
                    cost = c_new;
                    lambda = (lambda / 3.0).max(1e-12);
                    accepted = true;
                    break;
                }
                lambda *= 4.0;
            }
            let step_norm = self.step.iter().map(|v| v * v).sum::<f64>().sqrt();
            if !accepted
                || step_norm < opts.step_tolerance
                || decrease <= opts.cost_tolerance * cost
            {
                break;
            }
        }
        if !ws_at_q {
            (cost, m) = self.evaluate(model, q, targets)?;
        }
        let wsum: f64 = self
            .weights
            .iter()
            .zip(targets)
            .filter(|(_, x)| x.iter().all(|v| v.is_finite()))
            .map(|(w, _)| w)
            .sum();
        Ok(IkFrame {
            rms: (m.weighted / wsum).sqrt(),
            max: m.max,
            used: m.used,
            iterations,
            cost,
            squared_error: m.squared,
        })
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

#[cfg(test)]
mod tests {
    use super::*;
    use exodyn_dynamics::frame_jacobian;

    /// The tree-built normal equations (Eq. IK5) against `Σ w_m J_mᵀ J_m` and `Σ w_m J_mᵀ r_m`
    /// summed marker by marker from the engine's frame Jacobians, on the 3-D lower-body preset
    /// (free, spherical and hinge joints) at a bent pose, with one marker missing and a
    /// coordinate task.
    #[test]
    fn tree_normal_equations_equal_the_marker_by_marker_sums() {
        let model = crate::presets::lower_body_3d().compile().unwrap(); // ok: test
        let names = crate::presets::lower_body_3d_markers();
        let weights: Vec<f64> = (0..names.len()).map(|k| 0.5 + 0.1 * k as f64).collect();
        let mut ik = MarkerIk::new(&model, &names, &weights).unwrap(); // ok: test
        let knee_joint = &model.joints()[model.joint_id("knee_r").unwrap().0]; // ok: test
        let knee = DofId(knee_joint.v_offset);
        ik.add_coordinate_task(&model, knee, 3.0, 0.2).unwrap(); // ok: test
        let nv = model.nv();
        let mut q = model.neutral_q();
        let v: Vec<f64> = (0..nv).map(|k| 0.3 * ((k as f64) * 1.7).sin()).collect();
        let q0 = q.clone();
        integrate_configuration(&model, &q0, &v, 1.0, &mut q).unwrap(); // ok: test
        let mut targets = vec![Vector3::zeros(); names.len()];
        ik.marker_positions(&model, &q, &mut targets).unwrap(); // ok: test
        for (k, t) in targets.iter_mut().enumerate() {
            *t += Vector3::new(0.01 * (k as f64).cos(), -0.02, 0.005 * k as f64);
        }
        targets[3] = Vector3::repeat(f64::NAN);
        ik.evaluate(&model, &q, &targets).unwrap(); // ok: test
        ik.normal_equations(&model, &q, &targets).unwrap(); // ok: test
        // Marker by marker.
        let mut ws = Workspace::new(&model);
        fk_positions(&model, &mut ws, &q).unwrap(); // ok: test
        let mut h = DMatrix::<f64>::zeros(nv, nv);
        let mut g = DVector::<f64>::zeros(nv);
        for ((f, w), x) in ik.frames.iter().zip(&weights).zip(&targets) {
            if !x.iter().all(|v| v.is_finite()) {
                continue;
            }
            let p = frame_pose(&model, &ws, *f).unwrap().trans; // ok: test
            let j = frame_jacobian(&model, &mut ws, *f).unwrap().rows(3, 3).into_owned(); // ok: test
            h += j.transpose() * &j * *w;
            g += j.transpose() * (p - x) * *w;
        }
        let t = &ik.tasks[0];
        h[(t.dof, t.dof)] += t.weight;
        g[t.dof] += t.weight * (q[t.q] - t.target);
        let scale = h.amax();
        for b in 0..nv {
            assert!(
                (ik.jtr[b] - g[b]).abs() < 1e-12 * g.amax(),
                "g[{b}]: {} vs {}",
                ik.jtr[b],
                g[b]
            );
            for a in 0..=b {
                let d = (ik.jtj[(a, b)] - h[(a, b)]).abs();
                assert!(d < 1e-12 * scale, "H[{a},{b}]: {} vs {}", ik.jtj[(a, b)], h[(a, b)]);
            }
        }
        assert!(h.amax() > 0.0 && g.amax() > 0.0);
    }
}
