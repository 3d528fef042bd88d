//! `exodyn linkage`: planar mechanisms. `solve` writes positions and joint angles over one crank
//! turn, `loads` the joint reactions and drive torque, `synth` fits the seed 003 leg's link
//! lengths to a target foot path and hip/knee ranges.

use std::path::{Path, PathBuf};

use anyhow::bail;
use exodyn_linkage::mannequin::{CarriedSegment, carry_segment};
use exodyn_linkage::sweep::{Sweep, sweep};
use exodyn_linkage::{Mechanism, MechanismSpec};
use exodyn_model::anthropometry::{BspTable, Subject};
use exodyn_pipeline::linkage_input::speed_driven;
use exodyn_report::{Provenance, write_atomic};

use crate::exit::UsageError;

/// `println!` that returns an error instead of panicking when stdout is closed (e.g. `| head`).
macro_rules! say {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        writeln!(std::io::stdout(), $($t)*)?;
    }};
}

/// `print!` with the same error handling as `say!`.
macro_rules! say_raw {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        write!(std::io::stdout(), $($t)*)?;
    }};
}

/// Arguments of `exodyn linkage`.
#[derive(clap::Args)]
pub struct Args {
    #[command(subcommand)]
    pub command: Sub,
}

/// The linkage subcommands.
#[derive(clap::Subcommand)]
pub enum Sub {
    /// Positions of every named point and the named joint angles over one crank turn.
    Solve(SolveArgs),
    /// Joint reaction forces and drive torque over one crank turn (kinetostatics).
    Loads(LoadsArgs),
    /// Fit the seed 003 leg's link lengths to a target foot path and hip/knee ranges (NSGA-II).
    Synth(crate::commands::linkage_synth::SynthArgs),
    /// Forward dynamics of a torque-driven crank (RK4): crank angle, rate and point paths in time.
    Simulate(SimulateArgs),
}

/// Arguments of `exodyn linkage simulate`.
#[derive(clap::Args)]
pub struct SimulateArgs {
    #[command(flatten)]
    pub input: Input,
    /// Drive torque [N m] (default: the file's `driver.torque`, else 0).
    #[arg(long, allow_hyphen_values = true)]
    pub torque: Option<f64>,
    /// Simulated time [s] (default 2 s; 10 s with --scenario).
    #[arg(long)]
    pub duration: Option<f64>,
    /// Time step [s] (RK4).
    #[arg(long, default_value_t = 1e-3)]
    pub dt: f64,
    /// Output CSV (a JSON provenance sidecar `<file>.json` is written beside it); with
    /// --scenario, the output directory.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Overwrite existing outputs.
    #[arg(long)]
    pub force: bool,
    /// With --scenario: strap a human thigh, shank and foot (Dempster/Winter) to the femur and
    /// tibia by compliant cuffs, the trunk (HAT) on the frame; needs --body-mass and --height.
    #[arg(long)]
    pub mannequin: bool,
    /// Body mass for --mannequin [kg].
    #[arg(long = "mass", alias = "body-mass", value_parser = super::cli_values::body_mass)]
    pub body_mass: Option<f64>,
    /// Stature for --mannequin [m].
    #[arg(long, value_parser = super::cli_values::body_height)]
    pub height: Option<f64>,
    /// Walking scenarios (floating frame, ground contact).
    #[command(flatten)]
    pub walk: crate::commands::linkage_walk::WalkOptions,
}

/// Which mechanism to analyse.
#[derive(clap::Args, Clone)]
pub struct Input {
    /// Mechanism file (TOML, docs/linkage-format.md).
    pub mechanism: Option<PathBuf>,
    /// A built-in mechanism instead of a file: seed003-leg, four-bar, slider-crank.
    #[arg(long)]
    pub preset: Option<String>,
    /// Crank positions over one turn.
    #[arg(long, default_value_t = 360)]
    pub steps: usize,
    /// Link mass per length of the preset's bars [kg/m] (presets only).
    #[arg(long, default_value_t = 1.2)]
    pub density: f64,
    /// Also write the mechanism (e.g. the preset) as a TOML file.
    #[arg(long)]
    pub save_mechanism: Option<PathBuf>,
    /// Set a link length [m] and assemble the pose from it, e.g. `--set l_FH=0.40` (the
    /// distance of points F and H on their link; repeatable; adds to the file's `[lengths]`).
    #[arg(long = "set", value_name = "l_PQ=METRES")]
    pub set: Vec<String>,
}

/// Arguments of `exodyn linkage solve`.
#[derive(clap::Args)]
pub struct SolveArgs {
    #[command(flatten)]
    pub input: Input,
    /// Also write point velocities and accelerations (`<point>_vx`, `_vy` [m/s], `_ax`, `_ay`
    /// [m/s²]) and angle rates (`<angle>_rate` [rad/s]).
    #[arg(long)]
    pub derivatives: bool,
    /// Output CSV (a JSON provenance sidecar `<file>.json` is written beside it).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Overwrite existing outputs.
    #[arg(long)]
    pub force: bool,
}

/// Arguments of `exodyn linkage loads`.
#[derive(clap::Args)]
pub struct LoadsArgs {
    #[command(flatten)]
    pub input: Input,
    /// Carry a human thigh and shank (Dempster/Winter segment parameters) on links "femur"
    /// (along F→H) and "tibia" (along H→M); needs --body-mass and --height.
    #[arg(long)]
    pub mannequin: bool,
    /// Body mass for --mannequin [kg].
    #[arg(long = "mass", alias = "body-mass", value_parser = super::cli_values::body_mass)]
    pub body_mass: Option<f64>,
    /// Stature for --mannequin [m] (gives the shank length; the thigh is |FH|).
    #[arg(long, value_parser = super::cli_values::body_height)]
    pub height: Option<f64>,
    /// Output CSV (a JSON provenance sidecar `<file>.json` is written beside it).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Overwrite existing outputs.
    #[arg(long)]
    pub force: bool,
}

/// Runs `exodyn linkage`.
pub fn run(args: Args) -> anyhow::Result<()> {
    match args.command {
        Sub::Solve(a) => run_solve(a),
        Sub::Loads(a) => run_loads(a),
        Sub::Synth(a) => crate::commands::linkage_synth::run(a),
        Sub::Simulate(a) => run_simulate(a),
    }
}

/// Assembles the mechanism; an error names the mechanism file it came from.
fn build(input: &Input, spec: &MechanismSpec) -> anyhow::Result<Mechanism> {
    exodyn_pipeline::linkage_input::build(input.mechanism.as_deref(), spec)
}

/// Loads the mechanism spec named by `input`, with its provenance entry
/// and `--set` lengths ([`exodyn_pipeline::linkage_input::mechanism_spec_with_lengths`]).
pub fn load_spec(input: &Input, prov: &mut Provenance) -> anyhow::Result<MechanismSpec> {
    let (spec, warnings) = exodyn_pipeline::linkage_input::mechanism_spec_with_lengths(
        input.mechanism.as_deref(),
        input.preset.as_deref(),
        input.density,
        input.steps,
        &input.set,
        prov,
    )?;
    for w in warnings {
        eprintln!("warning: {w}");
    }
    Ok(spec)
}

fn save_mechanism(input: &Input, spec: &MechanismSpec, force: bool) -> anyhow::Result<()> {
    if let Some(p) = &input.save_mechanism {
        write_atomic(p, spec.to_toml().as_bytes(), force)?;
    }
    Ok(())
}

fn base_provenance(mech: &Mechanism, steps: usize) -> Provenance {
    Provenance::for_this_run()
        .unit("crank_angle", "rad")
        .unit("time", "s")
        .unit("<point>_x, <point>_y", "m")
        .unit("angles", "rad")
        .setting("mechanism", &mech.name)
        .setting("steps", steps)
        .setting("crank_speed_rad_per_s", mech.driver.omega)
        .setting("gravity_m_per_s2", format!("{},{}", mech.gravity.x, mech.gravity.y))
        .convention("x horizontal, y up, in the mechanism file's frame; angles counter-clockwise positive unless the angle's sign is -1")
        .convention("crank_angle: direction of the driven joint -> driver.toward point; one row per crank position over one turn from phi0")
}

fn write_csv_with_sidecar(
    path: &Path,
    text: &str,
    prov: &Provenance,
    force: bool,
) -> anyhow::Result<()> {
    exodyn_report::write_with_sidecar(path, text, prov, force)?;
    Ok(())
}

fn run_simulate(a: SimulateArgs) -> anyhow::Result<()> {
    let mut prov = Provenance::for_this_run();
    let spec = load_spec(&a.input, &mut prov)?;
    let mech = build(&a.input, &spec)?;
    let mannequin = match (a.mannequin, a.body_mass, a.height) {
        (true, Some(m), Some(h)) => Some((m, h)),
        (true, _, _) => {
            return Err(UsageError("--mannequin needs --body-mass KG and --height M".into()).into());
        }
        (false, None, None) => None,
        (false, _, _) => {
            return Err(UsageError(
                "--body-mass and --height are used only with --mannequin".into(),
            )
            .into());
        }
    };
    if a.walk.scenario.is_some() {
        return crate::commands::linkage_walk::run(crate::commands::linkage_walk::WalkRun {
            mech: &mech,
            opts: &a.walk,
            mannequin,
            duration: a.duration.unwrap_or(10.0),
            dir: &a.output,
            force: a.force,
            prov,
        });
    }
    if mannequin.is_some() {
        return Err(UsageError("--mannequin is used only with --scenario".into()).into());
    }
    let duration = a.duration.unwrap_or(2.0);
    if !(a.dt > 0.0 && duration > 0.0 && duration / a.dt <= 1e7) {
        return Err(
            UsageError("--dt and --duration must be positive, at most 1e7 steps".into()).into()
        );
    }
    let torque = a.torque.or(mech.driver.torque).unwrap_or(0.0);
    let steps = (duration / a.dt).round() as usize;
    let states = exodyn_linkage::dynamics::simulate(
        &mech,
        torque,
        mech.driver.phi0,
        mech.driver.omega,
        a.dt,
        steps,
    )?;
    let mut an = exodyn_linkage::Analysis::new(&mech)?;
    let mut text = String::from("time,crank_angle,crank_rate,crank_accel");
    for p in &mech.points {
        text.push_str(&format!(",{0}_x,{0}_y", p.name));
    }
    for ang in &mech.angles {
        text.push_str(&format!(",{}", ang.name));
    }
    text.push('\n');
    for st in &states {
        an.solve_position(st.phi)?;
        text.push_str(&format!("{},{},{},{}", st.t, st.phi, st.rate, st.accel));
        for p in 0..mech.points.len() {
            let v = an.point_position(p);
            text.push_str(&format!(",{},{}", v.x, v.y));
        }
        for k in 0..mech.angles.len() {
            text.push_str(&format!(",{}", an.angle(k)));
        }
        text.push('\n');
    }
    let p = base_provenance(&mech, steps)
        .unit("crank_rate", "rad/s")
        .unit("crank_accel", "rad/s^2")
        .setting("drive_torque_n_m", torque)
        .setting("dt_s", a.dt)
        .setting("integrator", "RK4 on (crank angle, crank rate), reduced equation (V^T M V) phi'' = tau + V^T (Q - M A)");
    let p = Provenance { inputs: prov.inputs, ..p };
    write_csv_with_sidecar(&a.output, &text, &p, a.force)?;
    let last = states.last().copied();
    if let Some(l) = last {
        say!(
            "{}: drive torque {torque} N m, {} RK4 steps of {} s: crank angle {:.4} rad, rate {:.4} rad/s at t = {:.3} s",
            mech.name,
            steps,
            a.dt,
            l.phi,
            l.rate,
            l.t
        );
    }
    say!("wrote {} ({} rows)", a.output.display(), states.len());
    Ok(())
}

fn run_solve(a: SolveArgs) -> anyhow::Result<()> {
    let mut prov = Provenance::for_this_run();
    let spec = load_spec(&a.input, &mut prov)?;
    let mech = build(&a.input, &spec)?;
    speed_driven(&mech)?;
    let s = sweep(&mech, a.input.steps, false)?;
    let mut text = String::from("crank_angle,time");
    for p in &mech.points {
        text.push_str(&format!(",{0}_x,{0}_y", p.name));
    }
    for ang in &mech.angles {
        text.push_str(&format!(",{}", ang.name));
    }
    if a.derivatives {
        for p in &mech.points {
            text.push_str(&format!(",{0}_vx,{0}_vy,{0}_ax,{0}_ay", p.name));
        }
        for ang in &mech.angles {
            text.push_str(&format!(",{}_rate", ang.name));
        }
    }
    text.push('\n');
    for k in 0..s.crank_angle.len() {
        text.push_str(&format!("{},{}", s.crank_angle[k], s.time[k]));
        for p in &s.points[k] {
            text.push_str(&format!(",{},{}", p.x, p.y));
        }
        for v in &s.angles[k] {
            text.push_str(&format!(",{v}"));
        }
        if a.derivatives {
            for (v, acc) in s.point_velocities[k].iter().zip(&s.point_accelerations[k]) {
                text.push_str(&format!(",{},{},{},{}", v.x, v.y, acc.x, acc.y));
            }
            for r in &s.angle_rates[k] {
                text.push_str(&format!(",{r}"));
            }
        }
        text.push('\n');
    }
    let mut p = base_provenance(&mech, a.input.steps);
    if a.derivatives {
        p = p
            .unit("<point>_vx, <point>_vy", "m/s")
            .unit("<point>_ax, <point>_ay", "m/s^2")
            .unit("<angle>_rate", "rad/s");
    }
    let p = Provenance { inputs: prov.inputs, ..p };
    write_csv_with_sidecar(&a.output, &text, &p, a.force)?;
    save_mechanism(&a.input, &spec, a.force)?;
    say_raw!("{}", kinematic_summary(&mech, &s));
    say!("wrote {} ({} rows)", a.output.display(), s.crank_angle.len());
    Ok(())
}

/// Summary lines of a kinematic sweep.
pub fn kinematic_summary(mech: &Mechanism, s: &Sweep) -> String {
    let mut out = format!(
        "{}: {} moving links, {} joints; crank {:.3} rad/s, period {:.4} s\n",
        mech.name,
        mech.moving_links(),
        mech.joints.len(),
        mech.driver.omega,
        mech.period()
    );
    let an = exodyn_linkage::Analysis::new(mech);
    if let Ok(an) = an {
        for (g, grp) in an.plan.groups.iter().enumerate() {
            let kind = match grp.kind {
                exodyn_linkage::structure::GroupKind::Crank { .. } => "crank".to_string(),
                exodyn_linkage::structure::GroupKind::Rrr { branch, .. } => {
                    format!("RRR dyad, branch {branch:?}")
                }
                exodyn_linkage::structure::GroupKind::Rrp { branch, .. } => {
                    format!("RRP dyad, branch {branch:?}")
                }
                exodyn_linkage::structure::GroupKind::Newton => {
                    "Newton-Raphson loop closure".into()
                }
            };
            let t = s.min_transmission.get(g).copied().unwrap_or(f64::NAN);
            out.push_str(&format!(
                "  group {}: {kind}; smallest transmission |sin| {t:.3}\n",
                grp.name
            ));
        }
    }
    let worst = s.closure_residual.iter().fold(0.0_f64, |m, v| m.max(*v));
    out.push_str(&format!("  largest loop-closure residual {worst:.2e}\n"));
    out.push_str("  point  x range [mm]          y range [mm]          stroke x × y [mm]\n");
    for (i, p) in mech.points.iter().enumerate() {
        let ((x0, x1), (y0, y1)) = s.point_range(i);
        if x1 - x0 < 1e-12 && y1 - y0 < 1e-12 {
            continue;
        }
        out.push_str(&format!(
            "  {:<5} {:>8.1} … {:<8.1}    {:>8.1} … {:<8.1}    {:.1} × {:.1}\n",
            p.name,
            x0 * 1e3,
            x1 * 1e3,
            y0 * 1e3,
            y1 * 1e3,
            (x1 - x0) * 1e3,
            (y1 - y0) * 1e3
        ));
    }
    for (k, ang) in mech.angles.iter().enumerate() {
        let (lo, hi) = s.angle_range(k);
        out.push_str(&format!(
            "  {}: {:.2}° … {:.2}° (swing {:.2}°)\n",
            ang.name,
            lo.to_degrees(),
            hi.to_degrees(),
            (hi - lo).to_degrees()
        ));
    }
    out
}

fn mannequin(spec: &mut MechanismSpec, body_mass: f64, height: f64) -> anyhow::Result<String> {
    let at = |n: &str| {
        spec.points
            .iter()
            .find(|p| p.name == n)
            .map(|p| exodyn_linkage::Vec2::new(p.at[0], p.at[1]))
    };
    let (Some(f), Some(h), Some(_m)) = (at("F"), at("H"), at("M")) else {
        bail!("--mannequin needs points F (hip), H (knee) and M (ankle) and links femur and tibia");
    };
    let subject = Subject::new(body_mass, height)?.with_length("Thigh", (h - f).norm())?;
    let thigh = subject.scale(BspTable::DempsterWinter, "Thigh")?;
    let shank = subject.scale(BspTable::DempsterWinter, "Leg")?;
    let seg = |name: &str, s: &exodyn_model::anthropometry::SegmentInertia| CarriedSegment {
        name: name.into(),
        mass: s.mass,
        com_from_proximal: s.com_from_proximal,
        inertia_com: s.inertia_com[0].unwrap_or(0.0),
    };
    carry_segment(spec, "femur", "F", "H", &seg("thigh", &thigh))?;
    carry_segment(spec, "tibia", "H", "M", &seg("shank", &shank))?;
    Ok(format!(
        "mannequin (Dempster/Winter, {body_mass} kg, {height} m): thigh {:.2} kg, COM {:.3} m from F, I {:.4} kg m²; shank {:.2} kg, length {:.3} m, COM {:.3} m from H along H→M, I {:.4} kg m²\n",
        thigh.mass,
        thigh.com_from_proximal,
        thigh.inertia_com[0].unwrap_or(0.0),
        shank.mass,
        shank.length,
        shank.com_from_proximal,
        shank.inertia_com[0].unwrap_or(0.0)
    ))
}

fn run_loads(a: LoadsArgs) -> anyhow::Result<()> {
    let mut prov = Provenance::for_this_run();
    let mut spec = load_spec(&a.input, &mut prov)?;
    let mut notes = String::new();
    if a.mannequin {
        let (Some(bm), Some(h)) = (a.body_mass, a.height) else {
            return Err(UsageError("--mannequin needs --body-mass KG and --height M".into()).into());
        };
        notes = mannequin(&mut spec, bm, h)?;
    } else if a.body_mass.is_some() || a.height.is_some() {
        return Err(
            UsageError("--body-mass and --height are used only with --mannequin".into()).into()
        );
    }
    let mech = build(&a.input, &spec)?;
    speed_driven(&mech)?;
    let s = sweep(&mech, a.input.steps, true)?;
    let mut text = String::from("crank_angle,time,drive_torque,drive_power");
    for j in &mech.joints {
        text.push_str(&format!(",{0}_fx,{0}_fy,{0}_f", j.name));
    }
    text.push_str(",power_balance_residual\n");
    for k in 0..s.crank_angle.len() {
        let tau = s.drive_torque[k];
        text.push_str(&format!(
            "{},{},{},{}",
            s.crank_angle[k],
            s.time[k],
            tau,
            tau * mech.driver.omega
        ));
        for f in &s.reactions[k] {
            text.push_str(&format!(",{},{},{}", f.x, f.y, f.norm()));
        }
        text.push_str(&format!(",{}\n", s.power_residual[k]));
    }
    let p = base_provenance(&mech, a.input.steps)
        .unit("drive_torque", "N m")
        .unit("drive_power", "W")
        .unit("<joint>_fx, <joint>_fy, <joint>_f", "N")
        .setting("link_density_kg_per_m", a.input.density)
        .setting("mannequin", if a.mannequin { notes.trim() } else { "none" })
        .convention("<joint>_fx/_fy: force of the joint's first link on its second, world axes (for the preset: ground on femur at F, femur on tibia at H)")
        .convention("drive_torque: torque on the crank from the link it is pivoted on, counter-clockwise positive; kinetostatics with the crank law prescribed")
        .convention("power_balance_residual: |tau*omega - (dT/dt + dV/dt - P_ext)| / largest term");
    let p = Provenance { inputs: prov.inputs, ..p };
    write_csv_with_sidecar(&a.output, &text, &p, a.force)?;
    save_mechanism(&a.input, &spec, a.force)?;
    let total: f64 = mech.links.iter().map(|l| l.mass).sum();
    say_raw!("{}", notes);
    say!("{}: total moving mass {:.3} kg", mech.name, total);
    let (tmin, tmax) = s
        .drive_torque
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(*v), b.max(*v)));
    let rms =
        (s.drive_torque.iter().map(|v| v * v).sum::<f64>() / s.drive_torque.len() as f64).sqrt();
    let pmax = s.drive_torque.iter().fold(0.0_f64, |m, v| m.max((v * mech.driver.omega).abs()));
    say!("  drive torque {tmin:.3} … {tmax:.3} N m (RMS {rms:.3}); peak |power| {pmax:.3} W");
    say!("  peak joint reaction [N]:");
    for (j, jt) in mech.joints.iter().enumerate() {
        let peak =
            s.reactions.iter().filter_map(|r| r.get(j)).fold(0.0_f64, |m, f| m.max(f.norm()));
        say!("    {:<6} {peak:9.2}", jt.name);
    }
    let worst = s.power_residual.iter().fold(0.0_f64, |m, v| m.max(*v));
    say!("  power balance: largest relative residual {worst:.2e}");
    say!("wrote {} ({} rows)", a.output.display(), s.crank_angle.len());
    Ok(())
}

/// Demo part "linkage": solves the seed 003 leg over a turn and its loads with a 75 kg, 1.75 m
/// mannequin; writes `linkage_leg.csv` and `linkage_loads.csv` (with sidecars) into `dir`.
pub fn demo(dir: &Path) -> anyhow::Result<String> {
    let input = Input {
        mechanism: None,
        preset: Some("seed003-leg".into()),
        steps: 360,
        density: 1.2,
        save_mechanism: None,
        set: Vec::new(),
    };
    run_solve(SolveArgs {
        input: input.clone(),
        derivatives: true,
        output: dir.join("linkage_leg.csv"),
        force: true,
    })?;
    run_loads(LoadsArgs {
        input,
        mannequin: true,
        body_mass: Some(75.0),
        height: Some(1.75),
        output: dir.join("linkage_loads.csv"),
        force: true,
    })?;
    Ok("seed 003 leg: linkage_leg.csv (points A..M, hip/knee angles), linkage_loads.csv (reactions, drive torque)".into())
}
