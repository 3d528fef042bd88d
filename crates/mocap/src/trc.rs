//! TRC marker files (Motion Analysis / OpenSim, versions 3 and 4), tab-separated:
//!
//! ```text
//! PathFileType  4  (X/Y/Z)  walk.trc
//! DataRate  CameraRate  NumFrames  NumMarkers  Units  OrigDataRate  OrigDataStartFrame  OrigNumFrames
//! 60.00     60.00       151        41          mm     60.00         1                   151
//! Frame#  Time  R.ASIS        L.ASIS  …
//!               X1  Y1  Z1    X2  Y2  Z2  …
//! (blank line)
//! 1       0.000 617.2 1055.3 170.8  …
//! ```
//!
//! A missing marker is an empty field (read as NaN, written back as empty). Coordinates keep the
//! file's unit ([`Trial::point_units`]); convert with [`Trial::to_metres`].

use crate::io::{FormatError, format_f64, parse_f64, read_text};
use crate::trial::{LengthUnit, Markers, Trial};
use std::path::Path;

/// Header values of a TRC file that have no place in [`Trial`], kept for writing it back.
#[derive(Debug, Clone, PartialEq)]
pub struct TrcMeta {
    /// File name written on the first line (informational).
    pub file_name: String,
    /// `CameraRate`, Hz.
    pub camera_rate_hz: f64,
    /// `OrigDataRate`, Hz.
    pub orig_data_rate_hz: f64,
    /// `OrigDataStartFrame`.
    pub orig_data_start_frame: usize,
    /// `OrigNumFrames`.
    pub orig_num_frames: usize,
    /// Time of the first frame, s (the `Time` column; later frames are `start + i / rate`).
    pub start_time_s: f64,
    /// What the reader had to interpret (e.g. unlabelled markers); empty for a clean file.
    pub warnings: Vec<String>,
}

impl TrcMeta {
    /// Header values for writing `trial` to a new file: rates equal to the trial's, start time
    /// `(first_frame − 1) / rate`.
    pub fn for_trial(trial: &Trial, file_name: &str) -> TrcMeta {
        TrcMeta {
            file_name: file_name.to_string(),
            camera_rate_hz: trial.rate_hz,
            orig_data_rate_hz: trial.rate_hz,
            orig_data_start_frame: trial.first_frame.max(1),
            orig_num_frames: trial.markers.n_frames,
            start_time_s: trial.first_frame.saturating_sub(1) as f64 / trial.rate_hz,
            warnings: Vec::new(),
        }
    }
}

/// Reads a TRC file into a [`Trial`] (markers only) and its remaining header values.
pub fn read_trc(path: &Path) -> Result<(Trial, TrcMeta), FormatError> {
    let text = read_text(path)?;
    parse_trc(&text, path)
}

fn unit_of(s: &str) -> Option<LengthUnit> {
    match s.trim().to_ascii_lowercase().as_str() {
        "mm" | "millimeters" | "millimetres" => Some(LengthUnit::Millimetre),
        "m" | "meters" | "metres" => Some(LengthUnit::Metre),
        "cm" | "centimeters" | "centimetres" => Some(LengthUnit::Centimetre),
        _ => None,
    }
}

/// The unit's symbol as TRC files write it.
pub fn unit_symbol(u: LengthUnit) -> &'static str {
    match u {
        LengthUnit::Millimetre => "mm",
        LengthUnit::Metre => "m",
        LengthUnit::Centimetre => "cm",
    }
}

/// Parses TRC text; `path` names the source in errors.
pub fn parse_trc(text: &str, path: &Path) -> Result<(Trial, TrcMeta), FormatError> {
    let err =
        |line: usize, msg: String, hint: &'static str| FormatError::parse(path, line, msg, hint);
    let lines: Vec<&str> = text.lines().map(|l| l.trim_end_matches(['\r', '\n'])).collect();
    let line = |i: usize| lines.get(i).copied().unwrap_or("");
    // Line 1: PathFileType  4  (X/Y/Z)  name
    let l1: Vec<&str> = line(0).split('\t').collect();
    if !l1.first().is_some_and(|f| f.trim().eq_ignore_ascii_case("PathFileType")) {
        return Err(err(
            1,
            "first line does not start with PathFileType".into(),
            "is this a TRC file?",
        ));
    }
    let file_name = l1.get(3).map(|s| s.trim().to_string()).unwrap_or_default();
    // Lines 2–3: header keys and values.
    let keys: Vec<&str> = line(1).split('\t').map(str::trim).collect();
    let vals: Vec<&str> = line(2).split('\t').map(str::trim).collect();
    let get = |k: &str| {
        keys.iter().position(|x| x.eq_ignore_ascii_case(k)).and_then(|i| vals.get(i).copied())
    };
    let num = |k: &str, required: bool| -> Result<Option<f64>, FormatError> {
        match get(k) {
            Some(v) => match parse_f64(v) {
                Some(x) if x.is_finite() && x >= 0.0 => Ok(Some(x)),
                _ => Err(err(
                    3,
                    format!("{k} = {v:?} is not a non-negative number"),
                    "fix the header value",
                )),
            },
            None if required => Err(err(
                2,
                format!("header has no {k}"),
                "TRC line 2 must name DataRate, NumFrames, NumMarkers and Units",
            )),
            None => Ok(None),
        }
    };
    let rate = num("DataRate", true)?.unwrap_or(0.0);
    if rate <= 0.0 {
        return Err(err(3, format!("DataRate = {rate}"), "the frame rate must be positive"));
    }
    let count = |k: &str| -> Result<usize, FormatError> {
        let v = num(k, true)?.unwrap_or(0.0);
        if v.fract() != 0.0 || v > 1e9 {
            return Err(err(3, format!("{k} = {v} is not a whole count"), "fix the header value"));
        }
        Ok(v as usize)
    };
    let n_frames_header = count("NumFrames")?;
    let n_markers = count("NumMarkers")?;
    let units_text = get("Units").unwrap_or("");
    let units = unit_of(units_text).ok_or_else(|| {
        err(3, format!("Units = {units_text:?}"), "TRC units must be mm, cm or m")
    })?;
    // Line 4: Frame#  Time  label  ''  ''  label …
    let l4: Vec<&str> = line(3).split('\t').map(str::trim).collect();
    if !l4.first().is_some_and(|f| f.eq_ignore_ascii_case("Frame#")) {
        return Err(err(
            4,
            "line 4 does not start with Frame#".into(),
            "line 4 of a TRC file holds Frame#, Time and the marker labels",
        ));
    }
    let mut labels: Vec<String> =
        l4.iter().skip(2).filter(|s| !s.is_empty()).map(|s| s.to_string()).collect();
    if labels.len() > n_markers {
        return Err(err(
            4,
            format!("{} marker labels, header says NumMarkers = {n_markers}", labels.len()),
            "make NumMarkers match the labels on line 4",
        ));
    }
    // Motion Analysis (EVa) exports unidentified markers after the labelled ones, without a
    // label and beyond NumMarkers (BTKData Gait.trc: 33 labels, NumMarkers 66, data up to 105
    // markers). Nothing is dropped: the marker count is the largest of NumMarkers, the labels
    // and the widest data line; the unlabelled ones are named `unlabeled_<k>` (k 1-based) and
    // the mismatch is recorded in `TrcMeta::warnings`.
    let mut warnings = Vec::new();
    // A data line may hold such unlabelled markers beyond the header, but not without bound: a
    // line wider than twice the header's count (and 8 more) is damage, not data, and refused
    // naming it (it would size every frame: a 2-million-field line × 150 frames is 2.4 GB).
    let header_markers = labels.len().max(n_markers);
    let widest = 2 * header_markers + 8;
    let mut data_markers = 0usize;
    for (i, l) in lines.iter().enumerate().skip(5) {
        let mut n_fields = 0usize;
        let mut last = None;
        for (k, f) in l.split('\t').enumerate() {
            n_fields = k + 1;
            if !f.trim().is_empty() {
                last = Some(k);
            }
        }
        let m = last.map(|i| (i.saturating_sub(2)) / 3 + 1).unwrap_or(0);
        if m > widest {
            return Err(err(
                i + 1,
                format!(
                    "{n_fields} fields hold {m} markers; the header declares {header_markers} markers (NumMarkers {n_markers}, {} labels)",
                    labels.len()
                ),
                "a data line holds Frame#, Time and X Y Z per marker: the line is damaged, or fix NumMarkers and the labels",
            ));
        }
        data_markers = data_markers.max(m);
    }
    let n_markers_file = n_markers;
    // Bounded by what the file holds: a NumMarkers beyond every label and data field has no
    // content to read (and must not size an allocation).
    let n_markers = labels.len().max(data_markers);
    if n_markers != n_markers_file || labels.len() < n_markers {
        warnings.push(format!(
            "{} labelled markers, NumMarkers = {n_markers_file}, data lines hold up to {data_markers} markers; \
             read {n_markers} markers, the {} unlabelled ones named unlabeled_<k>",
            labels.len(),
            n_markers - labels.len()
        ));
    }
    let labels_in_file = labels.len();
    for k in labels.len()..n_markers {
        labels.push(format!("unlabeled_{}", k + 1));
    }
    // Data: after line 5 (X1 Y1 Z1 …), skipping blank lines.
    let mut xyz = Vec::with_capacity(n_frames_header.min(lines.len()) * 3 * n_markers);
    let mut first_frame: Option<usize> = None;
    let mut start_time = 0.0;
    let mut n_frames = 0usize;
    // data lines shorter than the labelled markers need: (count, first line, its fields)
    let need = 2 + 3 * labels_in_file;
    let mut short: (usize, usize, usize) = (0, 0, 0);
    for (i, raw) in lines.iter().enumerate().skip(5) {
        let ln = i + 1;
        if raw.trim().is_empty() {
            continue;
        }
        let fields: Vec<&str> = raw.split('\t').collect();
        // one field short is OpenSim's writer dropping a trailing empty field (a gap anyway)
        if fields.len() + 1 < need {
            if short.0 == 0 {
                short = (0, ln, fields.len());
            }
            short.0 += 1;
        }
        let frame_field = fields.first().map(|f| f.trim()).unwrap_or("");
        let frame =
            parse_f64(frame_field).filter(|f| f.is_finite() && *f >= 0.0 && f.fract() == 0.0);
        let Some(frame) = frame else {
            return Err(err(
                ln,
                format!("Frame# {frame_field:?} is not a frame number"),
                "the first field of a data line is the frame number",
            ));
        };
        let time_field = fields.get(1).map(|f| f.trim()).unwrap_or("");
        let Some(time) = parse_f64(time_field).filter(|t| t.is_finite()) else {
            return Err(err(
                ln,
                format!("Time {time_field:?} is not a number"),
                "the second field of a data line is the time in s",
            ));
        };
        if first_frame.is_none() {
            first_frame = Some(frame as usize);
            start_time = time;
        }
        for k in 0..3 * n_markers {
            let f = fields.get(2 + k).map(|f| f.trim()).unwrap_or("");
            if f.is_empty() {
                xyz.push(f64::NAN);
            } else {
                match parse_f64(f) {
                    Some(v) => xyz.push(v),
                    None => {
                        let m = labels.get(k / 3).map(String::as_str).unwrap_or("?");
                        let axis = ["X", "Y", "Z"][k % 3];
                        return Err(err(
                            ln,
                            format!("{axis} of marker {m} is {f:?}, not a number"),
                            "coordinates must be numbers or empty for a gap",
                        ));
                    }
                }
            }
        }
        n_frames += 1;
    }
    if short.0 > 0 {
        warnings.push(format!(
            "{} data line(s) have fewer fields than the {need} (Frame#, Time, X Y Z × {labels_in_file} markers) the labels need, the first on line {} with {} fields; the missing coordinates are read as gaps",
            short.0, short.1, short.2
        ));
    }
    if n_frames != n_frames_header {
        return Err(err(
            lines.len(),
            format!("{n_frames} frames of data, header says NumFrames = {n_frames_header}"),
            "the file may be truncated; fix NumFrames if the data are complete",
        ));
    }
    let orig_rate = num("OrigDataRate", false)?.unwrap_or(rate);
    let meta = TrcMeta {
        file_name,
        camera_rate_hz: num("CameraRate", false)?.unwrap_or(rate),
        orig_data_rate_hz: orig_rate,
        orig_data_start_frame: num("OrigDataStartFrame", false)?.map(|v| v as usize).unwrap_or(1),
        orig_num_frames: num("OrigNumFrames", false)?.map(|v| v as usize).unwrap_or(n_frames),
        start_time_s: start_time,
        warnings,
    };
    let trial = Trial {
        rate_hz: rate,
        first_frame: first_frame.unwrap_or(1),
        point_units: units,
        markers: Markers { labels, xyz, residuals: Vec::new(), n_frames },
        analogs: None,
        force_plates: Vec::new(),
        events: Vec::new(),
        subject: Vec::new(),
    };
    Ok((trial, meta))
}

/// Writes the markers of `trial` as TRC version 4 text (OpenSim's layout, tab-separated, a blank
/// line before the data). Frame numbers count from `trial.first_frame`; the time of frame `i` is
/// `meta.start_time_s + i / rate`. NaN coordinates are written as empty fields; values in their
/// shortest exact form. Errors when the marker array is inconsistent or a label has a tab or
/// newline.
pub fn write_trc(trial: &Trial, meta: &TrcMeta) -> Result<String, FormatError> {
    let m = &trial.markers;
    let invalid = |message: String| FormatError::Invalid {
        what: format!("TRC {:?}", meta.file_name),
        message,
    };
    if m.xyz.len() != m.n_frames * m.labels.len() * 3 {
        return Err(invalid(format!(
            "{} coordinates for {} frames × {} markers × 3",
            m.xyz.len(),
            m.n_frames,
            m.labels.len()
        )));
    }
    if let Some(l) = m.labels.iter().find(|l| l.is_empty() || l.contains(['\t', '\n', '\r'])) {
        return Err(invalid(format!("marker label {l:?} is empty or has a tab or newline")));
    }
    if !(trial.rate_hz.is_finite() && trial.rate_hz > 0.0) {
        return Err(invalid(format!("frame rate {} Hz", trial.rate_hz)));
    }
    let nm = m.labels.len();
    let mut out = String::with_capacity(256 + m.n_frames * (16 + nm * 30));
    let num = |v: f64, out: &mut String| format_f64(v, out);
    out.push_str(&format!(
        "PathFileType\t4\t(X/Y/Z)\t{}\n",
        meta.file_name.replace(['\t', '\n', '\r'], " ")
    ));
    out.push_str("DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n");
    for v in [trial.rate_hz, meta.camera_rate_hz] {
        num(v, &mut out);
        out.push('\t');
    }
    out.push_str(&format!("{}\t{}\t{}\t", m.n_frames, nm, unit_symbol(trial.point_units)));
    num(meta.orig_data_rate_hz, &mut out);
    out.push_str(&format!("\t{}\t{}\n", meta.orig_data_start_frame, meta.orig_num_frames));
    out.push_str("Frame#\tTime");
    for l in &m.labels {
        out.push('\t');
        out.push_str(l);
        out.push_str("\t\t");
    }
    out.push_str("\n\t");
    for k in 1..=nm {
        out.push_str(&format!("\tX{k}\tY{k}\tZ{k}"));
    }
    out.push_str("\n\n");
    for f in 0..m.n_frames {
        out.push_str(&(trial.first_frame + f).to_string());
        out.push('\t');
        num(meta.start_time_s + f as f64 / trial.rate_hz, &mut out);
        let row = m.xyz.get(f * nm * 3..(f + 1) * nm * 3).unwrap_or(&[]);
        for &v in row {
            out.push('\t');
            if !v.is_nan() {
                num(v, &mut out);
            }
        }
        // OpenSim's TRC reader drops a trailing empty field; one more tab keeps the count right
        // when the last coordinate is a gap.
        if row.last().is_some_and(|v| v.is_nan()) {
            out.push('\t');
        }
        out.push('\n');
    }
    Ok(out)
}
