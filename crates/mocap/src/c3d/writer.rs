//! C3D writer: Intel processor type, 3-D and analog data stored as reals.
//!
//! Reals keep every value a reader of integer data could produce, so reading a file and
//! writing it back loses nothing but the camera masks' and residuals' integer packing
//! (residual resolution = |POINT:SCALE|). Parameters of the source file are carried over;
//! those that define the layout (POINT, ANALOG, FORCE_PLATFORM, EVENT counts, labels, scales)
//! are rewritten from the trial.

use super::bytes::Processor;
use super::error::C3dError;
use super::params::{ParamData, Parameter, Parameters};
use super::reader::C3dFile;
use crate::trial::Trial;
use std::path::Path;

/// Writes `trial` as a C3D file (see [`write_c3d_bytes`]) through `write`, e.g. an atomic
/// writer. `source` carries the parameters and camera masks of the file the trial came from.
pub fn write_c3d(path: &Path, trial: &Trial, source: Option<&C3dFile>) -> Result<(), C3dError> {
    let bytes = write_c3d_bytes(trial, source)?;
    std::fs::write(path, bytes).map_err(|e| C3dError::Io { path: path.to_path_buf(), error: e })
}

fn err(msg: impl Into<String>) -> C3dError {
    C3dError::Write(msg.into())
}

fn chars(name: &str, strings: &[String]) -> Result<Vec<Parameter>, C3dError> {
    // Split into NAME, NAME2, … of at most 255 strings each (a dimension is one byte).
    let width = strings.iter().map(|s| s.len()).max().unwrap_or(0).max(1);
    if width > 255 {
        return Err(err(format!("a string of {name} is {width} characters long; C3D allows 255")));
    }
    let mut out = Vec::new();
    let chunks: Vec<&[String]> =
        if strings.is_empty() { vec![&[][..]] } else { strings.chunks(255).collect() };
    for (k, chunk) in chunks.iter().enumerate() {
        let mut data = Vec::with_capacity(width * chunk.len());
        for s in chunk.iter() {
            let mut b: Vec<u8> =
                s.chars().map(|c| if (c as u32) < 256 { c as u8 } else { b'?' }).collect();
            b.resize(width, b' ');
            data.extend_from_slice(&b);
        }
        let pname = if k == 0 { name.to_string() } else { format!("{name}{}", k + 1) };
        out.push(Parameter::new(&pname, vec![width, chunk.len()], ParamData::Char(data)));
    }
    Ok(out)
}

fn set_chars(p: &mut Parameters, group: &str, name: &str, v: &[String]) -> Result<(), C3dError> {
    for k in 2..100 {
        p.remove(group, &format!("{name}{k}"));
    }
    for q in chars(name, v)? {
        p.set(group, q);
    }
    Ok(())
}

fn int(name: &str, v: i64) -> Result<Parameter, C3dError> {
    let v16 = i16::try_from(v)
        .or_else(|_| u16::try_from(v).map(|u| u as i16))
        .map_err(|_| err(format!("{name} = {v} does not fit in 16 bits")))?;
    Ok(Parameter::new(name, vec![], ParamData::Int(vec![v16])))
}

fn reals(name: &str, dims: Vec<usize>, v: &[f64]) -> Parameter {
    Parameter::new(name, dims, ParamData::Float(v.iter().map(|&x| x as f32).collect()))
}

/// Encodes `trial` as a C3D file (Intel, reals). Errors when the trial cannot be expressed:
/// more than 65535 frames or points, an analog rate that is not a whole multiple of the
/// point rate, a dimension above 255.
pub fn write_c3d_bytes(trial: &Trial, source: Option<&C3dFile>) -> Result<Vec<u8>, C3dError> {
    let m = &trial.markers;
    let n_points = m.labels.len();
    let n_frames = m.n_frames;
    if m.xyz.len() != n_frames * n_points * 3 {
        return Err(err(format!(
            "markers hold {} coordinates, expected frames × markers × 3 = {}",
            m.xyz.len(),
            n_frames * n_points * 3
        )));
    }
    if n_points > 65535 {
        return Err(err(format!("{n_points} markers; C3D allows 65535")));
    }
    let first = trial.first_frame.max(1);
    let last = first + n_frames.saturating_sub(1);
    if last > 65535 {
        return Err(err(format!(
            "frames {first}..{last}: the C3D header holds frame numbers up to 65535"
        )));
    }
    if !(trial.rate_hz.is_finite() && trial.rate_hz > 0.0) {
        return Err(err(format!("frame rate {} Hz is not positive", trial.rate_hz)));
    }
    let (n_ch, spf) = match &trial.analogs {
        Some(a) if !a.labels.is_empty() => {
            let ratio = a.rate_hz / trial.rate_hz;
            let spf = ratio.round();
            if !(spf >= 1.0 && (ratio - spf).abs() < 1e-6 * ratio) {
                return Err(err(format!(
                    "analog rate {} Hz is not a whole multiple of the point rate {} Hz",
                    a.rate_hz, trial.rate_hz
                )));
            }
            let spf = spf as usize;
            if a.n_samples != n_frames.saturating_mul(spf)
                || a.values.len() != a.n_samples.saturating_mul(a.labels.len())
            {
                return Err(err(format!(
                    "analogs hold {} samples of {} channels; {n_frames} frames × {spf} samples expected",
                    a.n_samples,
                    a.labels.len()
                )));
            }
            (a.labels.len(), spf)
        }
        _ => (0, 1),
    };
    // saturating: a channel count and rate from a damaged file must not overflow (fuzz crash,
    // fuzz/regressions/c3d_read/c3d-analog-values-overflow.c3d)
    let analog_per_frame = n_ch.saturating_mul(spf);
    if analog_per_frame > 65535 || spf > 65535 {
        return Err(err(format!("{analog_per_frame} analog values per frame; C3D allows 65535")));
    }

    // Residual scale: keep the source's when residuals fit in the byte, else widen it.
    let max_res = m.residuals.iter().filter(|r| r.is_finite()).fold(0.0f64, |a, &r| a.max(r));
    let src_scale = source
        .and_then(|s| s.parameters.get("POINT", "SCALE"))
        .and_then(|q| q.float())
        .map(f64::abs)
        .filter(|s| s.is_finite() && *s > 0.0);
    let scale = match src_scale {
        Some(s) if max_res / s <= 255.0 => s,
        _ if max_res > 0.0 => max_res / 255.0,
        _ => src_scale.unwrap_or(1.0),
    };

    // --- parameters ---
    let mut p = source.map(|s| s.parameters.clone()).unwrap_or_default();
    p.set("POINT", int("USED", n_points as i64)?);
    p.set("POINT", reals("SCALE", vec![], &[-scale]));
    p.set("POINT", reals("RATE", vec![], &[trial.rate_hz]));
    p.set("POINT", int("FRAMES", n_frames.min(65535) as i64)?);
    set_chars(&mut p, "POINT", "LABELS", &m.labels)?;
    let descr = source.map(|s| s.parameters.strings_continued("POINT", "DESCRIPTIONS"));
    if descr.as_ref().map(Vec::len) != Some(n_points) {
        p.remove("POINT", "DESCRIPTIONS");
        set_chars(&mut p, "POINT", "DESCRIPTIONS", &vec![String::new(); n_points])?;
    }
    set_chars(&mut p, "POINT", "UNITS", &[trial.point_units.symbol().to_string()])?;
    if let Some(a) = &trial.analogs {
        p.set("ANALOG", int("USED", n_ch as i64)?);
        set_chars(&mut p, "ANALOG", "LABELS", &a.labels)?;
        let mut units = a.units.clone();
        units.resize(n_ch, String::new());
        set_chars(&mut p, "ANALOG", "UNITS", &units)?;
        for name in ["SCALE", "OFFSET"] {
            for k in 2..100 {
                p.remove("ANALOG", &format!("{name}{k}"));
            }
        }
        let scales: Vec<f64> = vec![1.0; n_ch];
        for (k, chunk) in scales.chunks(255).enumerate() {
            let sfx = if k == 0 { String::new() } else { (k + 1).to_string() };
            p.set("ANALOG", reals(&format!("SCALE{sfx}"), vec![chunk.len()], chunk));
            p.set(
                "ANALOG",
                Parameter::new(
                    &format!("OFFSET{sfx}"),
                    vec![chunk.len()],
                    ParamData::Int(vec![0; chunk.len()]),
                ),
            );
        }
        p.set("ANALOG", reals("GEN_SCALE", vec![], &[1.0]));
        p.set("ANALOG", reals("RATE", vec![], &[a.rate_hz]));
        p.remove("ANALOG", "FORMAT");
        let descr = source.map(|s| s.parameters.strings_continued("ANALOG", "DESCRIPTIONS"));
        if descr.as_ref().map(Vec::len) != Some(n_ch) {
            p.remove("ANALOG", "DESCRIPTIONS");
            set_chars(&mut p, "ANALOG", "DESCRIPTIONS", &vec![String::new(); n_ch])?;
        }
    } else {
        p.set("ANALOG", int("USED", 0)?);
        p.set("ANALOG", reals("RATE", vec![], &[trial.rate_hz]));
    }
    if !trial.force_plates.is_empty() || p.group("FORCE_PLATFORM").is_some() {
        let fp = &trial.force_plates;
        let n = fp.len();
        p.set("FORCE_PLATFORM", int("USED", n as i64)?);
        let types: Vec<i16> = fp.iter().map(|f| f.plate_type as i16).collect();
        p.set("FORCE_PLATFORM", Parameter::new("TYPE", vec![n], ParamData::Int(types)));
        let corners: Vec<f64> =
            fp.iter().flat_map(|f| f.corners.iter().flatten().copied()).collect();
        p.set("FORCE_PLATFORM", reals("CORNERS", vec![3, 4, n], &corners));
        let origins: Vec<f64> = fp.iter().flat_map(|f| f.origin).collect();
        p.set("FORCE_PLATFORM", reals("ORIGIN", vec![3, n], &origins));
        let rows = fp.iter().map(|f| f.channels.len()).max().unwrap_or(6);
        let mut chan = vec![0i16; rows * n];
        for (k, f) in fp.iter().enumerate() {
            for (i, &c) in f.channels.iter().enumerate() {
                chan[k * rows + i] = i16::try_from(c + 1)
                    .map_err(|_| err(format!("force plate {} uses channel {}", k + 1, c + 1)))?;
            }
        }
        p.set("FORCE_PLATFORM", Parameter::new("CHANNEL", vec![rows, n], ParamData::Int(chan)));
        if fp.iter().any(|f| !f.cal_matrix.is_empty()) {
            let mut cal = Vec::with_capacity(36 * n);
            for f in fp {
                for idx in 0..36 {
                    // Column-major on disk: element (i, j) at i + 6 j.
                    let (i, j) = (idx % 6, idx / 6);
                    cal.push(f.cal_matrix.get(i * 6 + j).copied().unwrap_or(0.0));
                }
            }
            p.set("FORCE_PLATFORM", reals("CAL_MATRIX", vec![6, 6, n], &cal));
        } else {
            p.remove("FORCE_PLATFORM", "CAL_MATRIX");
        }
        let zero = fp.iter().find_map(|f| f.zero).unwrap_or([0, 0]);
        p.set(
            "FORCE_PLATFORM",
            Parameter::new(
                "ZERO",
                vec![2],
                ParamData::Int(vec![zero[0].min(32767) as i16, zero[1].min(32767) as i16]),
            ),
        );
    }
    if !trial.events.is_empty() {
        let n = trial.events.len();
        p.set("EVENT", int("USED", n as i64)?);
        let labels: Vec<String> = trial.events.iter().map(|e| e.label.clone()).collect();
        let contexts: Vec<String> = trial.events.iter().map(|e| e.context.clone()).collect();
        set_chars(&mut p, "EVENT", "LABELS", &labels)?;
        set_chars(&mut p, "EVENT", "CONTEXTS", &contexts)?;
        let times: Vec<f64> = trial
            .events
            .iter()
            .flat_map(|e| {
                let min = (e.time_s / 60.0).floor();
                [min, e.time_s - 60.0 * min]
            })
            .collect();
        p.set("EVENT", reals("TIMES", vec![2, n], &times));
        for name in ["DESCRIPTIONS", "SUBJECTS", "ICON_IDS", "GENERIC_FLAGS"] {
            p.remove("EVENT", name);
        }
    }
    p.remove("POINT", "DATA_START"); // set below once the section size is known
    p.remove("TRIAL", "ACTUAL_START_FIELD");
    p.remove("TRIAL", "ACTUAL_END_FIELD");

    // The parameter section size depends on DATA_START only through one fixed-size record.
    p.set("POINT", int("DATA_START", 0)?);
    let section = encode_parameters(&p)?;
    let n_blocks = section.len().div_ceil(512);
    if n_blocks > 255 {
        return Err(err(format!("parameter section needs {n_blocks} blocks; C3D allows 255")));
    }
    let data_block = 2 + n_blocks + 1; // header = block 1, parameters from block 2
    p.set("POINT", int("DATA_START", data_block as i64)?);
    let mut section = encode_parameters(&p)?;
    section[2] = n_blocks as u8; // ok: section starts with its 4-byte header
    section.resize(n_blocks * 512, 0);

    // --- header ---
    let mut out = vec![0u8; 512];
    let put16 = |b: &mut [u8], at: usize, v: u16| b[at..at + 2].copy_from_slice(&v.to_le_bytes()); // ok: at < 510
    let put32 = |b: &mut [u8], at: usize, v: f32| b[at..at + 4].copy_from_slice(&v.to_le_bytes()); // ok: at < 508
    out[0] = 2; // ok: 512 bytes
    out[1] = 0x50; // ok
    put16(&mut out, 2, n_points as u16);
    put16(&mut out, 4, analog_per_frame as u16);
    put16(&mut out, 6, first as u16);
    put16(&mut out, 8, last as u16);
    put16(&mut out, 10, source.map_or(0, |s| s.header.max_gap));
    put32(&mut out, 12, -scale as f32);
    put16(&mut out, 16, data_block as u16);
    put16(&mut out, 18, spf as u16);
    put32(&mut out, 20, trial.rate_hz as f32);
    put16(&mut out, 294, 0x3039);
    out.extend_from_slice(&section);
    out.resize((data_block - 1) * 512, 0);

    // --- data ---
    let masks =
        source.map(|s| s.camera_masks.as_slice()).filter(|k| k.len() == n_frames * n_points);
    out.reserve(n_frames * (n_points * 4 + analog_per_frame) * 4);
    for f in 0..n_frames {
        for k in 0..n_points {
            let i = f * n_points + k;
            let xyz = m.xyz.get(3 * i..3 * i + 3).unwrap_or(&[f64::NAN; 3]); // ok: length checked above
            let res = m.residuals.get(i).copied().unwrap_or(0.0);
            let valid = xyz.iter().all(|v| v.is_finite()) && (res >= 0.0 || res.is_nan());
            let vals = if valid {
                let r = if res.is_finite() { (res / scale).round().clamp(0.0, 255.0) } else { 0.0 };
                let mask = masks.and_then(|mk| mk.get(i)).copied().unwrap_or(0);
                [
                    xyz[0] as f32,
                    xyz[1] as f32,
                    xyz[2] as f32,
                    (u32::from(mask) * 256 + r as u32) as f32,
                ] // ok: xyz has 3
            } else {
                [0.0, 0.0, 0.0, -1.0]
            };
            for v in vals {
                out.extend_from_slice(&v.to_le_bytes());
            }
        }
        if let Some(a) = &trial.analogs {
            let row = &a.values[f * analog_per_frame..(f + 1) * analog_per_frame]; // ok: length checked above
            for &v in row {
                out.extend_from_slice(&(v as f32).to_le_bytes());
            }
        }
    }
    let padded = out.len().div_ceil(512) * 512;
    out.resize(padded, 0);
    Ok(out)
}

/// Serialises parameter groups (Intel byte order) with a 4-byte section header.
fn encode_parameters(p: &Parameters) -> Result<Vec<u8>, C3dError> {
    let proc = Processor::Intel;
    let mut out = vec![0u8, 0x50, 0, proc.code()];
    // Records in order: each group followed by its parameters; the last one has next = 0.
    let mut records: Vec<Vec<u8>> = Vec::new();
    for g in &p.groups {
        let id = i8::try_from(g.id).map_err(|_| err(format!("group id {} above 127", g.id)))?;
        let mut body = Vec::new();
        let d = desc(&g.description);
        body.push(d.len() as u8);
        body.extend_from_slice(d);
        records.push(record(&g.name, g.locked, -id, &body)?);
        for q in &g.parameters {
            let mut body = Vec::new();
            if q.dims.len() > 255 || q.dims.iter().any(|&d| d > 255) {
                return Err(err(format!(
                    "{}:{} has dimensions {:?}; C3D allows 255",
                    g.name, q.name, q.dims
                )));
            }
            let expect: usize = q.dims.iter().product();
            if expect != q.data.len() {
                return Err(err(format!(
                    "{}:{} has {} values for dimensions {:?}",
                    g.name,
                    q.name,
                    q.data.len(),
                    q.dims
                )));
            }
            body.push(q.data.type_code() as u8);
            body.push(q.dims.len() as u8);
            body.extend(q.dims.iter().map(|&d| d as u8));
            match &q.data {
                ParamData::Char(v) | ParamData::Byte(v) => body.extend_from_slice(v),
                ParamData::Int(v) => {
                    v.iter().for_each(|x| body.extend_from_slice(&x.to_le_bytes()))
                }
                ParamData::Float(v) => {
                    v.iter().for_each(|x| body.extend_from_slice(&x.to_le_bytes()))
                }
            }
            let d = desc(&q.description);
            body.push(d.len() as u8);
            body.extend_from_slice(d);
            records.push(record(&q.name, q.locked, id, &body)?);
        }
    }
    let n = records.len();
    for (i, mut r) in records.into_iter().enumerate() {
        if i + 1 == n {
            // next = 0 marks the last record.
            let name_len = usize::from((r[0] as i8).unsigned_abs()); // ok: record() wrote ≥ 2 bytes
            r[2 + name_len] = 0; // ok: offset field follows the name
            r[3 + name_len] = 0; // ok
        }
        out.extend_from_slice(&r);
    }
    out.extend_from_slice(&[0, 0]);
    Ok(out)
}

fn desc(s: &str) -> &[u8] {
    let b = s.as_bytes();
    &b[..b.len().min(255)] // ok: bounded by its length
}

/// One record: name length, group id, name, offset to the next record, body.
fn record(name: &str, locked: bool, group_id: i8, body: &[u8]) -> Result<Vec<u8>, C3dError> {
    let nb = name.as_bytes();
    if nb.is_empty() || nb.len() > 127 {
        return Err(err(format!("parameter name {name:?} must have 1 to 127 characters")));
    }
    let next = 2 + body.len();
    let next16 = u16::try_from(next)
        .ok()
        .filter(|&v| v <= 32767)
        .ok_or_else(|| err(format!("parameter {name} is {next} bytes; C3D allows 32767")))?;
    let len = nb.len() as i8;
    let mut r = Vec::with_capacity(4 + nb.len() + body.len());
    r.push(if locked { (-len) as u8 } else { len as u8 });
    r.push(group_id as u8);
    r.extend_from_slice(nb);
    r.extend_from_slice(&next16.to_le_bytes());
    r.extend_from_slice(body);
    Ok(r)
}
