//! Joint torques of the phase models: constrained inverse dynamics of the 9-DOF model under
//! each frame's contact set, the measured-GRF inverse dynamics of the same model, and the
//! exact sensitivities of the torques to segment masses and inertias (seed 000 Eq. 8).

#![allow(clippy::needless_range_loop, clippy::too_many_arguments)] // index notation of the equations; solver entry points take the state and its options
use super::model::{ExoParameters, SegmentKind};
use super::phases::{Phase, Side};
use super::states::ModelStates;
use crate::DeviceError;
use exodyn_dynamics::{
    Constraint, ConstraintSet, ConstraintWorkspace, Force, Resolution, Workspace,
    constrained_inverse_dynamics, constrained_inverse_dynamics_of,
    constrained_inverse_dynamics_repeat, fk_positions, regressor_times, rnea,
};
use exodyn_model::{Model, Vec3};

/// The six actuated joints in output order (OpenSim coordinate names).
pub const JOINTS: [&str; 6] = [
    "hip_flexion_r",
    "knee_angle_r",
    "ankle_angle_r",
    "hip_flexion_l",
    "knee_angle_l",
    "ankle_angle_l",
];

/// Measured ground reactions of each foot, world frame (x forward, y up): force on the foot
/// [N], centre of pressure [m], free moment about z [N m].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct GroundReactions {
    /// Sample times [s], increasing.
    pub times: Vec<f64>,
    /// Per sample and side (0 right, 1 left): `[fx, fy, cop_x, cop_y, tz]`.
    pub samples: Vec<[[f64; 5]; 2]>,
}

impl GroundReactions {
    /// The reactions of `side` at time `t` (linear interpolation; the end samples held up to
    /// 20 ms beyond the samples, e.g. for the padded times of a filtered trial; 0 further out).
    pub fn at(&self, side: Side, t: f64) -> [f64; 5] {
        let k = if side == Side::Right { 0 } else { 1 };
        let n = self.times.len();
        if n == 0 || t < self.times[0] - 0.02 || t > self.times[n - 1] + 0.02 {
            return [0.0; 5];
        }
        let t = t.clamp(self.times[0], self.times[n - 1]);
        let i = self.times.partition_point(|&x| x <= t).clamp(1, n.max(2) - 1);
        let (t0, t1) = (self.times[i - 1], self.times[i.min(n - 1)]);
        let w = if t1 > t0 { (t - t0) / (t1 - t0) } else { 0.0 };
        let (a, b) = (self.samples[i - 1][k], self.samples[i.min(n - 1)][k]);
        std::array::from_fn(|j| a[j] + w * (b[j] - a[j]))
    }
}

/// Weights of the measured-GRF resolution: torques nearly free (1e-6), contact forces 1.
const WEIGHTS: [f64; 16] =
    [1e-6, 1e-6, 1e-6, 1e-6, 1e-6, 1e-6, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0];

/// How an indeterminate phase (double support, terminal stance) is resolved.
#[derive(Debug, Clone, Copy)]
pub enum Indeterminacy<'a> {
    /// Refuse: an error naming the phase (seed 000's models need a choice there).
    Refuse,
    /// Minimum norm of torques and contact forces.
    LeastNorm,
    /// The contact forces closest to the measured ground reactions that the model's equations
    /// allow (torques free).
    Measured(&'a GroundReactions),
}

/// The compiled model and one constraint set and workspace per phase.
#[derive(Debug, Clone)]
pub struct PhaseSolver {
    /// The 9-DOF model.
    pub model: Model,
    sets: Vec<ConstraintSet>,
    cws: Vec<ConstraintWorkspace>,
    ws: Workspace,
    feet: [usize; 2],
    actuated: [bool; 9],
    joint_dofs: [usize; 6],
    b: Vec<f64>,
    bs: Vec<f64>,
    dirs: Vec<Vec<(usize, [f64; 10])>>,
    params: ExoParameters,
    lumbar: [f64; 3],
}

/// Index of a segment kind's segments in the model (right, left; the HAT once).
fn segments_of(model: &Model, kind: SegmentKind) -> Vec<usize> {
    let names: Vec<String> = match kind {
        SegmentKind::Hat => vec!["hat".into()],
        k => vec![format!("{}_r", k.name()), format!("{}_l", k.name())],
    };
    names.iter().filter_map(|n| model.segment_id(n)).map(|s| s.0).collect()
}

impl PhaseSolver {
    /// Builds the model of `params` and resolves its phase sets.
    pub fn new(params: &ExoParameters) -> Result<PhaseSolver, DeviceError> {
        let spec = params.spec();
        let model = spec.compile().map_err(|e| DeviceError::Dynamics(e.to_string()))?;
        let mut sets = Vec::new();
        let mut cws = Vec::new();
        for p in Phase::ALL {
            let s =
                spec.constraint_sets.iter().find(|s| s.name == p.set_name()).ok_or_else(|| {
                    DeviceError::Dynamics(format!("no constraint set {}", p.set_name()))
                })?;
            let set = ConstraintSet::from_spec(&model, s)?;
            cws.push(ConstraintWorkspace::new(&model, &set));
            sets.push(set);
        }
        let seg = |n: &str| {
            model
                .segment_id(n)
                .map(|s| s.0)
                .ok_or_else(|| DeviceError::Dynamics(format!("no segment {n}")))
        };
        let feet = [seg("foot_r")?, seg("foot_l")?];
        let mut joint_dofs = [0; 6];
        let mut actuated = [false; 9];
        for (k, j) in JOINTS.iter().enumerate() {
            let d = model.dof_id(j).ok_or_else(|| DeviceError::Dynamics(format!("no DOF {j}")))?.0;
            joint_dofs[k] = d;
            actuated[d] = true;
        }
        let ws = Workspace::new(&model);
        Ok(PhaseSolver {
            model,
            sets,
            cws,
            ws,
            feet,
            actuated,
            joint_dofs,
            b: vec![0.0; 9],
            bs: Vec::new(),
            dirs: Vec::new(),
            params: params.clone(),
            lumbar: [0.0; 3],
        })
    }

    /// Sets the driven torso's lumbar state `(λ, λ̇, λ̈)` [rad, rad/s, rad/s²] for the next
    /// solves (see [`ExoParameters::torso_load`]; no effect without a torso).
    pub fn set_lumbar(&mut self, lumbar: [f64; 3]) {
        self.lumbar = lumbar;
    }

    /// The driven torso's base load at `state` (zero without a torso).
    fn torso_load(&self, state: (&[f64], &[f64], &[f64])) -> [f64; 3] {
        let (q, v, a) = state;
        self.params.torso_load([q[2], v[2], a[2]], [a[0], a[1]], self.lumbar)
    }

    /// DOF index of each of [`JOINTS`].
    pub fn joint_dofs(&self) -> [usize; 6] {
        self.joint_dofs
    }

    /// The constraint set of a phase.
    pub fn set(&self, phase: Phase) -> &ConstraintSet {
        &self.sets[phase.index()]
    }

    /// Fills `weights` and `target` for the measured-GRF resolution of `phase` at `(q, t)`.
    fn grf_target(
        &mut self,
        phase: Phase,
        q: &[f64],
        t: f64,
        grf: &GroundReactions,
        out: &mut Vec<f64>,
    ) -> Result<(), DeviceError> {
        fk_positions(&self.model, &mut self.ws, q)?;
        out.clear();
        out.extend(std::iter::repeat_n(0.0, 6));
        let mut last_point = [Vec3::zeros(); 2];
        for c in self.sets[phase.index()].constraints() {
            match c {
                Constraint::Point { segment, point, axes, .. } => {
                    let k = if *segment == self.feet[0] { 0 } else { 1 };
                    let side = if k == 0 { Side::Right } else { Side::Left };
                    let p = self.ws.pose_world()[*segment].transform_point(point);
                    last_point[k] = p;
                    let r = grf.at(side, t);
                    for (ax, on) in axes.iter().enumerate().take(2) {
                        if *on {
                            out.push(r[ax]);
                        }
                    }
                }
                Constraint::Orientation { segment, .. } => {
                    let k = if *segment == self.feet[0] { 0 } else { 1 };
                    let side = if k == 0 { Side::Right } else { Side::Left };
                    let r = grf.at(side, t);
                    let p = last_point[k];
                    out.push((r[2] - p.x) * r[1] - (r[3] - p.y) * r[0] + r[4]);
                }
                _ => {
                    return Err(DeviceError::Dynamics(
                        "unexpected constraint in a phase set".into(),
                    ));
                }
            }
        }
        Ok(())
    }

    /// Joint torques [N m] (in [`JOINTS`] order) of one frame under its phase; the contact
    /// forces are left in the phase's workspace.
    pub fn solve(
        &mut self,
        phase: Phase,
        state: (&[f64], &[f64], &[f64]),
        t: f64,
        how: Indeterminacy,
        scratch: &mut Vec<f64>,
    ) -> Result<[f64; 6], DeviceError> {
        let i = phase.index();
        let m = self.sets[i].rows();
        let determinate = 6 + m <= 9;
        let resolution = match (determinate, how) {
            (true, _) => Resolution::Exact,
            (false, Indeterminacy::Refuse) => Resolution::Exact,
            (false, Indeterminacy::LeastNorm) => Resolution::LeastNorm,
            (false, Indeterminacy::Measured(grf)) => {
                self.grf_target(phase, state.0, t, grf, scratch)?;
                Resolution::WeightedTarget { weights: &WEIGHTS[..6 + m], target: scratch }
            }
        };
        constrained_inverse_dynamics(
            &self.model,
            &mut self.ws,
            &mut self.cws[i],
            &self.sets[i],
            state,
            &self.actuated,
            resolution,
        )
        .map_err(|e| DeviceError::InvalidInput {
            what: format!("t = {t:.4} s, phase {}: {e}", phase.name()),
            hint: "give measured ground reactions (--grf) or choose --weighting least-norm".into(),
        })?;
        if self.params.torso.is_some() {
            // the same system with the torso's wrench on the base rows
            let load = self.torso_load(state);
            let b = rnea(&self.model, &mut self.ws, state.0, state.1, state.2, None)?;
            self.b.copy_from_slice(b);
            for k in 0..3 {
                self.b[k] += load[k];
            }
            constrained_inverse_dynamics_of(
                &mut self.cws[i],
                &self.sets[i],
                &self.b,
                &self.actuated,
                resolution,
            )?;
        }
        let tau = self.cws[i].tau();
        Ok(std::array::from_fn(|k| tau[self.joint_dofs[k]]))
    }

    /// The contact forces of the last [`PhaseSolver::solve`] of `phase` (one per row).
    pub fn lambda(&self, phase: Phase) -> &[f64] {
        self.cws[phase.index()].lambda()
    }

    /// Measured-GRF inverse dynamics of the same model (bottom-up: the ground reactions applied
    /// to the feet at their centres of pressure): joint torques [N m] and the base residual
    /// (force x, y [N], moment about the hip [N m]; with the driven torso's load).
    pub fn measured_id(
        &mut self,
        state: (&[f64], &[f64], &[f64]),
        t: f64,
        grf: &GroundReactions,
        f_ext: &mut Vec<Force>,
    ) -> Result<([f64; 6], [f64; 3]), DeviceError> {
        f_ext.clear();
        f_ext.resize(self.model.n_segments(), Force::zero());
        for (k, side) in [Side::Right, Side::Left].into_iter().enumerate() {
            let r = grf.at(side, t);
            let f = Force::at_point(&Vec3::new(r[0], r[1], 0.0), &Vec3::new(r[2], r[3], 0.0));
            f_ext[self.feet[k]] = Force::new(f.ang + Vec3::new(0.0, 0.0, r[4]), f.lin);
        }
        let load = self.torso_load(state);
        let tau = rnea(&self.model, &mut self.ws, state.0, state.1, state.2, Some(f_ext))?;
        Ok((
            std::array::from_fn(|k| tau[self.joint_dofs[k]]),
            [tau[0] + load[0], tau[1] + load[1], tau[2] + load[2]],
        ))
    }

    /// Sensitivities of the joint torques of one frame to the uncertain parameters: for each
    /// parameter (a segment kind's mass or moment of inertia, on the given sides), `∂τ/∂p` in
    /// [`JOINTS`] order, written to `out[param * 6 + joint]` [N m per kg or per kg m²].
    /// Exact: the torques are linear in the inertial parameters for a given motion.
    pub fn sensitivities(
        &mut self,
        phase: Phase,
        state: (&[f64], &[f64], &[f64]),
        t: f64,
        how: Indeterminacy,
        params: &[UncertainParameter],
        out: &mut [f64],
        scratch: &mut Vec<f64>,
    ) -> Result<(), DeviceError> {
        if out.len() != params.len() * 6 {
            return Err(DeviceError::Mismatch { what: "sensitivity buffer".into() });
        }
        // evaluate J at this state and factorise the phase's system once
        self.solve(phase, state, t, how, scratch)?;
        let i = phase.index();
        let m = self.sets[i].rows();
        let resolution = if 6 + m <= 9 {
            Resolution::Exact
        } else {
            match how {
                Indeterminacy::Measured(_) => Resolution::Weighted(&WEIGHTS[..6 + m]),
                _ => Resolution::LeastNorm,
            }
        };
        self.dirs.clear();
        for p in params {
            self.dirs.push(p.segments.iter().map(|&s| (s, p.direction(&self.model, s))).collect());
        }
        self.bs.resize(params.len() * 9, 0.0);
        regressor_times(
            &self.model,
            &mut self.ws,
            state.0,
            state.1,
            state.2,
            &self.dirs,
            &mut self.bs,
        )?;
        for pi in 0..params.len() {
            self.b.copy_from_slice(&self.bs[pi * 9..(pi + 1) * 9]);
            constrained_inverse_dynamics_repeat(
                &mut self.cws[i],
                &self.sets[i],
                &self.b,
                &self.actuated,
                resolution,
            )?;
            let tau = self.cws[i].tau();
            for k in 0..6 {
                out[pi * 6 + k] = tau[self.joint_dofs[k]];
            }
        }
        Ok(())
    }
}

/// One uncertain parameter of Eq. 8: a segment kind's mass or inertia, on one or both sides,
/// with its standard uncertainty at a fraction of 1 (the human segment's value).
#[derive(Debug, Clone, PartialEq)]
pub struct UncertainParameter {
    /// Display name (`m_thigh`, `I_shank_r`, ...).
    pub name: String,
    /// The model segments it applies to (both sides when tied).
    pub segments: Vec<usize>,
    /// True: the mass [kg]; false: the moment of inertia about the centre of mass [kg m²].
    pub mass: bool,
    /// Uncertainty at fraction 1: the human segment's mass or inertia.
    pub unit_uncertainty: f64,
}

impl UncertainParameter {
    /// `∂π/∂p` of segment `s` (10 inertial parameters about the body origin).
    fn direction(&self, model: &Model, s: usize) -> [f64; 10] {
        if self.mass {
            crate::uncertainty::mass_direction(&model.segments()[s].inertia)
        } else {
            let mut d = [0.0; 10];
            d[9] = 1.0; // Izz (sagittal); I_c about z added at the centre of mass
            d
        }
    }
}

/// The uncertain parameters: masses and inertias of foot, shank, thigh (and the HAT unless
/// `legs_only`), each side its own parameter unless `tied` (seed 000's 8 parameters: tied, with
/// the HAT).
pub fn uncertain_parameters(
    model: &Model,
    params: &ExoParameters,
    legs_only: bool,
    tied: bool,
) -> Vec<UncertainParameter> {
    let mut out = Vec::new();
    for kind in SegmentKind::ALL {
        if legs_only && kind == SegmentKind::Hat {
            continue;
        }
        let segs = segments_of(model, kind);
        let groups: Vec<(String, Vec<usize>)> = if tied || kind == SegmentKind::Hat {
            vec![(kind.name().to_string(), segs)]
        } else {
            segs.iter()
                .zip(["r", "l"])
                .map(|(s, side)| (format!("{}_{side}", kind.name()), vec![*s]))
                .collect()
        };
        let h = params.human[kind as usize];
        for (name, segments) in groups {
            out.push(UncertainParameter {
                name: format!("m_{name}"),
                segments: segments.clone(),
                mass: true,
                unit_uncertainty: h.mass,
            });
            out.push(UncertainParameter {
                name: format!("I_{name}"),
                segments,
                mass: false,
                unit_uncertainty: h.inertia,
            });
        }
    }
    out
}

/// Per-frame torques of a whole trial under its phase schedule: `[frame][joint]` [N m].
pub fn trial_torques(
    solver: &mut PhaseSolver,
    states: &ModelStates,
    phases: &[Phase],
    how: Indeterminacy,
) -> Result<Vec<[f64; 6]>, DeviceError> {
    let mut scratch = Vec::with_capacity(16);
    (0..states.n_frames())
        .map(|f| {
            solver.set_lumbar(states.lumbar(f));
            solver.solve(phases[f], states.frame(f), states.times[f], how, &mut scratch)
        })
        .collect()
}

impl GroundReactions {
    /// Reads the sagittal ground reactions from an OpenSim ground-reaction table: per foot the
    /// columns `<prefix>vx`, `vy` (force [N]), `px`, `py` (centre of pressure [m]) and, when
    /// present, the free moment `<torque prefix>z` [N m]. Prefixes tried (right, left):
    /// `ground_force_` / `1_ground_force_` (torques `ground_torque_` / `1_ground_torque_`,
    /// OpenSim's example files), `R_ground_force_` / `L_ground_force_`,
    /// `r_ground_force_` / `l_ground_force_`. `source` names the file in messages.
    pub fn from_table(
        table: &exodyn_mocap::Table,
        source: &str,
    ) -> Result<GroundReactions, DeviceError> {
        let pairs = [
            (("ground_force_", "ground_torque_"), ("1_ground_force_", "1_ground_torque_")),
            (("R_ground_force_", "R_ground_torque_"), ("L_ground_force_", "L_ground_torque_")),
            (("r_ground_force_", "r_ground_torque_"), ("l_ground_force_", "l_ground_torque_")),
        ];
        let Some(((rf, rt), (lf, lt))) = pairs.iter().find(|((r, _), (l, _))| {
            table.column_index(&format!("{r}vy")).is_some()
                && table.column_index(&format!("{l}vy")).is_some()
        }) else {
            return Err(DeviceError::InvalidInput {
                what: format!(
                    "{source}: no ground-reaction columns of both feet (e.g. `ground_force_vy` and `1_ground_force_vy`)"
                ),
                hint: "give OpenSim's ground-reaction .mot (force v, point p, torque per foot)"
                    .into(),
            });
        };
        let col = |name: String, needed: bool| -> Result<Option<Vec<f64>>, DeviceError> {
            match table.column_by_name(&name) {
                Some(c) => {
                    if let Some(i) = c.iter().position(|x| !x.is_finite()) {
                        return Err(DeviceError::InvalidInput {
                            what: format!(
                                "{source}: column `{name}` is not a number at row {}",
                                i + 1
                            ),
                            hint: "fill the gap or trim the file".into(),
                        });
                    }
                    Ok(Some(c))
                }
                None if needed => Err(DeviceError::InvalidInput {
                    what: format!("{source}: no column `{name}`"),
                    hint: "a ground-reaction file needs force vx, vy and point px, py per foot"
                        .into(),
                }),
                None => Ok(None),
            }
        };
        let mut sides = Vec::new();
        for (f, t) in [(rf, rt), (lf, lt)] {
            let get = |s: &str| col(format!("{f}{s}"), true).map(|c| c.unwrap_or_default());
            let tz = col(format!("{t}z"), false)?;
            sides.push([
                get("vx")?,
                get("vy")?,
                get("px")?,
                get("py")?,
                tz.unwrap_or_else(|| vec![0.0; table.time.len()]),
            ]);
        }
        let n = table.time.len();
        if table.time.windows(2).any(|w| w[1] < w[0]) {
            return Err(DeviceError::InvalidInput {
                what: format!("{source}: times decrease"),
                hint: "sort the rows by time".into(),
            });
        }
        let samples = (0..n)
            .map(|i| std::array::from_fn(|k| std::array::from_fn(|c| sides[k][c][i])))
            .collect();
        Ok(GroundReactions { times: table.time.clone(), samples })
    }
}
