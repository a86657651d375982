#!/usr/bin/env bash
# Fuzzes every reader of outside bytes (tests/fuzz) for a bounded time each:
#   bash packaging/fuzz.sh [SECONDS_PER_TARGET]   explore: random seeds, for a time (default 60)
#   bash packaging/fuzz.sh --ci                   CI: seed 1 and a fixed number of inputs per
#                                                 target (about 30–60 s each): a bounded time,
#                                                 not a bit-identical run (two runs of one
#                                                 build differ in the inputs they find)
# Builds the core-only clang preset `fuzz` (ASan + UBSan + libFuzzer), then runs each target
# on a scratch copy of its committed seed corpus (tests/fuzz/corpus/<name>/), so the
# committed corpus stays small and reviewed. A crash, sanitizer report, leak or hang
# (-timeout=10 s per input), or more than 2 GiB resident (1.5 GiB for .mat, where a
# reservation over 1 GiB is refused as the kernel would: see below) fails the run; the input
# is left in build/fuzz/findings/<target>/ — turn it
# into a file in tests/data/bad/ and a regression test.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
ci=false
if [[ "${1:-}" == "--ci" ]]; then ci=true; seconds=300; else seconds=${1:-60}; fi
# Inputs per target in --ci mode (measured rates under ASan: 3,000–20,000 inputs/s).
declare -A ci_runs=([csv]=300000 [session]=150000 [mat]=150000 [model]=150000 [frames]=600000)
command -v clang++ >/dev/null || { echo "fuzz.sh: clang++ is missing (apt-get install clang)" >&2; exit 1; }
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz
status=0
for target in csv session mat model frames; do
    work=build/fuzz/work/$target findings=build/fuzz/findings/$target
    rm -rf "$work" && mkdir -p "$work" "$findings"
    cp tests/fuzz/corpus/$target/* "$work"/
    budget=(-max_total_time="$seconds")
    $ci && budget+=(-runs="${ci_runs[$target]}" -seed=1)
    echo "== fuzz_$target: ${budget[*]} from $(ls tests/fuzz/corpus/$target | wc -l) seeds"
    # libmatio reserves from a file's declared sizes and copes with a refused reservation, as
    # the kernel refuses a 100 GB one in real use: for the .mat target ASan returns null too,
    # for any reservation over 1 GiB. Untouched, such a reservation costs nothing in real use,
    # but ASan writes shadow memory for an eighth of it (a 4 GB one: +0.5 GB resident), which
    # the resident limit would count as a finding. Touched memory is still one: 1.5 GiB
    # resident is three times what a clean run reaches (450–600 MB over 150,000 inputs).
    asan=detect_leaks=1:abort_on_error=1 memory=(-rss_limit_mb=2048 -malloc_limit_mb=8192)
    if [[ $target == mat ]]; then
        asan=$asan:allocator_may_return_null=1:max_allocation_size_mb=1024
        memory=(-rss_limit_mb=1536 -malloc_limit_mb=1024)
    fi
    if ! ASAN_OPTIONS=$asan UBSAN_OPTIONS=print_stacktrace=1 \
        build/fuzz/bin/fuzz_$target "${budget[@]}" -timeout=10 "${memory[@]}" \
            -max_len=65536 -print_final_stats=1 -artifact_prefix="$findings/" "$work" \
            > "build/fuzz/$target.log" 2>&1; then
        echo "fuzz_$target FAILED: the input is in $findings/; the log is build/fuzz/$target.log" >&2
        tail -40 "build/fuzz/$target.log" >&2
        status=1
    fi
    grep -E "^stat::number_of_executed_units|^stat::new_units_added" "build/fuzz/$target.log" || true
done
exit $status
