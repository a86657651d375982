#!/usr/bin/env bash
# The whole suite under AddressSanitizer + UBSan (the debug-asan preset), as CI runs it:
#   bash packaging/sanitize.sh
# Every CTest test but the `bench` label; a sanitizer report fails its test (UBSan does not
# recover, LeakSanitizer is on).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
export QT_QPA_PLATFORM=offscreen
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:detect_stack_use_after_return=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
cmake --preset debug-asan
cmake --build --preset debug-asan
# One test at a time: sanitized binaries take 2–3× the memory and time.
ctest --test-dir build/debug-asan --output-on-failure -LE bench -j1
