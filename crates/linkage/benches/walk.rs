//! 10 s of level walking of the seed 003 leg pair (floating upright frame, servo-driven crank
//! at 3.7 rad/s, Hunt–Crossley contact at M; no mannequin), output every 5 ms with joint loads
//! (target: under 1 s on one core). Run: `cargo bench -p exodyn-linkage --bench walk`.

use criterion::{Criterion, criterion_group, criterion_main};
use exodyn_linkage::ode::Tolerance;
use exodyn_linkage::presets::{LegGeometry, LegMasses, seed003_leg, seed003_walk};
use exodyn_linkage::walker::{LegLoads, Walker};
use std::hint::black_box;

fn walk(c: &mut Criterion) {
    let spec = seed003_leg(&LegGeometry::seed003(), LegMasses::default()).expect("preset"); // ok: bench
    let mech = spec.build().expect("preset builds"); // ok: bench
    let ws = seed003_walk(&mech, 2, 3.7).expect("walker"); // ok: bench
    let tol = Tolerance { rtol: 1e-6, atol: 1e-8, max_step: 0.005, min_step: 1e-11 };
    let mut g = c.benchmark_group("walk");
    g.sample_size(10);
    g.bench_function("seed003_level_10s", |b| {
        b.iter(|| {
            let mut w = Walker::new(&mech, ws.clone(), 0.0).expect("walker"); // ok: bench
            let weight = w.total_mass() * 9.80665;
            let mut y = w.initial_state(0.0, 0.0, weight / 2.0);
            let n = w.n_dof();
            y[n + 3] = 3.7;
            let mut loads = vec![LegLoads::default(); 2];
            let mut acc = 0.0;
            w.simulate(&mut y, 10.0, 0.005, &tol, |w, _, y| {
                w.leg_loads(y, &mut loads);
                acc += loads[0].reactions[6].norm();
            })
            .expect("walks"); // ok: bench
            black_box(acc)
        })
    });
    g.finish();
}

criterion_group!(benches, walk);
criterion_main!(benches);
