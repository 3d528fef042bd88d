#!/usr/bin/env bash
# Coverage-guided fuzzing with libFuzzer on the stable toolchain (what `cargo fuzz run -s none`
# does, without cargo-fuzz): builds the targets with SanitizerCoverage instrumentation and runs
# one for RUNS executions over its seed corpus (fuzz/corpus/<target>, made by
# fuzz/seed_corpora.sh) and its regression inputs (fuzz/regressions/<target>).
#   fuzz/run.sh TARGET [RUNS] [extra libFuzzer flags]
set -euo pipefail
cd "$(dirname "$0")"
target=$1
runs=${2:-1000000}
shift $(( $# >= 2 ? 2 : 1 ))
export RUSTFLAGS="-Cpasses=sancov-module -Cllvm-args=-sanitizer-coverage-level=4 \
-Cllvm-args=-sanitizer-coverage-inline-8bit-counters -Cllvm-args=-sanitizer-coverage-pc-table \
-Cllvm-args=-sanitizer-coverage-trace-compares --cfg fuzzing -Cdebug-assertions -Coverflow-checks"
cargo build --release --target x86_64-unknown-linux-gnu --bin "$target"
mkdir -p "corpus/$target" "regressions/$target" "artifacts/$target"
exec "target/x86_64-unknown-linux-gnu/release/$target" -runs="$runs" -max_len="${MAX_LEN:-8192}" -rss_limit_mb=2048 -timeout=10 \
  -artifact_prefix="artifacts/$target/" -print_final_stats=1 "$@" "corpus/$target" "regressions/$target"
