//! Motion files: `read_c3d` (a trial with numpy arrays, labels, rates, plates, events),
//! `plate_loads` (the ground reaction of each force plate, as `exodyn grf` computes it),
//! `read_sto` / `write_sto` (OpenSim .sto/.mot tables).

use std::path::PathBuf;

use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::{to_py, usage};

/// `values` as a numpy array of `shape` (no copy: the vector becomes the array's buffer).
pub(crate) fn array<'py>(
    py: Python<'py>,
    values: Vec<f64>,
    shape: &[usize],
) -> PyResult<Bound<'py, PyAny>> {
    let a = PyArray1::from_vec(py, values);
    if shape.len() == 1 {
        return Ok(a.into_any());
    }
    Ok(a.reshape(shape)?.into_any())
}

/// A motion-capture trial read from a C3D file. Arrays are numpy, in the file's units.
#[pyclass(name = "Trial", module = "exodyn", frozen)]
pub struct PyTrial {
    pub(crate) trial: exodyn_mocap::Trial,
    /// The file read.
    #[pyo3(get)]
    pub(crate) path: PathBuf,
    /// Marker coordinates ``(frames, markers, 3)`` in ``point_unit``; gaps are NaN.
    #[pyo3(get)]
    markers: Py<PyAny>,
    /// Marker residuals ``(frames, markers)`` (negative or NaN: invalid point), or None.
    #[pyo3(get)]
    residuals: Py<PyAny>,
    /// Analog channels ``(samples, channels)`` in physical units (``analog_units``), or None.
    #[pyo3(get)]
    analogs: Py<PyAny>,
    /// Warnings of the reader.
    #[pyo3(get)]
    warnings: Vec<String>,
}

#[pymethods]
impl PyTrial {
    /// Marker labels, in file order.
    #[getter]
    fn labels(&self) -> Vec<String> {
        self.trial.markers.labels.clone()
    }

    /// Point (marker) frame rate [Hz].
    #[getter]
    fn rate(&self) -> f64 {
        self.trial.rate_hz
    }

    /// Number of marker frames.
    #[getter]
    fn n_frames(&self) -> usize {
        self.trial.markers.n_frames
    }

    /// Number of the first frame, as the file counts (C3D counts from 1).
    #[getter]
    fn first_frame(&self) -> usize {
        self.trial.first_frame
    }

    /// Unit of the marker coordinates: "mm", "cm" or "m".
    #[getter]
    fn point_unit(&self) -> &'static str {
        self.trial.point_units.symbol()
    }

    /// Factor from ``point_unit`` to metres.
    #[getter]
    fn to_metres(&self) -> f64 {
        self.trial.to_metres()
    }

    /// Analog sample rate [Hz], or None without analogs.
    #[getter]
    fn analog_rate(&self) -> Option<f64> {
        self.trial.analogs.as_ref().map(|a| a.rate_hz)
    }

    /// Analog channel labels (empty without analogs).
    #[getter]
    fn analog_labels(&self) -> Vec<String> {
        self.trial.analogs.as_ref().map_or_else(Vec::new, |a| a.labels.clone())
    }

    /// Physical unit of each analog channel (e.g. "N", "Nmm", "V").
    #[getter]
    fn analog_units(&self) -> Vec<String> {
        self.trial.analogs.as_ref().map_or_else(Vec::new, |a| a.units.clone())
    }

    /// Force platforms as dicts: ``type`` (1–4), ``corners`` ``(4, 3)`` and ``origin`` ``(3,)``
    /// in ``point_unit``, ``channels`` (0-based analog indices), ``cal_matrix`` (type 4).
    #[getter]
    fn plates<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let out = PyList::empty(py);
        for p in &self.trial.force_plates {
            let d = PyDict::new(py);
            d.set_item("type", p.plate_type)?;
            d.set_item("corners", array(py, p.corners.concat(), &[4, 3])?)?;
            d.set_item("origin", array(py, p.origin.to_vec(), &[3])?)?;
            d.set_item("channels", p.channels.clone())?;
            let k = p.channels.len();
            let cal = if p.cal_matrix.is_empty() {
                py.None().into_bound(py)
            } else {
                array(py, p.cal_matrix.clone(), &[k, k])?
            };
            d.set_item("cal_matrix", cal)?;
            out.append(d)?;
        }
        Ok(out)
    }

    /// Events as dicts: ``label``, ``context`` ("Left", "Right" or ""), ``time`` [s].
    #[getter]
    fn events<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let out = PyList::empty(py);
        for e in &self.trial.events {
            let d = PyDict::new(py);
            d.set_item("label", &e.label)?;
            d.set_item("context", &e.context)?;
            d.set_item("time", e.time_s)?;
            out.append(d)?;
        }
        Ok(out)
    }

    /// Subject metadata (name, mass, height when the file has them).
    #[getter]
    fn subject<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (k, v) in &self.trial.subject {
            d.set_item(k, v)?;
        }
        Ok(d)
    }

    /// The ground reaction of each force plate on the body, as ``exodyn grf`` computes it
    /// (lab frame, SI): dicts with ``rate`` [Hz], ``force`` ``(samples, 3)`` [N], ``moment``
    /// about the plate's surface centre ``(samples, 3)`` [N m], ``cop`` ``(samples, 3)`` [m]
    /// and ``free_moment`` about the COP along the plate normal ``(samples, 3)`` [N m] (NaN
    /// where the vertical force is below ``threshold`` [N]), ``centre`` [m], ``type``.
    #[pyo3(signature = (threshold = 20.0, subtract_zero = true))]
    fn plate_loads<'py>(
        &self,
        py: Python<'py>,
        threshold: f64,
        subtract_zero: bool,
    ) -> PyResult<Bound<'py, PyList>> {
        let opts = exodyn_mocap::forceplate::PlateOptions { threshold_n: threshold, subtract_zero };
        let trial = &self.trial;
        let (loads, _warnings) = py
            .detach(|| exodyn_mocap::forceplate::all_plate_loads(trial, &opts))
            .map_err(|e| to_py(anyhow::Error::from(e).context(self.path.display().to_string())))?;
        let out = PyList::empty(py);
        for l in loads {
            let n = l.force_n.len();
            let d = PyDict::new(py);
            d.set_item("type", l.plate_type)?;
            d.set_item("rate", l.rate_hz)?;
            d.set_item("centre", array(py, l.centre_m.to_vec(), &[3])?)?;
            d.set_item("force", array(py, l.force_n.concat(), &[n, 3])?)?;
            d.set_item("moment", array(py, l.moment_nm.concat(), &[n, 3])?)?;
            d.set_item("cop", array(py, l.cop_m.concat(), &[n, 3])?)?;
            d.set_item("free_moment", array(py, l.free_moment_nm.concat(), &[n, 3])?)?;
            out.append(d)?;
        }
        Ok(out)
    }

    fn __repr__(&self) -> String {
        format!(
            "Trial({:?}, {} frames at {} Hz, {} markers, {} plates)",
            self.path.display().to_string(),
            self.trial.markers.n_frames,
            self.trial.rate_hz,
            self.trial.markers.labels.len(),
            self.trial.force_plates.len()
        )
    }
}

/// Reads a C3D file (any processor type, integer or float data) into a ``Trial``: markers
/// ``(frames, markers, 3)`` in the file's point unit, analogs ``(samples, channels)`` in
/// physical units, labels, rates, force plates, events. The GIL is released while reading.
#[pyfunction]
fn read_c3d(py: Python<'_>, path: PathBuf) -> PyResult<PyTrial> {
    let f = py
        .detach(|| exodyn_mocap::c3d::read_c3d(&path))
        .map_err(|e| to_py(anyhow::Error::from(e)))?;
    let mut t = f.trial;
    let (n, k) = (t.markers.n_frames, t.markers.labels.len());
    // The marker buffers become the arrays (no copy); the analogs stay for `plate_loads`.
    let markers = array(py, std::mem::take(&mut t.markers.xyz), &[n, k, 3])?.unbind();
    let residuals = if t.markers.residuals.is_empty() {
        py.None()
    } else {
        array(py, std::mem::take(&mut t.markers.residuals), &[n, k])?.unbind()
    };
    let analogs = match &t.analogs {
        Some(a) => array(py, a.values.clone(), &[a.n_samples, a.labels.len()])?.unbind(),
        None => py.None(),
    };
    Ok(PyTrial { trial: t, path, markers, residuals, analogs, warnings: f.warnings })
}

/// Reads an OpenSim table (.sto or .mot, either header style; .csv as ``exodyn convert`` writes
/// it): a dict with ``name``, ``time`` [s] ``(rows,)``, ``columns``, ``data`` ``(rows,
/// columns)`` in the file's units (degrees where ``in_degrees``), ``header`` (key/value).
#[pyfunction]
fn read_sto<'py>(py: Python<'py>, path: PathBuf) -> PyResult<Bound<'py, PyDict>> {
    let t = py
        .detach(|| exodyn_mocap::io::read_table(&path))
        .map_err(|e| to_py(anyhow::Error::from(e)))?;
    table_dict(py, t)
}

/// A table as the dict of [`read_sto`].
pub(crate) fn table_dict(py: Python<'_>, t: exodyn_mocap::Table) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    let (rows, cols) = (t.time.len(), t.columns.len());
    d.set_item("name", &t.name)?;
    d.set_item("columns", &t.columns)?;
    d.set_item("in_degrees", t.in_degrees)?;
    let header = PyDict::new(py);
    for (k, v) in &t.header {
        header.set_item(k, v)?;
    }
    d.set_item("header", header)?;
    d.set_item("time", array(py, t.time, &[rows])?)?;
    d.set_item("data", array(py, t.data, &[rows, cols])?)?;
    Ok(d)
}

/// Writes an OpenSim .sto: ``time`` ``(rows,)`` [s], ``data`` ``(rows, columns)``, column
/// labels ``columns``; ``in_degrees`` as the header says; provenance lines in the header.
/// Refuses to replace ``path`` unless ``force``. Written atomically (temporary file, rename).
#[pyfunction]
#[pyo3(signature = (path, time, data, columns, name = "exodyn table", in_degrees = false, force = false))]
#[allow(clippy::too_many_arguments)] // the table's parts, as Python gives them
fn write_sto(
    py: Python<'_>,
    path: PathBuf,
    time: &Bound<'_, PyAny>,
    data: &Bound<'_, PyAny>,
    columns: Vec<String>,
    name: &str,
    in_degrees: bool,
    force: bool,
) -> PyResult<()> {
    let np = py.import("numpy")?;
    let time: Vec<f64> = np
        .call_method1("ascontiguousarray", (time, "float64"))?
        .call_method0("tolist")?
        .extract()?;
    let data = np.call_method1("ascontiguousarray", (data, "float64"))?;
    let data = data.call_method1("reshape", (time.len(), -1))?;
    let width: usize = data.getattr("shape")?.get_item(1)?.extract()?;
    if width != columns.len() {
        return Err(usage(format!(
            "write_sto: {} columns of data, {} labels",
            width,
            columns.len()
        )));
    }
    let flat: Vec<f64> = data.call_method1("reshape", (-1,))?.call_method0("tolist")?.extract()?;
    let mut table = exodyn_mocap::Table::new(name, columns, in_degrees);
    for (r, t) in time.iter().enumerate() {
        table.push_row(*t, &flat[r * width..(r + 1) * width]).map_err(|e| to_py(e.into()))?;
    }
    let prov = exodyn_report::Provenance::for_this_run();
    py.detach(|| -> anyhow::Result<()> {
        let text = exodyn_mocap::write_sto(&table, &prov.sto_lines())?;
        exodyn_report::write_atomic(&path, text.as_bytes(), force)?;
        Ok(())
    })
    .map_err(to_py)
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyTrial>()?;
    m.add_function(wrap_pyfunction!(read_c3d, m)?)?;
    m.add_function(wrap_pyfunction!(read_sto, m)?)?;
    m.add_function(wrap_pyfunction!(write_sto, m)?)?;
    Ok(())
}
