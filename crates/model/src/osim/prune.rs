//! Removing the parts of an `.osim` text the reader does not use, before the XML parser sees it.
//!
//! A gait model is mostly muscles (`<ForceSet>`: 90 % of gait2354's 413 KB) and visual
//! geometry; building a DOM of them only to count them dominates the reading time. A light
//! scan walks the tags (respecting comments, CDATA, processing instructions and quoted
//! attribute values), counts the objects of each skipped set (for [`super::OsimModel::skipped`])
//! and removes the *content* of these blocks, recording how many lines each removal took out, so
//! the line of everything kept is still known exactly (for error messages):
//! - `<ForceSet>`, `<ContactGeometrySet>`, `<ProbeSet>`, `<ControllerSet>`, `<ComponentSet>`
//!   that are children of `<Model>` (the first of each, as the reader only looks at that one);
//! - visual geometry anywhere: OpenSim 4 `<attached_geometry>`, OpenSim 3 `<VisibleObject>`;
//! - comments outside those blocks (about half of gait2354's text), which the parser would only
//!   skip.
//!
//! The scan gives up (the text is parsed unchanged, so the XML parser reports the problem at its
//! line) on anything it does not understand: a DTD (`<!DOCTYPE`), unbalanced or mismatched tags,
//! an unterminated comment, CDATA, tag or attribute value, `<` in an attribute value, or an
//! entity other than XML's five and character references inside a blanked block. A block that
//! contains a `<WrapObjectSet>` (counted by the reader) is kept. What the scan does not check
//! inside a blanked block is attribute syntax beyond quoting (e.g. a duplicate attribute).

/// Model-level sets whose content is blanked and only counted.
pub(crate) const SETS: [&str; 5] =
    ["ForceSet", "ContactGeometrySet", "ProbeSet", "ControllerSet", "ComponentSet"];

/// Elements (at any depth) whose content is blanked and not counted.
const VISUAL: [&str; 2] = ["attached_geometry", "VisibleObject"];

/// The text with the skipped blocks blanked, and the object counts of each blanked set.
pub(crate) struct Pruned {
    /// The input without the content of the skipped blocks.
    pub(crate) text: String,
    /// `(offset in text, newlines removed up to there)` at each removed content, in order:
    /// a line in `text` plus the newlines removed before its offset is the line in the input.
    pub(crate) shifts: Vec<(usize, u32)>,
    /// `(set tag, [(object tag, count)])` for each set whose content was blanked.
    pub(crate) counts: Vec<(&'static str, Vec<(String, usize)>)>,
}

/// A block being scanned for blanking.
struct Region {
    /// Stack depth of the block's own element (its children are at `depth + 1`).
    depth: usize,
    /// Byte offset just after the block's start tag.
    content_start: usize,
    /// The set it is (`None` for visual geometry).
    set: Option<&'static str>,
    /// Whether it may be blanked (no `<WrapObjectSet>` inside).
    blank: bool,
    /// Whether the first `<objects>` child has been seen and closed, or is open now.
    objects: ObjectsState,
    /// Element children of `<objects>`, or of the set itself (except `<groups>`).
    direct: Vec<(String, usize)>,
    in_objects: Vec<(String, usize)>,
}

#[derive(PartialEq)]
enum ObjectsState {
    None,
    Open,
    Closed,
}

fn bump(list: &mut Vec<(String, usize)>, tag: &str) {
    match list.iter_mut().find(|(k, _)| k == tag) {
        Some((_, n)) => *n += 1,
        None => list.push((tag.to_string(), 1)),
    }
}

/// The first `finder` match in `b` at or after `from`.
fn find(b: &[u8], from: usize, finder: &memchr::memmem::Finder) -> Option<usize> {
    finder.find(b.get(from..)?).map(|p| p + from)
}

/// Whether `b[at..]` starts an entity or character reference XML accepts without a DTD.
fn valid_reference(b: &[u8], at: usize) -> bool {
    let Some(rest) = b.get(at + 1..) else { return false };
    let Some(end) = rest.iter().take(12).position(|&c| c == b';') else { return false };
    let Some(name) = rest.get(..end) else { return false };
    match name {
        b"lt" | b"gt" | b"amp" | b"apos" | b"quot" => true,
        [b'#', b'x', hex @ ..] => !hex.is_empty() && hex.iter().all(u8::is_ascii_hexdigit),
        [b'#', dec @ ..] => !dec.is_empty() && dec.iter().all(u8::is_ascii_digit),
        _ => false,
    }
}

/// Scans `text`; `None` if nothing was blanked or the scan gave up (parse `text` as it is).
pub(crate) fn prune(text: &str) -> Option<Pruned> {
    let b = text.as_bytes();
    let mut stack: Vec<&str> = Vec::new();
    let mut region: Option<Region> = None;
    let mut spans: Vec<(usize, usize)> = Vec::new();
    let mut counts: Vec<(&'static str, Vec<(String, usize)>)> = Vec::new();
    let mut seen_sets: Vec<&str> = Vec::new();
    let mut pos = 0;
    // built once: `memmem::find` builds its searcher on every call (one per comment)
    let (comment_end, cdata_end, pi_end) = (
        memchr::memmem::Finder::new(b"-->"),
        memchr::memmem::Finder::new(b"]]>"),
        memchr::memmem::Finder::new(b"?>"),
    );
    loop {
        let next_lt = memchr::memchr(b'<', b.get(pos..)?).map(|p| p + pos);
        // references in text inside a block that will be blanked must be valid XML
        if region.is_some() {
            let end = next_lt.unwrap_or(b.len());
            let mut k = pos;
            while let Some(amp) = memchr::memchr(b'&', b.get(k..end)?) {
                if !valid_reference(b, k + amp) {
                    return None;
                }
                k += amp + 1;
            }
        }
        let Some(lt) = next_lt else { break };
        let rest = b.get(lt..)?;
        if rest.starts_with(b"<!--") {
            pos = find(b, lt + 4, &comment_end)? + 3;
            // Comments are dropped too (half of gait2354's text): the parser would only skip
            // them, and a comment before an element's text would hide that text from it.
            if region.is_none() {
                spans.push((lt, pos));
            }
        } else if rest.starts_with(b"<![CDATA[") {
            pos = find(b, lt + 9, &cdata_end)? + 3;
        } else if rest.starts_with(b"<?") {
            pos = find(b, lt + 2, &pi_end)? + 2;
        } else if rest.starts_with(b"<!") {
            return None; // DTD: entities could change the text
        } else if rest.starts_with(b"</") {
            let gt = lt + 2 + rest.get(2..)?.iter().position(|&c| c == b'>')?;
            let name = text.get(lt + 2..gt)?.trim_end();
            if stack.pop()? != name {
                return None;
            }
            pos = gt + 1;
            let depth = stack.len();
            if let Some(r) = &mut region {
                if depth == r.depth {
                    if r.blank {
                        spans.push((r.content_start, lt));
                        if let Some(set) = r.set {
                            let list = if r.objects == ObjectsState::None {
                                std::mem::take(&mut r.direct)
                            } else {
                                std::mem::take(&mut r.in_objects)
                            };
                            counts.push((set, list));
                        }
                    }
                    region = None;
                } else if depth == r.depth + 1
                    && name == "objects"
                    && r.objects == ObjectsState::Open
                {
                    r.objects = ObjectsState::Closed;
                }
            }
        } else {
            // start tag: name, then attributes up to '>' outside quotes
            let name_len = rest
                .get(1..)?
                .iter()
                .position(|&c| c.is_ascii_whitespace() || c == b'/' || c == b'>')?;
            let name = text.get(lt + 1..lt + 1 + name_len)?;
            if name.is_empty() {
                return None;
            }
            let mut k = lt + 1 + name_len;
            let mut quote: Option<u8> = None;
            loop {
                let c = *b.get(k)?;
                match quote {
                    Some(q) if c == q => quote = None,
                    Some(_) if c == b'<' => return None,
                    Some(_) => {}
                    None if c == b'"' || c == b'\'' => quote = Some(c),
                    None if c == b'<' => return None,
                    None if c == b'>' => break,
                    None => {}
                }
                k += 1;
            }
            let self_closing = b.get(k.checked_sub(1)?) == Some(&b'/');
            pos = k + 1;
            let depth = stack.len();
            match &mut region {
                Some(r) => {
                    if name == "WrapObjectSet" {
                        r.blank = false;
                    }
                    if depth == r.depth + 1 {
                        if name == "objects" && r.objects == ObjectsState::None {
                            r.objects = if self_closing {
                                ObjectsState::Closed
                            } else {
                                ObjectsState::Open
                            };
                        } else if name != "groups" {
                            bump(&mut r.direct, name);
                        }
                    } else if depth == r.depth + 2 && r.objects == ObjectsState::Open {
                        bump(&mut r.in_objects, name);
                    }
                }
                None if !self_closing => {
                    let model_level =
                        matches!(stack.as_slice(), ["Model"] | ["OpenSimDocument", "Model"]);
                    let set =
                        SETS.iter().find(|s| model_level && **s == name && !seen_sets.contains(s));
                    if let Some(s) = set {
                        seen_sets.push(s);
                    }
                    if set.is_some() || VISUAL.contains(&name) {
                        region = Some(Region {
                            depth,
                            content_start: pos,
                            set: set.copied(),
                            blank: true,
                            objects: ObjectsState::None,
                            direct: Vec::new(),
                            in_objects: Vec::new(),
                        });
                    }
                }
                None => {}
            }
            if !self_closing {
                stack.push(name);
            }
        }
    }
    if !stack.is_empty() || region.is_some() || spans.is_empty() {
        return None;
    }
    let mut text_out = String::with_capacity(text.len());
    let mut shifts = Vec::with_capacity(spans.len());
    let (mut kept_from, mut removed_newlines) = (0, 0u32);
    for (start, end) in spans {
        // spans start after a '>' and end at a '<' (blocks) or span `<!--…-->` (comments):
        // all are character boundaries
        text_out.push_str(text.get(kept_from..start)?);
        let gone = text.get(start..end)?;
        // a sum of 0/1 bytes in u32 lanes, which the compiler vectorises (`filter().count()`
        // stays a byte loop: 1 % of a gait2354 `exodyn id`)
        removed_newlines += gone.bytes().fold(0u32, |n, c| n + u32::from(c == b'\n'));
        shifts.push((text_out.len(), removed_newlines));
        kept_from = end;
    }
    text_out.push_str(text.get(kept_from..)?);
    let text = text_out;
    Some(Pruned { text, shifts, counts })
}
