//! The Kriging size guard of `rsm fit`: the count is the CSV's data rows (blank lines and the
//! header not counted), the limit is KRIGING_POINTS, and only Kriging is limited.

use exodyn_pipeline::rsm_fit::{KRIGING_POINTS, check_kriging_size};

fn csv(rows: usize) -> String {
    let mut s = String::from("x,y\n");
    for i in 0..rows {
        s.push_str(&format!("{i},{}\n\n", 2 * i));
    }
    s
}

#[test]
fn kriging_is_refused_above_the_limit_unless_allowed() {
    let at = csv(KRIGING_POINTS);
    let above = csv(KRIGING_POINTS + 1);
    assert!(check_kriging_size(&at, "d.csv", "kriging", false).is_ok());
    let e = check_kriging_size(&above, "d.csv", "kriging", false).unwrap_err().to_string();
    assert!(e.starts_with("d.csv: 301 design points for Kriging"), "{e}");
    assert!(check_kriging_size(&above, "d.csv", "kriging", true).is_ok());
    assert!(check_kriging_size(&above, "d.csv", "quadratic", false).is_ok());
}
