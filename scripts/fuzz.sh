#!/usr/bin/env bash
# The cargo-fuzz target fuzz/fuzz_targets/deserialize_state.rs (fmi2DeSerializeFMUstate on raw and
# on re-checksummed bytes, whatever is accepted stepped) for a bounded time: FUZZ_SECONDS, default
# 30, from libFuzzer seed FUZZ_SEED (default 1, so the short run is repeatable). libFuzzer stops at
# the first crash, panic, leak or unit slower than 120 s and exits non-zero (a restored state may
# legitimately spend the whole 10^7-step cap of one fmi2DoStep: up to ~20 s under ASan).
# Needs the nightly toolchain and cargo-fuzz (`cargo install cargo-fuzz`); skipped with a notice when
# either is missing. The long campaign: `FUZZ_SECONDS=3600 scripts/fuzz.sh` (docs/GUARANTEES.md).
set -euo pipefail
cd "$(dirname "$0")/.."

seconds="${FUZZ_SECONDS:-30}"
if ! cargo +nightly --version >/dev/null 2>&1 || ! cargo fuzz --version >/dev/null 2>&1; then
    echo "scripts/fuzz.sh: the nightly toolchain or cargo-fuzz is missing, fuzzing skipped" >&2
    exit 0
fi
# New inputs go to target/ (the first directory); the committed seeds stay as they are.
mkdir -p target/fuzz-corpus
cargo +nightly fuzz run deserialize_state -O target/fuzz-corpus fuzz/corpus/deserialize_state -- \
    -max_total_time="$seconds" -seed="${FUZZ_SEED:-1}" -timeout=120 -rss_limit_mb=2048 \
    -print_final_stats=1
