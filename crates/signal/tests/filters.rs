//! Filters against scipy (butter + sosfiltfilt) and OpenSim (Storage.pad + lowpassIIR)
//! reference values (tests/data/make_reference.py), and against closed-form properties.
#![allow(clippy::needless_range_loop)] // index loops read clearer against closed forms

use exodyn_signal::butterworth::{BandType, butterworth};
use exodyn_signal::filtfilt::{ZeroLag, default_padlen};
use exodyn_signal::opensim_iir::{opensim_filter_padded, opensim_padded_times};
use serde_json::Value;

fn fixture(name: &str) -> Value {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data").join(name);
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

fn vec_of(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

#[test]
fn zero_lag_filters_match_scipy_sosfiltfilt() {
    let f = fixture("scipy_filters.json");
    let rate = f["rate_hz"].as_f64().unwrap();
    let x = vec_of(&f["x"]);
    for case in f["cases"].as_array().unwrap() {
        let name = case["name"].as_str().unwrap();
        let mut filt = match name {
            "zero_lag_lowpass_4th_6hz" => ZeroLag::lowpass(4, 6.0, rate).unwrap(),
            "zero_lag_lowpass_8th_10hz" => ZeroLag::lowpass(8, 10.0, rate).unwrap(),
            "zero_lag_highpass_4th_2hz" => ZeroLag::highpass(4, 2.0, rate).unwrap(),
            "uncorrected_lowpass_order3_10hz" => {
                ZeroLag::uncorrected(3, 10.0, rate, BandType::LowPass).unwrap()
            }
            "uncorrected_highpass_order5_4hz" => {
                ZeroLag::uncorrected(5, 4.0, rate, BandType::HighPass).unwrap()
            }
            other => panic!("unknown case {other}"),
        };
        // The scipy design used the corrected cut-off computed independently in Python.
        let design_hz = case["design_hz"].as_f64().unwrap();
        let order = case["order"].as_u64().unwrap() as usize;
        let band = if case["band"] == "low" { BandType::LowPass } else { BandType::HighPass };
        let direct = butterworth(order, design_hz, rate, band).unwrap();
        for f_hz in [0.5, 2.0, 6.0, 10.0, 30.0] {
            let (a, b) = (direct.magnitude(f_hz, rate), filt.sos().magnitude(f_hz, rate));
            assert!((a - b).abs() < 1e-12, "{name}: |H({f_hz})| {a} vs {b}");
        }
        assert_eq!(filt.padlen(), 3 * (order + 1), "{name}");
        assert_eq!(default_padlen(filt.sos()), filt.padlen());
        let expect = vec_of(&case["y"]);
        let mut y = vec![0.0; x.len()];
        filt.filter(&x, &mut y).unwrap();
        let err = y.iter().zip(&expect).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        eprintln!("{name}: max |exodyn − scipy| = {err:e}");
        assert!(err < 1e-10, "{name}: max |exodyn − scipy| = {err:e}");
    }
}

#[test]
fn opensim_iir_matches_opensim_storage_lowpass() {
    let f = fixture("opensim_iir.json");
    let x = vec_of(&f["x"]);
    let times = vec_of(&f["times"]);
    let expect = vec_of(&f["padded_filtered"]);
    let dt = (times[times.len() - 1] - times[0]) / (times.len() - 1) as f64;
    let y = opensim_filter_padded(&x, dt, f["cutoff_hz"].as_f64().unwrap()).unwrap();
    assert_eq!(y.len(), expect.len());
    let err = y.iter().zip(&expect).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    // Knee angle in degrees. The file's times are rounded to 8 decimals, so OpenSim first
    // resamples the padded storage at its smallest time step with a quintic spline
    // (Storage::lowpassIIR); exodyn filters the samples as they are. The difference that makes
    // is below 3e-4 deg here (the uniform-time case below is exact).
    eprintln!("OpenSim ID filter without resampling: max |exodyn − OpenSim| = {err:e} deg");
    assert!(err < 3e-4, "max |exodyn − OpenSim| = {err:e} deg");
    // With OpenSim's resampling step reproduced, the match is to rounding.
    let (tt, yy) = exodyn_signal::opensim_iir::opensim_storage_lowpass(&times, &x, 6.0).unwrap();
    assert_eq!(yy.len(), expect.len());
    let err = yy.iter().zip(&expect).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    eprintln!("OpenSim ID filter with resampling: max |exodyn − OpenSim| = {err:e} deg");
    assert!(err < 1e-9, "max |exodyn storage_lowpass − OpenSim| = {err:e} deg");
    let et = vec_of(&f["padded_times"]);
    let terr = tt.iter().zip(&et).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    assert!(terr < 1e-9, "padded times differ by {terr:e} s");
    let pt = opensim_padded_times(times[0], dt, x.len());
    assert!((pt[0] - et[0]).abs() < 1e-6 && (pt[pt.len() - 1] - et[et.len() - 1]).abs() < 1e-5);
}

#[test]
fn opensim_iir_matches_opensim_exactly_on_uniform_times() {
    let f = fixture("opensim_iir_uniform.json");
    let x = vec_of(&f["x"]);
    let expect = vec_of(&f["padded_filtered"]);
    let y = opensim_filter_padded(&x, f["dt"].as_f64().unwrap(), f["cutoff_hz"].as_f64().unwrap())
        .unwrap();
    assert_eq!(y.len(), expect.len());
    let err = y.iter().zip(&expect).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    eprintln!("OpenSim IIR, uniform times: max |exodyn − OpenSim| = {err:e}");
    assert!(err < 1e-12, "max |exodyn − OpenSim| = {err:e}");
}

/// Amplitude of the steady part of a sine after filtering, by least squares on sin and cos.
fn amplitude_and_phase(y: &[f64], f: f64, rate: f64, skip: usize) -> (f64, f64) {
    let (mut ss, mut sc, mut n) = (0.0, 0.0, 0.0);
    for (i, v) in y.iter().enumerate().skip(skip).take(y.len() - 2 * skip) {
        let w = 2.0 * std::f64::consts::PI * f * i as f64 / rate;
        ss += v * w.sin();
        sc += v * w.cos();
        n += 1.0;
    }
    let (a, b) = (2.0 * ss / n, 2.0 * sc / n);
    (a.hypot(b), b.atan2(a))
}

#[test]
fn double_pass_is_minus_3db_at_the_cutoff() {
    for (order, fc, rate) in
        [(4, 6.0, 100.0), (2, 6.0, 60.0), (4, 10.0, 1000.0), (8, 12.0, 120.0), (4, 20.0, 50.0)]
    {
        let f = ZeroLag::lowpass(order, fc, rate).unwrap();
        let m = f.magnitude(fc, rate);
        assert!((m / 0.5f64.sqrt() - 1.0).abs() < 1e-9, "order {order} fc {fc} fs {rate}: {m}");
        let h = ZeroLag::highpass(order, fc, rate).unwrap();
        let m = h.magnitude(fc, rate);
        assert!((m / 0.5f64.sqrt() - 1.0).abs() < 1e-9, "hp order {order}: {m}");
    }
    // Empirically, on a sine exactly at the cut-off: amplitude 1/√2 within 1 %.
    let (rate, fc) = (100.0, 6.0);
    let x: Vec<f64> =
        (0..4000).map(|i| (2.0 * std::f64::consts::PI * fc * i as f64 / rate).sin()).collect();
    let mut f = ZeroLag::lowpass(4, fc, rate).unwrap();
    let mut y = vec![0.0; x.len()];
    f.filter(&x, &mut y).unwrap();
    let (amp, phase) = amplitude_and_phase(&y, fc, rate, 500);
    eprintln!(
        "sine at the cut-off: amplitude {amp} (1/√2 = {}), phase {phase:e} rad",
        0.5f64.sqrt()
    );
    assert!((amp / 0.5f64.sqrt() - 1.0).abs() < 0.01, "amplitude {amp}");
    assert!(phase.abs() < 1e-3, "phase {phase}");
}

#[test]
fn zero_phase_lag_on_a_sine() {
    let rate = 200.0;
    for f_sig in [1.0, 3.0, 5.0] {
        let x: Vec<f64> = (0..2000)
            .map(|i| (2.0 * std::f64::consts::PI * f_sig * i as f64 / rate + 0.4).sin())
            .collect();
        let mut f = ZeroLag::lowpass(4, 6.0, rate).unwrap();
        let mut y = vec![0.0; x.len()];
        f.filter(&x, &mut y).unwrap();
        let (_, px) = amplitude_and_phase(&x, f_sig, rate, 300);
        let (_, py) = amplitude_and_phase(&y, f_sig, rate, 300);
        assert!((px - py).abs() < 1e-6, "{f_sig} Hz: phase lag {} rad", px - py);
        // A single forward pass of the same filter does lag.
        let sos = f.sos().clone();
        let mut fwd = x.clone();
        let mut z = vec![[0.0; 2]; sos.sections.len()];
        for (s, zs) in sos.sections.iter().zip(z.iter_mut()) {
            for v in fwd.iter_mut() {
                let y = s.b0 * *v + zs[0];
                zs[0] = s.b1 * *v - s.a1 * y + zs[1];
                zs[1] = s.b2 * *v - s.a2 * y;
                *v = y;
            }
        }
        let (_, pf) = amplitude_and_phase(&fwd, f_sig, rate, 300);
        assert!((px - pf).abs() > 0.05, "forward pass should lag");
    }
}

#[test]
fn errors_instead_of_panics() {
    assert!(ZeroLag::lowpass(4, 50.0, 100.0).is_err());
    assert!(ZeroLag::lowpass(3, 6.0, 100.0).is_err(), "odd zero-lag order");
    let mut f = ZeroLag::lowpass(4, 6.0, 100.0).unwrap();
    let mut out = vec![0.0; 9];
    assert!(f.filter(&[1.0; 9], &mut out).is_err(), "not longer than padlen");
    let mut x = vec![1.0; 50];
    x[7] = f64::NAN;
    let mut out = vec![0.0; 50];
    assert!(matches!(
        f.filter(&x, &mut out),
        Err(exodyn_signal::SignalError::NonFinite { index: 7, .. })
    ));
    assert!(f.filter(&x, &mut out[..10]).is_err());
}

#[test]
fn filter_columns_skips_columns_with_gaps() {
    let rows = 100;
    let mut data: Vec<f64> = (0..rows * 3).map(|i| (i as f64 * 0.37).sin()).collect();
    data[3 * 10 + 1] = f64::NAN;
    let mut f = ZeroLag::lowpass(4, 6.0, 100.0).unwrap();
    let col0: Vec<f64> = (0..rows).map(|r| data[r * 3]).collect();
    let skipped = f.filter_columns(&mut data, 3).unwrap();
    assert_eq!(skipped, [1]);
    let mut expect = vec![0.0; rows];
    f.filter(&col0, &mut expect).unwrap();
    for r in 0..rows {
        assert_eq!(data[r * 3], expect[r]);
    }
    assert!(data[3 * 10 + 1].is_nan());
}

#[test]
fn opensim_id_kinematics_match_opensim_gcvsplineset() {
    let src = fixture("opensim_iir.json");
    let (times, x) = (vec_of(&src["times"]), vec_of(&src["x"]));
    let f = fixture("opensim_id_kinematics.json");
    let k = exodyn_signal::opensim_id_kinematics(&times, &x, Some(6.0), 0.4, 1.6).unwrap();
    let et = vec_of(&f["times"]);
    assert_eq!(k.times.len(), et.len());
    assert_eq!(k.times.len(), 73, "the 73 rows of OpenSim's inverse_dynamics.sto");
    // OpenSim's own ID output starts at 0.39999976 s (its file, 8 decimals).
    assert!((k.times[0] - 0.39999976).abs() < 5e-9, "{}", k.times[0]);
    for (name, ours, key) in [("q", &k.q, "q"), ("qd", &k.qd, "qd"), ("qdd", &k.qdd, "qdd")] {
        let exp = vec_of(&f[key]);
        let scale = exp.iter().map(|v| v.abs()).fold(1.0, f64::max);
        let err = ours.iter().zip(&exp).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        eprintln!("ID kinematics {name}: max |exodyn − OpenSim| = {err:e} (scale {scale:.1})");
        assert!(err < 1e-7 * scale, "{name}: {err:e}");
    }
    // Every row time of OpenSim's own inverse_dynamics.sto for this trial (8 decimals).
    if let Some(p) = exodyn_testdata::require(
        "opensim-gait2354/OutputReference/ResultsInverseDynamics/inverse_dynamics.sto",
    ) {
        let text = std::fs::read_to_string(p).unwrap();
        let body = text.split("endheader").nth(1).unwrap();
        let id_times: Vec<f64> = body
            .lines()
            .skip(2) // the rest of the endheader line, then the labels
            .filter(|l| !l.trim().is_empty())
            .map(|l| l.split_whitespace().next().unwrap().parse().unwrap())
            .collect();
        assert_eq!(id_times.len(), k.times.len());
        for (a, b) in k.times.iter().zip(&id_times) {
            assert!((a - b).abs() < 5e-9, "{a} vs inverse_dynamics.sto {b}");
        }
    }
    assert!(exodyn_signal::opensim_id_kinematics(&times, &x, Some(6.0), 0.0, 1.6).is_ok());
    assert!(exodyn_signal::opensim_id_kinematics(&times, &x, Some(6.0), -5.0, 1.6).is_err());
}
