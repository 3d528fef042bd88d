//! `compare` as a library call against closed forms: a constant offset (RMSE = max |dev| = the
//! offset, r = 1), and seed 003's chain (convention map, mean cycles, phase alignment) on
//! sinusoids whose phase shift and residual are known.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use exodyn_pipeline::UsageError;
use exodyn_pipeline::compare::{CompareOptions, compare};

fn write(d: &Path, name: &str, head: &str, rows: impl Iterator<Item = String>) -> PathBuf {
    let p = d.join(name);
    let mut s = format!("{head}\n");
    for r in rows {
        s.push_str(&r);
        s.push('\n');
    }
    std::fs::write(&p, s).unwrap();
    p
}

fn dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join("pipeline-compare").join(name);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn a_constant_offset_is_the_rmse_and_the_largest_deviation() {
    let d = dir("offset");
    let f = |t: f64| (3.0 * t).sin() + t * t;
    let a = write(
        &d,
        "a.csv",
        "time,y",
        (0..200).map(|i| format!("{},{}", i as f64 / 100.0, f(i as f64 / 100.0))),
    );
    let b = write(
        &d,
        "b.csv",
        "time,y",
        (0..200).map(|i| format!("{},{}", i as f64 / 100.0, f(i as f64 / 100.0) + 0.25)),
    );
    let r = compare(&CompareOptions { a, b, ..CompareOptions::default() }).unwrap();
    assert!(r.same_times);
    let c = &r.report.columns[0];
    assert_eq!((c.column.as_str(), c.n), ("y", 200));
    assert!((c.rmse - 0.25).abs() < 1e-12 && (c.max_abs_deviation - 0.25).abs() < 1e-12);
    assert!((c.correlation.unwrap() - 1.0).abs() < 1e-12);
}

#[test]
fn seed003_chain_recovers_a_known_phase_shift() {
    // A in the experimental convention: knee_exp = 180 − 40 sin 2πt (so knee_angle = 40 sin 2πt),
    // three cycles at 100 Hz; B = 41 sin(2πt + 0.3) + 0.5 at 83 Hz. Aligned, B − A =
    // sin(2πp) + 0.5: RMSE √0.75 over a cycle, max |dev| 1.5, shift −0.3/2π of the cycle.
    let d = dir("chain");
    let a = write(
        &d,
        "a.csv",
        "pct,knee_exp",
        (0..300).map(|i| {
            let t = i as f64 / 100.0;
            format!("{t},{}", 180.0 - 40.0 * (2.0 * PI * t).sin())
        }),
    );
    let b = write(
        &d,
        "b.csv",
        "time,knee_angle",
        (0..250).map(|i| {
            let t = i as f64 / 83.0;
            format!("{t},{}", 41.0 * (2.0 * PI * t + 0.3).sin() + 0.5)
        }),
    );
    let r = compare(&CompareOptions {
        a,
        b,
        map: vec!["seed003".into()],
        cycles: Some("period:1".into()),
        align: true,
        ..CompareOptions::default()
    })
    .unwrap();
    let shift = r.report.phase_shift_percent.unwrap();
    assert!((shift + 0.3 / (2.0 * PI) * 100.0).abs() < 0.3, "shift {shift} %");
    let c = &r.report.columns[0];
    assert_eq!((c.column.as_str(), c.n), ("knee_angle", 101));
    assert!((c.rmse - 0.75f64.sqrt()).abs() < 0.01, "rmse {}", c.rmse);
    assert!((c.max_abs_deviation - 1.5).abs() < 0.01, "max {}", c.max_abs_deviation);
    let (na, nb) = r.report.cycles.unwrap();
    assert!(na >= 2 && nb >= 2, "{na}, {nb}");
    // --align without --cycles is refused as a usage error
    let e = compare(&CompareOptions {
        a: d.join("a.csv"),
        b: d.join("b.csv"),
        align: true,
        ..CompareOptions::default()
    })
    .unwrap_err();
    assert!(e.downcast_ref::<UsageError>().is_some(), "{e}");
}
