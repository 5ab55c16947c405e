#!/usr/bin/env bash
# Builds the libFuzzer harnesses (clang, with ASan + UBSan) into ${BUILD_DIR:-build-fuzz} and
# runs each for a bounded time: scripts/fuzz.sh [SECONDS_PER_HARNESS (60)] [HARNESS...]
# The seed corpora are tests/fuzz/corpus/<name>/ (read only); what the fuzzer finds goes to
# the build folder. A crash leaves crash-* there and fails the script.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
harnesses=("$@")
((${#harnesses[@]})) || harnesses=(config tracks_csv checkpoint checkpoint_share trackmate_xml run_trajectory per_cell_fits pif vti model_toml cc3d_xml)
scripts/install-deps.sh
command -v clang++ >/dev/null || { echo "fuzz: needs clang++ (apt-get install clang libclang-rt-14-dev)" >&2; exit 1; }
build_dir=${BUILD_DIR:-build-fuzz}
CXX=clang++ cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCELLPOTTS_BUILD_FUZZERS=ON \
  -DCELLPOTTS_SANITIZE=address,undefined -DCELLPOTTS_BUILD_TESTS=OFF -DCELLPOTTS_BUILD_EXAMPLES=OFF \
  -DCELLPOTTS_BUILD_BENCHMARKS=OFF -DCELLPOTTS_WITH_PYTHON=OFF -DCELLPOTTS_WITH_MPI=OFF >/dev/null
cmake --build "$build_dir" -j "$(nproc)" --target fuzz_config fuzz_tracks_csv fuzz_checkpoint fuzz_checkpoint_share fuzz_trackmate_xml fuzz_run_trajectory fuzz_per_cell_fits fuzz_pif fuzz_vti fuzz_model_toml fuzz_cc3d_xml fuzz_make_corpus
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
root=$PWD
build_abs=$(realpath "$build_dir")
status=0
for h in "${harnesses[@]}"; do
  work="$build_dir/fuzz/$h"
  mkdir -p "$work/corpus"
  log="$work/log.txt"
  (cd "$work" && "$build_abs/tests/fuzz/fuzz_$h" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=4096 \
     -print_final_stats=1 corpus "$root/tests/fuzz/corpus/$h") > "$log" 2>&1 || status=1
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  crashes=$(find "$work" -maxdepth 1 -name 'crash-*' -o -maxdepth 1 -name 'timeout-*' -o -maxdepth 1 -name 'oom-*' | wc -l)
  echo "fuzz_$h: ${runs:-?} executions in ${seconds} s, $crashes crash/timeout/oom inputs (log: $log)"
  ((crashes == 0)) || status=1
done
exit $status
