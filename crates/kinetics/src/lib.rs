//! Trial-level kinematics and kinetics of gait: segment frames from markers, joint angles by
//! Cardan decomposition, joint centres by regression, segment-wise Newton–Euler inverse
//! dynamics with ground reactions applied at the centre of pressure.
//!
//! Theory: `docs/theory/gait-kinematics-kinetics.md`. Conventions: SI units, lab frame of the
//! trial, moments about joint centres in lab axes unless resolved with
//! [`newton_euler::JointLoad::moment_in`].

pub mod anatomical_joint;
pub mod body_load;
pub mod cardan;
pub mod cgm1;
pub mod configuration_rates;
pub mod coordinate_id;
pub mod error;
pub mod external_loads;
pub mod id_setup;
pub mod ik;
pub mod ik_tasks;
pub mod joint_centres;
pub mod joint_reactions;
pub mod load_matching;
pub mod marker_placement;
pub mod model_dynamics;
pub mod moment_frame;
pub mod newton_euler;
pub mod osim_ik;
pub mod preset_scaling;
pub mod presets;
pub mod sagittal;
pub mod scale_factors;
pub mod scale_setup;
pub mod segment_angles;
pub mod segment_frame;
pub mod segment_kinematics;
pub mod setup_xml;
pub mod synthetic;
mod tree_ldl;

pub use error::KineticsError;
