#!/usr/bin/env bash
# The README's first command: install what is missing, build, run the main job.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
out=${OUT_DIR:-out/main}
mkdir -p "$out"
build/examples/010-single-cell --radius 15 --mcs "${MCS:-5000}" --seed "${SEED:-1}" | tee "$out/summary.txt"
echo "main job: summary written to $out/summary.txt"
