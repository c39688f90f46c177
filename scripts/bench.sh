#!/usr/bin/env bash
# The speed figures of issue 5, printed: the native core and the C ABI (benches/speed.rs), the
# allocation and instance-memory test, and `bearing sweep --figure all` on 1 core and on all
# cores. Takes a few minutes; run it on an otherwise idle machine.
# Usage: scripts/bench.sh [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-target/bench}
mkdir -p "$out"

echo "== $(date -u +%Y-%m-%dT%H:%MZ), $(nproc) cores" >&2
cargo bench -q --bench speed
cargo test -q --release --test fmi_allocation -- --nocapture 2>&1 | grep -E "instance memory|test result"

cargo build -q --release -p bearing-cli
sweep() { # threads
    rm -rf "$out/sweep-$1"
    local start end
    start=$(date +%s.%N)
    target/release/bearing sweep --figure all --threads "$1" --out "$out/sweep-$1" >/dev/null 2>&1
    end=$(date +%s.%N)
    awk -v a="$start" -v b="$end" 'BEGIN { printf "%.2f", b - a }'
}
one=$(sweep 1)
all=$(sweep "$(nproc)")
awk -v one="$one" -v all="$all" -v n="$(nproc)" 'BEGIN {
    printf "bearing sweep --figure all: %.1f s on 1 core, %.1f s on %d cores (%.2fx; targets <= 60 s and >= 1.8x)\n",
        one, all, n, one / all }'
