//! Filter and spline throughput: 10 s of 100 Hz data × 100 channels (docs/performance.md,
//! "Signal processing"). Run: `cargo bench -p exodyn-signal --bench filter`.

use criterion::{Criterion, criterion_group, criterion_main};
use exodyn_signal::opensim_iir::opensim_lowpass_iir;
use exodyn_signal::{SmoothingSpline, ZeroLag};
use rand::RngExt;
use rand::SeedableRng;
use std::hint::black_box;

const RATE: f64 = 100.0;
const SAMPLES: usize = 1000;
const CHANNELS: usize = 100;

fn channels() -> Vec<Vec<f64>> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    (0..CHANNELS)
        .map(|c| {
            (0..SAMPLES)
                .map(|i| {
                    let t = i as f64 / RATE;
                    (2.0 * std::f64::consts::PI * (0.5 + 0.01 * c as f64) * t).sin()
                        + 0.05 * rng.random::<f64>()
                })
                .collect()
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let data = channels();
    let mut out = vec![0.0; SAMPLES];
    let mut f = ZeroLag::lowpass(4, 6.0, RATE).unwrap();
    c.bench_function("zero_lag_4th_6hz_100ch_x_1000", |b| {
        b.iter(|| {
            for ch in &data {
                f.filter(black_box(ch), &mut out).unwrap();
            }
            black_box(out[0])
        })
    });
    let mut scratch = Vec::new();
    c.bench_function("opensim_iir_6hz_100ch_x_1000", |b| {
        b.iter(|| {
            for ch in &data {
                opensim_lowpass_iir(black_box(ch), 1.0 / RATE, 6.0, &mut out, &mut scratch)
                    .unwrap();
            }
            black_box(out[0])
        })
    });
    let t: Vec<f64> = (0..SAMPLES).map(|i| i as f64 / RATE).collect();
    c.bench_function("quintic_interpolate_and_derivs_1ch_x_1000", |b| {
        b.iter(|| {
            let s = SmoothingSpline::interpolate(&t, black_box(&data[0]), 3).unwrap();
            let mut acc = 0.0;
            for &ti in &t {
                acc += s.eval_derivatives(ti)[2];
            }
            black_box(acc)
        })
    });
    c.bench_function("cubic_gcv_fit_1ch_x_1000", |b| {
        b.iter(|| {
            black_box(
                SmoothingSpline::fit_gcv(&t, black_box(&data[0]), 2).unwrap().smoothing_parameter(),
            )
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
