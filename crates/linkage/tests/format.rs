//! The example in docs/linkage-format.md parses, builds and solves.

use exodyn_linkage::{MechanismSpec, sweep::sweep};

#[test]
fn docs_example_parses_and_solves() {
    let doc = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../docs/linkage-format.md"
    ))
    .unwrap();
    let start = doc.find("```toml\nname = ").unwrap() + "```toml\n".len();
    let end = start + doc[start..].find("```").unwrap();
    let spec = MechanismSpec::from_toml(&doc[start..end], "linkage-format.md").unwrap();
    let mech = spec.build().unwrap();
    assert_eq!(mech.points.len(), 5);
    let s = sweep(&mech, 360, true).unwrap();
    assert!(s.closure_residual.iter().all(|r| *r < 1e-9));
    assert!(s.power_residual.iter().all(|r| *r < 1e-9));
    // the coupler point stays at its distances from B and C
    let (b, c, p) =
        (mech.point_id("B").unwrap(), mech.point_id("C").unwrap(), mech.point_id("P").unwrap());
    let d0 = ((s.points[0][p] - s.points[0][b]).norm(), (s.points[0][p] - s.points[0][c]).norm());
    for row in &s.points {
        assert!(((row[p] - row[b]).norm() - d0.0).abs() < 1e-12);
        assert!(((row[p] - row[c]).norm() - d0.1).abs() < 1e-12);
    }
}
