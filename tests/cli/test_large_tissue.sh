#!/usr/bin/env bash
# examples/070-large-tissue at a small size: the parallel sweep of a box filled with cells on 2
# threads writes sorting.csv (the like-like share rising from its random start) and the two
# sections; 2 subdomains on 1 thread give the same share, row for row, and the same pictures.
# usage: test_large_tissue.sh 070-large-tissue
set -uo pipefail
bin=$1
source "$(dirname "$0")/common.sh"
"$bin" --side 48 --mcs 40 --every 10 --threads 2 --out "$work/two" > "$work/two.log" || bad "070 on 2 threads: $(tail -1 "$work/two.log")"
"$bin" --side 48 --mcs 40 --every 10 --threads 1 --subdomains 2 --out "$work/one" > "$work/one.log" || bad "070 on 1 thread"
grep -q "1728 cells, 1 x 1 x 2 subdomains, 2 colours on 2 thread(s)" "$work/two.log" && ok "48^3 filled with 4^3 cubes: 1728 cells, 2 subdomains" \
  || bad "070 log: $(head -1 "$work/two.log")"
[[ $(wc -l < "$work/two/sorting.csv") -eq 6 ]] && ok "sorting.csv: MCS 0 and every 10 MCS" || bad "sorting.csv rows: $(wc -l < "$work/two/sorting.csv")"
cut -d, -f1,2 "$work/two/sorting.csv" > "$work/a.csv"
cut -d, -f1,2 "$work/one/sorting.csv" > "$work/b.csv"
cmp -s "$work/a.csv" "$work/b.csv" && cmp -s "$work/two/section_mcs_40.png" "$work/one/section_mcs_40.png" \
  && ok "the same like-like shares and sections on 1 and 2 threads" || bad "070 depends on the threads"
awk -F, 'NR == 2 {a = $2} END {exit !($2 > a + 0.02)}' "$work/two/sorting.csv" && ok "the like-like share rises: $(sed -n 2p "$work/a.csv") -> $(tail -1 "$work/a.csv")" \
  || bad "no sorting: $(cat "$work/a.csv" | tr '\n' ' ')"
[[ -s "$work/two/section_mcs_0.png" ]] && grep -q "bytes per site" "$work/two.log" && ok "sections and the memory per site reported" || bad "070 outputs"
finish
