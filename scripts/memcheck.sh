#!/usr/bin/env bash
# Runs the Rust tests of the C boundary (tests/fmi_*.rs: the fuzzers, FMU states, panics, the
# bearing through all 34 exports, ...) under valgrind's memcheck: any invalid read or write, use of
# uninitialized memory, or definitely/indirectly lost block fails the run. Skipped with a notice
# when valgrind is not installed.
set -euo pipefail
cd "$(dirname "$0")/.."

if ! command -v valgrind >/dev/null; then
    echo "scripts/memcheck.sh: valgrind not installed, memory check skipped" >&2
    exit 0
fi
binaries=$(cargo test --no-run 2>&1 | sed -n 's/.*Executable tests\/fmi_[a-z_]*\.rs (\(.*\))/\1/p')
[ -n "$binaries" ] || { echo "scripts/memcheck.sh: no fmi test binaries found" >&2; exit 1; }
for bin in $binaries; do
    echo "== valgrind $(basename "$bin")" >&2
    valgrind --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite,indirect \
        --show-leak-kinds=definite,indirect --quiet "$bin" --test-threads=1 -q
done
echo "scripts/memcheck.sh: no invalid access, no leak" >&2
