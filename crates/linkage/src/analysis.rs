//! The analysis workspace: one mechanism's state (q, q̇, q̈, λ) at one crank position, with the
//! buffers every solve reuses (allocated once in [`Analysis::new`], never per position).
//!
//! Order of use: [`Analysis::solve_position`] → [`Analysis::solve_velocity`] →
//! [`Analysis::solve_acceleration`] → [`Analysis::solve_loads`] (or [`Analysis::solve_all`]).

use crate::constraints::{EquationBlocks, Frame};
use crate::error::LinkageError;
use crate::mechanism::{GROUND, LinkId, Mechanism, PointId};
use crate::structure::{GroupKind, Plan};
use crate::vec2::Vec2;

/// Workspace and state of the analysis of one mechanism.
#[derive(Debug, Clone)]
pub struct Analysis<'m> {
    /// The mechanism.
    pub mech: &'m Mechanism,
    /// Its solution order.
    pub plan: Plan,
    /// Coordinates (x, y, θ) per moving link [m, rad].
    pub q: Vec<f64>,
    /// Velocities [m/s, rad/s].
    pub qd: Vec<f64>,
    /// Accelerations [m/s², rad/s²].
    pub qdd: Vec<f64>,
    /// Lagrange multipliers, one per constraint row (see [`Analysis::reaction`]).
    pub lambda: Vec<f64>,
    /// Crank angle of the current state [rad].
    pub phi: f64,
    /// Crank rate φ̇ used by the velocity solve [rad/s] (the driver's ω unless set).
    pub rate: f64,
    /// Crank acceleration φ̈ used by the acceleration solve [rad/s²] (0 unless set).
    pub crank_accel: f64,
    /// |sin| of the transmission angle of each group at the current position (1 for the crank
    /// and Newton groups; the smallest LU pivot ratio for Newton groups).
    pub transmission: Vec<f64>,
    pub(crate) blocks: Vec<EquationBlocks>,
    /// Pose with sin/cos of every link at the current position (index 0: the ground).
    pub(crate) frames: Vec<Frame>,
    pub(crate) lu: Vec<Vec<f64>>,
    pub(crate) piv: Vec<Vec<usize>>,
    pub(crate) rhs: Vec<f64>,
    pub(crate) group_of_link: Vec<usize>,
    pub(crate) touching: Vec<Vec<usize>>,
    pub(crate) generalized: Vec<f64>,
    pub(crate) vel_unit: Vec<f64>,
    /// Per dyad group: (sin, cos) of ang(s_mid − s_outer) on its first and second link.
    pub(crate) body_angles: Vec<[(f64, f64); 2]>,
    /// Per dyad group: the lengths outer → middle joint on its first and second link [m].
    pub(crate) dyad_lengths: Vec<[f64; 2]>,
    /// Per group: the eliminated RRR block, when the group uses it instead of LU.
    pub(crate) dyad_blocks: Vec<Option<crate::dyad_block::FastBlock>>,
    pub(crate) has_newton: bool,
}

/// Group index of a link in no group (the ground).
pub(crate) const NO_GROUP: usize = usize::MAX;

impl<'m> Analysis<'m> {
    /// A workspace at the reference pose (crank angle `φ_ref`).
    pub fn new(mech: &'m Mechanism) -> Result<Self, LinkageError> {
        let plan = Plan::new(mech)?;
        let n = mech.n_coords();
        let rows: usize = plan.equations.iter().map(|e| e.rows).sum();
        let mut group_of_link = vec![NO_GROUP; mech.links.len()];
        for (g, grp) in plan.groups.iter().enumerate() {
            for &l in &grp.links {
                if let Some(s) = group_of_link.get_mut(l) {
                    *s = g;
                }
            }
        }
        let mut touching = vec![Vec::new(); mech.links.len()];
        for (e, eq) in plan.equations.iter().enumerate() {
            for l in [eq.a, eq.b] {
                if let Some(t) = touching.get_mut(l).filter(|_| l != GROUND) {
                    t.push(e);
                }
            }
        }
        let has_newton = plan.groups.iter().any(|g| g.kind == GroupKind::Newton);
        let n_groups = plan.groups.len();
        let dyad_lengths: Vec<[f64; 2]> = plan
            .groups
            .iter()
            .map(|g| {
                let len = |j: usize, jm: usize, l: LinkId| {
                    let s = crate::structure::local_on(mech, j, l).unwrap_or_default();
                    let m = crate::structure::local_on(mech, jm, l).unwrap_or_default();
                    (m - s).norm()
                };
                match g.kind {
                    GroupKind::Rrr { l1, l2, j1, jm, j2, .. } => [len(j1, jm, l1), len(j2, jm, l2)],
                    GroupKind::Rrp { l1, j1, jm, .. } => [len(j1, jm, l1), 0.0],
                    _ => [0.0; 2],
                }
            })
            .collect();
        for (g, lens) in plan.groups.iter().zip(dyad_lengths.iter()) {
            let lens: &[f64; 2] = lens;
            let needs = match g.kind {
                GroupKind::Rrr { .. } => 2,
                GroupKind::Rrp { .. } => 1,
                _ => 0,
            };
            if lens.iter().take(needs).any(|l: &f64| !(*l > 1e-12)) {
                return Err(LinkageError::Invalid {
                    file: mech.name.clone(),
                    field: format!("dyad {}", g.name),
                    message: "two joints of one of its links coincide (zero link length); \
                              move the points apart"
                        .into(),
                });
            }
        }
        let body_angles = plan
            .groups
            .iter()
            .map(|g| {
                let ang = |j: usize, jm: usize, l: LinkId| {
                    let s = crate::structure::local_on(mech, j, l).unwrap_or_default();
                    let m = crate::structure::local_on(mech, jm, l).unwrap_or_default();
                    (m - s).angle().sin_cos()
                };
                match g.kind {
                    GroupKind::Rrr { l1, l2, j1, jm, j2, .. } => [ang(j1, jm, l1), ang(j2, jm, l2)],
                    GroupKind::Rrp { l1, j1, jm, .. } => [ang(j1, jm, l1), (0.0, 1.0)],
                    _ => [(0.0, 1.0); 2],
                }
            })
            .collect();
        let lu = plan.groups.iter().map(|g| vec![0.0; g.dim * g.dim]).collect();
        let piv = plan.groups.iter().map(|g| vec![0; g.dim]).collect();
        let max_dim = plan.max_dim();
        Ok(Analysis {
            mech,
            transmission: vec![1.0; plan.groups.len()],
            blocks: vec![EquationBlocks::default(); plan.equations.len()],
            frames: (0..mech.links.len())
                .map(|b| {
                    let pose = mech.pose(&mech.reference_coords(), b);
                    Frame { pose, sin: pose.angle.sin(), cos: pose.angle.cos() }
                })
                .collect(),
            plan,
            q: mech.reference_coords(),
            qd: vec![0.0; n],
            qdd: vec![0.0; n],
            lambda: vec![0.0; rows],
            phi: mech.driver.phi_ref,
            rate: mech.driver.omega,
            crank_accel: 0.0,
            lu,
            piv,
            rhs: vec![0.0; max_dim],
            group_of_link,
            touching,
            generalized: vec![0.0; n],
            vel_unit: vec![0.0; n],
            dyad_blocks: vec![None; n_groups],
            body_angles,
            dyad_lengths,
            has_newton,
        })
    }

    /// Positions, velocities, accelerations and loads at crank angle `phi` [rad].
    pub fn solve_all(&mut self, phi: f64) -> Result<(), LinkageError> {
        self.solve_position(phi)?;
        self.solve_velocity()?;
        self.solve_acceleration()?;
        self.solve_loads()
    }

    /// World position of named point `p` [m].
    pub fn point_position(&self, p: PointId) -> Vec2 {
        self.mech.point_position(&self.q, p)
    }

    /// Velocity of named point `p`: `ṙ + θ̇ ⊥(R s)` [m/s].
    pub fn point_velocity(&self, p: PointId) -> Vec2 {
        let Some(np) = self.mech.points.get(p) else { return Vec2::ZERO };
        self.body_point_velocity(np.link, np.local)
    }

    /// Acceleration of named point `p`: `r̈ + θ̈ ⊥(R s) − θ̇² R s` [m/s²].
    pub fn point_acceleration(&self, p: PointId) -> Vec2 {
        let Some(np) = self.mech.points.get(p) else { return Vec2::ZERO };
        let Some(i) = self.mech.coord(np.link) else { return Vec2::ZERO };
        let rs = self.mech.pose(&self.q, np.link).rotate(np.local);
        let (w, al) = (self.qd[i + 2], self.qdd[i + 2]);
        Vec2::new(self.qdd[i], self.qdd[i + 1]) + rs.perp() * al - rs * (w * w)
    }

    /// Velocity of the point with coordinates `s` on link `l` [m/s].
    pub fn body_point_velocity(&self, l: LinkId, s: Vec2) -> Vec2 {
        let Some(i) = self.mech.coord(l) else { return Vec2::ZERO };
        let rs = self.mech.pose(&self.q, l).rotate(s);
        Vec2::new(self.qd[i], self.qd[i + 1]) + rs.perp() * self.qd[i + 2]
    }

    /// Named angle `k` [rad].
    pub fn angle(&self, k: usize) -> f64 {
        self.mech.angle_value(&self.q, k)
    }

    /// Rate of named angle `k` [rad/s].
    pub fn angle_rate(&self, k: usize) -> f64 {
        let Some(a) = self.mech.angles.get(k) else { return f64::NAN };
        let Some(j) = self.mech.joints.get(a.joint) else { return f64::NAN };
        let w = |l: LinkId| self.mech.coord(l).map(|i| self.qd[i + 2]).unwrap_or(0.0);
        a.sign * (w(j.b) - w(j.a))
    }

    /// Largest |Φ| over all constraint rows at the current coordinates [m or rad].
    pub fn closure_residual(&self) -> f64 {
        crate::constraints::residual(self.mech, &self.plan.equations, &self.q, self.phi)
            .iter()
            .fold(0.0, |m, v| m.max(v.abs()))
    }
}
