//! Model-based inverse dynamics of a trial frame: the engine's RNEA with the ground reactions
//! applied at the centre of pressure to the segment in contact (theory Eq. I7):
//! `τ = M(q) a + C(q, v) v + g(q) − Σ Jᵢᵀ fᵢ`. With a floating base the first joint's
//! generalized forces are the residual forces and moments (zero for loads consistent with the
//! motion). Also: the ground reaction on one segment that makes a motion consistent
//! ([`consistent_load`]), used to build synthetic trials.

use exodyn_dynamics::{DynamicsError, Workspace, rnea};
use exodyn_model::{JointModel, Model, SegmentId};
use exodyn_spatial::{Force, Vec3};
use nalgebra::{Matrix6, Vector6};

use crate::KineticsError;

/// A load on a segment, world frame: a force at a point plus a free moment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExternalLoad {
    /// Segment it acts on.
    pub segment: SegmentId,
    /// Force [N].
    pub force: Vec3,
    /// Point of application [m] (the centre of pressure).
    pub point: Vec3,
    /// Free moment [N·m].
    pub moment: Vec3,
}

impl ExternalLoad {
    /// As a spatial force about the world origin.
    pub fn as_force(&self) -> Force {
        let f = Force::at_point(&self.force, &self.point);
        Force::new(f.ang + self.moment, f.lin)
    }
}

fn dyn_err(e: DynamicsError) -> KineticsError {
    KineticsError::InvalidInput {
        what: format!("engine: {e}"),
        hint: "check the model, the coordinates and the loads".into(),
    }
}

/// Buffers for model-based inverse dynamics, allocated once.
#[derive(Debug, Clone)]
pub struct ModelInverseDynamics {
    ws: Workspace,
    f_ext: Vec<Force>,
}

impl ModelInverseDynamics {
    /// Buffers for `model`.
    pub fn new(model: &Model) -> Self {
        ModelInverseDynamics {
            ws: Workspace::new(model),
            f_ext: vec![Force::zero(); model.n_segments()],
        }
    }

    /// Generalized forces (per DOF, `model.dof_names()` order) at `(q, v, a)` with `loads`.
    pub fn solve(
        &mut self,
        model: &Model,
        q: &[f64],
        v: &[f64],
        a: &[f64],
        loads: &[ExternalLoad],
    ) -> Result<&[f64], KineticsError> {
        self.f_ext.iter_mut().for_each(|f| *f = Force::zero());
        for l in loads {
            let slot =
                self.f_ext.get_mut(l.segment.0).ok_or_else(|| KineticsError::InvalidInput {
                    what: format!("load on segment {}", l.segment.0),
                    hint: "the model has fewer segments".into(),
                })?;
            *slot += l.as_force();
        }
        rnea(model, &mut self.ws, q, v, a, Some(&self.f_ext)).map_err(dyn_err)
    }
}

/// The load on `segment`, acting at `point` (force + free moment), that makes the floating
/// base's generalized forces vanish at `(q, v, a)`: the base residual is affine in the load's
/// six components, `r(F) = r₀ − B F`; `B` comes from six unit loads and `F = B⁻¹ r₀`.
pub fn consistent_load(
    model: &Model,
    id: &mut ModelInverseDynamics,
    q: &[f64],
    v: &[f64],
    a: &[f64],
    segment: SegmentId,
    point: Vec3,
) -> Result<ExternalLoad, KineticsError> {
    let base = model.joints().first().filter(|j| matches!(j.model, JointModel::Free)).ok_or_else(
        || KineticsError::InvalidInput {
            what: format!("model {} has no floating base", model.name()),
            hint: "a consistent ground reaction needs a free first joint".into(),
        },
    )?;
    let (o, n) = (base.v_offset, base.nv);
    let r0 = Vector6::from_iterator(id.solve(model, q, v, a, &[])?[o..o + n].iter().copied());
    let mut b = Matrix6::zeros();
    for k in 0..6 {
        let mut f = Vec3::zeros();
        let mut m = Vec3::zeros();
        if k < 3 {
            f[k] = 1.0
        } else {
            m[k - 3] = 1.0
        }
        let unit = ExternalLoad { segment, force: f, point, moment: m };
        let r = id.solve(model, q, v, a, &[unit])?;
        for i in 0..6 {
            b[(i, k)] = r0[i] - r[o + i];
        }
    }
    let x = b.lu().solve(&r0).ok_or_else(|| KineticsError::InvalidInput {
        what: "the base residual does not depend on a load at that segment".into(),
        hint: "apply the load to a segment of the model's chain".into(),
    })?;
    Ok(ExternalLoad {
        segment,
        force: Vec3::new(x[0], x[1], x[2]),
        point,
        moment: Vec3::new(x[3], x[4], x[5]),
    })
}
