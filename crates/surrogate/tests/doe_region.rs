//! Tests of `exodyn_surrogate::doe::region` (moved from the unit-test module of `src/doe/region.rs`).

use exodyn_surrogate::doe::region::*;
use exodyn_surrogate::doe::{Alpha, CcdKind, central_composite};

#[test]
fn ccd_core_hull_and_nearest() {
    let d = central_composite(3, CcdKind::Inscribed, Alpha::Value(2.0), None, 1).unwrap();
    let r = DesignRegion::new(&d.points);
    assert_eq!(r.core_level().unwrap(), &[0.5, 0.5, 0.5]);
    assert_eq!(r.beyond_core(&[0.9, 0.0, 0.1]).unwrap(), vec![0]);
    assert!(r.beyond_core(&[0.4, -0.5, 0.1]).unwrap().is_empty());
    assert!(r.inside_hull(&[0.0, 0.0, 0.9]));
    // a corner of the bounds is outside the hull of an inscribed CCD
    assert!(!r.inside_hull(&[1.0, 1.0, 1.0]));
    let (i, dist) = r.nearest(&[0.0, 0.0, 0.95]).unwrap();
    assert_eq!(d.points[i], vec![0.0, 0.0, 1.0]);
    assert!((dist - 0.05).abs() < 1e-12);
    let lhs = exodyn_surrogate::doe::maximin_lhs(10, 3, 1, 100).unwrap();
    assert!(DesignRegion::new(&lhs.points).beyond_core(&[0.0; 3]).is_none());
}
