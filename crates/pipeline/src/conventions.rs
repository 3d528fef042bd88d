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

/// From a moment along the coordinate to the clinical (Plug-in Gait) sign: `−1` for
/// flexion/dorsiflexion (extensor and plantarflexor positive), adduction/varus (abductor and
/// valgus positive) and rotation (external rotator positive), `+1` for ankle inversion
/// (invertor positive). Checked against the moments Plug-in Gait stored in BTK's
/// PiG_Motion3_FF.c3d (tests/cgm1.rs: every component correlates with its sign).
pub fn clinical_sign(variable: &str) -> f64 {
    let v = variable.to_ascii_lowercase();
    if v.contains("inversion") { 1.0 } else { -1.0 }
}

/// What the clinical convention's positive direction is called for `variable`, for axis
/// labels ("plantarflexor +").
pub fn positive_label(variable: &str, convention: MomentConvention) -> &'static str {
    let v = variable.to_ascii_lowercase();
    let clinical = convention == MomentConvention::Clinical;
    let pick = |c: &'static str, o: &'static str| if clinical { c } else { o };
    if v.starts_with("ankle") && v.contains("dorsiflexion") {
        pick("plantarflexor +", "dorsiflexor +")
    } else if v.contains("flexion") {
        pick("extensor +", "flexor +")
    } else if v.contains("adduction") || v.contains("varus") {
        pick("abductor +", "adductor +")
    } else if v.contains("inversion") {
        "invertor +"
    } else if v.contains("rotation") {
        pick("external rotator +", "internal rotator +")
    } else {
        ""
    }
}
