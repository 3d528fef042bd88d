//! The fuzz targets' bodies, one per reader: any bytes give `Ok` or `Err`, never a panic, and
//! what parses goes one step further (writes back and parses again, compiles, builds,
//! predicts). Shared by the libFuzzer binaries of `fuzz/fuzz_targets/` (coverage-guided) and by
//! the bounded smoke run of `crates/cli/tests/fuzz_smoke.rs` (stable toolchain, seeded
//! mutations of the same seed corpora), which includes this file by path.

use std::path::Path;

/// A target: its name (the folder of its seed corpus and regression inputs) and its body.
pub type Target = (&'static str, fn(&[u8]));

/// Every target, by name.
pub const TARGETS: &[Target] = &[
    ("c3d_read", c3d),
    ("trc_read", trc),
    ("sto_read", sto),
    ("csv_read", csv),
    ("osim_read", osim),
    ("external_loads_read", external_loads),
    ("setup_read", setup),
    ("model_toml_read", model_toml),
    ("mechanism_read", mechanism),
    ("model_json_read", model_json),
];

/// C3D: read, plate loads, write back, read again.
pub fn c3d(data: &[u8]) {
    if let Ok(f) = exodyn_mocap::c3d::read_c3d_bytes(data) {
        let opts = exodyn_mocap::forceplate::PlateOptions::default();
        let _ = exodyn_mocap::forceplate::all_plate_loads(&f.trial, &opts);
        if let Ok(bytes) = exodyn_mocap::c3d::write_c3d_bytes(&f.trial, Some(&f)) {
            let _ = exodyn_mocap::c3d::read_c3d_bytes(&bytes);
        }
    }
}

/// TRC: parse, write back, parse again.
pub fn trc(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    if let Ok((trial, meta)) = exodyn_mocap::trc::parse_trc(&text, Path::new("fuzz.trc")) {
        let _ = trial.implausible_units();
        if let Ok(out) = exodyn_mocap::trc::write_trc(&trial, &meta) {
            let _ = exodyn_mocap::trc::parse_trc(&out, Path::new("again.trc"));
        }
    }
}

/// MOT/STO: parse, write back, parse again.
pub fn sto(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    if let Ok(table) = exodyn_mocap::sto::parse_sto(&text, Path::new("fuzz.sto"))
        && let Ok(out) = exodyn_mocap::sto::write_sto(&table, &[])
    {
        let _ = exodyn_mocap::sto::parse_sto(&out, Path::new("again.sto"));
    }
}

/// CSV time series: parse, write back, parse again.
pub fn csv(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    if let Ok(table) = exodyn_mocap::csv::parse_csv(&text, Path::new("fuzz.csv"))
        && let Ok(out) = exodyn_mocap::csv::write_csv(&table)
    {
        let _ = exodyn_mocap::csv::parse_csv(&out, Path::new("again.csv"));
    }
}

/// OpenSim `.osim`: parse, compile the model.
pub fn osim(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    if let Ok(m) = exodyn_model::osim::parse(&text, "fuzz.osim") {
        let _ = m.spec.compile();
    }
}

/// OpenSim ExternalLoads XML.
pub fn external_loads(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    let _ = exodyn_kinetics::external_loads::ExternalLoadsSpec::parse(&text, "fuzz.xml");
}

/// OpenSim Scale and IK setup XML.
pub fn setup(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    let _ = exodyn_kinetics::scale_setup::ScaleSetup::parse(&text, "fuzz.xml");
    let _ = exodyn_kinetics::ik_tasks::IkSetup::parse(&text, "fuzz.xml");
}

/// exodyn's TOML model: parse, compile.
pub fn model_toml(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    if let Ok(f) = exodyn_model::format::toml::parse(&text, Path::new("fuzz.toml")) {
        let _ = f.spec.compile();
    }
}

/// Linkage mechanism TOML: parse, build.
pub fn mechanism(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    if let Ok(spec) = exodyn_linkage::format::MechanismSpec::from_toml(&text, "fuzz.toml") {
        let _ = spec.build();
    }
}

/// ANFIS and RSM model JSON: parse, predict at the origin of every model.
pub fn model_json(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    if let Ok(f) = exodyn_surrogate::anfis::file::ModelFile::from_json(&text) {
        let x = vec![0.0; f.model.inputs().len()];
        let _ = f.model.eval(&x);
    }
    if let Ok(f) = exodyn_surrogate::rsm::model_file::ModelFile::from_json(&text) {
        for m in &f.models {
            let s = m.surrogate();
            let x = vec![0.0; s.n_inputs().min(1 << 16)];
            if x.len() == s.n_inputs() {
                let _ = s.predict(&x);
                let _ = m.prediction_interval(&x, 0.95);
            }
        }
    }
}
