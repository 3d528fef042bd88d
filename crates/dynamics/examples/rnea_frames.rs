//! RNEA over 10 000 frames of `sample:planar7` in one loop, timed as
//! `bindings/python/bench/overhead.py` times `model.rnea` (minimum and median of 200 runs), so
//! the two can be run back to back on a loaded machine (docs/performance.md, "Python module").
//!
//! Run: `cargo run --release -p exodyn-dynamics --example rnea_frames`

use exodyn_dynamics::{Workspace, rnea};
use exodyn_model::samples;
use std::hint::black_box;
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let model = samples::spec_by_name("planar7").ok_or("no sample planar7")?.compile()?;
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
    let mut times = Vec::with_capacity(200);
    for _ in 0..200 {
        let t0 = Instant::now();
        let mut ws = Workspace::new(&model);
        for f in 0..n {
            let tau = rnea(
                &model,
                &mut ws,
                &q[f * nq..(f + 1) * nq],
                &v[f * nv..(f + 1) * nv],
                &a[f * nv..(f + 1) * nv],
                None,
            )?;
            out[f * nv..(f + 1) * nv].copy_from_slice(tau);
        }
        black_box(&out);
        times.push(t0.elapsed().as_secs_f64());
    }
    times.sort_by(f64::total_cmp);
    println!(
        "Rust loop, rnea, planar7, 10 000 frames: min {:.3} ms, median {:.3} ms wall, {:.0} ns/frame",
        1e3 * times[0],
        1e3 * times[times.len() / 2],
        1e9 * times[0] / n as f64
    );
    Ok(())
}
