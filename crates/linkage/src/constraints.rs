//! Constraint equations Φ(q, t) = 0 of the joints and the driver in absolute coordinates, their
//! Jacobian blocks Φ_q, the time derivative Φ_t and the acceleration right-hand side γ
//! (docs/theory/linkage.md, Eqs. 14–19; Nikravesh 1988, ch. 3).
//!
//! - revolute joint of links a, b at s_a, s_b:  Φ = r_a + R_a s_a − r_b − R_b s_b  (2 rows)
//! - prismatic joint with normal n (in a):      Φ = (θ_b − θ_a,  nᵀ(P_b − P_a))  (2 rows)
//! - driver at a revolute joint:                Φ = θ_b − θ_a − (φ(t) − φ_ref)   (1 row)

use crate::mechanism::{JointId, JointKind, LinkId, Mechanism};
use crate::vec2::{Pose2, Vec2};

/// What an equation constrains.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EquationKind {
    /// The two rows of a revolute joint.
    Revolute,
    /// The two rows of a prismatic joint (relative rotation, distance from the slide line).
    Prismatic,
    /// The driver's rotation law (one row).
    Driver,
}

/// One joint's (or the driver's) constraint rows.
#[derive(Debug, Clone, Copy)]
pub struct Equation {
    /// Kind.
    pub kind: EquationKind,
    /// The joint (for the driver: the driven joint).
    pub joint: JointId,
    /// First link.
    pub a: LinkId,
    /// Second link.
    pub b: LinkId,
    /// Number of rows (2, or 1 for the driver).
    pub rows: usize,
}

/// The equations of a mechanism: one per joint in joint order, then the driver.
pub fn equations(mech: &Mechanism) -> Vec<Equation> {
    let mut v: Vec<Equation> = mech
        .joints
        .iter()
        .enumerate()
        .map(|(i, j)| Equation {
            kind: match j.kind {
                JointKind::Revolute => EquationKind::Revolute,
                JointKind::Prismatic { .. } => EquationKind::Prismatic,
            },
            joint: i,
            a: j.a,
            b: j.b,
            rows: 2,
        })
        .collect();
    if let Some(j) = mech.joints.get(mech.driver.joint) {
        v.push(Equation {
            kind: EquationKind::Driver,
            joint: mech.driver.joint,
            a: j.a,
            b: j.b,
            rows: 1,
        });
    }
    v
}

/// Values of one equation at a state: residual Φ, Jacobian blocks ∂Φ/∂q_a and ∂Φ/∂q_b
/// (columns x, y, θ), Φ_t and γ (rows beyond `rows` are zero).
#[derive(Debug, Clone, Copy, Default)]
pub struct EquationBlocks {
    /// Residual Φ [m or rad].
    pub residual: [f64; 2],
    /// ∂Φ/∂(x_a, y_a, θ_a).
    pub jac_a: [[f64; 3]; 2],
    /// ∂Φ/∂(x_b, y_b, θ_b).
    pub jac_b: [[f64; 3]; 2],
    /// ∂Φ/∂t.
    pub phi_t: [f64; 2],
    /// γ = −(Φ_q q̇)_q q̇ − 2Φ_qt q̇ − Φ_tt, so that Φ_q q̈ = γ.
    pub gamma: [f64; 2],
    /// `R_a s_a`, `R_b s_b` in world axes [m] (kept for γ).
    pub arms: [Vec2; 2],
    /// Prismatic joints: the normal n and the separation d = P_b − P_a (kept for γ).
    pub slide: [Vec2; 2],
}

/// γ of equation `eq` from its evaluated blocks and the two links' velocities (Eq. 19).
pub fn gamma(eq: &Equation, blk: &EquationBlocks, va: [f64; 3], vb: [f64; 3]) -> [f64; 2] {
    let [ra_s, rb_s] = blk.arms;
    match eq.kind {
        // γ = R_a s_a θ̇_a² − R_b s_b θ̇_b²
        EquationKind::Revolute => {
            let g = ra_s * (va[2] * va[2]) - rb_s * (vb[2] * vb[2]);
            [g.x, g.y]
        }
        // the crank's φ̈ is supplied by the caller
        EquationKind::Driver => [0.0; 2],
        EquationKind::Prismatic => {
            let [n, d] = blk.slide;
            let (wa, wb) = (va[2], vb[2]);
            let d_dot = Vec2::new(vb[0], vb[1]) + rb_s.perp() * wb
                - Vec2::new(va[0], va[1])
                - ra_s.perp() * wa;
            // d²(nᵀd)/dt² minus its q̈ terms: −nᵀd θ̇a² + 2θ̇a ⊥nᵀḋ + nᵀ(R_a s_a θ̇a² − R_b s_b θ̇b²)
            let rest = -n.dot(d) * wa * wa
                + 2.0 * wa * n.perp().dot(d_dot)
                + n.dot(ra_s * (wa * wa) - rb_s * (wb * wb));
            [0.0, -rest]
        }
    }
}

/// Link velocity (ẋ, ẏ, θ̇) of link `b` from `qd` (zero for the ground).
pub fn link_velocity(mech: &Mechanism, qd: &[f64], b: LinkId) -> [f64; 3] {
    match mech.coord(b) {
        Some(i) if i + 2 < qd.len() => [qd[i], qd[i + 1], qd[i + 2]],
        _ => [0.0; 3],
    }
}

/// Evaluates equation `eq` at coordinates `q` and crank angle `phi` [rad]; with velocities
/// `qd` it also fills γ.
pub fn evaluate(
    mech: &Mechanism,
    eq: &Equation,
    q: &[f64],
    qd: Option<&[f64]>,
    phi: f64,
    out: &mut EquationBlocks,
) {
    let frame = |b| {
        let p = mech.pose(q, b);
        let (s, c) = p.angle.sin_cos();
        Frame { pose: p, sin: s, cos: c }
    };
    let vel = qd.map(|v| (link_velocity(mech, v, eq.a), link_velocity(mech, v, eq.b)));
    evaluate_frames(mech, eq, frame(eq.a), frame(eq.b), vel, phi, out);
}

/// A link's pose with the sine and cosine of its angle (computed once per position).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    /// The pose.
    pub pose: Pose2,
    /// sin θ.
    pub sin: f64,
    /// cos θ.
    pub cos: f64,
}

impl Frame {
    /// `R(θ) s`.
    pub fn rotate(&self, s: Vec2) -> Vec2 {
        s.rotated_sc(self.sin, self.cos)
    }
}

/// [`evaluate`] from the two links' frames and, for γ, their velocities (x, y, θ rates).
pub fn evaluate_frames(
    mech: &Mechanism,
    eq: &Equation,
    fa: Frame,
    fb: Frame,
    vel: Option<([f64; 3], [f64; 3])>,
    phi: f64,
    out: &mut EquationBlocks,
) {
    *out = EquationBlocks::default();
    let Some(j) = mech.joints.get(eq.joint) else { return };
    let (pa, pb) = (fa.pose, fb.pose);
    let with_gamma = vel.is_some();
    let (va, vb) = vel.unwrap_or(([0.0; 3], [0.0; 3]));
    let ra_s = fa.rotate(j.s_a);
    let rb_s = fb.rotate(j.s_b);
    out.arms = [ra_s, rb_s];
    match eq.kind {
        EquationKind::Revolute => {
            // Φ = r_a + R_a s_a − r_b − R_b s_b
            let d = pa.pos + ra_s - pb.pos - rb_s;
            out.residual = [d.x, d.y];
            let pa_p = ra_s.perp();
            let pb_p = rb_s.perp();
            out.jac_a = [[1.0, 0.0, pa_p.x], [0.0, 1.0, pa_p.y]];
            out.jac_b = [[-1.0, 0.0, -pb_p.x], [0.0, -1.0, -pb_p.y]];
        }
        EquationKind::Driver => {
            // Φ = θ_b − θ_a − (φ − φ_ref); Φ_t = −ω; γ = 0 for a constant ω
            out.residual[0] = pb.angle - pa.angle - (phi - mech.driver.phi_ref);
            out.jac_a[0] = [0.0, 0.0, -1.0];
            out.jac_b[0] = [0.0, 0.0, 1.0];
            out.phi_t[0] = -mech.driver.omega;
        }
        EquationKind::Prismatic => {
            let axis = match j.kind {
                JointKind::Prismatic { axis } => axis,
                JointKind::Revolute => Vec2::new(1.0, 0.0),
            };
            let n = fa.rotate(axis.perp());
            let d = pb.pos + rb_s - pa.pos - ra_s;
            // row 0: θ_b − θ_a (zero at the reference pose)
            out.residual[0] = pb.angle - pa.angle;
            out.jac_a[0] = [0.0, 0.0, -1.0];
            out.jac_b[0] = [0.0, 0.0, 1.0];
            // row 1: nᵀ d, with ∂n/∂θ_a = ⊥n
            out.residual[1] = n.dot(d);
            out.jac_a[1] = [-n.x, -n.y, n.perp().dot(d) - n.dot(ra_s.perp())];
            out.jac_b[1] = [n.x, n.y, n.dot(rb_s.perp())];
            out.slide = [n, d];
        }
    }
    if with_gamma {
        out.gamma = gamma(eq, out, va, vb);
    }
}

/// The full residual vector Φ(q) (rows in equation order) at crank angle `phi`.
pub fn residual(mech: &Mechanism, eqs: &[Equation], q: &[f64], phi: f64) -> Vec<f64> {
    let mut r = Vec::with_capacity(2 * eqs.len());
    let mut blk = EquationBlocks::default();
    for eq in eqs {
        evaluate(mech, eq, q, None, phi, &mut blk);
        r.extend_from_slice(&blk.residual[..eq.rows]);
    }
    r
}

/// The constraint Jacobian Φ_q (rows in equation order, columns `3·(link − 1) + {x, y, θ}`),
/// kept available for forward dynamics: `[M Φ_qᵀ; Φ_q 0] [q̈; λ] = [Q; γ]`.
pub fn jacobian(mech: &Mechanism, eqs: &[Equation], q: &[f64]) -> nalgebra::DMatrix<f64> {
    let rows: usize = eqs.iter().map(|e| e.rows).sum();
    let mut m = nalgebra::DMatrix::zeros(rows, mech.n_coords());
    let mut blk = EquationBlocks::default();
    let mut r0 = 0;
    for eq in eqs {
        evaluate(mech, eq, q, None, 0.0, &mut blk);
        for r in 0..eq.rows {
            for k in 0..3 {
                if let Some(c) = mech.coord(eq.a) {
                    m[(r0 + r, c + k)] += blk.jac_a[r][k];
                }
                if let Some(c) = mech.coord(eq.b) {
                    m[(r0 + r, c + k)] += blk.jac_b[r][k];
                }
            }
        }
        r0 += eq.rows;
    }
    m
}
