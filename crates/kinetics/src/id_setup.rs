//! OpenSim's Inverse Dynamics tool setup (`<InverseDynamicsTool>`, e.g.
//! `subject01_Setup_InverseDynamics.xml`): the model, coordinates, external loads, time range,
//! coordinate low-pass cut-off and output file of a run. File names are relative to the setup
//! file's folder (OpenSim resolves them so); `input_directory`, if given, is the folder of the
//! coordinates file and `results_directory` the folder of the output.

use crate::setup_xml::{Cx, SetupFileError, child, parse_doc, read_text, text};
use std::path::{Path, PathBuf};

/// The settings of an Inverse Dynamics tool setup.
#[derive(Debug, Clone, PartialEq)]
pub struct IdSetup {
    /// The tool's name.
    pub name: String,
    /// `model_file`.
    pub model_file: Option<PathBuf>,
    /// `coordinates_file` (OpenSim IK output, .mot).
    pub coordinates_file: Option<PathBuf>,
    /// `external_loads_file` (ExternalLoads XML).
    pub external_loads_file: Option<PathBuf>,
    /// `time_range` [s].
    pub time_range: Option<[f64; 2]>,
    /// `lowpass_cutoff_frequency_for_coordinates` [Hz]; `None` when absent or negative (OpenSim:
    /// no filtering).
    pub lowpass_hz: Option<f64>,
    /// `results_directory` joined with `output_gen_force_file` (default
    /// `inverse_dynamics.sto`).
    pub output_file: PathBuf,
    /// `forces_to_exclude` (e.g. `Muscles`), as written.
    pub forces_to_exclude: Vec<String>,
}

impl IdSetup {
    /// Reads a setup file; its file names are resolved against its folder.
    pub fn read(path: &Path) -> Result<Self, SetupFileError> {
        let text = read_text(path)?;
        let mut s = Self::parse(&text, &path.display().to_string())?;
        let dir = path.parent().unwrap_or(Path::new(""));
        for p in [&mut s.model_file, &mut s.coordinates_file, &mut s.external_loads_file]
            .into_iter()
            .flatten()
        {
            *p = dir.join(&*p);
        }
        s.output_file = dir.join(&s.output_file);
        Ok(s)
    }

    /// Parses a setup's text (`source` names it in messages); file names as written (the
    /// coordinates file joined to `input_directory` and the output to `results_directory`).
    pub fn parse(text_in: &str, source: &str) -> Result<Self, SetupFileError> {
        let doc = parse_doc(text_in, source)?;
        let cx = Cx { doc: &doc, path: source };
        let root = doc.root_element();
        let tool = if root.has_tag_name("InverseDynamicsTool") {
            root
        } else {
            child(root, "InverseDynamicsTool").ok_or_else(|| {
                cx.err(root, "has no <InverseDynamicsTool> (hint: is this an OpenSim Inverse Dynamics setup? Scale and IK setups are different tools)")
            })?
        };
        let dir_of = |tag: &str| cx.file(tool, tag).unwrap_or_default();
        let input_dir = dir_of("input_directory");
        let results_dir = dir_of("results_directory");
        let lowpass =
            cx.number(tool, "lowpass_cutoff_frequency_for_coordinates")?.filter(|f| *f > 0.0);
        let output =
            cx.file(tool, "output_gen_force_file").unwrap_or_else(|| "inverse_dynamics.sto".into());
        Ok(IdSetup {
            name: tool.attribute("name").unwrap_or("").to_string(),
            model_file: cx.file(tool, "model_file"),
            coordinates_file: cx.file(tool, "coordinates_file").map(|f| input_dir.join(f)),
            external_loads_file: cx.file(tool, "external_loads_file"),
            time_range: cx.range(tool, "time_range")?,
            lowpass_hz: lowpass,
            output_file: results_dir.join(output),
            forces_to_exclude: child(tool, "forces_to_exclude")
                .map(|n| text(n).split_whitespace().map(str::to_string).collect())
                .unwrap_or_default(),
        })
    }
}

#[cfg(test)]
#[path = "tests/id_setup_unit.rs"]
mod tests;
