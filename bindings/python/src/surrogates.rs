//! Surrogates: ANFIS (`anfis_fit`, `Anfis.predict`, the JSON of `exodyn anfis train`) and
//! response surfaces (`rsm_fit`, `Surfaces.predict`, the JSON of `exodyn rsm fit`), both through
//! the library code the command line runs (`exodyn_pipeline::anfis_fit`,
//! `exodyn_pipeline::rsm_fit`).

use exodyn_pipeline::anfis_fit::{AnfisFitOptions, Structure, anfis_fit as fit};
use exodyn_surrogate::anfis::file::ModelFile as AnfisFile;
use exodyn_surrogate::anfis::{Dataset, LseMethod, MfKind};
use exodyn_surrogate::rsm::ModelFile as RsmFile;
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::{to_py, usage};

/// `x` as a C-contiguous float64 array `(rows, width)` (1-D: one row).
fn rows<'py>(
    py: Python<'py>,
    x: &Bound<'py, PyAny>,
    width: usize,
    what: &str,
) -> PyResult<PyReadonlyArray2<'py, f64>> {
    let np = py.import("numpy")?;
    let a = np.call_method1("ascontiguousarray", (x, "float64"))?;
    let a = if a.getattr("ndim")?.extract::<usize>()? == 1 {
        a.call_method1("reshape", (-1, width.max(1)))?
    } else {
        a
    };
    let arr: PyReadonlyArray2<'py, f64> = a.extract()?;
    if arr.shape()[1] != width {
        return Err(usage(format!(
            "{what}: {} columns, the model has {width} inputs",
            arr.shape()[1]
        )));
    }
    Ok(arr)
}

/// A dataset of columns `x` ``(samples, inputs)`` and `y` ``(samples,)``.
fn dataset(
    py: Python<'_>,
    x: &Bound<'_, PyAny>,
    y: &Bound<'_, PyAny>,
    inputs: &[String],
    output: &str,
) -> PyResult<Dataset> {
    let x = rows(py, x, inputs.len(), "X")?;
    let n = x.shape()[0];
    let xs = x.as_slice()?;
    let cols: Vec<Vec<f64>> =
        (0..inputs.len()).map(|j| (0..n).map(|i| xs[i * inputs.len() + j]).collect()).collect();
    let np = py.import("numpy")?;
    let y: Vec<f64> = np
        .call_method1("ascontiguousarray", (y, "float64"))?
        .call_method1("reshape", (-1,))?
        .call_method0("tolist")?
        .extract()?;
    Dataset::from_columns(inputs.to_vec(), &cols, output.to_string(), y)
        .map_err(|e| to_py(anyhow::Error::from(e).context("rejected")))
}

/// A trained ANFIS (Takagi–Sugeno, first order), as ``exodyn anfis train`` writes it.
#[pyclass(name = "Anfis", module = "exodyn", frozen)]
pub struct PyAnfis {
    file: AnfisFile,
}

#[pymethods]
impl PyAnfis {
    /// Reads a model file of ``exodyn anfis train`` (JSON text).
    #[staticmethod]
    fn from_json(text: &str) -> PyResult<Self> {
        let file = AnfisFile::from_json(text).map_err(|e| to_py(e.into()))?;
        Ok(PyAnfis { file })
    }

    /// The model file (JSON, without provenance), readable by ``exodyn anfis predict``.
    fn to_json(&self) -> String {
        self.file.to_json()
    }

    /// Input names, in the order of the columns of ``X``.
    #[getter]
    fn inputs(&self) -> Vec<String> {
        self.file.model.input_names().to_vec()
    }

    /// Output name.
    #[getter]
    fn output(&self) -> String {
        self.file.model.output().to_string()
    }

    /// Number of rules.
    #[getter]
    fn n_rules(&self) -> usize {
        self.file.model.n_rules()
    }

    /// Training RMSE (output unit), or None for a model without a training record.
    #[getter]
    fn train_rmse(&self) -> Option<f64> {
        self.file.training.as_ref().map(|t| t.train_rmse)
    }

    /// Checking RMSE (output unit), or None.
    #[getter]
    fn check_rmse(&self) -> Option<f64> {
        self.file.training.as_ref().and_then(|t| t.check_rmse)
    }

    /// Predictions for the rows of ``X`` ``(samples, inputs)`` (inputs in the training units),
    /// ``(samples,)`` in the output's unit.
    fn predict<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let m = &self.file.model;
        let k = m.input_names().len();
        let x = rows(py, x, k, "X")?;
        let xs = x.as_slice()?;
        let y: Vec<f64> = py.detach(|| xs.chunks(k).map(|r| m.eval(r)).collect());
        Ok(PyArray1::from_vec(py, y))
    }
}

/// Trains an ANFIS as ``exodyn anfis train`` does, on ``X`` ``(samples, inputs)`` and ``y``
/// ``(samples,)``: structure ``mfs`` (grid: membership functions per input), or
/// ``cluster_radius`` (subtractive clustering), or ``fcm`` (fuzzy c-means clusters);
/// ``mf`` "bell" or "gaussian"; ``lse`` "normal", "qr" or "recursive"; ``check``: checking data
/// ``(X, y)`` (the model of least checking error is kept); ``seed`` for fuzzy c-means.
#[pyfunction]
#[pyo3(signature = (
    x, y, inputs, output, *, check = None, mfs = None, cluster_radius = None, fcm = None,
    mf = "bell", epochs = 100, step_size = 0.01, lse = "normal", prune = false,
    prune_tolerance = 0.1, seed = 0
))]
#[allow(clippy::too_many_arguments)] // the command line's options, as keywords
fn anfis_fit(
    py: Python<'_>,
    x: &Bound<'_, PyAny>,
    y: &Bound<'_, PyAny>,
    inputs: Vec<String>,
    output: String,
    check: Option<(Bound<'_, PyAny>, Bound<'_, PyAny>)>,
    mfs: Option<Vec<usize>>,
    cluster_radius: Option<f64>,
    fcm: Option<usize>,
    mf: &str,
    epochs: usize,
    step_size: f64,
    lse: &str,
    prune: bool,
    prune_tolerance: f64,
    seed: u64,
) -> PyResult<PyAnfis> {
    if inputs.contains(&output) {
        return Err(usage(format!("--output '{output}' is also an input")));
    }
    let kind = match mf {
        "bell" => MfKind::Bell,
        "gaussian" => MfKind::Gaussian,
        other => return Err(usage(format!("mf {other}: bell or gaussian"))),
    };
    let lse = match lse {
        "normal" => LseMethod::NormalEquations,
        "qr" => LseMethod::Qr,
        "recursive" => LseMethod::Recursive { gamma: 1e6 },
        other => return Err(usage(format!("lse {other}: normal, qr or recursive"))),
    };
    let structure = match (cluster_radius, fcm, mfs) {
        (Some(_), Some(_), _) | (Some(_), _, Some(_)) | (_, Some(_), Some(_)) => {
            return Err(usage("give one of mfs, cluster_radius and fcm"));
        }
        (Some(r), _, _) => Structure::Clusters(r),
        (None, Some(c), _) => Structure::Fcm(c),
        (None, None, m) => Structure::Grid(m.unwrap_or_else(|| vec![3])),
    };
    let data = dataset(py, x, y, &inputs, &output)?;
    let check = match &check {
        Some((xc, yc)) => Some(dataset(py, xc, yc, &inputs, &output)?),
        None => None,
    };
    let opts =
        AnfisFitOptions { structure, kind, epochs, step_size, lse, prune, prune_tolerance, seed };
    let r = py.detach(|| fit(&data, check.as_ref(), &opts, "the data")).map_err(to_py)?;
    Ok(PyAnfis { file: AnfisFile::new(r.model, Some(r.info)) })
}

/// Response surfaces fitted to design points, one per output, as ``exodyn rsm fit`` writes them.
#[pyclass(name = "Surfaces", module = "exodyn", frozen)]
pub struct PySurfaces {
    file: RsmFile,
}

#[pymethods]
impl PySurfaces {
    /// Reads a model file of ``exodyn rsm fit`` (JSON text).
    #[staticmethod]
    fn from_json(text: &str) -> PyResult<Self> {
        let file = RsmFile::from_json(text).map_err(|e| to_py(e.into()))?;
        Ok(PySurfaces { file })
    }

    /// The model file (JSON), readable by ``exodyn optimize``.
    fn to_json(&self) -> String {
        self.file.to_json()
    }

    /// Input names (the columns of ``X``).
    #[getter]
    fn inputs(&self) -> Vec<String> {
        self.file.inputs.clone()
    }

    /// Output names (the columns of ``predict``'s result).
    #[getter]
    fn outputs(&self) -> Vec<String> {
        self.file.outputs.clone()
    }

    /// Kind of each output's surface ("polynomial" or "kriging").
    #[getter]
    fn kinds(&self) -> Vec<&'static str> {
        self.file.models.iter().map(|m| m.kind()).collect()
    }

    /// Predictions for the rows of ``X`` ``(points, inputs)`` in the data's units:
    /// ``(points, outputs)``.
    fn predict<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let k = self.file.inputs.len();
        let x = rows(py, x, k, "X")?;
        let (n, m) = (x.shape()[0], self.file.models.len());
        let xs = x.as_slice()?;
        let models = &self.file.models;
        let out: Vec<f64> = py.detach(|| {
            let mut out = Vec::with_capacity(n * m);
            for r in xs.chunks(k) {
                out.extend(models.iter().map(|s| s.surrogate().predict(r)));
            }
            out
        });
        Ok(PyArray1::from_vec(py, out).reshape([n, m])?)
    }
}

/// Fits response surfaces as ``exodyn rsm fit`` does, to the CSV ``data`` (a path; header row):
/// ``model`` "linear", "interactions", "quadratic", "terms" (with ``terms``) or "kriging";
/// ``transform`` "none", "box-cox" or "yeo-johnson" (``lambda_`` fixed, or estimated by
/// ``lambda_method`` "marginal" or "regression").
#[pyfunction]
#[pyo3(signature = (
    data, inputs, outputs, model = "quadratic", *, terms = None, transform = "none",
    lambda_ = None, lambda_method = "marginal"
))]
#[allow(clippy::too_many_arguments)] // the command line's options, as keywords
fn rsm_fit(
    py: Python<'_>,
    data: std::path::PathBuf,
    inputs: Vec<String>,
    outputs: Vec<String>,
    model: &str,
    terms: Option<String>,
    transform: &str,
    lambda_: Option<f64>,
    lambda_method: &str,
) -> PyResult<PySurfaces> {
    let spec = exodyn_pipeline::rsm_fit::parse_transform(transform, lambda_, lambda_method)
        .map_err(|e| to_py(e.into()))?;
    let file = py
        .detach(|| -> anyhow::Result<RsmFile> {
            let text = std::fs::read_to_string(&data).map_err(|e| {
                anyhow::Error::from(e).context(format!("cannot read {}", data.display()))
            })?;
            exodyn_pipeline::rsm_fit::fit_all_with(
                &text,
                &data.display().to_string(),
                &inputs,
                &outputs,
                model,
                terms.as_deref(),
                &spec,
            )
        })
        .map_err(to_py)?;
    Ok(PySurfaces { file })
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyAnfis>()?;
    m.add_class::<PySurfaces>()?;
    m.add_function(wrap_pyfunction!(anfis_fit, m)?)?;
    m.add_function(wrap_pyfunction!(rsm_fit, m)?)?;
    Ok(())
}
