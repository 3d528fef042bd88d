//! Joint reaction forces and moments per frame of a trial, for any model (what `exodyn id
//! --reactions` and `exodyn analyze` write as `reactions.sto`): the engine's
//! [`exodyn_dynamics::joint_reactions`] with the trial's external loads, one row of eight
//! numbers per joint (`<joint>_reaction_fx fy fz mx my mz fmag mmag`).
//!
//! Convention (docs/theory/joint-reactions.md): the force and moment the parent segment (or the
//! ground) applies to the child through the joint, the moment about the joint centre (the
//! joint's child frame origin), in the axes of the child frame, the parent frame or the lab
//! ([`ReactionFrame`]). As OpenSim's JointReaction analysis with `apply_on_bodies = child`.

pub use exodyn_dynamics::ReactionFrame;
use exodyn_dynamics::{Force, Workspace, joint_reactions};
use exodyn_model::Model;

use crate::KineticsError;
use crate::model_dynamics::ExternalLoad;

/// Values per joint in a row: fx, fy, fz [N], mx, my, mz [N m], |f| [N], |m| [N m].
pub const PER_JOINT: usize = 8;

/// Column suffixes, in row order.
pub const SUFFIXES: [&str; PER_JOINT] = ["fx", "fy", "fz", "mx", "my", "mz", "fmag", "mmag"];

/// Column labels `<joint>_reaction_<suffix>` for every joint of `model` (joint order, then
/// [`SUFFIXES`]).
pub fn reaction_labels(model: &Model) -> Vec<String> {
    model
        .joints()
        .iter()
        .flat_map(|j| SUFFIXES.iter().map(move |s| format!("{}_reaction_{s}", j.name)))
        .collect()
}

/// Writes the eight values of each joint's reaction into `row` (length
/// `PER_JOINT × forces.len()`).
pub fn fill_row(forces: &[Force], row: &mut [f64]) {
    for (f, r) in forces.iter().zip(row.chunks_exact_mut(PER_JOINT)) {
        r[0] = f.lin.x;
        r[1] = f.lin.y;
        r[2] = f.lin.z;
        r[3] = f.ang.x;
        r[4] = f.ang.y;
        r[5] = f.ang.z;
        r[6] = f.lin.norm();
        r[7] = f.ang.norm();
    }
}

/// Buffers for joint reactions of a trial, allocated once (no allocation per frame).
#[derive(Debug, Clone)]
pub struct ModelReactions {
    ws: Workspace,
    f_ext: Vec<Force>,
}

impl ModelReactions {
    /// Buffers for `model`.
    pub fn new(model: &Model) -> Self {
        ModelReactions { ws: Workspace::new(model), f_ext: vec![Force::zero(); model.n_segments()] }
    }

    /// The reactions at `(q, v, a)` with `loads` (world frame, as [`ExternalLoad`]) in `frame`
    /// axes, one per joint, and the generalized forces in [`ModelReactions::tau`].
    pub fn solve(
        &mut self,
        model: &Model,
        q: &[f64],
        v: &[f64],
        a: &[f64],
        loads: &[ExternalLoad],
        frame: ReactionFrame,
    ) -> Result<&[Force], KineticsError> {
        self.f_ext.iter_mut().for_each(|f| *f = Force::zero());
        for l in loads {
            let slot =
                self.f_ext.get_mut(l.segment.0).ok_or_else(|| KineticsError::InvalidInput {
                    what: format!("load on segment {}", l.segment.0),
                    hint: "the model has fewer segments".into(),
                })?;
            *slot += l.as_force();
        }
        self.solve_wrenches(model, q, v, a, frame)
    }

    /// As [`ModelReactions::solve`] with the external wrenches already summed per segment
    /// (world frame, moment about the world origin), e.g. by the OpenSim ID pipeline.
    pub fn solve_world_wrenches(
        &mut self,
        model: &Model,
        q: &[f64],
        v: &[f64],
        a: &[f64],
        f_ext_world: &[Force],
        frame: ReactionFrame,
    ) -> Result<&[Force], KineticsError> {
        if f_ext_world.len() != self.f_ext.len() {
            return Err(KineticsError::InvalidInput {
                what: format!(
                    "{} external wrenches for {} segments",
                    f_ext_world.len(),
                    self.f_ext.len()
                ),
                hint: "give one wrench per segment".into(),
            });
        }
        self.f_ext.copy_from_slice(f_ext_world);
        self.solve_wrenches(model, q, v, a, frame)
    }

    fn solve_wrenches(
        &mut self,
        model: &Model,
        q: &[f64],
        v: &[f64],
        a: &[f64],
        frame: ReactionFrame,
    ) -> Result<&[Force], KineticsError> {
        joint_reactions(model, &mut self.ws, q, v, a, Some(&self.f_ext), frame).map_err(|e| {
            KineticsError::InvalidInput {
                what: format!("engine: {e}"),
                hint: "check the model, the coordinates and the loads".into(),
            }
        })
    }

    /// Generalized forces of the last [`ModelReactions::solve`] (DOF order).
    pub fn tau(&self) -> &[f64] {
        self.ws.tau()
    }

    /// World poses of the segments at the last solve.
    pub fn workspace(&self) -> &Workspace {
        &self.ws
    }
}

/// Joint reactions over a trial: `time.len()` rows of [`reaction_labels`] values.
#[derive(Debug, Clone, PartialEq)]
pub struct ReactionTable {
    /// Frame times [s].
    pub time: Vec<f64>,
    /// Column labels ([`reaction_labels`]).
    pub labels: Vec<String>,
    /// Row-major values.
    pub values: Vec<f64>,
    /// The axes the reactions are expressed in.
    pub frame: ReactionFrame,
}

impl ReactionTable {
    /// An empty table for `model`.
    pub fn new(model: &Model, frame: ReactionFrame) -> Self {
        ReactionTable {
            time: Vec::new(),
            labels: reaction_labels(model),
            values: Vec::new(),
            frame,
        }
    }

    /// Appends a row of reactions (one per joint).
    pub fn push(&mut self, t: f64, forces: &[Force]) {
        let start = self.values.len();
        self.values.resize(start + forces.len() * PER_JOINT, 0.0);
        fill_row(forces, &mut self.values[start..]);
        self.time.push(t);
    }

    /// The column of a label.
    pub fn column(&self, label: &str) -> Option<Vec<f64>> {
        let j = self.labels.iter().position(|l| l == label)?;
        let w = self.labels.len();
        Some(self.values.chunks(w).map(|r| r[j]).collect())
    }

    /// As an [`exodyn_mocap::Table`] (for writing a `.sto`).
    pub fn to_table(&self) -> Result<exodyn_mocap::Table, exodyn_mocap::FormatError> {
        let mut t = exodyn_mocap::Table::new("Joint Reactions", self.labels.clone(), false);
        let w = self.labels.len();
        for (i, &time) in self.time.iter().enumerate() {
            t.push_row(time, &self.values[i * w..(i + 1) * w])?;
        }
        Ok(t)
    }
}

/// Joint reactions of a trial as named columns over all its frames (NaN where a frame is not
/// recorded or a joint's reaction is unknown), for writers that take columns (`exodyn analyze`'s
/// `reactions.sto`). Reactions in the joints' child frames unless [`ReactionColumns::new`] says
/// otherwise.
#[derive(Debug, Clone)]
pub struct ReactionColumns {
    solver: ModelReactions,
    frame: ReactionFrame,
    row: Vec<f64>,
    /// `(label, values per trial frame)`, labels as [`reaction_labels`].
    pub columns: Vec<(String, Vec<f64>)>,
}

impl ReactionColumns {
    /// NaN-filled columns for `n_frames` frames of `model`.
    pub fn new(model: &Model, n_frames: usize, frame: ReactionFrame) -> Self {
        let labels = reaction_labels(model);
        ReactionColumns {
            solver: ModelReactions::new(model),
            frame,
            row: vec![0.0; labels.len()],
            columns: labels.into_iter().map(|l| (l, vec![f64::NAN; n_frames])).collect(),
        }
    }

    /// Records frame `f` at `(q, v, a)` with `loads`; joints for which `known(joint index)` is
    /// false (a load in their subtree is unknown) stay NaN.
    #[allow(clippy::too_many_arguments)]
    pub fn record(
        &mut self,
        model: &Model,
        f: usize,
        q: &[f64],
        v: &[f64],
        a: &[f64],
        loads: &[ExternalLoad],
        known: impl Fn(usize) -> bool,
    ) -> Result<(), KineticsError> {
        let forces = self.solver.solve(model, q, v, a, loads, self.frame)?;
        fill_row(forces, &mut self.row);
        for (j, chunk) in self.row.chunks_exact(PER_JOINT).enumerate() {
            if !known(j) {
                continue;
            }
            for (k, x) in chunk.iter().enumerate() {
                if let Some(c) = self.columns.get_mut(j * PER_JOINT + k)
                    && let Some(slot) = c.1.get_mut(f)
                {
                    *slot = *x;
                }
            }
        }
        Ok(())
    }
}
