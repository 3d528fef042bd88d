//! Positions + velocities + accelerations + loads of the seed 003 leg at 3600 crank positions
//! (target: under 5 ms). Run: `cargo bench -p exodyn-linkage --bench leg`.

use criterion::{Criterion, criterion_group, criterion_main};
use exodyn_linkage::Analysis;
use exodyn_linkage::mechanism::SolverChoice;
use exodyn_linkage::presets::{LegGeometry, LegMasses, seed003_leg};
use std::hint::black_box;

fn turn(an: &mut Analysis, n: usize) -> f64 {
    let mut acc = 0.0;
    for k in 0..n {
        let phi = std::f64::consts::TAU * k as f64 / n as f64;
        an.solve_all(phi).expect("the leg assembles over the whole turn"); // ok: bench
        acc += an.drive_torque();
    }
    acc
}

fn leg(c: &mut Criterion) {
    let spec = seed003_leg(&LegGeometry::seed003(), LegMasses::default()).expect("preset"); // ok: bench
    let mech = spec.build().expect("preset builds"); // ok: bench
    let mut an = Analysis::new(&mech).expect("plan"); // ok: bench
    c.bench_function("seed003_leg_3600_positions_velocities_accelerations_loads", |b| {
        b.iter(|| black_box(turn(&mut an, 3600)))
    });
    let mut newton = spec.clone();
    newton.solver = SolverChoice::Newton;
    let mech_n = newton.build().expect("preset builds"); // ok: bench
    let mut an_n = Analysis::new(&mech_n).expect("plan"); // ok: bench
    c.bench_function("seed003_leg_3600_newton_loop_closure_all", |b| {
        b.iter(|| black_box(turn(&mut an_n, 3600)))
    });
}

criterion_group!(benches, leg);
criterion_main!(benches);
