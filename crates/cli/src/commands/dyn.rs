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

//!
//! The algorithms run in the pipeline ([`exodyn_pipeline::dyn_table`]); this file parses,
//! calls, writes and prints.

use exodyn_dynamics::{ReactionFrame, Workspace, aba, fk, kinetic_energy, potential_energy, rnea};
use exodyn_model::{Model, Vec3, samples};
use exodyn_pipeline::dyn_table::{self, DynOptions, dyn_table};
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

/// Runs `exodyn dyn`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let loaded = super::model::load_model(&args.model)?;
    let mut model = loaded.model;
    if let Some(g) = args.gravity {
        model = model.with_gravity(g);
    }
    // a coupled model's inverse dynamics is over its independent coordinates (Gᵀτ) with the
    // couplings' shares; the other algorithms work on the full coordinates as given
    if args.algorithm != Algorithm::Rnea && !loaded.couplings.is_empty() {
        eprintln!(
            "note: model {} has {} coupling(s); `dyn` applies them in rnea only (the other algorithms take the coordinates as given)",
            args.model,
            loaded.couplings.len()
        );
    }
    let r = dyn_table(&DynOptions {
        algorithm: match args.algorithm {
            Algorithm::Rnea => dyn_table::Algorithm::Rnea,
            Algorithm::Crba => dyn_table::Algorithm::Crba,
            Algorithm::Aba => dyn_table::Algorithm::Aba,
            Algorithm::Bias => dyn_table::Algorithm::Bias,
            Algorithm::Fk => dyn_table::Algorithm::Fk,
            Algorithm::Energy => dyn_table::Algorithm::Energy,
            Algorithm::Reactions => dyn_table::Algorithm::Reactions,
            Algorithm::Kinematics => dyn_table::Algorithm::Kinematics,
        },
        model: &model,
        couplings: &loaded.couplings,
        model_label: args.model.clone(),
        input: args.input.clone(),
        frame: args.frame,
        allow_nonfinite: args.allow_nonfinite,
    })?;
    exodyn_report::write_with_sidecar(&args.output, r.csv.as_str(), &r.provenance, args.force)?;

    println!(
        "exodyn dyn {}: model {} ({} DOFs, {} segments), {} rows from {} -> {}",
        format!("{:?}", args.algorithm).to_lowercase(),
        model.name(),
        model.nv(),
        model.n_segments(),
        r.rows,
        args.input.display(),
        args.output.display()
    );
    if r.nonfinite > 0 {
        println!(
            "note: {} result(s) are not finite (written as --allow-nonfinite asks)",
            r.nonfinite
        );
    }
    let (header, peak) = (&r.header, &r.peak);
    let first = usize::from(r.has_time);
    let shown: Vec<String> =
        header.iter().zip(peak).skip(first).take(8).map(|(h, p)| format!("{h} {p:.4}")).collect();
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
