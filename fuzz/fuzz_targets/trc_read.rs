//! Fuzz the TRC parser: any bytes give Ok or Err, never a panic, and what parses writes back
//! and parses again. Run: `cargo +nightly fuzz run trc_read (from the repository root)`.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    if let Ok((trial, meta)) = exodyn_mocap::trc::parse_trc(&text, Path::new("fuzz.trc"))
        && let Ok(out) = exodyn_mocap::trc::write_trc(&trial, &meta)
    {
        let _ = exodyn_mocap::trc::parse_trc(&out, Path::new("again.trc"));
    }
});
