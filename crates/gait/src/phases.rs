//! Perry's gait phases of a cycle (Perry & Burnfield 2010, *Gait Analysis*, ch. 2; seed 004
//! §2.6, Fig. 5) from the events of both feet (docs/theory/gait-kinematics-kinetics.md,
//! "Gait phases").
//!
//! With FS, FO this foot's strike and off, FO′, FS′ the opposite foot's off and strike inside the
//! cycle and FS₂ the next strike of this foot:
//! initial contact = the instant FS; loading response = FS → FO′ (first double support);
//! mid stance = FO′ → the middle of single support; terminal stance = that middle → FS′;
//! pre-swing = FS′ → FO (second double support); initial, mid and terminal swing = the thirds
//! of FO → FS₂. On Perry's normal cycle (FO′ 10 %, FS′ 50 %, FO 60 %) this gives her
//! boundaries 0, 10, 30, 50, 60, 73, 87, 100 %; heel rise, which Perry uses to end mid stance,
//! and the tibia vertical that ends mid swing are not events a marker set gives, so the
//! single-support and swing periods are split by time.

use crate::Side;
use crate::cycles::Cycle;

/// A Perry gait phase.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Phase {
    /// The instant of foot strike.
    InitialContact,
    /// Foot strike to opposite foot off.
    LoadingResponse,
    /// Opposite foot off to the middle of single support.
    MidStance,
    /// Middle of single support to opposite foot strike.
    TerminalStance,
    /// Opposite foot strike to foot off.
    PreSwing,
    /// First third of swing.
    InitialSwing,
    /// Second third of swing.
    MidSwing,
    /// Last third of swing.
    TerminalSwing,
}

impl Phase {
    /// The eight phases in cycle order.
    pub const ALL: [Phase; 8] = [
        Phase::InitialContact,
        Phase::LoadingResponse,
        Phase::MidStance,
        Phase::TerminalStance,
        Phase::PreSwing,
        Phase::InitialSwing,
        Phase::MidSwing,
        Phase::TerminalSwing,
    ];

    /// The phase's name, snake case (as in gait.json).
    pub fn name(self) -> &'static str {
        match self {
            Phase::InitialContact => "initial_contact",
            Phase::LoadingResponse => "loading_response",
            Phase::MidStance => "mid_stance",
            Phase::TerminalStance => "terminal_stance",
            Phase::PreSwing => "pre_swing",
            Phase::InitialSwing => "initial_swing",
            Phase::MidSwing => "mid_swing",
            Phase::TerminalSwing => "terminal_swing",
        }
    }
}

/// One phase of one cycle.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PhaseSpan {
    /// The phase.
    pub phase: Phase,
    /// Start [s].
    pub start_s: f64,
    /// End [s] (equal to the start for initial contact).
    pub end_s: f64,
    /// Start [% cycle].
    pub start_pct: f64,
    /// End [% cycle].
    pub end_pct: f64,
}

/// The phases of one cycle.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CyclePhases {
    /// Side of the cycle.
    pub side: Side,
    /// The cycle's opening foot strike [s].
    pub start_s: f64,
    /// The eight phases, in order.
    pub phases: Vec<PhaseSpan>,
}

/// Perry's phases of `cycle`; `None` when one of the four events inside the cycle (this foot's
/// off, the opposite foot's off and strike) is missing or they are out of order
/// (FS < FO′ < FS′ < FO < FS₂).
pub fn perry_phases(cycle: &Cycle) -> Option<CyclePhases> {
    let (fs, end) = (cycle.start, cycle.end);
    let (ofo, ofs, fo) = (cycle.opposite_foot_off?, cycle.opposite_foot_strike?, cycle.foot_off?);
    if !(fs < ofo && ofo < ofs && ofs < fo && fo < end) {
        return None;
    }
    let mid_single = 0.5 * (ofo + ofs);
    let swing = end - fo;
    let bounds = [
        (fs, fs),
        (fs, ofo),
        (ofo, mid_single),
        (mid_single, ofs),
        (ofs, fo),
        (fo, fo + swing / 3.0),
        (fo + swing / 3.0, fo + 2.0 * swing / 3.0),
        (fo + 2.0 * swing / 3.0, end),
    ];
    let pct = |t: f64| 100.0 * (t - fs) / (end - fs);
    let phases = Phase::ALL
        .iter()
        .zip(bounds)
        .map(|(&phase, (a, b))| PhaseSpan {
            phase,
            start_s: a,
            end_s: b,
            start_pct: pct(a),
            end_pct: pct(b),
        })
        .collect();
    Some(CyclePhases { side: cycle.side, start_s: fs, phases })
}

/// The mean phase boundaries [% cycle] of one side's cycles: per phase, (phase, mean start,
/// mean end, cycles averaged); `None` when the side has no cycle with phases.
pub fn mean_phases(cycles: &[CyclePhases], side: Side) -> Option<Vec<(Phase, f64, f64, usize)>> {
    let own: Vec<&CyclePhases> = cycles.iter().filter(|c| c.side == side).collect();
    if own.is_empty() {
        return None;
    }
    let n = own.len() as f64;
    Some(
        Phase::ALL
            .iter()
            .enumerate()
            .map(|(k, &p)| {
                let (a, b) = own.iter().fold((0.0, 0.0), |(a, b), c| {
                    (a + c.phases[k].start_pct, b + c.phases[k].end_pct) // ok: perry_phases gives all eight
                });
                (p, a / n, b / n, own.len())
            })
            .collect(),
    )
}
