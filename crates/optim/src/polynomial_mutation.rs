//! Polynomial mutation, the bounded form of Deb's NSGA-II code (Deb & Goyal 1996).
//! docs/theory/rsm-nsga2.md, Eq. (14).

use rand::RngExt;

/// Mutates gene `y` in `[lo, hi]` with distribution index `eta`:
/// `δ₁ = (y − lo)/(hi − lo)`, `δ₂ = (hi − y)/(hi − lo)`; for `u < ½`,
/// `δ_q = [2u + (1 − 2u)(1 − δ₁)^{η+1}]^{1/(η+1)} − 1`, else
/// `δ_q = 1 − [2(1 − u) + 2(u − ½)(1 − δ₂)^{η+1}]^{1/(η+1)}`; `y' = y + δ_q (hi − lo)`, clamped.
pub fn polynomial_mutation<R: RngExt + ?Sized>(
    rng: &mut R,
    y: f64,
    lo: f64,
    hi: f64,
    eta: f64,
) -> f64 {
    if hi <= lo {
        return y;
    }
    let span = hi - lo;
    let (d1, d2) = ((y - lo) / span, (hi - y) / span);
    let u: f64 = rng.random();
    let p = 1.0 / (eta + 1.0);
    let dq = if u < 0.5 {
        let val = 2.0 * u + (1.0 - 2.0 * u) * (1.0 - d1).powf(eta + 1.0);
        val.powf(p) - 1.0
    } else {
        let val = 2.0 * (1.0 - u) + 2.0 * (u - 0.5) * (1.0 - d2).powf(eta + 1.0);
        1.0 - val.powf(p)
    };
    (y + dq * span).clamp(lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn mutants_stay_in_bounds_and_reach_both_sides() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2);
        let (mut below, mut above) = (0, 0);
        for _ in 0..10000 {
            let m = polynomial_mutation(&mut rng, 0.1, 0.0, 1.0, 20.0);
            assert!((0.0..=1.0).contains(&m));
            if m < 0.1 {
                below += 1
            } else if m > 0.1 {
                above += 1
            }
        }
        // the distribution is symmetric in u: about half go down, half up
        assert!((below as f64 / 10000.0 - 0.5).abs() < 0.03, "{below} {above}");
    }
}
