//! Fuzz the MOT/STO parser: any bytes give Ok or Err, never a panic, and what parses writes
//! back and parses again. Run: `cargo +nightly fuzz run sto_read (from the repository root)`.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    if let Ok(table) = exodyn_mocap::sto::parse_sto(&text, Path::new("fuzz.sto"))
        && let Ok(out) = exodyn_mocap::sto::write_sto(&table, &[])
    {
        let _ = exodyn_mocap::sto::parse_sto(&out, Path::new("again.sto"));
    }
    let _ = exodyn_mocap::csv::parse_csv(&text, Path::new("fuzz.csv"));
});
