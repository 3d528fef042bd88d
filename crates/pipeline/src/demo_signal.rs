//! Demo part "signal processing and motion files": filters a synthetic marker coordinate with
//! the default 4th-order zero-lag Butterworth at 6 Hz, fills a gap, differentiates it with the
//! quintic spline, writes a TRC and an STO and reads them back.

use anyhow::Result;
use exodyn_mocap::io::{read_motion, write_table, write_trial};
use exodyn_mocap::{LengthUnit, Markers, Table, Trial};
use exodyn_signal::{SmoothingSpline, ZeroLag, fill_gaps};
use std::f64::consts::PI;
use std::path::Path;

/// Runs the part; returns its summary lines.
pub fn run(dir: &Path) -> Result<String> {
    let rate = 100.0;
    let n = 300;
    let t: Vec<f64> = (0..n).map(|i| i as f64 / rate).collect();
    // A 1 Hz "heel height" (mm) with a 6 Hz component exactly at the cut-off.
    let raw: Vec<f64> = t
        .iter()
        .map(|&s| 50.0 + 40.0 * (2.0 * PI * s).sin() + 5.0 * (2.0 * PI * 6.0 * s).sin())
        .collect();
    let mut filter = ZeroLag::lowpass(4, 6.0, rate)?;
    let mut filtered = vec![0.0; n];
    filter.filter(&raw, &mut filtered)?;
    let gain = filter.magnitude(6.0, rate);
    // A 7-frame gap, filled by the cubic spline.
    let mut gappy = filtered.clone();
    gappy[120..127].fill(f64::NAN);
    let report = fill_gaps(&mut gappy, 10)?;
    let fill_err = (120..127).map(|i| (gappy[i] - filtered[i]).abs()).fold(0.0, f64::max);
    let spline = SmoothingSpline::interpolate(&t, &filtered, 3)?;
    let [_, v, a] = spline.eval_derivatives(1.1);
    // Marker trial → TRC, table → STO, read back.
    let xyz: Vec<f64> = gappy.iter().flat_map(|&z| [0.0, z, 0.0]).collect();
    let trial = Trial {
        rate_hz: rate,
        first_frame: 1,
        point_units: LengthUnit::Millimetre,
        markers: Markers { labels: vec!["HEEL".into()], xyz, residuals: Vec::new(), n_frames: n },
        analogs: None,
        force_plates: Vec::new(),
        events: Vec::new(),
        subject: Vec::new(),
    };
    let trc = dir.join("signal_heel.trc");
    std::fs::write(&trc, write_trial(&trc, &trial, None, &[])?)?;
    let mut table = Table::new("signal demo", vec!["raw".into(), "filtered".into()], false);
    for i in 0..n {
        table.push_row(t[i], &[raw[i], filtered[i]])?;
    }
    let sto = dir.join("signal_filter.sto");
    std::fs::write(
        &sto,
        write_table(&sto, &table, &[format!("setting.lowpass={}", filter.description)])?,
    )?;
    let back = matches!(read_motion(&trc)?, exodyn_mocap::io::Motion::Trial(..));
    Ok(format!(
        "{}\n  forward-backward gain at 6 Hz: {gain:.4} (1/sqrt 2 = 0.7071)\n  gap of {} frames filled, max deviation {fill_err:.3} mm\n  \
         quintic spline at t = 1.1 s: velocity {v:.1} mm/s, acceleration {a:.0} mm/s^2\n  wrote {} ({}) and {}",
        filter.description,
        report.filled.iter().map(|g| g.len).sum::<usize>(),
        trc.display(),
        if back { "read back" } else { "NOT read back" },
        sto.display()
    ))
}
