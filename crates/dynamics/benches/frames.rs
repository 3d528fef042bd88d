//! RNEA over 10 000 frames of `sample:planar7` in one loop (one workspace, states in flat
//! row-major buffers as numpy passes them): the Rust side of the Python module's overhead
//! figure (docs/performance.md, "Python module").
//!
//! Run: `cargo bench -p exodyn-dynamics --bench frames`

use criterion::{Criterion, criterion_group, criterion_main};
use exodyn_dynamics::{Workspace, rnea};
use exodyn_model::samples;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let model = samples::spec_by_name("planar7").unwrap().compile().unwrap(); // ok: bench setup
    let (nq, nv, n) = (model.nq(), model.nv(), 10_000);
    let mut s = 7u64;
    let mut next = move || {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    let q: Vec<f64> = (0..n * nq).map(|_| next()).collect();
    let v: Vec<f64> = (0..n * nv).map(|_| 2.0 * next()).collect();
    let a: Vec<f64> = (0..n * nv).map(|_| 5.0 * next()).collect();
    let mut out = vec![0.0; n * nv];
    c.bench_function("rnea/planar7_10000_frames_loop", |b| {
        b.iter(|| {
            let mut ws = Workspace::new(&model);
            for f in 0..n {
                let tau = rnea(
                    &model,
                    &mut ws,
                    &q[f * nq..(f + 1) * nq],
                    &v[f * nv..(f + 1) * nv],
                    &a[f * nv..(f + 1) * nv],
                    None,
                )
                .unwrap();
                out[f * nv..(f + 1) * nv].copy_from_slice(tau);
            }
            black_box(&out);
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
