//! Tests of `exodyn_mocap::csv` (moved from the unit-test module of `src/csv.rs`).

use exodyn_mocap::csv::*;
use exodyn_mocap::sto::Table;
use std::path::Path;

#[test]
fn round_trip_with_nan_and_quotes() {
    let mut t = Table::new("x", vec!["a".into(), "b,c".into()], false);
    t.push_row(0.0, &[1.0, f64::NAN]).unwrap();
    t.push_row(0.5, &[-2.5e-9, 3.0]).unwrap();
    let s = write_csv(&t).unwrap();
    assert!(s.starts_with("time,a,\"b,c\"\n0,1,\n"), "{s}");
    let back = parse_csv(&s, Path::new("x.csv")).unwrap();
    assert_eq!(back.columns, t.columns);
    assert_eq!(back.time, t.time);
    assert!(back.get(0, 1).unwrap().is_nan());
    assert_eq!(back.get(1, 0), Some(-2.5e-9));
}

#[test]
fn errors_name_the_line() {
    let cases = [
        ("t,a\n0,1\n", 1, "not `time`"),
        ("time,a\n0,1\n1,2,3\n", 3, "fields"),
        ("time,a\n0,1\n1,x\n", 3, "not a number"),
        ("", 1, "empty"),
    ];
    for (text, line, needle) in cases {
        let e = parse_csv(text, Path::new("bad.csv")).unwrap_err().to_string();
        assert!(e.starts_with(&format!("bad.csv:{line}:")), "{e}");
        assert!(e.contains(needle), "{e}");
    }
}
