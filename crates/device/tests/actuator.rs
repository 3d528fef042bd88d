//! Actuator requirements on closed-form signals.

use exodyn_device::actuator::{derivative, envelope, requirements};
use std::f64::consts::PI;

fn grid(n: usize, t_end: f64) -> Vec<f64> {
    (0..=n).map(|i| t_end * i as f64 / n as f64).collect()
}

#[test]
fn rms_of_a_sinusoid_over_a_period_is_amplitude_over_root_two() {
    let t = grid(200, 1.3);
    let w = 2.0 * PI / 1.3;
    let m: Vec<f64> = t.iter().map(|t| 40.0 * (w * t + 0.4).sin()).collect();
    let th: Vec<f64> = t.iter().map(|t| 0.5 * (w * t).sin()).collect();
    let r = requirements(&t, &th, &m, None, 1.0).unwrap();
    assert!((r.rms_torque - 40.0 / 2f64.sqrt()).abs() < 1e-10, "{}", r.rms_torque);
    assert!((r.peak_torque.0 - 40.0).abs() < 0.01);
    assert!((r.max_torque - 40.0).abs() < 0.01 && (r.min_torque + 40.0).abs() < 0.01);
}

#[test]
fn power_peaks_and_work_of_in_phase_and_quadrature_signals() {
    // θ = B sin ωt, τ = A sin ωt: P = ABω/2 sin 2ωt, peaks ±ABω/2; net work ∮τ dθ = 0
    let (a, b, period) = (30.0, 0.6, 1.0);
    let w = 2.0 * PI / period;
    let t = grid(4000, period);
    let th: Vec<f64> = t.iter().map(|t| b * (w * t).sin()).collect();
    let vel: Vec<f64> = t.iter().map(|t| b * w * (w * t).cos()).collect();
    let m: Vec<f64> = t.iter().map(|t| a * (w * t).sin()).collect();
    let r = requirements(&t, &th, &m, Some(&vel), 1.0).unwrap();
    let p = a * b * w / 2.0;
    assert!((r.peak_positive_power.0 - p).abs() < 1e-5 * p);
    assert!((r.peak_negative_power.0 + p).abs() < 1e-5 * p);
    // the peak repeats every half period, at T/8 and 5T/8
    assert!((r.peak_positive_power.1 % (period / 2.0) - period / 8.0).abs() < 1e-3);
    assert!(r.net_work.abs() < 1e-9, "{}", r.net_work);
    assert!((r.positive_work + r.negative_work).abs() < 1e-9);
    assert!((r.positive_work - a * b).abs() < 1e-4, "{}", r.positive_work); // ∫ over a quarter: AB/2, twice
    assert!((r.peak_speed.0 - b * w).abs() < 1e-9);
    // numerical velocity agrees (second-order differences)
    let rn = requirements(&t, &th, &m, None, 1.0).unwrap();
    assert!((rn.peak_positive_power.0 - p).abs() < 1e-4 * p);
    // τ = A cos ωt leads θ by 90°: pure generation, ∮ τ dθ = π A B
    let mq: Vec<f64> = t.iter().map(|t| a * (w * t).cos()).collect();
    let rq = requirements(&t, &th, &mq, Some(&vel), 1.0).unwrap();
    assert!((rq.net_work - PI * a * b).abs() < 1e-5 * PI * a * b, "{}", rq.net_work);
    assert!(rq.negative_work == 0.0 && rq.peak_negative_power.0 == 0.0);
}

#[test]
fn a_conservative_spring_cycle_does_no_net_work_exactly() {
    // τ = −k θ over any closed path: the trapezoid rule is exact for τ linear in θ
    let t = grid(37, 2.0);
    let th: Vec<f64> =
        t.iter().map(|t| 0.3 * (PI * t).sin() + 0.1 * (3.0 * PI * t).sin()).collect();
    let m: Vec<f64> = th.iter().map(|x| -150.0 * x).collect();
    let r = requirements(&t, &th, &m, None, 1.0).unwrap();
    assert!(r.net_work.abs() < 1e-12, "{}", r.net_work);
    assert!(r.positive_work > 1.0);
}

#[test]
fn the_factor_scales_torque_power_and_work_not_speed() {
    let t = grid(100, 1.0);
    let th: Vec<f64> = t.iter().map(|t| (2.0 * PI * t).sin()).collect();
    let m: Vec<f64> = t.iter().map(|t| 10.0 * (2.0 * PI * t).cos() + 3.0).collect();
    let r1 = requirements(&t, &th, &m, None, 1.0).unwrap();
    let r3 = requirements(&t, &th, &m, None, 1.3).unwrap();
    assert!((r3.peak_torque.0 - 1.3 * r1.peak_torque.0).abs() < 1e-12);
    assert!((r3.rms_torque - 1.3 * r1.rms_torque).abs() < 1e-12);
    assert!((r3.net_work - 1.3 * r1.net_work).abs() < 1e-12);
    assert!((r3.peak_positive_power.0 - 1.3 * r1.peak_positive_power.0).abs() < 1e-12);
    assert_eq!(r3.peak_speed, r1.peak_speed);
    assert!(requirements(&t, &th, &m, None, -1.0).is_err());
}

#[test]
fn envelope_of_an_elliptic_operating_curve_is_the_whole_quarter_ellipse() {
    // in phase: |θ̇|/(Bω) and |τ|/A lie on the unit circle; no point dominates another
    let (a, b, w) = (20.0, 0.5, 2.0 * PI);
    let t = grid(80, 1.0);
    let th: Vec<f64> = t.iter().map(|t| b * (w * t).sin()).collect();
    let vel: Vec<f64> = t.iter().map(|t| b * w * (w * t).cos()).collect();
    let m: Vec<f64> = t.iter().map(|t| a * (w * t).sin()).collect();
    let r = requirements(&t, &th, &m, Some(&vel), 1.0).unwrap();
    assert!(r.envelope.len() >= 20);
    for w2 in r.envelope.windows(2) {
        assert!(w2[1].0 > w2[0].0 && w2[1].1 < w2[0].1);
    }
    for (s, tq) in &r.envelope {
        assert!(((s / (b * w)).powi(2) + (tq / a).powi(2) - 1.0).abs() < 1e-9);
    }
    // a dominated point is dropped
    let e = envelope([(1.0, 1.0), (2.0, 2.0), (0.5, 3.0)].into_iter());
    assert_eq!(e, vec![(0.5, 3.0), (2.0, 2.0)]);
}

#[test]
fn derivative_is_exact_for_quadratics_on_uneven_grids() {
    let t = [0.0, 0.1, 0.25, 0.3, 0.6, 0.65, 1.0];
    let x: Vec<f64> = t.iter().map(|t| 2.0 + 3.0 * t - 4.0 * t * t).collect();
    let d = derivative(&t, &x).unwrap();
    for (ti, di) in t.iter().zip(&d) {
        assert!((di - (3.0 - 8.0 * ti)).abs() < 1e-10, "{ti}: {di}");
    }
    assert!(derivative(&[0.0, 0.1], &[1.0, 2.0]).is_err());
    assert!(derivative(&[0.0, 0.1, 0.1], &[1.0, 2.0, 3.0]).is_err());
    assert!(derivative(&[0.0, 0.1, 0.2], &[1.0, f64::NAN, 3.0]).is_err());
}
