//! Unit tests of `lengths` (private items).

use super::*;
use crate::presets::{LegGeometry, LegMasses, seed003_leg};

#[test]
fn lengths_reassemble_the_seed003_leg_like_its_closed_form() {
    let g = LegGeometry::seed003();
    let mut spec = seed003_leg(&g, LegMasses { linear_density: 0.0 }).unwrap();
    for (k, v) in LegGeometry::LENGTH_NAMES.iter().zip(g.lengths()) {
        spec.lengths.insert(k.to_string(), v);
    }
    // the drawn pose matches Table 1: no warning
    let (same, w) = assemble(&spec).unwrap();
    assert!(w.is_empty(), "{w:?}");
    let p0 = |s: &MechanismSpec, n: &str| s.points.iter().find(|p| p.name == n).unwrap().at;
    assert!((p0(&same, "M")[0] - p0(&spec, "M")[0]).abs() < 1e-12);
    // l_FH = 0.40: the same as the closed form with that length
    spec.lengths.insert("l_FH".into(), 0.40);
    let (new, w) = assemble(&spec).unwrap();
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(w[0].contains("l_FH"));
    let mut l = g.lengths();
    l[7] = 0.40;
    let pts = g.with_lengths(&l).points_at(0.0).unwrap();
    for (name, exact) in ["A", "B", "C", "D", "E", "F", "G", "H", "I", "M"].iter().zip(pts) {
        let at = p0(&new, name);
        assert!((at[0] - exact.x).abs() < 1e-9 && (at[1] - exact.y).abs() < 1e-9, "{name}");
    }
    let h = p0(&new, "H");
    let f = p0(&new, "F");
    assert!(((h[0] - f[0]).hypot(h[1] - f[1]) - 0.40).abs() < 1e-12);
}

#[test]
fn bad_length_names_are_errors() {
    let spec = seed003_leg(&LegGeometry::seed003(), LegMasses::default()).unwrap();
    assert!(resolve(&spec, "l_FM").is_err()); // no link carries F and M
    assert!(resolve(&spec, "FH").is_err());
    assert!(resolve(&spec, "l_F_H").is_ok());
}
