//! `exodyn.Model`: a compiled model (TOML, URDF, .osim, or a built-in `sample:NAME`) and its
//! rigid-body dynamics vectorised over frames: numpy arrays in (one row per frame), numpy
//! arrays out, the loop in Rust with the GIL released, one workspace for all frames.

use std::path::PathBuf;

use anyhow::Context;
use exodyn_dynamics::{Workspace, aba, crba, rnea};
use numpy::{
    PyArray1, PyArray2, PyArray3, PyArrayMethods, PyReadonlyArray2, PyUntypedArrayMethods,
};
use pyo3::prelude::*;

use crate::{to_py, usage};

/// A compiled multibody model.
#[pyclass(name = "Model", module = "exodyn", frozen)]
pub struct PyModel {
    pub(crate) model: exodyn_model::Model,
    notes: Vec<String>,
}

/// Loads `arg`: `sample:NAME` for a built-in sample, otherwise a model file by extension (the
/// loader of `exodyn model show` and `exodyn dyn --model`).
fn load(arg: &str) -> anyhow::Result<(exodyn_model::Model, Vec<String>)> {
    if let Some(name) = arg.strip_prefix("sample:") {
        let spec = exodyn_model::samples::spec_by_name(name).ok_or_else(|| {
            anyhow::anyhow!(
                "unknown sample model `{name}` (hint: one of {})",
                exodyn_model::samples::NAMES.join(", ")
            )
        })?;
        let model = spec.compile().with_context(|| format!("sample model `{name}`"))?;
        return Ok((model, Vec::new()));
    }
    let file = exodyn_model::load(&PathBuf::from(arg))?;
    let model = file.spec.compile().with_context(|| format!("model file {arg}"))?;
    Ok((model, file.notes))
}

/// Frames of a state array: a 2-D C-contiguous float64 array `(frames, width)`, or a 1-D array
/// of `width` (one frame). Returns the array (converted only when needed) and whether it was 1-D.
fn frames<'py>(
    py: Python<'py>,
    x: &Bound<'py, PyAny>,
    width: usize,
    what: &str,
) -> PyResult<(PyReadonlyArray2<'py, f64>, bool)> {
    let np = py.import("numpy")?;
    let a = np.call_method1("ascontiguousarray", (x, "float64"))?;
    let ndim: usize = a.getattr("ndim")?.extract()?;
    let (a, one) = match ndim {
        1 => (a.call_method1("reshape", (1, -1))?, true),
        2 => (a, false),
        n => return Err(usage(format!("{what}: expected a 1-D or 2-D array, got {n}-D"))),
    };
    let arr: PyReadonlyArray2<'py, f64> = a.extract()?;
    let shape = arr.shape();
    if shape[1] != width {
        return Err(usage(format!(
            "{what}: {} values per frame, the model has {width} (array shape {:?})",
            shape[1], shape
        )));
    }
    Ok((arr, one))
}

fn same_frames(n: usize, other: usize, what: &str) -> PyResult<()> {
    if n != other {
        return Err(usage(format!("{what}: {other} frames, q has {n}")));
    }
    Ok(())
}

#[pymethods]
impl PyModel {
    /// Loads a model file: exodyn TOML (docs/model-format.md), URDF or OpenSim .osim; or a
    /// built-in sample as ``"sample:NAME"`` (pendulum, double_pendulum, seven_segment,
    /// seven_segment_swing, lower_body_3d, planar7, spatial21). SI units inside.
    #[staticmethod]
    fn from_file(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let arg = path.to_string_lossy().into_owned();
        let (model, notes) = py.detach(|| load(&arg)).map_err(to_py)?;
        Ok(PyModel { model, notes })
    }

    /// A built-in sample model by name (as ``Model.from_file("sample:NAME")``).
    #[staticmethod]
    fn sample(name: &str) -> PyResult<Self> {
        let (model, notes) = load(&format!("sample:{name}")).map_err(to_py)?;
        Ok(PyModel { model, notes })
    }

    /// Model name.
    #[getter]
    fn name(&self) -> String {
        self.model.name().to_string()
    }

    /// Number of configuration coordinates (a free joint has 7: position, unit quaternion w,x,y,z).
    #[getter]
    fn nq(&self) -> usize {
        self.model.nq()
    }

    /// Number of velocity degrees of freedom.
    #[getter]
    fn nv(&self) -> usize {
        self.model.nv()
    }

    /// Names of the configuration coordinates, in order (rad for rotations, m for translations).
    #[getter]
    fn q_names(&self) -> Vec<String> {
        self.model.q_names().to_vec()
    }

    /// Names of the degrees of freedom, in order (the columns of tau, v and a).
    #[getter]
    fn dof_names(&self) -> Vec<String> {
        self.model.dof_names().to_vec()
    }

    /// Total mass [kg].
    #[getter]
    fn total_mass(&self) -> f64 {
        self.model.total_mass()
    }

    /// Gravity [m/s²], world frame.
    #[getter]
    fn gravity<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let g = self.model.gravity();
        PyArray1::from_vec(py, vec![g.x, g.y, g.z])
    }

    /// What the model reader skipped or assumed.
    #[getter]
    fn notes(&self) -> Vec<String> {
        self.notes.clone()
    }

    /// The neutral configuration (zeros, identity quaternions), shape ``(nq,)``.
    fn neutral_q<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.model.neutral_q())
    }

    /// Inverse dynamics (RNEA) over frames: ``tau = M(q) a + C(q, v) v + g(q)`` [N m or N per
    /// DOF] for ``q`` ``(frames, nq)`` [rad, m], ``v`` and ``a`` ``(frames, nv)`` [rad/s, m/s;
    /// rad/s², m/s²]; returns ``(frames, nv)``. 1-D inputs are one frame and give 1-D output.
    fn rnea<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        a: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let m = &self.model;
        let (nq, nv) = (m.nq(), m.nv());
        let (q, one) = frames(py, q, nq, "q")?;
        let (v, _) = frames(py, v, nv, "v")?;
        let (a, _) = frames(py, a, nv, "a")?;
        let n = q.shape()[0];
        same_frames(n, v.shape()[0], "v")?;
        same_frames(n, a.shape()[0], "a")?;
        let out = PyArray2::<f64>::zeros(py, [n, nv], false);
        {
            let mut w = out.readwrite();
            let o = w.as_slice_mut()?;
            let (qs, vs, as_) = (q.as_slice()?, v.as_slice()?, a.as_slice()?);
            py.detach(|| -> anyhow::Result<()> {
                let mut ws = Workspace::new(m);
                for f in 0..n {
                    let tau = rnea(
                        m,
                        &mut ws,
                        &qs[f * nq..(f + 1) * nq],
                        &vs[f * nv..(f + 1) * nv],
                        &as_[f * nv..(f + 1) * nv],
                        None,
                    )
                    .with_context(|| format!("frame {f}"))?;
                    o[f * nv..(f + 1) * nv].copy_from_slice(tau);
                }
                Ok(())
            })
            .map_err(to_py)?;
        }
        shaped(out.into_any(), one)
    }

    /// Joint-space mass matrix (CRBA) over frames: ``M(q)`` ``(frames, nv, nv)`` [kg m², kg m
    /// or kg per entry] for ``q`` ``(frames, nq)``; a 1-D ``q`` gives ``(nv, nv)``.
    fn crba<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let m = &self.model;
        let (nq, nv) = (m.nq(), m.nv());
        let (q, one) = frames(py, q, nq, "q")?;
        let n = q.shape()[0];
        let out = PyArray3::<f64>::zeros(py, [n, nv, nv], false);
        {
            let mut w = out.readwrite();
            let o = w.as_slice_mut()?;
            let qs = q.as_slice()?;
            py.detach(|| -> anyhow::Result<()> {
                let mut ws = Workspace::new(m);
                for f in 0..n {
                    let mm = crba(m, &mut ws, &qs[f * nq..(f + 1) * nq])
                        .with_context(|| format!("frame {f}"))?;
                    let block = &mut o[f * nv * nv..(f + 1) * nv * nv];
                    for i in 0..nv {
                        for j in 0..nv {
                            block[i * nv + j] = mm[(i, j)];
                        }
                    }
                }
                Ok(())
            })
            .map_err(to_py)?;
        }
        if one {
            return out.into_any().call_method1("reshape", (nv, nv));
        }
        Ok(out.into_any())
    }

    /// Forward dynamics (ABA) over frames: accelerations ``a = M(q)⁻¹ (tau − h(q, v))``
    /// [rad/s², m/s²] for ``q`` ``(frames, nq)``, ``v`` and ``tau`` ``(frames, nv)`` [N m, N];
    /// returns ``(frames, nv)``.
    fn aba<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let m = &self.model;
        let (nq, nv) = (m.nq(), m.nv());
        let (q, one) = frames(py, q, nq, "q")?;
        let (v, _) = frames(py, v, nv, "v")?;
        let (t, _) = frames(py, tau, nv, "tau")?;
        let n = q.shape()[0];
        same_frames(n, v.shape()[0], "v")?;
        same_frames(n, t.shape()[0], "tau")?;
        let out = PyArray2::<f64>::zeros(py, [n, nv], false);
        {
            let mut w = out.readwrite();
            let o = w.as_slice_mut()?;
            let (qs, vs, ts) = (q.as_slice()?, v.as_slice()?, t.as_slice()?);
            py.detach(|| -> anyhow::Result<()> {
                let mut ws = Workspace::new(m);
                for f in 0..n {
                    let acc = aba(
                        m,
                        &mut ws,
                        &qs[f * nq..(f + 1) * nq],
                        &vs[f * nv..(f + 1) * nv],
                        &ts[f * nv..(f + 1) * nv],
                        None,
                    )
                    .with_context(|| format!("frame {f}"))?;
                    o[f * nv..(f + 1) * nv].copy_from_slice(acc);
                }
                Ok(())
            })
            .map_err(to_py)?;
        }
        shaped(out.into_any(), one)
    }

    fn __repr__(&self) -> String {
        format!(
            "Model({:?}, nq={}, nv={}, mass={:.3} kg)",
            self.model.name(),
            self.model.nq(),
            self.model.nv(),
            self.model.total_mass()
        )
    }
}

/// `out` as one frame (1-D) when the input was.
fn shaped(out: Bound<'_, PyAny>, one: bool) -> PyResult<Bound<'_, PyAny>> {
    if one { out.call_method1("reshape", (-1,)) } else { Ok(out) }
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyModel>()
}
