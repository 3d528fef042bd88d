//! Gap filling, splines, resampling, derivatives, cycles and metrics against closed forms.
#![allow(clippy::needless_range_loop)] // index loops read clearer against closed forms

use exodyn_signal::cubic_spline::{CubicSpline, EndCondition};
use exodyn_signal::cycles::{cycle_period_from_peaks, normalize_between, normalize_cycle};
use exodyn_signal::derivative::{central_difference, second_difference};
use exodyn_signal::gap_fill::{Gap, fill_gaps, find_gaps};
use exodyn_signal::metrics::{max_abs_deviation, pearson, rmse, rmse_2d};
use exodyn_signal::resample::{Interpolation, resample, resample_uniform};
use proptest::prelude::*;
use std::f64::consts::PI;

fn cubic(t: f64) -> f64 {
    0.3 * t * t * t - 2.0 * t * t + 0.5 * t + 7.0
}

#[test]
fn gap_in_a_cubic_is_filled_exactly() {
    let mut x: Vec<f64> = (0..60).map(|i| cubic(i as f64 * 0.1)).collect();
    let truth = x.clone();
    for v in &mut x[20..30] {
        *v = f64::NAN;
    }
    x[40] = f64::NAN;
    let r = fill_gaps(&mut x, 10).unwrap();
    assert_eq!(r.filled, [Gap { start: 20, len: 10 }, Gap { start: 40, len: 1 }]);
    assert!(r.unfilled.is_empty());
    for (a, b) in x.iter().zip(&truth) {
        assert!((a - b).abs() < 1e-9 * b.abs().max(1.0), "{a} vs {b}");
    }
}

#[test]
fn long_and_edge_gaps_stay_nan_and_are_reported() {
    let mut x: Vec<f64> = (0..60).map(|i| (i as f64 * 0.2).sin()).collect();
    for i in (0..3).chain(10..21).chain(57..60) {
        x[i] = f64::NAN;
    }
    let r = fill_gaps(&mut x, 10).unwrap();
    assert!(r.filled.is_empty());
    assert_eq!(
        r.unfilled,
        [Gap { start: 0, len: 3 }, Gap { start: 10, len: 11 }, Gap { start: 57, len: 3 }]
    );
    assert_eq!(r.missing(), 17);
    assert_eq!(find_gaps(&x).len(), 3);
    // With a larger maximum the interior gap is filled, close to the sine.
    let r = fill_gaps(&mut x, 11).unwrap();
    assert_eq!(r.filled, [Gap { start: 10, len: 11 }]);
    for i in 10..21 {
        // An 11-sample gap spans 2.2 rad of the sine: a cubic across it is good to ~h⁴|f⁗|/384 ≈ 2 %.
        assert!((x[i] - (i as f64 * 0.2).sin()).abs() < 2e-2, "{i}: {}", x[i]);
    }
}

#[test]
fn not_a_knot_spline_reproduces_cubics_on_uneven_knots() {
    let t = [0.0, 0.3, 0.35, 1.0, 1.7, 2.0, 3.1];
    let y: Vec<f64> = t.iter().map(|&v| cubic(v)).collect();
    let s = CubicSpline::new(&t, &y, EndCondition::NotAKnot).unwrap();
    for k in 0..=62 {
        let v = k as f64 * 0.05;
        let [f, d1, d2] = s.eval_all(v);
        assert!((f - cubic(v)).abs() < 1e-10);
        assert!((d1 - (0.9 * v * v - 4.0 * v + 0.5)).abs() < 1e-9);
        assert!((d2 - (1.8 * v - 4.0)).abs() < 1e-8);
    }
    // Natural end conditions: zero curvature at the ends.
    let n = CubicSpline::new(&t, &y, EndCondition::Natural).unwrap();
    assert!(n.eval_all(0.0)[2].abs() < 1e-12 && n.eval_all(3.1)[2].abs() < 1e-12);
    assert!(CubicSpline::new(&[0.0, 1.0, 1.0], &[1.0, 2.0, 3.0], EndCondition::NotAKnot).is_err());
    assert!(CubicSpline::new(&[0.0], &[1.0], EndCondition::NotAKnot).is_err());
}

#[test]
fn derivatives_of_known_signals() {
    // Quadratic: central differences are exact, ends included.
    let dt = 0.01;
    let x: Vec<f64> = (0..50)
        .map(|i| {
            let t = i as f64 * dt;
            3.0 * t * t - t + 2.0
        })
        .collect();
    let mut d = vec![0.0; x.len()];
    central_difference(&x, dt, &mut d).unwrap();
    for (i, v) in d.iter().enumerate() {
        assert!((v - (6.0 * i as f64 * dt - 1.0)).abs() < 1e-9, "{i}: {v}");
    }
    // Cubic: second differences exact.
    let x: Vec<f64> = (0..50).map(|i| cubic(i as f64 * dt)).collect();
    second_difference(&x, dt, &mut d).unwrap();
    for (i, v) in d.iter().enumerate() {
        assert!((v - (1.8 * i as f64 * dt - 4.0)).abs() < 1e-6, "{i}: {v}");
    }
    // Sine at 1 Hz sampled at 100 Hz: truncation error ω²h²/6 ≈ 6.6e-4 relative inside.
    let w = 2.0 * PI;
    let x: Vec<f64> = (0..200).map(|i| (w * i as f64 * dt).sin()).collect();
    let mut d = vec![0.0; x.len()];
    central_difference(&x, dt, &mut d).unwrap();
    for i in 1..199 {
        let exact = w * (w * i as f64 * dt).cos();
        assert!((d[i] - exact).abs() < 7e-4 * w, "{i}");
    }
    assert!(central_difference(&x[..2], dt, &mut d[..2]).is_err());
    assert!(central_difference(&x, 0.0, &mut d).is_err());
}

#[test]
fn resampling_linear_and_spline() {
    let x: Vec<f64> = (0..11).map(|i| cubic(i as f64 * 0.1)).collect();
    let t: Vec<f64> = (0..11).map(|i| i as f64 * 0.1).collect();
    let tn: Vec<f64> = (0..=40).map(|i| i as f64 * 0.025).collect();
    let s = resample(&t, &x, &tn, Interpolation::Spline).unwrap();
    for (v, &tt) in s.iter().zip(&tn) {
        assert!((v - cubic(tt)).abs() < 1e-10);
    }
    let line: Vec<f64> = t.iter().map(|v| 2.0 * v + 1.0).collect();
    let l = resample(&t, &line, &tn, Interpolation::Linear).unwrap();
    for (v, &tt) in l.iter().zip(&tn) {
        assert!((v - (2.0 * tt + 1.0)).abs() < 1e-12);
    }
    assert!(resample(&t, &x, &[1.5], Interpolation::Linear).is_err(), "no extrapolation");
    let up = resample_uniform(&x, 10.0, 40.0, Interpolation::Spline).unwrap();
    assert_eq!(up.len(), 41);
    // an absurd output rate is an error, not a huge allocation
    let e = resample_uniform(&x, 10.0, 1e15, Interpolation::Linear).unwrap_err();
    assert!(e.to_string().contains("1000 times"), "{e}");
    assert_eq!(resample_uniform(&x, 10.0, 10_000.0, Interpolation::Linear).unwrap().len(), 10_001);
}

#[test]
fn cycle_normalisation_and_period() {
    // A cycle of 0.8 s at 120 Hz resampled to 101 points equals the function at 0..100 %.
    let n = 97;
    let f = |u: f64| (2.0 * PI * u).sin() + 0.2 * u;
    let x: Vec<f64> = (0..n).map(|i| f(i as f64 / (n - 1) as f64)).collect();
    let c = normalize_cycle(&x, 101).unwrap();
    assert_eq!(c.len(), 101);
    for (k, v) in c.iter().enumerate() {
        assert!((v - f(k as f64 / 100.0)).abs() < 1e-6, "{k}");
    }
    let t: Vec<f64> = (0..n).map(|i| i as f64 / 120.0).collect();
    let part = normalize_between(&t, &x, t[10], t[50], 41).unwrap();
    assert!((part[0] - x[10]).abs() < 1e-12 && (part[40] - x[50]).abs() < 1e-12);
    // Period of a 1.2 s cycle with a harmonic, as in seed 003's Y_M(t).
    let rate = 300.0;
    let y: Vec<f64> = (0..900)
        .map(|i| {
            let t = i as f64 / rate;
            (2.0 * PI * t / 1.2).sin() + 0.3 * (4.0 * PI * t / 1.2).sin()
        })
        .collect();
    let p = cycle_period_from_peaks(&y, rate, 0.5, 0.6).unwrap();
    assert!((p.period_s - 1.2).abs() < 1e-4, "{}", p.period_s);
    assert_eq!(p.peak_times_s.len(), 3);
    assert!(cycle_period_from_peaks(&y[..200], rate, 0.5, 0.6).is_err());
}

#[test]
fn metrics_closed_forms() {
    let a = [1.0, 2.0, 3.0, 4.0];
    let b = [1.5, 1.5, 3.5, 3.5];
    assert!((rmse(&a, &b).unwrap() - 0.5).abs() < 1e-15);
    assert!((max_abs_deviation(&a, &b).unwrap() - 0.5).abs() < 1e-15);
    // Eq. 16 with equal x and y errors: √2 × the per-axis RMSE.
    assert!((rmse_2d(&a, &a, &b, &b).unwrap() - 0.5 * 2f64.sqrt()).abs() < 1e-15);
    assert!((pearson(&a, &[2.0, 4.0, 6.0, 8.0]).unwrap() - 1.0).abs() < 1e-15);
    assert!((pearson(&a, &[-1.0, -2.0, -3.0, -4.0]).unwrap() + 1.0).abs() < 1e-15);
    assert!(pearson(&a, &[1.0; 4]).is_err());
    assert!(rmse(&a, &b[..3]).is_err());
    assert!(rmse(&[f64::NAN], &[1.0]).is_err());
    assert!(rmse(&[], &[]).is_err());
}

proptest! {
    #[test]
    fn rmse_2d_is_the_quadrature_sum(xs in prop::collection::vec((-1e3f64..1e3, -1e3f64..1e3, -1e3f64..1e3, -1e3f64..1e3), 1..50)) {
        let (xa, ya, xb, yb): (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) =
            (xs.iter().map(|v| v.0).collect(), xs.iter().map(|v| v.1).collect(), xs.iter().map(|v| v.2).collect(), xs.iter().map(|v| v.3).collect());
        let r2 = rmse_2d(&xa, &ya, &xb, &yb).unwrap();
        let rx = rmse(&xa, &xb).unwrap();
        let ry = rmse(&ya, &yb).unwrap();
        prop_assert!((r2 - (rx * rx + ry * ry).sqrt()).abs() <= 1e-9 * r2.max(1.0));
        prop_assert!(max_abs_deviation(&xa, &xb).unwrap() >= rx - 1e-9);
    }

    #[test]
    fn gap_filling_never_touches_valid_samples(seed in 0u64..1000, holes in prop::collection::vec(0usize..80, 0..20)) {
        let mut x: Vec<f64> = (0..80).map(|i| ((i as f64) * 0.1 + seed as f64).sin()).collect();
        let orig = x.clone();
        for h in &holes { x[*h] = f64::NAN; }
        let r = fill_gaps(&mut x, 10).unwrap();
        for i in 0..80 {
            if !holes.contains(&i) { prop_assert_eq!(x[i], orig[i]); }
        }
        let missing = x.iter().filter(|v| v.is_nan()).count();
        prop_assert_eq!(missing, r.missing());
    }

    #[test]
    fn zero_lag_filter_preserves_constants(c in -1e3f64..1e3, n in 20usize..200) {
        // Unit DC gain and steady-state initial conditions: a constant passes unchanged, ends
        // included.
        let x: Vec<f64> = vec![c; n];
        let mut f = exodyn_signal::ZeroLag::lowpass(4, 6.0, 100.0).unwrap();
        let mut y = vec![0.0; n];
        f.filter(&x, &mut y).unwrap();
        for (a, b) in x.iter().zip(&y) {
            prop_assert!((a - b).abs() < 1e-8 * (1.0 + a.abs()));
        }
    }
}
