#!/usr/bin/env bash
# examples/050-growing-cluster: the cell count doubles once per growth time V0/rate = 360 MCS
# (4 cells → 32–64 after 1 500 MCS) and the volumes stay within 10 % of their targets.
set -uo pipefail
bin=$1
source "$(dirname "$0")/common.sh"
out=$("$bin" --mcs 1500 --seed 2) || bad "run"
echo "$out"
last=$(tail -1 <<< "$out")
cells=$(cut -d, -f2 <<< "$last")
at400=$(awk -F, '$1 == 400 {print $2}' <<< "$out")
[[ "$at400" -ge 8 ]] && ok "doubled after one growth time (8+ cells at MCS 400: $at400)" || bad "no doubling by MCS 400 ($at400)"
[[ "$cells" -ge 32 && "$cells" -le 80 ]] && ok "4 cells became $cells in 1 500 MCS (~4 doublings)" || bad "cell count $cells"
awk -F, 'NR > 1 && ($3 < 0.9 || $3 > 1.05) {bad = 1} END {exit bad}' <<< "$out" && ok "mean volume/target within [0.9, 1.05] throughout" || bad "volumes off their targets"
finish
