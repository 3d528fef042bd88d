//! `linkage_solve`: positions of every named point and the named joint angles of a planar
//! mechanism over one crank turn, as `exodyn linkage solve` computes them.

use std::path::PathBuf;

use exodyn_linkage::sweep::sweep;
use exodyn_pipeline::linkage_input::{build, mechanism_spec, speed_driven};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::files::array;
use crate::to_py;

/// Solves a planar mechanism over one crank turn (``exodyn linkage solve``): a mechanism file
/// (TOML, docs/linkage-format.md) or a ``preset`` ("seed003-leg", "four-bar", "slider-crank",
/// bars of ``density`` [kg/m]), ``steps`` crank positions. Returns a dict: ``crank_angle``
/// [rad] and ``time`` [s] ``(steps,)``, ``points`` (name → ``(steps, 2)`` [m]), ``angles``
/// (name → ``(steps,)`` [rad]); with ``derivatives``, ``velocities`` and ``accelerations``
/// (name → ``(steps, 2)`` [m/s, m/s²]) and ``angle_rates`` (name → ``(steps,)`` [rad/s]).
#[pyfunction]
#[pyo3(signature = (mechanism = None, *, preset = None, steps = 360, density = 1.2, derivatives = false))]
fn linkage_solve<'py>(
    py: Python<'py>,
    mechanism: Option<PathBuf>,
    preset: Option<String>,
    steps: usize,
    density: f64,
    derivatives: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let (mech, s) = py
        .detach(|| -> anyhow::Result<_> {
            let mut prov = exodyn_report::Provenance::default();
            let spec =
                mechanism_spec(mechanism.as_deref(), preset.as_deref(), density, steps, &mut prov)?;
            let mech = build(mechanism.as_deref(), &spec)?;
            speed_driven(&mech)?;
            let s = sweep(&mech, steps, false)?;
            Ok((mech, s))
        })
        .map_err(to_py)?;
    let n = s.crank_angle.len();
    let d = PyDict::new(py);
    d.set_item("mechanism", &mech.name)?;
    d.set_item("crank_angle", array(py, s.crank_angle.clone(), &[n])?)?;
    d.set_item("time", array(py, s.time.clone(), &[n])?)?;
    let xy = |series: &Vec<Vec<exodyn_linkage::vec2::Vec2>>, p: usize| -> Vec<f64> {
        series.iter().flat_map(|row| [row[p].x, row[p].y]).collect()
    };
    let points = PyDict::new(py);
    for (p, pt) in mech.points.iter().enumerate() {
        points.set_item(&pt.name, array(py, xy(&s.points, p), &[n, 2])?)?;
    }
    d.set_item("points", points)?;
    let angles = PyDict::new(py);
    for (k, a) in mech.angles.iter().enumerate() {
        angles.set_item(&a.name, array(py, s.angles.iter().map(|r| r[k]).collect(), &[n])?)?;
    }
    d.set_item("angles", angles)?;
    if derivatives {
        let (vel, acc, rates) = (PyDict::new(py), PyDict::new(py), PyDict::new(py));
        for (p, pt) in mech.points.iter().enumerate() {
            vel.set_item(&pt.name, array(py, xy(&s.point_velocities, p), &[n, 2])?)?;
            acc.set_item(&pt.name, array(py, xy(&s.point_accelerations, p), &[n, 2])?)?;
        }
        for (k, a) in mech.angles.iter().enumerate() {
            rates.set_item(
                format!("{}_rate", a.name),
                array(py, s.angle_rates.iter().map(|r| r[k]).collect(), &[n])?,
            )?;
        }
        d.set_item("velocities", vel)?;
        d.set_item("accelerations", acc)?;
        d.set_item("angle_rates", rates)?;
    }
    Ok(d)
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(linkage_solve, m)?)
}
