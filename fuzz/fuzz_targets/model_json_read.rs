//! Fuzz target `model_json_read`: the body is `exodyn_fuzz::targets::model_json` (any bytes give Ok or Err,
//! never a panic). Run: `fuzz/run.sh model_json_read 1000000` (docs/reliability.md).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| exodyn_fuzz::targets::model_json(data));
