#!/usr/bin/env bash
# Builds the whole project with AddressSanitizer + UndefinedBehaviorSanitizer (g++) into
# ${BUILD_DIR:-build-asan} and runs the test suite there, packaging tests excluded (they
# build separate projects without the sanitizer runtime). Any report fails the run.
# Leaks are reported too; tests/sanitizers/lsan.supp names the only ones suppressed (inside
# PLplot's fontconfig/ltdl).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
build_dir=${BUILD_DIR:-build-asan}
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCELLPOTTS_SANITIZE=address,undefined \
  -DCELLPOTTS_BUILD_BENCHMARKS=OFF -DCELLPOTTS_WITH_PYTHON=OFF -DCELLPOTTS_WITH_MPI=OFF  # a sanitized module would need libasan preloaded into python
cmake --build "$build_dir" -j "$(nproc)"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$PWD/tests/sanitizers/lsan.supp:print_suppressions=0"
ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc)" -LE packaging
