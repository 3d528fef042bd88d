//! `exodyn exo`: seed 000's exoskeleton study on a gait trial (docs/theory/exo.md): the
//! 7-segment patient + exoskeleton model's torques through its three phases, their validation
//! against the measured-GRF inverse dynamics, Eq. 8 bands and Monte Carlo, the actuators'
//! correction factors and ANFIS training data. The logic is in `exodyn_device::exo`.

use crate::exit::UsageError;
use anyhow::Context;
use exodyn_device::exo::inputs::{parse_device, parse_events};
use exodyn_device::exo::normative::Normative;
use exodyn_device::exo::study::{anfis_band_csv, anfis_csv, phase_rmse, stance_leg_rmse};
use exodyn_device::exo::{
    EventSource, GroundReactions, JOINTS, StudyOptions, StudyResult, run_study,
};
use exodyn_mocap::Table;
use exodyn_report::{OutputSet, Provenance};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Arguments of `exodyn exo`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Coordinates: an OpenSim .mot/.sto (angles in degrees or radians as its inDegrees header
    /// says; columns pelvis_tx, pelvis_ty, pelvis_tilt, hip_flexion_s, knee_angle_s,
    /// ankle_angle_s for s = r, l), or an `exodyn analyze` folder (its kinematics.sto).
    #[arg(long)]
    pub coordinates: PathBuf,
    /// Body mass [kg].
    #[arg(long, value_parser = super::cli_values::body_mass)]
    pub mass: f64,
    /// Body height [m].
    #[arg(long, value_parser = super::cli_values::body_height)]
    pub height: f64,
    /// Ground reactions (OpenSim .mot: ground_force_v*/p*, 1_ground_force_v*/p*, torques):
    /// events from the plates and the indeterminate phases resolved toward them.
    #[arg(long, conflicts_with = "events")]
    pub grf: Option<PathBuf>,
    /// Gait events CSV (time,side,event with side r|l, event heel_strike|toe_off).
    #[arg(long)]
    pub events: Option<PathBuf>,
    /// Vertical force above which a foot is on a plate [N].
    #[arg(long, default_value_t = 20.0)]
    pub grf_threshold: f64,
    /// Without --grf: how to resolve the indeterminate phases (double support, terminal
    /// stance). Only `least-norm`; without it such a phase is an error.
    #[arg(long)]
    pub weighting: Option<String>,
    /// Device file (TOML: [fractions], explicit [foot]/[shank]/[thigh]/[hat], [springs]).
    #[arg(long)]
    pub device: Option<PathBuf>,
    /// Uncertainty fractions of the human segments' mass and inertia (seed 000: 0.3,0.6,0.9).
    #[arg(long, value_delimiter = ',', default_value = "0.3,0.6,0.9")]
    pub uncertainty: Vec<f64>,
    /// Monte Carlo samples (seeded, parallel); with --seed.
    #[arg(long, requires = "seed")]
    pub monte_carlo: Option<usize>,
    /// Monte Carlo seed.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Normative moments, mean ± SD (exodyn CSV or Schwartz 2008's Joint_Moments.csv) for the
    /// envelope correction factor and the ANFIS band data.
    #[arg(long)]
    pub normative: Option<PathBuf>,
    /// OpenSim inverse_dynamics.sto of the same trial: RMSE of the model's torques against it.
    #[arg(long)]
    pub reference: Option<PathBuf>,
    /// Include the HAT's mass and inertia in the uncertainty (default: legs only).
    #[arg(long)]
    pub with_hat: bool,
    /// Left and right segments uncertain independently (default: tied, seed 000's 8 parameters).
    #[arg(long)]
    pub independent_sides: bool,
    /// The one-segment HAT turns with lumbar_extension (default: with the pelvis).
    #[arg(long)]
    pub hat_follows_lumbar: bool,
    /// Coordinates filtered and differentiated as OpenSim's ID tool does (padded IIR + quintic
    /// spline) instead of a zero-lag Butterworth and central differences.
    #[arg(long)]
    pub opensim_kinematics: bool,
    /// Low-pass cutoff of the coordinates [Hz] (negative: none).
    #[arg(long, default_value_t = 6.0)]
    pub cutoff_hz: f64,
    /// Output folder.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Overwrite existing outputs.
    #[arg(long)]
    pub force: bool,
}

fn read_table(path: &Path) -> anyhow::Result<Table> {
    exodyn_mocap::read_sto(path).with_context(|| format!("reading {}", path.display()))
}

/// Runs `exodyn exo`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let positive = |x: f64| x > 0.0 && x.is_finite();
    if !positive(args.mass) || !positive(args.height) {
        return Err(UsageError(format!(
            "--mass {} and --height {} must be positive (kg, m)",
            args.mass, args.height
        ))
        .into());
    }
    if args.uncertainty.iter().any(|f| !(f.is_finite() && *f >= 0.0)) {
        return Err(UsageError("--uncertainty fractions must be finite and >= 0".into()).into());
    }
    let least_norm = match args.weighting.as_deref() {
        None => false,
        Some("least-norm") => true,
        Some(o) => return Err(UsageError(format!("--weighting {o}: only `least-norm`")).into()),
    };
    if args.grf.is_none() && args.events.is_none() && !args.coordinates.is_dir() {
        return Err(
            UsageError("give --grf (plates) or --events (a CSV of gait events)".into()).into()
        );
    }
    if args.monte_carlo == Some(0) {
        return Err(UsageError("--monte-carlo needs at least 1 sample".into()).into());
    }
    let winter = if args.coordinates.is_dir()
        && exodyn_device::exo::winter::is_winter_dir(&args.coordinates)
    {
        Some(exodyn_device::exo::winter::winter_stride(&args.coordinates)?)
    } else {
        None
    };
    let coords = if args.coordinates.is_dir() && winter.is_none() {
        args.coordinates.join("kinematics.sto")
    } else {
        args.coordinates.clone()
    };
    let table = match &winter {
        Some(w) => w.table.clone(),
        None => read_table(&coords)?,
    };
    let csource = coords.display().to_string();
    let events = match (&args.grf, &args.events) {
        (None, None) if winter.is_some() => EventSource::Plates {
            grf: winter.as_ref().map(|w| w.grf.clone()).unwrap_or_default(),
            threshold: args.grf_threshold,
            source: format!("{} (A.5 ground reactions)", coords.display()),
        },
        (Some(g), _) => {
            let t = read_table(g)?;
            let source = g.display().to_string();
            EventSource::Plates {
                grf: GroundReactions::from_table(&t, &source)?,
                threshold: args.grf_threshold,
                source,
            }
        }
        (None, Some(e)) => {
            let text =
                std::fs::read_to_string(e).with_context(|| format!("reading {}", e.display()))?;
            let source = e.display().to_string();
            EventSource::Given { events: parse_events(&text, &source)?, source }
        }
        (None, None) => unreachable!("checked above"),
    };
    let normative = match &args.normative {
        Some(p) => {
            let text =
                std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?;
            Some(Normative::parse(&text, &p.display().to_string())?)
        }
        None => None,
    };
    let device = match &args.device {
        Some(p) => {
            let text =
                std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?;
            Some(parse_device(&text, &p.display().to_string())?)
        }
        None => None,
    };
    let mut opts = StudyOptions {
        mass_kg: args.mass,
        height_m: args.height,
        fractions: args.uncertainty.clone(),
        monte_carlo: args.monte_carlo.zip(args.seed),
        legs_only: !args.with_hat,
        tied_sides: !args.independent_sides,
        least_norm,
        ..Default::default()
    };
    opts.states.cutoff_hz = (args.cutoff_hz > 0.0).then_some(args.cutoff_hz);
    opts.states.hat_follows_lumbar = args.hat_follows_lumbar;
    opts.states.opensim_kinematics = args.opensim_kinematics;
    if let Some(d) = &device {
        opts.device_fractions = d.fractions;
        opts.device_explicit = d.explicit;
        opts.rest_angles = d.rest_angles;
    }
    if let Some(w) = &winter {
        opts.states.hip_offset = [0.0, 0.0]; // Winter's hip is the greater trochanter marker
        opts.segment_lengths = Some(w.lengths);
    }
    let t0 = std::time::Instant::now();
    let r = run_study(&table, &csource, &events, normative.as_ref(), &opts)?;
    let seconds = t0.elapsed().as_secs_f64();
    let reference = match (&args.reference, &winter) {
        (Some(p), _) => Some(reference_torques(&read_table(p)?, p, &r)?),
        (None, Some(w)) => Some(winter_reference(w, &r)),
        (None, None) => None,
    };
    std::fs::create_dir_all(&args.output)
        .with_context(|| format!("creating {}", args.output.display()))?;
    let mut prov = Provenance::for_this_run()
        .unit("moment", "N m")
        .unit("angle", "rad")
        .setting("mass_kg", args.mass)
        .setting("height_m", args.height)
        .convention("OpenSim coordinate signs: hip flexion +, knee extension +, ankle dorsiflexion +; moments are generalized forces of those coordinates");
    if winter.is_none() {
        prov.add_input(&coords)?;
    }
    for p in [&args.grf, &args.events, &args.device, &args.normative, &args.reference]
        .into_iter()
        .flatten()
    {
        prov.add_input(p)?;
    }
    let mut out = OutputSet::new(args.force);
    write_outputs(&args, &r, normative.as_ref(), reference.as_ref(), &prov, seconds, &mut out)?;
    let written = out.commit()?;
    println!("{}", summary_text(&args, &r, reference.as_ref(), seconds));
    println!("wrote {} files to {}", written.len(), args.output.display());
    Ok(())
}

/// The reference torques at the study's times (nearest row within 1 ms).
fn reference_torques(t: &Table, path: &Path, r: &StudyResult) -> anyhow::Result<Vec<[f64; 6]>> {
    let cols: Vec<Vec<f64>> = JOINTS
        .iter()
        .map(|j| {
            t.column_by_name(&format!("{j}_moment")).with_context(|| {
                format!(
                    "{}: no column `{j}_moment` (an OpenSim inverse_dynamics.sto has them)",
                    path.display()
                )
            })
        })
        .collect::<anyhow::Result<_>>()?;
    r.states
        .times
        .iter()
        .map(|&time| {
            let i = t.time.partition_point(|&x| x < time - 1e-3);
            anyhow::ensure!(
                i < t.time.len() && (t.time[i] - time).abs() <= 1e-3,
                "{}: no row at t = {time:.4} s (the reference must cover the trial's times)",
                path.display()
            );
            Ok(std::array::from_fn(|k| cols[k][i]))
        })
        .collect()
}

/// Winter's A.5 moments at the study's times (linear interpolation).
fn winter_reference(
    w: &exodyn_device::exo::winter::WinterStride,
    r: &StudyResult,
) -> Vec<[f64; 6]> {
    let tt = &w.table.time;
    r.states
        .times
        .iter()
        .map(|&t| {
            let i = tt.partition_point(|&x| x <= t).clamp(1, tt.len() - 1);
            let a = ((t - tt[i - 1]) / (tt[i] - tt[i - 1])).clamp(0.0, 1.0);
            std::array::from_fn(|k| {
                w.moments[i - 1][k] + a * (w.moments[i][k] - w.moments[i - 1][k])
            })
        })
        .collect()
}

fn series_table(name: &str, r: &StudyResult, cols: &[(String, Vec<f64>)]) -> anyhow::Result<Table> {
    let mut t = Table::new(name, cols.iter().map(|c| c.0.clone()).collect(), false);
    let mut row = vec![0.0; cols.len()];
    for (f, &time) in r.states.times.iter().enumerate() {
        for (v, c) in row.iter_mut().zip(cols) {
            *v = c.1[f];
        }
        t.push_row(time, &row)?;
    }
    Ok(t)
}

fn write_outputs(
    args: &Args,
    r: &StudyResult,
    normative: Option<&Normative>,
    reference: Option<&Vec<[f64; 6]>>,
    prov: &Provenance,
    seconds: f64,
    out: &mut OutputSet,
) -> anyhow::Result<()> {
    let dir = &args.output;
    let col = |name: String, x: &[[f64; 6]], k: usize| {
        (name, x.iter().map(|v| v[k]).collect::<Vec<f64>>())
    };
    let cols: Vec<_> =
        JOINTS.iter().enumerate().map(|(k, j)| col(format!("{j}_moment"), &r.torques, k)).collect();
    let t = series_table(
        "Seed 000 model joint torques (inertial + gravitational, human + device)",
        r,
        &cols,
    )?;
    out.add(dir.join("torques.sto"), exodyn_mocap::write_sto(&t, &prov.sto_lines())?)?;
    // components
    let mut s = String::from("time,phase");
    for j in JOINTS {
        let _ = write!(s, ",{j}_dynamics,{j}_passive_elastic,{j}_stiffness_damping,{j}_actuator");
    }
    s.push('\n');
    for f in 0..r.states.n_frames() {
        let _ = write!(s, "{},{}", r.states.times[f], r.phases[f].name());
        for k in 0..6 {
            let _ = write!(
                s,
                ",{},{},{},{}",
                r.torques[f][k], r.passive[f][k], r.stiffness_damping[f][k], r.actuator[f][k]
            );
        }
        s.push('\n');
    }
    out.add(dir.join("torque_components.csv"), s)?;
    let mut s = String::from("time,phase\n");
    for f in 0..r.states.n_frames() {
        let _ = writeln!(s, "{},{}", r.states.times[f], r.phases[f].name());
    }
    out.add(dir.join("phases.csv"), s)?;
    // bands
    let mut s = String::from("time,phase");
    for j in JOINTS {
        let _ = write!(s, ",{j},{j}_u_unit");
        for fr in &args.uncertainty {
            let p = (fr * 100.0).round();
            let _ = write!(s, ",{j}_lower_{p},{j}_upper_{p}");
            if r.monte_carlo.is_some() {
                let _ = write!(s, ",{j}_mc_sd_{p}");
            }
        }
    }
    s.push('\n');
    for f in 0..r.states.n_frames() {
        let _ = write!(s, "{},{}", r.states.times[f], r.phases[f].name());
        for k in 0..6 {
            let (t, u) = (r.bands.nominal[f][k], r.bands.unit_uncertainty[f][k]);
            let _ = write!(s, ",{t},{u}");
            for (i, fr) in args.uncertainty.iter().enumerate() {
                let _ = write!(s, ",{},{}", t - fr * u, t + fr * u);
                if let Some(mc) = &r.monte_carlo {
                    let _ = write!(s, ",{}", mc[i][f][k]);
                }
            }
        }
        s.push('\n');
    }
    out.add(dir.join("bands.csv"), s)?;
    let mut s = String::from("joint,fraction,peak_ratio,envelope_factor\n");
    for c in &r.corrections {
        let _ = writeln!(s, "{},{},{},{}", c.joint, c.fraction, c.peak_ratio, c.envelope_factor);
    }
    out.add(dir.join("correction_factors.csv"), s)?;
    for (k, j) in JOINTS.iter().enumerate() {
        out.add(dir.join(format!("anfis_{j}.csv")), anfis_csv(r, k))?;
        let fr = args.uncertainty.first().copied().unwrap_or(0.3);
        for (upper, tag) in [(true, "upper"), (false, "lower")] {
            out.add(
                dir.join(format!("anfis_{j}_{tag}.csv")),
                anfis_band_csv(r, k, upper, 1272, normative, args.mass, fr),
            )?;
        }
    }
    out.add(dir.join("summary.json"), summary_json(args, r, normative, reference, prov, seconds)?)?;
    Ok(())
}

fn summary_json(
    args: &Args,
    r: &StudyResult,
    normative: Option<&Normative>,
    reference: Option<&Vec<[f64; 6]>>,
    prov: &Provenance,
    seconds: f64,
) -> anyhow::Result<String> {
    use serde_json::json;
    let mut counts = serde_json::Map::new();
    for p in &r.phases {
        let e = counts.entry(p.name()).or_insert(json!(0));
        *e = json!(e.as_u64().unwrap_or(0) + 1);
    }
    let rows = |v: &[exodyn_device::exo::study::PhaseRmse]| -> Vec<serde_json::Value> {
        v.iter().map(|x| json!({"phase": x.phase, "joint": x.joint, "frames": x.frames, "rmse_nm_per_kg": x.rmse})).collect()
    };
    let stance = |b: &[[f64; 6]]| {
        let s = stance_leg_rmse(&r.phases, &r.human_torques, b, args.mass);
        json!({"hip": s[0], "knee": s[1], "ankle": s[2]})
    };
    let mc_check: Option<Vec<serde_json::Value>> = r.monte_carlo.as_ref().map(|mc| {
        args.uncertainty
            .iter()
            .enumerate()
            .flat_map(|(i, fr)| {
                JOINTS.iter().enumerate().map(move |(k, j)| {
                    let fo: f64 = r.bands.unit_uncertainty.iter().map(|u| (fr * u[k]).powi(2)).sum::<f64>().sqrt();
                    let m: f64 = mc[i].iter().map(|u| u[k].powi(2)).sum::<f64>().sqrt();
                    json!({"joint": j, "fraction": fr, "mc_over_first_order": if fo > 0.0 { m / fo } else { f64::NAN }})
                })
            })
            .collect()
    });
    let doc = json!({
        "command": "exodyn exo",
        "provenance": serde_json::from_str::<serde_json::Value>(&prov.to_json())?,
        "coordinates": args.coordinates.display().to_string(),
        "mass_kg": args.mass,
        "height_m": args.height,
        "model_mass_kg": r.params.total_mass(),
        "frames": r.states.n_frames(),
        "phase_frames": counts,
        "uncertain_parameters": r.parameter_names,
        "validation": {
            "measured_grf_id": r.measured_id.as_ref().map(|m| json!({
                "rmse_per_phase": rows(&r.rmse_measured),
                "single_support_stance_leg": stance(m),
            })),
            "reference_id": reference.map(|b| json!({
                "file": args.reference.as_ref().map(|p| p.display().to_string()),
                "rmse_per_phase": rows(&phase_rmse(&r.phases, &r.human_torques, b, args.mass)),
                "single_support_stance_leg": stance(b),
            })),
        },
        "correction_factors": r.corrections.iter().map(|c| json!({"joint": c.joint, "fraction": c.fraction, "peak_ratio": c.peak_ratio, "envelope_factor": c.envelope_factor})).collect::<Vec<_>>(),
        "normative": normative.map(|n| n.source.clone()),
        "monte_carlo": args.monte_carlo.map(|n| json!({"samples": n, "seed": args.seed, "check": mc_check})),
        "seconds": seconds,
    });
    Ok(serde_json::to_string_pretty(&doc)?)
}

fn summary_text(
    args: &Args,
    r: &StudyResult,
    reference: Option<&Vec<[f64; 6]>>,
    seconds: f64,
) -> String {
    let mut s = String::new();
    let mut counts: Vec<(&str, usize)> = Vec::new();
    for p in &r.phases {
        match counts.iter_mut().find(|c| c.0 == p.name()) {
            Some(c) => c.1 += 1,
            None => counts.push((p.name(), 1)),
        }
    }
    let _ = writeln!(
        s,
        "seed 000 study: {} frames, model {:.1} kg, {:.1} ms",
        r.states.n_frames(),
        r.params.total_mass(),
        seconds * 1e3
    );
    let _ = writeln!(
        s,
        "phases: {}",
        counts.iter().map(|(n, c)| format!("{n} {c}")).collect::<Vec<_>>().join(", ")
    );
    if let Some(m) = &r.measured_id {
        let x = stance_leg_rmse(&r.phases, &r.human_torques, m, args.mass);
        let _ = writeln!(
            s,
            "single support, stance leg vs measured-GRF ID: RMSE hip {:.3}, knee {:.3}, ankle {:.3} N m/kg",
            x[0], x[1], x[2]
        );
    }
    if let Some(b) = reference {
        let x = stance_leg_rmse(&r.phases, &r.human_torques, b, args.mass);
        let _ = writeln!(
            s,
            "single support, stance leg vs reference ID: RMSE hip {:.3}, knee {:.3}, ankle {:.3} N m/kg",
            x[0], x[1], x[2]
        );
    }
    let _ = writeln!(s, "correction factors (peak ratio / envelope):");
    for j in ["hip_flexion_r", "knee_angle_r", "ankle_angle_r"] {
        let row: Vec<String> = r
            .corrections
            .iter()
            .filter(|c| c.joint == j)
            .map(|c| {
                format!(
                    "{:.0} %: {:.3} / {:.3}",
                    c.fraction * 100.0,
                    c.peak_ratio,
                    c.envelope_factor
                )
            })
            .collect();
        let _ = writeln!(s, "  {j:>14}: {}", row.join(", "));
    }
    s.trim_end().to_string()
}

/// The demo part: the study on a synthetic 3-cycle walk with given events (least norm in the
/// indeterminate phases), 2000 Monte Carlo samples.
pub fn demo(dir: &Path) -> anyhow::Result<String> {
    let (table, events) = exodyn_device::exo::synthetic::synthetic_walk(3, 1.1, 100.0);
    let sub = dir.join("exo");
    std::fs::create_dir_all(&sub)?;
    let coords = sub.join("synthetic_walk.mot");
    std::fs::write(&coords, exodyn_mocap::write_sto(&table, &[])?)?;
    let mut ev = String::from("time,side,event\n");
    for e in &events {
        let _ = writeln!(
            ev,
            "{},{},{}",
            e.time,
            if e.side == exodyn_device::exo::Side::Right { "r" } else { "l" },
            if e.heel_strike { "heel_strike" } else { "toe_off" }
        );
    }
    let evp = sub.join("events.csv");
    std::fs::write(&evp, ev)?;
    let args = Args {
        coordinates: coords,
        mass: 70.0,
        height: 1.77,
        grf: None,
        events: Some(evp),
        grf_threshold: 20.0,
        weighting: Some("least-norm".into()),
        device: None,
        uncertainty: vec![0.3, 0.6, 0.9],
        monte_carlo: Some(2000),
        seed: Some(1),
        normative: None,
        reference: None,
        with_hat: false,
        independent_sides: false,
        hat_follows_lumbar: false,
        opensim_kinematics: false,
        cutoff_hz: 6.0,
        output: sub.join("out"),
        force: true,
    };
    let label = PathBuf::from("exo/out");
    run(args)?;
    Ok(format!("seed 000 study on a synthetic walk: {}/", label.display()))
}
