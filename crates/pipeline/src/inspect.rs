//! What a marker file holds (`exodyn inspect FILE`): the trial of a C3D (with its parameters,
//! processor and storage) or TRC, the frames each marker misses, the readers' warnings.

use anyhow::Context;
use exodyn_mocap::Trial;
use exodyn_mocap::c3d::{C3dFile, read_c3d};
use std::path::Path;

/// The result of [`inspect`].
#[derive(Debug, Clone)]
pub struct Inspection {
    /// The trial read (markers in the file's unit, rate in Hz).
    pub trial: Trial,
    /// The C3D file (parameters, processor, storage), for a `.c3d`.
    pub c3d: Option<C3dFile>,
    /// Frames missing per marker (any coordinate NaN), in file order.
    pub gaps: Vec<(String, usize)>,
    /// The reader's warnings.
    pub warnings: Vec<String>,
}

/// Reads `file` (`.c3d` or `.trc`; another extension is a [`crate::UsageError`]).
pub fn inspect(file: &Path) -> anyhow::Result<Inspection> {
    let ext =
        file.extension().map(|e| e.to_string_lossy().to_ascii_lowercase()).unwrap_or_default();
    if ext != "c3d" && ext != "trc" {
        return Err(crate::UsageError(format!(
            "inspect reads .c3d and .trc files; {} has extension {ext:?}",
            file.display()
        ))
        .into());
    }
    let mut trc_warnings = Vec::new();
    let (trial, c3d) = if ext == "c3d" {
        let f = read_c3d(file)?;
        (f.trial.clone(), Some(f))
    } else {
        let (t, meta) = exodyn_mocap::trc::read_trc(file)
            .with_context(|| format!("cannot inspect {}", file.display()))?;
        trc_warnings = meta.warnings;
        (t, None)
    };
    let gaps = gaps(&trial);
    let warnings = c3d.as_ref().map(|f| f.warnings.clone()).unwrap_or(trc_warnings);
    Ok(Inspection { trial, c3d, gaps, warnings })
}

/// Frames missing per marker (NaN coordinates), in file order.
fn gaps(t: &Trial) -> Vec<(String, usize)> {
    let m = &t.markers;
    let n = m.n_markers();
    let mut missing = vec![0usize; n];
    for f in 0..m.n_frames {
        for (k, miss) in missing.iter_mut().enumerate() {
            // a frame misses the marker when any of its coordinates is missing
            let xyz = m.xyz.get((f * n + k) * 3..(f * n + k) * 3 + 3);
            if xyz.is_none_or(|c| c.iter().any(|x| x.is_nan())) {
                *miss += 1;
            }
        }
    }
    m.labels.iter().cloned().zip(missing).collect()
}
