//! Rigid-body dynamics over a states table (`exodyn dyn <algorithm>`): one output row per
//! input row. Columns are matched by name (order free, extra columns ignored): `time`
//! (optional, copied through), `q:<coordinate>`, `v:<dof>`, `a:<dof>` (rnea, reactions,
//! kinematics), `tau:<dof>` (aba). Outputs: rnea/bias `tau:<dof>` [N m or N], aba `a:<dof>`,
//! crba `M:<dof_i>:<dof_j>` (row-major), fk `frame:<frame>:x|y|z` and `com:x|y|z` (world, m),
//! energy `kinetic`, `potential`, `total` (J), reactions `reaction:<joint>:fx|fy|fz|mx|my|mz`
//! (N, N m), kinematics `link:<segment>:<quantity>:x|y|z` (world frame).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use exodyn_dynamics::{
    LinkState, ReactionFrame, Workspace, aba, bias_forces, center_of_mass, crba, fk, fk_positions,
    frame_pose, joint_reactions, kinetic_energy, link_kinematics, potential_energy, rnea,
};
use exodyn_model::{FrameId, Model};
use exodyn_report::Provenance;

use crate::states::States;

/// The algorithm to run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Algorithm {
    /// Inverse dynamics τ = M(q) a + C(q, v) v + g(q): needs q, v, a; writes tau.
    Rnea,
    /// Mass matrix M(q): needs q; writes M:<dof_i>:<dof_j>.
    Crba,
    /// Forward dynamics a = M⁻¹ (τ − C v − g): needs q, v, tau; writes a.
    Aba,
    /// Bias forces C(q, v) v + g(q): needs q, v; writes tau.
    Bias,
    /// Forward kinematics: needs q; writes frame positions and the centre of mass.
    Fk,
    /// Kinetic, potential and total energy: needs q, v.
    Energy,
    /// Joint reactions (parent on child, moment about the joint origin): needs q, v, a.
    Reactions,
    /// Link kinematics in the world frame: needs q, v, a.
    Kinematics,
}

/// Options of `exodyn dyn`.
#[derive(Debug, Clone)]
pub struct DynOptions<'a> {
    /// What to compute.
    pub algorithm: Algorithm,
    /// The model (with the gravity to use).
    pub model: &'a Model,
    /// Its coordinate couplings (applied by rnea only).
    pub couplings: &'a [exodyn_model::CouplingSpec],
    /// How the model was given (a file, recorded as an input when it exists, or
    /// `sample:<name>`).
    pub model_label: String,
    /// The states CSV (SI units: rad, m, rad/s, m/s, N m, N).
    pub input: PathBuf,
    /// Axes of the reported reactions.
    pub frame: ReactionFrame,
    /// Write results that are not finite instead of stopping at the first.
    pub allow_nonfinite: bool,
}

/// The algorithm's output table.
pub struct DynTable {
    /// CSV: the header, then one row per state.
    pub csv: String,
    /// Provenance of the CSV.
    pub provenance: Provenance,
    /// The output columns.
    pub header: Vec<String>,
    /// Per output column, its largest |value| (units of the column).
    pub peak: Vec<f64>,
    /// Results that are not finite (written as `allow_nonfinite` asks).
    pub nonfinite: usize,
    /// Rows computed.
    pub rows: usize,
    /// The input has a `time` column (the first output column).
    pub has_time: bool,
}

/// The quantities `dyn kinematics` writes per link, in column order.
const LINK_QUANTITIES: [&str; 8] =
    ["origin", "origin_vel", "origin_acc", "com", "com_vel", "com_acc", "omega", "alpha"];

/// Normalises the quaternions of `q` in place; a quaternion whose norm is off by more than
/// 1e-3 is rejected (the row is probably not a configuration of this model).
fn check_quaternions(model: &Model, q: &mut [f64], path: &Path, line: u64) -> anyhow::Result<()> {
    use exodyn_model::JointModel;
    for j in model.joints() {
        let o = match j.model {
            JointModel::Spherical => j.q_offset,
            JointModel::Free => j.q_offset + 3,
            _ => continue,
        };
        let n = q[o..o + 4].iter().map(|x| x * x).sum::<f64>().sqrt();
        if (n - 1.0).abs() > 1e-3 {
            bail!(
                "{}: line {line}: quaternion of joint `{}` has norm {n:.6} (hint: columns q:{}_qw..qz must hold a unit quaternion)",
                path.display(),
                j.name,
                j.name
            );
        }
    }
    model.normalize_q(q);
    Ok(())
}

/// Runs `o.algorithm` on every row of `o.input`; errors name the file, line and column.
pub fn dyn_table(o: &DynOptions) -> anyhow::Result<DynTable> {
    let model = o.model;
    let mut coupled = match (o.algorithm, o.couplings.is_empty()) {
        (_, true) => None,
        (Algorithm::Rnea, false) => Some(
            exodyn_dynamics::CoupledModel::new(model, o.couplings)
                .with_context(|| format!("model {}", o.model_label))?,
        ),
        (_, false) => None,
    };
    let states = States::read(&o.input)?;
    let time_col = states.column("time").ok();
    let q_cols = states.columns("q:", model.q_names())?;
    let needs_v = matches!(
        o.algorithm,
        Algorithm::Rnea
            | Algorithm::Aba
            | Algorithm::Bias
            | Algorithm::Energy
            | Algorithm::Reactions
            | Algorithm::Kinematics
    );
    let v_cols = if needs_v { states.columns("v:", model.dof_names())? } else { vec![] };
    let x_cols = match o.algorithm {
        Algorithm::Rnea | Algorithm::Reactions | Algorithm::Kinematics => {
            states.columns("a:", model.dof_names())?
        }
        Algorithm::Aba => states.columns("tau:", model.dof_names())?,
        _ => vec![],
    };
    let dofs = model.dof_names();
    let mut header: Vec<String> = time_col.iter().map(|_| "time".to_string()).collect();
    match o.algorithm {
        Algorithm::Rnea if coupled.is_some() => {
            let c = coupled.as_ref().map_or(&[][..], |c| c.independent_dofs());
            header.extend(c.iter().map(|&d| format!("tau:{}", dofs[d])));
            let c = coupled.as_ref().map_or(&[][..], |c| c.dependent_dofs());
            header.extend(c.iter().map(|&d| format!("coupling_share:{}", dofs[d])));
        }
        Algorithm::Rnea | Algorithm::Bias => header.extend(dofs.iter().map(|d| format!("tau:{d}"))),
        Algorithm::Aba => header.extend(dofs.iter().map(|d| format!("a:{d}"))),
        Algorithm::Crba => {
            for di in dofs {
                header.extend(dofs.iter().map(|dj| format!("M:{di}:{dj}")));
            }
        }
        Algorithm::Fk => {
            for f in model.frames() {
                header.extend(["x", "y", "z"].iter().map(|c| format!("frame:{}:{c}", f.name)));
            }
            header.extend(["com:x", "com:y", "com:z"].map(String::from));
        }
        Algorithm::Energy => header.extend(["kinetic", "potential", "total"].map(String::from)),
        Algorithm::Reactions => {
            for j in model.joints() {
                header.extend(
                    ["fx", "fy", "fz", "mx", "my", "mz"]
                        .iter()
                        .map(|c| format!("reaction:{}:{c}", j.name)),
                );
            }
        }
        Algorithm::Kinematics => {
            for s in model.segments() {
                for quantity in LINK_QUANTITIES {
                    header.extend(
                        ["x", "y", "z"].iter().map(|c| format!("link:{}:{quantity}:{c}", s.name)),
                    );
                }
            }
        }
    }
    let mut links = vec![LinkState::zero(); model.n_segments()];

    let mut ws = Workspace::new(model);
    let (nq, nv) = (model.nq(), model.nv());
    let (mut q, mut v, mut x) = (vec![0.0; nq], vec![0.0; nv], vec![0.0; nv]);
    let zeros = vec![0.0; nv];
    let mut out = String::new();
    out.push_str(&header.join(","));
    out.push('\n');
    let mut row: Vec<f64> = Vec::with_capacity(header.len());
    let mut peak = vec![0.0f64; header.len()];
    let mut nonfinite = 0usize;
    for r in 0..states.n_rows() {
        states.fill(r, &q_cols, &mut q)?;
        check_quaternions(model, &mut q, &o.input, states.line(r))?;
        states.fill(r, &v_cols, &mut v[..v_cols.len()])?;
        states.fill(r, &x_cols, &mut x[..x_cols.len()])?;
        row.clear();
        if let Some(tc) = time_col {
            let mut t = [0.0];
            states.fill(r, &[tc], &mut t)?;
            row.push(t[0]);
        }
        let ctx = || format!("{}: line {}", o.input.display(), states.line(r));
        match o.algorithm {
            Algorithm::Rnea => match coupled.as_mut() {
                Some(c) => {
                    let (tau, share) =
                        c.inverse_dynamics(model, &mut ws, &q, &v, &x, None).with_context(ctx)?;
                    row.extend_from_slice(tau);
                    row.extend_from_slice(share);
                }
                None => {
                    row.extend_from_slice(rnea(model, &mut ws, &q, &v, &x, None).with_context(ctx)?)
                }
            },
            Algorithm::Bias => {
                row.extend_from_slice(bias_forces(model, &mut ws, &q, &v).with_context(ctx)?)
            }
            Algorithm::Aba => {
                row.extend_from_slice(aba(model, &mut ws, &q, &v, &x, None).with_context(ctx)?)
            }
            Algorithm::Crba => {
                let m = crba(model, &mut ws, &q).with_context(ctx)?;
                for i in 0..nv {
                    for j in 0..nv {
                        row.push(m[(i, j)]);
                    }
                }
            }
            Algorithm::Fk => {
                fk_positions(model, &mut ws, &q).with_context(ctx)?;
                for f in 0..model.frames().len() {
                    let p = frame_pose(model, &ws, FrameId(f)).with_context(ctx)?.trans;
                    row.extend_from_slice(&[p.x, p.y, p.z]);
                }
                let c = center_of_mass(model, &ws);
                row.extend_from_slice(&[c.x, c.y, c.z]);
            }
            Algorithm::Energy => {
                fk(model, &mut ws, &q, &v, &zeros).with_context(ctx)?;
                let (t, p) = (kinetic_energy(model, &ws), potential_energy(model, &ws));
                row.extend_from_slice(&[t, p, t + p]);
            }
            Algorithm::Reactions => {
                let f =
                    joint_reactions(model, &mut ws, &q, &v, &x, None, o.frame).with_context(ctx)?;
                for w in f {
                    row.extend_from_slice(&[w.lin.x, w.lin.y, w.lin.z, w.ang.x, w.ang.y, w.ang.z]);
                }
            }
            Algorithm::Kinematics => {
                link_kinematics(model, &mut ws, &q, &v, &x, &mut links).with_context(ctx)?;
                for l in &links {
                    for p in [
                        l.origin,
                        l.origin_vel,
                        l.origin_acc,
                        l.com,
                        l.com_vel,
                        l.com_acc,
                        l.omega,
                        l.alpha,
                    ] {
                        row.extend_from_slice(&[p.x, p.y, p.z]);
                    }
                }
            }
        }
        for (k, val) in row.iter().enumerate() {
            if !val.is_finite() {
                if !o.allow_nonfinite {
                    anyhow::bail!(
                        "{}: line {}: the result {} is {val} (not finite): the row's values are beyond what double precision can compute with; check them, or pass --allow-nonfinite to write such results",
                        o.input.display(),
                        states.line(r),
                        header[k]
                    );
                }
                nonfinite += 1;
            }
            peak[k] = peak[k].max(val.abs());
            if k > 0 {
                out.push(',');
            }
            let _ = write!(out, "{val}");
        }
        out.push('\n');
    }

    let mut prov = Provenance::for_this_run()
        .setting("algorithm", format!("{:?}", o.algorithm).to_lowercase())
        .setting("model", &o.model_label)
        .setting("gravity_m_per_s2", format!("{},{},{}", model.gravity().x, model.gravity().y, model.gravity().z))
        .unit("q", "rad (revolute), m (prismatic/translation), unit quaternion (w,x,y,z)")
        .unit("v", "rad/s or m/s")
        .unit("a", "rad/s^2 or m/s^2")
        .unit("tau", "N m (rotational DOF) or N (translational DOF)")
        .unit("M", "kg m^2, kg m or kg")
        .unit("position", "m")
        .unit("energy", "J")
        .convention("tau: generalised force applied by the joint to its child segment, positive along the DOF (internal joint moment)")
        .convention("angles: relative, child segment with respect to parent, right-hand rule about the joint axis")
        .convention("positions: world frame of the model")
        .unit("reaction", "N (fx, fy, fz), N m (mx, my, mz)")
        .unit("link", "m, m/s, m/s^2 (origin*, com*); rad/s (omega), rad/s^2 (alpha)")
        .convention("link kinematics: world frame; accelerations are the classical ones (d/dt of the velocities), without gravity");
    if o.allow_nonfinite {
        prov = prov.setting("nonfinite_results_written", nonfinite);
    }
    if let Some(c) = &coupled {
        prov = prov
            .setting("couplings", c.names().join(", "))
            .convention("coupled model: tau:<dof> over the independent coordinates, tau_y = G^T tau (conjugate to their rates); coupling_share:<dof> the full generalised force at each dependent DOF, which the coupling carries; dependent coordinates recomputed from the independent ones (docs/theory/coupling.md)");
    }
    if o.algorithm == Algorithm::Reactions {
        prov = prov
            .setting("reaction_frame", o.frame.name())
            .convention("reaction:<joint>: the wrench the parent (or the world) applies to the child segment through the joint, moment about the joint origin (the joint's child frame origin), axes of the --frame (child: the joint's child frame, Pinocchio's data.f)");
    }
    prov.add_input(&o.input).with_context(|| format!("{}: cannot read", o.input.display()))?;
    let model_path = Path::new(&o.model_label);
    if model_path.exists() {
        prov.add_input(model_path)?;
    }
    Ok(DynTable {
        csv: out,
        provenance: prov,
        peak,
        nonfinite,
        rows: states.n_rows(),
        has_time: time_col.is_some(),
        header,
    })
}
