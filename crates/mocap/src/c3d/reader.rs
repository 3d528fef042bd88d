//! C3D reader: header, parameter section, 3-D point and analog data → [`Trial`].
//!
//! The whole file is read into memory once; the data section is decoded in one pass into
//! preallocated arrays (no allocation per frame or value). Every size taken from the header
//! or the parameters is checked against the file length before anything is allocated.

use super::bytes::Processor;
use super::error::C3dError;
use super::params::{Parameters, clean_string, parse_parameters};
use crate::trial::{Analogs, Event, ForcePlate, LengthUnit, Markers, Trial};
use std::path::Path;

/// Fields of the 512-byte C3D header block.
#[derive(Debug, Clone, PartialEq)]
pub struct Header {
    /// 1-based block number of the parameter section.
    pub parameter_block: u16,
    /// Number of 3-D points per frame.
    pub points: u16,
    /// Analog values per 3-D frame (channels × samples per frame).
    pub analog_values_per_frame: u16,
    /// First frame number (1-based).
    pub first_frame: u16,
    /// Last frame number.
    pub last_frame: u16,
    /// Maximum interpolation gap, frames.
    pub max_gap: u16,
    /// Scale factor; negative means the data are stored as reals.
    pub scale: f32,
    /// 1-based block number of the data section.
    pub data_block: u16,
    /// Analog samples per 3-D frame, per channel.
    pub analog_samples_per_frame: u16,
    /// 3-D frame rate, Hz.
    pub frame_rate: f32,
    /// Events stored in the header: (label, time in s, displayed).
    pub events: Vec<(String, f32, bool)>,
}

/// Everything read from a C3D file.
#[derive(Debug, Clone, PartialEq)]
pub struct C3dFile {
    /// The trial in the file's units (see [`Trial::point_units`]).
    pub trial: Trial,
    /// All parameter groups, as stored.
    pub parameters: Parameters,
    /// The header block.
    pub header: Header,
    /// Processor type (byte order and float format).
    pub processor: Processor,
    /// True when 3-D and analog data are stored as reals (negative scale).
    pub float_data: bool,
    /// Camera masks per frame and marker, `[frame * n_markers + marker]` (bit k = camera k+1
    /// saw the point); 0 where the point is invalid.
    pub camera_masks: Vec<u8>,
    /// Things the reader had to assume or repair, in plain words (e.g. "POINT:UNITS missing;
    /// assumed mm").
    pub warnings: Vec<String>,
}

/// Reads a C3D file from disk.
pub fn read_c3d(path: &Path) -> Result<C3dFile, C3dError> {
    let bytes =
        std::fs::read(path).map_err(|error| C3dError::Io { path: path.to_path_buf(), error })?;
    read_c3d_bytes(&bytes).map_err(|e| e.in_file(path))
}

fn truncated(what: &str, offset: usize, n: usize, len: usize) -> C3dError {
    C3dError::Truncated { what: what.to_string(), offset, end: offset.saturating_add(n), len }
}

/// Reads a C3D file held in memory.
pub fn read_c3d_bytes(bytes: &[u8]) -> Result<C3dFile, C3dError> {
    let len = bytes.len();
    if len < 512 {
        return Err(truncated("the header block", 0, 512, len));
    }
    let mut warnings = Vec::new();
    let parameter_block = u16::from(bytes[0]); // ok: len ≥ 512
    if parameter_block == 0 {
        return Err(C3dError::Header {
            field: "parameter block pointer",
            offset: 0,
            value: "0".into(),
            reason: "blocks count from 1; this is not a C3D file or its first byte is damaged"
                .into(),
        });
    }
    let key = bytes[1]; // ok: len ≥ 512
    if key != 0x50 {
        warnings.push(format!("header key byte is 0x{key:02x}, not 0x50; read anyway"));
    }
    let pstart = (usize::from(parameter_block) - 1) * 512;
    let phead = bytes.get(pstart..pstart + 4).ok_or_else(|| C3dError::Header {
        field: "parameter block pointer",
        offset: 0,
        value: parameter_block.to_string(),
        reason: format!(
            "points to byte {pstart}, past the end of the file ({len} bytes); the file is \
             truncated or not a C3D file"
        ),
    })?;
    let code = phead[3]; // ok: phead has 4 bytes
    let processor = Processor::from_code(code).ok_or_else(|| C3dError::Header {
        field: "processor type",
        offset: pstart + 3,
        value: code.to_string(),
        reason: "expected 84 (Intel), 85 (DEC) or 86 (SGI/MIPS); the parameter block pointer \
                 is wrong or the file is not a C3D file"
            .into(),
    })?;
    let nblocks = usize::from(phead[2]); // ok: 4 bytes
    let header = parse_header(bytes, processor, parameter_block);
    let declared_end = pstart + nblocks.max(1) * 512;
    let parameters = parse_parameters(bytes, pstart, declared_end, processor, &mut warnings)?;
    let (trial, camera_masks, float_data) =
        decode_trial(bytes, &header, &parameters, processor, &mut warnings)?;
    Ok(C3dFile { trial, parameters, header, processor, float_data, camera_masks, warnings })
}

fn parse_header(b: &[u8], p: Processor, parameter_block: u16) -> Header {
    // Callers checked b.len() ≥ 512; every index below is < 512.
    let w = |at: usize| p.u16([b[at], b[at + 1]]); // ok: at + 1 < 512
    let f = |at: usize| p.f32([b[at], b[at + 1], b[at + 2], b[at + 3]]); // ok: at + 3 < 512
    let mut events = Vec::new();
    // Words 151 (count), 153–188 (times), 189–197 (display flags), 199–234 (labels).
    let n_events = usize::from(w(300)).min(18);
    for i in 0..n_events {
        let time = f(304 + 4 * i);
        let shown = b[376 + i] == 0; // ok: < 394; spec: 0 = on, 1 = off
        let label = clean_string(&b[396 + 4 * i..400 + 4 * i]); // ok: < 468
        events.push((label, time, shown));
    }
    Header {
        parameter_block,
        points: w(2),
        analog_values_per_frame: w(4),
        first_frame: w(6),
        last_frame: w(8),
        max_gap: w(10),
        scale: f(12),
        data_block: w(16),
        analog_samples_per_frame: w(18),
        frame_rate: f(20),
        events,
    }
}

/// Length unit from a POINT:UNITS string.
fn length_unit(s: &str) -> Option<LengthUnit> {
    match s.trim().to_ascii_lowercase().as_str() {
        "mm" | "millimeter" | "millimeters" | "millimetre" | "millimetres" => {
            Some(LengthUnit::Millimetre)
        }
        "m" | "meter" | "meters" | "metre" | "metres" => Some(LengthUnit::Metre),
        "cm" | "centimeter" | "centimeters" | "centimetre" | "centimetres" => {
            Some(LengthUnit::Centimetre)
        }
        _ => None,
    }
}

fn finite(name: &str, v: f64) -> Result<f64, C3dError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(C3dError::Value {
            name: name.to_string(),
            value: v.to_string(),
            reason: "not a finite number; the parameter section is corrupt".into(),
        })
    }
}

fn decode_trial(
    bytes: &[u8],
    h: &Header,
    params: &Parameters,
    p: Processor,
    warnings: &mut Vec<String>,
) -> Result<(Trial, Vec<u8>, bool), C3dError> {
    let len = bytes.len();
    // --- layout: points, analog values per frame, storage format ---
    let n_points = usize::from(h.points);
    if let Some(used) = params.get("POINT", "USED").and_then(|q| q.u16s().first().copied())
        && used as usize != n_points
    {
        warnings.push(format!(
            "POINT:USED is {used} but the header says {n_points} points per frame; the \
                 header defines the data layout and is used"
        ));
    }
    let scale_param = params.get("POINT", "SCALE").and_then(|q| q.float());
    let header_scale = f64::from(h.scale);
    let scale = match scale_param {
        Some(s) if s.is_finite() && s != 0.0 => {
            if (s < 0.0) != (header_scale < 0.0) && header_scale.is_finite() && header_scale != 0.0
            {
                warnings.push(format!(
                    "POINT:SCALE ({s}) and the header scale ({header_scale}) disagree on the \
                     storage format; the header's is used for the data"
                ));
            }
            s
        }
        _ => finite("header scale factor", header_scale)?,
    };
    // The header decides integer vs real storage (its scale is what writers set for the data).
    let float_data = if header_scale.is_finite() && header_scale != 0.0 {
        header_scale < 0.0
    } else {
        scale < 0.0
    };
    let point_scale = scale.abs();
    let word = if float_data { 4 } else { 2 };
    let analog_per_frame = usize::from(h.analog_values_per_frame);
    let mut samples_per_frame = usize::from(h.analog_samples_per_frame);
    let mut n_channels = 0usize;
    if analog_per_frame > 0 {
        if samples_per_frame == 0 {
            return Err(C3dError::Header {
                field: "analog samples per frame",
                offset: 18,
                value: "0".into(),
                reason: format!(
                    "the header stores {analog_per_frame} analog values per frame, so this \
                     must be at least 1"
                ),
            });
        }
        if analog_per_frame % samples_per_frame != 0 {
            return Err(C3dError::Header {
                field: "analog samples per frame",
                offset: 18,
                value: samples_per_frame.to_string(),
                reason: format!(
                    "does not divide the {analog_per_frame} analog values per frame (byte 4)"
                ),
            });
        }
        n_channels = analog_per_frame / samples_per_frame;
        if let Some(used) = params.get("ANALOG", "USED").and_then(|q| q.u16s().first().copied())
            && used as usize != n_channels
        {
            warnings.push(format!(
                "ANALOG:USED is {used} but the header implies {n_channels} channels; the \
                     header defines the data layout and is used"
            ));
        }
    } else {
        samples_per_frame = samples_per_frame.max(1);
    }
    let frame_words = n_points * 4 + analog_per_frame;
    let frame_bytes = frame_words * word;

    // --- data start and frame count ---
    let data_block = usize::from(h.data_block);
    if let Some(ds) = params.get("POINT", "DATA_START").and_then(|q| q.u16s().first().copied())
        && ds as usize != data_block
    {
        warnings.push(format!(
            "POINT:DATA_START is {ds} but the header says block {data_block}; the header is used"
        ));
    }
    if data_block == 0 {
        return Err(C3dError::Header {
            field: "data block pointer",
            offset: 16,
            value: "0".into(),
            reason: "blocks count from 1; the header is damaged".into(),
        });
    }
    let data_start = (data_block - 1) * 512;
    if data_start <= (usize::from(h.parameter_block) - 1) * 512 && frame_bytes > 0 {
        return Err(C3dError::Header {
            field: "data block pointer",
            offset: 16,
            value: data_block.to_string(),
            reason: format!(
                "the data section would start at or before the parameter section (block {})",
                h.parameter_block
            ),
        });
    }
    let first = usize::from(h.first_frame);
    let last = usize::from(h.last_frame);
    let mut n_frames = if last >= first { last - first + 1 } else { 0 };
    if last < first {
        warnings.push(format!("header last frame {last} is before first frame {first}; 0 frames"));
    }
    // Long trials: the header's 16-bit last frame saturates; TRIAL:ACTUAL_END_FIELD holds it.
    if h.last_frame == u16::MAX
        && let (Some(s), Some(e)) =
            (params.get("TRIAL", "ACTUAL_START_FIELD"), params.get("TRIAL", "ACTUAL_END_FIELD"))
    {
        let join = |v: Vec<u32>| match v.as_slice() {
            [lo, hi, ..] => Some(*lo as usize | ((*hi as usize) << 16)),
            [lo] => Some(*lo as usize),
            [] => None,
        };
        if let (Some(s), Some(e)) = (join(s.u16s()), join(e.u16s()))
            && e >= s
        {
            n_frames = e - s + 1;
            warnings.push(format!(
                "header last frame is 65535; frame count {n_frames} taken from TRIAL:ACTUAL_*_FIELD"
            ));
        }
    }
    let available = len.saturating_sub(data_start);
    if frame_bytes > 0 {
        let need = n_frames.saturating_mul(frame_bytes);
        if need > available {
            let whole = available / frame_bytes;
            return Err(C3dError::Truncated {
                what: format!(
                    "the data section ({n_frames} frames of {frame_bytes} bytes; only {whole} \
                     whole frames are present)"
                ),
                offset: data_start,
                end: data_start.saturating_add(need),
                len,
            });
        }
    } else {
        n_frames = if n_points == 0 && analog_per_frame == 0 { n_frames } else { 0 };
    }

    // Points with neither data nor labels: nothing in the file backs the count, and every
    // per-point step after the reader would work on it (65 316 points: 72 s in `compare`).
    if n_frames == 0 && n_points > 0 {
        let named = params.strings_continued("POINT", "LABELS").len();
        if n_points > named {
            return Err(C3dError::Header {
                field: "point count",
                offset: 2,
                value: n_points.to_string(),
                reason: format!(
                    "{n_points} points per frame, but the file has 0 frames of data and {named} POINT:LABELS: nothing in it backs that count; the header is damaged"
                ),
            });
        }
    }

    // --- rates ---
    let rate_param = params.get("POINT", "RATE").and_then(|q| q.float());
    let rate_hz = match rate_param {
        Some(r) if r.is_finite() && r > 0.0 => r,
        _ => {
            let r = f64::from(h.frame_rate);
            if !(r.is_finite() && r > 0.0) {
                return Err(C3dError::Header {
                    field: "frame rate",
                    offset: 20,
                    value: r.to_string(),
                    reason: "must be a positive number (POINT:RATE is missing too)".into(),
                });
            }
            r
        }
    };

    // --- labels and units ---
    let mut labels = params.strings_continued("POINT", "LABELS");
    if labels.len() < n_points {
        warnings.push(format!(
            "POINT:LABELS has {} labels for {n_points} points; the others are named by number",
            labels.len()
        ));
        for i in labels.len()..n_points {
            labels.push(format!("point{}", i + 1));
        }
    }
    labels.truncate(n_points);
    let units_str = params.get("POINT", "UNITS").and_then(|q| q.strings().into_iter().next());

    // --- 3-D and analog data, one pass ---
    let analog_offsets: Vec<f64>;
    let analog_scales: Vec<f64>;
    let gen_scale: f64;
    let unsigned = params
        .get("ANALOG", "FORMAT")
        .and_then(|q| q.strings().into_iter().next())
        .is_some_and(|s| s.trim().eq_ignore_ascii_case("UNSIGNED"));
    if n_channels > 0 {
        let mut sc = params.floats_continued("ANALOG", "SCALE");
        let mut off: Vec<f64> = if unsigned {
            // Offsets of unsigned data are stored as 16-bit unsigned values.
            let mut v: Vec<f64> = Vec::new();
            if let Some(q) = params.get("ANALOG", "OFFSET") {
                v.extend(q.u16s().into_iter().map(f64::from));
            }
            for k in 2.. {
                match params.get("ANALOG", &format!("OFFSET{k}")) {
                    Some(q) => v.extend(q.u16s().into_iter().map(f64::from)),
                    None => break,
                }
            }
            v
        } else {
            params.floats_continued("ANALOG", "OFFSET")
        };
        if sc.len() < n_channels {
            warnings.push(format!(
                "ANALOG:SCALE has {} values for {n_channels} channels; scale 1 assumed for the rest",
                sc.len()
            ));
            sc.resize(n_channels, 1.0);
        }
        if off.len() < n_channels {
            warnings.push(format!(
                "ANALOG:OFFSET has {} values for {n_channels} channels; offset 0 assumed for the rest",
                off.len()
            ));
            off.resize(n_channels, 0.0);
        }
        sc.truncate(n_channels);
        off.truncate(n_channels);
        for (i, (&s, &o)) in sc.iter().zip(&off).enumerate() {
            finite(&format!("ANALOG:SCALE[{}]", i + 1), s)?;
            finite(&format!("ANALOG:OFFSET[{}]", i + 1), o)?;
        }
        gen_scale = match params.get("ANALOG", "GEN_SCALE").and_then(|q| q.float()) {
            Some(g) => finite("ANALOG:GEN_SCALE", g)?,
            None => {
                warnings.push("ANALOG:GEN_SCALE missing; 1 assumed".into());
                1.0
            }
        };
        analog_scales = sc;
        analog_offsets = off;
    } else {
        analog_scales = Vec::new();
        analog_offsets = Vec::new();
        gen_scale = 1.0;
    }
    // Fold the scales: value = (raw − offset) · scale · gen_scale.
    let factors: Vec<f64> = analog_scales.iter().map(|s| s * gen_scale).collect();

    let mut xyz = vec![f64::NAN; n_frames * n_points * 3];
    let mut residuals = vec![-1.0f64; n_frames * n_points];
    let mut masks = vec![0u8; n_frames * n_points];
    let n_samples = n_frames * samples_per_frame;
    let mut analog = vec![0.0f64; n_samples * n_channels];
    let mut non_finite = 0usize;
    let data = bytes.get(data_start..data_start + n_frames * frame_bytes).unwrap_or(&[]); // ok: bounded above
    for (f, frame) in data.chunks_exact(frame_bytes.max(1)).enumerate() {
        let (pts, ana) = frame.split_at(n_points * 4 * word);
        let xyz_f = &mut xyz[f * n_points * 3..(f + 1) * n_points * 3]; // ok: sized n_frames·n_points·3
        let res_f = &mut residuals[f * n_points..(f + 1) * n_points]; // ok: sized n_frames·n_points
        let mask_f = &mut masks[f * n_points..(f + 1) * n_points]; // ok: same size
        let ana_f = &mut analog
            [f * samples_per_frame * n_channels..(f + 1) * samples_per_frame * n_channels]; // ok: sized n_samples·n_channels
        let frame_offset = data_start + f * frame_bytes;
        if float_data {
            decode_points_f32(pts, p, xyz_f, res_f, mask_f, point_scale, &mut non_finite);
            decode_analog_f32(
                ana,
                p,
                ana_f,
                &analog_offsets,
                &factors,
                frame_offset + pts.len(),
                first + f,
            )?;
        } else {
            decode_points_i16(pts, p, xyz_f, res_f, mask_f, point_scale);
            decode_analog_i16(ana, p, ana_f, &analog_offsets, &factors, unsigned);
        }
    }

    if non_finite > 0 {
        warnings.push(format!(
            "{non_finite} marker samples are stored as NaN or infinite with a valid residual; \
             read as gaps"
        ));
    }
    let point_units = match units_str.as_deref().map(length_unit) {
        Some(Some(u)) => u,
        other => {
            // Guess from the data: lab coordinates in metres rarely exceed 20.
            let max = xyz.iter().filter(|v| v.is_finite()).fold(0.0f64, |a, v| a.max(v.abs()));
            let guess =
                if max > 0.0 && max < 20.0 { LengthUnit::Metre } else { LengthUnit::Millimetre };
            let what = match other {
                Some(None) => {
                    format!("POINT:UNITS is {:?}, not a length unit", units_str.unwrap_or_default())
                }
                _ => "POINT:UNITS missing".to_string(),
            };
            if n_points > 0 {
                warnings.push(format!(
                    "{what}; assumed {} (largest coordinate {max:.3})",
                    guess.symbol()
                ));
            }
            guess
        }
    };

    let analogs = if n_channels > 0 {
        let mut alabels = params.strings_continued("ANALOG", "LABELS");
        if alabels.len() < n_channels {
            warnings.push(format!(
                "ANALOG:LABELS has {} labels for {n_channels} channels; the others are named by number",
                alabels.len()
            ));
            for i in alabels.len()..n_channels {
                alabels.push(format!("analog{}", i + 1));
            }
        }
        alabels.truncate(n_channels);
        let mut units = params.strings_continued("ANALOG", "UNITS");
        units.resize(n_channels, String::new());
        let arate = match params.get("ANALOG", "RATE").and_then(|q| q.float()) {
            Some(r) if r.is_finite() && r > 0.0 => r,
            _ => {
                let r = rate_hz * samples_per_frame as f64;
                warnings.push(format!(
                    "ANALOG:RATE missing or not positive; {r} Hz assumed (point rate × {samples_per_frame} samples per frame)"
                ));
                r
            }
        };
        let expect = rate_hz * samples_per_frame as f64;
        if (arate - expect).abs() > 1e-6 * expect.max(1.0) {
            warnings.push(format!(
                "ANALOG:RATE is {arate} Hz but the data hold {samples_per_frame} samples per \
                 frame at {rate_hz} Hz ({expect} Hz)"
            ));
        }
        Some(Analogs { labels: alabels, units, rate_hz: arate, values: analog, n_samples })
    } else {
        None
    };

    let force_plates = read_force_plates(params, n_channels, warnings)?;
    let events = read_events(params, h, warnings);
    let subject = read_subject(params);

    let trial = Trial {
        rate_hz,
        first_frame: first,
        point_units,
        markers: Markers { labels, xyz, residuals, n_frames },
        analogs,
        force_plates,
        events,
        subject,
    };
    Ok((trial, masks, float_data))
}

/// Integer points: X, Y, Z as i16 × scale; the fourth word holds the camera mask (high byte)
/// and the residual (low byte, × scale); a negative fourth word marks an invalid point.
fn decode_points_i16(
    pts: &[u8],
    p: Processor,
    xyz: &mut [f64],
    res: &mut [f64],
    mask: &mut [u8],
    scale: f64,
) {
    for (m, c) in pts.chunks_exact(8).enumerate() {
        let w = |k: usize| p.i16([c[2 * k], c[2 * k + 1]]); // ok: chunk of 8
        let fourth = w(3);
        if fourth < 0 {
            continue; // stays NaN, residual −1
        }
        let o = m * 3;
        xyz[o] = f64::from(w(0)) * scale; // ok: xyz sized 3 per point
        xyz[o + 1] = f64::from(w(1)) * scale; // ok
        xyz[o + 2] = f64::from(w(2)) * scale; // ok
        res[m] = f64::from(fourth & 0xff) * scale; // ok: res sized 1 per point
        mask[m] = ((fourth >> 8) & 0x7f) as u8; // ok: mask sized 1 per point
    }
}

fn decode_points_f32(
    pts: &[u8],
    p: Processor,
    xyz: &mut [f64],
    res: &mut [f64],
    mask: &mut [u8],
    scale: f64,
    non_finite: &mut usize,
) {
    for (m, c) in pts.chunks_exact(16).enumerate() {
        let w = |k: usize| p.f32([c[4 * k], c[4 * k + 1], c[4 * k + 2], c[4 * k + 3]]); // ok: chunk of 16
        let fourth = w(3);
        if fourth.is_nan() || fourth < 0.0 {
            // Negative (−1) = invalid point. A NaN fourth word cannot hold a mask; treat it as
            // invalid too (the coordinates are not used).
            continue;
        }
        let (x, y, z) = (w(0), w(1), w(2));
        if !(x.is_finite() && y.is_finite() && z.is_finite()) {
            // Some writers (Vicon Nexus) store gaps as NaN with a valid residual word.
            *non_finite += 1;
            continue;
        }
        let o = m * 3;
        xyz[o] = f64::from(x); // ok: xyz sized 3 per point
        xyz[o + 1] = f64::from(y); // ok
        xyz[o + 2] = f64::from(z); // ok
        // The fourth real holds the 16-bit word (camera mask << 8 | residual byte). Values that
        // are no 16-bit integer (seen: 1.7e38 in admarche2.c3d) carry neither: residual 0.
        let word = if fourth <= 65535.0 { fourth as u32 } else { 0 };
        res[m] = f64::from(word & 0xff) * scale; // ok: res sized 1 per point
        mask[m] = ((word >> 8) & 0xff) as u8; // ok: mask sized 1 per point
    }
}

fn decode_analog_i16(
    ana: &[u8],
    p: Processor,
    out: &mut [f64],
    offsets: &[f64],
    factors: &[f64],
    unsigned: bool,
) {
    let n = factors.len();
    if n == 0 {
        return;
    }
    for (i, (c, v)) in ana.chunks_exact(2).zip(out.iter_mut()).enumerate() {
        let raw = if unsigned {
            f64::from(p.u16([c[0], c[1]])) // ok: chunk of 2
        } else {
            f64::from(p.i16([c[0], c[1]])) // ok: chunk of 2
        };
        let ch = i % n;
        *v = (raw - offsets[ch]) * factors[ch]; // ok: both have n entries
    }
}

fn decode_analog_f32(
    ana: &[u8],
    p: Processor,
    out: &mut [f64],
    offsets: &[f64],
    factors: &[f64],
    offset: usize,
    frame: usize,
) -> Result<(), C3dError> {
    let n = factors.len();
    if n == 0 {
        return Ok(());
    }
    for (i, (c, v)) in ana.chunks_exact(4).zip(out.iter_mut()).enumerate() {
        let raw = p.f32([c[0], c[1], c[2], c[3]]); // ok: chunk of 4
        if !raw.is_finite() {
            return Err(C3dError::BadSample {
                what: format!("analog channel {}", i % n + 1),
                frame,
                offset: offset + 4 * i,
                value: raw.to_string(),
            });
        }
        let ch = i % n;
        *v = (f64::from(raw) - offsets[ch]) * factors[ch]; // ok: both have n entries
    }
    Ok(())
}

/// FORCE_PLATFORM group → plates. Missing group or USED = 0 → no plates.
fn read_force_plates(
    params: &Parameters,
    n_channels: usize,
    warnings: &mut Vec<String>,
) -> Result<Vec<ForcePlate>, C3dError> {
    let Some(g) = params.group("FORCE_PLATFORM") else {
        return Ok(Vec::new());
    };
    let used = g.get("USED").and_then(|q| q.int()).unwrap_or(0).max(0) as usize;
    if used == 0 {
        return Ok(Vec::new());
    }
    let types = g.get("TYPE").map(|q| q.ints()).unwrap_or_default();
    let corners = g.get("CORNERS").map(|q| q.floats()).unwrap_or_default();
    let origins = g.get("ORIGIN").map(|q| q.floats()).unwrap_or_default();
    let chan = g.get("CHANNEL");
    let chan_vals = chan.map(|q| q.ints()).unwrap_or_default();
    let chan_rows = chan.and_then(|q| q.dims.first().copied()).unwrap_or(6).max(1);
    let zero = g.get("ZERO").map(|q| q.ints()).unwrap_or_default();
    let cal = g.get("CAL_MATRIX");
    let bad = |name: &str, reason: String| C3dError::Value {
        name: format!("FORCE_PLATFORM:{name}"),
        value: String::new(),
        reason,
    };
    let mut plates = Vec::with_capacity(used.min(types.len()));
    for k in 0..used {
        let Some(&t) = types.get(k) else {
            warnings.push(format!(
                "FORCE_PLATFORM:USED is {used} but TYPE has {} entries; plates beyond are ignored",
                types.len()
            ));
            break;
        };
        let nch = match t {
            1 | 2 | 4 => 6,
            3 => 8,
            _ => {
                warnings.push(format!(
                    "force plate {} has type {t}; only types 1–4 are processed, it is skipped",
                    k + 1
                ));
                continue;
            }
        };
        let c = corners.get(k * 12..k * 12 + 12).ok_or_else(|| {
            bad("CORNERS", format!("has {} values; plate {} needs 12 more", corners.len(), k + 1))
        })?;
        let mut cs = [[0.0; 3]; 4];
        for (i, corner) in cs.iter_mut().enumerate() {
            for (j, v) in corner.iter_mut().enumerate() {
                *v = finite("FORCE_PLATFORM:CORNERS", c[i * 3 + j])?; // ok: c has 12
            }
        }
        let o = origins.get(k * 3..k * 3 + 3).ok_or_else(|| {
            bad("ORIGIN", format!("has {} values; plate {} needs 3 more", origins.len(), k + 1))
        })?;
        let origin = [
            finite("FORCE_PLATFORM:ORIGIN", o[0])?, // ok: o has 3
            finite("FORCE_PLATFORM:ORIGIN", o[1])?, // ok
            finite("FORCE_PLATFORM:ORIGIN", o[2])?, // ok
        ];
        if chan_rows < nch {
            return Err(bad(
                "CHANNEL",
                format!("has {chan_rows} rows; a type-{t} plate needs {nch} channels"),
            ));
        }
        let ch = chan_vals.get(k * chan_rows..k * chan_rows + nch).ok_or_else(|| {
            bad("CHANNEL", format!("has {} values; plate {} needs {nch}", chan_vals.len(), k + 1))
        })?;
        let mut channels = Vec::with_capacity(nch);
        if let Some(&c) = ch.iter().find(|&&c| c < 1 || c as usize > n_channels) {
            warnings.push(format!(
                "force plate {} uses analog channel {c}, but the file has channels 1..={n_channels}; \
                 the plate is skipped (check FORCE_PLATFORM:CHANNEL)",
                k + 1
            ));
            continue;
        }
        channels.extend(ch.iter().map(|&c| c as usize - 1));
        let mut cal_matrix = Vec::new();
        if let Some(cm) = cal {
            let rows = cm.dims.first().copied().unwrap_or(0);
            let cols = cm.dims.get(1).copied().unwrap_or(0);
            let n_mat = cm.dims.get(2).copied().unwrap_or(if rows * cols > 0 { 1 } else { 0 });
            if rows == 6 && cols == 6 && k < n_mat {
                let v = cm.floats();
                if let Some(m) = v.get(k * 36..k * 36 + 36) {
                    // Stored first index fastest: element (row i, col j) at i + 6 j.
                    cal_matrix = (0..36).map(|idx| m[idx / 6 + 6 * (idx % 6)]).collect(); // ok: < 36
                }
            }
        }
        if t == 4 && cal_matrix.is_empty() {
            warnings.push(format!(
                "force plate {} is type 4 but FORCE_PLATFORM:CAL_MATRIX has no 6×6 matrix for it; identity assumed",
                k + 1
            ));
            cal_matrix = (0..36).map(|i| if i % 7 == 0 { 1.0 } else { 0.0 }).collect();
        }
        if t != 4 {
            cal_matrix.clear();
        }
        let zero_range = match zero.as_slice() {
            [a, b, ..] if *a >= 1 && *b >= *a => Some([*a as usize, *b as usize]),
            _ => None,
        };
        plates.push(ForcePlate {
            plate_type: t as u16,
            corners: cs,
            origin,
            channels,
            cal_matrix,
            zero: zero_range,
        });
    }
    Ok(plates)
}

/// EVENT parameters (preferred) or the header's event table.
fn read_events(params: &Parameters, h: &Header, warnings: &mut Vec<String>) -> Vec<Event> {
    let mut events = Vec::new();
    if let Some(g) = params.group("EVENT") {
        let labels = params.strings_continued("EVENT", "LABELS");
        let contexts = params.strings_continued("EVENT", "CONTEXTS");
        let times = params.floats_continued("EVENT", "TIMES");
        let used =
            g.get("USED").and_then(|q| q.int()).unwrap_or(labels.len() as i64).max(0) as usize;
        let n = used.min(labels.len()).min(times.len() / 2);
        if n < used {
            warnings.push(format!(
                "EVENT:USED is {used} but only {n} events have a label and a time; {n} read"
            ));
        }
        for i in 0..n {
            // TIMES is [2, n]: minutes, seconds.
            let t = times[2 * i] * 60.0 + times[2 * i + 1]; // ok: n ≤ times.len()/2
            events.push(Event {
                label: labels[i].clone(), // ok: n ≤ labels.len()
                context: contexts.get(i).cloned().unwrap_or_default(),
                time_s: t,
            });
        }
    }
    if events.is_empty() {
        for (label, t, _) in &h.events {
            events.push(Event {
                label: label.clone(),
                context: String::new(),
                time_s: f64::from(*t),
            });
        }
    }
    events.retain(|e| e.time_s.is_finite());
    events.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
    events
}

/// Subject name, mass and height when the file has them.
fn read_subject(params: &Parameters) -> Vec<(String, String)> {
    let mut out = Vec::new();
    if let Some(names) = params.get("SUBJECTS", "NAMES") {
        for n in names.strings().into_iter().filter(|n| !n.is_empty()) {
            out.push(("name".to_string(), n));
        }
    }
    for (key, pname) in [("mass_kg", "Bodymass"), ("height_mm", "Height")] {
        if let Some(v) = params.get("PROCESSING", pname).and_then(|q| q.float()) {
            out.push((key.to_string(), v.to_string()));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ANALOG:FORMAT UNSIGNED: raw words and offsets are 0..65535 (no shared file uses it).
    #[test]
    fn unsigned_analog_words() {
        let raw: Vec<u8> =
            [65535u16, 0, 32768, 40000].iter().flat_map(|v| v.to_le_bytes()).collect();
        let mut out = [0.0; 4];
        let offsets = [32768.0, 32768.0];
        let factors = [0.5, 2.0];
        decode_analog_i16(&raw, Processor::Intel, &mut out, &offsets, &factors, true);
        assert_eq!(
            out,
            [(65535.0 - 32768.0) * 0.5, -32768.0 * 2.0, 0.0, (40000.0 - 32768.0) * 2.0]
        );
        // The same bytes as signed words.
        decode_analog_i16(&raw, Processor::Intel, &mut out, &[0.0, 0.0], &[1.0, 1.0], false);
        assert_eq!(out, [-1.0, 0.0, -32768.0, f64::from(40000u16 as i16)]);
    }

    /// Integer points: X, Y, Z × scale; fourth word: camera mask high byte, residual low byte;
    /// a negative fourth word is a gap.
    #[test]
    fn integer_point_words() {
        let words: [i16; 8] = [100, -200, 300, 0x3e10, 1, 2, 3, -1];
        let raw: Vec<u8> = words.iter().flat_map(|v| v.to_be_bytes()).collect();
        let (mut xyz, mut res, mut mask) = ([f64::NAN; 6], [-1.0; 2], [0u8; 2]);
        decode_points_i16(&raw, Processor::Mips, &mut xyz, &mut res, &mut mask, 0.5);
        assert_eq!(&xyz[..3], &[50.0, -100.0, 150.0]);
        assert_eq!((res[0], mask[0]), (16.0 * 0.5, 0x3e));
        assert!(xyz[3].is_nan() && res[1] < 0.0);
    }
}
