//! Tests of `exodyn_surrogate::rsm::fit` (moved from the unit-test module of `src/rsm/fit.rs`).

use exodyn_surrogate::Surrogate;
use exodyn_surrogate::rsm::RsmError;
use exodyn_surrogate::rsm::fit::*;
use exodyn_surrogate::rsm::terms::{ModelKind, build_terms};
use rand::{RngExt, SeedableRng};

fn names(k: usize) -> Vec<String> {
    (0..k).map(|i| format!("x{i}")).collect()
}

#[test]
fn exact_quadratic_recovers_its_coefficients() {
    // face-centred CCD in 3 factors on [0,2]×[10,20]×[−1,1] → coded ±1 at the bounds
    let d = exodyn_surrogate::doe::central_composite(
        3,
        exodyn_surrogate::doe::CcdKind::FaceCentred,
        exodyn_surrogate::doe::Alpha::Rotatable,
        None,
        1,
    )
    .unwrap();
    let lo = [0.0, 10.0, -1.0];
    let hi = [2.0, 20.0, 1.0];
    let x: Vec<Vec<f64>> = d
        .points
        .iter()
        .map(|p| (0..3).map(|k| lo[k] + (p[k] + 1.0) * 0.5 * (hi[k] - lo[k])).collect())
        .collect();
    let terms = build_terms(&ModelKind::Quadratic, 3);
    let truth: Vec<f64> =
        (0..terms.len()).map(|j| 0.5 + j as f64 * 0.37 - (j % 3) as f64).collect();
    let y: Vec<f64> = d
        .points
        .iter()
        .map(|z| terms.iter().zip(&truth).map(|(t, b)| b * t.eval(z)).sum())
        .collect();
    let rs = fit_response_surface(&x, &y, &names(3), "y", &ModelKind::Quadratic).unwrap();
    for (a, b) in rs.coefficients.iter().zip(&truth) {
        assert!((a - b).abs() < 1e-10, "{a} vs {b}");
    }
    assert!(rs.stats.r2 > 1.0 - 1e-14 && rs.stats.warnings.is_empty());
    // prediction at a new natural point equals the true polynomial there
    let xn = [0.3, 17.0, 0.2];
    let zn = [0.3 - 1.0, (17.0 - 15.0) / 5.0, 0.2];
    let want: f64 = terms.iter().zip(&truth).map(|(t, b)| b * t.eval(&zn)).sum();
    assert!((rs.predict(&xn) - want).abs() < 1e-10);
}

#[test]
fn press_equals_explicit_leave_one_out() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let x: Vec<Vec<f64>> =
        (0..30).map(|_| (0..3).map(|_| rng.random::<f64>() * 4.0 - 1.0).collect()).collect();
    let y: Vec<f64> = x
        .iter()
        .map(|r| 1.0 + r[0] - 2.0 * r[1] * r[2] + r[0] * r[0] + 0.3 * rng.random::<f64>())
        .collect();
    let rs = fit_response_surface(&x, &y, &names(3), "y", &ModelKind::Quadratic).unwrap();
    let mut press = 0.0;
    for i in 0..x.len() {
        let xs: Vec<Vec<f64>> =
            x.iter().enumerate().filter(|(j, _)| *j != i).map(|(_, r)| r.clone()).collect();
        let ys: Vec<f64> = y.iter().enumerate().filter(|(j, _)| *j != i).map(|(_, v)| *v).collect();
        let m = fit_response_surface(&xs, &ys, &names(3), "y", &ModelKind::Quadratic).unwrap();
        let e = y[i] - m.predict(&x[i]);
        assert!((e - rs.stats.loo_residuals[i]).abs() < 1e-9 * (1.0 + e.abs()));
        press += e * e;
    }
    assert!((press - rs.stats.press).abs() < 1e-9 * press, "{press} vs {}", rs.stats.press);
    // ANOVA identity and F = MS_R/MS_E
    let a = &rs.stats.anova;
    assert!((a.regression.ss + a.residual.ss - a.total.ss).abs() < 1e-9 * a.total.ss);
    assert!((a.regression.f - a.regression.ms / a.residual.ms).abs() < 1e-9 * a.regression.f);
    assert_eq!(a.regression.df + a.residual.df, a.total.df);
    // the prediction interval contains the fit and widens away from the data
    let (l0, h0) = rs.prediction_interval(&[0.5, 0.5, 0.5], 0.95).unwrap();
    let (l1, h1) = rs.prediction_interval(&[6.0, 6.0, 6.0], 0.95).unwrap();
    assert!(l0 < rs.predict(&[0.5, 0.5, 0.5]) && h0 > rs.predict(&[0.5, 0.5, 0.5]));
    assert!(h1 - l1 > h0 - l0);
}

#[test]
fn warnings_for_too_many_terms_and_rank_deficiency() {
    let x: Vec<Vec<f64>> =
        (0..5).map(|i| vec![i as f64, (i * i) as f64 * 0.1, 1.0 + (i % 2) as f64]).collect();
    let y: Vec<f64> = (0..5).map(|i| i as f64).collect();
    let rs = fit_response_surface(&x, &y, &names(3), "y", &ModelKind::Quadratic).unwrap();
    assert!(rs.stats.warnings.iter().any(|w| w.contains("terms but only")));
    assert!(rs.prediction_interval(&x[0], 0.95).is_none());
    // x2 takes two values only: its square is collinear with x2 and the intercept
    let x: Vec<Vec<f64>> =
        (0..12).map(|i| vec![(i % 4) as f64, (i / 4) as f64, (i % 2) as f64]).collect();
    let y: Vec<f64> = x.iter().map(|r| r[0] + r[1]).collect();
    let rs = fit_response_surface(&x, &y, &names(3), "y", &ModelKind::Quadratic).unwrap();
    assert!(
        rs.stats.warnings.iter().any(|w| w.contains("rank-deficient")),
        "{:?}",
        rs.stats.warnings
    );
    assert!(rs.stats.rank < rs.stats.p);
    // bad data are errors
    let bad = vec![vec![1.0, f64::NAN, 0.0], vec![2.0, 1.0, 1.0]];
    assert!(matches!(
        fit_response_surface(&bad, &[1.0, 2.0], &names(3), "y", &ModelKind::Linear),
        Err(RsmError::NonFinite { row: 0, .. })
    ));
    let constant = vec![vec![1.0, 0.0, 0.0], vec![1.0, 1.0, 1.0]];
    assert!(matches!(
        fit_response_surface(&constant, &[1.0, 2.0], &names(3), "y", &ModelKind::Linear),
        Err(RsmError::ConstantInput { .. })
    ));
}
