//! Position, velocity and acceleration analysis (docs/theory/linkage.md §3–4).
//!
//! Positions: group by group in the plan's order; dyads in closed form (the branch chosen once
//! in the plan, angles kept continuous), Newton groups by Newton–Raphson from the previous
//! solution. Velocities and accelerations: `Φ_q q̇ = −Φ_t` and `Φ_q q̈ = γ`, solved by block
//! forward substitution over the block lower-triangular Φ_q (one LU per group, shared by the
//! velocity, acceleration and load solves of the position).

use crate::analysis::Analysis;
use crate::constraints::{EquationKind, Frame, evaluate_frames, gamma, link_velocity};

const IDENTITY_FRAME: Frame = Frame { pose: Pose2::IDENTITY, sin: 0.0, cos: 1.0 };
use crate::dyad::{DyadSolution, rrp, rrr};
use crate::dyad_block::{CrankBlock, DyadBlock, FastBlock};
use crate::error::LinkageError;
use crate::lu;
use crate::mechanism::{JointKind, LinkId};
use crate::structure::{GroupKind, local_on, other};
use crate::vec2::{Pose2, Vec2, nearest_angle};

/// Below this |sin| of the angle between a dyad's links the position counts as a dead centre.
pub const DEAD_CENTRE_SINE: f64 = 1e-7;
/// Relative pivot below which a group's Jacobian block counts as singular.
pub const SINGULAR_PIVOT: f64 = 1e-10;
/// Newton–Raphson: largest crank step taken at once [rad], iterations, tolerance [m].
pub const NEWTON_STEP: f64 = 0.05;
const NEWTON_ITERATIONS: usize = 50;
const NEWTON_TOL: f64 = 1e-13;
/// Largest change of crank angle one [`Analysis::solve_position`] call accepts [rad] (bounds
/// the continuation steps; 1000 turns).
pub const MAX_CRANK_JUMP: f64 = 2000.0 * std::f64::consts::PI;

impl Analysis<'_> {
    /// Solves the positions at crank angle `phi` [rad] and factors the Jacobian blocks.
    ///
    /// `phi` must be finite and within [`MAX_CRANK_JUMP`] of the last solved angle (Newton
    /// continuation takes steps of [`NEWTON_STEP`] between them); otherwise an error.
    pub fn solve_position(&mut self, phi: f64) -> Result<(), LinkageError> {
        if !phi.is_finite() || (self.has_newton && (phi - self.phi).abs() > MAX_CRANK_JUMP) {
            return Err(LinkageError::Invalid {
                file: self.mech.name.clone(),
                field: "crank angle".into(),
                message: format!(
                    "{phi} rad (last solved {} rad): must be finite and within {MAX_CRANK_JUMP} \
                     rad of the last solved angle; approach it in smaller steps",
                    self.phi
                ),
            });
        }
        if self.has_newton {
            let steps = ((phi - self.phi).abs() / NEWTON_STEP).ceil().max(1.0) as usize;
            let start = self.phi;
            for k in 1..steps {
                self.position_once(start + (phi - start) * k as f64 / steps as f64)?;
            }
        }
        self.position_once(phi)?;
        self.factor_blocks()
    }

    /// Sets link `l`'s pose from its angle θ and the body point `s` that is at world `p`.
    fn set_pose(&mut self, l: LinkId, theta: f64, s: Vec2, p: Vec2) {
        let (sn, cs) = theta.sin_cos();
        self.set_pose_sc(l, theta, sn, cs, s, p);
    }

    /// [`Self::set_pose`] with sin θ and cos θ already known.
    fn set_pose_sc(&mut self, l: LinkId, theta: f64, sn: f64, cs: f64, s: Vec2, p: Vec2) {
        let pos = p - s.rotated_sc(sn, cs);
        if let Some(i) = self.mech.coord(l) {
            self.q[i] = pos.x;
            self.q[i + 1] = pos.y;
            self.q[i + 2] = theta;
        }
        if let Some(f) = self.frames.get_mut(l) {
            *f = Frame { pose: Pose2 { pos, angle: theta }, sin: sn, cos: cs };
        }
    }

    /// Refreshes the frames of links whose coordinates were changed in `q` directly.
    fn refresh_frames(&mut self, g: usize) {
        for &l in &self.plan.groups[g].links {
            // ok: g < len (callers iterate over the groups)
            let pose = self.mech.pose(&self.q, l);
            let (sn, cs) = pose.angle.sin_cos();
            if let Some(f) = self.frames.get_mut(l) {
                *f = Frame { pose, sin: sn, cos: cs };
            }
        }
    }

    /// Pose of link `l` through two of its points: `s1` at world `p1`, `s2` at world `p2`.
    /// `body` holds (sin β, cos β) of the constant β = ang(s2 − s1) in the link frame and
    /// `len` = |s2 − s1|: θ = ang(p2 − p1) − β, its sine and cosine from the unit vector
    /// (p2 − p1)/len without trigonometric calls.
    fn place(&mut self, l: LinkId, s1: Vec2, p1: Vec2, body: (f64, f64), len: f64, p2: Vec2) {
        let prev = self.frames.get(l).map(|f| f.pose.angle).unwrap_or(0.0);
        let u = (p2 - p1) * (1.0 / len);
        let (sb, cb) = body;
        let (sn, cs) = (u.y * cb - u.x * sb, u.x * cb + u.y * sb);
        let theta = nearest_angle(sn.atan2(cs), prev);
        self.set_pose_sc(l, theta, sn, cs, s1, p1);
    }

    fn frame(&self, l: LinkId) -> Frame {
        self.frames.get(l).copied().unwrap_or(Frame { pose: Pose2::IDENTITY, sin: 0.0, cos: 1.0 })
    }

    fn joint_world(&self, j: usize, on: LinkId) -> Vec2 {
        let s = local_on(self.mech, j, on).unwrap_or_default();
        let f = self.frame(on);
        f.pose.pos + f.rotate(s)
    }

    fn position_once(&mut self, phi: f64) -> Result<(), LinkageError> {
        let mech = self.mech;
        for g in 0..self.plan.groups.len() {
            let kind = self.plan.groups[g].kind; // ok: g < len
            match kind {
                GroupKind::Crank { link, known } => {
                    let dj = mech.driver.joint;
                    let Some(jt) = mech.joints.get(dj) else { continue };
                    let rel = phi - mech.driver.phi_ref;
                    let base = self.frame(known).pose.angle;
                    let theta = if jt.b == link { base + rel } else { base - rel };
                    let p = self.joint_world(dj, known);
                    let s = local_on(mech, dj, link).unwrap_or_default();
                    self.set_pose(link, theta, s, p);
                }
                GroupKind::Rrr { l1, l2, j1, j2, branch, .. } => {
                    let (k1, k2) =
                        (other(mech, j1, l1).unwrap_or(0), other(mech, j2, l2).unwrap_or(0));
                    let (p1, p2) = (self.joint_world(j1, k1), self.joint_world(j2, k2));
                    let s1 = local_on(mech, j1, l1).unwrap_or_default();
                    let s2 = local_on(mech, j2, l2).unwrap_or_default();
                    let [len1, len2] = self.dyad_lengths[g]; // ok: g < len
                    match rrr(p1, p2, len1, len2, branch) {
                        DyadSolution::Open { distance, min_reach, max_reach } => {
                            return Err(self.open_error(g, phi, distance, min_reach, max_reach));
                        }
                        DyadSolution::Assembled { mid, sine } => {
                            if sine < DEAD_CENTRE_SINE {
                                return Err(self.dead_error(g, phi, sine));
                            }
                            self.transmission[g] = sine;
                            let [b1, b2] = self.body_angles[g]; // ok: g < len
                            self.place(l1, s1, p1, b1, len1, mid);
                            self.place(l2, s2, p2, b2, len2, mid);
                        }
                    }
                }
                GroupKind::Rrp { l1, l2, j1, jm, j2, branch } => {
                    let Some(jt) = mech.joints.get(j2) else { continue };
                    let JointKind::Prismatic { axis } = jt.kind else { continue };
                    let k1 = other(mech, j1, l1).unwrap_or(0);
                    let p1 = self.joint_world(j1, k1);
                    let gf = self.frame(jt.a);
                    let guide = gf.pose;
                    let s1 = local_on(mech, j1, l1).unwrap_or_default();
                    let m2 = local_on(mech, jm, l2).unwrap_or_default();
                    let theta2 = guide.angle; // relative rotation zero, as at the reference pose
                    let line0 = guide.pos + gf.rotate(jt.s_a) + gf.rotate(m2 - jt.s_b);
                    let u = gf.rotate(axis);
                    let [len1, _] = self.dyad_lengths[g]; // ok: g < len
                    match rrp(p1, line0, u, len1, branch) {
                        DyadSolution::Open { distance, min_reach, max_reach } => {
                            return Err(self.open_error(g, phi, distance, min_reach, max_reach));
                        }
                        DyadSolution::Assembled { mid, sine } => {
                            if sine < DEAD_CENTRE_SINE {
                                return Err(self.dead_error(g, phi, sine));
                            }
                            self.transmission[g] = sine;
                            let [b1, _] = self.body_angles[g]; // ok: g < len
                            self.place(l1, s1, p1, b1, len1, mid);
                            self.set_pose(l2, theta2, m2, mid);
                        }
                    }
                }
                GroupKind::Newton => self.newton(g, phi)?,
            }
        }
        self.phi = phi;
        Ok(())
    }

    fn open_error(&self, g: usize, phi: f64, distance: f64, min: f64, max: f64) -> LinkageError {
        LinkageError::CannotAssemble {
            mechanism: self.mech.name.clone(),
            dyad: self.plan.groups.get(g).map(|x| x.name.clone()).unwrap_or_default(),
            angle: phi,
            distance,
            min_reach: min,
            max_reach: max,
        }
    }

    fn dead_error(&self, g: usize, phi: f64, sine: f64) -> LinkageError {
        LinkageError::DeadCentre {
            mechanism: self.mech.name.clone(),
            dyad: self.plan.groups.get(g).map(|x| x.name.clone()).unwrap_or_default(),
            angle: phi,
            sine,
        }
    }

    /// Newton–Raphson on group `g`: `Φ_q,gg Δq_g = −Φ_g`, from the current coordinates.
    fn newton(&mut self, g: usize, phi: f64) -> Result<(), LinkageError> {
        let mech = self.mech;
        let dim = self.plan.groups[g].dim; // ok: g < len
        let mut residual = f64::INFINITY;
        for it in 0..NEWTON_ITERATIONS {
            residual = self.assemble_group(g, phi);
            if residual < NEWTON_TOL {
                return Ok(());
            }
            let (lu, piv) = (&mut self.lu[g], &mut self.piv[g]); // ok: g < len
            if let Err((_, ratio)) = lu::factor(lu, dim, piv, SINGULAR_PIVOT) {
                return Err(LinkageError::DeadCentre {
                    mechanism: mech.name.clone(),
                    dyad: self.plan.groups[g].name.clone(), // ok: g < len
                    angle: phi,
                    sine: ratio,
                });
            }
            let rhs = &mut self.rhs[..dim];
            lu::solve(lu, dim, piv, rhs);
            let group = &self.plan.groups[g]; // ok: g < len
            for (li, &l) in group.links.iter().enumerate() {
                if let Some(c) = mech.coord(l) {
                    for k in 0..3 {
                        self.q[c + k] -= self.rhs[3 * li + k];
                    }
                }
            }
            self.refresh_frames(g);
            if it + 1 == NEWTON_ITERATIONS {
                break;
            }
        }
        Err(LinkageError::NoConvergence {
            mechanism: mech.name.clone(),
            group: self.plan.groups[g].name.clone(), // ok: g < len
            angle: phi,
            iterations: NEWTON_ITERATIONS,
            residual,
        })
    }

    /// Evaluates group `g`'s equations at the current q: its Jacobian block into `lu[g]`, its
    /// residual into `rhs`. Returns the largest |Φ| of the group.
    fn assemble_group(&mut self, g: usize, phi: f64) -> f64 {
        let mech = self.mech;
        let group = &self.plan.groups[g]; // ok: g < len
        let dim = group.dim;
        let lu = &mut self.lu[g]; // ok: g < len
        lu.iter_mut().for_each(|v| *v = 0.0);
        let mut row = 0;
        let mut worst: f64 = 0.0;
        for &e in &group.equations {
            let eq = &self.plan.equations[e]; // ok: e from the plan
            let blk = &mut self.blocks[e]; // ok: same length as equations
            let (fa, fb) = (
                self.frames.get(eq.a).copied().unwrap_or(IDENTITY_FRAME),
                self.frames.get(eq.b).copied().unwrap_or(IDENTITY_FRAME),
            );
            evaluate_frames(mech, eq, fa, fb, None, phi, blk);
            for r in 0..eq.rows {
                self.rhs[row + r] = blk.residual[r];
                worst = worst.max(blk.residual[r].abs());
                for (li, &l) in group.links.iter().enumerate() {
                    let jac = if eq.a == l {
                        &blk.jac_a
                    } else if eq.b == l {
                        &blk.jac_b
                    } else {
                        continue;
                    };
                    for k in 0..3 {
                        lu[(row + r) * dim + 3 * li + k] += jac[r][k];
                    }
                }
            }
            row += eq.rows;
        }
        worst
    }

    /// Evaluates the three equations of RRR group `g` (their blocks are reused by the velocity,
    /// acceleration and load solves) and reads the dyad block from them.
    fn dyad_block_direct(&mut self, g: usize, l1: LinkId, l2: LinkId) -> Option<DyadBlock> {
        let mech = self.mech;
        let group = &self.plan.groups[g]; // ok: g < len
        let &[e1, em, e2] = group.equations.as_slice() else { return None };
        for e in [e1, em, e2] {
            let eq = self.plan.equations.get(e)?;
            let (fa, fb) = (
                self.frames.get(eq.a).copied().unwrap_or(IDENTITY_FRAME),
                self.frames.get(eq.b).copied().unwrap_or(IDENTITY_FRAME),
            );
            evaluate_frames(mech, eq, fa, fb, None, self.phi, self.blocks.get_mut(e)?);
        }
        let eqs = &self.plan.equations;
        DyadBlock::from_equations(
            [eqs.get(e1)?, eqs.get(em)?, eqs.get(e2)?],
            [self.blocks.get(e1)?, self.blocks.get(em)?, self.blocks.get(e2)?],
            l1,
            l2,
        )
    }

    /// Evaluates every equation's blocks at the current position and LU-factors each group's
    /// diagonal block of Φ_q (a singular block is a dead centre).
    fn factor_blocks(&mut self) -> Result<(), LinkageError> {
        for g in 0..self.plan.groups.len() {
            let dim = self.plan.groups[g].dim; // ok: g < len
            // RRR dyads: eliminate the translations (dyad_block), read straight from the
            // equations' blocks; others (and dyads that do not fit): assembled block, LU
            self.dyad_blocks[g] = match self.plan.groups[g].kind {
                GroupKind::Rrr { l1, l2, .. } => match self.dyad_block_direct(g, l1, l2) {
                    Some(db) => Some(FastBlock::Dyad(db)),
                    None => {
                        self.assemble_group(g, self.phi);
                        DyadBlock::from_matrix(&self.lu[g]).map(FastBlock::Dyad)
                    }
                },
                GroupKind::Crank { .. } => {
                    self.assemble_group(g, self.phi);
                    CrankBlock::from_matrix(&self.lu[g]).map(FastBlock::Crank)
                }
                _ => {
                    self.assemble_group(g, self.phi);
                    None
                }
            };
            if let Some(fb) = self.dyad_blocks[g] {
                let c = match fb {
                    // the square-root-free test decides all but borderline blocks
                    FastBlock::Dyad(db) if db.clearly_above(SINGULAR_PIVOT) => 1.0,
                    FastBlock::Dyad(db) => db.conditioning(),
                    FastBlock::Crank(_) => 1.0,
                };
                if !(c > SINGULAR_PIVOT) {
                    return Err(LinkageError::DeadCentre {
                        mechanism: self.mech.name.clone(),
                        dyad: self.plan.groups[g].name.clone(), // ok: g < len
                        angle: self.phi,
                        sine: c,
                    });
                }
                continue;
            }
            match lu::factor(&mut self.lu[g], dim, &mut self.piv[g], SINGULAR_PIVOT) {
                Ok(ratio) => {
                    if self.plan.groups[g].kind == GroupKind::Newton {
                        self.transmission[g] = ratio;
                    }
                }
                Err((_, ratio)) => {
                    return Err(LinkageError::DeadCentre {
                        mechanism: self.mech.name.clone(),
                        dyad: self.plan.groups[g].name.clone(), // ok: g < len
                        angle: self.phi,
                        sine: ratio,
                    });
                }
            }
        }
        Ok(())
    }

    /// Block forward substitution of `Φ_q x = b`, where `b` comes from `term(blocks, row)` and
    /// the result is written to `x` (q̇ or q̈ layout).
    fn forward_substitute(&mut self, accel: bool) {
        let mech = self.mech;
        for g in 0..self.plan.groups.len() {
            let group = &self.plan.groups[g]; // ok: g < len
            let dim = group.dim;
            let mut row = 0;
            for &e in &group.equations {
                let eq = &self.plan.equations[e]; // ok: from the plan
                let blk = &self.blocks[e]; // ok: same length
                let driver = eq.kind == EquationKind::Driver;
                for r in 0..eq.rows {
                    // the driver row: Φ_t = −φ̇, γ = φ̈ (the crank law's rate and acceleration)
                    let mut b = match (accel, driver) {
                        (true, true) => self.crank_accel,
                        (false, true) => self.rate,
                        (true, false) => blk.gamma[r],
                        (false, false) => -blk.phi_t[r],
                    };
                    // move the columns of links located earlier to the right-hand side
                    for (l, jac) in [(eq.a, &blk.jac_a), (eq.b, &blk.jac_b)] {
                        if self.group_of_link.get(l).copied() == Some(g) {
                            continue;
                        }
                        if let Some(c) = mech.coord(l) {
                            let x = if accel { &self.qdd } else { &self.qd };
                            b -= jac[r][0] * x[c] + jac[r][1] * x[c + 1] + jac[r][2] * x[c + 2];
                        }
                    }
                    self.rhs[row + r] = b;
                }
                row += eq.rows;
            }
            let rhs = &mut self.rhs[..dim];
            match &self.dyad_blocks[g] {
                Some(db) => db.solve(rhs),
                None => lu::solve(&self.lu[g], dim, &self.piv[g], rhs), // ok: g < len
            }
            let x = if accel { &mut self.qdd } else { &mut self.qd };
            for (li, &l) in group.links.iter().enumerate() {
                if let Some(c) = mech.coord(l) {
                    x[c..c + 3].copy_from_slice(&self.rhs[3 * li..3 * li + 3]);
                }
            }
        }
    }

    /// Sets the crank rate φ̇ [rad/s] and acceleration φ̈ [rad/s²] used by the next velocity and
    /// acceleration solves (by default the driver's constant ω and 0).
    pub fn set_crank_motion(&mut self, rate: f64, accel: f64) {
        self.rate = rate;
        self.crank_accel = accel;
    }

    /// Velocities from `Φ_q q̇ = −Φ_t` at the current position.
    pub fn solve_velocity(&mut self) -> Result<(), LinkageError> {
        self.forward_substitute(false);
        Ok(())
    }

    /// Accelerations from `Φ_q q̈ = γ(q, q̇)` at the current position and velocity.
    pub fn solve_acceleration(&mut self) -> Result<(), LinkageError> {
        let mech = self.mech;
        for (e, eq) in self.plan.equations.iter().enumerate() {
            let (va, vb) =
                (link_velocity(mech, &self.qd, eq.a), link_velocity(mech, &self.qd, eq.b));
            if let Some(b) = self.blocks.get_mut(e) {
                b.gamma = gamma(eq, b, va, vb);
            }
        }
        self.forward_substitute(true);
        Ok(())
    }
}

#[cfg(test)]
#[path = "tests/kinematics_unit.rs"]
mod tests;
