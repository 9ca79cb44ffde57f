#!/usr/bin/env bash
# Builds the whole GoogleTest suite with AddressSanitizer and UBSan (GCC, build-asan/) and runs
# it with ctest; any sanitizer report fails its test. A release check, not part of CI (time:
# the instrumented build and suite take several times the plain ones).
#   scripts/sanitize.sh [CTEST_ARGS...]     e.g. scripts/sanitize.sh -L 'common|world|mjcf'
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
scripts/setup.sh --deps-only
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSAGE_SANITIZE=ON \
  -DSAGE_BUILD_BENCHMARKS=OFF > /dev/null
cmake --build build-asan -j"$(nproc)"
# Leak checking is off: the programs are short-lived and LibTorch's and OpenMP's process-lifetime
# allocations would drown real reports. Every other ASan and UBSan check stops the test.
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir build-asan --output-on-failure -j"$(nproc)" --timeout 3600 "$@"
