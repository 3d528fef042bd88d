//! exodyn's fuzz targets (see `targets`): run coverage-guided with libFuzzer
//! (`fuzz/run.sh`, docs/reliability.md) or as the bounded smoke run of
//! `crates/cli/tests/fuzz_smoke.rs`.

pub mod targets;
