//! Forward dynamics of a walking machine (docs/theory/walking.md): a floating planar frame
//! carrying one or more copies of a one-degree-of-freedom closed-chain leg (one crank shaft,
//! each leg's crank at its own phase offset), a motor model on the shaft, compliant ground
//! contact at points of the legs or the frame, and optionally a human leg (thigh, shank, foot)
//! per mechanism leg, hinged at the hip on the frame and strapped to the links by compliant
//! cuffs.
//!
//! Generalised coordinates (coordinate partitioning, Eq. W1): `z = (X, Y, Θ, φ, β…)` — the pose
//! of the frame (the world position of the mechanism's ground origin and its rotation), the
//! crank angle φ relative to the frame, and for each human leg the frame-relative angles of
//! thigh, shank and foot. The dependent link coordinates of each leg follow from φ by the
//! closed-chain position solve ([`Analysis::solve_position`], closed-form dyads), so every
//! evaluation lies exactly on the constraint manifold: loop closure is enforced by projection
//! at every right-hand-side evaluation and its residual cannot drift (it is monitored). Each
//! body's world velocity is `J_b ż` and acceleration `J_b z̈ + a_b`, and the reduced equations
//!
//!   (Σ J_bᵀ D_b J_b) z̈ = Σ J_bᵀ (Q_b − D_b a_b) + τ e_φ                       (Eq. W2)
//!
//! are solved by Cholesky; the state is integrated by Dormand–Prince 5(4) with error control
//! ([`crate::ode`]). Joint reactions follow by the kinetostatic back substitution with each
//! link's true (world) inertial and applied forces rotated into the frame's axes (Eq. W3).

use crate::analysis::Analysis;
use crate::contact::{ContactForce, ContactModel};
use crate::error::LinkageError;
use crate::mechanism::{JointId, LinkId, Mechanism, PointId};
use crate::ode::{DormandPrince, StepError, Tolerance};
use crate::terrain::Terrain;
use crate::vec2::Vec2;

/// Largest number of generalised coordinates (frame 3 + crank 1 + 3 per human leg, four legs).
pub const MAX_DOF: usize = 16;

/// The drive on the crank shaft (torque of the frame on the crank, counter-clockwise positive).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Motor {
    /// No drive: τ = 0.
    Free,
    /// A constant torque [N m].
    Torque(f64),
    /// A stiff servo on the angle law φ_ref(t) = φ₀ + ω t: τ = k_p (φ_ref − φ) + k_d (ω − φ̇),
    /// limited to ±`max_torque`.
    Servo {
        /// Law speed ω [rad/s].
        omega: f64,
        /// Proportional gain k_p [N m/rad].
        kp: f64,
        /// Derivative gain k_d [N m s/rad].
        kd: f64,
        /// Torque limit [N m].
        max_torque: f64,
    },
    /// A DC motor's torque–speed line referred to the crank: τ = τ_s (1 − φ̇/ω₀), limited to ±τ_s.
    TorqueSpeed {
        /// Stall torque τ_s [N m].
        stall_torque: f64,
        /// No-load speed ω₀ [rad/s] (its sign sets the direction).
        no_load_speed: f64,
    },
}

impl Motor {
    /// Torque [N m] at time `t` [s] for crank angle `phi` from its start `phi0` [rad] and rate
    /// `rate` [rad/s].
    pub fn torque(&self, t: f64, phi: f64, phi0: f64, rate: f64) -> f64 {
        match *self {
            Motor::Free => 0.0,
            Motor::Torque(tq) => tq,
            Motor::Servo { omega, kp, kd, max_torque } => {
                let e = phi0 + omega * t - phi;
                (kp * e + kd * (omega - rate)).clamp(-max_torque, max_torque)
            }
            Motor::TorqueSpeed { stall_torque, no_load_speed } => {
                let s = stall_torque * (1.0 - rate / no_load_speed);
                let lim = stall_torque.abs();
                s.clamp(-lim, lim)
            }
        }
    }
}

/// Which of the frame's coordinates move.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FrameMotion {
    /// The frame is fixed (only the crank and the human legs move).
    Fixed,
    /// The frame translates but keeps its pitch (a guided or laterally supported frame).
    Upright,
    /// The frame translates and pitches.
    Free,
}

/// The frame as a rigid body (with whatever rides on it, e.g. the motor and the trunk).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameBody {
    /// Mass [kg].
    pub mass: f64,
    /// Moment of inertia about its centre of mass [kg m²].
    pub inertia: f64,
    /// Centre of mass in the mechanism's ground coordinates [m].
    pub com: Vec2,
}

/// What a contact point or cuff is attached to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Attach {
    /// The frame (ground link of the mechanism).
    Frame,
    /// Link `link` of leg `leg`.
    Link {
        /// Leg index.
        leg: usize,
        /// Link of the mechanism.
        link: LinkId,
    },
}

/// A point that can touch the ground.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactPoint {
    /// Name for the outputs, e.g. `"M1"`.
    pub name: String,
    /// Carrier.
    pub attach: Attach,
    /// Coordinates in the carrier's frame [m]: the mechanism's link frame for a link, the
    /// ground coordinates for the frame.
    pub local: Vec2,
}

/// A human segment of a leg chain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HumanSegment {
    /// Length from proximal to distal joint [m].
    pub length: f64,
    /// Mass [kg].
    pub mass: f64,
    /// Centre of mass from the proximal joint along the segment [m].
    pub com: f64,
    /// Moment of inertia about the centre of mass [kg m²].
    pub inertia: f64,
}

/// A compliant cuff: a point of a human segment tied to the coinciding point of a link by a
/// linear spring and damper.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cuff {
    /// Human segment (0 thigh, 1 shank, 2 foot).
    pub segment: usize,
    /// Distance of the cuff from the segment's proximal joint [m].
    pub along: f64,
    /// The mechanism link it is strapped to.
    pub link: LinkId,
    /// Stiffness [N/m].
    pub stiffness: f64,
    /// Damping [N s/m].
    pub damping: f64,
}

/// A human leg: thigh, shank and foot hinged in a chain at the hip (a point of the frame), its
/// initial pose along two lines of the mechanism leg.
#[derive(Debug, Clone, PartialEq)]
pub struct HumanLeg {
    /// Hip joint in the ground coordinates [m].
    pub hip: Vec2,
    /// Thigh, shank, foot.
    pub segments: [HumanSegment; 3],
    /// The thigh starts along the line through these two points (e.g. F → H).
    pub thigh_line: (PointId, PointId),
    /// The shank starts along the line through these two points (e.g. H → M).
    pub shank_line: (PointId, PointId),
    /// Angle of the foot from the shank's direction [rad] (ankle neutral).
    pub foot_angle: f64,
    /// Cuffs.
    pub cuffs: Vec<Cuff>,
    /// Ankle rotational stiffness about the neutral angle [N m/rad].
    pub ankle_stiffness: f64,
    /// Ankle rotational damping [N m s/rad].
    pub ankle_damping: f64,
}

/// Everything the walker needs besides the leg mechanism.
#[derive(Debug, Clone, PartialEq)]
pub struct WalkerSpec {
    /// Crank phase of each leg relative to the shaft [rad] (e.g. `[0, π]`; empty: no legs).
    pub legs: Vec<f64>,
    /// The frame body.
    pub frame: FrameBody,
    /// Which frame coordinates move.
    pub frame_motion: FrameMotion,
    /// The drive.
    pub motor: Motor,
    /// Contact law.
    pub contact: ContactModel,
    /// Contact points.
    pub contacts: Vec<ContactPoint>,
    /// The ground.
    pub terrain: Terrain,
    /// Human legs, none or one per mechanism leg.
    pub humans: Vec<HumanLeg>,
    /// Gravity [m/s²].
    pub gravity: Vec2,
    /// Largest frame pitch from the start before the frame counts as fallen [rad].
    pub max_pitch: f64,
    /// Servo tracking error beyond which the drive counts as stalled (mechanism locked) [rad].
    pub max_tracking_error: f64,
}

/// Kinematics of one body at the current evaluation.
#[derive(Debug, Clone, Copy)]
struct Body {
    mass: f64,
    inertia: f64,
    pos: Vec2,
    angle: f64,
    vel: [f64; 3],
    jac: [[f64; MAX_DOF]; 3],
    bias: [f64; 3],
    /// External (contact, cuff) force [N] and moment about the COM [N m] on the body.
    ext: [f64; 3],
}

impl Default for Body {
    fn default() -> Self {
        Body {
            mass: 0.0,
            inertia: 0.0,
            pos: Vec2::ZERO,
            angle: 0.0,
            vel: [0.0; 3],
            jac: [[0.0; MAX_DOF]; 3],
            bias: [0.0; 3],
            ext: [0.0; 3],
        }
    }
}

/// One leg's loads at a sample.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LegLoads {
    /// Reaction of each joint (force of its first link on its second) in the frame's axes [N].
    pub reactions: Vec<Vec2>,
    /// Torque of the frame on this leg's crank [N m].
    pub drive_torque: f64,
}

/// A cuff's force at a sample: the force of the link on the human segment [N] (world axes).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CuffForce {
    /// Force [N].
    pub force: Vec2,
    /// Stretch |p_link − p_human| [m].
    pub stretch: f64,
}

/// Monitors at a sample.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Monitors {
    /// Kinetic + gravitational potential energy of all bodies [J].
    pub energy: f64,
    /// Work of the motor, contacts, cuffs and ankle springs since t = 0 [J].
    pub work: f64,
    /// Largest loop-closure residual |Φ| over the legs [m or rad].
    pub closure: f64,
    /// Motor torque [N m].
    pub motor_torque: f64,
}

/// Simulation statistics.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Stats {
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected steps.
    pub rejected: usize,
    /// Right-hand-side evaluations.
    pub evaluations: usize,
}

/// The walker: workspaces of every leg and the assembled equations.
#[derive(Debug, Clone)]
pub struct Walker<'m> {
    /// The leg mechanism.
    pub mech: &'m Mechanism,
    /// Specification.
    pub spec: WalkerSpec,
    legs: Vec<Analysis<'m>>,
    vel_unit: Vec<Vec<f64>>,
    bodies: Vec<Body>,
    /// Offsets of the human legs' coordinates in `z`.
    n: usize,
    active: [bool; MAX_DOF],
    mass: [[f64; MAX_DOF]; MAX_DOF],
    force: [f64; MAX_DOF],
    /// Contact forces at the last evaluation, one per contact point.
    pub contact_forces: Vec<ContactForce>,
    /// Cuff forces at the last evaluation, per human leg and cuff (flattened in order).
    pub cuff_forces: Vec<CuffForce>,
    /// Exo-side cuff points in their link frames, flattened like `cuff_forces`.
    cuff_exo: Vec<Vec2>,
    /// Crank angle at t = 0 [rad].
    pub phi0: f64,
    /// Initial frame pitch [rad].
    pitch0: f64,
    last_power: f64,
    last_torque: f64,
    /// Accelerations z̈ of the last evaluation.
    zdd: [f64; MAX_DOF],
    /// Per leg: each link's `f = m g + F_ext − m a` (frame axes) and `n_ext − J α` of the last
    /// [`Walker::leg_loads`].
    link_f: Vec<Vec<f64>>,
}

fn rot(a: f64, v: Vec2) -> Vec2 {
    v.rotated(a)
}

impl<'m> Walker<'m> {
    /// A walker for leg mechanism `mech`; the crank starts at `phi0` [rad]. Errors name what is
    /// wrong with the specification.
    pub fn new(mech: &'m Mechanism, spec: WalkerSpec, phi0: f64) -> Result<Self, LinkageError> {
        let bad = |field: &str, m: String| LinkageError::Invalid {
            file: mech.name.clone(),
            field: field.into(),
            message: m,
        };
        spec.contact.validate().map_err(|m| bad("contact", m))?;
        if !spec.humans.is_empty() && spec.humans.len() != spec.legs.len() {
            return Err(bad("mannequin", "give one human leg per mechanism leg".into()));
        }
        let n = 4 + 3 * spec.humans.len();
        if n > MAX_DOF {
            return Err(bad("legs", format!("at most {} human legs", (MAX_DOF - 4) / 3)));
        }
        if !(spec.frame.mass >= 0.0 && spec.frame.inertia >= 0.0) {
            return Err(bad("frame", "mass and inertia must be ≥ 0".into()));
        }
        let mut legs = Vec::with_capacity(spec.legs.len());
        for &off in &spec.legs {
            let mut an = Analysis::new(mech)?;
            an.solve_position(phi0 + off)?;
            legs.push(an);
        }
        let mut active = [false; MAX_DOF];
        match spec.frame_motion {
            FrameMotion::Fixed => {}
            FrameMotion::Upright => {
                active[0] = true;
                active[1] = true;
            }
            FrameMotion::Free => {
                active[0] = true;
                active[1] = true;
                active[2] = true;
            }
        }
        active[3] = !spec.legs.is_empty();
        for a in active.iter_mut().take(n).skip(4) {
            *a = true;
        }
        let n_bodies = 1 + spec.legs.len() * mech.moving_links() + 3 * spec.humans.len();
        // cuff points on the links, from the initial pose
        let mut cuff_exo = Vec::new();
        for (h, hl) in spec.humans.iter().enumerate() {
            let an = &legs[h];
            let ang = Self::initial_human_angles(mech, an, hl);
            for c in &hl.cuffs {
                if c.segment > 2 || c.link == 0 || c.link >= mech.links.len() {
                    return Err(bad(
                        "cuff",
                        format!("segment {} / link {} out of range", c.segment, c.link),
                    ));
                }
                let mut p = hl.hip;
                for (j, s) in hl.segments.iter().enumerate().take(c.segment) {
                    p += Vec2::from_angle(ang[j]) * s.length;
                }
                p += Vec2::from_angle(ang[c.segment]) * c.along;
                let pose = mech.pose(&an.q, c.link);
                cuff_exo.push((p - pose.pos).rotated(-pose.angle));
            }
        }
        let n_cuffs = cuff_exo.len();
        let nl = mech.n_coords();
        Ok(Walker {
            mech,
            vel_unit: vec![vec![0.0; nl]; legs.len()],
            legs,
            bodies: vec![Body::default(); n_bodies],
            n,
            active,
            mass: [[0.0; MAX_DOF]; MAX_DOF],
            force: [0.0; MAX_DOF],
            contact_forces: vec![ContactForce::default(); spec.contacts.len()],
            cuff_forces: vec![CuffForce::default(); n_cuffs],
            cuff_exo,
            phi0,
            pitch0: 0.0,
            last_power: 0.0,
            last_torque: 0.0,
            zdd: [0.0; MAX_DOF],
            link_f: vec![vec![0.0; nl]; spec.legs.len()],
            spec,
        })
    }

    fn initial_human_angles(mech: &Mechanism, an: &Analysis, hl: &HumanLeg) -> [f64; 3] {
        let p = |id: PointId| mech.point_position(&an.q, id);
        let th = (p(hl.thigh_line.1) - p(hl.thigh_line.0)).angle();
        let sh = (p(hl.shank_line.1) - p(hl.shank_line.0)).angle();
        [th, sh, sh + hl.foot_angle]
    }

    /// Number of generalised coordinates `z`.
    pub fn n_dof(&self) -> usize {
        self.n
    }

    /// Length of the state vector `(z, ż, W)`.
    pub fn state_len(&self) -> usize {
        2 * self.n + 1
    }

    /// The leg analyses (at the last evaluation).
    pub fn legs(&self) -> &[Analysis<'m>] {
        &self.legs
    }

    /// The initial state at rest: frame at `x0` [m] and pitch 0, crank at φ₀, human legs along
    /// their lines, the frame's height chosen so that the lowest contact point rests at its
    /// static depth under `support_load` [N] (with a fixed frame: at the mechanism's pose,
    /// origin at (x0, y0)).
    pub fn initial_state(&self, x0: f64, y0: f64, support_load: f64) -> Vec<f64> {
        let mut y = vec![0.0; self.state_len()];
        y[0] = x0;
        y[1] = y0;
        y[3] = self.phi0;
        for (h, hl) in self.spec.humans.iter().enumerate() {
            let a = Self::initial_human_angles(self.mech, &self.legs[h], hl);
            y[4 + 3 * h..7 + 3 * h].copy_from_slice(&a);
        }
        if self.spec.frame_motion != FrameMotion::Fixed && !self.spec.contacts.is_empty() {
            // lift so that the lowest contact point touches
            let mut lift = f64::NEG_INFINITY;
            for c in &self.spec.contacts {
                let rel = self.contact_rel(c);
                let h = self.spec.terrain.height_at(x0 + rel.x);
                lift = lift.max(h - rel.y);
            }
            y[1] = lift - self.spec.contact.static_depth(support_load);
        }
        y
    }

    /// A contact point's position relative to the frame origin at the analyses' current pose.
    fn contact_rel(&self, c: &ContactPoint) -> Vec2 {
        match c.attach {
            Attach::Frame => c.local,
            Attach::Link { leg, link } => match self.legs.get(leg) {
                Some(an) => self.mech.pose(&an.q, link).transform(c.local),
                None => c.local,
            },
        }
    }

    fn leg_body(&self, leg: usize, link: LinkId) -> usize {
        1 + leg * self.mech.moving_links() + (link - 1)
    }

    fn human_body(&self, h: usize, seg: usize) -> usize {
        1 + self.legs.len() * self.mech.moving_links() + 3 * h + seg
    }

    /// The state derivative `(ż, z̈, P)` of state `y` at time `t` [s].
    pub fn derivative(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), LinkageError> {
        let n = self.n;
        let (z, zd) = (&y[..n], &y[n..2 * n]);
        let (big_x, big_y, th, phi) = (z[0], z[1], z[2], z[3]);
        let (thd, phid) = (zd[2], zd[3]);
        let p0 = Vec2::new(big_x, big_y);
        let pd0 = Vec2::new(zd[0], zd[1]);
        let mech = self.mech;
        // 1. leg kinematics relative to the frame
        for (k, an) in self.legs.iter_mut().enumerate() {
            let off = self.spec.legs[k];
            an.solve_position(phi + off).map_err(|e| LinkageError::Invalid {
                file: mech.name.clone(),
                field: format!("leg {} at t = {t:.4} s", k + 1),
                message: format!(
                    "the mechanism locks (crank angle {:.2}°): {e}",
                    (phi + off).to_degrees()
                ),
            })?;
            an.set_crank_motion(1.0, 0.0);
            an.solve_velocity()?;
            self.vel_unit[k].copy_from_slice(&an.qd);
            an.set_crank_motion(phid, 0.0);
            an.solve_velocity()?;
            an.solve_acceleration()?;
        }
        // 2. bodies: frame
        {
            let b = &mut self.bodies[0];
            *b = Body::default();
            b.mass = self.spec.frame.mass;
            b.inertia = self.spec.frame.inertia;
            let c = rot(th, self.spec.frame.com);
            b.pos = p0 + c;
            b.angle = th;
            b.jac[0][0] = 1.0;
            b.jac[1][1] = 1.0;
            b.jac[0][2] = -c.y;
            b.jac[1][2] = c.x;
            b.jac[2][2] = 1.0;
            b.bias = [-thd * thd * c.x, -thd * thd * c.y, 0.0];
        }
        let nl = mech.moving_links();
        for k in 0..self.legs.len() {
            let an = &self.legs[k];
            for l in 1..=nl {
                let i = 3 * (l - 1);
                let link = &mech.links[l];
                let r = Vec2::new(an.q[i], an.q[i + 1]);
                let rr = rot(th, r);
                let v = &self.vel_unit[k];
                let vr = rot(th, Vec2::new(v[i], v[i + 1]));
                let rd = rot(th, Vec2::new(an.qd[i], an.qd[i + 1]));
                let acc = rot(th, Vec2::new(an.qdd[i], an.qdd[i + 1]));
                let idx = 1 + k * nl + (l - 1);
                let b = &mut self.bodies[idx];
                *b = Body::default();
                b.mass = link.mass;
                b.inertia = link.inertia;
                b.pos = p0 + rr;
                b.angle = th + an.q[i + 2];
                b.jac[0][0] = 1.0;
                b.jac[1][1] = 1.0;
                b.jac[0][2] = -rr.y;
                b.jac[1][2] = rr.x;
                b.jac[2][2] = 1.0;
                b.jac[0][3] = vr.x;
                b.jac[1][3] = vr.y;
                b.jac[2][3] = v[i + 2];
                let bias = acc + rd.perp() * (2.0 * thd) - rr * (thd * thd);
                b.bias = [bias.x, bias.y, an.qdd[i + 2]];
            }
        }
        for h in 0..self.spec.humans.len() {
            let hl = &self.spec.humans[h];
            let c0 = 4 + 3 * h;
            let mut joint = hl.hip; // proximal joint, frame coordinates
            let mut joint_vel = Vec2::ZERO;
            let mut joint_bias = Vec2::ZERO;
            let mut jcols = [Vec2::ZERO; 3]; // ∂(proximal joint)/∂β_j
            for s in 0..3 {
                let seg = hl.segments[s];
                let (beta, betad) = (z[c0 + s], zd[c0 + s]);
                let u = Vec2::from_angle(beta);
                let c = joint + u * seg.com;
                let cd = joint_vel + u.perp() * (seg.com * betad);
                let cb = joint_bias - u * (seg.com * betad * betad);
                let rc = rot(th, c);
                let idx = self.human_body(h, s);
                let b = &mut self.bodies[idx];
                *b = Body::default();
                b.mass = seg.mass;
                b.inertia = seg.inertia;
                b.pos = p0 + rc;
                b.angle = th + beta;
                b.jac[0][0] = 1.0;
                b.jac[1][1] = 1.0;
                b.jac[0][2] = -rc.y;
                b.jac[1][2] = rc.x;
                b.jac[2][2] = 1.0;
                for j in 0..s {
                    let col = rot(th, jcols[j]);
                    b.jac[0][c0 + j] = col.x;
                    b.jac[1][c0 + j] = col.y;
                }
                let own = rot(th, u.perp() * seg.com);
                b.jac[0][c0 + s] = own.x;
                b.jac[1][c0 + s] = own.y;
                b.jac[2][c0 + s] = 1.0;
                let bias = rot(th, cb) + rot(th, cd).perp() * (2.0 * thd) - rc * (thd * thd);
                b.bias = [bias.x, bias.y, 0.0];
                // next proximal joint
                jcols[s] = u.perp() * seg.length;
                joint += u * seg.length;
                joint_vel += u.perp() * (seg.length * betad);
                joint_bias -= u * (seg.length * betad * betad);
            }
        }
        // velocities
        for b in self.bodies.iter_mut() {
            for r in 0..3 {
                let mut s = 0.0;
                for d in 0..n {
                    s += b.jac[r][d] * zd[d];
                }
                b.vel[r] = s;
            }
        }
        let _ = pd0;
        // 3. external forces: contacts, cuffs
        let mut power = 0.0;
        for (ci, c) in self.spec.contacts.iter().enumerate() {
            let bi = match c.attach {
                Attach::Frame => 0,
                Attach::Link { leg, link } => self.leg_body(leg, link),
            };
            let local = match c.attach {
                Attach::Frame => c.local - self.spec.frame.com,
                Attach::Link { .. } => c.local,
            };
            let b = &mut self.bodies[bi];
            let rho = rot(b.angle, local);
            let p = b.pos + rho;
            let v = Vec2::new(b.vel[0], b.vel[1]) + rho.perp() * b.vel[2];
            let cf = match self.spec.terrain.penetration(p, 0.1) {
                Some(pen) => self.spec.contact.force(&pen, v),
                None => ContactForce::default(),
            };
            b.ext[0] += cf.force.x;
            b.ext[1] += cf.force.y;
            b.ext[2] += rho.cross(cf.force);
            power += cf.force.dot(v);
            self.contact_forces[ci] = cf;
        }
        let mut cuff_i = 0;
        for h in 0..self.spec.humans.len() {
            for ci in 0..self.spec.humans[h].cuffs.len() {
                let cuff = self.spec.humans[h].cuffs[ci];
                let seg = self.spec.humans[h].segments[cuff.segment];
                let be = self.leg_body(h, cuff.link);
                let bh = self.human_body(h, cuff.segment);
                let (pe, ve, re) = {
                    let b = &self.bodies[be];
                    let rho = rot(b.angle, self.cuff_exo[cuff_i]);
                    (b.pos + rho, Vec2::new(b.vel[0], b.vel[1]) + rho.perp() * b.vel[2], rho)
                };
                let (ph, vh, rh) = {
                    let b = &self.bodies[bh];
                    let rho = rot(b.angle, Vec2::new(cuff.along - seg.com, 0.0));
                    (b.pos + rho, Vec2::new(b.vel[0], b.vel[1]) + rho.perp() * b.vel[2], rho)
                };
                let f = (pe - ph) * cuff.stiffness + (ve - vh) * cuff.damping;
                let b = &mut self.bodies[bh];
                b.ext[0] += f.x;
                b.ext[1] += f.y;
                b.ext[2] += rh.cross(f);
                let b = &mut self.bodies[be];
                b.ext[0] -= f.x;
                b.ext[1] -= f.y;
                b.ext[2] -= re.cross(f);
                power += f.dot(vh) - f.dot(ve);
                self.cuff_forces[cuff_i] = CuffForce { force: f, stretch: (pe - ph).norm() };
                cuff_i += 1;
            }
        }
        // 4. mass matrix and forces
        for r in 0..n {
            self.force[r] = 0.0;
            for c in 0..n {
                self.mass[r][c] = 0.0;
            }
        }
        let g = self.spec.gravity;
        for b in &self.bodies {
            let d = [b.mass, b.mass, b.inertia];
            let q = [
                b.mass * g.x + b.ext[0] - d[0] * b.bias[0],
                b.mass * g.y + b.ext[1] - d[1] * b.bias[1],
                b.ext[2] - d[2] * b.bias[2],
            ];
            for r in 0..n {
                let (j0, j1, j2) = (b.jac[0][r], b.jac[1][r], b.jac[2][r]);
                if j0 == 0.0 && j1 == 0.0 && j2 == 0.0 {
                    continue;
                }
                self.force[r] += j0 * q[0] + j1 * q[1] + j2 * q[2];
                for c in 0..n {
                    self.mass[r][c] +=
                        d[0] * j0 * b.jac[0][c] + d[1] * j1 * b.jac[1][c] + d[2] * j2 * b.jac[2][c];
                }
            }
        }
        // motor and ankle springs
        let tau = if self.legs.is_empty() {
            0.0
        } else {
            self.spec.motor.torque(t, phi, self.phi0, phid)
        };
        self.force[3] += tau;
        power += tau * phid;
        for (h, hl) in self.spec.humans.iter().enumerate() {
            let c0 = 4 + 3 * h;
            let rel = z[c0 + 2] - z[c0 + 1] - hl.foot_angle;
            let reld = zd[c0 + 2] - zd[c0 + 1];
            let ta = -hl.ankle_stiffness * rel - hl.ankle_damping * reld;
            self.force[c0 + 2] += ta;
            self.force[c0 + 1] -= ta;
            power += ta * reld;
        }
        self.last_power = power;
        self.last_torque = tau;
        // 5. solve the active block by Cholesky
        let mut idx = [0usize; MAX_DOF];
        let mut m = 0;
        for d in 0..n {
            if self.active[d] {
                idx[m] = d;
                m += 1;
            }
        }
        let mut a = [[0.0; MAX_DOF]; MAX_DOF];
        let mut x = [0.0; MAX_DOF];
        for i in 0..m {
            x[i] = self.force[idx[i]];
            for j in 0..m {
                a[i][j] = self.mass[idx[i]][idx[j]];
            }
        }
        if !cholesky_solve(&mut a, &mut x, m) {
            return Err(LinkageError::Invalid {
                file: mech.name.clone(),
                field: format!("masses at t = {t:.4} s"),
                message: "the mass matrix of the moving coordinates is singular: give the links, \
                          the frame and the human segments mass and inertia"
                    .into(),
            });
        }
        self.zdd = [0.0; MAX_DOF];
        for i in 0..m {
            self.zdd[idx[i]] = x[i];
        }
        for d in 0..n {
            dy[d] = if self.active[d] { zd[d] } else { 0.0 };
            dy[n + d] = self.zdd[d];
        }
        dy[2 * n] = power;
        Ok(())
    }

    /// Energy (kinetic + gravitational) of the bodies at the last evaluation [J].
    pub fn energy(&self) -> f64 {
        let g = self.spec.gravity;
        self.bodies
            .iter()
            .map(|b| {
                0.5 * (b.mass * (b.vel[0] * b.vel[0] + b.vel[1] * b.vel[1])
                    + b.inertia * b.vel[2] * b.vel[2])
                    - b.mass * g.dot(b.pos)
            })
            .sum()
    }

    /// Total mass of all bodies [kg].
    pub fn total_mass(&self) -> f64 {
        let legs: f64 = self.mech.links.iter().skip(1).map(|l| l.mass).sum();
        let humans: f64 =
            self.spec.humans.iter().flat_map(|h| h.segments.iter()).map(|s| s.mass).sum();
        self.spec.frame.mass + legs * self.spec.legs.len() as f64 + humans
    }

    /// Motor torque of the last evaluation [N m].
    pub fn motor_torque(&self) -> f64 {
        self.last_torque
    }

    /// Accelerations z̈ of the last evaluation.
    pub fn accelerations(&self) -> &[f64] {
        &self.zdd[..self.n]
    }

    /// Joint reactions of every leg at the last evaluation (Eq. W3), written into `out` (one
    /// entry per leg, `reactions` sized to the mechanism's joints).
    pub fn leg_loads(&mut self, y: &[f64], out: &mut [LegLoads]) {
        let th = y[2];
        let nl = self.mech.moving_links();
        let g = self.spec.gravity;
        for k in 0..self.legs.len() {
            for l in 1..=nl {
                let b = &self.bodies[1 + k * nl + (l - 1)];
                let mut a = [0.0; 3];
                for r in 0..3 {
                    let mut s = b.bias[r];
                    for d in 0..self.n {
                        s += b.jac[r][d] * self.zdd[d];
                    }
                    a[r] = s;
                }
                let f =
                    Vec2::new(b.mass * (g.x - a[0]) + b.ext[0], b.mass * (g.y - a[1]) + b.ext[1]);
                let fr = rot(-th, f);
                let i = 3 * (l - 1);
                self.link_f[k][i] = fr.x;
                self.link_f[k][i + 1] = fr.y;
                self.link_f[k][i + 2] = b.ext[2] - b.inertia * a[2];
            }
            let an = &mut self.legs[k];
            an.solve_loads_given(&self.link_f[k]);
            if let Some(o) = out.get_mut(k) {
                o.reactions.resize(self.mech.joints.len(), Vec2::ZERO);
                for j in 0..self.mech.joints.len() {
                    o.reactions[j] = an.reaction(j as JointId).0;
                }
                o.drive_torque = an.drive_torque();
            }
        }
    }

    /// The body load of link `link` of leg `leg` at the last [`Walker::leg_loads`]: gravity,
    /// inertia (d'Alembert) and the contact and cuff forces on it, as a force at its centre of
    /// mass in the frame's axes [N] and a moment [N m]. With the joint forces on the link it sums
    /// to zero (the link's equilibrium). Zero for unknown indices.
    pub fn body_load(&self, leg: usize, link: LinkId) -> (Vec2, f64) {
        let i = 3 * link.saturating_sub(1);
        match self.link_f.get(leg) {
            Some(f) if link >= 1 && i + 2 < f.len() => (Vec2::new(f[i], f[i + 1]), f[i + 2]),
            _ => (Vec2::ZERO, 0.0),
        }
    }

    /// Largest loop-closure residual over the legs at the last evaluation.
    pub fn closure(&self) -> f64 {
        self.legs.iter().map(|a| a.closure_residual()).fold(0.0, f64::max)
    }

    /// Checks the state after a step: the frame must not pitch beyond `max_pitch`, sink into
    /// the ground, and a servo must follow its law.
    fn check(&self, t: f64, y: &[f64]) -> Result<(), LinkageError> {
        let bad = |m: String| LinkageError::Invalid {
            file: self.mech.name.clone(),
            field: format!("simulation at t = {t:.4} s"),
            message: m,
        };
        if y.iter().any(|v| !v.is_finite()) {
            return Err(bad(
                "the state is no longer finite; reduce the tolerance or stiffen nothing".into(),
            ));
        }
        if (y[2] - self.pitch0).abs() > self.spec.max_pitch {
            return Err(bad(format!(
                "the frame falls over: pitch {:.1}° exceeds {:.1}°; hold its pitch (upright frame) \
                 or move its centre of mass over the feet",
                y[2].to_degrees(),
                self.spec.max_pitch.to_degrees()
            )));
        }
        if self.spec.frame_motion != FrameMotion::Fixed {
            let o = Vec2::new(y[0], y[1]) + rot(y[2], self.spec.frame.com);
            if o.y < self.spec.terrain.height_at(o.x) {
                return Err(bad(format!(
                    "the frame falls: its centre of mass ({:.3}, {:.3}) m is below the ground; the \
                     legs do not carry it (check the contact points and the terrain)",
                    o.x, o.y
                )));
            }
        }
        if let Motor::Servo { omega, .. } = self.spec.motor {
            let e = self.phi0 + omega * t - y[3];
            if e.abs() > self.spec.max_tracking_error && !self.legs.is_empty() {
                return Err(bad(format!(
                    "the drive stalls: the crank lags its law by {:.1}° (limit {:.1}°); the \
                     mechanism locks or the motor is too weak",
                    e.to_degrees(),
                    self.spec.max_tracking_error.to_degrees()
                )));
            }
        }
        Ok(())
    }

    /// Integrates from state `y` over `duration` [s], calling `sample(self, t, y)` at t = 0 and
    /// every `dt_out` [s] (the walker then holds that state's evaluation: forces, bodies).
    pub fn simulate(
        &mut self,
        y: &mut [f64],
        duration: f64,
        dt_out: f64,
        tol: &Tolerance,
        mut sample: impl FnMut(&mut Self, f64, &[f64]),
    ) -> Result<Stats, LinkageError> {
        if !(duration >= 0.0 && duration.is_finite() && dt_out > 0.0 && dt_out.is_finite()) {
            return Err(LinkageError::Invalid {
                file: self.mech.name.clone(),
                field: "simulation".into(),
                message: "duration must be ≥ 0 and the output interval > 0 [s]".into(),
            });
        }
        self.pitch0 = y[2];
        let mut dp = DormandPrince::new(y.len(), tol.max_step.min(1e-3));
        let mut dy = vec![0.0; y.len()];
        let mut t = 0.0;
        self.derivative(t, y, &mut dy)?;
        sample(self, t, y);
        let n_out = (duration / dt_out).round() as usize;
        for k in 1..=n_out {
            let t_next = k as f64 * dt_out;
            while t < t_next - 1e-12 {
                let h = {
                    let mut f = |tt: f64, yy: &[f64], d: &mut [f64]| self.derivative(tt, yy, d);
                    dp.step(&mut f, t, y, t_next - t, tol)
                };
                match h {
                    Ok(h) => t += h,
                    Err(StepError::Rhs(e)) => return Err(e),
                    Err(StepError::StepTooSmall { t, h }) => {
                        return Err(LinkageError::Invalid {
                            file: self.mech.name.clone(),
                            field: format!("simulation at t = {t:.4} s"),
                            message: format!(
                                "the step fell to {h:e} s: the motion is too stiff or the \
                                 mechanism jams; loosen the tolerance or soften the contact"
                            ),
                        });
                    }
                }
                self.check(t, y)?;
            }
            t = t_next;
            self.derivative(t, y, &mut dy)?;
            sample(self, t, y);
        }
        Ok(Stats { accepted: dp.accepted, rejected: dp.rejected, evaluations: dp.evaluations })
    }
}

/// Solves `A x = b` for symmetric positive definite `A` (m × m, overwritten) in place; false when
/// `A` is not positive definite.
fn cholesky_solve(a: &mut [[f64; MAX_DOF]; MAX_DOF], b: &mut [f64; MAX_DOF], m: usize) -> bool {
    let scale = (0..m).fold(0.0_f64, |s, i| s.max(a[i][i].abs()));
    for j in 0..m {
        let mut d = a[j][j];
        for k in 0..j {
            d -= a[j][k] * a[j][k];
        }
        if !(d > 1e-14 * scale) {
            return false;
        }
        let d = d.sqrt();
        a[j][j] = d;
        for i in j + 1..m {
            let mut s = a[i][j];
            for k in 0..j {
                s -= a[i][k] * a[j][k];
            }
            a[i][j] = s / d;
        }
    }
    for i in 0..m {
        let mut s = b[i];
        for k in 0..i {
            s -= a[i][k] * b[k];
        }
        b[i] = s / a[i][i];
    }
    for i in (0..m).rev() {
        let mut s = b[i];
        for k in i + 1..m {
            s -= a[k][i] * b[k];
        }
        b[i] = s / a[i][i];
    }
    true
}
