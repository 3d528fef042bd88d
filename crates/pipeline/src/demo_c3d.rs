//! Demo part "C3D and force plates": builds a synthetic stance phase on a type-2 plate
//! (half-sine vertical force up to 700 N, COP rolling 0.2 m heel to toe, free torque), writes it
//! as C3D with the channels the plate would record, reads the file back and turns the plate into
//! an OpenSim external-loads MOT, then checks the recovered COP against the one put in.

use anyhow::Result;
use exodyn_mocap::c3d::{read_c3d, write_c3d_bytes};
use exodyn_mocap::forceplate::{PlateOptions, all_plate_loads};
use exodyn_mocap::{Analogs, ForcePlate, LengthUnit, Markers, Trial};
use std::f64::consts::PI;
use std::path::Path;

/// Runs the part; returns its summary lines.
pub fn run(dir: &Path) -> Result<String> {
    let (rate, spf, frames) = (100.0, 10, 100);
    let n = frames * spf;
    let arate = rate * spf as f64;
    // Plate 400 × 600 mm centred at (200, 300, 0) mm, z of the plate frame pointing down
    // (corner order as in AMTI/Vicon files), transducer 40 mm below the surface.
    let corners = [[400.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 600.0, 0.0], [400.0, 600.0, 0.0]];
    let o = [0.0, 0.0, -0.040]; // m, transducer → surface centre, plate frame
    let mut values = Vec::with_capacity(n * 6);
    let mut cop_in = Vec::with_capacity(n);
    for s in 0..n {
        let t = s as f64 / arate;
        let phase = ((t - 0.2) / 0.6).clamp(0.0, 1.0);
        let fz =
            if (0.0..1.0).contains(&phase) && t >= 0.2 { 700.0 * (PI * phase).sin() } else { 0.0 };
        // Plate frame (Eq. FP-1): x̂ = c1 − c2 = +X, ẑ = x̂ × (c1 − c4) = −Z (down), ŷ = −Y.
        // The reaction on the body is up (+Z), i.e. −fz along ẑ, as loaded plates read; the
        // foot rolls along +x̂.
        let f = [0.05 * fz, 0.0, -fz];
        let r = [-0.1 + 0.2 * phase, 0.05, 0.0]; // m from the centre, plate frame
        let tz = 2.0 * (PI * phase).sin() * (fz > 0.0) as u8 as f64;
        // M_o = r × F + T ẑ − F × o  (inverse of docs/theory/force-plates.md Eq. FP-2), N·mm.
        let rf = [r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2], r[0] * f[1] - r[1] * f[0]];
        let fo = [f[1] * o[2] - f[2] * o[1], f[2] * o[0] - f[0] * o[2], f[0] * o[1] - f[1] * o[0]];
        let m = [rf[0] - fo[0], rf[1] - fo[1], rf[2] + tz - fo[2]];
        values.extend_from_slice(&[f[0], f[1], f[2], m[0] * 1e3, m[1] * 1e3, m[2] * 1e3]);
        cop_in.push([0.2 + r[0], 0.3 - r[1]]);
    }
    let trial = Trial {
        rate_hz: rate,
        first_frame: 1,
        point_units: LengthUnit::Millimetre,
        markers: Markers {
            labels: vec!["HEEL".into()],
            xyz: (0..frames).flat_map(|f| [100.0 + f as f64, 350.0, 60.0]).collect(),
            residuals: vec![0.8; frames],
            n_frames: frames,
        },
        analogs: Some(Analogs {
            labels: ["Fx1", "Fy1", "Fz1", "Mx1", "My1", "Mz1"].map(String::from).to_vec(),
            units: ["N", "N", "N", "Nmm", "Nmm", "Nmm"].map(String::from).to_vec(),
            rate_hz: arate,
            values,
            n_samples: n,
        }),
        force_plates: vec![ForcePlate {
            plate_type: 2,
            corners,
            origin: [0.0, 0.0, 40.0],
            channels: (0..6).collect(),
            cal_matrix: vec![],
            zero: Some([1, 10]),
        }],
        events: vec![],
        subject: vec![],
    };
    let c3d_path = dir.join("stance.c3d");
    std::fs::write(&c3d_path, write_c3d_bytes(&trial, None)?)?;
    let back = read_c3d(&c3d_path)?;
    let (loads, _) = all_plate_loads(&back.trial, &PlateOptions::default())?;
    let l = &loads[0];
    let mut worst = 0.0f64;
    let mut peak = 0.0f64;
    for ((f, cop), want) in l.force_n.iter().zip(&l.cop_m).zip(&cop_in) {
        peak = peak.max(f[2]);
        if !cop[0].is_nan() {
            worst = worst.max((cop[0] - want[0]).hypot(cop[1] - want[1]));
        }
    }
    let mot = dir.join("stance_grf.mot");
    let status = std::process::Command::new(std::env::current_exe()?)
        .arg("grf")
        .arg(&c3d_path)
        .arg("-o")
        .arg(&mot)
        .arg("--force")
        .output()?;
    anyhow::ensure!(
        status.status.success(),
        "exodyn grf failed: {}",
        String::from_utf8_lossy(&status.stderr)
    );
    Ok(format!(
        "wrote {} ({} bytes, {} frames, 1 type-2 plate) and read it back\n\
         peak vertical ground reaction {peak:.1} N (700 N put in); COP recovered within {:.2e} m\n\
         wrote {} (OpenSim external loads, plate1_force_v*/p*/torque_*)",
        c3d_path.display(),
        std::fs::metadata(&c3d_path)?.len(),
        back.trial.markers.n_frames,
        worst,
        mot.display()
    ))
}
