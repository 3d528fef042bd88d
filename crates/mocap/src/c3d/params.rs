//! The C3D parameter section: groups of typed, dimensioned parameters.
//!
//! Layout (C3D user guide, "The parameter section"): a 4-byte header (reserved, key 0x50,
//! number of 512-byte blocks, processor type), then records. Each record starts with
//! `i8 name_length` (negative = locked, 0 = end), `i8 group_id` (negative = a group
//! definition, positive = a parameter of group −id), the name, and an `i16` offset from that
//! field to the next record (0 = last record). A group then has its description; a parameter
//! has `i8 type` (−1 char, 1 byte, 2 int16, 4 real), `u8` number of dimensions, the
//! dimensions (`u8` each, first varying fastest), the data and its description.

use super::bytes::Processor;
use super::error::C3dError;

/// The values of one parameter, in file order (first dimension varies fastest).
#[derive(Debug, Clone, PartialEq)]
pub enum ParamData {
    /// Characters (type −1).
    Char(Vec<u8>),
    /// Bytes (type 1).
    Byte(Vec<u8>),
    /// 16-bit signed integers (type 2).
    Int(Vec<i16>),
    /// 32-bit reals (type 4), already converted from DEC format where needed.
    Float(Vec<f32>),
}

impl ParamData {
    /// Number of stored elements.
    pub fn len(&self) -> usize {
        match self {
            ParamData::Char(v) | ParamData::Byte(v) => v.len(),
            ParamData::Int(v) => v.len(),
            ParamData::Float(v) => v.len(),
        }
    }
    /// True when no element is stored.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// The C3D type code: −1, 1, 2 or 4.
    pub fn type_code(&self) -> i8 {
        match self {
            ParamData::Char(_) => -1,
            ParamData::Byte(_) => 1,
            ParamData::Int(_) => 2,
            ParamData::Float(_) => 4,
        }
    }
}

/// One parameter, e.g. `POINT:LABELS`.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    /// Name as stored (C3D names are compared ignoring ASCII case).
    pub name: String,
    /// Free-text description.
    pub description: String,
    /// Locked flag (negative name length in the file).
    pub locked: bool,
    /// Dimensions, first varying fastest; empty for a scalar.
    pub dims: Vec<usize>,
    /// The values.
    pub data: ParamData,
    /// Byte offset of the record in the file (0 for parameters made in memory).
    pub offset: usize,
}

impl Parameter {
    /// A parameter made in memory (for the writer).
    pub fn new(name: &str, dims: Vec<usize>, data: ParamData) -> Self {
        Parameter {
            name: name.to_string(),
            description: String::new(),
            locked: false,
            dims,
            data,
            offset: 0,
        }
    }

    /// All values as f64 (chars give an empty list).
    pub fn floats(&self) -> Vec<f64> {
        match &self.data {
            ParamData::Char(_) => Vec::new(),
            ParamData::Byte(v) => v.iter().map(|&b| f64::from(b)).collect(),
            ParamData::Int(v) => v.iter().map(|&i| f64::from(i)).collect(),
            ParamData::Float(v) => v.iter().map(|&f| f64::from(f)).collect(),
        }
    }

    /// All values as integers (reals are rounded; chars give an empty list).
    pub fn ints(&self) -> Vec<i64> {
        match &self.data {
            ParamData::Char(_) => Vec::new(),
            ParamData::Byte(v) => v.iter().map(|&b| i64::from(b)).collect(),
            ParamData::Int(v) => v.iter().map(|&i| i64::from(i)).collect(),
            ParamData::Float(v) => v.iter().map(|&f| f.round() as i64).collect(),
        }
    }

    /// Integer values read as unsigned 16-bit (C3D stores counts above 32767 that way).
    pub fn u16s(&self) -> Vec<u32> {
        match &self.data {
            ParamData::Int(v) => v.iter().map(|&i| u32::from(i as u16)).collect(),
            _ => self.ints().into_iter().map(|i| i.clamp(0, i64::from(u32::MAX)) as u32).collect(),
        }
    }

    /// The first value as f64.
    pub fn float(&self) -> Option<f64> {
        self.floats().first().copied()
    }

    /// The first value as an integer.
    pub fn int(&self) -> Option<i64> {
        self.ints().first().copied()
    }

    /// Character data as strings: dims `[len, n, …]` give `n·…` strings of `len` characters,
    /// trailing blanks and NULs removed; dims `[len]` or `[]` give one string.
    pub fn strings(&self) -> Vec<String> {
        let ParamData::Char(bytes) = &self.data else {
            return Vec::new();
        };
        let width = match self.dims.first() {
            Some(&w) if self.dims.len() > 1 => w,
            _ => bytes.len().max(1),
        };
        if width == 0 {
            return Vec::new();
        }
        bytes.chunks(width).map(clean_string).collect()
    }

    /// Size in bytes of one element.
    pub fn element_size(&self) -> usize {
        match self.data {
            ParamData::Char(_) | ParamData::Byte(_) => 1,
            ParamData::Int(_) => 2,
            ParamData::Float(_) => 4,
        }
    }
}

/// Characters → string: Latin-1 decoding, trailing blanks/NULs removed.
pub(crate) fn clean_string(bytes: &[u8]) -> String {
    let s: String = bytes.iter().map(|&b| if b == 0 { ' ' } else { char::from(b) }).collect();
    s.trim_end().to_string()
}

/// A parameter group, e.g. `POINT`.
#[derive(Debug, Clone, PartialEq)]
pub struct Group {
    /// Group id (positive; the file stores it negated).
    pub id: u8,
    /// Name as stored.
    pub name: String,
    /// Free-text description.
    pub description: String,
    /// Locked flag.
    pub locked: bool,
    /// Parameters in file order.
    pub parameters: Vec<Parameter>,
}

impl Group {
    /// The parameter called `name` (ASCII case ignored).
    pub fn get(&self, name: &str) -> Option<&Parameter> {
        self.parameters.iter().find(|p| p.name.eq_ignore_ascii_case(name))
    }
}

/// All parameter groups of a file, in file order.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Parameters {
    /// The groups.
    pub groups: Vec<Group>,
}

impl Parameters {
    /// The group called `name` (ASCII case ignored).
    pub fn group(&self, name: &str) -> Option<&Group> {
        self.groups.iter().find(|g| g.name.eq_ignore_ascii_case(name))
    }

    /// The parameter `group:name`.
    pub fn get(&self, group: &str, name: &str) -> Option<&Parameter> {
        self.group(group)?.get(name)
    }

    /// `group:name` as strings followed by its continuations `name2`, `name3`, … (the C3D way
    /// of storing more than 255 labels).
    pub fn strings_continued(&self, group: &str, name: &str) -> Vec<String> {
        let mut out = Vec::new();
        if let Some(p) = self.get(group, name) {
            out.extend(p.strings());
        }
        for k in 2.. {
            match self.get(group, &format!("{name}{k}")) {
                Some(p) => out.extend(p.strings()),
                None => break,
            }
        }
        out
    }

    /// `group:name` as f64 values followed by its continuations `name2`, `name3`, ….
    pub fn floats_continued(&self, group: &str, name: &str) -> Vec<f64> {
        let mut out = Vec::new();
        if let Some(p) = self.get(group, name) {
            out.extend(p.floats());
        }
        for k in 2.. {
            match self.get(group, &format!("{name}{k}")) {
                Some(p) => out.extend(p.floats()),
                None => break,
            }
        }
        out
    }

    /// Adds or replaces `group:name`, creating the group when needed (for the writer).
    pub fn set(&mut self, group: &str, param: Parameter) {
        let gi = match self.groups.iter().position(|g| g.name.eq_ignore_ascii_case(group)) {
            Some(i) => i,
            None => {
                let id =
                    (1..=127u8).find(|id| self.groups.iter().all(|g| g.id != *id)).unwrap_or(127); // ok: more than 126 groups is not a real file; reuse the last id
                self.groups.push(Group {
                    id,
                    name: group.to_string(),
                    description: String::new(),
                    locked: false,
                    parameters: Vec::new(),
                });
                self.groups.len() - 1
            }
        };
        let g = &mut self.groups[gi]; // ok: gi is a valid index found or pushed above
        match g.parameters.iter().position(|p| p.name.eq_ignore_ascii_case(&param.name)) {
            Some(i) => g.parameters[i] = param, // ok: i found in this vector
            None => g.parameters.push(param),
        }
    }

    /// Removes `group:name` if present.
    pub fn remove(&mut self, group: &str, name: &str) {
        if let Some(g) = self.groups.iter_mut().find(|g| g.name.eq_ignore_ascii_case(group)) {
            g.parameters.retain(|p| !p.name.eq_ignore_ascii_case(name));
        }
    }
}

/// Bounded little helper: `bytes[at..at+n]` or a `Parameter` error naming the record.
fn take<'a>(
    bytes: &'a [u8],
    at: usize,
    n: usize,
    record: &str,
    rec_offset: usize,
) -> Result<&'a [u8], C3dError> {
    at.checked_add(n).and_then(|end| bytes.get(at..end)).ok_or_else(|| C3dError::Parameter {
        name: record.to_string(),
        offset: rec_offset,
        reason: format!(
            "needs bytes {at}..{} but the file has {} bytes (truncated parameter section)",
            at.saturating_add(n),
            bytes.len()
        ),
    })
}

/// A record before groups are resolved.
enum Record {
    Group(Group),
    Param { group_id: u8, param: Parameter },
}

/// Parses the parameter section that starts at byte `start` (its 4-byte header included).
/// `declared_end` is where the section ends according to its block count; records beyond it
/// are accepted with a warning (some writers miscount), records beyond the file are an error.
pub fn parse_parameters(
    bytes: &[u8],
    start: usize,
    declared_end: usize,
    processor: Processor,
    warnings: &mut Vec<String>,
) -> Result<Parameters, C3dError> {
    let mut records = Vec::new();
    let mut pos = start + 4;
    let mut warned_past_end = false;
    loop {
        let Some(&[len_byte, gid_byte]) =
            bytes.get(pos..pos + 2).and_then(|s| <&[u8; 2]>::try_from(s).ok())
        else {
            warnings.push(format!(
                "parameter section ends at byte {pos} (end of file) without a terminating record"
            ));
            break;
        };
        let name_len_signed = len_byte as i8;
        let group_id_signed = gid_byte as i8;
        if name_len_signed == 0 || group_id_signed == 0 {
            break;
        }
        if pos >= declared_end && !warned_past_end {
            warnings.push(format!(
                "parameter records continue past the declared end of the parameter section \
                 (byte {declared_end}); read them anyway"
            ));
            warned_past_end = true;
        }
        let rec = pos;
        let name_len = usize::from(name_len_signed.unsigned_abs());
        let name = clean_string(take(bytes, pos + 2, name_len, "(record name)", rec)?);
        let off_at = pos + 2 + name_len;
        let next_raw = take(bytes, off_at, 2, &name, rec)?;
        let next = processor.u16([next_raw[0], next_raw[1]]); // ok: take returned 2 bytes
        let body = off_at + 2;
        let locked = name_len_signed < 0;
        // Where the record's own content ends (used when its next-offset is implausible).
        let natural_end;
        if group_id_signed < 0 {
            let d = take(bytes, body, 1, &name, rec)?;
            let dlen = usize::from(d[0]); // ok: take returned 1 byte
            let description = clean_string(take(bytes, body + 1, dlen, &name, rec)?);
            natural_end = body + 1 + dlen;
            records.push(Record::Group(Group {
                id: group_id_signed.unsigned_abs(),
                name,
                description,
                locked,
                parameters: Vec::new(),
            }));
        } else {
            let head = take(bytes, body, 2, &name, rec)?;
            let type_code = head[0] as i8; // ok: 2 bytes
            let ndims = usize::from(head[1]); // ok: 2 bytes
            let dim_bytes = take(bytes, body + 2, ndims, &name, rec)?;
            let dims: Vec<usize> = dim_bytes.iter().map(|&d| usize::from(d)).collect();
            // ≤ 255 dims of ≤ 255 each: use checked products, then bound by the file.
            let count =
                dims.iter().try_fold(1usize, |a, &d| a.checked_mul(d)).unwrap_or(usize::MAX);
            let elem = match type_code {
                -1 | 1 => 1usize,
                2 => 2,
                4 => 4,
                other => {
                    return Err(C3dError::Parameter {
                        name,
                        offset: rec,
                        reason: format!(
                            "data type {other} is not one of −1 (char), 1 (byte), 2 (int16), 4 (real)"
                        ),
                    });
                }
            };
            let data_at = body + 2 + ndims;
            let nbytes = count.saturating_mul(elem);
            let raw = take(bytes, data_at, nbytes, &name, rec)?;
            let data = match type_code {
                -1 => ParamData::Char(raw.to_vec()),
                1 => ParamData::Byte(raw.to_vec()),
                2 => ParamData::Int(
                    raw.chunks_exact(2).map(|c| processor.i16([c[0], c[1]])).collect(), // ok: chunks of 2
                ),
                _ => ParamData::Float(
                    raw.chunks_exact(4).map(|c| processor.f32([c[0], c[1], c[2], c[3]])).collect(), // ok: chunks of 4
                ),
            };
            let desc_at = data_at + nbytes;
            natural_end = desc_at + 1 + bytes.get(desc_at).map_or(0, |&d| usize::from(d));
            // The description is optional in practice: a record whose next-offset ends before
            // it has none.
            let description = match bytes.get(desc_at) {
                Some(&dlen) if next == 0 || off_at + usize::from(next) > desc_at => {
                    match bytes.get(desc_at + 1..desc_at + 1 + usize::from(dlen)) {
                        Some(d) => clean_string(d),
                        None => String::new(),
                    }
                }
                _ => String::new(),
            };
            records.push(Record::Param {
                group_id: group_id_signed.unsigned_abs(),
                param: Parameter { name, description, locked, dims, data, offset: rec },
            });
        }
        if next == 0 {
            break;
        }
        let mut next_pos = off_at + usize::from(next);
        if next_pos > declared_end && natural_end <= declared_end && natural_end < next_pos {
            // Seen in the c3d.org SGI samples: one record's offset written in the wrong byte
            // order. The record's own content says where the next one starts.
            warnings.push(format!(
                "parameter {} (byte {rec}): offset to the next record points to byte \
                 {next_pos}, past the parameter section (ends at byte {declared_end}); \
                 continued right after the record's content, at byte {natural_end}",
                records_last_name(&records)
            ));
            next_pos = natural_end;
        }
        if next_pos > bytes.len() {
            return Err(C3dError::Parameter {
                name: records_last_name(&records),
                offset: rec,
                reason: format!(
                    "offset to the next record points to byte {next_pos}, past the end of the \
                     file ({} bytes)",
                    bytes.len()
                ),
            });
        }
        pos = next_pos;
    }
    Ok(resolve(records, warnings))
}

fn records_last_name(records: &[Record]) -> String {
    match records.last() {
        Some(Record::Group(g)) => g.name.clone(),
        Some(Record::Param { param, .. }) => param.name.clone(),
        None => String::new(),
    }
}

/// Attaches parameters to their groups (a parameter may come before its group).
fn resolve(records: Vec<Record>, warnings: &mut Vec<String>) -> Parameters {
    let mut groups: Vec<Group> = Vec::new();
    let mut params = Vec::new();
    for r in records {
        match r {
            Record::Group(g) => {
                if groups.iter().any(|h| h.id == g.id) {
                    warnings.push(format!(
                        "group id {} defined twice ({}); second ignored",
                        g.id, g.name
                    ));
                } else {
                    groups.push(g);
                }
            }
            Record::Param { group_id, param } => params.push((group_id, param)),
        }
    }
    for (gid, p) in params {
        match groups.iter_mut().find(|g| g.id == gid) {
            Some(g) => g.parameters.push(p),
            None => {
                warnings.push(format!(
                    "parameter {} (byte {}) belongs to group id {gid}, which is not defined; kept \
                     in a group named GROUP{gid}",
                    p.name, p.offset
                ));
                groups.push(Group {
                    id: gid,
                    name: format!("GROUP{gid}"),
                    description: String::new(),
                    locked: false,
                    parameters: vec![p],
                });
            }
        }
    }
    Parameters { groups }
}
