//! Tests of `exodyn_signal::gcv_spline` (moved from the unit-test module of `src/gcv_spline.rs`).

use exodyn_signal::gcv_spline::*;

#[test]
fn interpolates_and_reproduces_polynomials_below_degree_m() {
    let x: Vec<f64> = (0..20).map(|i| 0.1 * i as f64 + 0.003 * (i as f64).sin()).collect();
    // data from a smooth function: interpolated at the knots
    let y: Vec<f64> = x.iter().map(|t| (2.0 * t).sin()).collect();
    for m in 2..=3 {
        let s = GcvSpline::interpolating(m, &x, &y).unwrap();
        for (xi, yi) in x.iter().zip(&y) {
            assert!((s.derivative(0, *xi) - yi).abs() < 1e-9, "m={m}");
        }
        // derivatives agree with finite differences of the value inside the knots
        for t in [0.33, 0.91, 1.47] {
            let h = 1e-5;
            let fd1 = (s.derivative(0, t + h) - s.derivative(0, t - h)) / (2.0 * h);
            let fd2 = (s.derivative(1, t + h) - s.derivative(1, t - h)) / (2.0 * h);
            assert!((s.derivative(1, t) - fd1).abs() < 1e-6, "m={m} t={t}");
            assert!((s.derivative(2, t) - fd2).abs() < 1e-5, "m={m} t={t}");
            // and with the true function between knots (interpolation error)
            assert!((s.derivative(0, t) - (2.0 * t).sin()).abs() < 1e-4);
            assert!((s.derivative(2, t) + 4.0 * (2.0 * t).sin()).abs() < 0.05, "m={m}");
        }
    }
    // a polynomial of degree < m lies in the natural spline space: reproduced exactly
    let yq: Vec<f64> = x.iter().map(|t| 1.0 - 0.5 * t + 0.25 * t * t).collect();
    let s = GcvSpline::interpolating(3, &x, &yq).unwrap();
    for t in [0.05, 0.77, 1.5] {
        assert!((s.derivative(0, t) - (1.0 - 0.5 * t + 0.25 * t * t)).abs() < 1e-9);
        assert!((s.derivative(1, t) - (-0.5 + 0.5 * t)).abs() < 1e-8);
        assert!((s.derivative(2, t) - 0.5).abs() < 1e-6);
    }
}

#[test]
fn rejects_bad_input() {
    assert!(GcvSpline::interpolating(3, &[0.0, 1.0, 2.0], &[0.0; 3]).is_err());
    assert!(GcvSpline::interpolating(2, &[0.0, 1.0, 1.0, 2.0], &[0.0; 4]).is_err());
    assert!(
        GcvSpline::interpolating(2, &[0.0, 1.0, 2.0, 3.0], &[0.0, f64::NAN, 0.0, 0.0]).is_err()
    );
    assert!(GcvSpline::interpolating(5, &[0.0; 12], &[0.0; 12]).is_err());
    // one factorisation, many columns: the same splines
    let x: Vec<f64> = (0..12).map(|i| i as f64 * 0.1).collect();
    let y: Vec<f64> = x.iter().map(|t| t.cos()).collect();
    let b = GcvBasis::new(3, &x).unwrap();
    assert_eq!(b.fit(&y).unwrap(), GcvSpline::interpolating(3, &x, &y).unwrap());
    assert!(b.fit(&y[..5]).is_err());
}

/// The weights of a basis evaluate every spline fitted on it as its own tableau does: at the
/// knots, between them, outside them, for each half order and every derivative order.
#[test]
fn basis_weights_evaluate_each_spline_as_splder_does() {
    let x: Vec<f64> = (0..17).map(|i| 0.05 * i as f64 + 0.002 * (3.0 * i as f64).cos()).collect();
    let columns: Vec<Vec<f64>> = (0..3)
        .map(|k| x.iter().map(|t| (1.7 * t + k as f64).sin() + 0.3 * k as f64 * t).collect())
        .collect();
    let mut times = x.clone();
    times.extend([-0.1, 0.0123, 0.4001, 0.79, 0.8, 0.95]);
    for m in 2..=4 {
        let basis = GcvBasis::new(m, &x).unwrap();
        let splines: Vec<GcvSpline> = columns.iter().map(|y| basis.fit(y).unwrap()).collect();
        for ider in 0..=2 * m {
            for &t in &times {
                let w = basis.weights(ider, t);
                for s in &splines {
                    let (direct, weighted) = (s.derivative(ider, t), s.apply(&w));
                    // both sum O(1) coefficients times terms of order h^-ider (h = 0.05): their
                    // rounding differs by a few ulps of that
                    let scale = direct.abs().max(20f64.powi(ider as i32));
                    assert!(
                        (direct - weighted).abs() <= 1e-13 * scale,
                        "m={m} ider={ider} t={t}: {direct} vs {weighted}"
                    );
                }
            }
        }
    }
    // weights of a basis on other knots reach beyond a shorter spline: NaN, not a panic
    let short = GcvSpline::interpolating(2, &x[..6], &columns[0][..6]).unwrap();
    let w = GcvBasis::new(2, &x).unwrap().weights(0, 0.7);
    assert!(short.apply(&w).is_nan());
}
