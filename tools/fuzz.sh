#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz (clang, -DRSYM_FUZZ=ON, in build-fuzz/) and runs
# each one in turn, single process, for SECONDS (default 60) or until it has executed MAX_RUNS
# inputs, whichever comes first; prints the executions of each target. docs/FUZZING.md.
#   tools/fuzz.sh [SECONDS_PER_TARGET [MAX_RUNS]]
#   RSYM_FUZZ_TARGETS="fuzz_off fuzz_ply" tools/fuzz.sh 30     # only these targets
# Each target starts from its seeds (tests/fuzz/corpus/TARGET) plus what earlier runs kept
# (build-fuzz/corpus/TARGET). A crash, leak, timeout (-timeout=10) or an allocation beyond
# -rss_limit_mb=2048 stops the target; the input is saved as build-fuzz/artifacts/TARGET/*
# and the script exits 1.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
max_runs=${2:--1}
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$PWD}
CC=${CC_FUZZ:-clang} CXX=${CXX_FUZZ:-clang++} cmake -S . -B build-fuzz -G Ninja \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRSYM_FUZZ=ON -DRSYM_BUILD_TESTS=OFF -DRSYM_BUILD_BENCH=OFF >/dev/null
targets=${RSYM_FUZZ_TARGETS:-$(sed -n '/^set(RSYM_FUZZ_TARGETS/,/)/p' tests/fuzz/CMakeLists.txt |
  tr -d '()' | tr ' ' '\n' | grep '^fuzz_')}
# shellcheck disable=SC2086
cmake --build build-fuzz -j "$(nproc)" --target $targets
# The targets that read through a file write it here (tmpfs when there is one).
if [ -d /dev/shm ] && [ -w /dev/shm ]; then export TMPDIR=/dev/shm; fi
# A failed allocation behaves as in a normal build (malloc returns NULL, new throws): HDF5
# asks for terabytes when a damaged file says so and handles the NULL; a bad_alloc that
# escapes rsym still stops the target. Any single request above 64 MiB fails that way
# (max_allocation_size_mb): the inputs are at most a few tens of kB, rsym allocates at most
# 2048 bytes per stored byte for them (io/hdf5_reader.cpp), and libhdf5 asks for up to the
# gigabytes a damaged object header declares, which would otherwise cost each such input a
# zeroed mapping of that size (or count as a crash under libFuzzer's own malloc limit).
# Leaks inside libhdf5 itself: tests/fuzz/lsan.supp. Memory errors inside libhdf5 itself
# (reached through its interceptors) are known and recorded: tests/fuzz/asan.supp.
export ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}allocator_may_return_null=1:max_allocation_size_mb=64:suppressions=$PWD/tests/fuzz/asan.supp
export LSAN_OPTIONS=${LSAN_OPTIONS:+$LSAN_OPTIONS:}suppressions=$PWD/tests/fuzz/lsan.supp
export UBSAN_OPTIONS=${UBSAN_OPTIONS:+$UBSAN_OPTIONS:}halt_on_error=1:suppressions=$PWD/tests/fuzz/ubsan.supp

status=0
printf '%-22s %12s %8s %10s  %s\n' target executions seconds "exec/s" result > build-fuzz/fuzz-summary.txt
for target in $targets; do
  corpus=build-fuzz/corpus/$target
  artifacts=build-fuzz/artifacts/$target/
  mkdir -p "$corpus" "$artifacts"
  log=build-fuzz/$target.log
  start=$(date +%s.%N)
  set +e
  "build-fuzz/tests/fuzz/$target" -max_total_time="$seconds" -runs="$max_runs" -rss_limit_mb=2048 \
    -timeout=10 -print_final_stats=1 -artifact_prefix="$artifacts" \
    "$corpus" "tests/fuzz/corpus/$target" > "$log" 2>&1
  code=$?
  set -e
  elapsed=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { print b - a }')
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  runs=${runs:-$(grep -o '#[0-9]*' "$log" | tail -n 1 | tr -d '#')}
  if [ $code -eq 0 ]; then result=ok; else result="FAILED (exit $code, see $log)"; status=1; fi
  printf '%-22s %12s %8.0f %10.0f  %s\n' "$target" "${runs:-0}" "$elapsed" \
    "$(awk -v n="${runs:-0}" -v t="$elapsed" 'BEGIN { print n / t }')" "$result" |
    tee -a build-fuzz/fuzz-summary.txt
done
echo
cat build-fuzz/fuzz-summary.txt
exit $status
