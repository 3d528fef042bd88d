//! Planar fast path of RNEA: when every joint moves in the world x–y plane, the in-plane parts
//! of motions (ω_z, v_x, v_y) and forces (n_z, f_x, f_y) form a closed sub-algebra, and the
//! generalised forces depend only on them (the out-of-plane parts are constraint reactions).
//! Exact, not an approximation; `tests/planar.rs` checks it against the general path.

use crate::Workspace;
use exodyn_model::{JointModel, Model};
use exodyn_spatial::Force;

/// 2D pose: rotation (c, s) about z and translation (x, y); `p_parent = R p + t`.
#[derive(Debug, Clone, Copy, Default)]
struct Pose2 {
    c: f64,
    s: f64,
    x: f64,
    y: f64,
}

#[derive(Debug, Clone, Copy)]
enum Kind {
    /// Revolute about ±z (the sign of the axis).
    Rev(f64),
    /// Prismatic along (ax, ay).
    Prism(f64, f64),
    /// Planar (x, y, θ).
    Planar,
    /// Welded root.
    Fixed,
}

#[derive(Debug, Clone, Copy)]
struct Link {
    kind: Kind,
    placement: Pose2,
    /// placement is a pure translation (skip the rotation product)
    straight: bool,
    parent: usize,
    q: usize,
    v: usize,
    // planar inertia about the body origin: m, h = m c (x, y), I_zz about the origin
    m: f64,
    hx: f64,
    hy: f64,
    izz: f64,
}

const NONE: usize = usize::MAX;

/// The planar view of a model, built once in `Workspace::new`.
#[derive(Debug, Clone)]
pub(crate) struct PlanarModel {
    links: Vec<Link>,
    // per-segment buffers: pose in parent, velocity, acceleration, force (3 components each)
    pose: Vec<Pose2>,
    vel: Vec<[f64; 3]>,
    acc: Vec<[f64; 3]>,
    force: Vec<[f64; 3]>,
    world: Vec<Pose2>,
}

impl PlanarModel {
    pub(crate) fn new(model: &Model) -> Option<Self> {
        if !model.is_planar() {
            return None;
        }
        let mut links = Vec::with_capacity(model.n_segments());
        for (j, seg) in model.joints().iter().zip(model.segments()) {
            let kind = match &j.model {
                JointModel::Revolute { axis } => Kind::Rev(axis.z.signum()),
                JointModel::Prismatic { axis } => Kind::Prism(axis.x, axis.y),
                JointModel::Planar => Kind::Planar,
                JointModel::Fixed => Kind::Fixed,
                _ => return None,
            };
            let r = &j.placement.rot.m;
            let placement = Pose2 {
                c: r[(0, 0)],
                s: r[(1, 0)],
                x: j.placement.trans.x,
                y: j.placement.trans.y,
            };
            let i = &seg.inertia;
            links.push(Link {
                kind,
                placement,
                straight: placement.c == 1.0 && placement.s == 0.0,
                parent: seg.parent.map_or(NONE, |p| p.0),
                q: j.q_offset,
                v: j.v_offset,
                m: i.mass,
                hx: i.h.x,
                hy: i.h.y,
                izz: i.i_o[(2, 2)],
            });
        }
        let n = links.len();
        Some(PlanarModel {
            links,
            pose: vec![Pose2::default(); n],
            vel: vec![[0.0; 3]; n],
            acc: vec![[0.0; 3]; n],
            force: vec![[0.0; 3]; n],
            world: vec![Pose2::default(); n],
        })
    }

    /// Planar RNEA (same equations as the general path, 3-component vectors; inputs checked by
    /// the caller). Writes `ws.tau`.
    pub(crate) fn rnea(
        &mut self,
        model: &Model,
        ws: &mut Workspace,
        q: &[f64],
        v: &[f64],
        a: &[f64],
        f_ext_world: Option<&[Force]>,
    ) {
        let g = model.gravity();
        let a0 = [0.0, -g.x, -g.y];
        let n = self.links.len();
        for i in 0..n {
            let l = self.links[i];
            // joint transform composed with the placement; joint velocity/acceleration in child coords
            let (pose, vj, aj) = match l.kind {
                Kind::Rev(sign) => {
                    let (s, c) = (sign * q[l.q]).sin_cos();
                    let p = l.placement;
                    let pose = if l.straight {
                        Pose2 { c, s, x: p.x, y: p.y }
                    } else {
                        Pose2 { c: p.c * c - p.s * s, s: p.s * c + p.c * s, x: p.x, y: p.y }
                    };
                    (pose, [sign * v[l.v], 0.0, 0.0], [sign * a[l.v], 0.0, 0.0])
                }
                Kind::Prism(ax, ay) => {
                    let p = l.placement;
                    let d = q[l.q];
                    let pose = Pose2 {
                        c: p.c,
                        s: p.s,
                        x: p.x + p.c * ax * d - p.s * ay * d,
                        y: p.y + p.s * ax * d + p.c * ay * d,
                    };
                    (pose, [0.0, ax * v[l.v], ay * v[l.v]], [0.0, ax * a[l.v], ay * a[l.v]])
                }
                Kind::Planar => {
                    let p = l.placement;
                    let (s, c) = q[l.q + 2].sin_cos();
                    let (x, y) = (q[l.q], q[l.q + 1]);
                    let pose = Pose2 {
                        c: p.c * c - p.s * s,
                        s: p.s * c + p.c * s,
                        x: p.x + p.c * x - p.s * y,
                        y: p.y + p.s * x + p.c * y,
                    };
                    let (xd, yd, td) = (v[l.v], v[l.v + 1], v[l.v + 2]);
                    let (xa, ya, ta) = (a[l.v], a[l.v + 1], a[l.v + 2]);
                    // S: tx → (0, c, −s), ty → (0, s, c), rz → (1, 0, 0); c_J = (0, θ̇ v_y, −θ̇ v_x)
                    let lx = c * xd + s * yd;
                    let ly = -s * xd + c * yd;
                    let ax_ = c * xa + s * ya + td * ly;
                    let ay_ = -s * xa + c * ya - td * lx;
                    (pose, [td, lx, ly], [ta, ax_, ay_])
                }
                Kind::Fixed => (l.placement, [0.0; 3], [0.0; 3]),
            };
            self.pose[i] = pose;
            let (vp, ap) = if l.parent == NONE {
                ([0.0; 3], a0)
            } else {
                (self.vel[l.parent], self.acc[l.parent])
            };
            // v_i = X_{i←p} v_p + v_J :  ω' = ω, v' = Rᵀ (v_x − t_y ω, v_y + t_x ω)
            let (w, vx, vy) = inv_act(&pose, vp);
            let vel = [w + vj[0], vx + vj[1], vy + vj[2]];
            // a_i = X_{i←p} a_p + S q̈ + c_J + v_i × v_J
            let (aw, ax, ay) = inv_act(&pose, ap);
            let cross_x = -vel[0] * vj[2] + vel[2] * vj[0];
            let cross_y = vel[0] * vj[1] - vel[1] * vj[0];
            let acc = [aw + aj[0], ax + aj[1] + cross_x, ay + aj[2] + cross_y];
            // f = I a + v ×* (I v);  I v = (Izz ω + hx v_y − hy v_x, m v_x − hy ω, m v_y + hx ω)
            let iv = inertia_mul(&l, vel);
            let ia = inertia_mul(&l, acc);
            let mut f = [
                ia[0] + vel[1] * iv[2] - vel[2] * iv[1],
                ia[1] - vel[0] * iv[2],
                ia[2] + vel[0] * iv[1],
            ];
            if let Some(fe) = f_ext_world {
                let wp =
                    if l.parent == NONE { pose } else { compose(&self.world[l.parent], &pose) };
                self.world[i] = wp;
                // external wrench to body coordinates: f_b = Rᵀ f, n_b = n − (t × f)_z
                let e = &fe[i];
                let nb = e.ang.z - (wp.x * e.lin.y - wp.y * e.lin.x);
                let fx = wp.c * e.lin.x + wp.s * e.lin.y;
                let fy = -wp.s * e.lin.x + wp.c * e.lin.y;
                f[0] -= nb;
                f[1] -= fx;
                f[2] -= fy;
            }
            self.vel[i] = vel;
            self.acc[i] = acc;
            self.force[i] = f;
        }
        // backward pass: τ = Sᵀ f; f_p += X_{p←i}^* f  (f' = R f, n' = n + t × f')
        for i in (0..n).rev() {
            let l = self.links[i];
            let f = self.force[i];
            match l.kind {
                Kind::Rev(sign) => ws.tau[l.v] = sign * f[0],
                Kind::Prism(ax, ay) => ws.tau[l.v] = ax * f[1] + ay * f[2],
                Kind::Planar => {
                    let (s, c) = q[l.q + 2].sin_cos();
                    ws.tau[l.v] = c * f[1] - s * f[2];
                    ws.tau[l.v + 1] = s * f[1] + c * f[2];
                    ws.tau[l.v + 2] = f[0];
                }
                Kind::Fixed => {}
            }
            if l.parent != NONE {
                let p = self.pose[i];
                let fx = p.c * f[1] - p.s * f[2];
                let fy = p.s * f[1] + p.c * f[2];
                let nz = f[0] + p.x * fy - p.y * fx;
                let fp = &mut self.force[l.parent];
                fp[0] += nz;
                fp[1] += fx;
                fp[2] += fy;
            }
        }
    }
}

#[inline(always)]
fn inv_act(p: &Pose2, m: [f64; 3]) -> (f64, f64, f64) {
    let ux = m[1] - p.y * m[0];
    let uy = m[2] + p.x * m[0];
    (m[0], p.c * ux + p.s * uy, -p.s * ux + p.c * uy)
}

#[inline(always)]
fn inertia_mul(l: &Link, v: [f64; 3]) -> [f64; 3] {
    [l.izz * v[0] + l.hx * v[2] - l.hy * v[1], l.m * v[1] - l.hy * v[0], l.m * v[2] + l.hx * v[0]]
}

#[inline(always)]
fn compose(a: &Pose2, b: &Pose2) -> Pose2 {
    Pose2 {
        c: a.c * b.c - a.s * b.s,
        s: a.s * b.c + a.c * b.s,
        x: a.x + a.c * b.x - a.s * b.y,
        y: a.y + a.s * b.x + a.c * b.y,
    }
}
