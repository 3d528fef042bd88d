//! Fuzz target: the TRC reader (sig's `parse_trc`) must return Ok or Err on any text, never
//! panic, and what it reads must write back.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    if let Ok((trial, meta)) = exodyn_mocap::trc::parse_trc(text, std::path::Path::new("fuzz.trc")) {
        let _ = exodyn_mocap::trc::write_trc(&trial, &meta);
    }
});
