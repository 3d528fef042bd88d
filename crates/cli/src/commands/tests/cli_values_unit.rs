//! Unit tests of `cli_values`.

use super::*;

#[test]
fn implausible_masses_and_heights_are_refused() {
    assert_eq!(body_mass("72.6"), Ok(72.6));
    for bad in ["7400", "0", "-70", "nan", "inf", "seventy"] {
        assert!(body_mass(bad).is_err(), "{bad}");
    }
    assert_eq!(body_height("1.80"), Ok(1.8));
    for bad in ["180", "0", "nan"] {
        assert!(body_height(bad).is_err(), "{bad}");
    }
    assert!(body_mass("7400").unwrap_err().contains("kg"));
}
