//! Criterion benchmarks of the joint reactions (`joint_reactions`, world axes) against plain
//! `rnea_general` on the same states (docs/performance.md, "Joint reactions").
//!
//! Run: `cargo bench -p exodyn-dynamics --bench reactions`

use criterion::{Criterion, criterion_group, criterion_main};
use exodyn_dynamics::{ReactionFrame, Workspace, joint_reactions, rnea_general};
use exodyn_model::samples;
use std::hint::black_box;

/// Deterministic pseudo-random states (SplitMix64), as in `benches/dynamics.rs`.
fn states(model: &exodyn_model::Model, n: usize) -> Vec<(Vec<f64>, Vec<f64>, Vec<f64>)> {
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

fn bench(c: &mut Criterion) {
    for name in ["balance_leg5", "lower_body_3d", "spatial21"] {
        let Some(model) = samples::by_name(name) else { continue };
        let mut ws = Workspace::new(&model);
        let xs = states(&model, 64);
        let mut k = 0usize;
        c.bench_function(&format!("rnea_general/{name}"), |b| {
            b.iter(|| {
                k = (k + 1) % xs.len();
                let (q, v, a) = &xs[k];
                black_box(rnea_general(&model, &mut ws, q, v, a, None).map(|t| t[0]).ok())
            })
        });
        c.bench_function(&format!("joint_reactions_world/{name}"), |b| {
            b.iter(|| {
                k = (k + 1) % xs.len();
                let (q, v, a) = &xs[k];
                black_box(
                    joint_reactions(&model, &mut ws, q, v, a, None, ReactionFrame::World)
                        .map(|f| f[0].lin.x)
                        .ok(),
                )
            })
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
