//! Whole analyses as a library, for the command line, Python and Rust users alike.
//!
//! - [`analyze`]: a trial's end-to-end gait analysis (`exodyn analyze`): gait events and
//!   spatio-temporal parameters, then joint angles, moments and powers over one of three model
//!   paths (the sagittal leg model, the 3-D `lower_body_3d` preset scaled to the subject, or a
//!   model file `.osim`/`.toml`), per-cycle curves and a JSON summary. Options and results are
//!   typed ([`analyze::AnalyzeOptions`], [`analyze::Analysis`]); the files the analysis makes
//!   are held in memory and written only by the explicit writer [`analyze::Analysis::write`].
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
//! - [`osim_input`], [`toml_input`], [`model_input`]: reading the model files these analyses
//!   take (a file by extension, or a built-in `sample:NAME`).
//! - [`body_load`]: a carried or applied load on one body at a moving point (`--upper-body-*`).
//!
//! Nothing here prints: what a run has to say is in its result (messages, warnings). Errors in
//! how an analysis was asked for (options that exclude each other, out-of-range values) are
//! [`UsageError`]s; rejected data are any other error.

pub mod analyze;
pub mod anfis_fit;
pub mod body_load;
pub mod compare;
pub mod convert;
pub mod demo_walk;
pub mod doe;
pub mod gait_step;
pub mod grf;
pub mod id;
pub mod ik;
pub mod inspect;
pub mod linkage_input;
pub mod model_input;
pub mod optimize;
pub mod osim_input;
pub mod rsm_fit;
pub mod scale;
pub mod toml_input;

/// An error in how an analysis was asked for (the command line's exit code 2), e.g. two
/// options that exclude each other or a value out of range; rejected data are other errors.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct UsageError(pub String);
