//! Small helpers over `roxmltree`: children by tag, numbers with line-numbered errors.

use super::OsimError;
use crate::Vec3;
use roxmltree::{Document, Node};

/// The document being read and its name, for error messages.
pub(crate) struct Ctx<'d, 'i> {
    pub(crate) doc: &'d Document<'i>,
    pub(crate) path: &'d str,
    /// Line shifts of removed blocks (see `prune::Pruned::shifts`); empty if none.
    pub(crate) shifts: &'d [(usize, u32)],
}

impl Ctx<'_, '_> {
    /// An error on element `n`, naming its tag, `name` attribute and line.
    pub(crate) fn err(&self, n: Node, reason: &str) -> OsimError {
        let at = n.range().start;
        let before = self.shifts.partition_point(|&(offset, _)| offset <= at);
        let removed = before.checked_sub(1).and_then(|i| self.shifts.get(i)).map_or(0, |s| s.1);
        let line = self.doc.text_pos_at(at).row + removed;
        let element = match n.attribute("name") {
            Some(name) => format!("{} name=\"{name}\"", n.tag_name().name()),
            None => n.tag_name().name().to_string(),
        };
        OsimError::Element {
            path: self.path.to_string(),
            line,
            element,
            reason: reason.to_string(),
        }
    }

    /// The element's trimmed text ("" if none).
    pub(crate) fn text(&self, n: Node) -> String {
        n.text().unwrap_or("").trim().to_string()
    }

    /// The `name` attribute (required).
    pub(crate) fn name(&self, n: Node) -> Result<String, OsimError> {
        match n.attribute("name") {
            Some(s) if !s.trim().is_empty() => Ok(s.trim().to_string()),
            _ => Err(self.err(n, "has no name attribute")),
        }
    }

    /// Whitespace-separated numbers of the element's text.
    pub(crate) fn numbers(&self, n: Node) -> Result<Vec<f64>, OsimError> {
        let text = n.text().unwrap_or("");
        text.split_whitespace()
            .map(|t| {
                t.parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| self.err(n, &format!("`{t}` is not a finite number")))
            })
            .collect()
    }

    /// Exactly one number.
    pub(crate) fn number(&self, n: Node) -> Result<f64, OsimError> {
        match self.numbers(n)?.as_slice() {
            [v] => Ok(*v),
            v => Err(self.err(n, &format!("needs 1 number, found {}", v.len()))),
        }
    }

    /// Exactly three numbers.
    pub(crate) fn vec3(&self, n: Node) -> Result<Vec3, OsimError> {
        match self.numbers(n)?.as_slice() {
            [x, y, z] => Ok(Vec3::new(*x, *y, *z)),
            v => Err(self.err(n, &format!("needs 3 numbers, found {}", v.len()))),
        }
    }

    /// A boolean (`true`/`false`, any case).
    pub(crate) fn boolean(&self, n: Node) -> Result<bool, OsimError> {
        match self.text(n).to_ascii_lowercase().as_str() {
            "true" | "1" => Ok(true),
            "false" | "0" => Ok(false),
            t => Err(self.err(n, &format!("`{t}` is not true or false"))),
        }
    }
}

/// First child element with this tag.
pub(crate) fn child<'a, 'i>(n: Node<'a, 'i>, tag: &str) -> Option<Node<'a, 'i>> {
    n.children().find(|c| c.is_element() && c.has_tag_name(tag))
}

/// The element children of a set's `<objects>` (or of the node itself if it has none).
pub(crate) fn objects<'a, 'i>(set: Node<'a, 'i>) -> impl Iterator<Item = Node<'a, 'i>> {
    let holder = child(set, "objects").unwrap_or(set);
    let own = holder != set;
    holder.children().filter(move |c| c.is_element() && (own || !c.has_tag_name("groups")))
}

/// The last component of an OpenSim component path (`/bodyset/pelvis` → `pelvis`).
pub(crate) fn last_path_component(path: &str) -> &str {
    path.trim().trim_end_matches('/').rsplit('/').next().unwrap_or("")
}
