#!/usr/bin/env bash
# Runs the fuzz target for a bounded time from its seed corpus and fails on any crash, hang
# (-timeout), leak or heap beyond its bound; a failing input is left in WORKDIR as crash-*,
# timeout-*, leak-* or oom-* (reproduce: FUZZER WORKDIR/crash-...).
# Usage: run_fuzz.sh BUILD_DIR SECONDS [WORKDIR] [extra libFuzzer options...]
set -euo pipefail
build=$1 seconds=$2 work=${3:-$1/tests/fuzz/work}
shift $(($# < 3 ? $# : 3))
fuzzer=$build/tests/fuzz/propice_fuzz_inputs
seeds=$build/tests/fuzz/seed_corpus
mkdir -p "$work/corpus"
# New inputs go to WORKDIR/corpus; the seeds stay as CMake wrote them.
# A small quarantine and short allocation stacks halve the time an input takes (the heap's
# fresh pages and its stack depot were half of it); reports keep their full stack.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:quarantine_size_mb=16:malloc_context_size=4}
OMP_NUM_THREADS=1 OMP_WAIT_POLICY=PASSIVE UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  "$fuzzer" "$work/corpus" "$seeds" -dict="$build/tests/fuzz/fuzz_inputs.dict" \
  -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=16384 \
  -artifact_prefix="$work/" -print_final_stats=1 "$@"
