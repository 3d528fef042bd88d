//! `exodyn id` work end to end on OpenSim's gait2354 example (read the .osim, the IK .mot, the
//! ExternalLoads XML and its GRF .mot, run the OpenSim-compatible pipeline on 0.4–1.6 s), to
//! compare with OpenSim's InverseDynamicsTool on the same files (docs/performance.md).
//!
//! Run: `cargo bench -p exodyn-kinetics --bench opensim_id` (needs the shared data).

use criterion::{Criterion, criterion_group, criterion_main};
use exodyn_kinetics::coordinate_id::{
    CoordinateIdSettings, DerivativeMode, LoadData, coordinate_inverse_dynamics,
};
use exodyn_kinetics::external_loads::ExternalLoadsSpec;
use exodyn_mocap::read_sto;
use std::hint::black_box;
use std::path::Path;

fn run_id(dir: &Path, mode: DerivativeMode) -> usize {
    let m = exodyn_model::osim::read(dir.join("OutputReference/subject01_simbody.osim")).unwrap();
    let model = m.spec.compile().unwrap();
    let coords = read_sto(&dir.join("OutputReference/subject01_walk1_ik.mot")).unwrap();
    let loads = ExternalLoadsSpec::read(&dir.join("subject01_walk1_grf.xml")).unwrap();
    let table = read_sto(loads.datafile.as_deref().unwrap()).unwrap();
    let bound = loads.bind(&table).unwrap();
    let settings = CoordinateIdSettings {
        lowpass_hz: Some(6.0),
        start: Some(0.4),
        end: Some(1.6),
        mode,
        loads_lowpass_hz: None,
    };
    let r = coordinate_inverse_dynamics(
        &m,
        &model,
        &coords,
        Some(LoadData { forces: &bound, table: &table }),
        &settings,
    )
    .unwrap();
    r.values.len()
}

fn bench(c: &mut Criterion) {
    let Some(dir) = exodyn_testdata::require("opensim-gait2354") else {
        eprintln!("shared data missing: benchmark skipped");
        return;
    };
    let mut g = c.benchmark_group("opensim_id_gait2354");
    g.sample_size(30);
    g.bench_function("end_to_end_opensim_compat", |b| {
        b.iter(|| black_box(run_id(&dir, DerivativeMode::OpenSimCompat)))
    });
    g.bench_function("end_to_end_default", |b| {
        b.iter(|| black_box(run_id(&dir, DerivativeMode::Exodyn)))
    });
    g.finish();
    // the text-reading parts, to see where the end-to-end time goes
    let mut g = c.benchmark_group("opensim_id_gait2354_parts");
    g.sample_size(30);
    let osim = dir.join("OutputReference/subject01_simbody.osim");
    g.bench_function("read_osim", |b| {
        b.iter(|| black_box(exodyn_model::osim::read(&osim).unwrap().coordinates.len()))
    });
    let grf = dir.join("subject01_walk1_grf.mot");
    g.bench_function("read_grf_mot", |b| b.iter(|| black_box(read_sto(&grf).unwrap().n_rows())));
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
