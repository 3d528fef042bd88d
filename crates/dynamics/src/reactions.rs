//! Joint reaction wrenches from the RNEA's backward pass (Featherstone 2008, §5.3; theory in
//! `docs/theory/joint-reactions.md`).
//!
//! After the backward pass of the recursive Newton–Euler algorithm, `f_i` (body coordinates of
//! segment `i`, moment about its origin) is the total spatial force the parent transmits to
//! segment `i` through joint `i`:
//!
//! `f_i = I_i a_i + v_i ×* I_i v_i − X_{i←0}^* f_ext_i + Σ_{c ∈ children(i)} X_{i←c}^* f_c`,
//!
//! the Newton–Euler balance of the subtree rooted at `i`. The body frame of a compiled segment is
//! its joint's child frame, so `f_i` is the parent-on-child wrench at the joint origin in the
//! joint's child-side frame: Pinocchio's `data.f[i]` after `rnea`. Its projection on the motion
//! subspace is the generalized force, `τ_i = S_iᵀ f_i`; the rest is what the joint's structure
//! (bearing, link) carries.

use crate::rnea::{check_inputs, general};
use crate::{DynamicsError, Workspace};
use exodyn_model::Model;
use exodyn_spatial::{Force, Rot3};

/// The axes a joint reaction is expressed in. The wrench is always the one the parent applies to
/// the child at the joint, with the moment about the joint origin (the joint's child frame
/// origin, which moves with the child); only its axes change (as OpenSim's JointReaction
/// `express_in_frame` for loads on the child).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ReactionFrame {
    /// The joint's child frame (the child segment's body frame): Pinocchio's `data.f`.
    #[default]
    Child,
    /// The parent segment's body frame (its joint's child frame; the world for a root).
    Parent,
    /// The world (lab) frame.
    World,
}

impl ReactionFrame {
    /// Parses `child`, `parent`, `world` (or `ground`, `lab`), as on the command line.
    pub fn parse(s: &str) -> Option<ReactionFrame> {
        match s {
            "child" => Some(ReactionFrame::Child),
            "parent" => Some(ReactionFrame::Parent),
            "world" | "ground" | "lab" => Some(ReactionFrame::World),
            _ => None,
        }
    }

    /// The name `parse` reads (`child`, `parent`, `world`).
    pub fn name(self) -> &'static str {
        match self {
            ReactionFrame::Child => "child",
            ReactionFrame::Parent => "parent",
            ReactionFrame::World => "world",
        }
    }
}

/// Joint reactions at `(q, v, a)` with external wrenches `f_ext_world` (as [`crate::rnea()`]):
/// one [`Force`] per joint (joint `i` attaches segment `i`), the wrench the parent (or the
/// world) applies to segment `i` through the joint [N, N m], the moment about the joint origin,
/// in the axes `frame` names. Also leaves the generalized forces in [`Workspace::tau`] and the
/// poses, velocities and accelerations (with gravity) in the workspace.
///
/// Always takes the general 3-D path, also for planar models: the out-of-plane reaction
/// components (a hinge's bending moments, the force along its axis) are what a planar model's
/// fast path does not compute. Allocates nothing.
pub fn joint_reactions<'w>(
    model: &Model,
    ws: &'w mut Workspace,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    f_ext_world: Option<&[Force]>,
    frame: ReactionFrame,
) -> Result<&'w [Force], DynamicsError> {
    check_inputs(model, ws, q, v, a, f_ext_world)?;
    general(model, ws, q, v, a, f_ext_world, model.gravity());
    match frame {
        ReactionFrame::Child => {}
        ReactionFrame::Parent => {
            for i in 0..model.n_segments() {
                // parent_X_body (for a root, world_X_body)
                ws.force[i] = rotate(&ws.pose_parent[i].rot, &ws.force[i]);
            }
        }
        ReactionFrame::World => {
            for i in 0..model.n_segments() {
                ws.force[i] = rotate(&ws.pose_world[i].rot, &ws.force[i]);
            }
        }
    }
    Ok(&ws.force)
}

/// The same wrench (same reference point) in axes rotated by `r` (`r` maps the current axes to
/// the new ones: new = r · old).
#[inline]
fn rotate(r: &Rot3, f: &Force) -> Force {
    Force { ang: r.apply(&f.ang), lin: r.apply(&f.lin) }
}
