#!/usr/bin/env bash
# `cellpotts run MODEL` for model files: CompuCell3D's own cellsort_2D.xml runs unmodified and
# sorts (the like-like share of cell-cell bonds rises from ~0.5, the Condensing cells leave the
# medium); its TOML conversion runs to the same bytes; cellsort_3D.xml and the example TOML models
# run; a run killed with SIGKILL resumes to the same bytes; bad files exit 2 naming file and line.
set -uo pipefail
bin=$1
root=$2  # the source tree
source "$(dirname "$0")/common.sh"
xml2="$root/tests/data/cc3d/cellsort_2D.xml"

# CompuCell3D's demo as it ships: 10 000 MCS at T = 10, then its 10 Anneal MCS at T = 0.
"$bin" --log-level warn run "$xml2" --out "$work/x2" || bad "cellsort_2D.xml"
csv="$work/x2/contacts.csv"
head -1 "$csv" | grep -q "^mcs,medium-medium,medium-Condensing,medium-NonCondensing,Condensing-Condensing,Condensing-NonCondensing,NonCondensing-NonCondensing$" \
  && ok "contacts.csv: bonds by type pair" || bad "contacts header: $(head -1 "$csv")"
share() { awk -F, -v row="$1" 'NR == row {printf "%.3f", ($5 + $7) / ($5 + $6 + $7)}' "$csv"; }
s0=$(share 2)
s1=$(share "$(wc -l < "$csv")")
awk -v a="$s0" -v b="$s1" 'BEGIN{exit !(a > 0.4 && a < 0.6 && b > 0.7)}' && ok "sorted: like-like share $s0 -> $s1" || bad "like-like share $s0 -> $s1"
read -r cm0 < <(awk -F, 'NR == 2 {print $3}' "$csv")
read -r cm ncm < <(tail -1 "$csv" | awk -F, '{print $3, $4}')
[[ "$cm0" -gt 100 && $((cm * 20)) -le "$ncm" ]] && ok "Condensing cells enveloped (medium bonds: Condensing $cm0 -> $cm, NonCondensing $ncm)" \
  || bad "engulfment ($cm0 -> $cm, $ncm)"
grep -q '"mcs": 10010' "$work/x2/summary.json" && grep -q '"cells": 193' "$work/x2/summary.json" \
  && ok "10 000 MCS + 10 anneal MCS, 193 cells" || bad "summary: $(cat "$work/x2/summary.json")"
[[ -s "$work/x2/frames/mcs_10010.png" && -s "$work/x2/frames/mcs_10010.vti" ]] && ok "final frame (PNG, VTI)" || bad "frames"
awk -F, 'NR > 1 && $1 == 10000 {n++} END {exit !(n == 193)}' "$work/x2/cells.csv" && ok "cells.csv: 193 rows at MCS 10000" || bad "cells.csv"

# The same model converted to TOML runs to the same bytes.
"$bin" convert "$xml2" "$work/c2.toml" > /dev/null || bad "convert"
"$bin" --log-level warn run "$work/c2.toml" --out "$work/t2" || bad "converted run"
cmp -s "$work/x2/cells.csv" "$work/t2/cells.csv" && cmp -s "$work/x2/contacts.csv" "$work/t2/contacts.csv" \
  && ok "the converted TOML model gives the XML's outputs, byte for byte" || bad "converted run differs"
"$bin" convert "$xml2" "$work/c2.toml" > /dev/null 2>&1 && bad "convert overwrote a file" || ok "convert never overwrites"

# 3D (100³, 2 103 cells) and the example models run.
"$bin" --log-level warn run "$root/tests/data/cc3d/cellsort_3D.xml" --out "$work/x3" --steps 10 --set output.frame_every=0 \
  && grep -q '"cells": 2103' "$work/x3/summary.json" && ok "cellsort_3D.xml: 2 103 cells, 10 MCS + 10 anneal" || bad "cellsort_3D.xml"
for m in cellsort_2d cellsort_3d; do
  "$bin" --log-level warn run "$root/examples/models/$m.toml" --out "$work/$m" --steps 20 --set output.frame_every=10 \
    && [[ -s "$work/$m/frames/mcs_20.png" ]] && ok "examples/models/$m.toml runs" || bad "examples/models/$m.toml"
done
# The large tissue's file at 48³ (1 728 cells; its own 224³ is the demonstration, docs/benchmarks.md).
"$bin" --log-level warn run "$root/examples/models/large_tissue_3d.toml" --out "$work/large" --steps 4 --set 'potts.dimensions=[48, 48, 48]' \
  --set 'initializers.0.box_max=[48, 48, 48]' && grep -q '"cells": 1728' "$work/large/summary.json" && [[ -s "$work/large/frames/mcs_4.png" ]] \
  && ok "examples/models/large_tissue_3d.toml runs (at 48³)" || bad "examples/models/large_tissue_3d.toml"

# Rules: the growing, dividing tissue grows from its blob and its cells divide.
"$bin" --log-level warn run "$root/examples/models/growing_tissue.toml" --out "$work/grow" || bad "growing_tissue.toml"
n0=$(awk -F, 'NR > 1 && $1 == 0' "$work/grow/cells.csv" | wc -l)
n1=$(grep -o '"cells": [0-9]*' "$work/grow/summary.json" | grep -o '[0-9]*$')
[[ "$n0" -gt 10 && "$n1" -gt $((2 * n0)) ]] && ok "growing_tissue.toml: $n0 cells -> $n1 after 2 000 MCS of growth and division" || bad "growth ($n0 -> $n1)"
# cells.csv's columns and followed types are the modeller's choice.
"$bin" --log-level warn run "$root/examples/models/growing_tissue.toml" --set 'output.cell_columns=["volume","target_volume","neighbours","medium_contact","centre","surface"]' \
  --set 'output.cell_types=["Dividing"]' --set output.frame_every=0 --set potts.steps=200 --out "$work/cols" \
  && [[ $(head -1 "$work/cols/cells.csv") == "mcs,cell,type,volume,target_volume,neighbours,medium_contact,x,y,surface" ]] \
  && [[ $(tail -n +2 "$work/cols/cells.csv" | cut -d, -f3 | sort -u) == "Dividing" ]] \
  && awk -F, 'NR > 1 && ($6 < 0 || $7 < 0 || $7 > 4 * $4 || $10 < $7 || $10 <= 0 || $10 > 4 * $4) {bad = 1} END {exit bad}' "$work/cols/cells.csv" \
  && ok "output.cell_columns / cell_types: the chosen columns, the Dividing cells only" || bad "chosen cells.csv columns"
out=$("$bin" run "$root/examples/models/growing_tissue.toml" --set 'output.cell_columns=["volume","bogus"]' --out "$work/cx" 2>&1)
[[ $? -eq 2 && "$out" == *"'output.cell_columns' = \"bogus\": not an allowed value"* && ! -e "$work/cx/cells.csv" ]] \
  && ok "an undeclared cells.csv column is refused before anything is written" || bad "bad column: $out"
# A stop condition ends the run early as a completed one ends (CompuCell3D's stopSimulation()).
"$bin" --log-level warn run "$root/examples/models/growing_tissue.toml" --set stop.max_cells=60 --set output.frame_every=0 --out "$work/stop" \
  && grep -q '"status": "stopped: 6[0-9] cells >= stop.max_cells = 60"' "$work/stop/summary.json" \
  && stop_mcs=$(sed -n 's/.*"mcs": \([0-9]*\).*/\1/p' "$work/stop/summary.json") && ((stop_mcs < 2000)) \
  && [[ $(tail -1 "$work/stop/cells.csv" | cut -d, -f1) == "$stop_mcs" && -s "$work/stop/frames/mcs_$stop_mcs.png" ]] \
  && "$bin" run --resume "$work/stop" | grep -q "nothing to resume" \
  && ok "stop.max_cells: stopped at MCS $stop_mcs with its final row and frame; a resume has nothing to do" || bad "stop condition"

# A field: the Mobile cells climb the Source cells' attractant (lambda > 0 attracts).
"$bin" --log-level warn run "$root/examples/models/chemotaxis_2d.toml" --out "$work/chemo" || bad "chemotaxis_2d.toml"
read -r x0 x1 < <(awk -F, '$3 == "Mobile" {s[$1] += $5; n[$1]++} END {printf "%.1f %.1f\n", s[0] / n[0], s[3000] / n[3000]}' "$work/chemo/cells.csv")
awk -v a="$x0" -v b="$x1" 'BEGIN{exit !(a - b > 30)}' && grep -q 'Name="attractant"' "$work/chemo/frames/mcs_3000.vti" \
  && ok "chemotaxis_2d.toml: the Mobile cells move up the gradient (mean x $x0 -> $x1); the field is in the VTI" || bad "chemotaxis (x $x0 -> $x1)"

# Cells with a nucleus (PIF clusters, internal J) and two fields (an attractant taken up by the
# cytoplasm, a repellent it secretes): they climb the attractant and keep their nuclei inside.
"$bin" --log-level warn run "$root/examples/models/nucleated_cells_2d.toml" --out "$work/nuc" --set output.frame_every=0 \
  || bad "nucleated_cells_2d.toml"
read -r x0 x1 share n1 < <(awk -F, '$3 == "Cytoplasm" {s[$1] += $7; n[$1]++} $3 == "Nucleus" && $1 == 3000 {m += $6 / $5; k++}
  END {printf "%.1f %.1f %.3f %d\n", s[0] / n[0], s[3000] / n[3000], m / k, n[3000] + k}' "$work/nuc/cells.csv")
awk -v a="$x0" -v b="$x1" -v s="$share" -v n="$n1" 'BEGIN{exit !(a - b > 30 && s < 0.2 && n == 16)}' \
  && grep -q 'Name="repellent"' "$work/nuc/frames/mcs_3000.vti" \
  && ok "nucleated_cells_2d.toml: the cells climb the attractant (mean x $x0 -> $x1), nuclei inside (medium share $share), 16 compartments; both fields in the VTI" \
  || bad "nucleated cells (x $x0 -> $x1, nucleus medium share $share, $n1 compartments)"

# The Act cell as a model file is examples/040-act-cell-2d.cpp's model, site for site: the same
# track (040 prints 6 significant digits; the centres agree to that).
if [[ -n "${ACT_EXAMPLE:-}" && -x "$ACT_EXAMPLE" ]]; then
  "$ACT_EXAMPLE" --mcs 1500 --out "$work/act-track.csv" > /dev/null || bad "040-act-cell-2d"
  "$bin" --log-level warn run "$root/examples/models/act_cell_2d.toml" --out "$work/act" --steps 1500 --set output.frame_every=0 || bad "act_cell_2d.toml"
  awk -F, 'NR == FNR { if (FNR > 1) { x[$2] = $3; y[$2] = $4 }; next }
           FNR > 1 && ($1 in x) { n++; d = ($5 - x[$1]) ^ 2 + ($6 - y[$1]) ^ 2; if (d > m) m = d }
           END { printf "%d %.3g\n", n, sqrt(m) }' "$work/act-track.csv" "$work/act/cells.csv" > "$work/act-cmp.txt"
  read -r n dmax < "$work/act-cmp.txt"
  [[ "$n" -eq 201 ]] && awk -v d="$dmax" 'BEGIN{exit !(d < 1e-3)}' \
    && ok "act_cell_2d.toml = examples/040-act-cell-2d: $n track points, largest centre difference $dmax" || bad "Act cell: $n points, largest difference $dmax"
fi

# Killed with SIGKILL mid-run and resumed: the outputs of an uninterrupted run, byte for byte.
opts=(--steps 20000 --seed 3 --set output.checkpoint_every=500 --set output.frame_every=5000)
"$bin" --log-level warn run "$root/examples/models/cellsort_2d.toml" "${opts[@]}" --out "$work/ref" || bad "reference run"
# killed_mid_run DIR SECONDS COMMAND...: starts COMMAND, kills it with SIGKILL SECONDS after DIR's first
# checkpoint; true when it died before finishing (a checkpoint, no cells.csv).
killed_mid_run() {
  local dir=$1 after=$2 pid
  shift 2
  "$@" &
  pid=$!
  for _ in $(seq 1 1000); do [[ -s "$dir/checkpoint.bin" ]] && break; sleep 0.01; done
  sleep "$after"
  kill -9 "$pid" 2> /dev/null
  wait "$pid" 2> /dev/null
  [[ ! -e "$dir/cells.csv" && -s "$dir/checkpoint.bin" ]]
}
# same_outputs A B [--not-model]: cells.csv, contacts.csv, frames.pvd, model.toml (not with
# --not-model: it records the threads) and every frame of A equal B's.
same_outputs() {
  local f same=0 model=model.toml
  [[ ${3-} == --not-model ]] && model=
  for f in cells.csv contacts.csv frames.pvd $model $(cd "$1" && ls frames/*); do
    cmp -s "$1/$f" "$2/$f" || { same=1; echo "  differs: $f"; }
  done
  return $same
}
killed_mid_run "$work/killed" 0.3 "$bin" --log-level warn run "$root/examples/models/cellsort_2d.toml" "${opts[@]}" --out "$work/killed" \
  && ok "killed mid-run" || bad "the run was not killed mid-run"
"$bin" run "$root/examples/models/cellsort_2d.toml" --out "$work/killed" > /dev/null 2>&1 && bad "a second run into a used folder" || ok "a used folder is refused"
"$bin" run --resume "$work/killed" > "$work/resume.log" 2>&1 || bad "resume (exit $?)"
grep -q "resumed at MCS" "$work/resume.log" || bad "resume: $(tail -1 "$work/resume.log")"
same_outputs "$work/ref" "$work/killed" && ok "resumed after kill -9: cells.csv, contacts.csv and every frame identical" || bad "resumed run differs"
"$bin" run --resume "$work/killed" > "$work/again.log" 2>&1 && grep -q "complete" "$work/again.log" && ok "resuming a finished run says so" || bad "resume of a finished run"
# potts.uniform_draws: serial is the stream of runs before the key, another than the default lanes'
# (a run folder whose model.toml lacks the key resumes serially: tests/model/test_model_file.cpp).
"$bin" --log-level warn run "$root/examples/models/cellsort_2d.toml" "${opts[@]}" --set potts.uniform_draws=serial --out "$work/sref" || bad "serial run"
grep -q '^uniform_draws = "serial"$' "$work/sref/model.toml" && grep -q '^uniform_draws = "lanes"$' "$work/ref/model.toml" \
  && ! cmp -s "$work/ref/cells.csv" "$work/sref/cells.csv" && ok "potts.uniform_draws: lanes (the default) and serial, two streams" \
  || bad "potts.uniform_draws: $(grep uniform_draws "$work/ref/model.toml" "$work/sref/model.toml")"

# The parallel sweep: 2 subdomains on 2 threads or on 1 give the same bytes; a run on 2 threads
# killed with SIGKILL and resumed on 1 thread (--resume DIR --threads 1) ends as the uninterrupted one.
popts=(--steps 6000 --seed 4 --set output.checkpoint_every=300 --set output.frame_every=3000)
"$bin" --log-level warn run "$root/examples/models/cellsort_2d.toml" "${popts[@]}" --threads 2 --out "$work/p2" || bad "run --threads 2"
"$bin" --log-level warn run "$root/examples/models/cellsort_2d.toml" "${popts[@]}" --set potts.subdomains=2 --out "$work/p1" || bad "run, 2 subdomains on 1 thread"
grep -q "^threads = 2$" "$work/p2/model.toml" && grep -q "^subdomains = 2$" "$work/p2/model.toml" && ok "model.toml records threads and subdomains" \
  || bad "model.toml: $(grep -E 'threads|subdomains' "$work/p2/model.toml")"
cmp -s "$work/p1/cells.csv" "$work/p2/cells.csv" && cmp -s "$work/p1/contacts.csv" "$work/p2/contacts.csv" \
  && ok "2 subdomains: 1 thread and 2 threads give the same cells.csv and contacts.csv" || bad "the output depends on the threads"
killed_mid_run "$work/pk" 0.2 "$bin" --log-level warn run "$root/examples/models/cellsort_2d.toml" "${popts[@]}" --threads 2 --out "$work/pk" \
  && ok "parallel run killed mid-run" || bad "the parallel run was not killed mid-run"
"$bin" run --resume "$work/pk" --threads 1 > "$work/presume.log" 2>&1 || bad "resume --threads 1 (exit $?): $(tail -1 "$work/presume.log")"
same_outputs "$work/p2" "$work/pk" && ok "killed on 2 threads, resumed on 1: every output identical" || bad "the resumed parallel run differs"
# A tissue with a field whose sources are dense (the medium secretes, the cells take up):
# on 2 threads its rows and sources are shared out (by rows), on 1 thread the sources are listed
# from the members; the environment's members change per block. Every output and frame (the
# field included) is the same, and a run killed on 2 threads resumes on 1 to the same bytes.
cat > "$work/field.toml" << 'MODEL'
[model]
name = "field-threads"
conventions = "compucell3d"
[potts]
dimensions = [64, 48]
temperature = 10
copy_order = 2
steps = 1200
seed = 3
subdomains = 2
[[cell_types]]
name = "Mobile"
volume = { target = 25, lambda = 2 }
[contact]
order = 2
energies = [["Medium", "Mobile", 10], ["Mobile", "Mobile", 14]]
[field]
name = "signal"
diffusion = 0.5
decay = 0.001
secretion = [{ type = "Medium", rate = 0.02 }]
uptake = [{ type = "Mobile", max = 0.01, relative = 0.1 }]
chemotaxis = [{ type = "Mobile", lambda = 30, towards = ["Medium"] }]
[[initializers]]
kind = "uniform"
box_min = [10, 10]
box_max = [54, 38]
width = 5
types = ["Mobile"]
[output]
record_every = 100
frame_every = 400
checkpoint_every = 100
MODEL
"$bin" --log-level warn run "$work/field.toml" --threads 2 --out "$work/f2" || bad "field model on 2 threads"
"$bin" --log-level warn run "$work/field.toml" --threads 1 --out "$work/f1" || bad "field model on 1 thread"
[[ $(ls "$work/f2/frames/"*.vti | wc -l) -ge 3 ]] && same_outputs "$work/f1" "$work/f2" --not-model \
  && ok "a field with dense sources: 1 and 2 threads give the same cells, contacts and frames" || bad "field model: the output depends on the threads"
killed_mid_run "$work/fk" 0.1 "$bin" --log-level warn run "$work/field.toml" --threads 2 --out "$work/fk" \
  && ok "field model killed mid-run" || bad "the field model was not killed mid-run"
"$bin" run --resume "$work/fk" --threads 1 > "$work/fresume.log" 2>&1 || bad "field model resume --threads 1 (exit $?): $(tail -1 "$work/fresume.log")"
same_outputs "$work/f2" "$work/fk" && ok "field model killed on 2 threads, resumed on 1: every output identical" || bad "the resumed field model differs"
# potts.label_bits: 32-bit labels give the same run (the frames' label arrays are UInt32, their pictures the same).
"$bin" --log-level warn run "$work/field.toml" --threads 2 --set potts.label_bits=32 --out "$work/w2" || bad "field model, 32-bit labels"
same=0
for f in cells.csv contacts.csv $(cd "$work/f2" && ls frames/*.png); do cmp -s "$work/f2/$f" "$work/w2/$f" || { same=1; echo "  differs: $f"; }; done
grep -q 'type="UInt32" Name="label"' "$work/w2/frames/mcs_0.vti" && grep -q 'type="UInt16" Name="label"' "$work/f2/frames/mcs_0.vti" && [[ $same == 0 ]] \
  && ok "32-bit labels: the same cells, contacts and pictures as 16-bit ones" || bad "the output depends on the label width"
killed_mid_run "$work/wk" 0.1 "$bin" --log-level warn run "$work/field.toml" --threads 2 --set potts.label_bits=32 --out "$work/wk" \
  && "$bin" run --resume "$work/wk" > "$work/wresume.log" 2>&1 && same_outputs "$work/w2" "$work/wk" \
  && ok "32-bit labels: killed mid-run, resumed to the same bytes" || bad "the resumed 32-bit run differs: $(tail -1 "$work/wresume.log")"
# More cells than 16 bits hold: the automatic width is 32.
"$bin" run "$root/examples/models/cellsort_2d.toml" --out "$work/many" --steps 2 --set 'potts.dimensions=[600, 600]' \
  --set 'initializers.0.centre=[300, 300]' --set initializers.0.radius=300 --set initializers.0.width=2 \
  --set output.frame_every=0 > "$work/many.log" 2>&1 || bad "70 000 cells (exit $?): $(tail -1 "$work/many.log")"
rows=$(grep -c '^0,' "$work/many/cells.csv")
[[ $rows -gt 65534 ]] && grep -q "32-bit labels" "$work/many.log" && grep -q "label_bits = 32" "$work/many/model.toml" \
  && ok "$rows cells from a model file: 32-bit labels chosen, every cell in cells.csv" || bad "more cells than 16 bits: $rows rows at MCS 0"
err=$("$bin" run "$root/examples/models/cellsort_2d.toml" --out "$work/p1000" --set potts.subdomains=1000 2>&1); code=$?
[[ $code == 2 && "$err" == *"subdomains"* && ! -e "$work/p1000" ]] && ok "too many subdomains: exit 2 naming potts.subdomains, nothing written" \
  || bad "subdomains=1000: exit $code: $err"
err=$("$bin" run "$root/examples/models/cellsort_2d.toml" --out "$work/p0" --threads 0 2>&1); code=$?
[[ $code == 2 && "$err" == *"threads"* ]] && ok "--threads 0: exit 2 naming threads" || bad "--threads 0: exit $code: $err"

# Bad files: exit 2, file and line named, nothing written.
printf '[model]\nname = "x"\n[potts]\ndimensions = [20, 20]\ntemprature = 3\n' > "$work/bad.toml"
err=$("$bin" run "$work/bad.toml" --out "$work/bad" 2>&1); code=$?
[[ $code -eq 2 && "$err" == *"bad.toml:5: unknown key 'potts.temprature'"* && ! -e "$work/bad" ]] && ok "a misspelt key: exit 2, $err" || bad "misspelt key (exit $code: $err)"
sed 's/<Plugin Name="Contact">/<Plugin Name="ExternalPotential"\/><Plugin Name="Contact">/' "$xml2" > "$work/bad.xml"
err=$("$bin" run "$work/bad.xml" --out "$work/badx" 2>&1); code=$?
[[ $code -eq 2 && "$err" == *"bad.xml:23: <Plugin>: the plugin \"ExternalPotential\" is not supported"* && ! -e "$work/badx" ]] \
  && ok "an unsupported CompuCell3D plugin: exit 2, named with its line" || bad "unsupported plugin (exit $code: $err)"
"$bin" run "$xml2" --out "$work/y" --set potts.temperature=nan > /dev/null 2>&1; [[ $? -eq 2 ]] && ok "--set potts.temperature=nan refused" || bad "NaN override"
err=$("$bin" run "$root/examples/models/cellsort_3d.toml" --out "$work/huge" --set 'potts.dimensions=[60000, 60000, 60000]' 2>&1); code=$?
[[ $code -eq 2 && "$err" == *"dimensions: geometry: lattice too large"* && ! -e "$work/huge" ]] && ok "a lattice beyond a site index: exit 2, $err" || bad "huge lattice (exit $code: $err)"
# 10 000 x 10 000 x 16: 2e9 storage sites fit a site index, not this machine (about 24 GB for the per-site arrays).
err=$("$bin" run "$root/examples/models/cellsort_3d.toml" --out "$work/big" --set 'potts.dimensions=[10000, 10000, 16]' --set 'initializers.0.centre=[50, 50, 8]' --set initializers.0.radius=6 2>&1); code=$?
[[ $code -eq 2 && "$err" == *"potts.dimensions: the lattice"*"MiB"* && ! -e "$work/big" ]] && ok "a lattice beyond the memory: exit 2, $err" || bad "big lattice (exit $code: $err)"
"$bin" run --help-model-keys > "$work/keys.txt" && grep -q "LambdaVolume" "$work/keys.txt" && grep -q 'kind = "division"' "$work/keys.txt" && ok "--help-model-keys names CompuCell3D's keys" || bad "--help-model-keys"
# The kinds of model: the commands dispatch on the registry (lib/cli/model_kinds.hpp).
"$bin" --help > "$work/help.txt" && grep -q "^  tissue" "$work/help.txt" && grep -q "^  crawling_cell" "$work/help.txt" \
  && grep -q "^  presets" "$work/help.txt" && ok "cellpotts --help lists the kinds and the kinds' commands" || bad "--help: $(cat "$work/help.txt")"
err=$("$bin" analyze "$work/x2" --out "$work/an-tissue" 2>&1); code=$?
[[ $code -eq 2 && "$err" == *"tissue run"*"--tracks"* && ! -e "$work/an-tissue" ]] && ok "analyze of a tissue run folder points to --tracks" || bad "analyze tissue folder (exit $code: $err)"
finish
