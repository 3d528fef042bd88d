//! Tests of `exodyn_surrogate::doe::ccd` (moved from the unit-test module of `src/doe/ccd.rs`).

use exodyn_surrogate::doe::ccd::*;

#[test]
fn counts_alpha_and_orthogonality() {
    let d = central_composite(3, CcdKind::Circumscribed, Alpha::Rotatable, None, 2).unwrap();
    assert_eq!(d.len(), 8 + 6 + 2);
    let a = 8f64.powf(0.25);
    assert!(d.points.iter().any(|p| (p[0] - a).abs() < 1e-15 && p[1] == 0.0));
    // main effects, interactions and main×quadratic columns are orthogonal
    for i in 0..3 {
        let s: f64 = d.points.iter().map(|p| p[i]).sum();
        assert!(s.abs() < 1e-12);
        for j in 0..3 {
            if i != j {
                let s: f64 = d.points.iter().map(|p| p[i] * p[j]).sum();
                let s2: f64 = d.points.iter().map(|p| p[i] * p[j] * p[j]).sum();
                assert!(s.abs() < 1e-12 && s2.abs() < 1e-12);
            }
        }
    }
    // rotatability condition Σx⁴ = 3Σx²x² for a rotatable CCD
    let s4: f64 = d.points.iter().map(|p| p[0].powi(4)).sum();
    let s22: f64 = d.points.iter().map(|p| p[0] * p[0] * p[1] * p[1]).sum();
    assert!((s4 - 3.0 * s22).abs() < 1e-12);
    let f = central_composite(4, CcdKind::FaceCentred, Alpha::Rotatable, None, 1).unwrap();
    assert!(f.points.iter().flatten().all(|z| z.abs() <= 1.0));
    assert_eq!(f.len(), 16 + 8 + 1);
    let i = central_composite(2, CcdKind::Inscribed, Alpha::Spherical, None, 1).unwrap();
    assert!((i.factorial_level.unwrap() - 0.5f64.sqrt()).abs() < 1e-15);
    assert!(central_composite(8, CcdKind::Inscribed, Alpha::Rotatable, None, 1).is_err());
}

#[test]
fn orthogonal_alpha_makes_quadratic_columns_orthogonal() {
    // with α orthogonal, the centred quadratic columns x_i² − mean are mutually orthogonal
    let d = central_composite(3, CcdKind::Circumscribed, Alpha::Orthogonal, None, 4).unwrap();
    let n = d.len() as f64;
    let m: f64 = d.points.iter().map(|p| p[0] * p[0]).sum::<f64>() / n;
    let s: f64 = d.points.iter().map(|p| (p[0] * p[0] - m) * (p[1] * p[1] - m)).sum();
    assert!(s.abs() < 1e-10, "{s}");
}

/// A huge centre-point count (`exodyn doe ccd --center 4000000000` aborted allocating 96 GB) is
/// an error naming the limit; the limit itself is accepted.
#[test]
fn huge_center_count_is_an_error_not_an_abort() {
    let max = exodyn_surrogate::doe::MAX_CENTER_POINTS;
    let e = central_composite(2, CcdKind::Circumscribed, Alpha::Rotatable, None, 4_000_000_000)
        .unwrap_err();
    assert!(e.to_string().contains("4000000000 centre points is too many"), "{e}");
    let d = central_composite(2, CcdKind::Circumscribed, Alpha::Rotatable, None, max).unwrap();
    assert_eq!(d.len(), 4 + 4 + max);
}
