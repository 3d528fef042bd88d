//! IK + inverse dynamics of a whole trial on the 3-D lower body (18 DOF, 18 markers), the
//! exodyn side of the OpenSim comparison in docs/performance.md "Gait analysis"
//! (OpenSim's side: `opensim_ik_id.py` beside this file). The trial is the project's synthetic
//! walk (`synthetic::walk_configuration`): markers by forward kinematics, a ground reaction on
//! the right foot made consistent by the engine, both computed before timing (they are the
//! input, as OpenSim reads its .trc and GRF files). Timed: IK of every frame (warm-started
//! frame to frame, the first from a neutral pose), then velocities and accelerations by central
//! differences on the joint manifolds and RNEA with the load at each interior frame.
//! Two sizes: 151 frames at 60 Hz (the Gait2354 walk's frame count) and 1001 frames at 100 Hz
//! (10 s). Run: `cargo bench -p exodyn-kinetics --bench ik_id_trial`.

use criterion::{Criterion, criterion_group, criterion_main};
use exodyn_kinetics::configuration_rates::configuration_rates;
use exodyn_kinetics::ik::{IkOptions, MarkerIk};
use exodyn_kinetics::model_dynamics::{ExternalLoad, ModelInverseDynamics, consistent_load};
use exodyn_kinetics::presets::{lower_body_3d, lower_body_3d_markers};
use exodyn_kinetics::synthetic::walk_configuration;
use exodyn_model::{Model, Vec3};
use nalgebra::Vector3;

struct Trial {
    targets: Vec<Vec<Vector3<f64>>>,
    loads: Vec<ExternalLoad>,
    rate: f64,
}

fn make_trial(model: &Model, names: &[String], n: usize, rate: f64) -> Trial {
    let mut ik = MarkerIk::new(model, names, &vec![1.0; names.len()]).unwrap(); // ok: bench setup
    let mut id = ModelInverseDynamics::new(model);
    let foot = model.segment_id("foot_r").unwrap(); // ok: bench setup
    let (nv, h) = (model.nv(), 1e-4);
    let (mut v, mut a) = (vec![0.0; nv], vec![0.0; nv]);
    let mut targets = Vec::with_capacity(n);
    let mut loads = Vec::with_capacity(n);
    for k in 0..n {
        let t = k as f64 / rate;
        let q = |t| walk_configuration(model, t).unwrap(); // ok: bench setup
        let mut x = vec![Vector3::zeros(); names.len()];
        ik.marker_positions(model, &q(t), &mut x).unwrap(); // ok: bench setup
        targets.push(x);
        configuration_rates(model, &q(t - h), &q(t), &q(t + h), h, &mut v, &mut a).unwrap(); // ok: bench setup
        let cop = Vec3::new(1.2 * t + 0.05, 0.0, 0.09);
        loads.push(consistent_load(model, &mut id, &q(t), &v, &a, foot, cop).unwrap()); // ok: bench setup
    }
    Trial { targets, loads, rate }
}

/// IK of every frame, then rates and ID at the interior frames; returns a checksum.
fn ik_id(model: &Model, ik: &mut MarkerIk, id: &mut ModelInverseDynamics, trial: &Trial) -> f64 {
    let opts = IkOptions::default();
    let (nq, nv, n) = (model.nq(), model.nv(), trial.targets.len());
    let mut qs = vec![0.0; n * nq];
    let mut q = model.neutral_q();
    let po = model.joints()[model.joint_id("pelvis").unwrap().0].q_offset; // ok: bench setup
    q[po + 1] = 0.9; // pelvis height: a neutral standing start
    for (k, x) in trial.targets.iter().enumerate() {
        ik.solve(model, &mut q, x, &opts).unwrap(); // ok: bench
        qs[k * nq..(k + 1) * nq].copy_from_slice(&q);
    }
    let (mut v, mut a) = (vec![0.0; nv], vec![0.0; nv]);
    let mut sum = 0.0;
    let dt = 1.0 / trial.rate;
    for k in 1..n - 1 {
        let f = |j: usize| &qs[j * nq..(j + 1) * nq];
        configuration_rates(model, f(k - 1), f(k), f(k + 1), dt, &mut v, &mut a).unwrap(); // ok: bench
        let tau = id.solve(model, f(k), &v, &a, &trial.loads[k..k + 1]).unwrap(); // ok: bench
        sum += tau[6];
    }
    sum
}

fn bench(c: &mut Criterion) {
    let model = lower_body_3d().compile().unwrap(); // ok: bench setup
    let names = lower_body_3d_markers();
    let mut ik = MarkerIk::new(&model, &names, &vec![1.0; names.len()]).unwrap(); // ok: bench setup
    let mut id = ModelInverseDynamics::new(&model);
    let mut group = c.benchmark_group("ik_id_trial");
    group.sample_size(20);
    for (n, rate, name) in [(151, 60.0, "151_frames_60hz"), (1001, 100.0, "1001_frames_100hz")] {
        let trial = make_trial(&model, &names, n, rate);
        group.bench_function(name, |b| b.iter(|| ik_id(&model, &mut ik, &mut id, &trial)));
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
