//! Marker-name mapping: a trial recorded with another protocol's names (OpenSim's example TRC
//! names such as `R.ASIS`, underscore styles such as `R_ASIS`) renamed to the names a model or
//! a preset expects (Plug-in Gait style `RASI`).
//!
//! A map file has one `FROM TO` pair per line (separated by whitespace, `=` or `,`); `#` starts
//! a comment. Built-in maps: `builtin:opensim` (OpenSim's Gait2354 example TRC names to Plug-in
//! Gait names) and `builtin:underscore` (any `R_NAME`/`L_NAME` to `RNAME`/`LNAME`, with
//! `R_ASIS` → `RASI`-style four-letter PiG names where they are known).

use crate::Trial;
use std::path::Path;

/// A marker-name map.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MarkerMap {
    /// `(from, to)` pairs in file order.
    pub pairs: Vec<(String, String)>,
    /// `builtin:underscore`: strip the `_` after an `R`/`L` side prefix.
    pub underscore_rule: bool,
    /// Where the map came from (file or built-in name).
    pub source: String,
}

/// OpenSim's Gait2354 example TRC names → Plug-in Gait names (the ones both protocols have).
const OPENSIM: &[(&str, &str)] = &[
    ("R.ASIS", "RASI"),
    ("L.ASIS", "LASI"),
    ("V.Sacral", "SACR"),
    ("R.Heel", "RHEE"),
    ("L.Heel", "LHEE"),
    ("R.Toe.Tip", "RTOE"),
    ("L.Toe.Tip", "LTOE"),
    ("R.Toe.Lat", "RMT5"),
    ("L.Toe.Lat", "LMT5"),
    ("R.Toe.Med", "RMT1"),
    ("L.Toe.Med", "LMT1"),
    ("Sternum", "STRN"),
    ("R.Acromium", "RSHO"),
    ("L.Acromium", "LSHO"),
    ("R.Elbow", "RELB"),
    ("L.Elbow", "LELB"),
    ("R.Wrist.Lat", "RWRB"),
    ("L.Wrist.Lat", "LWRB"),
    ("R.Wrist.Med", "RWRA"),
    ("L.Wrist.Med", "LWRA"),
    ("R.Temple", "RFHD"),
    ("L.Temple", "LFHD"),
];

/// Underscore names whose Plug-in Gait name is not the plain concatenation.
const PIG_SHORT: &[(&str, &str)] = &[
    ("ASIS", "ASI"),
    ("PSIS", "PSI"),
    ("HEEL", "HEE"),
    ("KNEE", "KNE"),
    ("ANKLE", "ANK"),
    ("THIGH", "THI"),
    ("TIBIA", "TIB"),
    ("SHOULDER", "SHO"),
    ("ELBOW", "ELB"),
];

impl MarkerMap {
    /// A built-in map (`opensim`, `underscore`) or a map file.
    pub fn load(spec: &str) -> Result<MarkerMap, String> {
        if let Some(name) = spec.strip_prefix("builtin:") {
            return match name {
                "opensim" => Ok(MarkerMap {
                    pairs: OPENSIM.iter().map(|(a, b)| (a.to_string(), b.to_string())).collect(),
                    underscore_rule: false,
                    source: spec.into(),
                }),
                "underscore" => {
                    Ok(MarkerMap { pairs: Vec::new(), underscore_rule: true, source: spec.into() })
                }
                _ => Err(format!(
                    "unknown built-in marker map {name:?} (hint: builtin:opensim or builtin:underscore)"
                )),
            };
        }
        let path = Path::new(spec);
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("{spec}: cannot read the marker map: {e} (hint: a file of FROM TO lines, or builtin:opensim)"))?;
        Self::parse(&text, spec)
    }

    /// Parses a map file's text; `source` names it in messages.
    pub fn parse(text: &str, source: &str) -> Result<MarkerMap, String> {
        let mut pairs: Vec<(String, String)> = Vec::new();
        for (k, line) in text.lines().enumerate() {
            let line = line.split('#').next().unwrap_or("").trim();
            if line.is_empty() {
                continue;
            }
            let parts: Vec<&str> = line
                .split(|c: char| c.is_whitespace() || c == '=' || c == ',')
                .filter(|s| !s.is_empty())
                .collect();
            let [from, to] = parts.as_slice() else {
                return Err(format!(
                    "{source}:{}: {line:?}: give FROM TO (two marker names)",
                    k + 1
                ));
            };
            if pairs.iter().any(|(f, _)| f == from) {
                return Err(format!("{source}:{}: marker {from} is mapped twice", k + 1));
            }
            pairs.push((from.to_string(), to.to_string()));
        }
        Ok(MarkerMap { pairs, underscore_rule: false, source: source.into() })
    }

    /// The new name of `label`, if the map renames it.
    pub fn rename(&self, label: &str) -> Option<String> {
        if let Some((_, to)) = self.pairs.iter().find(|(f, _)| f == label) {
            return Some(to.clone());
        }
        if self.underscore_rule {
            let (side, rest) = label.split_at_checked(2)?;
            if matches!(side, "R_" | "L_" | "r_" | "l_") && !rest.is_empty() {
                let rest_up = rest.to_ascii_uppercase();
                let short = PIG_SHORT
                    .iter()
                    .find(|(a, _)| *a == rest_up)
                    .map_or(rest_up.as_str(), |(_, b)| b);
                return Some(format!("{}{short}", side[..1].to_ascii_uppercase()));
            }
        }
        None
    }

    /// Renames the trial's markers; returns the `(from, to)` renames done. Errors when two
    /// markers would get the same name.
    pub fn apply(&self, trial: &mut Trial) -> Result<Vec<(String, String)>, String> {
        let mut done = Vec::new();
        let mut labels = trial.markers.labels.clone();
        for l in &mut labels {
            if let Some(to) = self.rename(l) {
                done.push((l.clone(), to.clone()));
                *l = to;
            }
        }
        for (i, l) in labels.iter().enumerate() {
            if labels[..i].contains(l) {
                return Err(format!(
                    "marker map {}: two markers would be called {l} (hint: map only one of them)",
                    self.source
                ));
            }
        }
        trial.markers.labels = labels;
        Ok(done)
    }
}

/// The names in `required` that `trial` lacks.
pub fn missing_markers(trial: &Trial, required: &[&str]) -> Vec<String> {
    required.iter().filter(|r| trial.markers.index_of(r).is_none()).map(|r| r.to_string()).collect()
}

#[cfg(test)]
#[path = "tests/marker_map_unit.rs"]
mod tests;
