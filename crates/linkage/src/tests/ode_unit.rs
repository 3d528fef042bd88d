//! Unit tests of `ode` (private items).

use super::*;

#[test]
fn harmonic_oscillator_to_tolerance() {
    let mut dp = DormandPrince::new(2, 1e-3);
    let tol = Tolerance { rtol: 1e-10, atol: 1e-12, max_step: 1.0, min_step: 1e-12 };
    let mut y = [1.0, 0.0];
    let mut t = 0.0;
    let mut rhs = |_t: f64, y: &[f64], d: &mut [f64]| -> Result<(), ()> {
        d[0] = y[1];
        d[1] = -y[0];
        Ok(())
    };
    while t < 10.0 {
        t += dp.step(&mut rhs, t, &mut y, 10.0 - t, &tol).unwrap();
    }
    assert!((t - 10.0).abs() < 1e-12);
    assert!((y[0] - 10f64.cos()).abs() < 1e-8, "{}", y[0]);
    assert!((y[1] + 10f64.sin()).abs() < 1e-8);
}
