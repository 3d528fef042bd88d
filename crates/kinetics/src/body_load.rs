//! A load on one body at a moving point: the upper body's force on the hip in seed 002
//! (`f_body`, "applied on the top of hip bone", Eq. 11), or any carried or applied load, for
//! inverse dynamics and joint reactions of any model.
//!
//! Three sources of the force (world frame):
//! - a constant force and moment;
//! - a carried mass `m` moving with the point `P`: the force it exerts on the body is
//!   `F = m (g − a_P)` (Newton's second law for the carried mass, `g` the model's gravity), no
//!   moment (a point mass);
//! - a table over time (`fx fy fz` [N], optional `mx my mz` [N m] and `px py pz` [m]).
//!
//! The point is a frame of the model (it moves with its segment; its acceleration, for the
//! carried mass, comes from the model's kinematics at each frame) or a measured trajectory
//! (world positions per frame; accelerations by central differences of the filtered
//! positions, as the coordinates'), or the table's own `px py pz`.

use exodyn_dynamics::{Workspace, fk, frame_acceleration, frame_pose};
use exodyn_model::{FrameId, Model, SegmentId};
use exodyn_spatial::Vec3;

use crate::KineticsError;
use crate::model_dynamics::ExternalLoad;

/// Where a [`BodyLoad`] acts.
#[derive(Debug, Clone, PartialEq)]
pub enum LoadPoint {
    /// A frame of the model (moves with its segment).
    Frame(FrameId),
    /// Measured world positions [m] and accelerations [m/s²], one per trial frame.
    Trajectory {
        /// Positions.
        position: Vec<Vec3>,
        /// Accelerations (used by [`LoadForce::CarriedMass`]).
        acceleration: Vec<Vec3>,
    },
}

/// What force a [`BodyLoad`] applies (world frame).
#[derive(Debug, Clone, PartialEq)]
pub enum LoadForce {
    /// A constant force [N] and moment [N m].
    Constant {
        /// Force.
        force: Vec3,
        /// Free moment.
        moment: Vec3,
    },
    /// A carried mass [kg]: `F = m (g − a_P)`.
    CarriedMass(f64),
    /// Force [N] and moment [N m] per trial frame.
    Series {
        /// Forces.
        force: Vec<Vec3>,
        /// Free moments.
        moment: Vec<Vec3>,
    },
}

/// A load on `segment` at `point` with `force`.
#[derive(Debug, Clone, PartialEq)]
pub struct BodyLoad {
    /// The segment it acts on.
    pub segment: SegmentId,
    /// Where.
    pub point: LoadPoint,
    /// What.
    pub force: LoadForce,
}

impl BodyLoad {
    /// Checks the series lengths against the number of trial frames and that every number is
    /// finite; a non-finite value is an error naming the frame.
    pub fn check(&self, frames: usize) -> Result<(), KineticsError> {
        let bad = |what: &str, k: usize| KineticsError::InvalidInput {
            what: format!("body load {what} at frame {k} is not a finite number"),
            hint: "fill or remove the gap in the load's data".into(),
        };
        let len = |what: &str, n: usize| {
            if n == frames {
                Ok(())
            } else {
                Err(KineticsError::InvalidInput {
                    what: format!("body load {what}: {n} samples for {frames} frames"),
                    hint: "give one sample per frame of the trial".into(),
                })
            }
        };
        let finite = |v: &Vec3| v.iter().all(|x| x.is_finite());
        if let LoadPoint::Trajectory { position, acceleration } = &self.point {
            len("point", position.len())?;
            len("point acceleration", acceleration.len())?;
            for (k, (p, a)) in position.iter().zip(acceleration).enumerate() {
                if !finite(p) || !finite(a) {
                    return Err(bad("point", k));
                }
            }
        }
        match &self.force {
            LoadForce::Constant { force, moment } => {
                if !finite(force) || !finite(moment) {
                    return Err(bad("force", 0));
                }
            }
            LoadForce::CarriedMass(m) => {
                if !(m.is_finite() && *m >= 0.0) {
                    return Err(KineticsError::InvalidInput {
                        what: format!("carried mass {m} kg"),
                        hint: "give a mass >= 0 kg".into(),
                    });
                }
            }
            LoadForce::Series { force, moment } => {
                len("force", force.len())?;
                len("moment", moment.len())?;
                for (k, (f, m)) in force.iter().zip(moment).enumerate() {
                    if !finite(f) || !finite(m) {
                        return Err(bad("force", k));
                    }
                }
            }
        }
        Ok(())
    }

    /// The load at trial frame `k` with the model at `(q, v, a)` (`ws` is used for the model's
    /// kinematics when the point is a model frame).
    #[allow(clippy::too_many_arguments)]
    pub fn at(
        &self,
        model: &Model,
        ws: &mut Workspace,
        k: usize,
        q: &[f64],
        v: &[f64],
        a: &[f64],
    ) -> Result<ExternalLoad, KineticsError> {
        let engine = |e: exodyn_dynamics::DynamicsError| KineticsError::InvalidInput {
            what: format!("engine: {e}"),
            hint: "check the model and the coordinates".into(),
        };
        let missing = |what: &str| KineticsError::InvalidInput {
            what: format!("body load {what} at frame {k} is missing"),
            hint: "give one sample per frame of the trial".into(),
        };
        let (point, acc) = match &self.point {
            LoadPoint::Frame(f) => {
                fk(model, ws, q, v, a).map_err(engine)?;
                let p = frame_pose(model, ws, *f).map_err(engine)?.trans;
                let acc = frame_acceleration(model, ws, *f).map_err(engine)?.lin;
                (p, acc)
            }
            LoadPoint::Trajectory { position, acceleration } => (
                *position.get(k).ok_or_else(|| missing("point"))?,
                *acceleration.get(k).ok_or_else(|| missing("point acceleration"))?,
            ),
        };
        let (force, moment) = match &self.force {
            LoadForce::Constant { force, moment } => (*force, *moment),
            LoadForce::CarriedMass(m) => (*m * (model.gravity() - acc), Vec3::zeros()),
            LoadForce::Series { force, moment } => (
                *force.get(k).ok_or_else(|| missing("force"))?,
                *moment.get(k).ok_or_else(|| missing("moment"))?,
            ),
        };
        Ok(ExternalLoad { segment: self.segment, force, point, moment })
    }
}

/// Central-difference accelerations [m/s²] of positions sampled every `h` seconds (one-sided
/// second differences at the two ends); fewer than 3 samples give zeros.
pub fn point_accelerations(position: &[Vec3], h: f64) -> Vec<Vec3> {
    let n = position.len();
    let mut out = vec![Vec3::zeros(); n];
    if n < 3 {
        return out;
    }
    for k in 1..n - 1 {
        out[k] = (position[k + 1] - 2.0 * position[k] + position[k - 1]) / (h * h);
    }
    out[0] = out[1];
    out[n - 1] = out[n - 2];
    out
}
