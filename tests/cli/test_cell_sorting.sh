#!/usr/bin/env bash
# examples/030-cell-sorting-2d: the like-like share of cell-cell contacts rises from its random
# start (~0.5) to a plateau; the Condensing cells end enveloped (their contact with medium, ~190
# bonds at the start, falls below 1 % of the NonCondensing cells', which keep it: Graner & Glazier's engulfment order); frames are written by the
# generic writers (.vti, .png, .pvd); in 3D the same order sets in.
set -uo pipefail
bin=$1
source "$(dirname "$0")/common.sh"
"$bin" --mcs 10000 --seed 1 --out "$work/cs" || bad "run"
csv="$work/cs/contacts.csv"
start=$(awk -F, 'NR == 2 {print $2}' "$csv")
at5000=$(awk -F, '$1 == 5000 {print $2}' "$csv")
end=$(tail -1 "$csv" | cut -d, -f2)
awk -v s="$start" 'BEGIN{exit !(s > 0.4 && s < 0.6)}' && ok "random start: like-like share $start" || bad "start $start"
awk -v e="$end" 'BEGIN{exit !(e > 0.7)}' && ok "sorted: like-like share $end" || bad "end $end"
awk -v a="$at5000" -v e="$end" 'BEGIN{exit !(e - a < 0.05 && e >= a - 0.02)}' && ok "plateau: $at5000 at MCS 5000, $end at 10000" || bad "no plateau ($at5000 -> $end)"
read -r cm0 < <(awk -F, 'NR == 2 {print $3}' "$csv")
read -r cm ncm < <(tail -1 "$csv" | awk -F, '{print $3, $4}')
[[ "$cm0" -gt 100 && $((cm * 100)) -le "$ncm" && "$ncm" -gt 200 ]] && ok "Condensing cells enveloped (medium contacts: Condensing $cm0 -> $cm, NonCondensing $ncm)" || bad "engulfment ($cm, $ncm)"
[[ -s "$work/cs/frames/mcs_10000.vti" && -s "$work/cs/frames/mcs_10000.png" ]] && grep -q 'file="frames/mcs_10000.vti"' "$work/cs/sorting.pvd" \
  && ok "frames and the .pvd series written" || bad "frames"
# 3D (40³, 147 cells): the same order sets in — like-like share up, Condensing cells leave the surface.
"$bin" --dim 3 --mcs 3000 --every 500 --seed 1 --out "$work/cs3" || bad "3D run"
csv3="$work/cs3/contacts.csv"
read -r s0 cm0 ncm0 < <(awk -F, 'NR == 2 {print $2, $3, $4}' "$csv3")
read -r s1 cm1 ncm1 < <(tail -1 "$csv3" | awk -F, '{print $2, $3, $4}')
awk -v a="$s0" -v b="$s1" 'BEGIN{exit !(b > a + 0.03)}' && ok "3D: like-like share $s0 -> $s1" || bad "3D like-like ($s0 -> $s1)"
awk -v a="$cm0" -v b="$cm1" -v c="$ncm0" -v d="$ncm1" 'BEGIN{exit !(b < a / 2 && d > c)}' \
  && ok "3D: Condensing contact with medium $cm0 -> $cm1, NonCondensing $ncm0 -> $ncm1 (engulfment under way)" || bad "3D engulfment"
finish
