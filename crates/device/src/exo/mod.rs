//! Seed 000's exoskeleton study from a gait trial to actuator correction factors
//! (000_537ab7e3507f57f2.txt; theory in `docs/theory/exo.md`):
//!
//! - [`model`]: the floating sagittal 7-segment patient + exoskeleton model (9 DOFs), seed 000
//!   Table 2 scaled to the subject, device segments as fractions of the human ones;
//! - [`phases`]: the paper's three phases as contact constraint sets (single support: stance
//!   foot flat; double support: leading foot on its heel, trailing on its toe; terminal stance:
//!   one foot flat, the other on its toe) and the phase schedule from gait events;
//! - [`states`]: a coordinates table (OpenSim `.mot`/`.sto`) to the model's q, v, a;
//! - [`torques`]: constrained inverse dynamics per phase, the measured-GRF inverse dynamics of
//!   the same model, and exact torque sensitivities to segment masses and inertias;
//! - [`bands`]: Eq. 8 over the trial, its seeded parallel Monte Carlo, correction factors;
//! - [`normative`]: normative (CGA) moments, mean ± SD;
//! - [`inputs`]: events CSV and device TOML; [`synthetic`]: a synthetic walking trial;
//! - [`winter`]: Winter's Appendix A stride as an input;
//! - [`study`]: the whole chain on one trial, and the ANFIS training data.

pub mod bands;
pub mod inputs;
pub mod model;
pub mod normative;
pub mod phases;
pub mod states;
pub mod study;
pub mod synthetic;
pub mod torques;
pub mod winter;

pub use bands::{Bands, monte_carlo_sd};
pub use model::{ExoParameters, SegmentInertia, SegmentKind, Torso};
pub use normative::Normative;
pub use phases::{GaitEvent, Phase, Side};
pub use states::{ModelStates, REQUIRED_COLUMNS, StateOptions, states_from_table};
pub use study::{EventSource, StudyOptions, StudyResult, run_study};
pub use torques::{GroundReactions, Indeterminacy, JOINTS, PhaseSolver};
