//! Speed of the rigid-body algorithms on the sample models (`exodyn bench`, like MuJoCo's
//! `testspeed`): RNEA, CRBA and ABA timed over deterministic pseudo-random states, the median
//! batch reported.

use std::hint::black_box;
use std::time::Instant;

use exodyn_dynamics::{Workspace, aba, crba, rnea};
use exodyn_model::{Model, samples};

use crate::UsageError;

/// One timing.
#[derive(Debug, Clone, serde::Serialize)]
pub struct BenchRow {
    /// The sample model.
    pub model: String,
    /// `rnea`, `crba` or `aba`.
    pub algorithm: &'static str,
    /// Its degrees of freedom.
    pub dofs: usize,
    /// Median time per call [ns], to 0.1 ns.
    pub ns_per_call: f64,
}

/// Deterministic pseudo-random states (SplitMix64), as the criterion benchmarks use.
fn states(model: &Model, n: usize) -> Vec<(Vec<f64>, Vec<f64>, Vec<f64>)> {
    let mut s = 0x1234_5678u64;
    let mut next = move || {
        s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = s;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    (0..n)
        .map(|_| {
            let mut q: Vec<f64> = (0..model.nq()).map(|_| 3.0 * next()).collect();
            model.normalize_q(&mut q);
            let v = (0..model.nv()).map(|_| next()).collect();
            let a = (0..model.nv()).map(|_| next()).collect();
            (q, v, a)
        })
        .collect()
}

/// Median ns per call of `f` over `batches` batches of `calls` calls, after a warm-up batch.
fn time(batches: usize, calls: usize, mut f: impl FnMut(usize)) -> f64 {
    for k in 0..calls {
        f(k);
    }
    let mut per_call: Vec<f64> = (0..batches.max(1))
        .map(|_| {
            let t0 = Instant::now();
            for k in 0..calls.max(1) {
                f(k);
            }
            t0.elapsed().as_nanos() as f64 / calls.max(1) as f64
        })
        .collect();
    per_call.sort_by(f64::total_cmp);
    per_call[per_call.len() / 2]
}

/// Times RNEA, CRBA and ABA on each sample model of `names` (all samples when empty):
/// `batches` timed batches of `calls` calls after a warm-up batch, single thread. Three rows
/// per model, in that order.
pub fn bench(names: &[String], batches: usize, calls: usize) -> anyhow::Result<Vec<BenchRow>> {
    let names: Vec<String> = if names.is_empty() {
        samples::NAMES.iter().map(|s| s.to_string()).collect()
    } else {
        names.to_vec()
    };
    let mut rows = Vec::new();
    for name in &names {
        let model = samples::by_name(name).ok_or_else(|| {
            UsageError(format!(
                "unknown sample model `{name}` (known: {})",
                samples::NAMES.join(", ")
            ))
        })?;
        let mut ws = Workspace::new(&model);
        let xs = states(&model, 64);
        let pick = |k: usize| &xs[k % xs.len()];
        let t_rnea = time(batches, calls, |k| {
            let (q, v, a) = pick(k);
            black_box(rnea(&model, &mut ws, q, v, a, None).map(|t| t[0]).ok());
        });
        let t_crba = time(batches, calls, |k| {
            black_box(crba(&model, &mut ws, &pick(k).0).map(|m| m[(0, 0)]).ok());
        });
        let t_aba = time(batches, calls, |k| {
            let (q, v, a) = pick(k);
            black_box(aba(&model, &mut ws, q, v, a, None).map(|t| t[0]).ok());
        });
        for (alg, t) in [("rnea", t_rnea), ("crba", t_crba), ("aba", t_aba)] {
            rows.push(BenchRow {
                model: name.clone(),
                algorithm: alg,
                dofs: model.nv(),
                ns_per_call: (t * 10.0).round() / 10.0,
            });
        }
    }
    Ok(rows)
}
