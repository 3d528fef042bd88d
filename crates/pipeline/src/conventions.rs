//! Sign conventions of joint moments (CONVENTIONS.md, "Moment signs").
//!
//! The time-series files (`moments.sto`) keep the OpenSim convention: the generalized force
//! along each coordinate, positive in the direction of the positive angle (a hip *flexion*
//! moment is positive). Clinical gait reports (Plug-in Gait, pyCGM2, Perry, Winter) plot
//! internal moments with *extensor*, *plantarflexor*, abductor and external-rotator...
//! conventions per joint; [`clinical_sign`] is the factor from the first to the second for a
//! moment column, and [`MomentConvention`] says which one `cycles.csv`, `summary.json` and the
//! report use (clinical by default).

use std::fmt;

/// Which sign the per-cycle moment curves carry.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MomentConvention {
    /// Internal moments as clinical gait reports (Plug-in Gait) plot them: extensor (hip,
    /// knee), plantarflexor (ankle), abductor (hip, knee: valgus), invertor (ankle) and
    /// external rotator positive.
    #[default]
    Clinical,
    /// As the time-series files: positive along the coordinate (flexion, dorsiflexion,
    /// adduction, internal rotation positive).
    OpenSim,
}

impl MomentConvention {
    /// Parses `clinical` or `opensim`.
    pub fn parse(text: &str) -> Option<MomentConvention> {
        match text.to_ascii_lowercase().as_str() {
            "clinical" => Some(MomentConvention::Clinical),
            "opensim" => Some(MomentConvention::OpenSim),
            _ => None,
        }
    }
    /// The factor applied to the moment column `variable` (e.g. `knee_flexion_r_moment`).
    pub fn factor(self, variable: &str) -> f64 {
        match self {
            MomentConvention::Clinical => clinical_sign(variable),
            MomentConvention::OpenSim => 1.0,
        }
    }
}

impl fmt::Display for MomentConvention {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            MomentConvention::Clinical => "clinical",
            MomentConvention::OpenSim => "opensim",
        })
    }
}

pub use exodyn_report::conventions::{clinical_sign, moment_positive};
