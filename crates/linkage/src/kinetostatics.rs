//! Kinetostatics (docs/theory/linkage.md §5): with the motion prescribed by the driver, the
//! Lagrange multipliers of all constraints follow from one linear solve per position,
//!
//!   Φ_qᵀ λ = Q − M q̈                                                          (Eq. 20)
//!
//! (block back substitution over the block lower-triangular Φ_q, reusing the position's LU
//! factors). For a revolute joint λ is the force of its first link on its second [N]; for the
//! driver, the drive torque on the crank is τ = −λ_d [N m]. Power balance (Eq. 22):
//! `τ φ̇ = dT/dt + dV/dt − P_ext`.

use crate::analysis::Analysis;
use crate::constraints::EquationKind;
use crate::error::LinkageError;
use crate::lu;
use crate::mechanism::{JointId, LinkId, Mechanism};
use crate::vec2::Vec2;

/// The mass matrix of the links in absolute coordinates (COM frames): `diag(m, m, J)` per link,
/// constant. With Φ_q it forms the closed chain's equations of motion
/// `[M Φ_qᵀ; Φ_q 0] [q̈; λ] = [Q; γ]`.
pub fn mass_matrix(mech: &Mechanism) -> nalgebra::DMatrix<f64> {
    let n = mech.n_coords();
    let mut m = nalgebra::DMatrix::zeros(n, n);
    for (b, l) in mech.links.iter().enumerate().skip(1) {
        if let Some(c) = mech.coord(b) {
            m[(c, c)] = l.mass;
            m[(c + 1, c + 1)] = l.mass;
            m[(c + 2, c + 2)] = l.inertia;
        }
    }
    m
}

/// Generalised applied forces Q (gravity at the COMs, external point forces and couples) at
/// coordinates `q`, written into `out` [N, N m].
pub fn generalized_forces(mech: &Mechanism, q: &[f64], out: &mut [f64]) {
    out.iter_mut().for_each(|v| *v = 0.0);
    for (b, l) in mech.links.iter().enumerate().skip(1) {
        if let Some(c) = mech.coord(b) {
            out[c] += l.mass * mech.gravity.x;
            out[c + 1] += l.mass * mech.gravity.y;
        }
    }
    for ld in &mech.loads {
        if let Some(c) = mech.coord(ld.link) {
            let rs = mech.pose(q, ld.link).rotate(ld.local);
            out[c] += ld.force.x;
            out[c + 1] += ld.force.y;
            // moment about the COM: (R s) × F + couple
            out[c + 2] += rs.cross(ld.force) + ld.torque;
        }
    }
}

/// Energy rates and powers at one position [W].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PowerBalance {
    /// Drive power τ φ̇.
    pub drive: f64,
    /// dT/dt = q̇ᵀ M q̈ (kinetic energy rate).
    pub kinetic_rate: f64,
    /// dV/dt = −Σ m g·ṙ_COM (gravitational potential energy rate).
    pub potential_rate: f64,
    /// Power of the external loads Σ F·v_P + T θ̇.
    pub external: f64,
}

impl PowerBalance {
    /// `τφ̇ − (dT/dt + dV/dt − P_ext)` [W].
    pub fn residual(&self) -> f64 {
        self.drive - (self.kinetic_rate + self.potential_rate - self.external)
    }

    /// |residual| over the largest of the four terms (0 when all vanish).
    pub fn relative_residual(&self) -> f64 {
        let scale = [self.drive, self.kinetic_rate, self.potential_rate, self.external]
            .iter()
            .fold(0.0_f64, |m, v| m.max(v.abs()));
        if scale > 0.0 { self.residual().abs() / scale } else { 0.0 }
    }
}

impl Analysis<'_> {
    /// All constraint multipliers at the current position, velocity and acceleration.
    pub fn solve_loads(&mut self) -> Result<(), LinkageError> {
        let mech = self.mech;
        // f = Q − M q̈
        generalized_forces(mech, &self.q, &mut self.generalized);
        for (b, l) in mech.links.iter().enumerate().skip(1) {
            if let Some(c) = mech.coord(b) {
                self.generalized[c] -= l.mass * self.qdd[c];
                self.generalized[c + 1] -= l.mass * self.qdd[c + 1];
                self.generalized[c + 2] -= l.inertia * self.qdd[c + 2];
            }
        }
        self.back_substitute_loads();
        Ok(())
    }

    /// All constraint multipliers for a given right-hand side `f = Q − M q̈` per link coordinate
    /// (x, y, θ in the ground link's axes) [N, N m], e.g. with the inertial and applied forces
    /// of a moving ground (a walking frame) rotated into the frame's axes. `f` must hold
    /// [`Mechanism::n_coords`] values; missing ones count as 0.
    pub fn solve_loads_given(&mut self, f: &[f64]) {
        for (i, g) in self.generalized.iter_mut().enumerate() {
            *g = f.get(i).copied().unwrap_or(0.0);
        }
        self.back_substitute_loads();
    }

    fn back_substitute_loads(&mut self) {
        let mech = self.mech;
        // groups in reverse: Φ_gg,ᵀ λ_g = f_g − Σ (later equations on the group's links)ᵀ λ
        for g in (0..self.plan.groups.len()).rev() {
            let group = &self.plan.groups[g]; // ok: g < len
            let dim = group.dim;
            for (li, &l) in group.links.iter().enumerate() {
                let Some(c) = mech.coord(l) else { continue };
                for k in 0..3 {
                    let mut v = self.generalized[c + k];
                    for &e in self.touching.get(l).map(|t| t.as_slice()).unwrap_or(&[]) {
                        if group.equations.contains(&e) {
                            continue;
                        }
                        let eq = &self.plan.equations[e]; // ok: from the plan
                        let blk = &self.blocks[e]; // ok: same length
                        let jac = if eq.a == l { &blk.jac_a } else { &blk.jac_b };
                        let r0 = self.plan.row_of[e]; // ok: same length
                        for r in 0..eq.rows {
                            v -= jac[r][k] * self.lambda[r0 + r];
                        }
                    }
                    self.rhs[3 * li + k] = v;
                }
            }
            let rhs = &mut self.rhs[..dim];
            match &self.dyad_blocks[g] {
                Some(db) => db.solve_transposed(rhs),
                None => lu::solve_transposed(&self.lu[g], dim, &self.piv[g], rhs), // ok: g < len
            }
            let mut row = 0;
            for &e in &group.equations {
                let r0 = self.plan.row_of[e]; // ok: same length
                let rows = self.plan.equations[e].rows; // ok
                self.lambda[r0..r0 + rows].copy_from_slice(&self.rhs[row..row + rows]);
                row += rows;
            }
        }
    }

    /// Drive torque on the crank, applied by the link it is pivoted on [N m], counter-clockwise
    /// positive (τ = −λ_d).
    pub fn drive_torque(&self) -> f64 {
        let Some(e) = self.plan.equations.iter().position(|e| e.kind == EquationKind::Driver)
        else {
            return f64::NAN;
        };
        -self.lambda.get(self.plan.row_of[e]).copied().unwrap_or(f64::NAN) // ok: e < len
    }

    /// Reaction of joint `j`: the force [N] (world axes) of its first link on its second, and for
    /// a prismatic joint also the couple [N m] of the first on the second.
    pub fn reaction(&self, j: JointId) -> (Vec2, f64) {
        let Some(e) =
            self.plan.equations.iter().position(|e| e.joint == j && e.kind != EquationKind::Driver)
        else {
            return (Vec2::new(f64::NAN, f64::NAN), f64::NAN);
        };
        let r0 = self.plan.row_of[e]; // ok: e < len
        let (l0, l1) = (self.lambda[r0], self.lambda[r0 + 1]);
        match self.plan.equations[e].kind {
            EquationKind::Revolute => (Vec2::new(l0, l1), 0.0),
            _ => {
                // Φ = (θ_b − θ_a, nᵀd): on b the force is −λ₁ n (at its joint point), couple −λ₀
                let jt = &self.mech.joints[j]; // ok: e.joint is valid
                let n = match jt.kind {
                    crate::mechanism::JointKind::Prismatic { axis } => {
                        self.mech.pose(&self.q, jt.a).rotate(axis.perp())
                    }
                    crate::mechanism::JointKind::Revolute => Vec2::ZERO,
                };
                (n * -l1, -l0)
            }
        }
    }

    /// Kinetic energy `½ q̇ᵀ M q̇` [J].
    pub fn kinetic_energy(&self) -> f64 {
        self.links_fold(|l, m, j, v| 0.5 * (m * (v[0] * v[0] + v[1] * v[1]) + j * v[2] * v[2]) + l)
    }

    /// Gravitational potential energy `−Σ m g·r_COM` [J].
    pub fn potential_energy(&self) -> f64 {
        let mut v = 0.0;
        for (b, l) in self.mech.links.iter().enumerate().skip(1) {
            let p = self.mech.pose(&self.q, b).pos;
            v -= l.mass * self.mech.gravity.dot(p);
        }
        v
    }

    fn links_fold(&self, f: impl Fn(f64, f64, f64, [f64; 3]) -> f64) -> f64 {
        let mut acc = 0.0;
        for (b, l) in self.mech.links.iter().enumerate().skip(1) {
            let v = crate::constraints::link_velocity(self.mech, &self.qd, b);
            acc = f(acc, l.mass, l.inertia, v);
        }
        acc
    }

    /// The power balance at the current state.
    pub fn power_balance(&self) -> PowerBalance {
        let mech = self.mech;
        let mut kinetic_rate = 0.0;
        let mut potential_rate = 0.0;
        for (b, l) in mech.links.iter().enumerate().skip(1) {
            let v = crate::constraints::link_velocity(mech, &self.qd, b);
            let a = crate::constraints::link_velocity(mech, &self.qdd, b);
            kinetic_rate += l.mass * (v[0] * a[0] + v[1] * a[1]) + l.inertia * v[2] * a[2];
            potential_rate -= l.mass * (mech.gravity.x * v[0] + mech.gravity.y * v[1]);
        }
        let mut external = 0.0;
        for ld in &mech.loads {
            let vp = self.body_point_velocity(ld.link, ld.local);
            let w: f64 = crate::constraints::link_velocity(mech, &self.qd, ld.link)[2];
            external += ld.force.dot(vp) + ld.torque * w;
        }
        PowerBalance {
            drive: self.drive_torque() * self.rate,
            kinetic_rate,
            potential_rate,
            external,
        }
    }

    /// Force magnitude of the reaction of joint `j` [N].
    pub fn reaction_magnitude(&self, j: JointId) -> f64 {
        self.reaction(j).0.norm()
    }

    /// Mass of link `l` [kg] (0 for unknown ids).
    pub fn link_mass(&self, l: LinkId) -> f64 {
        self.mech.links.get(l).map(|x| x.mass).unwrap_or(0.0)
    }
}
