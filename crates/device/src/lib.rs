//! Assistive-device requirements from joint kinematics and kinetics (seeds 000, 002, 004):
//!
//! - [`passive`]: passive joint moments (seed 000 Eq. 4 with Riener & Edrich 1999
//!   coefficients; the Anderson–Pandy exponential-limit form) and joint stiffness/damping
//!   (seed 000 Table 1);
//! - [`uncertainty`]: first-order propagation of segment mass/inertia uncertainty to joint
//!   torques (seed 000 Eq. 8) through the inertial-parameter regressor, and actuator
//!   correction factors;
//! - [`actuator`]: actuator requirements of a joint (peak and RMS torque, speed, power, work,
//!   torque–speed envelope);
//! - [`prosthesis`]: a knee linear actuator between thigh and shank attachment points
//!   (seed 004): length, velocity, moment arm, force and stroke check;
//! - [`exo`]: seed 000's whole study on a gait trial: phase constraint sets, torques, Eq. 8
//!   bands and Monte Carlo, correction factors, ANFIS training data;
//! - [`attachment_search`]: the knee actuator's thigh and shank attachment points searched
//!   within two boxes for the lowest peak force (or rated power) within the stroke (seed 004);
//! - [`attachment_pareto`]: the same points by NSGA-II for the Pareto front of peak force and
//!   peak velocity;
//! - [`balance`]: peak joint forces and moments per stage of a balance-recovery motion
//!   (seed 002);
//! - [`effort`]: the static total muscular effort TME = Σ τᵢ² and its 2ᵏ response-surface
//!   study (seed 001).
//!
//! Units are SI; angles in rad; signs as in CONVENTIONS.md (internal joint moments, hip and
//! knee flexion positive, ankle dorsiflexion positive).

pub mod actuator;
pub mod attachment_pareto;
pub mod attachment_search;
pub mod balance;
pub mod balance_stages;
pub mod balance_study;
pub mod effort;
pub mod error;
pub mod exo;
pub mod passive;
pub mod prosthesis;
pub mod uncertainty;

pub use error::DeviceError;
