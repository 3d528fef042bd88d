//! Whole analyses as a library, for the command line, Python and Rust users alike.
//!
//! - [`analyze`]: a trial's end-to-end gait analysis (`exodyn analyze`): gait events and
//!   spatio-temporal parameters, then joint angles, moments and powers over one of three model
//!   paths (the sagittal leg model, the 3-D `lower_body_3d` preset scaled to the subject, or a
//!   model file `.osim`/`.toml`), per-cycle curves and a JSON summary. Options and results are
//!   typed ([`analyze::AnalyzeOptions`], [`analyze::Analysis`]); the files the analysis makes
//!   are held in memory and written only by the explicit writer [`analyze::Analysis::write`].
//! - [`exo`]: seed 000's exoskeleton study on a gait trial (`exodyn exo`), files in and out.
//! - [`gait_step`]: the gait step alone (`exodyn gait`): events, cycles and parameters.
//! - [`id`]: OpenSim's inverse dynamics on an `.osim` model (`exodyn id --model M.osim`).
//! - [`ik`]: OpenSim's inverse kinematics on an `.osim` model (`exodyn ik --model M.osim`).
//! - [`compare`]: comparing two motion files column by column (`exodyn compare`).
//! - [`convert`]: converting motion files between formats (`exodyn convert`).
//! - [`grf`]: force plates of a C3D trial as OpenSim external loads (`exodyn grf`).
//! - [`inspect`]: what a marker file holds (`exodyn inspect`).
//! - [`scale`]: OpenSim's Scale tool on a generic `.osim` model (`exodyn scale`).
//! - [`rsm_fit`]: response surfaces fitted to design points (`exodyn rsm fit`).
//! - [`anfis_fit`]: ANFIS surrogates trained on data (`exodyn anfis train`).
//! - [`optimize`]: multi-objective search on fitted response surfaces (`exodyn optimize`).
//! - [`doe`]: designs of experiments (`exodyn doe`).
//! - [`linkage_input`]: the mechanism of a planar-linkage analysis (file or preset).
//! - [`device`]: assistive-device requirements (`exodyn device`): passive moments, Eq. 8
//!   uncertainty bands, actuator requirements, the knee actuator of a prosthesis, stage peaks.
//! - [`dyn_table`]: rigid-body algorithms over a states table (`exodyn dyn`).
//! - [`effort`]: static muscular effort TME and seed 001's factorial study (`exodyn effort`).
//! - [`linkage_synth`]: the seed 003 leg's link lengths fitted to a foot path (`exodyn linkage
//!   synth`).
//! - [`linkage_tables`]: a mechanism's positions, angles and loads over a crank turn, and its
//!   torque-driven motion (`exodyn linkage solve`, `loads`, `simulate --torque`).
//! - [`linkage_walk`]: the seed 003 walking scenarios of a leg mechanism (`exodyn linkage
//!   simulate --scenario`).
//! - [`segment_angles`]: segment frames and Cardan angles from marker triads (`exodyn angles`).
//! - [`fk_compare`]: a model's markers by forward kinematics against a trial's (`exodyn
//!   fk-compare`).
//! - [`speed_bench`]: timings of RNEA, CRBA and ABA on the sample models (`exodyn bench`).
//! - [`osim_input`], [`toml_input`]: reading the model files these analyses take.
//! - [`analysis_folder`], [`states`]: reading an `exodyn analyze` folder and a states CSV.
//! - [`osim_input`], [`toml_input`], [`model_input`]: reading the model files these analyses
//!   take (a file by extension, or a built-in `sample:NAME`).
//! - [`body_load`]: a carried or applied load on one body at a moving point (`--upper-body-*`).
//!
//! Nothing here prints: what a run has to say is in its result (messages, warnings). Errors in
//! how an analysis was asked for (options that exclude each other, out-of-range values) are
//! [`UsageError`]s; rejected data are any other error.

pub mod analysis_folder;
pub mod analyze;
pub mod anfis_fit;
pub mod body_load;
pub mod compare;
pub mod conventions;
pub mod convert;
pub mod demo_c3d;
pub mod demo_pendulum;
pub mod demo_signal;
pub mod demo_swing;
pub mod demo_walk;
pub mod device;
pub mod doe;
pub mod dyn_table;
pub mod effort;
pub mod exo;
pub mod fk_compare;
pub mod gait_step;
pub mod grf;
pub mod id;
pub mod ik;
pub mod inspect;
pub mod lab_frame;
pub mod linkage_input;
pub mod linkage_synth;
pub mod linkage_tables;
pub mod linkage_walk;
pub mod model_input;
pub mod optimize;
pub mod osim_input;
pub mod rsm_fit;
pub mod scale;
pub mod segment_angles;
pub mod speed_bench;
pub mod states;
pub mod toml_input;

/// An error in how an analysis was asked for (the command line's exit code 2), e.g. two
/// options that exclude each other or a value out of range; rejected data are other errors.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct UsageError(pub String);
