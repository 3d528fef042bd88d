//! Velocity/acceleration and load solves on the 6 × 6 Jacobian block of an RRR dyad by
//! eliminating the translations (docs/theory/linkage.md §2, Eq. 19a). With rows (outer joint 1,
//! middle joint, outer joint 2) and columns (x₁, y₁, θ₁, x₂, y₂, θ₂) the block is
//!
//!   [ S₁I  a₁   0    0  ]
//!   [ M₁I  c₁  M₂I   c₂ ]
//!   [  0   0   S₂I   a₂ ]
//!
//! (S, M = ±1, a, c 2-vectors), so `J x = b` reduces to the 2 × 2 system
//! `[k₁ k₂] (θ̇₁, θ̇₂) = b_m − (M₁/S₁) b₁ − (M₂/S₂) b₂` with `kᵢ = cᵢ − (Mᵢ/Sᵢ) aᵢ`, and `Jᵀ λ = f`
//! to `[k₁ k₂]ᵀ λ_m = (g₁ − a₁·f₁/S₁, g₂ − a₂·f₂/S₂)`. det[k₁ k₂] = 0 is the dyad's dead centre.

use crate::constraints::{Equation, EquationBlocks, EquationKind};
use crate::mechanism::LinkId;

/// Entries of the block (row-major 6 × 6) that the elimination needs.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct DyadBlock {
    s1: f64,
    s2: f64,
    m1: f64,
    m2: f64,
    a1: [f64; 2],
    a2: [f64; 2],
    k1: [f64; 2],
    k2: [f64; 2],
    det: f64,
}

impl DyadBlock {
    /// Reads the block from a row-major 6 × 6 matrix; `None` when it has not the dyad's pattern
    /// (then the general LU is used).
    pub fn from_matrix(j: &[f64]) -> Option<DyadBlock> {
        if j.len() < 36 {
            return None;
        }
        let at = |r: usize, c: usize| j[r * 6 + c];
        let (s1, m1, m2, s2) = (at(0, 0), at(2, 0), at(2, 3), at(4, 3));
        let unit = |v: f64| v == 1.0 || v == -1.0;
        // the identity pattern of the translation columns
        let pattern = unit(s1)
            && at(1, 1) == s1
            && at(0, 1) == 0.0
            && at(1, 0) == 0.0
            && unit(m1)
            && at(3, 1) == m1
            && at(2, 1) == 0.0
            && at(3, 0) == 0.0
            && unit(m2)
            && at(3, 4) == m2
            && at(2, 4) == 0.0
            && at(3, 3) == 0.0
            && unit(s2)
            && at(5, 4) == s2
            && at(4, 4) == 0.0
            && at(5, 3) == 0.0
            && (0..2).all(|r| (3..6).all(|c| at(r, c) == 0.0))
            && (4..6).all(|r| (0..3).all(|c| at(r, c) == 0.0));
        if !pattern {
            return None;
        }
        let a1 = [at(0, 2), at(1, 2)];
        let a2 = [at(4, 5), at(5, 5)];
        let c1 = [at(2, 2), at(3, 2)];
        let c2 = [at(2, 5), at(3, 5)];
        let (r1, r2) = (m1 / s1, m2 / s2);
        let k1 = [c1[0] - r1 * a1[0], c1[1] - r1 * a1[1]];
        let k2 = [c2[0] - r2 * a2[0], c2[1] - r2 * a2[1]];
        let det = k1[0] * k2[1] - k1[1] * k2[0];
        Some(DyadBlock { s1, s2, m1, m2, a1, a2, k1, k2, det })
    }

    /// The same block read directly from the three revolute equations of the dyad (rows: outer
    /// joint 1, middle joint, outer joint 2; unknowns: links `l1`, `l2`), without assembling the
    /// dense 6 × 6 matrix. Gives exactly what [`DyadBlock::from_matrix`] gives on the assembled
    /// block; `None` when the equations are not three revolute joints chaining
    /// located link – `l1` – `l2` – located link (then the caller assembles and uses LU).
    pub fn from_equations(
        eqs: [&Equation; 3],
        blocks: [&EquationBlocks; 3],
        l1: LinkId,
        l2: LinkId,
    ) -> Option<DyadBlock> {
        if l1 == l2 || eqs.iter().any(|e| e.kind != EquationKind::Revolute) {
            return None;
        }
        // the Jacobian rows of equation k on link l; None when l is not exactly one of its links
        let on = |k: usize, l: LinkId| -> Option<[[f64; 3]; 2]> {
            let (e, b) = (eqs[k], blocks[k]);
            match (e.a == l, e.b == l) {
                (true, false) => Some(b.jac_a),
                (false, true) => Some(b.jac_b),
                _ => None,
            }
        };
        let touches = |k: usize, l: LinkId| eqs[k].a == l || eqs[k].b == l;
        // outer joints must not touch the other link of the dyad (those entries must be zero)
        if touches(0, l2) || touches(2, l1) {
            return None;
        }
        let (j1, jm1, jm2, j2) = (on(0, l1)?, on(1, l1)?, on(1, l2)?, on(2, l2)?);
        let s1 = j1[0][0];
        let m1 = jm1[0][0];
        let m2 = jm2[0][0];
        let s2 = j2[0][0];
        let a1 = [j1[0][2], j1[1][2]];
        let a2 = [j2[0][2], j2[1][2]];
        let c1 = [jm1[0][2], jm1[1][2]];
        let c2 = [jm2[0][2], jm2[1][2]];
        let (r1, r2) = (m1 / s1, m2 / s2);
        let k1 = [c1[0] - r1 * a1[0], c1[1] - r1 * a1[1]];
        let k2 = [c2[0] - r2 * a2[0], c2[1] - r2 * a2[1]];
        let det = k1[0] * k2[1] - k1[1] * k2[0];
        Some(DyadBlock { s1, s2, m1, m2, a1, a2, k1, k2, det })
    }

    /// |det[k₁ k₂]| over |k₁||k₂|: the sine of the angle between the two columns (0 at a dead
    /// centre).
    pub fn conditioning(&self) -> f64 {
        let n = (self.k1[0].hypot(self.k1[1])) * (self.k2[0].hypot(self.k2[1]));
        if n > 0.0 { (self.det / n).abs() } else { 0.0 }
    }

    /// True when [`Self::conditioning`] certainly exceeds `tol` (det² > (2 tol)² |k₁|²|k₂|², a
    /// margin of 2 that rounding cannot cross), decided without square roots; false says
    /// nothing (compute the conditioning).
    pub fn clearly_above(&self, tol: f64) -> bool {
        let n2 = (self.k1[0] * self.k1[0] + self.k1[1] * self.k1[1])
            * (self.k2[0] * self.k2[0] + self.k2[1] * self.k2[1]);
        self.det * self.det > 4.0 * tol * tol * n2
    }

    /// Solves `J x = b` in place (b: 6 rows → x: 6 coordinates).
    pub fn solve(&self, b: &mut [f64]) {
        let (r1, r2) = (self.m1 / self.s1, self.m2 / self.s2);
        let rhs = [b[2] - r1 * b[0] - r2 * b[4], b[3] - r1 * b[1] - r2 * b[5]];
        // Cramer on [k₁ k₂] (w₁, w₂) = rhs
        let w1 = (rhs[0] * self.k2[1] - rhs[1] * self.k2[0]) / self.det;
        let w2 = (self.k1[0] * rhs[1] - self.k1[1] * rhs[0]) / self.det;
        let x1 = (b[0] - self.a1[0] * w1) / self.s1;
        let y1 = (b[1] - self.a1[1] * w1) / self.s1;
        let x2 = (b[4] - self.a2[0] * w2) / self.s2;
        let y2 = (b[5] - self.a2[1] * w2) / self.s2;
        b[..6].copy_from_slice(&[x1, y1, w1, x2, y2, w2]);
    }

    /// Solves `Jᵀ λ = f` in place (f: 6 coordinates → λ: 6 rows).
    pub fn solve_transposed(&self, f: &mut [f64]) {
        let g1 = f[2] - (self.a1[0] * f[0] + self.a1[1] * f[1]) / self.s1;
        let g2 = f[5] - (self.a2[0] * f[3] + self.a2[1] * f[4]) / self.s2;
        // [k₁ᵀ; k₂ᵀ] λ_m = (g₁, g₂)
        let lx = (g1 * self.k2[1] - g2 * self.k1[1]) / self.det;
        let ly = (self.k1[0] * g2 - self.k2[0] * g1) / self.det;
        let l1 = [(f[0] - self.m1 * lx) / self.s1, (f[1] - self.m1 * ly) / self.s1];
        let l2 = [(f[3] - self.m2 * lx) / self.s2, (f[4] - self.m2 * ly) / self.s2];
        f[..6].copy_from_slice(&[l1[0], l1[1], lx, ly, l2[0], l2[1]]);
    }
}

/// The crank's 3 × 3 block: rows (driven revolute joint: `[S I, a]`, driver: `[0 0 d]`),
/// columns (x, y, θ) of the crank.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct CrankBlock {
    s: f64,
    d: f64,
    a: [f64; 2],
}

impl CrankBlock {
    /// Reads the block from a row-major 3 × 3 matrix; `None` without the crank's pattern.
    pub fn from_matrix(j: &[f64]) -> Option<CrankBlock> {
        if j.len() < 9 {
            return None;
        }
        let unit = |v: f64| v == 1.0 || v == -1.0;
        let (s, d) = (j[0], j[8]);
        let pattern = unit(s)
            && j[4] == s
            && j[1] == 0.0
            && j[3] == 0.0
            && unit(d)
            && j[6] == 0.0
            && j[7] == 0.0;
        pattern.then_some(CrankBlock { s, d, a: [j[2], j[5]] })
    }

    /// Solves `J x = b` in place.
    pub fn solve(&self, b: &mut [f64]) {
        let w = b[2] / self.d;
        b[0] = (b[0] - self.a[0] * w) / self.s;
        b[1] = (b[1] - self.a[1] * w) / self.s;
        b[2] = w;
    }

    /// Solves `Jᵀ λ = f` in place.
    pub fn solve_transposed(&self, f: &mut [f64]) {
        let (lx, ly) = (f[0] / self.s, f[1] / self.s);
        let ld = (f[2] - self.a[0] * lx - self.a[1] * ly) / self.d;
        f[..3].copy_from_slice(&[lx, ly, ld]);
    }
}

/// A group block solved without LU.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FastBlock {
    /// An RRR dyad.
    Dyad(DyadBlock),
    /// The crank.
    Crank(CrankBlock),
}

impl FastBlock {
    /// Solves `J x = b` in place.
    pub fn solve(&self, b: &mut [f64]) {
        match self {
            FastBlock::Dyad(d) => d.solve(b),
            FastBlock::Crank(c) => c.solve(b),
        }
    }

    /// Solves `Jᵀ λ = f` in place.
    pub fn solve_transposed(&self, f: &mut [f64]) {
        match self {
            FastBlock::Dyad(d) => d.solve_transposed(f),
            FastBlock::Crank(c) => c.solve_transposed(f),
        }
    }
}

#[cfg(test)]
#[path = "tests/dyad_block_unit.rs"]
mod tests;
