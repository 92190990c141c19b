#!/usr/bin/env bash
# Builds the test executables with AddressSanitizer and UndefinedBehaviorSanitizer
# (-DRSYM_SANITIZE=ON, -O2 -g, in build-sanitize/) and runs them: test_kernels and test_io
# whole, and the test_engine cases of the tags below: manifests, options, parameters, error
# paths and rendering (they run the sanitized rsym binary too). The other engine cases run
# whole detections of larger shapes, which repeat the kernels test_kernels covers at several
# times their cost under the sanitizers.
# Any sanitizer report aborts its test executable, so this script fails on a finding.
#   tools/run-sanitizers.sh
set -euo pipefail
cd "$(dirname "$0")/.."
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$PWD}
cmake -S . -B build-sanitize -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRSYM_SANITIZE=ON \
  -DRSYM_BUILD_BENCH=OFF >/dev/null
cmake --build build-sanitize -j "$(nproc)" --target rsym test_kernels test_io test_engine
# detect_leaks is the default on Linux; set here so that a local ASAN_OPTIONS cannot drop it.
# A failed allocation behaves as in a normal build (tests/fuzz/regressions holds a results
# file for which HDF5 asks for terabytes and handles the NULL); leaks inside libhdf5 itself
# are suppressed (tests/fuzz/lsan.supp), and so is one vptr report inside oneTBB's headers
# (tests/fuzz/ubsan.supp; every other report halts).
export ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=1:abort_on_error=0:halt_on_error=1:allocator_may_return_null=1
export LSAN_OPTIONS=${LSAN_OPTIONS:+$LSAN_OPTIONS:}suppressions=$PWD/tests/fuzz/lsan.supp
export UBSAN_OPTIONS=${UBSAN_OPTIONS:+$UBSAN_OPTIONS:}print_stacktrace=1:halt_on_error=1:suppressions=$PWD/tests/fuzz/ubsan.supp
# Catch2 test spec of the engine cases (comma: any of the tags); see the header.
engine_cases=${RSYM_SANITIZE_ENGINE_CASES:-[manifest],[options],[parameters],[errors],[render]}
status=0
for test in test_kernels test_io test_engine; do
  start=$(date +%s)
  args=()
  [ "$test" != test_engine ] || args=("$engine_cases")
  if build-sanitize/tests/$test "${args[@]}"; then result=passed; else result=FAILED; status=1; fi
  echo "run-sanitizers: $test $result in $(( $(date +%s) - start )) s"
done
exit $status
