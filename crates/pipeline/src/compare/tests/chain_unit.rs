//! Unit tests of `compare::chain` (private items).

use super::*;

#[test]
fn maps_parse_linear_forms() {
    let m = parse_map("knee=180-knee_exp").unwrap();
    assert_eq!((m.scale, m.offset, m.source.as_str()), (-1.0, 180.0, "knee_exp"));
    let m = parse_map("hip = hip_exp - 180").unwrap();
    assert_eq!((m.scale, m.offset), (1.0, -180.0));
    let m = parse_map("x=0.001*X_mm+1e-3").unwrap();
    assert!((m.scale - 0.001).abs() < 1e-18 && (m.offset - 1e-3).abs() < 1e-18);
    assert!(parse_map("k=a+b").is_err());
    assert!(parse_map("k=180").is_err());
}

#[test]
fn shift_recovers_a_known_phase() {
    let n = 101;
    let f =
        |p: f64| (std::f64::consts::TAU * p).sin() + 0.3 * (2.0 * std::f64::consts::TAU * p).cos();
    let a: Vec<f64> = (0..n).map(|k| f(k as f64 / 100.0)).collect();
    let b: Vec<f64> = (0..n).map(|k| f(k as f64 / 100.0 - 0.073)).collect();
    let s = best_shift(&[a], &[b]);
    assert!((s - 7.3).abs() < 0.02, "{s}");
}
