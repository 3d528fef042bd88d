//! `exodyn ik TRIAL --model lower_body_3d -o ik.mot`: least-squares inverse kinematics of a
//! marker trial over a model preset (Levenberg–Marquardt with the engine's Jacobians,
//! warm-started frame to frame), writing the generalized coordinates and the marker RMS error
//! per frame. The preset is not scaled to the subject yet: on real trials the marker errors show
//! the mismatch.

use std::path::PathBuf;

use anyhow::Context;
use exodyn_kinetics::ik::{IkOptions, MarkerIk};
use exodyn_kinetics::presets::{lower_body_3d, lower_body_3d_markers};
use exodyn_report::{Provenance, write_atomic};
use nalgebra::Vector3;

use crate::commands::gait::read_any_trial;
use crate::exit::UsageError;

/// Arguments of `exodyn ik`.
#[derive(clap::Args)]
pub struct Args {
    /// Marker trial (.c3d or .trc), lab frame y up (OpenSim convention) unless --z-up.
    pub trial: PathBuf,
    /// Model preset: lower_body_3d (Plug-in-Gait-like markers RASI LASI RPSI LPSI, per side
    /// THI KNE TIB ANK HEE TOE MT5).
    #[arg(long, default_value = "lower_body_3d")]
    pub model: String,
    /// The trial's lab frame has z up (Vicon): rotate it to y up before solving.
    #[arg(long)]
    pub z_up: bool,
    /// Output .mot file (generalized coordinates, rad and m; plus marker_rms_m per frame).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Replace an existing output file.
    #[arg(long)]
    pub force: bool,
}

/// Runs `exodyn ik`.
pub fn run(args: Args) -> anyhow::Result<()> {
    if args.model != "lower_body_3d" {
        return Err(UsageError(format!(
            "--model {}: the available preset is lower_body_3d",
            args.model
        ))
        .into());
    }
    let trial = read_any_trial(&args.trial)?;
    let model = lower_body_3d().compile().context("compiling the lower_body_3d preset")?;
    let names = lower_body_3d_markers();
    // Trial column of each model marker (exact label, or after a `Subject:` prefix).
    let columns: Vec<Option<usize>> = names
        .iter()
        .map(|n| {
            trial
                .markers
                .labels
                .iter()
                .position(|l| l.rsplit(':').next().unwrap_or(l).trim().eq_ignore_ascii_case(n))
        })
        .collect();
    let missing: Vec<&str> =
        names.iter().zip(&columns).filter(|(_, c)| c.is_none()).map(|(n, _)| n.as_str()).collect();
    let found = columns.iter().filter(|c| c.is_some()).count();
    if found < 6 {
        anyhow::bail!(
            "{}: only {found} of the model's {} markers are in the trial (missing: {}); IK needs at least 6",
            args.trial.display(),
            names.len(),
            missing.join(" ")
        );
    }
    let mut ik = MarkerIk::new(&model, &names, &vec![1.0; names.len()])?;
    let scale = trial.to_metres();
    let n = trial.markers.n_frames;
    let nm = trial.markers.n_markers();
    let mut cols: Vec<String> = model.q_names().to_vec();
    cols.push("marker_rms_m".into());
    let mut table = exodyn_mocap::Table::new("Coordinates", cols, false);
    let mut q = model.neutral_q();
    let mut targets = vec![Vector3::zeros(); names.len()];
    let t0 = exodyn_mocap::io::frame_time(&trial, 0);
    let (mut solved, mut rms_sum, mut worst) = (0usize, 0.0, 0.0f64);
    let mut row = vec![0.0; model.nq() + 1];
    let mut started = false;
    for f in 0..n {
        for (t, c) in targets.iter_mut().zip(&columns) {
            *t = match c {
                Some(m) => {
                    let i = (f * nm + m) * 3;
                    let p = trial
                        .markers
                        .xyz
                        .get(i..i + 3)
                        .map_or([f64::NAN; 3], |s| [s[0] * scale, s[1] * scale, s[2] * scale]);
                    // z up → y up: (x, y, z) → (x, z, −y).
                    if args.z_up {
                        Vector3::new(p[0], p[2], -p[1])
                    } else {
                        Vector3::new(p[0], p[1], p[2])
                    }
                }
                None => Vector3::new(f64::NAN, f64::NAN, f64::NAN),
            };
        }
        if !started {
            // Start the pelvis at the centroid of the pelvic markers seen in the first frame.
            let pel: Vec<&Vector3<f64>> =
                targets[..4].iter().filter(|p| p.iter().all(|v| v.is_finite())).collect();
            if !pel.is_empty() {
                let c = pel.iter().fold(Vector3::zeros(), |a, p| a + **p) / pel.len() as f64;
                let po = model.joints()[0].q_offset;
                q[po..po + 3].copy_from_slice(&[c.x, c.y - 0.05, c.z]);
                started = true;
            }
        }
        let rms = match ik.solve(&model, &mut q, &targets, &IkOptions::default()) {
            Ok(r) => {
                solved += 1;
                rms_sum += r.rms;
                worst = worst.max(r.rms);
                r.rms
            }
            Err(_) => f64::NAN, // too few markers in this frame: the row is kept, rms NaN
        };
        row[..model.nq()].copy_from_slice(&q);
        row[model.nq()] = rms;
        table.push_row(t0 + f as f64 / trial.rate_hz, &row)?;
    }
    let mut prov = Provenance::for_this_run()
        .unit("angles", "quaternion components / rad")
        .unit("translations", "m")
        .setting("model", "lower_body_3d preset (unscaled)")
        .setting("solver", "Levenberg-Marquardt, unit weights, warm start")
        .setting("lab_frame", if args.z_up { "z up rotated to y up" } else { "y up" })
        .convention("coordinates as the engine defines them (spherical and free joints as unit quaternions w, x, y, z)");
    prov.add_input(&args.trial)?;
    let text = exodyn_mocap::write_sto(&table, &prov.sto_lines())?;
    write_atomic(&args.output, text.as_bytes(), args.force)?;
    println!(
        "IK: {solved} of {n} frames solved, marker RMS mean {:.4} m, worst {:.4} m ({} of {} model markers found{})",
        if solved > 0 { rms_sum / solved as f64 } else { f64::NAN },
        worst,
        found,
        names.len(),
        if missing.is_empty() {
            String::new()
        } else {
            format!("; missing: {}", missing.join(" "))
        }
    );
    println!("wrote {}", args.output.display());
    Ok(())
}
