//! Benchmarks of the device analyses (docs/performance.md, "Device analysis").
//! Run: `cargo bench -p exodyn-device --bench device`.

use criterion::{Criterion, criterion_group, criterion_main};
use exodyn_device::actuator::requirements;
use exodyn_device::prosthesis::{KneeActuatorGeometry, plan};
use exodyn_device::uncertainty::uncertainty_bands;
use exodyn_model::{SegmentId, samples};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    // Eq. 8 bands: 101 frames (a gait cycle at 1 %) of the 6-DOF seven-segment swing chain
    let model = samples::seven_segment_swing();
    let (nq, nv, frames) = (model.nq(), model.nv(), 101);
    let (mut q, mut v, mut a) =
        (vec![0.0; frames * nq], vec![0.0; frames * nv], vec![0.0; frames * nv]);
    for f in 0..frames {
        let t = f as f64 / 100.0;
        for i in 0..nv {
            let w = 2.0 * std::f64::consts::PI;
            q[f * nq + i] = 0.2 + 0.3 * (w * t + i as f64).sin();
            v[f * nv + i] = 0.3 * w * (w * t + i as f64).cos();
            a[f * nv + i] = -0.3 * w * w * (w * t + i as f64).sin();
        }
    }
    let segs: Vec<SegmentId> = (0..model.n_segments()).map(SegmentId).collect();
    c.bench_function("uncertainty_bands_101_frames_seven_segment_swing", |b| {
        b.iter(|| uncertainty_bands(black_box(&model), &q, &v, &a, &segs))
    });
    // actuator requirements and knee actuator plan over 1001 samples
    let n = 1001;
    let t: Vec<f64> = (0..n).map(|i| i as f64 / 1000.0).collect();
    let th: Vec<f64> = t.iter().map(|t| 0.6 - 0.5 * (std::f64::consts::TAU * t).cos()).collect();
    let m: Vec<f64> = t.iter().map(|t| 40.0 * (std::f64::consts::TAU * t).sin()).collect();
    c.bench_function("actuator_requirements_1001_samples", |b| {
        b.iter(|| requirements(black_box(&t), &th, &m, None, 1.3))
    });
    let g = KneeActuatorGeometry { thigh_point: [-0.04, 0.05], shank_point: [-0.03, -0.06] };
    c.bench_function("prosthesis_plan_1001_samples", |b| {
        b.iter(|| plan(black_box(&g), &t, &th, &m, 0.053, 1e-3))
    });
    // attachment search: a 10^4-geometry grid (10 per coordinate) on a 101-point cycle, then
    // the compass refinement from the best 8 (docs/performance.md: target < 50 ms)
    use exodyn_device::attachment_search::{Motion, PointBox, SearchOptions, search};
    let t: Vec<f64> = (0..=100).map(|i| i as f64 / 100.0 * 1.1).collect();
    let w = std::f64::consts::TAU / 1.1;
    let th: Vec<f64> = t.iter().map(|t| 0.6 - 0.5 * (w * t).cos()).collect();
    let m: Vec<f64> = t.iter().map(|t| 40.0 * (w * t).sin() + 15.0 * (2.0 * w * t).sin()).collect();
    let motion = Motion::new(&t, &th, &m).expect("valid cycle");
    let tb = PointBox { x: (-0.04, -0.01), y: (0.02, 0.05) };
    let sb = PointBox { x: (-0.04, -0.01), y: (-0.07, -0.04) };
    let options = SearchOptions { stroke_m: 0.035, ..SearchOptions::default() };
    c.bench_function("attachment_search_1e4_geometries_101_points", |b| {
        b.iter(|| search(black_box(&motion), &tb, &sb, &options))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
