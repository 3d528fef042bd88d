//! Tests of `exodyn_signal::butterworth` (moved from the unit-test module of `src/butterworth.rs`).

use exodyn_signal::butterworth::*;
use exodyn_signal::error::SignalError;

#[test]
fn minus_3db_at_cutoff_single_pass() {
    for order in 1..=8 {
        for band in [BandType::LowPass, BandType::HighPass] {
            let sos = butterworth(order, 6.0, 100.0, band).unwrap();
            assert_eq!(sos.order(), order);
            let m = sos.magnitude(6.0, 100.0);
            assert!((m - 0.5f64.sqrt()).abs() < 1e-12, "order {order} {band:?}: {m}");
        }
    }
}

#[test]
fn dc_and_nyquist_gains() {
    let lp = butterworth(4, 10.0, 200.0, BandType::LowPass).unwrap();
    assert!((lp.magnitude(0.0, 200.0) - 1.0).abs() < 1e-12);
    assert!(lp.magnitude(99.999, 200.0) < 1e-9);
    let hp = butterworth(3, 10.0, 200.0, BandType::HighPass).unwrap();
    assert!(hp.magnitude(0.0, 200.0) < 1e-12);
    assert!((hp.magnitude(100.0, 200.0) - 1.0).abs() < 1e-12);
}

#[test]
fn bad_cutoff_is_an_error() {
    for fc in [0.0, -1.0, 50.0, 60.0, f64::NAN] {
        assert!(matches!(
            butterworth(2, fc, 100.0, BandType::LowPass),
            Err(SignalError::BadCutoff { .. })
        ));
    }
    assert!(butterworth(0, 5.0, 100.0, BandType::LowPass).is_err());
    assert!(butterworth(2, 5.0, 0.0, BandType::LowPass).is_err());
}
