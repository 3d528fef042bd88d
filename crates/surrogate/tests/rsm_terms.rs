//! Tests of `exodyn_surrogate::rsm::terms` (moved from the unit-test module of `src/rsm/terms.rs`).

use exodyn_surrogate::rsm::terms::*;

#[test]
fn counts_and_parsing() {
    assert_eq!(build_terms(&ModelKind::Linear, 6).len(), 7);
    assert_eq!(build_terms(&ModelKind::Interactions, 6).len(), 22);
    assert_eq!(build_terms(&ModelKind::Quadratic, 6).len(), 28);
    let names: Vec<String> = ["P1", "P5"].iter().map(|s| s.to_string()).collect();
    let t = parse_terms("1, P1, P5*P1, P5^2", &names).unwrap();
    assert_eq!(t[2], Term { factors: vec![(0, 1), (1, 1)] });
    assert_eq!(t[3].name(&names), "P5^2");
    assert!((t[2].eval(&[2.0, 3.0]) - 6.0).abs() < 1e-15);
    assert!(parse_terms("P9", &names).is_err());
    assert!(parse_terms("P1,P1", &names).is_err());
    assert!(parse_terms("P1^x", &names).is_err());
}
