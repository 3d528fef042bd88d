//! Fuzz target `external_loads_read`: the body is `exodyn_fuzz::targets::external_loads` (any bytes give Ok or Err,
//! never a panic). Run: `fuzz/run.sh external_loads_read 1000000` (docs/reliability.md).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| exodyn_fuzz::targets::external_loads(data));
