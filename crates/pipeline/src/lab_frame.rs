//! The frame of written coordinates (`--frame opensim`, `--vertical`, `--forward` of `convert`
//! and `grf`): a request for OpenSim's ground (y up, x forward, z right) resolved on a trial,
//! the forward axis detected from its markers' progression unless given
//! ([`exodyn_mocap::lab_frame::opensim_frame`]).

use exodyn_mocap::Trial;
use exodyn_mocap::forceplate::PlateLoads;
use exodyn_mocap::lab_frame::{Axis, OpenSimFrame, opensim_frame};

/// A request for OpenSim's ground frame, before the trial is read.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameRequest {
    /// The input's vertical axis (z for C3D).
    pub vertical: Axis,
    /// The input's forward axis; `None`: the progression detected from the markers.
    pub forward: Option<Axis>,
}

impl FrameRequest {
    /// The rotation of `trial`'s lab frame to OpenSim's ground (an error names why the
    /// progression could not be detected, e.g. a treadmill or standing trial).
    pub fn resolve(&self, trial: &Trial) -> anyhow::Result<OpenSimFrame> {
        opensim_frame(trial, self.vertical, self.forward).map_err(anyhow::Error::msg)
    }
}

/// Rotates every plate's force [N], moment [N m], centre of pressure [m], free moment [N m],
/// axes and centre [m] into `fr`'s frame (a rotation: magnitudes are kept).
pub fn rotate_loads(loads: &mut [PlateLoads], fr: &OpenSimFrame) {
    for l in loads {
        for v in l.force_n.iter_mut().chain(&mut l.moment_nm).chain(&mut l.free_moment_nm) {
            *v = fr.apply(*v);
        }
        for p in &mut l.cop_m {
            if !p[0].is_nan() {
                *p = fr.apply(*p);
            }
        }
        for a in &mut l.axes {
            *a = fr.apply(*a);
        }
        l.centre_m = fr.apply(l.centre_m);
    }
}
