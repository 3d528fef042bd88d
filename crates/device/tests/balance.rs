//! Stage peaks on signals whose extremes are known.

use exodyn_device::balance::stage_peaks;
use std::f64::consts::PI;

#[test]
fn peaks_per_stage_of_known_signals() {
    let t: Vec<f64> = (0..=300).map(|i| i as f64 * 0.005).collect(); // 0..1.5 s
    // a moment with its largest lobe in stage II (0.5–0.8 s) and a second one in stage III
    let m: Vec<f64> = t
        .iter()
        .map(|&t| {
            if (0.5..=0.8).contains(&t) {
                -580.0 * (PI * (t - 0.5) / 0.3).sin()
            } else if t > 0.8 {
                300.0 * (PI * (t - 0.8) / 0.7).sin()
            } else {
                10.0 * t
            }
        })
        .collect();
    let f: Vec<f64> = t.iter().map(|t| 100.0 + 50.0 * t).collect();
    let p =
        stage_peaks(&t, &[("knee_moment", &m), ("hip_force", &f)], &[0.0, 0.5, 0.8, 1.5]).unwrap();
    assert_eq!(p.len(), 6);
    let get = |s: usize, c: &str| p.iter().find(|x| x.stage == s && x.column == c).unwrap();
    let s1 = get(1, "knee_moment");
    // the ramp's last sample before 0.5 s (the 0.5 s sample is shared with stage II, where m = 0)
    assert!((s1.max.0 - 4.95).abs() < 1e-9 && (s1.max.1 - 0.495).abs() < 1e-9);
    assert!((s1.min.0 - 0.0).abs() < 1e-12 && s1.min.1 == 0.0);
    let s2 = get(2, "knee_moment");
    assert!((s2.peak.0 + 580.0).abs() < 1e-9 && (s2.peak.1 - 0.65).abs() < 1e-9);
    assert!(s2.min == s2.peak);
    let s3 = get(3, "knee_moment");
    assert!((s3.peak.0 - 300.0).abs() < 1e-9 && (s3.peak.1 - 1.15).abs() < 1e-9);
    // the monotone force peaks at each stage's end
    for (s, end) in [(1, 0.5), (2, 0.8), (3, 1.5)] {
        let x = get(s, "hip_force");
        assert!((x.max.1 - end).abs() < 1e-12 && (x.max.0 - (100.0 + 50.0 * end)).abs() < 1e-9);
    }
}

#[test]
fn bad_stages_are_errors() {
    let t = [0.0, 0.1, 0.2, 0.3];
    let x = [1.0, 2.0, 3.0, 4.0];
    let s = [("x", &x[..])];
    assert!(stage_peaks(&t, &s, &[0.0]).is_err());
    assert!(stage_peaks(&t, &s, &[0.0, 0.2, 0.1]).is_err());
    assert!(stage_peaks(&t, &s, &[0.0, 0.12, 0.18, 0.3]).is_err()); // stage 2 holds no sample
    assert!(stage_peaks(&t, &[("x", &x[1..])], &[0.0, 0.3]).is_err());
    assert!(stage_peaks(&t, &[("x", &[1.0, f64::NAN, 0.0, 0.0][..])], &[0.0, 0.3]).is_err());
}
