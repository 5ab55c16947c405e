#!/usr/bin/env bash
# What moves S (docs/reproduction/README.md, "The phi = 0.30 question"): at the two R = 15 sets
# of the paper's Fig. 4, (a) the analysis choices on the main sweep's runs, and (b) each of the
# seven paper-vs-code switches (variant.*) on its own, all seven together, and none, over
# SEEDS runs of MCS each; every configuration analysed with bootstrap intervals.
# Resumable (batches skip finished runs). Run after scripts/reproduce-paper.sh 15.
#
# environment: SEEDS=1-4  MCS=50000  JOBS=$(nproc)  OUT=out/paper  DOCS=docs/reproduction
#              CELLPOTTS_BIN=PATH (default build/bin/cellpotts)
#              CHOICES_ONLY=1: only (a), the analyses of the main sweep's runs (minutes, no runs)
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/common.sh
bin=$(cellpotts_binary)
seeds=${SEEDS:-1-4}
mcs=${MCS:-50000}
jobs=${JOBS:-$(nproc)}
out=${OUT:-out/paper}
sets=(R15-phi0.30-lambda150 R15-phi0.10-lambda200)
analyze() {  # analyze DEST RUN... [options]: only when the runs changed
  local dest=$1; shift
  local runs=() opts=()
  for a in "$@"; do if [[ -d "$a" ]]; then runs+=("$a"); else opts+=("$a"); fi; done
  ((${#runs[@]} >= 2)) || return 0
  local stamp="${runs[*]} ${opts[*]}"
  [[ "$(cat "$dest/stamp.txt" 2>/dev/null)" == "$stamp" ]] && return 0
  mkdir -p "$dest"
  # A configuration whose runs detach early may leave too little to fit: recorded, not fatal.
  if "$bin" --log-level warn analyze "${runs[@]}" --scale auto --bootstrap 1000 "${opts[@]}" --out "$dest" 2> "$dest/analyze.log"; then
    rm -f "$dest/failed.txt"
  else
    tail -1 "$dest/analyze.log" > "$dest/failed.txt"
    echo "paper-variants: $dest not analysable: $(cat "$dest/failed.txt")"
  fi
  echo "$stamp" > "$dest/stamp.txt"
}

# (a) Analysis choices, on the main sweep's 10 runs of 10^5 MCS.
for s in "${sets[@]}"; do
  mapfile -t runs < <(finished_runs "$out/runs/$s")
  ((${#runs[@]} >= 2)) || { echo "paper-variants: run scripts/reproduce-paper.sh 15 first ($s)"; continue; }
  c="$out/choices/$s"
  analyze "$c/default" "${runs[@]}" --warmup 1000
  analyze "$c/body-centre" "${runs[@]}" --warmup 1000 --position body
  analyze "$c/warmup-10000" "${runs[@]}" --warmup 10000
  analyze "$c/window-1000" "${runs[@]}" --warmup 1000 --fit-max-lag 1000
  analyze "$c/window-10000" "${runs[@]}" --warmup 1000 --fit-max-lag 10000
  analyze "$c/unweighted" "${runs[@]}" --warmup 1000 --fit-weighting none
  analyze "$c/per-track-msd" "${runs[@]}" --warmup 1000 --convention per-track
done

# (b) The switches, each on its own.
[[ -n "${CHOICES_ONLY:-}" ]] && sw_list=() || sw_list=(none internal_cl factin_source protrusion creation total_volume lid nucleus all)
for sw in "${sw_list[@]}"; do
  opt=()
  [[ $sw == none ]] || opt=(--set "variant.$sw=paper")
  args=()
  for s in "${sets[@]}"; do args+=(--preset "$s"); done
  "$bin" --log-level warn batch "${args[@]}" --seeds "$seeds" --mcs "$mcs" --jobs "$jobs" "${opt[@]}" --out "$out/variants/$sw" || [[ $? -eq 3 ]]
  for s in "${sets[@]}"; do
    mapfile -t runs < <(finished_runs "$out/variants/$sw/$s")
    analyze "$out/variants-analysis/$sw/$s" "${runs[@]}" --warmup 1000
  done
done
"$(build_python)" scripts/reproduction_report.py "$out" "${DOCS:-docs/reproduction}"
