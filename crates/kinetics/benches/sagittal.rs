//! The sagittal leg model (angles, Newton–Euler moments, powers) on 1000 frames (10 s at
//! 100 Hz) of a synthetic walking-like leg motion, and the 3-D segment-wise recursion on one
//! frame. Run: `cargo bench -p exodyn-kinetics --bench sagittal`.

use criterion::{Criterion, criterion_group, criterion_main};
use exodyn_kinetics::newton_euler::{JointLoad, SegmentState, Wrench, solve_chain};
use exodyn_kinetics::sagittal::{LegPoints, PlanarSegment, Plane, sagittal_leg};
use nalgebra::{Matrix3, Vector3};

fn bench(c: &mut Criterion) {
    let n = 1000;
    let rate = 100.0;
    let w = std::f64::consts::TAU / 1.1;
    let t = |f: usize| f as f64 / rate;
    let hip: Vec<[f64; 3]> =
        (0..n).map(|f| [1.2 * t(f), 0.9 + 0.02 * (2.0 * w * t(f)).sin(), 0.1]).collect();
    let thigh = |f: usize| 0.35 * (w * t(f)).sin();
    let shank = |f: usize| thigh(f) - 0.6 * (0.5 + 0.5 * (w * t(f) + 1.0).sin());
    let knee: Vec<[f64; 3]> = (0..n)
        .map(|f| [hip[f][0] + 0.42 * thigh(f).sin(), hip[f][1] - 0.42 * thigh(f).cos(), 0.1])
        .collect();
    let ankle: Vec<[f64; 3]> = (0..n)
        .map(|f| [knee[f][0] + 0.41 * shank(f).sin(), knee[f][1] - 0.41 * shank(f).cos(), 0.1])
        .collect();
    let heel: Vec<[f64; 3]> = ankle.iter().map(|a| [a[0] - 0.05, a[1] - 0.06, 0.1]).collect();
    let toe: Vec<[f64; 3]> = ankle.iter().map(|a| [a[0] + 0.15, a[1] - 0.06, 0.1]).collect();
    let asis: Vec<[f64; 3]> = hip.iter().map(|h| [h[0] + 0.1, h[1] + 0.1, 0.0]).collect();
    let sacrum: Vec<[f64; 3]> = hip.iter().map(|h| [h[0] - 0.08, h[1] + 0.12, 0.0]).collect();
    let pts = LegPoints {
        hip: &hip,
        knee: &knee,
        ankle: &ankle,
        heel: &heel,
        toe: &toe,
        asis: &asis,
        sacrum: &sacrum,
    };
    let plane = Plane { direction: [1.0, 0.0, 0.0], vertical: 1 };
    let seg = |m: f64, i: f64| PlanarSegment { mass: m, com_fraction: 0.45, inertia: i };
    let segs = [seg(1.0, 0.004), seg(3.2, 0.05), seg(7.0, 0.12)];
    let grf: Vec<Option<Wrench>> = (0..n)
        .map(|f| {
            Some(Wrench {
                force: Vector3::new(20.0, 700.0 * (w * t(f)).sin().max(0.0), 0.0),
                moment: Vector3::zeros(),
                point: Vector3::new(toe[f][0], 0.0, 0.1),
            })
        })
        .collect();
    c.bench_function("kinetics/sagittal_leg_1000_frames", |b| {
        b.iter(|| sagittal_leg(&pts, &plane, segs, &grf, rate, [0.0, -9.81, 0.0]).unwrap())
    });
    let s = SegmentState {
        mass: 3.0,
        inertia: Matrix3::from_diagonal(&Vector3::new(0.05, 0.01, 0.05)),
        com: Vector3::new(0.0, 0.3, 0.1),
        com_acceleration: Vector3::new(1.0, 2.0, 0.1),
        angular_velocity: Vector3::new(0.1, 0.2, 3.0),
        angular_acceleration: Vector3::new(1.0, 2.0, 30.0),
        joint: Vector3::new(0.0, 0.5, 0.1),
    };
    let chain = [s; 4];
    let mut out = [JointLoad::default(); 4];
    let start = Wrench { force: Vector3::new(10.0, 700.0, 5.0), ..Default::default() };
    c.bench_function("kinetics/solve_chain_4_segments", |b| {
        b.iter(|| {
            solve_chain(
                std::hint::black_box(&chain),
                &start,
                &Vector3::new(0.0, -9.81, 0.0),
                &mut out,
            )
            .unwrap()
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
