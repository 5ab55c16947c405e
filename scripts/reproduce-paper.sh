#!/usr/bin/env bash
# The paper at full scale: its 36 parameter sets × 10 complete runs × 10^5 MCS, each set analysed
# with bootstrap intervals over its runs (following the whole cell, and cytoplasm + nucleus),
# the sets compared, and the tables and figures of docs/reproduction/ regenerated.
# Detached runs: a run whose lamellipodium detaches stops there. Each is replaced by the next
# unused seed (seeds 1, 2, ... in order) until the set has RUNS complete runs or MAX_SEEDS seeds
# were tried; the set is then analysed over its complete runs, and also over every run tried
# (the detached ones as truncated tracks) so that the censoring's effect on D, P, S is measured.
# Every run pins the random stream the store was made with (potts.sampler = pairs, variant cc3d),
# so that a later change of the default sampler never mixes two streams in one set.
# Resumable: run it again after a stop and it continues (finished runs and analyses are kept).
# Across machines: a set already in the committed store (DOCS/data/<set>.json) in this script's
# store format and with its runs done is skipped (FORCE=1 runs it again), so a fresh clone runs
# only what is missing.
#
# usage: scripts/reproduce-paper.sh [R ...]          (default: 10 15 20)
# environment:
#   RUNS=10  MAX_SEEDS=50  MCS=100000  JOBS=$(nproc)  OUT=out/paper  DOCS=docs/reproduction
#   LAUNCH="mpirun -np 64"   run the batches over MPI ranks instead of JOBS local processes
#   RUN_ONLY=1               only the runs (analyse and report later, e.g. on another machine)
#   ANALYZE_ONLY=1           skip the runs (analyse and report what is there)
#   FORCE=1                  run and analyse every set, also those complete in the store
#   CELLPOTTS_BIN=PATH       the cellpotts binary to run (default build/bin/cellpotts), e.g. a copy
#                            kept for a long sweep while the tree is rebuilt
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/common.sh
bin=$(cellpotts_binary)
target=${RUNS:-10}
max_seeds=${MAX_SEEDS:-50}
mcs=${MCS:-100000}
jobs=${JOBS:-$(nproc)}
out=${OUT:-out/paper}
docs=${DOCS:-docs/reproduction}
radii=("$@")
py=$(build_python)
report=scripts/reproduction_report.py
pinned=(--set potts.sampler=pairs --set variant.all=cc3d)
((${#radii[@]})) || radii=(10 15 20)
mkdir -p "$out"
timing="$out/timing.csv"
[[ -s "$timing" ]] || echo "radius,started,finished,wall_seconds,exit_code" > "$timing"

# batch ARGS...: one batch of runs into OUT/runs, locally or over LAUNCH; 3 (some runs stopped at
# a detachment) is success here.
batch() {
  local code=0
  if [[ -n "${LAUNCH:-}" ]]; then
    # shellcheck disable=SC2086
    $LAUNCH "$bin" batch "$@" "${pinned[@]}" --mcs "$mcs" --out "$out/runs" || code=$?
  else
    "$bin" batch "$@" "${pinned[@]}" --mcs "$mcs" --jobs "$jobs" --out "$out/runs" || code=$?
  fi
  [[ $code -eq 0 || $code -eq 3 ]] || { echo "reproduce: batch $* exited $code; run the script again to resume" >&2; exit "$code"; }
}

# analyse SET POSITION DEST RUN...: cellpotts analyze, again only when the runs changed.
analyse() {
  local dest=$3 position=$2; shift 3
  local stamp="$dest/runs.txt"
  ((${#@} >= 2)) || { rm -rf "$dest"; return 0; }
  [[ -s "$dest/summary.json" && -s "$stamp" && "$(cat "$stamp")" == "$*" ]] && return 0
  "$bin" --log-level warn analyze "$@" --scale auto --warmup 1000 --bootstrap 1000 --position "$position" --out "$dest"
  echo "$*" > "$stamp"
}

for r in "${radii[@]}"; do
  mapfile -t all_sets < <("$bin" presets | awk -v p="R$r-" 'index($1, p) == 1 {print $1}')
  ((${#all_sets[@]})) || { echo "reproduce: no preset for R = $r" >&2; exit 2; }
  sets=()
  for s in "${all_sets[@]}"; do
    if [[ -z "${FORCE:-}" && $("$py" $report --done "$docs" "$s" "$mcs" "$target" "$max_seeds") == yes ]]; then
      echo "reproduce: $s is complete in $docs/data (FORCE=1 runs it again)"
    else
      sets+=("$s")
    fi
  done
  ((${#sets[@]})) || continue
  start=$(date +%s)
  # Over MPI every set's first seeds go in one batch (the ranks need work); locally set by set,
  # so that each set reaches the store as soon as its runs are done (a stop loses one set's work).
  if [[ -n "${LAUNCH:-}" && -z "${ANALYZE_ONLY:-}" ]]; then
    args=()
    for s in "${sets[@]}"; do args+=(--preset "$s"); done
    batch "${args[@]}" --seeds "1-$target"
  fi
  for s in "${sets[@]}"; do
    if [[ -z "${ANALYZE_ONLY:-}" ]]; then
      batch --preset "$s" --seeds "1-$target"
      # Replace detached runs by the next unused seeds, a round at a time.
      while read -r complete tried < <("$py" $report --count "$out/runs/$s" "$mcs") &&
            ((complete < target && tried < max_seeds)); do
        last=$((tried + target - complete)); ((last <= max_seeds)) || last=$max_seeds
        echo "reproduce: $s has $complete complete runs of $tried; seeds $((tried + 1))-$last"
        batch --preset "$s" --seeds "$((tried + 1))-$last"
      done
    fi
    [[ -z "${RUN_ONLY:-}" ]] || continue
    # Line 1: the runs analysed (the first RUNS complete ones, or every run tried when complete
    # runs were out of reach); line 2: the comparison that measures the censoring (empty when no
    # run detached).
    { read -r main; read -r censoring; } < <("$py" $report --choose "$out/runs/$s" "$mcs" "$target" "$max_seeds")
    read -ra main_runs <<< "$main"
    read -ra censoring_runs <<< "$censoring"
    ((${#main_runs[@]} >= 2)) || { echo "reproduce: $s has ${#main_runs[@]} usable runs; not analysed"; continue; }
    for position in cell body; do
      analyse "$s" "$position" "$out/analysis-$position/$s" "${main_runs[@]}"
    done
    analyse "$s" cell "$out/analysis-censoring/$s" "${censoring_runs[@]}"
    "$py" $report --collect "$out" "$docs"  # into the store now: commit it as it comes
  done
  echo "$r,$start,$(date +%s),$(($(date +%s) - start)),0" >> "$timing"
done
[[ -n "${RUN_ONLY:-}" ]] || "$py" $report "$out" "$docs"
