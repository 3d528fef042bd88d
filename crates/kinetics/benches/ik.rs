//! Marker IK per frame on the 3-D lower body (18 DOF, 18 markers), warm-started from the
//! previous frame of a synthetic walk at 100 Hz (the usual case in a trial), and from a
//! neutral pose (the first frame). Run: `cargo bench -p exodyn-kinetics --bench ik`.

use criterion::{Criterion, criterion_group, criterion_main};
use exodyn_kinetics::cardan::{Sequence, compose};
use exodyn_kinetics::ik::{IkOptions, MarkerIk};
use exodyn_kinetics::presets::{lower_body_3d, lower_body_3d_markers};
use exodyn_model::Rot3;
use nalgebra::Vector3;

fn bench(c: &mut Criterion) {
    let model = lower_body_3d().compile().unwrap(); // ok: bench setup
    let names = lower_body_3d_markers();
    let mut ik = MarkerIk::new(&model, &names, &vec![1.0; names.len()]).unwrap(); // ok: bench setup
    let off = |name: &str| model.joints()[model.joint_id(name).unwrap().0].q_offset;
    let pose = |t: f64| {
        let mut q = model.neutral_q();
        let o = off("pelvis");
        q[o..o + 3].copy_from_slice(&[1.2 * t, 0.95, 0.0]);
        let h = off("hip_r");
        q[h..h + 4].copy_from_slice(
            &Rot3::from_matrix_unchecked(compose(
                Sequence::ZXY,
                [0.3 * (6.0 * t).sin(), 0.05, 0.1],
            ))
            .to_quaternion(),
        );
        q[off("knee_r")] = 0.6 + 0.5 * (6.0 * t).cos();
        q
    };
    let mut targets = vec![Vector3::zeros(); names.len()];
    ik.marker_positions(&model, &pose(0.01), &mut targets).unwrap(); // ok: bench setup
    let previous = pose(0.0);
    let opts = IkOptions::default();
    c.bench_function("ik/lower_body_3d_frame_warm_start", |b| {
        b.iter(|| {
            let mut q = previous.clone();
            ik.solve(&model, &mut q, &targets, &opts).unwrap()
        })
    });
    let mut neutral = model.neutral_q();
    neutral[off("pelvis") + 1] = 0.9;
    c.bench_function("ik/lower_body_3d_frame_from_neutral", |b| {
        b.iter(|| {
            let mut q = neutral.clone();
            ik.solve(&model, &mut q, &targets, &opts).unwrap()
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
