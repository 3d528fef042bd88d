//! Unit tests of `coupling` (private items).

use super::*;

#[test]
fn describes_the_argo_cable() {
    let c = CouplingSpec {
        name: "argo_cable".into(),
        dependent: "theta_p".into(),
        law: CouplingLaw::Linear {
            terms: vec![("theta6".into(), 1.0), ("theta3".into(), -1.0), ("theta_p".into(), -2.0)],
            constant: 0.0,
        },
    };
    assert_eq!(c.independents(), vec!["theta6", "theta3"]);
    assert_eq!(c.describe(), "argo_cable: theta_p = 0.5·theta6 − 0.5·theta3 (linear)");
}
