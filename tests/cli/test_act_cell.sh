#!/usr/bin/env bash
# examples/040-act-cell-2d: with the Act model the cell migrates persistently (long net
# displacement, persistence time far above the sampling interval); without it, it only jitters.
set -uo pipefail
bin=$1
source "$(dirname "$0")/common.sh"
active=$("$bin" --mcs 6000 --seed 3) || bad "active run"
still=$("$bin" --mcs 6000 --seed 3 --lambda-act 0) || bad "control run"
echo "$active"; echo "$still"
disp() { sed -n 's/.*net displacement \([0-9.]*\) sites.*/\1/p' <<< "$1"; }
persistence() { sed -n 's/.*P = \([0-9.e+-]*\) MCS.*/\1/p' <<< "$1"; }
awk -v d="$(disp "$active")" 'BEGIN{exit !(d > 200)}' && ok "Act cell migrates (net displacement $(disp "$active") sites)" || bad "Act cell displacement"
awk -v d="$(disp "$still")" 'BEGIN{exit !(d < 40)}' && ok "without activity it jitters ($(disp "$still") sites)" || bad "control displacement"
awk -v p="$(persistence "$active")" 'BEGIN{exit !(p > 100)}' && ok "persistence time P = $(persistence "$active") MCS" || bad "persistence"
grep -q "volume 50[0-9]\|volume 49[0-9]" <<< "$active" && ok "volume near its target 500" || bad "volume"
walker=$("$bin" --model persistence --lambda-dir 100 --mcs 6000 --seed 3) || bad "persistent run"
echo "$walker"
awk -v d="$(disp "$walker")" 'BEGIN{exit !(d > 40)}' && ok "a persistent walker migrates too ($(disp "$walker") sites)" || bad "persistent walker"
finish
