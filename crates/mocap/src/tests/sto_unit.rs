//! Unit tests of `sto` that need its private items (kept beside the crate's sources).

use super::*;

/// The fast path gives exactly `str::parse`'s value, or declines.
fn check_fast(text: &str) {
    let std = text.parse::<f64>().ok();
    if let Some(v) = fast_decimal(text.as_bytes()) {
        assert_eq!(Some(v.to_bits()), std.map(f64::to_bits), "{text}");
    }
}

#[test]
fn fast_decimal_matches_str_parse() {
    for t in [
        "0",
        "-0",
        "+1",
        "0.0033",
        "104.8844976",
        "-46.28801443",
        "5.",
        ".5",
        ".",
        "-",
        "",
        "1e5",
        "1.2.3",
        "9007199254740992",
        "9007199254740993",
        "0.1",
        "-0.30000000000000004",
        "1234567890123456789",
        "0.00000000000000000000001",
        "12345678901234567890",
        "nan",
    ] {
        check_fast(t);
    }
    assert_eq!(fast_decimal(b"-46.28801443"), Some(-46.28801443));
    assert_eq!(fast_decimal(b"1e5"), None);
    assert_eq!(fast_decimal(b"."), None);
}

proptest::proptest! {
    #[test]
    fn fast_decimal_matches_str_parse_on_random_decimals(
        int in 0u64..100_000_000_000, frac in 0u64..10_000_000_000, width in 0usize..12,
        neg in proptest::bool::ANY,
    ) {
        let sign = if neg { "-" } else { "" };
        check_fast(&format!("{sign}{int}.{frac:0width$}"));
        check_fast(&format!("{sign}{int}"));
    }
}

fn sample() -> Table {
    let mut t = Table::new("test", vec!["a_force".into(), "knee_angle".into()], true);
    t.header.push(("DataType".into(), "double".into()));
    t.push_row(0.0, &[1.5, 90.0]).unwrap();
    t.push_row(0.01, &[f64::NAN, -45.0]).unwrap();
    t.push_row(0.02, &[1e-12, 1e20]).unwrap();
    t
}

#[test]
fn write_then_read_is_exact() {
    let t = sample();
    let s = write_sto(&t, &["exodyn_version=0.1.0".into()]).unwrap();
    let back = parse_sto(&s, Path::new("mem.sto")).unwrap();
    assert_eq!(back.columns, t.columns);
    assert_eq!(back.time, t.time);
    assert!(back.in_degrees);
    assert_eq!(back.header_value("DataType"), Some("double"));
    assert_eq!(back.header_value("exodyn_version"), Some("0.1.0"));
    for (a, b) in back.data.iter().zip(&t.data) {
        assert!(a == b || (a.is_nan() && b.is_nan()), "{a} != {b}");
    }
}

#[test]
fn to_radians_converts_only_named_columns() {
    let mut t = sample();
    t.to_radians(&["knee_angle"]).unwrap();
    assert!(!t.in_degrees);
    assert_eq!(t.get(0, 0), Some(1.5));
    assert!((t.get(0, 1).unwrap() - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    let mut t = sample();
    assert!(t.to_radians(&["nope"]).is_err());
    assert!(t.in_degrees);
}

#[test]
fn legacy_header_is_read() {
    let s = "name x.mot\ndatacolumns 3\ndatarows 2\nrange 0 1\nendheader\n\n  time\t a\t b\n0\t1\t2\n1\t3\t4\n";
    let t = parse_sto(s, Path::new("x.mot")).unwrap();
    assert_eq!(t.name, "x.mot");
    assert_eq!(t.columns, ["a", "b"]);
    assert_eq!(t.data, [1.0, 2.0, 3.0, 4.0]);
}

#[test]
fn corrupted_inputs_name_the_line() {
    let cases: &[(&str, usize, &str)] = &[
        ("x\nversion=1\nnRows=1\ntime\ta\n", 4, "endheader"),
        ("x\nendheader\ntime\ta\n0\t1\n1\tzz\n", 5, "not a number"),
        ("x\nendheader\ntime\ta\n0\t1\n1\n", 5, "expected 2"),
        ("x\nnRows=3\nendheader\ntime\ta\n0\t1\n", 5, "header says 3 rows"),
        ("x\nnColumns=3\nendheader\ntime\ta\n0\t1\n", 4, "header says 3 columns"),
        ("x\nendheader\nfoo\ta\n0\t1\n", 3, "not `time`"),
        ("x\ninDegrees=maybe\nendheader\ntime\ta\n", 2, "inDegrees"),
    ];
    for (text, line, needle) in cases {
        let e = parse_sto(text, Path::new("bad.sto")).unwrap_err();
        let msg = e.to_string();
        assert!(msg.starts_with(&format!("bad.sto:{line}:")), "{msg}");
        assert!(msg.contains(needle), "{msg}");
    }
}

#[test]
fn inconsistent_table_is_not_written() {
    let mut t = sample();
    t.data.pop();
    assert!(write_sto(&t, &[]).is_err());
    let mut t = sample();
    t.columns[0] = "a\tb".into();
    assert!(write_sto(&t, &[]).is_err());
}
