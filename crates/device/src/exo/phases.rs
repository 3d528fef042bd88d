//! Seed 000's three gait phases and the phase schedule of a trial from its gait events.
//!
//! Phases are named after the leg that is flat on the ground (the paper's right leg in its
//! Eqs. 5–7):
//! - `single_support_s`: foot s flat, the other leg swinging (Eq. 5);
//! - `double_support`: both feet on the ground, the leading foot pivoting on its heel and the
//!   trailing one on its toe (Eq. 6), from a heel strike until the leading foot is flat;
//! - `terminal_stance_s`: foot s flat, the other foot pivoting on its toe (Eq. 7), from the
//!   leading foot s being flat until the trailing foot's toe-off.

use super::model::set;
use crate::DeviceError;
use exodyn_model::{ConstraintSetSpec, FootContact};

/// A side of the body.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Side {
    /// Right.
    Right,
    /// Left.
    Left,
}

impl Side {
    /// `"r"` or `"l"`.
    pub fn suffix(self) -> &'static str {
        match self {
            Side::Right => "r",
            Side::Left => "l",
        }
    }

    /// The other side.
    pub fn other(self) -> Side {
        match self {
            Side::Right => Side::Left,
            Side::Left => Side::Right,
        }
    }
}

/// One of seed 000's phase models.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Phase {
    /// Foot of this side flat, the other leg swinging.
    SingleSupport(Side),
    /// Foot of `leading` on its heel, the other on its toe.
    DoubleSupport {
        /// The leading leg (the last heel strike).
        leading: Side,
    },
    /// Foot of this side flat, the other on its toe.
    TerminalStance(Side),
}

impl Phase {
    /// The six constraint configurations.
    pub const ALL: [Phase; 6] = [
        Phase::SingleSupport(Side::Right),
        Phase::SingleSupport(Side::Left),
        Phase::DoubleSupport { leading: Side::Right },
        Phase::DoubleSupport { leading: Side::Left },
        Phase::TerminalStance(Side::Right),
        Phase::TerminalStance(Side::Left),
    ];

    /// The name written in `phases.csv` (`single_support_r`, `double_support`, ...).
    pub fn name(self) -> &'static str {
        match self {
            Phase::SingleSupport(Side::Right) => "single_support_r",
            Phase::SingleSupport(Side::Left) => "single_support_l",
            Phase::DoubleSupport { .. } => "double_support",
            Phase::TerminalStance(Side::Right) => "terminal_stance_r",
            Phase::TerminalStance(Side::Left) => "terminal_stance_l",
        }
    }

    /// The name of its constraint set (distinguishes the leading leg of double support).
    pub fn set_name(self) -> &'static str {
        match self {
            Phase::DoubleSupport { leading: Side::Right } => "double_support_r_leading",
            Phase::DoubleSupport { leading: Side::Left } => "double_support_l_leading",
            p => p.name(),
        }
    }

    /// The phase family: 0 single support, 1 double support, 2 terminal stance.
    pub fn family(self) -> usize {
        match self {
            Phase::SingleSupport(_) => 0,
            Phase::DoubleSupport { .. } => 1,
            Phase::TerminalStance(_) => 2,
        }
    }

    /// Its contact constraint set (names of [`super::ExoParameters::spec`]).
    pub fn constraint_set(self) -> ConstraintSetSpec {
        use FootContact::{Flat, Heel, Toe};
        match self {
            Phase::SingleSupport(s) => set(self.set_name(), &[(s.suffix(), Flat)]),
            Phase::DoubleSupport { leading } => {
                set(self.set_name(), &[(leading.suffix(), Heel), (leading.other().suffix(), Toe)])
            }
            Phase::TerminalStance(s) => {
                set(self.set_name(), &[(s.suffix(), Flat), (s.other().suffix(), Toe)])
            }
        }
    }

    /// Index in [`Phase::ALL`].
    pub fn index(self) -> usize {
        Phase::ALL.iter().position(|p| *p == self).unwrap_or(0) // ok: ALL holds every phase
    }
}

/// A gait event.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaitEvent {
    /// Time [s].
    pub time: f64,
    /// Side.
    pub side: Side,
    /// True for a heel strike (foot contact), false for a toe-off (foot off).
    pub heel_strike: bool,
}

/// Whether each foot is on the ground at each time, from events (`contact[frame][side]`).
/// Before a side's first event its state is the opposite of what that event starts.
pub fn contacts_from_events(times: &[f64], events: &[GaitEvent]) -> Vec<[bool; 2]> {
    let mut ev = events.to_vec();
    ev.sort_by(|a, b| a.time.total_cmp(&b.time));
    times
        .iter()
        .map(|&t| {
            let mut c = [false; 2];
            for (k, side) in [Side::Right, Side::Left].into_iter().enumerate() {
                let mine: Vec<&GaitEvent> = ev.iter().filter(|e| e.side == side).collect();
                c[k] = match mine.iter().rev().find(|e| e.time <= t) {
                    Some(e) => e.heel_strike,
                    None => mine.first().is_some_and(|e| !e.heel_strike),
                };
            }
            c
        })
        .collect()
}

/// The phase of every frame from the feet's contact states, the time of each foot's last heel
/// strike, and whether each foot is flat (`flat[frame][side]`, from the foot's angle).
///
/// Errors: a frame with neither foot on the ground (`what` names the input) — seed 000's
/// phases are all of walking.
pub fn schedule(
    times: &[f64],
    contact: &[[bool; 2]],
    flat: &[[bool; 2]],
    what: &str,
) -> Result<Vec<Phase>, DeviceError> {
    let n = times.len();
    if contact.len() != n || flat.len() != n {
        return Err(DeviceError::Mismatch { what: "contacts, flat-foot flags and times".into() });
    }
    let mut last_strike = [f64::NEG_INFINITY; 2];
    let mut out = Vec::with_capacity(n);
    let sides = [Side::Right, Side::Left];
    for f in 0..n {
        for k in 0..2 {
            if contact[f][k] && (f == 0 || !contact[f - 1][k]) {
                last_strike[k] = times[f];
            }
        }
        let phase = match contact[f] {
            [true, true] => {
                // the leading foot struck last
                let lead = if last_strike[0] >= last_strike[1] { 0 } else { 1 };
                if flat[f][lead] {
                    Phase::TerminalStance(sides[lead])
                } else {
                    Phase::DoubleSupport { leading: sides[lead] }
                }
            }
            [true, false] => Phase::SingleSupport(Side::Right),
            [false, true] => Phase::SingleSupport(Side::Left),
            [false, false] => {
                return Err(DeviceError::InvalidInput {
                    what: format!("{what}: at t = {:.4} s neither foot is on the ground", times[f]),
                    hint: "seed 000's phases are of walking; check the events or the force-plate threshold".into(),
                });
            }
        };
        out.push(phase);
    }
    Ok(out)
}

/// Checks that each of the three phase families has at least one frame; the error names the
/// empty phase and the input the events came from.
pub fn require_all_phases(phases: &[Phase], what: &str) -> Result<(), DeviceError> {
    for (family, name) in [(0, "single support"), (1, "double support"), (2, "terminal stance")] {
        if !phases.iter().any(|p| p.family() == family) {
            return Err(DeviceError::InvalidInput {
                what: format!("{what}: the events leave the {name} phase empty"),
                hint: "give events covering a whole stride (heel strike and toe-off of both feet), or a longer trial".into(),
            });
        }
    }
    Ok(())
}
