//! `exodyn dyn <rnea|crba|aba|bias|fk|energy>`: rigid-body dynamics on a CSV of states.
//!
//! Columns are matched by name (order free, extra columns ignored): `time` (optional, copied
//! through), `q:<coordinate>` (every configuration coordinate, see `exodyn_model` for names),
//! `v:<dof>`, `a:<dof>` (rnea), `tau:<dof>` (aba). Outputs, one row per input row:
//! rnea/bias `tau:<dof>`, aba `a:<dof>`, crba `M:<dof_i>:<dof_j>` (row-major), fk
//! `frame:<frame>:x|y|z` and `com:x|y|z` (world, m), energy `kinetic`, `potential`, `total` (J),
//! reactions `reaction:<joint>:fx|fy|fz|mx|my|mz` (N, N m; the parent-on-child wrench at the
//! joint origin, in the joint's child frame by default: Pinocchio's `data.f`), kinematics
//! `link:<segment>:<quantity>:x|y|z` (world frame; origin, origin_vel, origin_acc, com, com_vel,
//! com_acc, omega, alpha).

use anyhow::{Context, bail};
use exodyn_dynamics::{
    LinkState, ReactionFrame, Workspace, aba, bias_forces, center_of_mass, crba, fk, fk_positions,
    frame_pose, joint_reactions, kinetic_energy, link_kinematics, potential_energy, rnea,
};
use exodyn_model::{FrameId, Model, Vec3, samples};
use exodyn_report::{Provenance, write_atomic};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The algorithm to run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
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
    /// Joint reactions (the wrench the parent applies to the child through each joint, moment
    /// about the joint origin): needs q, v, a; writes reaction:<joint>:fx|fy|fz|mx|my|mz.
    Reactions,
    /// Link kinematics in the world frame (origin and centre of mass positions, velocities,
    /// accelerations; angular velocity and acceleration): needs q, v, a.
    Kinematics,
}

/// Arguments of `exodyn dyn`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// What to compute.
    #[arg(value_enum)]
    pub algorithm: Algorithm,
    /// The model: a model file, or `sample:<name>` for a built-in sample (pendulum,
    /// double_pendulum, seven_segment, seven_segment_swing, lower_body_3d, planar7, spatial21,
    /// balance_leg5).
    #[arg(short, long)]
    pub model: String,
    /// Input CSV of states (header row; columns q:<coordinate>, v:<dof>, a:<dof>, tau:<dof>,
    /// optional time [s]); SI units (rad, m, rad/s, m/s, N m, N).
    #[arg(short, long)]
    pub input: PathBuf,
    /// Output CSV (a provenance sidecar <output>.json is written beside it).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Gravity in the world frame [m/s²] as x,y,z (default: the model's own).
    #[arg(long, value_parser = parse_vec3, allow_hyphen_values = true)]
    pub gravity: Option<Vec3>,
    /// reactions: the axes of the reported wrenches: child (the joint's child frame, as
    /// Pinocchio's data.f), parent (the parent segment's body frame) or world.
    #[arg(long, default_value = "child", value_parser = parse_reaction_frame)]
    pub frame: ReactionFrame,
    /// Overwrite existing output files.
    #[arg(long)]
    pub force: bool,
    /// Write results that are not finite (inf, NaN: inputs beyond double precision's range)
    /// instead of stopping at the first (they are counted in the summary and the provenance).
    #[arg(long)]
    pub allow_nonfinite: bool,
}

/// Parses `child`, `parent` or `world` (`ground`, `lab`).
pub fn parse_reaction_frame(s: &str) -> Result<ReactionFrame, String> {
    ReactionFrame::parse(s).ok_or_else(|| format!("`{s}`: expected child, parent or world"))
}

/// The quantities `dyn kinematics` writes per link, in column order.
const LINK_QUANTITIES: [&str; 8] =
    ["origin", "origin_vel", "origin_acc", "com", "com_vel", "com_acc", "omega", "alpha"];

/// Parses `x,y,z` into a vector.
pub fn parse_vec3(s: &str) -> Result<Vec3, String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != 3 {
        return Err(format!("expected three numbers x,y,z, got `{s}`"));
    }
    let mut v = [0.0; 3];
    for (x, p) in v.iter_mut().zip(&parts) {
        *x = p.parse::<f64>().map_err(|_| format!("`{p}` is not a number"))?;
        if !x.is_finite() {
            return Err(format!("`{p}` is not a finite number"));
        }
    }
    Ok(Vec3::new(v[0], v[1], v[2]))
}

/// Loads a model given on the command line: `sample:<name>` for a built-in sample, otherwise
/// a model file (TOML, URDF or .osim), through the one loader of `exodyn model`.
pub fn load_model(arg: &str) -> anyhow::Result<Model> {
    Ok(super::model::load_model(arg)?.model)
}

pub use exodyn_pipeline::states::States;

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

/// Runs `exodyn dyn`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let loaded = super::model::load_model(&args.model)?;
    let mut model = loaded.model;
    if let Some(g) = args.gravity {
        model = model.with_gravity(g);
    }
    // a coupled model's inverse dynamics is over its independent coordinates (Gᵀτ) with the
    // couplings' shares; the other algorithms work on the full coordinates as given
    let mut coupled = match (args.algorithm, loaded.couplings.is_empty()) {
        (_, true) => None,
        (Algorithm::Rnea, false) => Some(
            exodyn_dynamics::CoupledModel::new(&model, &loaded.couplings)
                .with_context(|| format!("model {}", args.model))?,
        ),
        (_, false) => {
            eprintln!(
                "note: model {} has {} coupling(s); `dyn` applies them in rnea only (the other algorithms take the coordinates as given)",
                args.model,
                loaded.couplings.len()
            );
            None
        }
    };
    let states = States::read(&args.input)?;
    let time_col = states.column("time").ok();
    let q_cols = states.columns("q:", model.q_names())?;
    let needs_v = matches!(
        args.algorithm,
        Algorithm::Rnea
            | Algorithm::Aba
            | Algorithm::Bias
            | Algorithm::Energy
            | Algorithm::Reactions
            | Algorithm::Kinematics
    );
    let v_cols = if needs_v { states.columns("v:", model.dof_names())? } else { vec![] };
    let x_cols = match args.algorithm {
        Algorithm::Rnea | Algorithm::Reactions | Algorithm::Kinematics => {
            states.columns("a:", model.dof_names())?
        }
        Algorithm::Aba => states.columns("tau:", model.dof_names())?,
        _ => vec![],
    };
    let dofs = model.dof_names();
    let mut header: Vec<String> = time_col.iter().map(|_| "time".to_string()).collect();
    match args.algorithm {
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

    let mut ws = Workspace::new(&model);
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
        check_quaternions(&model, &mut q, &args.input, states.line(r))?;
        states.fill(r, &v_cols, &mut v[..v_cols.len()])?;
        states.fill(r, &x_cols, &mut x[..x_cols.len()])?;
        row.clear();
        if let Some(tc) = time_col {
            let mut t = [0.0];
            states.fill(r, &[tc], &mut t)?;
            row.push(t[0]);
        }
        let ctx = || format!("{}: line {}", args.input.display(), states.line(r));
        match args.algorithm {
            Algorithm::Rnea => match coupled.as_mut() {
                Some(c) => {
                    let (tau, share) =
                        c.inverse_dynamics(&model, &mut ws, &q, &v, &x, None).with_context(ctx)?;
                    row.extend_from_slice(tau);
                    row.extend_from_slice(share);
                }
                None => row
                    .extend_from_slice(rnea(&model, &mut ws, &q, &v, &x, None).with_context(ctx)?),
            },
            Algorithm::Bias => {
                row.extend_from_slice(bias_forces(&model, &mut ws, &q, &v).with_context(ctx)?)
            }
            Algorithm::Aba => {
                row.extend_from_slice(aba(&model, &mut ws, &q, &v, &x, None).with_context(ctx)?)
            }
            Algorithm::Crba => {
                let m = crba(&model, &mut ws, &q).with_context(ctx)?;
                for i in 0..nv {
                    for j in 0..nv {
                        row.push(m[(i, j)]);
                    }
                }
            }
            Algorithm::Fk => {
                fk_positions(&model, &mut ws, &q).with_context(ctx)?;
                for f in 0..model.frames().len() {
                    let p = frame_pose(&model, &ws, FrameId(f)).with_context(ctx)?.trans;
                    row.extend_from_slice(&[p.x, p.y, p.z]);
                }
                let c = center_of_mass(&model, &ws);
                row.extend_from_slice(&[c.x, c.y, c.z]);
            }
            Algorithm::Energy => {
                fk(&model, &mut ws, &q, &v, &zeros).with_context(ctx)?;
                let (t, p) = (kinetic_energy(&model, &ws), potential_energy(&model, &ws));
                row.extend_from_slice(&[t, p, t + p]);
            }
            Algorithm::Reactions => {
                let f = joint_reactions(&model, &mut ws, &q, &v, &x, None, args.frame)
                    .with_context(ctx)?;
                for w in f {
                    row.extend_from_slice(&[w.lin.x, w.lin.y, w.lin.z, w.ang.x, w.ang.y, w.ang.z]);
                }
            }
            Algorithm::Kinematics => {
                link_kinematics(&model, &mut ws, &q, &v, &x, &mut links).with_context(ctx)?;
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
                if !args.allow_nonfinite {
                    anyhow::bail!(
                        "{}: line {}: the result {} is {val} (not finite): the row's values are beyond what double precision can compute with; check them, or pass --allow-nonfinite to write such results",
                        args.input.display(),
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
        .setting("algorithm", format!("{:?}", args.algorithm).to_lowercase())
        .setting("model", &args.model)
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
    if args.allow_nonfinite {
        prov = prov.setting("nonfinite_results_written", nonfinite);
    }
    if let Some(c) = &coupled {
        prov = prov
            .setting("couplings", c.names().join(", "))
            .convention("coupled model: tau:<dof> over the independent coordinates, tau_y = G^T tau (conjugate to their rates); coupling_share:<dof> the full generalised force at each dependent DOF, which the coupling carries; dependent coordinates recomputed from the independent ones (docs/theory/coupling.md)");
    }
    if args.algorithm == Algorithm::Reactions {
        prov = prov
            .setting("reaction_frame", args.frame.name())
            .convention("reaction:<joint>: the wrench the parent (or the world) applies to the child segment through the joint, moment about the joint origin (the joint's child frame origin), axes of the --frame (child: the joint's child frame, Pinocchio's data.f)");
    }
    prov.add_input(&args.input)
        .with_context(|| format!("{}: cannot read", args.input.display()))?;
    let model_path = Path::new(&args.model);
    if model_path.exists() {
        prov.add_input(model_path)?;
    }
    exodyn_report::write_with_sidecar(&args.output, out, &prov, args.force)?;

    println!(
        "exodyn dyn {}: model {} ({} DOFs, {} segments), {} rows from {} -> {}",
        format!("{:?}", args.algorithm).to_lowercase(),
        model.name(),
        nv,
        model.n_segments(),
        states.n_rows(),
        args.input.display(),
        args.output.display()
    );
    if nonfinite > 0 {
        println!("note: {nonfinite} result(s) are not finite (written as --allow-nonfinite asks)");
    }
    let first = usize::from(time_col.is_some());
    let shown: Vec<String> =
        header.iter().zip(&peak).skip(first).take(8).map(|(h, p)| format!("{h} {p:.4}")).collect();
    println!(
        "max |value| per column: {}{}",
        shown.join(", "),
        if header.len() - first > 8 { ", ..." } else { "" }
    );
    Ok(())
}

/// Demo part "dynamics": a 0.5 s swing of the seed 000 swing-phase chain simulated with RK4
/// (stance joints held by PD control, swing leg passive), then inverse dynamics (RNEA) on the
/// simulated states, which must reproduce the applied torques. Writes
/// `dynamics_swing.csv` (+ `.json` sidecar) in `dir`, a valid `exodyn dyn` input.
pub fn demo_part(dir: &Path) -> anyhow::Result<String> {
    use exodyn_dynamics::Integrator;
    let model = samples::seven_segment_swing();
    let nv = model.nv();
    let names = model.dof_names().to_vec();
    let q0 = [0.05, 0.05, 0.10, -0.35, 0.50, 0.0];
    let mut q = q0.to_vec();
    let mut v = vec![0.0, 0.0, 0.0, 2.0, 1.5, 0.0];
    // stance ankle, knee and hip held at q0 (PD, kp = 3000 N m/rad, kd = 150 N m s/rad)
    let control = move |_t: f64, q: &[f64], v: &[f64], tau: &mut [f64]| {
        for k in 0..tau.len() {
            tau[k] = if k < 3 { 3000.0 * (q0[k] - q[k]) - 150.0 * v[k] } else { 0.0 };
        }
    };
    let mut ws = Workspace::new(&model);
    let mut int = Integrator::new(&model);
    let (dt, steps, every) = (1e-3, 500, 10);
    let mut tau = vec![0.0; nv];
    let mut csv = String::from("time");
    for p in ["q", "v", "a", "tau"] {
        for n in &names {
            let _ = write!(csv, ",{p}:{n}");
        }
    }
    csv.push('\n');
    let mut max_err = 0.0f64;
    let mut peak = vec![0.0f64; nv];
    let zeros = vec![0.0; nv];
    fk(&model, &mut ws, &q, &v, &zeros)?;
    let e0 = kinetic_energy(&model, &ws) + potential_energy(&model, &ws);
    let mut work = 0.0;
    for k in 0..=steps {
        let t = k as f64 * dt;
        control(t, &q, &v, &mut tau);
        if k % every == 0 {
            let a = aba(&model, &mut ws, &q, &v, &tau, None)?.to_vec();
            let tau_id = rnea(&model, &mut ws, &q, &v, &a, None)?;
            for i in 0..nv {
                max_err = max_err.max((tau_id[i] - tau[i]).abs());
                peak[i] = peak[i].max(tau[i].abs());
            }
            let _ = write!(csv, "{t}");
            for x in q.iter().chain(&v).chain(&a).chain(&tau) {
                let _ = write!(csv, ",{x}");
            }
            csv.push('\n');
        }
        if k < steps {
            // actuator work by the trapezoidal rule on the power τ·v
            let p0: f64 = tau.iter().zip(&v).map(|(a, b)| a * b).sum();
            int.rk4_step(&model, &mut ws, t, dt, &mut q, &mut v, control)?;
            control(t + dt, &q, &v, &mut tau);
            let p1: f64 = tau.iter().zip(&v).map(|(a, b)| a * b).sum();
            work += 0.5 * dt * (p0 + p1);
        }
    }
    fk(&model, &mut ws, &q, &v, &zeros)?;
    let e1 = kinetic_energy(&model, &ws) + potential_energy(&model, &ws);
    let path = dir.join("dynamics_swing.csv");
    write_atomic(&path, csv.as_bytes(), true)?;
    let prov = Provenance::for_this_run()
        .setting("model", "sample:seven_segment_swing")
        .setting("integrator", "RK4, dt = 1 ms, rows every 10 ms")
        .setting("control", "stance joints PD kp=3000 N m/rad kd=150 N m s/rad; swing leg passive")
        .unit("q", "rad")
        .unit("v", "rad/s")
        .unit("a", "rad/s^2")
        .unit("tau", "N m")
        .convention("tau: joint moment applied to the child segment, positive along the DOF");
    write_atomic(
        &PathBuf::from(format!("{}.json", path.display())),
        prov.to_json().as_bytes(),
        true,
    )?;
    let knee = model.dof_id("knee_l").map_or(0, |d| d.index());
    Ok(format!(
        "seven-segment swing (seed 000, 6 DOFs): 0.5 s simulated with RK4 at 1 ms; knee_l {:.3} -> {:.3} rad\n\
         inverse dynamics (RNEA) on the {} simulated states reproduces the applied torques to {:.1e} N m\n\
         peak stance torques: ankle_r {:.1} N m, knee_r {:.1} N m, hip_r {:.1} N m\n\
         energy balance: E(0.5 s) - E(0) = {:.4} J, actuator work = {:.4} J\n\
         wrote {}",
        q0[knee],
        q[knee],
        steps / every + 1,
        max_err,
        peak[0],
        peak[1],
        peak[2],
        e1 - e0,
        work,
        path.display()
    ))
}
