//! Whole studies (`exodyn batch`) piece by piece, for scale-out schedulers (the Python
//! `exodyn.dask.run_study`): the study's trial ids, one trial run into an output folder, and
//! the merge of the committed trial sets into the study's tables (`exodyn batch merge`).

use std::path::PathBuf;

use exodyn_study::Study;
use exodyn_study::trial_run::Outcome;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::to_py;

/// The trial ids (``SUBJECT/STEM``) of the study ``manifest`` (a STUDY.toml), in study order.
#[pyfunction]
fn study_trials(py: Python<'_>, manifest: PathBuf) -> PyResult<Vec<String>> {
    py.detach(|| -> anyhow::Result<Vec<String>> {
        Ok(Study::load(&manifest)?.jobs()?.into_iter().map(|j| j.id).collect())
    })
    .map_err(to_py)
}

/// Runs trial ``trial`` of study ``manifest`` into ``output`` (``output/trials/SUBJECT/STEM/``,
/// as ``exodyn batch`` does; skipped when its committed outputs have the current inputs).
/// Returns ``"done"``, ``"skipped"`` or ``"failed: <error>"`` (the error is also in the
/// trial's ``trial.json`` and, after the merge, in ``errors.csv``).
#[pyfunction]
fn study_run_trial(
    py: Python<'_>,
    manifest: PathBuf,
    trial: String,
    output: PathBuf,
) -> PyResult<String> {
    py.detach(|| -> anyhow::Result<String> {
        let study = Study::load(&manifest)?;
        Ok(match exodyn_study::run_one(&study, &trial, &output)? {
            Outcome::Done => "done".into(),
            Outcome::Skipped => "skipped".into(),
            Outcome::Failed(e) => format!("failed: {e}"),
        })
    })
    .map_err(to_py)
}

/// The study's tables from the trial sets in ``folders``, written as ``output/study/``
/// (``exodyn batch merge``). Returns ``{"trials", "ok", "failed" (list of {"trial", "error"}),
/// "rows", "folder"}``.
#[pyfunction]
fn study_merge<'py>(
    py: Python<'py>,
    manifest: PathBuf,
    folders: Vec<PathBuf>,
    output: PathBuf,
) -> PyResult<Bound<'py, PyDict>> {
    let s = py
        .detach(|| -> anyhow::Result<_> {
            let study = Study::load(&manifest)?;
            exodyn_study::merge(&study, &folders, &output)
        })
        .map_err(to_py)?;
    let d = PyDict::new(py);
    d.set_item("trials", s.trials)?;
    d.set_item("ok", s.ok)?;
    let failed = pyo3::types::PyList::empty(py);
    for e in &s.failed {
        let f = PyDict::new(py);
        f.set_item("trial", &e.id)?;
        f.set_item("error", &e.error)?;
        failed.append(f)?;
    }
    d.set_item("failed", failed)?;
    d.set_item("rows", s.rows)?;
    d.set_item("folder", s.folder.display().to_string())?;
    Ok(d)
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(study_trials, m)?)?;
    m.add_function(wrap_pyfunction!(study_run_trial, m)?)?;
    m.add_function(wrap_pyfunction!(study_merge, m)?)?;
    Ok(())
}
