#!/usr/bin/env bash
# The paper at full scale: its 36 parameter sets × 10 seeds × 10^5 MCS, each set analysed
# with bootstrap intervals over its runs (following the whole cell, and cytoplasm + nucleus),
# the sets compared, and the tables and figures of docs/reproduction/ regenerated.
# Resumable: run it again after a stop and it continues (finished runs and analyses are kept).
# Across machines: a set already in the committed store (DOCS/data/<set>.json) with a finished
# run for every seed is skipped (FORCE=1 runs it again), so a fresh clone runs only what is missing.
#
# usage: scripts/reproduce-paper.sh [R ...]          (default: 10 15 20)
# environment:
#   SEEDS=1-10  MCS=100000  JOBS=$(nproc)  OUT=out/paper  DOCS=docs/reproduction
#   LAUNCH="mpirun -np 64"   run the batches over MPI ranks instead of JOBS local processes
#   ANALYZE_ONLY=1           skip the batches (analyse and report what is there)
#   FORCE=1                  run and analyse every set, also those complete in the store
#   CELLPOTTS_BIN=PATH       the cellpotts binary to run (default build/bin/cellpotts), e.g. a copy
#                            kept for a long sweep while the tree is rebuilt
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/common.sh
bin=$(cellpotts_binary)
seeds=${SEEDS:-1-10}
mcs=${MCS:-100000}
jobs=${JOBS:-$(nproc)}
out=${OUT:-out/paper}
docs=${DOCS:-docs/reproduction}
radii=("$@")
py=$(build_python)
# How many seeds SEEDS names ("1-10,20" -> 11).
seed_count() {
  local n=0 part
  IFS=, read -ra parts <<< "$1"
  for part in "${parts[@]}"; do
    if [[ $part == *-* ]]; then n=$((n + ${part#*-} - ${part%-*} + 1)); else n=$((n + 1)); fi
  done
  echo "$n"
}
# Runs of SET in the store that finished MCS MCS (or stopped at a detachment); 0 when it is not there.
stored_runs() { "$py" scripts/reproduction_report.py --finished "$docs" "$1" "$mcs"; }
((${#radii[@]})) || radii=(10 15 20)
mkdir -p "$out"
timing="$out/timing.csv"
[[ -s "$timing" ]] || echo "radius,started,finished,wall_seconds,exit_code" > "$timing"

for r in "${radii[@]}"; do
  mapfile -t all_sets < <("$bin" presets | awk -v p="R$r-" 'index($1, p) == 1 {print $1}')
  ((${#all_sets[@]})) || { echo "reproduce: no preset for R = $r" >&2; exit 2; }
  sets=()
  for s in "${all_sets[@]}"; do
    if [[ -z "${FORCE:-}" && $(stored_runs "$s") -ge $(seed_count "$seeds") ]]; then
      echo "reproduce: $s is complete in $docs/data (FORCE=1 runs it again)"
    else
      sets+=("$s")
    fi
  done
  ((${#sets[@]})) || continue
  if [[ -z "${ANALYZE_ONLY:-}" ]]; then
    args=()
    for s in "${sets[@]}"; do args+=(--preset "$s"); done
    start=$(date +%s)
    code=0
    if [[ -n "${LAUNCH:-}" ]]; then
      # shellcheck disable=SC2086
      $LAUNCH "$bin" batch "${args[@]}" --seeds "$seeds" --mcs "$mcs" --out "$out/runs" || code=$?
    else
      "$bin" batch "${args[@]}" --seeds "$seeds" --mcs "$mcs" --jobs "$jobs" --out "$out/runs" || code=$?
    fi
    echo "$r,$start,$(date +%s),$(($(date +%s) - start)),$code" >> "$timing"
    # 3: some runs stopped at a detachment (they count, with their shorter tracks); 130: interrupted.
    [[ $code -eq 0 || $code -eq 3 ]] || { echo "reproduce: the R = $r batch exited $code; run the script again to resume" >&2; exit "$code"; }
  fi
  for s in "${sets[@]}"; do
    mapfile -t done_runs < <(finished_runs "$out/runs/$s")
    ((${#done_runs[@]} >= 2)) || { echo "reproduce: $s has ${#done_runs[@]} finished runs; not analysed"; continue; }
    for position in cell body; do
      dest="$out/analysis-$position/$s"
      stamp="$dest/runs.txt"
      # Analyse again only when the set's runs changed.
      if [[ -s "$dest/summary.json" && -s "$stamp" && "$(cat "$stamp")" == "${done_runs[*]}" ]]; then continue; fi
      "$bin" --log-level warn analyze "${done_runs[@]}" --scale auto --warmup 1000 --bootstrap 1000 --position "$position" \
        --out "$dest"
      echo "${done_runs[*]}" > "$stamp"
    done
  done
done
"$py" scripts/reproduction_report.py "$out" "$docs"
