//! Tests of `exodyn_model::` (moved from the unit-test module of `src/function.rs`).

use exodyn_model::*;

#[test]
fn spline_interpolates_and_is_natural() {
    let x = vec![0.0, 0.5, 1.2, 2.0, 3.0];
    let y: Vec<f64> = x.iter().map(|v: &f64| v.sin()).collect();
    let s = NaturalCubicSpline::new(x.clone(), y.clone()).unwrap();
    for (xi, yi) in x.iter().zip(&y) {
        assert!((s.eval(*xi).0 - yi).abs() < 1e-14);
    }
    assert!(s.eval(0.0).2.abs() < 1e-14 && s.eval(3.0).2.abs() < 1e-14);
    // derivatives against central differences, inside and outside the knots
    for t in [-0.5, 0.1, 0.5, 0.9, 1.7, 2.5, 3.5] {
        let h = 1e-6;
        let (_, d, dd) = s.eval(t);
        let fd = (s.eval(t + h).0 - s.eval(t - h).0) / (2.0 * h);
        let fdd = (s.eval(t + h).1 - s.eval(t - h).1) / (2.0 * h);
        assert!((d - fd).abs() < 1e-7, "t={t}: {d} vs {fd}");
        assert!((dd - fdd).abs() < 1e-6, "t={t}: {dd} vs {fdd}");
    }
    // continuity of the slope at the ends
    assert!((s.eval(3.0 - 1e-9).1 - s.eval(3.0 + 1e-9).1).abs() < 1e-6);
    assert!((s.eval(-1e-9).1 - s.eval(1e-9).1).abs() < 1e-6);
}

#[test]
fn spline_rejects_bad_knots() {
    assert!(NaturalCubicSpline::new(vec![0.0], vec![1.0]).is_err());
    assert!(NaturalCubicSpline::new(vec![0.0, 0.0], vec![1.0, 2.0]).is_err());
    assert!(NaturalCubicSpline::new(vec![0.0, 1.0], vec![1.0]).is_err());
    assert!(NaturalCubicSpline::new(vec![0.0, f64::NAN], vec![1.0, 2.0]).is_err());
}
#[test]
fn simm_spline_interpolates_with_continuous_derivatives() {
    let x = vec![0.0, 0.3, 0.7, 1.2, 1.6, 2.0];
    let y: Vec<f64> = x.iter().map(|v: &f64| v.cos() + 0.1 * v).collect();
    let s = SimmSpline::new(x.clone(), y.clone()).unwrap();
    for (xi, yi) in x.iter().zip(&y) {
        assert!((s.eval(*xi).0 - yi).abs() < 1e-13);
    }
    // a cubic is reproduced exactly (the end conditions match its third derivative)
    let cubic = |t: f64| 1.0 - 2.0 * t + 0.5 * t * t + 0.3 * t * t * t;
    let yc: Vec<f64> = x.iter().map(|&t| cubic(t)).collect();
    let sc = SimmSpline::new(x.clone(), yc).unwrap();
    for t in [0.1, 0.5, 0.9, 1.4, 1.9] {
        let (f, d, dd) = sc.eval(t);
        assert!((f - cubic(t)).abs() < 1e-12, "{t}");
        assert!((d - (-2.0 + t + 0.9 * t * t)).abs() < 1e-11);
        assert!((dd - (1.0 + 1.8 * t)).abs() < 1e-10);
    }
    for t in [-0.2, 0.2, 0.7, 1.3, 2.4] {
        let h = 1e-6;
        let (_, d, _) = s.eval(t);
        let fd = (s.eval(t + h).0 - s.eval(t - h).0) / (2.0 * h);
        assert!((d - fd).abs() < 1e-7, "t={t}");
    }
    assert!(SimmSpline::new(vec![0.0, 0.0], vec![1.0, 2.0]).is_err());
    let two = SimmSpline::new(vec![0.0, 2.0], vec![1.0, 2.0]).unwrap();
    assert!((two.eval(1.0).0 - 1.5).abs() < 1e-15 && (two.eval(3.0).1 - 0.5).abs() < 1e-15);
}

#[test]
fn piecewise_linear_interpolates_and_extrapolates() {
    let p = PiecewiseLinear::new(vec![0.0, 1.0, 3.0], vec![0.0, 2.0, 1.0]).unwrap();
    assert_eq!(p.eval(0.5), (1.0, 2.0, 0.0));
    assert_eq!(p.eval(2.0), (1.5, -0.5, 0.0));
    assert_eq!(p.eval(-1.0), (-2.0, 2.0, 0.0));
    assert_eq!(p.eval(5.0), (0.0, -0.5, 0.0));
    assert!(PiecewiseLinear::new(vec![0.0], vec![0.0]).is_err());
}
