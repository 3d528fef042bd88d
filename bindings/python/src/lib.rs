//! `exodyn._exodyn`: the Python module over exodyn's Rust crates (the `exodyn` package
//! re-exports it, python/exodyn/__init__.py). One file per area: [`model`] (models and
//! rigid-body dynamics over frames), [`files`] (C3D and STO), [`analysis`] (gait analysis and
//! OpenSim inverse dynamics through `exodyn-pipeline`), [`surrogates`] (ANFIS, response
//! surfaces, optimisation), [`linkage`] and [`study`] (whole studies, for `exodyn.dask`).
//!
//! Errors become `ExodynError`s: `ExodynUsageError` for what the command line refuses as a
//! usage error (exit 2), `ExodynDataError` for rejected data (exit 1); the message is the one
//! the command line prints after `error: `, causes on `  caused by: ` lines.

use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;

mod analysis;
mod files;
mod linkage;
mod model;
mod study;
mod surrogates;

create_exception!(
    exodyn,
    ExodynError,
    PyException,
    "An error of exodyn: the message is the command line's."
);
create_exception!(
    exodyn,
    ExodynUsageError,
    ExodynError,
    "Options that exodyn refuses (the command line's usage errors, exit code 2)."
);
create_exception!(
    exodyn,
    ExodynDataError,
    ExodynError,
    "Data or a model that exodyn rejects (the command line's exit code 1)."
);

/// The command line's text of an error: the error, then each cause not already said by the
/// text before it on a `  caused by: ` line (as the CLI prints it: an error that quotes its
/// source would otherwise repeat the source's text).
pub(crate) fn message(e: &anyhow::Error) -> String {
    let mut s = e.to_string();
    for cause in e.chain().skip(1) {
        let c = cause.to_string();
        if s.contains(&c) {
            continue;
        }
        s.push_str("\n  caused by: ");
        s.push_str(&c);
    }
    s
}

/// An anyhow error as the Python exception of its kind.
pub(crate) fn to_py(e: anyhow::Error) -> PyErr {
    if e.downcast_ref::<exodyn_pipeline::UsageError>().is_some() {
        ExodynUsageError::new_err(message(&e))
    } else {
        ExodynDataError::new_err(message(&e))
    }
}

/// A usage error with `text`.
pub(crate) fn usage(text: impl Into<String>) -> PyErr {
    ExodynUsageError::new_err(text.into())
}

#[pymodule]
fn _exodyn(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("ExodynError", py.get_type::<ExodynError>())?;
    m.add("ExodynUsageError", py.get_type::<ExodynUsageError>())?;
    m.add("ExodynDataError", py.get_type::<ExodynDataError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    model::register(m)?;
    files::register(m)?;
    analysis::register(m)?;
    surrogates::register(m)?;
    linkage::register(m)?;
    study::register(m)?;
    Ok(())
}
