//! Reading an `exodyn analyze` output folder for the commands that take `--analysis DIR`: the
//! reader lives in the pipeline ([`exodyn_pipeline::analysis_folder`]); re-exported here for
//! the commands that name it by this path.

#[allow(unused_imports)] // kept for commands of other branches that name this path
pub use exodyn_pipeline::analysis_folder::{AnalysisCycle, AnalysisFolder, read_analysis};
