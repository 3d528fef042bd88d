//! Rigid-body dynamics algorithms on a preallocated [`Workspace`], one file per algorithm
//! (Featherstone 2008, *Rigid Body Dynamics Algorithms*; theory in `docs/theory/dynamics.md`).
//!
//! Every algorithm is a free function `algo(&model, &mut ws, inputs...)` that borrows its result
//! from the workspace and allocates nothing. Conventions:
//! - `q` has length `model.nq()`, `v`, `a`, `tau` length `model.nv()` (DOF order and names:
//!   see `exodyn_model`); SI units (rad, m, s, N, N m).
//! - Segment velocities and accelerations are spatial vectors in the segment's body frame
//!   (`vel_local`); segment poses are `pose_world[i]` (`world_X_body`).
//! - External wrenches `f_ext_world[i]` act on segment i and are expressed in world coordinates
//!   with the moment about the world origin (use [`exodyn_spatial::Force::at_point`] for a force
//!   applied at a point).
//! - Generalised forces `tau` are what the joint actuators apply to the child segment
//!   (internal joint moments/forces, positive along the DOF).
//!
//! Models whose joints all move in the world x–y plane ([`exodyn_model::Model::is_planar`]) take a
//! planar fast path in [`rnea()`] (3-component motions and forces); it is exact for the in-plane
//! generalised forces (tests compare it with the general path).

mod aba;
mod bias;
mod com;
mod constrained_fd;
mod constrained_id;
mod constraint;
mod coupled;
mod crba;
mod dense_lu;
mod energy;
mod error;
mod fk;
mod integrate;
mod jacobian;
mod joint;
mod link_kinematics;
mod momentum;
mod planar;
mod reactions;
mod regressor;
mod rnea;
mod workspace;

pub use aba::aba;
pub use bias::{bias_forces, coriolis_forces, gravity_forces};
pub use com::{center_of_mass, com_jacobian, com_velocity};
pub use constrained_fd::{Baumgarte, constrained_forward_dynamics, project_state};
pub use constrained_id::{
    Resolution, constrained_inverse_dynamics, constrained_inverse_dynamics_of,
    constrained_inverse_dynamics_repeat,
};
pub use constraint::{Constraint, ConstraintSet, ConstraintWorkspace};
pub use coupled::CoupledModel;
pub use crba::crba;
pub use energy::{kinetic_energy, potential_energy};
pub use error::DynamicsError;
pub use fk::{fk, fk_positions, frame_acceleration, frame_pose, frame_velocity, segment_pose};
pub use integrate::{Integrator, configuration_derivative, integrate_configuration};
pub use jacobian::{dof_motions_world, frame_jacobian, frame_jdot_v, point_jacobian};
pub use link_kinematics::{LinkState, link_kinematics};
pub use momentum::momentum;
pub use reactions::{ReactionFrame, joint_reactions};
pub use regressor::{inertial_parameters, regressor, regressor_times};
pub use rnea::{rnea, rnea_general};
pub use workspace::Workspace;

pub use exodyn_spatial::{Force, Motion, Pose, Vec3};
