#!/usr/bin/env bash
# The README's first command: install what is missing, build, run the main job:
#   two runs of the paper's cell (built-in default: R = 15, phi = 0.10, lambda_F = 200, cc3d
#   variant, 10^5 MCS each as in the paper, seeds 1 and 2, in parallel), then their analysis
#   (MSD, Fürth fits with bootstrap intervals over the runs, dt_opt, speeds, polarization)
#   with figures, into out/main.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
out=${OUT_DIR:-out/main}
mcs=${MCS:-100000}
if [[ -e "$out" ]]; then
  echo "main job: $out exists; moving it to $out.previous"
  rm -rf "$out.previous"
  mv "$out" "$out.previous"
fi
mkdir -p "$out"
pids=()
for seed in 1 2; do
  build/bin/cellpotts run --out "$out/run-$seed" --mcs "$mcs" --seed "$seed" --set snapshot_every=25000 &
  pids+=($!)
done
for p in "${pids[@]}"; do wait "$p"; done
build/bin/cellpotts analyze "$out/run-1" "$out/run-2" --scale auto --warmup 1000 --out "$out/analysis"
echo
echo "main job done:"
echo "  runs:     $out/run-{1,2}/ (trajectory.csv, summary.json, snapshots/*.png, *.vti)"
echo "  analysis: $out/analysis/ (summary.json, msd.csv, speed.csv, polarization.csv, figures/*.png)"
