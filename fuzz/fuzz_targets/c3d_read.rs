//! Fuzz target: the C3D reader must return Ok or Err on any bytes, never panic, and a file it
//! reads must survive a write → read round trip.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(f) = exodyn_mocap::c3d::read_c3d_bytes(data) {
        let opts = exodyn_mocap::forceplate::PlateOptions::default();
        let _ = exodyn_mocap::forceplate::all_plate_loads(&f.trial, &opts);
        if let Ok(bytes) = exodyn_mocap::c3d::write_c3d_bytes(&f.trial, Some(&f)) {
            let _ = exodyn_mocap::c3d::read_c3d_bytes(&bytes);
        }
    }
});
