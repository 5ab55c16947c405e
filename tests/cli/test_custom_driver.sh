#!/usr/bin/env bash
# examples/060-custom-driver: a user's observers on the driver — a polarization/speed row every
# K MCS, a trajectory with the cell's surface, the detachment stop wired in.
set -uo pipefail
bin=$1
source "$(dirname "$0")/common.sh"
cd "$work" || exit 1
"$bin" --mcs 600 --every 100 --radius 8 > rows.csv 2> log.txt || bad "run"
[[ $(head -1 rows.csv) == "mcs,polarization_LB,speed" && $(wc -l < rows.csv) -eq 7 ]] && ok "6 observer rows" || bad "rows: $(cat rows.csv)"
awk -F, 'NR > 1 && !($2 >= 0 && $3 >= 0 && $3 < 1) {exit 1}' rows.csv && ok "polarization and speed in range" || bad "values"
grep -q "completed at MCS 600" log.txt && ok "ran to the end" || bad "$(cat log.txt)"
read -r header < trajectory.csv
[[ "$header" == "mcs,V_cell,x_cell,y_cell,z_cell,S_cell" ]] && ok "trajectory with the surface column" || bad "header $header"
# The cell's surface: more than a sphere's of the same volume (a flat cell on a substrate), far
# less than the volume's face count.
awk -F, 'NR > 1 { if (!($6 > 4.83 * $2 ^ (2 / 3) && $6 < 6 * $2)) exit 1 }' trajectory.csv && ok "surfaces between the sphere's and 6 V" || bad "surfaces"
[[ $(wc -l < trajectory.csv) -eq 8 ]] && ok "7 trajectory rows (MCS 0 and every 100)" || bad "trajectory rows"
"$bin" --every 0 > /dev/null 2>&1 && bad "--every 0 accepted" || ok "--every 0 refused"
finish
