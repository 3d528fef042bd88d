//! The preallocated buffers every algorithm works in.

use crate::planar::PlanarModel;
use exodyn_model::Model;
use exodyn_spatial::{Force, Mat6, Motion, Pose, SpatialInertia, Vec6};
use nalgebra::DMatrix;

/// Buffers for one model, allocated once by [`Workspace::new`]; the algorithms write into them
/// and return borrowed results. Not tied to the model by lifetime, but must only be used with
/// the model it was made for (sizes are checked).
#[derive(Debug, Clone)]
pub struct Workspace {
    pub(crate) n: usize,
    /// `parent_X_body` of each segment at the last `q`.
    pub(crate) pose_parent: Vec<Pose>,
    /// `world_X_body` of each segment at the last `q`.
    pub(crate) pose_world: Vec<Pose>,
    /// Spatial velocity of each segment, body coordinates.
    pub(crate) vel_local: Vec<Motion>,
    /// Spatial acceleration of each segment, body coordinates.
    pub(crate) acc_local: Vec<Motion>,
    pub(crate) force: Vec<Force>,
    /// Motion-subspace columns, one per DOF, in the body frame of the DOF's segment.
    pub(crate) s: Vec<Motion>,
    pub(crate) tau: Vec<f64>,
    pub(crate) qdd: Vec<f64>,
    pub(crate) zeros: Vec<f64>,
    pub(crate) mass_matrix: DMatrix<f64>,
    pub(crate) ic: Vec<SpatialInertia>,
    pub(crate) ia: Vec<Mat6>,
    pub(crate) pa: Vec<Vec6>,
    pub(crate) u_cols: Vec<Vec6>,
    pub(crate) d_inv: Vec<Mat6>,
    pub(crate) u: Vec<f64>,
    pub(crate) c: Vec<Motion>,
    pub(crate) jacobian: DMatrix<f64>,
    pub(crate) com_jacobian: DMatrix<f64>,
    pub(crate) regressor: DMatrix<f64>,
    pub(crate) planar: Option<PlanarModel>,
}

impl Workspace {
    /// Allocates every buffer the algorithms need for `model`.
    pub fn new(model: &Model) -> Self {
        let n = model.n_segments();
        let nv = model.nv();
        Workspace {
            n,
            pose_parent: vec![Pose::identity(); n],
            pose_world: vec![Pose::identity(); n],
            vel_local: vec![Motion::zero(); n],
            acc_local: vec![Motion::zero(); n],
            force: vec![Force::zero(); n],
            s: vec![Motion::zero(); nv],
            tau: vec![0.0; nv],
            qdd: vec![0.0; nv],
            zeros: vec![0.0; nv],
            mass_matrix: DMatrix::zeros(nv, nv),
            ic: vec![SpatialInertia::zero(); n],
            ia: vec![Mat6::zeros(); n],
            pa: vec![Vec6::zeros(); n],
            u_cols: vec![Vec6::zeros(); nv],
            d_inv: vec![Mat6::zeros(); n],
            u: vec![0.0; nv],
            c: vec![Motion::zero(); n],
            jacobian: DMatrix::zeros(6, nv),
            com_jacobian: DMatrix::zeros(3, nv),
            regressor: DMatrix::zeros(nv, 10 * n),
            planar: PlanarModel::new(model),
        }
    }

    /// `world_X_body` of every segment, as left by the last algorithm that computed positions.
    pub fn pose_world(&self) -> &[Pose] {
        &self.pose_world
    }

    /// `parent_X_body` of every segment (parent: the world for roots).
    pub fn pose_parent(&self) -> &[Pose] {
        &self.pose_parent
    }

    /// Spatial velocities in body coordinates (after [`crate::fk`]).
    pub fn vel_local(&self) -> &[Motion] {
        &self.vel_local
    }

    /// Spatial accelerations in body coordinates, without gravity (after [`crate::fk`]).
    pub fn acc_local(&self) -> &[Motion] {
        &self.acc_local
    }

    /// The last generalised forces computed (rnea, bias, ...).
    pub fn tau(&self) -> &[f64] {
        &self.tau
    }

    /// The last mass matrix computed by [`crate::crba`].
    pub fn mass_matrix(&self) -> &DMatrix<f64> {
        &self.mass_matrix
    }

    pub(crate) fn check(&self, model: &Model) -> Result<(), crate::DynamicsError> {
        crate::error::check_len("workspace (made for another model)", &self.tau, model.nv())?;
        if self.n != model.n_segments() {
            return Err(crate::DynamicsError::Dimension {
                what: "workspace segments (made for another model)",
                expected: model.n_segments(),
                got: self.n,
            });
        }
        Ok(())
    }
}
