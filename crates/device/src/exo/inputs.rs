//! The study's small input files: gait events (CSV) and the device description (TOML).
//!
//! Events CSV: a header `time,side,event`, then one row per event: time [s], side `r`/`l`
//! (or `right`/`left`), event `heel_strike` (or `foot_strike`, `HS`) / `toe_off` (or
//! `foot_off`, `TO`).
//!
//! Device TOML (`exo.toml`): the exoskeleton's leg segments, added to the human ones at their
//! centres of mass, as fractions of the human segments' mass and inertia and/or explicit values
//! (which win), and the rest angles of seed 000's Table 1 springs:
//! ```toml
//! [fractions]          # of the human segment's mass and inertia
//! foot = 0.3
//! shank = 0.3
//! thigh = 0.3
//! hat = 0.0
//! [thigh]              # explicit: mass [kg], inertia about the centre of mass [kg m²]
//! mass = 2.5
//! inertia = 0.04
//! [springs]            # Table 1 rest angles [deg], OpenSim signs
//! hip_deg = 0.0
//! knee_deg = 0.0
//! ankle_deg = 0.0
//! ```

use super::model::SegmentInertia;
use super::phases::{GaitEvent, Side};
use crate::DeviceError;
use serde::Deserialize;

/// Parses an events CSV; `source` names the file in messages.
pub fn parse_events(text: &str, source: &str) -> Result<Vec<GaitEvent>, DeviceError> {
    let bad = |line: usize, m: String| DeviceError::InvalidInput {
        what: format!("{source}:{line}: {m}"),
        hint: "an events file is CSV: time,side,event with side r|l and event heel_strike|toe_off"
            .into(),
    };
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
    let Some((_, header)) = lines.next() else { return Err(bad(1, "the file is empty".into())) };
    let cols: Vec<String> = header.split(',').map(|c| c.trim().to_ascii_lowercase()).collect();
    let idx = |n: &str| {
        cols.iter().position(|c| c == n).ok_or_else(|| bad(1, format!("no column `{n}`")))
    };
    let (it, is, ie) = (idx("time")?, idx("side")?, idx("event")?);
    let mut out = Vec::new();
    for (ln, line) in lines {
        let f: Vec<&str> = line.split(',').map(str::trim).collect();
        let get = |i: usize, n: &str| {
            f.get(i).copied().ok_or_else(|| bad(ln + 1, format!("column `{n}` is missing")))
        };
        let time = get(it, "time")?
            .parse::<f64>()
            .ok()
            .filter(|t| t.is_finite())
            .ok_or_else(|| bad(ln + 1, "column `time` is not a number".into()))?;
        let side = match get(is, "side")?.to_ascii_lowercase().as_str() {
            "r" | "right" => Side::Right,
            "l" | "left" => Side::Left,
            o => return Err(bad(ln + 1, format!("column `side`: `{o}` is not r or l"))),
        };
        let heel_strike = match get(ie, "event")?.to_ascii_lowercase().as_str() {
            "heel_strike" | "foot_strike" | "hs" | "fs" => true,
            "toe_off" | "foot_off" | "to" | "fo" => false,
            o => {
                return Err(bad(
                    ln + 1,
                    format!("column `event`: `{o}` is not heel_strike or toe_off"),
                ));
            }
        };
        out.push(GaitEvent { time, side, heel_strike });
    }
    if out.is_empty() {
        return Err(bad(1, "no events".into()));
    }
    Ok(out)
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct Fractions {
    #[serde(default)]
    foot: f64,
    #[serde(default)]
    shank: f64,
    #[serde(default)]
    thigh: f64,
    #[serde(default)]
    hat: f64,
}

#[derive(Deserialize, Clone, Copy)]
#[serde(deny_unknown_fields)]
struct Explicit {
    mass: f64,
    #[serde(default)]
    inertia: f64,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct Springs {
    #[serde(default)]
    hip_deg: f64,
    #[serde(default)]
    knee_deg: f64,
    #[serde(default)]
    ankle_deg: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct DeviceToml {
    #[serde(default)]
    fractions: Option<Fractions>,
    foot: Option<Explicit>,
    shank: Option<Explicit>,
    thigh: Option<Explicit>,
    hat: Option<Explicit>,
    #[serde(default)]
    springs: Option<Springs>,
}

/// A device description.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct DeviceFile {
    /// Fractions of the human foot, shank, thigh, HAT.
    pub fractions: [f64; 4],
    /// Explicit segments (override the fractions).
    pub explicit: [Option<SegmentInertia>; 4],
    /// Table 1 rest angles, hip, knee, ankle [rad], OpenSim signs.
    pub rest_angles: [f64; 3],
}

/// Parses a device TOML; `source` names the file in messages.
pub fn parse_device(text: &str, source: &str) -> Result<DeviceFile, DeviceError> {
    let d: DeviceToml = toml::from_str(text).map_err(|e| DeviceError::InvalidInput {
        what: format!("{source}: {}", e.message()),
        hint: "see `exodyn exo --help` and docs/file-formats.md for the device file".into(),
    })?;
    let f = d.fractions.unwrap_or_default();
    let fractions = [f.foot, f.shank, f.thigh, f.hat];
    let mut explicit = [None; 4];
    for (k, (name, e)) in [("foot", d.foot), ("shank", d.shank), ("thigh", d.thigh), ("hat", d.hat)]
        .into_iter()
        .enumerate()
    {
        if let Some(e) = e {
            if !(e.mass >= 0.0 && e.mass.is_finite() && e.inertia >= 0.0 && e.inertia.is_finite()) {
                return Err(DeviceError::InvalidInput {
                    what: format!("{source}: [{name}] mass and inertia must be finite and >= 0"),
                    hint: "mass in kg, inertia in kg m²".into(),
                });
            }
            explicit[k] = Some(SegmentInertia { mass: e.mass, inertia: e.inertia });
        }
    }
    if fractions.iter().any(|x| !(x.is_finite() && *x >= 0.0)) {
        return Err(DeviceError::InvalidInput {
            what: format!("{source}: [fractions] must be finite and >= 0"),
            hint: "e.g. thigh = 0.3 for 30 % of the human thigh".into(),
        });
    }
    let s = d.springs.unwrap_or_default();
    Ok(DeviceFile {
        fractions,
        explicit,
        rest_angles: [s.hip_deg.to_radians(), s.knee_deg.to_radians(), s.ankle_deg.to_radians()],
    })
}
