#!/usr/bin/env bash
# One tissue spread over MPI ranks (`mpirun -np R cellpotts run MODEL`, docs/cluster.md): 4
# subdomains on 1, 2 and 4 ranks (with 1 or 2 threads each) give the one-process run's bytes; a
# 4-rank run killed with SIGKILL and resumed on 2 ranks ends as the uninterrupted one; more ranks
# than subdomains, or a serial model, is refused with exit 2 and nothing written. A dividing
# tissue is spread replicated (every rank the whole model); cellsort_2D and a periodic 3D tissue
# distributed (each rank its planes, rank 0 too: set up by itself, frames and checkpoints written
# from the planes the others send it), with the same bytes and final energy — rows of volumes,
# centres, surfaces and neighbours summed over the ranks too — killed on 4 ranks and resumed on 3
# (each rank reading its share of the checkpoint).
# usage: test_mpi_sweep.sh PATH/TO/cellpotts PATH/TO/mpirun SOURCE_ROOT
set -uo pipefail
bin=$1
mpirun=$2
root=$3
source "$(dirname "$0")/common.sh"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
model="$root/examples/models/growing_tissue.toml"  # division and growth rules between the sweeps
opts=(--steps 600 --seed 2 --set potts.subdomains=4 --set output.checkpoint_every=50 --set output.frame_every=300)
"$bin" --log-level warn run "$model" "${opts[@]}" --out "$work/one" || bad "one process"
# The same outputs; model.toml too, but for its threads line (what --threads sets: not the output).
same() {
  local a=$1 b=$2 f ok=1
  for f in cells.csv contacts.csv frames.pvd $(cd "$a" && ls frames/*); do cmp -s "$a/$f" "$b/$f" || { ok=0; echo "  differs: $f"; }; done
  cmp -s <(grep -v '^threads = ' "$a/model.toml") <(grep -v '^threads = ' "$b/model.toml") || { ok=0; echo "  differs: model.toml"; }
  [[ $ok == 1 ]]
}
# Starts `command... --out DIR` in the background, kills it and every rank with SIGKILL once its
# first checkpoint is written, resumes it on RANKS ranks and compares it with the uninterrupted
# run in WHOLE; the resume's log must say PHRASE too.
# usage: kill_and_resume DIR RANKS WHOLE PHRASE WHAT command...
kill_and_resume() {
  local dir=$1 ranks=$2 whole=$3 phrase=$4 what=$5 pid
  shift 5
  "$@" --out "$dir" &
  pid=$!
  for _ in $(seq 1 2000); do [[ -s "$dir/checkpoint.bin" ]] && break; sleep 0.01; done
  sleep 0.3
  kill -9 "$pid" 2> /dev/null
  pkill -9 -f "run .*--out $dir\$" 2> /dev/null
  wait "$pid" 2> /dev/null
  sleep 0.5
  [[ ! -e "$dir/cells.csv" && -s "$dir/checkpoint.bin" ]] && ok "$what: killed mid-run" || bad "$what: not killed mid-run"
  rm -f "$dir/.lock"
  "$mpirun" -np "$ranks" "$bin" run --resume "$dir" > "$dir.log" 2>&1 || bad "$what: resume on $ranks ranks (exit $?): $(tail -3 "$dir.log")"
  grep -q "resumed at MCS" "$dir.log" && grep -q "$phrase" "$dir.log" && same "$whole" "$dir" \
    && ok "$what: resumed on $ranks ranks, every output identical" || bad "$what: the resumed run differs"
}
for ranks in 1 2 4; do
  "$mpirun" -np "$ranks" "$bin" --log-level warn run "$model" "${opts[@]}" --out "$work/r$ranks" || bad "mpirun -np $ranks (exit $?)"
  same "$work/one" "$work/r$ranks" && ok "$ranks rank(s): the one-process run's outputs, byte for byte" || bad "$ranks ranks differ"
done
"$mpirun" -np 2 "$bin" --log-level warn run "$model" "${opts[@]}" --threads 2 --out "$work/r2t2" || bad "mpirun -np 2 --threads 2"
same "$work/one" "$work/r2t2" && ok "2 ranks x 2 threads: the same bytes" || bad "2 ranks x 2 threads differ"
# 32-bit labels over the ranks (potts.label_bits, as a tissue of more than 65 534 cells takes them).
"$bin" --log-level warn run "$model" "${opts[@]}" --set potts.label_bits=32 --out "$work/wide1" || bad "one process, 32-bit labels"
"$mpirun" -np 2 "$bin" --log-level warn run "$model" "${opts[@]}" --set potts.label_bits=32 --out "$work/wide2" || bad "mpirun -np 2, 32-bit labels"
same "$work/wide1" "$work/wide2" && cmp -s "$work/one/cells.csv" "$work/wide2/cells.csv" \
  && ok "32-bit labels on 2 ranks: the one-process run's bytes, and the 16-bit run's cells" || bad "32-bit labels over MPI differ"
# Killed mid-run on 4 ranks, resumed on 2: the outputs of the uninterrupted one-process run.
long=(--steps 4000 --seed 2 --set potts.subdomains=4 --set output.checkpoint_every=100 --set output.frame_every=2000)
"$bin" --log-level warn run "$model" "${long[@]}" --out "$work/long" || bad "one process, 4000 MCS"
kill_and_resume "$work/killed" 2 "$work/long" "replicated" "4-rank run" "$mpirun" -np 4 "$bin" --log-level warn run "$model" "${long[@]}"
# Refusals.
err=$("$mpirun" -np 8 "$bin" run "$model" "${opts[@]}" --out "$work/eight" 2>&1); code=$?
[[ $code -ne 0 && "$err" == *"at most the number of subdomains (4)"* && ! -e "$work/eight/cells.csv" ]] \
  && ok "8 ranks for 4 subdomains: refused, naming the limit" || bad "8 ranks: exit $code: $(echo "$err" | head -3)"
err=$("$mpirun" -np 2 "$bin" run "$model" --steps 20 --set potts.subdomains=1 --out "$work/serial" 2>&1); code=$?
[[ $code -ne 0 && "$err" == *"one subdomain"* ]] && ok "a serial model on 2 ranks: refused" || bad "serial model on 2 ranks: exit $code: $(echo "$err" | head -3)"
# Without potts.subdomains the default counts every rank's threads: 2 ranks x 1 thread cut the
# lattice as 1 process x 2 threads does (the same bytes).
"$bin" --log-level warn run "$model" --steps 200 --threads 2 --out "$work/t2" || bad "one process, 2 threads"
"$mpirun" -np 2 "$bin" run "$model" --steps 200 --threads 1 --out "$work/np2" > "$work/np2.log" 2>&1 || bad "mpirun -np 2 --threads 1"
grep -q "replicated (each holds the whole model): its division rule reads the cells' member lists" "$work/np2.log" \
  && same "$work/t2" "$work/np2" && ok "the default subdomains over 2 ranks = over 2 threads; a dividing tissue replicated, saying why" \
  || bad "default subdomains over ranks: $(grep -i spread "$work/np2.log")"

# Distributed (each rank keeps the planes it sweeps): CompuCell3D's cellsort_2D, contact and volume.
sort2="$root/examples/models/cellsort_2d.toml"
sopts=(--steps 400 --seed 3 --set potts.subdomains=4 --set output.checkpoint_every=50 --set output.frame_every=200 --set output.record_every=30)  # rows between the frames and checkpoints
"$bin" --log-level warn run "$sort2" "${sopts[@]}" --out "$work/s1" || bad "cellsort_2d, one process"
for ranks in 2 4; do
  "$mpirun" -np "$ranks" "$bin" run "$sort2" "${sopts[@]}" --out "$work/s$ranks" > "$work/s$ranks.log" 2>&1 || bad "cellsort_2d on $ranks ranks (exit $?)"
  # Every rank, rank 0 too, set up its own window (no whole lattice anywhere), frames and
  # checkpoints written from the planes the others send rank 0; the final energy summed over
  # the ranks' planes (cellsort's integer energies: exact in any order).
  grep -q "distributed: each keeps the planes it sweeps, set up by itself" "$work/s$ranks.log" && grep -q "memory per MPI rank: peak" "$work/s$ranks.log" \
    && [[ "$(grep total_energy "$work/s1/summary.json")" == "$(grep total_energy "$work/s$ranks/summary.json")" ]] \
    && same "$work/s1" "$work/s$ranks" && ok "cellsort_2D distributed over $ranks ranks (each set up on its window): the one-process run's bytes and energy" \
    || bad "cellsort_2D distributed over $ranks ranks: $(grep -iE 'spread|error' "$work/s$ranks.log" | head -2)"
done
# A stop condition on a distributed run: rank 0's count decides for every rank (the others' totals
# of cells away from their planes are stale), and every rank stops at the same MCS.
stopopts=("${sopts[@]}" --set stop.max_cells=1 --set stop.check_every=30)
"$bin" --log-level warn run "$sort2" "${stopopts[@]}" --out "$work/stop1" || bad "cellsort_2d with a stop, one process"
timeout 300 "$mpirun" -np 3 "$bin" run "$sort2" "${stopopts[@]}" --out "$work/stop3" > "$work/stop3.log" 2>&1 || bad "cellsort_2d with a stop on 3 ranks (exit $?)"
grep -q "distributed" "$work/stop3.log" && grep -q "after 30 MCS" "$work/stop3.log" && same "$work/stop1" "$work/stop3" \
  && ok "a distributed run's stop condition: every rank stops at rank 0's MCS, the one-process run's bytes" \
  || bad "stop condition over 3 ranks: $(grep -iE 'after|error' "$work/stop3.log" | head -2)"
# 3D, periodic on every axis (windows across the seam): the large tissue's model at 48³, 3 ranks.
big="$root/examples/models/large_tissue_3d.toml"
bopts=(--steps 30 --set 'potts.dimensions=[48, 48, 48]' --set 'initializers.0.box_max=[48, 48, 48]' --set potts.subdomains=6 --set output.record_every=10)
"$bin" --log-level warn run "$big" "${bopts[@]}" --out "$work/b1" || bad "48³ tissue, one process"
"$mpirun" -np 3 "$bin" run "$big" "${bopts[@]}" --threads 1 --out "$work/b3" > "$work/b3.log" 2>&1 || bad "48³ tissue on 3 ranks"
grep -q "distributed" "$work/b3.log" && same "$work/b1" "$work/b3" && ok "a periodic 3D tissue distributed over 3 ranks: the same bytes" \
  || bad "48³ tissue over 3 ranks: $(grep -iE 'spread|error' "$work/b3.log" | head -2)"
# Rows that read the sites (surfaces, neighbours, medium contact), counted by each rank over its
# own planes and summed at rank 0: bounded 2D and periodic 3D.
cols='output.cell_columns=["volume", "centre", "surface", "neighbours", "medium_contact"]'
"$bin" --log-level warn run "$sort2" "${sopts[@]}" --steps 200 --set "$cols" --out "$work/c1" || bad "cellsort_2d with site columns, one process"
"$mpirun" -np 3 "$bin" run "$sort2" "${sopts[@]}" --steps 200 --set "$cols" --out "$work/c3" > "$work/c3.log" 2>&1 || bad "cellsort_2d with site columns on 3 ranks"
"$bin" --log-level warn run "$big" "${bopts[@]}" --set "$cols" --out "$work/cb1" || bad "48³ tissue with site columns, one process"
"$mpirun" -np 3 "$bin" run "$big" "${bopts[@]}" --set "$cols" --threads 1 --out "$work/cb3" > "$work/cb3.log" 2>&1 || bad "48³ tissue with site columns on 3 ranks"
grep -q "distributed" "$work/c3.log" && grep -q "distributed" "$work/cb3.log" && grep -q ',surface,neighbours,medium_contact' "$work/c1/cells.csv" \
  && same "$work/c1" "$work/c3" && same "$work/cb1" "$work/cb3" \
  && ok "rows of surfaces, neighbours and medium contact summed over 3 distributed ranks: the one-process bytes (2D, periodic 3D)" \
  || bad "site columns over 3 ranks: $(grep -iE 'spread|error' "$work/c3.log" "$work/cb3.log" | head -2)"
# Killed mid-run on 4 distributed ranks, resumed on 3: the uninterrupted one-process run's bytes.
klong=(--steps 3000 --seed 3 --set potts.subdomains=4 --set output.checkpoint_every=100 --set output.frame_every=1500)
"$bin" --log-level warn run "$sort2" "${klong[@]}" --out "$work/slong" || bad "cellsort_2d, 3000 MCS"
kill_and_resume "$work/skilled" 3 "$work/slong" "distributed: each keeps the planes it sweeps, read from the checkpoint by itself" "distributed 4-rank run" "$mpirun" -np 4 "$bin" --log-level warn run "$sort2" "${klong[@]}"
finish
