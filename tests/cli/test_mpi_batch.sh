#!/usr/bin/env bash
# `cellpotts batch` over MPI ranks and in shards gives the bytes of a local batch, and a killed
# MPI batch resumes (docs/cluster.md).
# usage: test_mpi_batch.sh PATH/TO/cellpotts PATH/TO/mpirun
set -uo pipefail
bin=$1
mpirun=$2
source "$(dirname "$0")/common.sh"
# CI runs as root; Open MPI refuses root unless told.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
sweep=(--preset R10-phi0.10-lambda200 --preset R10-phi0.30-lambda150 --seeds 1-3 --mcs 600
       --set lattice.lx=40 --set lattice.ly=40 --set snapshot_every=200 --set checkpoint_every=100)

# Same bytes as the local batch: every file but the owner's PID in .lock, the wall time in
# checkpoint.bin, and the wall-time lines of summary.json (and, for a resumed run, its
# "events" line, which records the resumption).
same_as_local() {
  local a=$1 b=$2 f rel
  local skip=(-e wall_seconds -e mcs_per_second)
  [[ ${3:-} == resumed ]] && skip+=(-e '"events"')
  [[ "$(cd "$a" && find . -type f ! -name .lock | sort)" == "$(cd "$b" && find . -type f ! -name .lock | sort)" ]] || return 1
  while IFS= read -r f; do
    rel=${f#"$a"/}
    case "$rel" in
      */checkpoint.bin) ;;
      */summary.json) cmp -s <(grep -v "${skip[@]}" "$f") <(grep -v "${skip[@]}" "$b/$rel") || return 1 ;;
      *) cmp -s "$f" "$b/$rel" || return 1 ;;
    esac
  done < <(find "$a" -type f ! -name .lock)
}

"$bin" --log-level warn batch "${sweep[@]}" --jobs 2 --out "$work/local" && ok "local batch" || bad "local batch"
[[ $(find "$work/local" -name trajectory.csv | wc -l) -eq 6 ]] && ok "local batch: 6 runs" || bad "local batch runs"

"$mpirun" -np 3 --oversubscribe "$bin" --log-level warn batch "${sweep[@]}" --out "$work/mpi3" \
  && ok "mpirun -np 3 batch completes" || bad "mpirun -np 3 batch"
same_as_local "$work/local" "$work/mpi3" && ok "mpirun -np 3: the local batch's bytes" || bad "mpirun -np 3 bytes differ"

"$mpirun" -np 1 "$bin" --log-level warn batch "${sweep[@]}" --out "$work/mpi1" && same_as_local "$work/local" "$work/mpi1" \
  && ok "mpirun -np 1: the local batch's bytes" || bad "mpirun -np 1"

out=$("$mpirun" -np 2 "$bin" batch "${sweep[@]}" --out "$work/mpi3" 2>&1)
[[ $? -eq 0 && "$out" == *"0 runs to do, 6 already complete"* ]] && ok "a repeated MPI batch skips finished runs" || bad "repeat: $out"

# Job arrays: shards i/n of the same command fill the same folder.
"$bin" --log-level warn batch "${sweep[@]}" --shard 2/2 --out "$work/shards" && \
  [[ $(find "$work/shards" -name trajectory.csv | wc -l) -eq 3 ]] && ok "--shard 2/2 takes half the runs" || bad "shard 2/2"
"$bin" --log-level warn batch "${sweep[@]}" --shard 1/2 --out "$work/shards" && same_as_local "$work/local" "$work/shards" \
  && ok "shards 1/2 + 2/2: the local batch's bytes" || bad "shards differ"
for s in 0/2 3/2 x 1/0; do
  "$bin" batch "${sweep[@]}" --shard "$s" --out "$work/bad" >/dev/null 2>&1; [[ $? -eq 2 ]] || { bad "--shard $s accepted"; continue; }
done
ok "bad --shard values exit 2"

# A killed MPI batch (SIGTERM to mpirun, as a scheduler does at the time limit) resumes.
long=(--preset R10-phi0.10-lambda200 --seeds 1-2 --mcs 4000 --set lattice.lx=40 --set lattice.ly=40
      --set snapshot_every=0 --set checkpoint_every=100)
"$bin" --log-level warn batch "${long[@]}" --jobs 2 --out "$work/long-local" || bad "long local batch"
"$mpirun" -np 2 "$bin" --log-level warn batch "${long[@]}" --out "$work/long-mpi" > "$work/kill.log" 2>&1 &
pid=$!
for _ in $(seq 100); do
  [[ -n "$(find "$work/long-mpi" -name checkpoint.bin 2>/dev/null)" ]] && break
  sleep 0.05
done
kill -TERM "$pid"
wait "$pid"
code=$?
[[ $(find "$work/long-mpi" -name trajectory.csv | wc -l) -lt 2 ]] && ok "SIGTERM stopped the MPI batch early (exit $code)" \
  || ok "the MPI batch finished before the signal (exit $code): resume check below still applies"
"$mpirun" -np 2 "$bin" --log-level warn batch "${long[@]}" --out "$work/long-mpi" && same_as_local "$work/long-local" "$work/long-mpi" resumed \
  && ok "the killed MPI batch resumed to the local batch's bytes" || bad "resume after kill"
grep -q '"preset": "R10-phi0.10-lambda200"' "$work/long-mpi/R10-phi0.10-lambda200/seed-1/summary.json" \
  && ok "a resumed run still names its preset" || bad "resumed run lost its preset"

# A model file swept over a key and seeds (docs/models.md): over 3 ranks, the local batch's bytes.
root=$(cd "$(dirname "$0")/../.." && pwd)
msweep=(--model "$root/examples/models/cellsort_2d.toml" --vary potts.temperature=5,20 --seeds 1-2 --mcs 400
        --set output.frame_every=200 --set output.checkpoint_every=100)
"$bin" --log-level warn batch "${msweep[@]}" --jobs 2 --out "$work/mlocal" && [[ $(find "$work/mlocal" -name cells.csv | wc -l) -eq 4 ]] \
  && ok "model batch: 2 temperatures x 2 seeds" || bad "local model batch"
"$mpirun" -np 3 --oversubscribe "$bin" --log-level warn batch "${msweep[@]}" --out "$work/mmpi" && same_as_local "$work/mlocal" "$work/mmpi" \
  && ok "model batch over mpirun -np 3: the local batch's bytes" || bad "model batch over MPI"

finish
