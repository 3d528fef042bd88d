//! Surrogates: ANFIS (`anfis_fit`, `Anfis.predict`, the JSON of `exodyn anfis train`),
//! response surfaces (`rsm_fit`, `Surfaces.predict`, the JSON of `exodyn rsm fit`) and the
//! multi-objective search on them (`optimize`, as `exodyn optimize`), all through the library
//! code the command line runs (`exodyn_pipeline::anfis_fit`, `exodyn_pipeline::rsm_fit`,
//! `exodyn_pipeline::optimize`).

use exodyn_pipeline::anfis_fit::{AnfisFitOptions, Structure, anfis_fit as fit};
use exodyn_pipeline::optimize::{OptimizeOptions, Outcome, candidates_csv, pareto_front};
use exodyn_surrogate::anfis::file::ModelFile as AnfisFile;
use exodyn_surrogate::anfis::{Dataset, LseMethod, MfKind};
use exodyn_surrogate::rsm::ModelFile as RsmFile;
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};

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
        PyArray1::from_vec(py, out).reshape([n, m])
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

/// `n` rows of `k` values as a float64 array ``(n, k)``.
fn matrix<'py>(
    py: Python<'py>,
    rows: impl Iterator<Item = Vec<f64>>,
    n: usize,
    k: usize,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let mut flat = Vec::with_capacity(n * k);
    for r in rows {
        flat.extend(r);
    }
    PyArray1::from_vec(py, flat).reshape([n, k])
}

/// The result of ``optimize``: the searched population, its Pareto front and the candidates,
/// as ``exodyn optimize`` finds them for the same options (its candidates CSV is
/// ``candidates_csv()``). Inputs and outputs are in the units of the data the surfaces were
/// fitted on.
#[pyclass(name = "Optimization", module = "exodyn", frozen)]
pub struct PyOptimization {
    surfaces: RsmFile,
    out: Outcome,
    pop_size: usize,
    generations: usize,
    seed: u64,
    interval: f64,
}

#[pymethods]
impl PyOptimization {
    /// "nsga2" (searched) or "enumeration" (every level combination evaluated).
    #[getter]
    fn mode(&self) -> &'static str {
        self.out.mode
    }

    /// Evaluations of the surfaces the search made.
    #[getter]
    fn evaluations(&self) -> usize {
        self.out.population.evaluations
    }

    /// The NSGA-II settings used: ``{"pop": ..., "generations": ..., "seed": ...}``, and the
    /// prediction-interval coverage ``"interval"``.
    #[getter]
    fn settings<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("pop", self.pop_size)?;
        d.set_item("generations", self.generations)?;
        d.set_item("seed", self.seed)?;
        d.set_item("interval", self.interval)?;
        Ok(d)
    }

    /// Input names (the columns of the ``x`` arrays).
    #[getter]
    fn inputs(&self) -> Vec<String> {
        self.surfaces.inputs.clone()
    }

    /// Output names (the columns of the ``y`` arrays).
    #[getter]
    fn outputs(&self) -> Vec<String> {
        self.surfaces.outputs.clone()
    }

    /// Inputs of the final population (every grid point for an enumeration):
    /// ``(members, inputs)``.
    #[getter]
    fn population_x<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let m = &self.out.population.members;
        matrix(py, m.iter().map(|i| i.x.clone()), m.len(), self.surfaces.inputs.len())
    }

    /// Predicted outputs of the final population: ``(members, outputs)``.
    #[getter]
    fn population_y<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let o = &self.out.outputs;
        matrix(py, o.iter().cloned(), o.len(), self.surfaces.outputs.len())
    }

    /// Whether each member satisfies every constraint: ``(members,)`` bool.
    #[getter]
    fn feasible<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        let f = self.out.population.members.iter().map(|m| m.feasible()).collect();
        PyArray1::from_vec(py, f)
    }

    /// Non-domination rank of each member (0: the first front): ``(members,)``.
    #[getter]
    fn rank<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<u64>> {
        let r = self.out.population.members.iter().map(|m| m.rank as u64).collect();
        PyArray1::from_vec(py, r)
    }

    /// Inputs of the distinct feasible points of the Pareto front, sorted by the first
    /// objective (the rows ``exodyn optimize`` prints): ``(points, inputs)``.
    #[getter]
    fn pareto_x<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let f = pareto_front(&self.out);
        let m = &self.out.population.members;
        matrix(py, f.iter().map(|&i| m[i].x.clone()), f.len(), self.surfaces.inputs.len())
    }

    /// Predicted outputs of the Pareto front, rows as ``pareto_x``: ``(points, outputs)``.
    #[getter]
    fn pareto_y<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let f = pareto_front(&self.out);
        let o = &self.out.outputs;
        matrix(py, f.iter().map(|&i| o[i].clone()), f.len(), self.surfaces.outputs.len())
    }

    /// The candidates, best first, as columns (``pandas.DataFrame(r.candidates)``), named as
    /// the command line's CSV: ``rank``; each input and output; ``<output>_pi_low`` /
    /// ``<output>_pi_high`` (prediction interval, NaN for a surface without one); ``score``
    /// (0 best); ``nearest_design_point`` (1-based row of the design points, 0 if none);
    /// ``nearest_distance_coded`` (coded units, NaN if none); ``inside_hull`` (bool);
    /// ``beyond_ccd_core`` (input names, space-separated).
    #[getter]
    fn candidates<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let c = &self.out.candidates;
        let f = &self.surfaces;
        let d = PyDict::new(py);
        let col = |v: Vec<f64>| PyArray1::from_vec(py, v);
        d.set_item("rank", PyArray1::from_vec(py, (1..=c.len() as u64).collect::<Vec<_>>()))?;
        for (j, n) in f.inputs.iter().enumerate() {
            d.set_item(n, col(c.iter().map(|c| c.x[j]).collect()))?;
        }
        for (j, n) in f.outputs.iter().enumerate() {
            d.set_item(n, col(c.iter().map(|c| c.y[j]).collect()))?;
        }
        for (j, n) in f.outputs.iter().enumerate() {
            let iv = |k: usize| -> Vec<f64> {
                c.iter()
                    .map(|c| c.intervals[j].map_or(f64::NAN, |p| if k == 0 { p.0 } else { p.1 }))
                    .collect()
            };
            d.set_item(format!("{n}_pi_low"), col(iv(0)))?;
            d.set_item(format!("{n}_pi_high"), col(iv(1)))?;
        }
        d.set_item("score", col(c.iter().map(|c| c.score).collect()))?;
        let near: Vec<u64> = c.iter().map(|c| c.nearest.map_or(0, |(i, _)| i as u64 + 1)).collect();
        d.set_item("nearest_design_point", PyArray1::from_vec(py, near))?;
        d.set_item(
            "nearest_distance_coded",
            col(c.iter().map(|c| c.nearest.map_or(f64::NAN, |(_, d)| d)).collect()),
        )?;
        let hull: Vec<bool> = c.iter().map(|c| c.inside_hull).collect();
        d.set_item("inside_hull", PyArray1::from_vec(py, hull))?;
        let core: Vec<String> = c.iter().map(|c| c.beyond_core.join(" ")).collect();
        d.set_item("beyond_ccd_core", PyList::new(py, core)?)?;
        Ok(d)
    }

    /// The candidates CSV, as ``exodyn optimize -o`` writes it (without its provenance
    /// sidecar).
    fn candidates_csv(&self) -> String {
        candidates_csv(&self.surfaces, &self.out)
    }

    fn __repr__(&self) -> String {
        format!(
            "Optimization({}, {} evaluations, {} candidates)",
            self.out.mode,
            self.out.population.evaluations,
            self.out.candidates.len()
        )
    }
}

/// `NAME=VALUE` texts from a mapping ``{name: value}`` (values formatted as the command line
/// would read them back exactly) or a sequence of such texts.
fn specs(
    arg: Option<&Bound<'_, PyAny>>,
    value: impl Fn(&Bound<'_, PyAny>) -> PyResult<String>,
) -> PyResult<Vec<String>> {
    let Some(a) = arg else { return Ok(Vec::new()) };
    if let Ok(d) = a.cast::<PyDict>() {
        let mut v = Vec::with_capacity(d.len());
        for (k, x) in d.iter() {
            v.push(format!("{}={}", k.extract::<String>()?, value(&x)?));
        }
        return Ok(v);
    }
    if a.is_instance_of::<PyString>() {
        return Ok(vec![a.extract()?]);
    }
    a.extract()
}

/// An f64 as text that parses back to the same value.
fn num(x: &Bound<'_, PyAny>) -> PyResult<String> {
    let v: f64 = x.extract()?;
    Ok(format!("{v:?}"))
}

/// Multi-objective search on fitted response surfaces, as ``exodyn optimize --surrogate``
/// does on the model file of ``surfaces`` (same options and seed: the same population, Pareto
/// front and candidates). Objectives: ``minimize`` / ``maximize`` (output names), ``seek``
/// (``{output: target}``); ``importance`` (``{output: "higher"|"default"|"lower"}``);
/// ``constraints``: strict, as texts ``"P7<=0.2"``, ``"P8>=10"``; ``bounds``
/// (``{input: (low, high)}``, default the range of the design points); ``levels``
/// (``{input: [v1, v2, ...]}``, or ``"bounds"``: every input at its two bounds; all inputs
/// discrete with at most 4096 combinations: every combination is evaluated). NSGA-II ``pop``
/// and ``generations``, ``seed``; ``candidates`` to return, ``separation`` between them (coded
/// units), ``interval`` coverage of the prediction intervals (0–1). Values are in the units of
/// the data the surfaces were fitted on. The search runs with the GIL released.
#[pyfunction]
#[pyo3(signature = (
    surfaces, *, minimize = Vec::new(), maximize = Vec::new(), seek = None, importance = None,
    constraints = None, bounds = None, levels = None, pop = 100, generations = 200, seed = 1,
    candidates = 3, separation = 0.05, interval = 0.95
))]
#[allow(clippy::too_many_arguments)] // the command line's options, as keywords
fn optimize(
    py: Python<'_>,
    surfaces: &PySurfaces,
    minimize: Vec<String>,
    maximize: Vec<String>,
    seek: Option<Bound<'_, PyAny>>,
    importance: Option<Bound<'_, PyAny>>,
    constraints: Option<Bound<'_, PyAny>>,
    bounds: Option<Bound<'_, PyAny>>,
    levels: Option<Bound<'_, PyAny>>,
    pop: usize,
    generations: usize,
    seed: u64,
    candidates: usize,
    separation: f64,
    interval: f64,
) -> PyResult<PyOptimization> {
    let text = |x: &Bound<'_, PyAny>| x.extract::<String>();
    let bound = |x: &Bound<'_, PyAny>| -> PyResult<String> {
        let (lo, hi): (f64, f64) = x.extract()?;
        Ok(format!("{lo:?}:{hi:?}"))
    };
    let level_list = |x: &Bound<'_, PyAny>| -> PyResult<String> {
        let v: Vec<f64> = x.extract()?;
        Ok(v.iter().map(|v| format!("{v:?}")).collect::<Vec<_>>().join(","))
    };
    let opts = OptimizeOptions {
        minimize,
        maximize,
        seek: specs(seek.as_ref(), num)?,
        importance: specs(importance.as_ref(), text)?,
        constraint: specs(constraints.as_ref(), text)?,
        bounds: specs(bounds.as_ref(), bound)?,
        levels: specs(levels.as_ref(), level_list)?,
        pop,
        generations,
        seed,
        candidates,
        separation,
        interval,
    };
    let file = surfaces.file.clone();
    let (study, out) =
        py.detach(|| exodyn_pipeline::optimize::optimize(&file, &opts)).map_err(to_py)?;
    Ok(PyOptimization {
        surfaces: file,
        out,
        pop_size: study.nsga2.pop_size,
        generations: study.nsga2.generations,
        seed: study.nsga2.seed,
        interval: study.interval,
    })
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyAnfis>()?;
    m.add_class::<PySurfaces>()?;
    m.add_function(wrap_pyfunction!(anfis_fit, m)?)?;
    m.add_function(wrap_pyfunction!(rsm_fit, m)?)?;
    m.add_class::<PyOptimization>()?;
    m.add_function(wrap_pyfunction!(optimize, m)?)?;
    Ok(())
}
