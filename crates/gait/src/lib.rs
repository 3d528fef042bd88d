//! Gait events, cycles and spatio-temporal parameters.
//!
//! - [`plate_events`]: foot strike and foot off from a force plate's vertical force (threshold,
//!   20 N by default, CONVENTIONS.md), and foot assignment by the nearest foot.
//! - [`kinematic_events`]: foot strike and foot off from heel/toe markers relative to the pelvis
//!   (Zeni, Richards & Higginson 2008), and the direction of progression.
//! - [`foot_velocity`] (O'Connor et al. 2007), [`hreljac_marshall`] (Hreljac & Marshall 2000),
//!   [`ghoussayni`] (Ghoussayni et al. 2004): other published kinematic detectors, chosen by
//!   [`kinematic_method::KinematicMethod`] and compared against plates in docs/validation.md.
//! - [`calibrated_events`]: kinematic events shifted by the median plate − kinematic offset of
//!   the trial's plate contacts, so the plates' timing carries to the strides off the plates.
//! - [`cycles`]: gait cycles (foot strike to the next foot strike of the same foot) with the
//!   opposite foot's events.
//! - [`phases`]: Perry's eight gait phases of a cycle from both feet's events (seed 004 §2.6).
//! - [`cycle_window`]: the samples of a cycle in a series and the 101-point mean cycle.
//! - [`spatiotemporal`]: stride and step length, stride time, cadence, speed, stance, swing,
//!   single and double support, base width (seed 001 Table 2, seed 004 Table 1).
//!
//! Inputs are plain slices (SI units, lab frame), so any reader can feed them. Theory:
//! `docs/theory/gait-kinematics-kinetics.md`, section "Gait events".

pub mod calibrated_events;
pub mod cycle_window;
pub mod cycles;
pub mod error;
pub mod foot_velocity;
pub mod ghoussayni;
pub mod hreljac_marshall;
pub mod kinematic_events;
pub mod kinematic_method;
pub mod pelvis_excursion;
pub mod phases;
pub mod plate_events;
pub mod spatiotemporal;
pub mod trial_analysis;

pub use error::GaitError;

/// Body side.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
pub enum Side {
    /// Left.
    Left,
    /// Right.
    Right,
}

impl Side {
    /// The other side.
    pub fn opposite(self) -> Side {
        match self {
            Side::Left => Side::Right,
            Side::Right => Side::Left,
        }
    }
    /// "Left" or "Right" (the C3D event context).
    pub fn name(self) -> &'static str {
        match self {
            Side::Left => "Left",
            Side::Right => "Right",
        }
    }
}

/// The events of one foot, times in seconds from the start of the record, ascending.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
pub struct FootEvents {
    /// Foot strike (initial contact) times [s].
    pub foot_strikes: Vec<f64>,
    /// Foot off (toe off) times [s].
    pub foot_offs: Vec<f64>,
}
