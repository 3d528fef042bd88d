//! Unit tests of `effort`.

use super::*;

#[test]
fn factors_parse_absolute_and_relative_levels() {
    assert!(
        matches!(parse_factor("theta3=-5:10").unwrap().1, Level::Absolute(a, b) if a == -5.0 && b == 10.0)
    );
    assert!(matches!(parse_factor("theta3=+-4").unwrap().1, Level::AroundTrial(w) if w == 4.0));
    assert!(parse_factor("theta3=10:-5").is_err());
    assert!(parse_factor("theta3").is_err());
    assert!(parse_factor("theta3=+-0").is_err());
}
