//! OpenSim `ExternalLoads` XML files: the external forces applied to bodies, bound to the columns
//! of their data file (a `.mot`/`.sto` table read with `exodyn_mocap`).
//!
//! Each `ExternalForce` names the body it acts on (`applied_to_body`), the frames its force and
//! point are expressed in (`force_expressed_in_body`, `point_expressed_in_body`), and column
//! prefixes in the data file (`force_identifier` → 3 columns `<id>x <id>y <id>z` [N],
//! `point_identifier` → the point [m], `torque_identifier` → a free torque [N m]). OpenSim binds
//! an identifier to the columns whose labels start with it; exactly three must match.

use exodyn_mocap::Table;
use roxmltree::{Document, Node};
use std::path::{Path, PathBuf};

/// Why an external-loads file or its binding was rejected.
#[derive(Debug, thiserror::Error)]
pub enum ExternalLoadsError {
    /// The file could not be read.
    #[error("{path}: cannot read the file: {source}")]
    Io {
        /// The file.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// Not well-formed XML.
    #[error("{path}: not well-formed XML: {message}")]
    Xml {
        /// The file.
        path: String,
        /// Parser message.
        message: String,
    },
    /// An element is missing or malformed.
    #[error("{path}:{line}: <{element}>: {reason}")]
    Element {
        /// The file.
        path: String,
        /// Line (1-based).
        line: u32,
        /// The element.
        element: String,
        /// What is wrong.
        reason: String,
    },
    /// An identifier does not match exactly three columns of the data file.
    #[error(
        "external force `{force}`: {what} identifier `{identifier}` matches {found} columns of the data file {columns:?}, 3 needed (hint: the identifier is a column prefix such as `ground_force_v`)"
    )]
    Columns {
        /// The force.
        force: String,
        /// "force", "point" or "torque".
        what: &'static str,
        /// The identifier.
        identifier: String,
        /// How many columns matched.
        found: usize,
        /// The columns that matched.
        columns: Vec<String>,
    },
    /// The force applies neither a force nor a torque.
    #[error("external force `{force}`: gives neither a force nor a torque identifier")]
    NothingApplied {
        /// The force.
        force: String,
    },
}

/// One `ExternalForce` as written in the file.
#[derive(Debug, Clone, PartialEq)]
pub struct ExternalForceSpec {
    /// The force's name.
    pub name: String,
    /// Body it acts on.
    pub applied_to_body: String,
    /// Frame (body or `ground`) its force and torque components are expressed in.
    pub force_expressed_in_body: String,
    /// Frame (body or `ground`) its point is expressed in.
    pub point_expressed_in_body: String,
    /// Column prefix of the force [N] (empty: no force).
    pub force_identifier: String,
    /// Column prefix of the point of application [m] (empty: the body origin).
    pub point_identifier: String,
    /// Column prefix of the torque [N m] (empty: none).
    pub torque_identifier: String,
    /// `data_source_name` as given (informative).
    pub data_source_name: String,
    /// Line of the element in the file.
    pub line: u32,
}

/// An `ExternalLoads` file.
#[derive(Debug, Clone, PartialEq)]
pub struct ExternalLoadsSpec {
    /// The loads' name.
    pub name: String,
    /// The enabled external forces, in file order.
    pub forces: Vec<ExternalForceSpec>,
    /// Names of forces marked `isDisabled` (not applied).
    pub disabled: Vec<String>,
    /// The data file (`datafile`), resolved against the XML file's folder.
    pub datafile: Option<PathBuf>,
    /// `external_loads_model_kinematics_file`, if given (resolved like `datafile`).
    pub kinematics_file: Option<PathBuf>,
    /// `lowpass_cutoff_frequency_for_load_kinematics` [Hz], if given and positive.
    pub lowpass_hz_for_load_kinematics: Option<f64>,
}

/// Columns of the data table bound to one force (x, y, z indices).
#[derive(Debug, Clone, PartialEq)]
pub struct BoundForce {
    /// The force as written.
    pub spec: ExternalForceSpec,
    /// Force columns [N].
    pub force: Option<[usize; 3]>,
    /// Point columns [m].
    pub point: Option<[usize; 3]>,
    /// Torque columns [N m].
    pub torque: Option<[usize; 3]>,
}

impl ExternalLoadsSpec {
    /// Reads an `ExternalLoads` XML file.
    pub fn read(path: &Path) -> Result<Self, ExternalLoadsError> {
        let shown = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|source| ExternalLoadsError::Io { path: shown, source })?;
        Self::parse_at(&text, path)
    }

    /// Parses the text of the `ExternalLoads` file at `path` (already read, e.g. to digest the
    /// same bytes); its data and kinematics file names are resolved against `path`'s folder,
    /// as [`ExternalLoadsSpec::read`] does.
    pub fn parse_at(text: &str, path: &Path) -> Result<Self, ExternalLoadsError> {
        let mut spec = Self::parse(text, &path.display().to_string())?;
        let dir = path.parent().unwrap_or(Path::new(""));
        spec.datafile = spec.datafile.map(|f| dir.join(f));
        spec.kinematics_file = spec.kinematics_file.map(|f| dir.join(f));
        Ok(spec)
    }

    /// Parses the text of an `ExternalLoads` file (`source` names it in messages); file names
    /// are left as written.
    pub fn parse(text: &str, source: &str) -> Result<Self, ExternalLoadsError> {
        let doc = Document::parse(text).map_err(|e| ExternalLoadsError::Xml {
            path: source.to_string(),
            message: e.to_string(),
        })?;
        let err = |n: Node, reason: &str| ExternalLoadsError::Element {
            path: source.to_string(),
            line: doc.text_pos_at(n.range().start).row,
            element: n.tag_name().name().to_string(),
            reason: reason.to_string(),
        };
        let root = doc.root_element();
        let loads = if root.has_tag_name("ExternalLoads") {
            root
        } else {
            child(root, "ExternalLoads")
                .ok_or_else(|| err(root, "has no <ExternalLoads> element"))?
        };
        let text_of = |n: Node, tag: &str| child(n, tag).map(node_text).unwrap_or_default();
        let file_of = |tag: &str| {
            let t = text_of(loads, tag);
            (!t.is_empty() && t != "Unassigned").then(|| PathBuf::from(t))
        };
        let holder = child(loads, "objects").unwrap_or(loads);
        let mut forces = Vec::new();
        let mut disabled = Vec::new();
        for f in holder.children().filter(|c| c.is_element() && c.has_tag_name("ExternalForce")) {
            let name = f.attribute("name").unwrap_or("").trim().to_string();
            let is_disabled =
                matches!(text_of(f, "isDisabled").to_ascii_lowercase().as_str(), "true" | "1")
                    || matches!(text_of(f, "appliesForce").to_ascii_lowercase().as_str(), "false");
            if is_disabled {
                disabled.push(name);
                continue;
            }
            let body = text_of(f, "applied_to_body");
            if body.is_empty() {
                return Err(err(
                    f,
                    "has no <applied_to_body> (hint: name the body the load acts on)",
                ));
            }
            let ground_default = |t: String| if t.is_empty() { "ground".to_string() } else { t };
            let spec = ExternalForceSpec {
                name,
                applied_to_body: body,
                force_expressed_in_body: ground_default(text_of(f, "force_expressed_in_body")),
                point_expressed_in_body: ground_default(text_of(f, "point_expressed_in_body")),
                force_identifier: text_of(f, "force_identifier"),
                point_identifier: text_of(f, "point_identifier"),
                torque_identifier: text_of(f, "torque_identifier"),
                data_source_name: text_of(f, "data_source_name"),
                line: doc.text_pos_at(f.range().start).row,
            };
            if spec.force_identifier.is_empty() && spec.torque_identifier.is_empty() {
                return Err(err(f, "gives neither <force_identifier> nor <torque_identifier>"));
            }
            forces.push(spec);
        }
        let lowpass = child(loads, "lowpass_cutoff_frequency_for_load_kinematics")
            .and_then(|n| node_text(n).parse::<f64>().ok())
            .filter(|v| *v > 0.0 && v.is_finite());
        Ok(ExternalLoadsSpec {
            name: loads.attribute("name").unwrap_or("").to_string(),
            forces,
            disabled,
            datafile: file_of("datafile"),
            kinematics_file: file_of("external_loads_model_kinematics_file"),
            lowpass_hz_for_load_kinematics: lowpass,
        })
    }

    /// Binds every force's identifiers to columns of `table` (OpenSim's rule: the columns whose
    /// labels start with the identifier, exactly three, ordered x, y, z by their last letter
    /// when they end in x/y/z, else in column order).
    pub fn bind(&self, table: &Table) -> Result<Vec<BoundForce>, ExternalLoadsError> {
        let mut out = Vec::with_capacity(self.forces.len());
        for f in &self.forces {
            let find =
                |id: &str, what: &'static str| -> Result<Option<[usize; 3]>, ExternalLoadsError> {
                    if id.is_empty() {
                        return Ok(None);
                    }
                    let mut hits: Vec<usize> = table
                        .columns
                        .iter()
                        .enumerate()
                        .filter(|(_, c)| c.trim().starts_with(id))
                        .map(|(i, _)| i)
                        .collect();
                    if let [a, b, c] = hits[..] {
                        let axis = |i: usize| match table.columns[i].trim().chars().last() {
                            Some('x' | 'X') => 0,
                            Some('y' | 'Y') => 1,
                            Some('z' | 'Z') => 2,
                            _ => 3,
                        };
                        let mut idx = [a, b, c];
                        if idx.iter().map(|&i| axis(i)).collect::<Vec<_>>().iter().all(|&k| k < 3) {
                            idx.sort_by_key(|&i| axis(i));
                        }
                        return Ok(Some(idx));
                    }
                    hits.truncate(8);
                    Err(ExternalLoadsError::Columns {
                        force: f.name.clone(),
                        what,
                        identifier: id.to_string(),
                        found: hits.len(),
                        columns: hits.iter().map(|&i| table.columns[i].clone()).collect(),
                    })
                };
            let force = find(&f.force_identifier, "force")?;
            let torque = find(&f.torque_identifier, "torque")?;
            if force.is_none() && torque.is_none() {
                return Err(ExternalLoadsError::NothingApplied { force: f.name.clone() });
            }
            let point = if force.is_some() { find(&f.point_identifier, "point")? } else { None };
            out.push(BoundForce { spec: f.clone(), force, point, torque });
        }
        Ok(out)
    }
}

fn child<'a, 'i>(n: Node<'a, 'i>, tag: &str) -> Option<Node<'a, 'i>> {
    n.children().find(|c| c.is_element() && c.has_tag_name(tag))
}

fn node_text(n: Node) -> String {
    n.text().unwrap_or("").trim().to_string()
}

#[cfg(test)]
#[path = "tests/external_loads_unit.rs"]
mod tests;
