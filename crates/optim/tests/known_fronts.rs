//! NSGA-II against problems with known Pareto fronts: the hypervolume (HV) of the final front of
//! 100 points must come within 1 % of the reference HV.
//!
//! Reference HV: that of the 100-point reference front, the analytic front (ZDT: Zitzler, Deb &
//! Thiele 2000; BNH: Binh & Korn 1997, front as in Deb 2001) sampled at 100 values of f₁ evenly
//! spaced over its range (as pymoo's `pareto_front()` does), keeping the non-dominated ones.
//! The HV of the continuous front, `∫₀^{r₁} (r₂ − m(a)) da` with `m(a) = min_{f₁ ≤ a} f₂`
//! (closed form for ZDT1/2, midpoint rule with 2·10⁶ cells otherwise), bounds every finite front
//! from above and is checked too. Reference points: (1.1, 1.1) for ZDT, (140, 55) for BNH.

use exodyn_optim::test_problems::{Bnh, Zdt1, Zdt2, Zdt3};
use exodyn_optim::{Nsga2Settings, Problem, hypervolume, nsga2};

fn front_hv<P: Problem>(p: &P, generations: usize, seed: u64, r: &[f64]) -> (f64, usize) {
    let s = Nsga2Settings { pop_size: 100, generations, seed, ..Default::default() };
    let pop = nsga2(p, &s).unwrap();
    let front = pop.front_objectives();
    let hv = hypervolume(&front, r).unwrap();
    eprintln!("seed {seed}, {generations} generations: {} front points, HV {hv:.6}", front.len());
    (hv, front.len())
}

/// Midpoint integral of `r2 − m(a)` over `a ∈ [0, r1]`, `m` the running minimum of `front(f1)`
/// for `f1 ∈ [0, f1_max]` (constant past `f1_max`).
/// HV of the front sampled at 100 evenly spaced f₁ in `[0, f1_max]`.
fn sampled_hv(front: impl Fn(f64) -> f64, f1_max: f64, r: [f64; 2]) -> f64 {
    let pts: Vec<Vec<f64>> =
        (0..100).map(|i| f1_max * i as f64 / 99.0).map(|a| vec![a, front(a)]).collect();
    hypervolume(&pts, &r).unwrap()
}

fn integral_hv(front: impl Fn(f64) -> f64, f1_max: f64, r: [f64; 2]) -> f64 {
    let n = 2_000_000;
    let h = r[0] / n as f64;
    let mut m = f64::INFINITY;
    let mut hv = 0.0;
    for i in 0..n {
        let a = (i as f64 + 0.5) * h;
        if a <= f1_max {
            m = m.min(front(a));
        }
        hv += (r[1] - m.min(r[1])) * h;
    }
    hv
}

const R: [f64; 2] = [1.1, 1.1];

#[test]
fn zdt1_hypervolume_within_1_percent() {
    let continuous = 0.1 + 2.0 / 3.0 + 0.11; // ∫₀¹(0.1 + √a)da + 0.1·1.1
    let reference = sampled_hv(|a| 1.0 - a.sqrt(), 1.0, R);
    let (hv, n) = front_hv(&Zdt1::new(30), 250, 1, &R);
    eprintln!(
        "reference HV {reference:.6}, continuous {continuous:.6}, ratio {:.4}",
        hv / reference
    );
    assert!(hv >= 0.99 * reference, "HV {hv} vs {reference} ({n} points)");
    assert!(hv <= continuous + 1e-12);
}

#[test]
fn zdt2_hypervolume_within_1_percent() {
    let continuous = 0.1 + 1.0 / 3.0 + 0.11;
    let reference = sampled_hv(|a| 1.0 - a * a, 1.0, R);
    let (hv, n) = front_hv(&Zdt2::new(30), 250, 2, &R);
    eprintln!(
        "reference HV {reference:.6}, continuous {continuous:.6}, ratio {:.4}",
        hv / reference
    );
    assert!(hv >= 0.99 * reference, "HV {hv} vs {reference} ({n} points)");
    assert!(hv <= continuous + 1e-12);
}

#[test]
fn zdt3_hypervolume_within_1_percent() {
    let pi = std::f64::consts::PI;
    let h = |a: f64| 1.0 - a.sqrt() - a * (10.0 * pi * a).sin();
    let continuous = integral_hv(h, 1.0, R);
    let reference = sampled_hv(h, 1.0, R);
    let (hv, n) = front_hv(&Zdt3::new(30), 250, 3, &R);
    eprintln!(
        "reference HV {reference:.6}, continuous {continuous:.6}, ratio {:.4}",
        hv / reference
    );
    assert!(hv >= 0.99 * reference, "HV {hv} vs {reference} ({n} points)");
    assert!(hv <= continuous * 1.0001);
}

#[test]
fn bnh_constrained_hypervolume_within_1_percent() {
    // front: f1 = 8t², f2 = 2(t−5)² for t ∈ [0,3]; f1 = 4s² + 36, f2 = (s−5)² + 4 for s ∈ [3,5]
    let front = |f1: f64| {
        if f1 <= 72.0 {
            let t = (f1 / 8.0).sqrt();
            2.0 * (t - 5.0).powi(2)
        } else {
            let s = ((f1 - 36.0) / 4.0).sqrt();
            (s - 5.0).powi(2) + 4.0
        }
    };
    let r = [140.0, 55.0];
    let continuous = integral_hv(front, 136.0, r);
    let reference = sampled_hv(front, 136.0, r);
    let (hv, n) = front_hv(&Bnh::default(), 200, 4, &r);
    eprintln!(
        "reference HV {reference:.6}, continuous {continuous:.6}, ratio {:.4}",
        hv / reference
    );
    assert!(hv >= 0.99 * reference, "HV {hv} vs {reference} ({n} points)");
    assert!(hv <= continuous * 1.0001);
}
