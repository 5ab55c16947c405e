#!/usr/bin/env bash
# The README's first command: install what is missing, build, run the main job — a real
# simulation of the paper's cell (built-in default: R = 15, phi = 0.10, lambda_F = 200, cc3d
# variant, 10^5 MCS as in the paper) into out/main.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
out=${OUT_DIR:-out/main}
if [[ -e "$out" ]]; then
  echo "main job: $out exists; moving it to $out.previous"
  rm -rf "$out.previous"
  mv "$out" "$out.previous"
fi
build/bin/cellpotts run --out "$out" --mcs "${MCS:-100000}" --seed "${SEED:-1}" --set snapshot_every=25000
echo "main job: trajectory, summary and snapshots (PNG, VTI) are in $out"
