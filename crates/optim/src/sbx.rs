//! Simulated binary crossover, bounded form (Deb & Agrawal 1995; Deb 2002 NSGA-II code).
//! docs/theory/rsm-nsga2.md, Eq. (13).

use rand::RngExt;

/// Crosses genes `y1`, `y2` in `[lo, hi]` with distribution index `eta`; returns two children.
///
/// `β = 1 + 2(y₁ − lo)/(y₂ − y₁)` (and the mirrored one for the upper side),
/// `α = 2 − β^−(η+1)`, `β_q = (uα)^{1/(η+1)}` if `u ≤ 1/α`, else `(1/(2 − uα))^{1/(η+1)}`,
/// children `½[(y₁ + y₂) ∓ β_q (y₂ − y₁)]`, clamped to the bounds and swapped with probability ½.
pub fn sbx_pair<R: RngExt + ?Sized>(
    rng: &mut R,
    y1: f64,
    y2: f64,
    lo: f64,
    hi: f64,
    eta: f64,
) -> (f64, f64) {
    if (y1 - y2).abs() <= 1e-14 * (1.0 + y1.abs()) || hi <= lo {
        return (y1, y2);
    }
    let (a, b) = if y1 < y2 { (y1, y2) } else { (y2, y1) };
    let u: f64 = rng.random();
    let e = 1.0 / (eta + 1.0);
    let betaq = |beta: f64| {
        let alpha = 2.0 - beta.powf(-(eta + 1.0));
        if u <= 1.0 / alpha { (u * alpha).powf(e) } else { (1.0 / (2.0 - u * alpha)).powf(e) }
    };
    let c1 = 0.5 * ((a + b) - betaq(1.0 + 2.0 * (a - lo) / (b - a)) * (b - a));
    let c2 = 0.5 * ((a + b) + betaq(1.0 + 2.0 * (hi - b) / (b - a)) * (b - a));
    let (c1, c2) = (c1.clamp(lo, hi), c2.clamp(lo, hi));
    if rng.random::<f64>() < 0.5 { (c2, c1) } else { (c1, c2) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn children_stay_in_bounds_and_keep_the_mean_on_average() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let mut mean = 0.0;
        let n = 20000;
        for _ in 0..n {
            let (c1, c2) = sbx_pair(&mut rng, 0.4, 0.6, 0.0, 1.0, 15.0);
            assert!((0.0..=1.0).contains(&c1) && (0.0..=1.0).contains(&c2));
            mean += 0.5 * (c1 + c2);
        }
        // far from the bounds SBX is symmetric about the parents' mean (0.5)
        assert!((mean / n as f64 - 0.5).abs() < 2e-3);
    }
}
