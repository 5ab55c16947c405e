#!/usr/bin/env bash
# examples/030-cell-sorting-2d: the like-like share of cell-cell contacts rises from its random
# start (~0.5) to a plateau; the Condensing cells end enveloped (their contact with medium, ~190
# bonds at the start, falls below 1 % of the NonCondensing cells', which keep it: Graner & Glazier's engulfment order); frames are written by the
# generic writers (.vti, .png, .pvd); a run killed with SIGKILL resumes from its checkpoint to
# the same bytes; in 3D the same order sets in.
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
# Checkpoints through the generic sections: killed with SIGKILL mid-run and resumed, the run's
# outputs are the uninterrupted run's, byte for byte.
opts=(--mcs 20000 --seed 2 --every 100 --checkpoint-every 500)
"$bin" "${opts[@]}" --out "$work/ref" > /dev/null || bad "reference run"
"$bin" "${opts[@]}" --out "$work/killed" > /dev/null &
pid=$!
for _ in $(seq 1 1000); do [[ -s "$work/killed/checkpoint.bin" ]] && break; sleep 0.01; done
sleep 0.2
kill -9 "$pid" 2> /dev/null
wait "$pid" 2> /dev/null
rows=$(wc -l < "$work/killed/contacts.csv.part" 2> /dev/null || echo 0)
[[ ! -e "$work/killed/contacts.csv" && -s "$work/killed/checkpoint.bin" ]] && ok "killed mid-run ($rows rows written)" || bad "the run was not killed mid-run"
"$bin" --mcs 100 --out "$work/killed" > /dev/null 2>&1 && bad "a second run into a used folder" || ok "a used folder is refused"
"$bin" --resume "$work/killed" | grep -q "resumed at MCS" || bad "resume"
same=1
for f in contacts.csv sorting.pvd $(cd "$work/ref" && ls frames/*); do cmp -s "$work/ref/$f" "$work/killed/$f" || { same=0; echo "  differs: $f"; }; done
[[ $same == 1 ]] && ok "resumed after kill -9: contacts.csv, sorting.pvd and all $(ls "$work/ref/frames" | wc -l) frames identical to the uninterrupted run" || bad "resumed run differs"
cp "$work/ref/checkpoint.bin" "$work/bad.bin"
# Flip every bit of byte 5000 (writing a fixed value could leave it as it was).
byte=$(od -An -tu1 -j5000 -N1 "$work/bad.bin" | tr -d ' ')
printf "\\x$(printf %02x $((255 - byte)))" | dd of="$work/bad.bin" bs=1 seek=5000 conv=notrunc 2> /dev/null
cmp -s "$work/bad.bin" "$work/ref/checkpoint.bin" && bad "the damaged checkpoint is unchanged"
mkdir -p "$work/corrupt" && mv "$work/bad.bin" "$work/corrupt/checkpoint.bin"
err=$("$bin" --resume "$work/corrupt" 2>&1); code=$?
[[ $code -ne 0 && "$err" == *"corrupt/checkpoint.bin"* ]] && ok "a corrupt checkpoint: exit $code, $err" || bad "corrupt checkpoint (exit $code: $err)"
# 3D (40³, 147 cells): the same order sets in — like-like share up, Condensing cells leave the surface.
"$bin" --dim 3 --mcs 3000 --every 500 --seed 1 --out "$work/cs3" || bad "3D run"
csv3="$work/cs3/contacts.csv"
read -r s0 cm0 ncm0 < <(awk -F, 'NR == 2 {print $2, $3, $4}' "$csv3")
read -r s1 cm1 ncm1 < <(tail -1 "$csv3" | awk -F, '{print $2, $3, $4}')
awk -v a="$s0" -v b="$s1" 'BEGIN{exit !(b > a + 0.03)}' && ok "3D: like-like share $s0 -> $s1" || bad "3D like-like ($s0 -> $s1)"
awk -v a="$cm0" -v b="$cm1" -v c="$ncm0" -v d="$ncm1" 'BEGIN{exit !(b < a / 2 && d > c)}' \
  && ok "3D: Condensing contact with medium $cm0 -> $cm1, NonCondensing $ncm0 -> $ncm1 (engulfment under way)" || bad "3D engulfment"
finish
