#!/usr/bin/env bash
# The whole suite under AddressSanitizer + UBSan (the debug-asan preset: clang, -O1), as CI
# runs it:
#   bash packaging/sanitize.sh
# Every CTest test but the labels that check the build rather than run our code: `bench`
# (speed), `package` (cpack and the installed tree), `firmware` (avr-gcc) and the core-only
# rebuild — the release suite runs those. A sanitizer report fails its test: UBSan does not
# recover, LeakSanitizer is on (docs/sanitizers-and-fuzzing.md).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
command -v clang++ >/dev/null || { echo "sanitize.sh: clang++ is missing (packaging/install-deps.sh --fuzz)" >&2; exit 1; }
export QT_QPA_PLATFORM=offscreen
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:detect_stack_use_after_return=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
cmake --preset debug-asan
cmake --build --preset debug-asan
ctest --test-dir build/debug-asan --output-on-failure -j2 -LE 'bench|package|firmware' \
      -E '^test_core_only_build$'
