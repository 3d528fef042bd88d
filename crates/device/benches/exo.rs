//! Benchmarks of seed 000's study (docs/performance.md, "Exoskeleton study").
//! Run: `cargo bench -p exodyn-device --bench exo`.
//!
//! - Monte Carlo of 100 000 parameter samples over a 101-point cycle (8 parameters: foot,
//!   shank, thigh, HAT mass and inertia, sides tied), target < 2 s on 2 cores;
//! - Eq. 8 first-order bands over the same cycle (exact sensitivities by constrained inverse
//!   dynamics of every frame under its phase), target < 5 ms;
//! - the whole study (`run_study`: states, phases, torques, validation, bands, factors) on a
//!   10-s trial at 100 Hz with given events and least norm, target < 100 ms.

use criterion::{Criterion, criterion_group, criterion_main};
use exodyn_device::exo::study::first_order_bands;
use exodyn_device::exo::synthetic::synthetic_walk;
use exodyn_device::exo::torques::{trial_torques, uncertain_parameters};
use exodyn_device::exo::*;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    // one 1-s cycle at 100 Hz: 101 points
    let (table, events) = synthetic_walk(1, 1.0, 100.0);
    let ev = EventSource::Given { events, source: "synthetic".into() };
    let opts = StudyOptions { least_norm: true, legs_only: false, ..Default::default() };
    let r = run_study(&table, "synthetic", &ev, None, &opts).unwrap();
    assert_eq!(r.states.n_frames(), 101);
    assert_eq!(r.parameter_names.len(), 8);
    let mut g = c.benchmark_group("exo");
    g.sample_size(10);
    g.bench_function("monte_carlo_100k_samples_101_points_8_params", |b| {
        b.iter(|| monte_carlo_sd(black_box(&r.bands), 0.3, 100_000, 1))
    });
    let params = ExoParameters::scaled(70.0, 1.77);
    let mut solver = PhaseSolver::new(&params).unwrap();
    let up = uncertain_parameters(&solver.model, &params, false, true);
    let nominal =
        trial_torques(&mut solver, &r.states, &r.phases, Indeterminacy::LeastNorm).unwrap();
    g.sample_size(50);
    g.bench_function("first_order_bands_101_points_8_params", |b| {
        b.iter(|| {
            first_order_bands(
                &mut solver,
                black_box(&r.states),
                &r.phases,
                Indeterminacy::LeastNorm,
                &up,
                nominal.clone(),
            )
            .unwrap()
        })
    });
    let (table10, events10) = synthetic_walk(9, 1.1, 100.0);
    let ev10 = EventSource::Given { events: events10, source: "synthetic".into() };
    let opts10 = StudyOptions { least_norm: true, ..Default::default() };
    g.sample_size(10);
    g.bench_function("run_study_10s_trial_100hz", |b| {
        b.iter(|| run_study(black_box(&table10), "synthetic", &ev10, None, &opts10).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
