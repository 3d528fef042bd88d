//! Unit tests of `group`.

use super::*;

/// Welford against the two-pass formulas on values with a large offset.
#[test]
fn welford_matches_two_pass() {
    let xs: Vec<f64> = (0..50).map(|k| 1e6 + (k as f64 * 0.37).sin()).collect();
    let mut w = Welford::default();
    xs.iter().for_each(|&x| w.push(x));
    let m = xs.iter().sum::<f64>() / 50.0;
    let sd = (xs.iter().map(|x| (x - m).powi(2)).sum::<f64>() / 49.0).sqrt();
    assert!((w.mean - m).abs() < 1e-9 && (w.sd() - sd).abs() < 1e-9, "{} {}", w.sd(), sd);
}

/// Two trials of one subject, one of another: per-subject and all-subject groups.
#[test]
fn curve_groups_count_cycles_and_trials() {
    let mut rows = String::new();
    for (trial, subj, cyc, v) in
        [("A/t1", "A", 1, 1.0), ("A/t1", "A", 2, 3.0), ("A/t2", "A", 1, 5.0), ("B/t1", "B", 1, 7.0)]
    {
        for p in 0..=100 {
            rows.push_str(&format!("{trial},{subj},c,Right,{cyc},knee,deg,{p},{v:.6}\n"));
        }
    }
    let mut s = CurveStats::default();
    s.add_rows(&rows, "test").unwrap();
    let c = s.curves();
    let all = c.iter().find(|g| g.subject == "*").unwrap();
    assert_eq!((all.n_cycles, all.n_trials), (4, 3));
    assert!((all.mean[50] - 4.0).abs() < 1e-12);
    // sample SD of 1, 3, 5, 7
    assert!((all.sd[100] - (20.0f64 / 3.0).sqrt()).abs() < 1e-12);
    let a = c.iter().find(|g| g.subject == "A").unwrap();
    assert_eq!((a.n_cycles, a.n_trials), (3, 2));
    assert!((a.mean[0] - 3.0).abs() < 1e-12);
    assert!(s.add_rows("x,y\n", "bad").is_err());
}
