//! Scatter partition by fuzzy c-means (Bezdek 1981), as MATLAB's genfis3: one rule per
//! cluster of the joint input–output data, Gaussian-like MFs from the fuzzy spread
//! (docs/theory/anfis.md Eq. 18). Seeded: the initial partition matrix comes from ChaCha8.
//!
//! Minimises J = Σᵢ Σₖ uᵢₖᵐ ‖zᵢ − vₖ‖² (m = 2) on data scaled to [0, 1] per column by
//! alternating vₖ = Σᵢ uᵢₖᵐ zᵢ / Σᵢ uᵢₖᵐ and uᵢₖ = 1 / Σₗ (‖zᵢ − vₖ‖/‖zᵢ − vₗ‖)^(2/(m−1)).

use super::data::Dataset;
use super::error::AnfisError;
use super::membership::{MembershipFunction, MfKind};
use super::model::{Anfis, InputVariable, Rule};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Fuzzy c-means with `clusters` clusters; returns a model with one rule per cluster whose
/// MF on input j is centred at the cluster centre with width
/// σⱼₖ = √(Σᵢ uᵢₖ² (xᵢⱼ − vₖⱼ)² / Σᵢ uᵢₖ²) (floored at 1 % of the range).
pub fn genfis3(
    data: &Dataset,
    clusters: usize,
    kind: MfKind,
    seed: u64,
) -> Result<Anfis, AnfisError> {
    data.check_no_constant_column()?;
    let n = data.n_inputs();
    let d = n + 1;
    let p = data.n_samples();
    if clusters < 1 || clusters > p || clusters > 64 {
        return Err(AnfisError::Setting {
            name: "clusters",
            value: clusters.to_string(),
            hint: "between 1 and the number of samples (at most 64)",
        });
    }
    let mut lo = vec![f64::INFINITY; d];
    let mut hi = vec![f64::NEG_INFINITY; d];
    for (x, y) in data.rows() {
        for (k, v) in x.iter().chain(std::iter::once(&y)).enumerate() {
            if let (Some(l), Some(h)) = (lo.get_mut(k), hi.get_mut(k)) {
                *l = l.min(*v);
                *h = h.max(*v);
            }
        }
    }
    let span: Vec<f64> = lo.iter().zip(&hi).map(|(l, h)| if h > l { h - l } else { 1.0 }).collect();
    let mut z = Vec::with_capacity(p * d);
    for (x, y) in data.rows() {
        for (k, v) in x.iter().chain(std::iter::once(&y)).enumerate() {
            z.push((v - lo[k]) / span[k]); // ok: k < d
        }
    }
    let c = clusters;
    // random initial partition, rows summing to 1
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut u = vec![0.0; p * c];
    for row in u.chunks_exact_mut(c) {
        let mut s = 0.0;
        for v in row.iter_mut() {
            *v = rng.random_range(0.0..1.0) + 1e-12;
            s += *v;
        }
        row.iter_mut().for_each(|v| *v /= s);
    }
    let mut v = vec![0.0; c * d];
    let mut last_j = f64::INFINITY;
    for _ in 0..200 {
        // centres
        v.fill(0.0);
        let mut wsum = vec![0.0; c];
        for i in 0..p {
            for k in 0..c {
                let w = u[i * c + k] * u[i * c + k]; // ok: i < p, k < c
                wsum[k] += w; // ok: k < c
                for q in 0..d {
                    v[k * d + q] += w * z[i * d + q]; // ok: bounds by construction
                }
            }
        }
        for k in 0..c {
            for q in 0..d {
                v[k * d + q] /= wsum[k].max(f64::MIN_POSITIVE); // ok: bounds by construction
            }
        }
        // memberships and objective
        let mut obj = 0.0;
        for i in 0..p {
            let zi = &z[i * d..i * d + d]; // ok: i < p
            let mut d2 = [0.0f64; 64];
            let mut exact = None;
            for k in 0..c.min(64) {
                let vk = &v[k * d..k * d + d]; // ok: k < c
                let s: f64 = zi.iter().zip(vk).map(|(a, b)| (a - b) * (a - b)).sum();
                d2[k] = s; // ok: k < 64
                if s == 0.0 {
                    exact = Some(k);
                }
                obj += u[i * c + k].powi(2) * s; // ok: bounds by construction
            }
            for k in 0..c.min(64) {
                u[i * c + k] = match exact {
                    Some(e) => f64::from(u8::from(e == k)),
                    // m = 2: uᵢₖ = 1 / Σₗ d²ᵢₖ/d²ᵢₗ
                    None => 1.0 / (0..c.min(64)).map(|l| d2[k] / d2[l]).sum::<f64>(), // ok
                };
            }
        }
        if (last_j - obj).abs() <= 1e-9 * obj.max(1e-300) {
            break;
        }
        last_j = obj;
    }
    let mut inputs = Vec::with_capacity(n);
    for j in 0..n {
        let mut mfs = Vec::with_capacity(c);
        for k in 0..c {
            let centre = lo[j] + span[j] * v[k * d + j]; // ok: j < n < d, k < c
            let (mut num, mut den) = (0.0, 0.0);
            for (i, (x, _)) in data.rows().enumerate() {
                let w = u[i * c + k].powi(2); // ok: i < p, k < c
                num += w * (x[j] - centre).powi(2); // ok: j < n
                den += w;
            }
            let sigma = (num / den.max(f64::MIN_POSITIVE)).sqrt().max(0.01 * span[j]); // ok
            let hw = sigma * (2.0 * std::f64::consts::LN_2).sqrt();
            mfs.push(MembershipFunction::with_half_width(kind, centre, hw));
        }
        inputs.push(InputVariable {
            name: data.input_names().get(j).cloned().unwrap_or_default(),
            range: [lo[j], hi[j]], // ok: j < d
            mfs,
        });
    }
    let rules =
        (0..c).map(|k| Rule { antecedent: vec![k; n], consequent: vec![0.0; n + 1] }).collect();
    Anfis::new(inputs, data.output_name().to_string(), rules)
}
