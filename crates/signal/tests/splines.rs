//! Natural smoothing splines against scipy (make_interp_spline with natural end conditions,
//! make_smoothing_spline with a given λ and with GCV), OpenSim's GCVSpline(5) and closed forms
//! (tests/data/make_spline_reference.py).
#![allow(clippy::needless_range_loop)] // index loops read clearer against references

use exodyn_signal::smoothing_spline::{SmoothingSpline, woltring_p_for_cutoff};
use serde_json::Value;
use std::f64::consts::PI;

fn fixture() -> Value {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/splines.json");
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

fn v(x: &Value) -> Vec<f64> {
    x.as_array().unwrap().iter().map(|a| a.as_f64().unwrap()).collect()
}

fn max_err(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(p, q)| (p - q).abs()).fold(0.0, f64::max)
}

#[test]
fn natural_quintic_interpolation_matches_scipy_and_opensim() {
    let f = fixture();
    let (x, y, t) = (v(&f["x"]), v(&f["y"]), v(&f["t"]));
    let s = SmoothingSpline::interpolate(&x, &y, 3).unwrap();
    assert_eq!(s.degree(), 5);
    for (xi, yi) in x.iter().zip(&y) {
        assert!((s.eval(*xi, 0) - yi).abs() < 1e-9);
    }
    for (k, name) in [(0, "value"), (1, "first derivative"), (2, "second derivative")] {
        let ours: Vec<f64> = t.iter().map(|&ti| s.eval(ti, k)).collect();
        let scipy = v(&f["quintic_natural"][k]);
        let scale = scipy.iter().map(|a| a.abs()).fold(1.0, f64::max);
        let e = max_err(&ours, &scipy);
        eprintln!("quintic {name}: max |exodyn − scipy| = {e:e} (scale {scale:.3})");
        assert!(e < 1e-7 * scale, "{name} vs scipy: {e:e} (scale {scale})");
        let osim = v(&f["opensim_gcvspline5"][k]);
        let e = max_err(&ours, &osim);
        eprintln!("quintic {name}: max |exodyn − OpenSim GCVSpline(5)| = {e:e}");
        assert!(e < 1e-9 * scale, "{name} vs OpenSim GCVSpline(5): {e:e} (scale {scale})");
    }
}

#[test]
fn cubic_smoothing_spline_matches_scipy_for_given_lambda_and_gcv() {
    let f = fixture();
    let (x, y, t) = (v(&f["x"]), v(&f["y"]), v(&f["t"]));
    let lam = f["cubic_smoothing_lam"].as_f64().unwrap();
    let s = SmoothingSpline::fit(&x, &y, 2, lam).unwrap();
    for k in 0..3 {
        let ours: Vec<f64> = t.iter().map(|&ti| s.eval(ti, k)).collect();
        let scipy = v(&f["cubic_smoothing"][k]);
        let scale = scipy.iter().map(|a| a.abs()).fold(1.0, f64::max);
        let e = max_err(&ours, &scipy);
        eprintln!("cubic smoothing, derivative {k}: max |exodyn − scipy| = {e:e}");
        assert!(e < 1e-8 * scale, "derivative {k}: {e:e}");
    }
    assert!(s.effective_dof() > 2.0 && s.effective_dof() < x.len() as f64);
    // GCV score and tr A against the dense hat matrix computed with scipy.
    let mut best_ref = f64::INFINITY;
    for row in f["cubic_gcv_scores"].as_array().unwrap() {
        let (l, score, tr) =
            (row[0].as_f64().unwrap(), row[1].as_f64().unwrap(), row[2].as_f64().unwrap());
        let s = SmoothingSpline::fit(&x, &y, 2, l).unwrap();
        assert!(
            (s.gcv_score().unwrap() / score - 1.0).abs() < 1e-6,
            "λ {l}: {:?} vs {score}",
            s.gcv_score()
        );
        assert!(
            (s.effective_dof() - tr).abs() < 1e-6 * tr,
            "λ {l}: tr {} vs {tr}",
            s.effective_dof()
        );
        best_ref = best_ref.min(score);
    }
    // GCV choice: at least as good as every λ on the reference grid, and close to scipy's own
    // GCV fit (scipy's bounded search on a linear λ scale stops at an absolute tolerance of
    // 1e-5, about the optimum itself, so only agreement well below the noise σ = 0.05 is asked).
    let g = SmoothingSpline::fit_gcv(&x, &y, 2).unwrap();
    assert!(g.gcv_score().unwrap() <= best_ref * (1.0 + 1e-9));
    let ours: Vec<f64> = t.iter().map(|&ti| g.eval(ti, 0)).collect();
    let e = max_err(&ours, &v(&f["cubic_gcv"]));
    eprintln!(
        "GCV: p = {:e}, dof {:.2}, score {:e} (best reference grid score {best_ref:e}); max |fit − scipy GCV fit| = {e:e}",
        g.smoothing_parameter(),
        g.effective_dof(),
        g.gcv_score().unwrap()
    );
    assert!(e < 5e-3, "GCV fit vs scipy: {e:e}");
    // The GCV optimum is a minimum of the score.
    let best = g.gcv_score().unwrap();
    for k in [0.3, 3.0] {
        let other = SmoothingSpline::fit(&x, &y, 2, g.smoothing_parameter() * k).unwrap();
        assert!(other.gcv_score().unwrap() >= best * (1.0 - 1e-9));
    }
}

#[test]
fn woltring_cutoff_gives_minus_3db_on_a_sine() {
    // Uniform 200 Hz sampling, sine exactly at the 6 Hz cut-off, quintic (m = 3).
    let (rate, fc) = (200.0, 6.0);
    let n = 1200;
    let x: Vec<f64> = (0..n).map(|i| i as f64 / rate).collect();
    let y: Vec<f64> = x.iter().map(|t| (2.0 * PI * fc * t).sin()).collect();
    let s = SmoothingSpline::fit_cutoff(&x, &y, 3, fc).unwrap();
    assert!((s.smoothing_parameter() - woltring_p_for_cutoff(fc, 1.0 / rate, 3)).abs() < 1e-30);
    // amplitude in the middle, away from the ends
    let (mut ss, mut sc, mut m) = (0.0, 0.0, 0.0);
    for i in 300..900 {
        let w = 2.0 * PI * fc * x[i];
        let v = s.eval(x[i], 0);
        ss += v * w.sin();
        sc += v * w.cos();
        m += 1.0;
    }
    let amp = (2.0 * ss / m).hypot(2.0 * sc / m);
    eprintln!("Woltring p at 6 Hz, quintic: amplitude {amp}");
    assert!((amp / 0.5f64.sqrt() - 1.0).abs() < 0.01, "amplitude {amp}");
}

#[test]
fn derivatives_of_known_signals_from_the_quintic() {
    // sin(2π t) sampled at 100 Hz for 1 s: interior q̇ and q̈ within 1e-6 and 1e-4 relative.
    let x: Vec<f64> = (0..=100).map(|i| i as f64 * 0.01).collect();
    let w = 2.0 * PI;
    let y: Vec<f64> = x.iter().map(|t| (w * t).sin()).collect();
    let s = SmoothingSpline::interpolate(&x, &y, 3).unwrap();
    for k in 10..=90 {
        let t = k as f64 * 0.01 + 0.003;
        let [q, qd, qdd] = s.eval_derivatives(t);
        assert!((q - (w * t).sin()).abs() < 1e-8, "{t}");
        assert!((qd - w * (w * t).cos()).abs() < 1e-6 * w, "{t}: {qd}");
        assert!((qdd + w * w * (w * t).sin()).abs() < 1e-4 * w * w, "{t}: {qdd}");
    }
    // A quadratic (degree ≤ m − 1) is reproduced exactly, ends and extension included.
    let y: Vec<f64> = x.iter().map(|t| 3.0 * t * t - t + 0.5).collect();
    let s = SmoothingSpline::interpolate(&x, &y, 3).unwrap();
    for t in [-0.1, 0.0, 0.123, 0.5, 1.0, 1.2] {
        let [q, qd, qdd] = s.eval_derivatives(t);
        assert!((q - (3.0 * t * t - t + 0.5)).abs() < 1e-9, "{t}: {q}");
        assert!((qd - (6.0 * t - 1.0)).abs() < 1e-7, "{t}: {qd}");
        assert!((qdd - 6.0).abs() < 1e-5, "{t}: {qdd}");
    }
    // Large p tends to the least-squares line for m = 2.
    let s = SmoothingSpline::fit(&x, &y, 2, 1e4).unwrap();
    assert!((s.eval(0.5, 2)).abs() < 1e-3);
}

#[test]
fn bad_inputs_are_errors() {
    let x = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0];
    let y = [0.0; 6];
    assert!(SmoothingSpline::interpolate(&x[..5], &y[..5], 3).is_err());
    assert!(SmoothingSpline::interpolate(&x, &y, 5).is_err());
    assert!(SmoothingSpline::interpolate(&[0.0, 1.0, 1.0, 2.0, 3.0, 4.0], &y, 3).is_err());
    assert!(SmoothingSpline::fit(&x, &y, 3, -1.0).is_err());
    assert!(SmoothingSpline::fit(&x, &[0.0, 1.0, f64::NAN, 0.0, 0.0, 0.0], 3, 1.0).is_err());
    assert!(SmoothingSpline::fit_cutoff(&x, &y, 3, 0.6).is_err(), "above Nyquist (0.5 Hz)");
}
