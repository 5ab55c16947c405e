#!/usr/bin/env bash
# The S gap to Fortuna et al. 2020 (docs/reproduction/README.md): at R15-phi0.10-lambda150/175/200
# (the sets whose P and S the paper quotes from Fortuna's Table 2), with the main sweep's power
# (seeds 1-10, 10^5 MCS each):
#   sampling  the store's runs again with a trajectory row every MCS (recording draws no random
#             number: the rows at multiples of 50 are the store's, byte for byte), analysed at
#             intervals of 1, 5, 10 and 50 MCS, the fit starting from the first lag;
#   switches  each of the seven paper-vs-code switches (variant.*) alone and all seven together,
#             on the same three sets and on R15-phi0.30-lambda150 (the phi = 0.30 question);
#   fitting   the analysis's choices (3D vs xy, fit window, weighting, convention, warm-up, point
#             followed) on the main store's runs of the same four sets (PAPER_RUNS=out/paper/runs).
# Every run pins the sampler and the variant the store was made with (potts.sampler = pairs,
# variant.* = cc3d unless the configuration switches one), so that no set mixes two streams.
# Each analysis's summary.json and the MSD's first 2 000 MCS go to DOCS/data/s-gap/ as soon as it
# exists (small; committed as they come); the runs stay in OUT (large, not committed).
# Resumable: run it again and it continues (batches skip finished runs, analyses are stamped).
#
# environment: SEEDS=1-10  MCS=100000  JOBS=$(nproc)  OUT=out/s-gap  DOCS=docs/reproduction
#              STAGES="sampling switches fitting"  CELLPOTTS_BIN=PATH (default build/bin/cellpotts)
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/common.sh
bin=$(cellpotts_binary)
seeds=${SEEDS:-1-10}
mcs=${MCS:-100000}
jobs=${JOBS:-$(nproc)}
out=${OUT:-out/s-gap}
store=${DOCS:-docs/reproduction}/data/s-gap
stages=${STAGES:-sampling switches fitting}
sets=(R15-phi0.10-lambda150 R15-phi0.10-lambda175 R15-phi0.10-lambda200)
pinned=(--set potts.sampler=pairs --set variant.all=cc3d)
mkdir -p "$out" "$store"

# analyze NAME DEST RUN... [-- OPTIONS...]: analyse the runs (only when they or the options changed)
# and copy the summary and the MSD's short lags into the store as NAME.
analyze() {
  local name=$1 dest=$2; shift 2
  local runs=() opts=()
  while (($#)) && [[ $1 != -- ]]; do runs+=("$1"); shift; done
  (($#)) && shift && opts=("$@")
  ((${#runs[@]} >= 2)) || return 0
  local stamp="${runs[*]} ${opts[*]}"
  [[ "$(cat "$dest/stamp.txt" 2>/dev/null)" == "$stamp" && -s "$store/$name.json" ]] && return 0
  mkdir -p "$dest" "$(dirname "$store/$name")"
  if "$bin" --log-level warn analyze "${runs[@]}" --scale auto --warmup 1000 --bootstrap 1000 --no-per-cell \
      "${opts[@]}" --out "$dest" 2> "$dest/analyze.log"; then
    cp "$dest/summary.json" "$store/$name.json.part" && mv "$store/$name.json.part" "$store/$name.json"
    awk -F, 'NR == 1 || $2 <= 2000' "$dest/msd.csv" > "$store/$name.msd.csv.part" && mv "$store/$name.msd.csv.part" "$store/$name.msd.csv"
    grep -h warning "$dest/analyze.log" > "$store/$name.warnings.txt" || rm -f "$store/$name.warnings.txt"
  else
    echo "s-gap: $name not analysable: $(tail -1 "$dest/analyze.log")" | tee "$store/$name.failed.txt"
  fi
  echo "$stamp" > "$dest/stamp.txt"
}

# subsample RUN K DEST: a run folder whose trajectory keeps every K-th MCS (K = 1: a link).
subsample() {
  local run=$1 k=$2 dest=$3
  [[ -s "$dest/trajectory.csv" ]] && return 0
  mkdir -p "$dest"
  cp "$run/config.toml" "$run/summary.json" "$dest/"
  awk -F, -v k="$k" 'NR == 1 || $1 % k == 0' "$run/trajectory.csv" > "$dest/trajectory.csv.part"
  mv "$dest/trajectory.csv.part" "$dest/trajectory.csv"
}

batch() {  # batch OUT_DIR SET... -- OPTIONS...
  local dir=$1; shift
  local args=()
  while [[ $1 != -- ]]; do args+=(--preset "$1"); shift; done
  shift
  nice -n 19 "$bin" --log-level warn batch "${args[@]}" --seeds "$seeds" --mcs "$mcs" --jobs "$jobs" \
    "${pinned[@]}" --set snapshot_every=0 "$@" --out "$dir" || [[ $? -eq 3 ]]
}

if [[ " $stages " == *" sampling "* ]]; then
  batch "$out/every-1" "${sets[@]}" -- --set record_every=1
  for s in "${sets[@]}"; do
    mapfile -t runs < <(finished_runs "$out/every-1/$s")
    for k in 50 10 5 1; do
      sampled=()
      for r in "${runs[@]}"; do
        if ((k == 1)); then sampled+=("$r"); else subsample "$r" "$k" "$out/every-$k/$s/$(basename "$r")"; sampled+=("$out/every-$k/$s/$(basename "$r")"); fi
      done
      # The lags the fit window reaches (a quarter of a run), no more: at 1 MCS the MSD's cost.
      analyze "sampling/every-$k/$s" "$out/analysis/every-$k/$s" "${sampled[@]}" -- --max-lag $((mcs / 4 / k))
    done
  done
fi

if [[ " $stages " == *" switches "* ]]; then
  for sw in all internal_cl factin_source protrusion creation total_volume lid nucleus; do
    batch "$out/switches/$sw" "${sets[@]}" R15-phi0.30-lambda150 -- --set "variant.$sw=paper"
    for s in "${sets[@]}" R15-phi0.30-lambda150; do
      mapfile -t runs < <(finished_runs "$out/switches/$sw/$s")
      analyze "switches/$sw/$s" "$out/analysis/switches/$sw/$s" "${runs[@]}"
    done
  done
fi
# fitting: the analysis's choices on the main store's runs (the default stream, 10 runs of 10^5 MCS
# each): 3D against xy displacements, fit windows, weightings, MSD convention, warm-up, the point
# followed; and, in each summary, the authors' second-derivative recipe.
if [[ " $stages " == *" fitting "* ]]; then
  paper_runs=${PAPER_RUNS:-out/paper/runs}
  choices=("default:" "dims-3:--dimensions 3" "body-centre:--position body" "warmup-10000:--warmup 10000"
           "window-1000:--fit-max-lag 1000" "window-5000:--fit-max-lag 5000" "window-10000:--fit-max-lag 10000"
           "window-50000:--fit-max-lag 50000" "unweighted:--fit-weighting none" "windows-weighted:--fit-weighting windows"
           "per-track-msd:--convention per-track")
  for s in "${sets[@]}" R15-phi0.30-lambda150; do
    mapfile -t runs < <(finished_runs "$paper_runs/$s" | head -10)
    ((${#runs[@]} == 10)) || { echo "s-gap: fitting: $s has ${#runs[@]} of 10 runs in $paper_runs (scripts/reproduce-paper.sh 15 makes them)"; continue; }
    for c in "${choices[@]}"; do
      # shellcheck disable=SC2086
      analyze "fitting/${c%%:*}/$s" "$out/analysis/fitting/${c%%:*}/$s" "${runs[@]}" -- ${c#*:}
    done
  done
fi
echo "s-gap: done (stages: $stages)"
