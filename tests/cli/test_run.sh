#!/usr/bin/env bash
# End-to-end tests of `cellpotts run`: outputs, reproducibility, bad input, and resume after
# SIGKILL at random moments (trajectory.csv byte-identical to an uninterrupted run).
# usage: test_run.sh PATH/TO/cellpotts
set -uo pipefail
bin=$1
source "$(dirname "$0")/common.sh"
small=(--set cell.radius=10 --set lattice.lx=48 --set lattice.ly=48 --set record_every=10 --set checkpoint_every=100 --set snapshot_every=0)

# --- outputs ---------------------------------------------------------------------------
"$bin" --log-level warn run --out "$work/a" --mcs 400 --seed 5 "${small[@]}" && ok "a small run completes" || bad "a small run completes"
for f in trajectory.csv config.toml summary.json checkpoint.bin snapshots/mcs_000000400.png snapshots/mcs_000000400.vti; do
  [[ -s "$work/a/$f" ]] && ok "output $f" || bad "output $f"
done
[[ ! -e "$work/a/trajectory.csv.part" ]] && ok "no partial trajectory left" || bad "no partial trajectory left"
head -1 "$work/a/trajectory.csv" | grep -q '^mcs,V_nucleus,x_nucleus,y_nucleus,z_nucleus,V_cytoplasm,.*,V_cell,x_cell,y_cell,z_cell$' \
  && ok "trajectory header" || bad "trajectory header"
[[ $(wc -l < "$work/a/trajectory.csv") -eq 42 ]] && ok "one row every 10 MCS plus MCS 0" || bad "row count"
grep -q '"status": "completed"' "$work/a/summary.json" && ok "summary status" || bad "summary status"
grep -q '^variant = "cc3d"' "$work/a/config.toml" && grep -q '^seed = 5' "$work/a/config.toml" && ok "resolved config" || bad "resolved config"
head -c 8 "$work/a/snapshots/mcs_000000400.png" | od -An -c | grep -q 'P   N   G' && ok "snapshot is a PNG" || bad "snapshot is a PNG"
grep -q '<VTKFile type="ImageData"' "$work/a/snapshots/mcs_000000400.vti" && ok "snapshot is VTK image data" || bad "vti"

# --- reproducibility ---------------------------------------------------------------------
"$bin" --log-level warn run --out "$work/b" --mcs 400 --seed 5 "${small[@]}"
"$bin" --log-level warn run --out "$work/c" --mcs 400 --seed 6 "${small[@]}"
cmp -s "$work/a/trajectory.csv" "$work/b/trajectory.csv" && ok "same seed: byte-identical trajectory" || bad "same seed"
! cmp -s "$work/a/trajectory.csv" "$work/c/trajectory.csv" && ok "different seed: different trajectory" || bad "different seed"
# The resolved config reproduces the run on its own.
"$bin" --log-level warn run "$work/a/config.toml" --out "$work/d"
cmp -s "$work/a/trajectory.csv" "$work/d/trajectory.csv" && ok "config.toml alone reproduces the run" || bad "config.toml reproduces"

# --- the paper's cell as a model file ------------------------------------------------------
# examples/models/crawling_cell.toml is the built-in default: the same outputs for the same seed;
# a preset over it is the preset; `batch --model` sweeps any of its keys; config.toml is one too.
cell_file="$(dirname "$0")/../../examples/models/crawling_cell.toml"
"$bin" --log-level warn run "$cell_file" --out "$work/file" --mcs 400 --seed 5 "${small[@]}" \
  && cmp -s "$work/a/trajectory.csv" "$work/file/trajectory.csv" && cmp -s "$work/a/config.toml" "$work/file/config.toml" \
  && ok "crawling_cell.toml is the built-in default (trajectory and config.toml byte-identical)" || bad "crawling_cell.toml = default"
grep -q '^kind = "crawling_cell"' "$work/a/config.toml" && ok "config.toml is a model file of kind crawling_cell" || bad "config.toml kind"
p=(--preset R10-phi0.30-lambda150 --mcs 200 --seed 3 --set lattice.lx=48 --set lattice.ly=48 --set snapshot_every=0)
"$bin" --log-level warn run "$cell_file" "${p[@]}" --out "$work/fp" && "$bin" --log-level warn run "${p[@]}" --out "$work/pp" \
  && cmp -s "$work/fp/trajectory.csv" "$work/pp/trajectory.csv" && ok "a preset over the file is the preset" || bad "file + preset"
"$bin" --log-level warn batch --model "$cell_file" --vary cell.phi=0.2,0.3 --seeds 4 --mcs 200 --jobs 2 --out "$work/mb" \
  --set cell.radius=10 --set lattice.lx=48 --set lattice.ly=48 --set snapshot_every=0 \
  && "$bin" --log-level warn run --out "$work/mb1" --mcs 200 --seed 4 --set cell.radius=10 --set lattice.lx=48 --set lattice.ly=48 \
       --set snapshot_every=0 --set cell.phi=0.3 \
  && cmp -s "$work/mb/cell.phi=0.3/seed-4/trajectory.csv" "$work/mb1/trajectory.csv" \
  && ok "batch --model crawling_cell.toml --vary: each point is its run" || bad "batch --model crawling_cell.toml"
sed 's/^kind = "crawling_cell".*/kind = "crawler"/' "$cell_file" > "$work/badkind.toml"
out=$("$bin" run "$work/badkind.toml" --out "$work/bk" 2>&1); rc=$?
[[ $rc -eq 2 && "$out" == *"model.kind"* && "$out" == *crawling_cell* && ! -e "$work/bk" ]] \
  && ok "an unknown model kind is refused by name (exit 2, nothing written)" || bad "bad kind (rc $rc): $out"

# --- detachment ---------------------------------------------------------------------------
# With no lamellipodium ever created, the C-L contact is 0 from the start: a detachment at MCS 11.
"$bin" --log-level error run --out "$work/det" --mcs 200 "${small[@]}" --set lamellipodium.creation_prefactor=0
rc=$?
[[ $rc -eq 3 ]] && grep -q '"status": "stopped: detachment"' "$work/det/summary.json" \
  && grep -q '{"type": "detachment", "mcs": 11' "$work/det/summary.json" && ok "detachment stops the run (exit 3, event at MCS 11)" \
  || bad "detachment stop (rc $rc)"
[[ $(tail -1 "$work/det/trajectory.csv" | cut -d, -f1) -eq 10 ]] && ok "the trajectory stays on its grid" || bad "trajectory grid after detachment"
"$bin" --log-level error run --out "$work/det2" --mcs 200 "${small[@]}" --set lamellipodium.creation_prefactor=0 --set on_detachment=continue \
  && grep -q '"status": "completed"' "$work/det2/summary.json" && grep -q '"type": "detachment"' "$work/det2/summary.json" \
  && ok "on_detachment = continue: completes and reports the event" || bad "on_detachment continue"

# --- batch: presets x seeds on two cores; a second call finds everything done --------------
batch=(--preset R10-phi0.10-lambda200 --preset R10-phi0.30-lambda150 --seeds 1-2 --jobs 2 --mcs 300
       --set lattice.lx=48 --set lattice.ly=48 --set snapshot_every=0)
"$bin" --log-level warn batch "${batch[@]}" --out "$work/batch" && [[ $(ls "$work"/batch/*/seed-*/trajectory.csv | wc -l) -eq 4 ]] \
  && ok "batch runs every preset x seed" || bad "batch"
cmp -s "$work/batch/R10-phi0.10-lambda200/seed-1/trajectory.csv" <("$bin" --log-level error run --preset R10-phi0.10-lambda200 \
  --seed 1 --mcs 300 --set lattice.lx=48 --set lattice.ly=48 --set snapshot_every=0 --out "$work/batch-one" >/dev/null 2>&1; cat "$work/batch-one/trajectory.csv") \
  && ok "a batch run equals the same single run" || bad "batch run differs from a single run"
out=$("$bin" batch "${batch[@]}" --out "$work/batch" 2>&1)  # captured: grep -q on a pipe could SIGPIPE the writer
[[ "$out" == *"0 runs to do, 4 already complete"* ]] && ok "batch skips finished runs" || bad "batch skip: $out"
out=$("$bin" batch --preset R99 --out "$work/batch2" 2>&1); [[ $? -eq 2 && "$out" == *"unknown preset 'R99'"* && ! -e "$work/batch2" ]] \
  && ok "batch rejects an unknown preset before running anything" || bad "batch bad preset: $out"

# --- bad input -----------------------------------------------------------------------------
expect_error() {  # name, expected substring, args...
  local name=$1 want=$2
  shift 2
  local out rc
  out=$("$bin" run "$@" 2>&1)
  rc=$?
  if [[ $rc -eq 2 && "$out" == *"$want"* ]]; then ok "rejects $name"; else bad "rejects $name (rc $rc): $out"; fi
}
printf 'seed = 1\n[cell]\nradiuss = 10\n' > "$work/typo.toml"
expect_error "an unknown key" "unknown key 'cell.radiuss'" "$work/typo.toml" --out "$work/e1"
printf '[cell]\nradius = "big"\n' > "$work/type.toml"
expect_error "a wrong type" "type.toml:2: key 'cell.radius' = \"big\": not a number" "$work/type.toml" --out "$work/e2"
expect_error "an out-of-range value" "key 'cell.phi' = 1.5: out of range (allowed: a number in [0.01, 0.9])" --set cell.phi=1.5 --out "$work/e3"
expect_error "CC3D's negative Chemotaxis Lambda" "Lambda = -200 is cell.lambda_factin = 200" --set cell.lambda_factin=-200 --out "$work/e3b"
expect_error "a bad choice" "key 'potts.sampler' = \"fast\": not an allowed value (allowed: one of \"pairs\" \"boundary\" \"uniform\" \"auto\")" --set potts.sampler=fast --out "$work/e4"
printf '[cell\nradius = 3\n' > "$work/syntax.toml"
expect_error "a TOML syntax error" "syntax.toml:1" "$work/syntax.toml" --out "$work/e5"
expect_error "an unknown preset" "unknown preset 'R99'" --preset R99 --out "$work/e6"
expect_error "a malformed --set" "expected key=value" --set cell.radius --out "$work/e7"
expect_error "an unknown option" "unknown option '--frobnicate'" --frobnicate --out "$work/e8"
expect_error "a missing --out" "--out DIR is required"
expect_error "a non-numeric --mcs" "--mcs: 'ten'" --mcs ten --out "$work/e9"
expect_error "a missing config file" "nope.toml: cannot open" "$work/nope.toml" --out "$work/e10"
expect_error "a too small lattice" "too small for a cell of radius" --set lattice.lx=20 --out "$work/e11"
expect_error "an integer key given a float" "key 'mcs' = 10.5: not an integer" --set mcs=10.5 --out "$work/e12"
expect_error "reusing a run folder" "already holds a run" --out "$work/a"
expect_error "resuming a completed run" "already complete" --resume "$work/a"
expect_error "resuming a folder that is no run" "no config.toml" --resume "$work"
left=$(ls -d "$work"/e* 2>/dev/null | wc -l)
[[ $left -eq 0 ]] && ok "bad input leaves no output folder" || bad "bad input left $left folders"
"$bin" run --preset R10-phi0.30-lambda150 --out "$work/p" --mcs 0 2>/dev/null && grep -q '^phi = 0.3$' "$work/p/config.toml" \
  && ok "a preset sets phi" || bad "a preset sets phi"

# --- resume after SIGKILL ------------------------------------------------------------------
mid_run=0
resume_args=(--mcs 5000 --seed 9 "${small[@]}" --set checkpoint_every=50)
"$bin" --log-level warn run --out "$work/ref" "${resume_args[@]}"
for k in 1 2 3 4; do
  dir="$work/kill$k"
  "$bin" --log-level warn run --out "$dir" "${resume_args[@]}" &
  pid=$!
  sleep "0.$((RANDOM % 6 + 2))"
  kill -9 "$pid" 2>/dev/null
  wait "$pid" 2>/dev/null
  kills=1
  [[ -e "$dir/trajectory.csv.part" ]] && mid_run=$((mid_run + 1))
  # Kill the resumed run too, once, at another random moment.
  if [[ -e "$dir/checkpoint.bin" && -e "$dir/trajectory.csv.part" ]]; then
    "$bin" --log-level warn run --resume "$dir" &
    pid=$!
    sleep "0.$((RANDOM % 3 + 1))"
    kill -9 "$pid" 2>/dev/null && [[ -e "$dir/trajectory.csv.part" ]] && kills=2
    wait "$pid" 2>/dev/null
  fi
  if [[ -e "$dir/trajectory.csv.part" && -e "$dir/checkpoint.bin" ]]; then
    "$bin" --log-level warn run --resume "$dir"
  elif [[ ! -e "$dir/trajectory.csv" ]]; then
    # Killed before the first checkpoint (or, on a loaded machine, before the trajectory was
    # opened): nothing to resume, start again.
    rm -rf "$dir"
    "$bin" --log-level warn run --out "$dir" "${resume_args[@]}"
  fi
  cmp -s "$work/ref/trajectory.csv" "$dir/trajectory.csv" && ok "resume after $kills SIGKILL(s) (#$k): identical trajectory" \
    || bad "resume after SIGKILL (#$k)"
done
# On a much faster machine a kill can land after the end; at least two must not.
[[ $mid_run -ge 2 ]] && ok "$mid_run of 4 SIGKILLs landed mid-run" || bad "only $mid_run of 4 SIGKILLs landed mid-run"
# SIGINT: a clean stop with exit 130, then a resume.
"$bin" --log-level warn run --out "$work/int" "${resume_args[@]}" &
pid=$!
sleep 0.3
kill -INT "$pid"
wait "$pid"
rc=$?
if [[ $rc -eq 130 ]]; then
  grep -q '"status": "interrupted"' "$work/int/summary.json" && ok "SIGINT stops with exit 130 and a summary" || bad "SIGINT summary"
  "$bin" --log-level warn run --resume "$work/int"
else
  ok "SIGINT arrived after completion (rc $rc)"
fi
cmp -s "$work/ref/trajectory.csv" "$work/int/trajectory.csv" && ok "resume after SIGINT: identical trajectory" || bad "resume after SIGINT"

# Every subcommand answers --help with its usage on stdout, exit 0.
for c in run batch analyze compare theory convert; do
  out=$("$bin" $c --help 2>/dev/null); [[ $? -eq 0 && "$out" == *"usage"* && "$out" == *"cellpotts $c"* ]] && ok "$c --help" || bad "$c --help"
done

finish
