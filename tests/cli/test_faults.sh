#!/usr/bin/env bash
# Regression tests for bad input and faults (one block per class of failure found by trying
# them as a user would; docs/reliability.md): each check failed before its fix.
# usage: test_faults.sh PATH/TO/cellpotts PATH/TO/tests/data
set -uo pipefail
bin=$1
data=$2
source "$(dirname "$0")/common.sh"
small=(--set cell.radius=10 --set lattice.lx=48 --set lattice.ly=48 --set record_every=10 --set snapshot_every=0)

# Runs the command, captures its output and exit code (in $out and $rc), bounded in time and memory.
capture() {
  out=$([[ -n ${CELLPOTTS_SANITIZED:-} ]] || ulimit -v 4000000; timeout 300 "$@" 2>&1)
  rc=$?
}
expect() {  # name, wanted exit code, wanted substring (may be empty), command...
  local name=$1 want_rc=$2 want=$3
  shift 3
  capture "$@"
  if [[ $rc -eq $want_rc && "$out" == *"$want"* ]]; then ok "$name"; else bad "$name (rc $rc, want $want_rc): ${out:0:400}"; fi
}

# --- analyze: tracks that never move, with polarization columns (was: SIGSEGV in a histogram)
python3 - "$work" <<'EOF'
import random, sys
w = sys.argv[1]
random.seed(2)
with open(f'{w}/still.csv', 'w') as f:
    f.write('track_id,t,x,y,px,py\n')
    for k in range(10):
        for i in range(200): f.write(f'{k},{i},5,5,{random.random()},{random.random()}\n')
# Frames 10 apart and one near-duplicate stamp 2^-20 later (exact in binary, so every time
# is a multiple of it: the old grid had ~4e8 lags).
with open(f'{w}/neardup.csv', 'w') as f:
    f.write('track_id,t,x,y\n')
    for k in range(3):
        x = y = 0.0
        ts = [10.0 * i for i in range(40)] + ([200.0 + 2.0 ** -20] if k == 1 else [])
        for t in sorted(ts):
            x += random.gauss(0, 1); y += random.gauss(0, 1)
            f.write(f'{k},{t!r},{x!r},{y!r}\n')
with open(f'{w}/huge.csv', 'w') as f:
    f.write('track_id,t,x,y\n')
    for k in range(3):
        x = y = 0.0
        for i in range(40):
            x += random.gauss(0, 1) * 1e200; y += random.gauss(0, 1) * 1e200
            f.write(f'{k},{i},{x!r},{y!r}\n')
EOF
expect "analyze: tracks that never move are an error, not a crash" 2 "the MSD is 0 at every lag" \
  "$bin" analyze --tracks "$work/still.csv" --polarization px,py --bootstrap 5 --out "$work/still"
expect "analyze: a near-duplicate time stamp is rejected naming the track and times" 2 \
  "track '1': times 200 and 200.00000095367432 are only" "$bin" analyze --tracks "$work/neardup.csv" --bootstrap 5 --out "$work/nd"
expect "analyze: --interval gives the sampling interval explicitly" 2 "times 200 and 200.00000095367432 fall on one frame" \
  "$bin" analyze --tracks "$work/neardup.csv" --interval 10 --bootstrap 5 --out "$work/nd2"
expect "analyze: positions near 1e200 overflow: an error, no NaN fit" 2 "the MSD overflows at lag 1" \
  "$bin" analyze --tracks "$work/huge.csv" --bootstrap 5 --out "$work/huge"
[[ ! -e "$work/still" && ! -e "$work/nd" && ! -e "$work/huge" ]] && ok "analyze: rejected data leave no output folder" \
  || bad "analyze: rejected data left output"

# --- a UTF-8 byte-order mark (Excel) before the header -------------------------------------
printf '\xef\xbb\xbf' > "$work/bom.csv"
cat "$data/tracks/TCells.csv" >> "$work/bom.csv"
expect "analyze: a UTF-8 BOM is stripped" 0 "" "$bin" --log-level error analyze --tracks "$work/bom.csv" --bootstrap 5 --out "$work/bom"
cmp -s "$work/bom/msd.csv" <("$bin" --log-level error analyze --tracks "$data/tracks/TCells.csv" --bootstrap 5 --out "$work/nobom" \
  && cat "$work/nobom/msd.csv") && ok "analyze: with and without BOM: the same msd.csv" || bad "BOM changes the result"

# --- I/O errors: exit 4; a full disk leaves no truncated figure -----------------------------
touch "$work/a-file"
expect "analyze: an output folder that cannot be made is an I/O error (exit 4)" 4 "I/O error" \
  "$bin" --log-level error analyze --tracks "$data/tracks/TCells.csv" --bootstrap 5 --out "$work/a-file/sub"
# RLIMIT_FSIZE stands in for a full disk: writes beyond 20 KiB fail (EFBIG; SIGXFSZ ignored).
out=$(trap '' XFSZ; ulimit -f 20; "$bin" --log-level error analyze --tracks "$data/tracks/TCells.csv" --bootstrap 5 --out "$work/full" 2>&1)
rc=$?
[[ $rc -eq 4 ]] && ok "analyze: a full disk is exit 4" || bad "analyze on a full disk: rc $rc: $out"
short=$(find "$work/full" -type f \( -name '*.png' -o -name '*.tmp*' \) -size -1k -o -type f -name '*.png' -size 20k 2>/dev/null | wc -l)
[[ $short -eq 0 ]] && ok "analyze: no empty, truncated or temporary file left on a full disk" \
  || bad "analyze on a full disk left $short damaged files: $(find "$work/full" -type f | head)"
out=$(trap '' XFSZ; ulimit -f 64; "$bin" --log-level error run --out "$work/fullrun" --mcs 2000 "${small[@]}" --set record_every=1 2>&1)
rc=$?
[[ $rc -eq 4 && ! -e "$work/fullrun/trajectory.csv" ]] && ok "run: a full disk is exit 4, with no finished trajectory.csv" \
  || bad "run on a full disk: rc $rc: $out"

# --- one owner per output folder -------------------------------------------------------------
"$bin" --log-level error run --out "$work/race" --mcs 3000 --seed 1 "${small[@]}" > "$work/race1.log" 2>&1 &
p1=$!
"$bin" --log-level error run --out "$work/race" --mcs 3000 --seed 2 "${small[@]}" > "$work/race2.log" 2>&1 &
p2=$!
wait $p1; r1=$?
wait $p2; r2=$?
if [[ $((r1 == 0)) -ne $((r2 == 0)) ]]; then
  ok "two runs started together on one --out: exactly one runs (exit codes $r1, $r2)"
else
  bad "two runs on one --out: exit codes $r1 and $r2"
fi
seed=$(sed -n 's/^seed = //p' "$work/race/config.toml")
grep -q "\"seed\": $seed," "$work/race/summary.json" && cmp -s "$work/race/trajectory.csv" \
  <("$bin" --log-level error run --out "$work/race-ref$seed" --mcs 3000 --seed "$seed" "${small[@]}" && cat "$work/race-ref$seed/trajectory.csv") \
  && ok "the run that won owns config, summary and trajectory (seed $seed)" || bad "the race mixed outputs of two runs"
"$bin" --log-level error run --out "$work/busy" --mcs 100000 "${small[@]}" --set checkpoint_every=20 &
pb=$!
for _ in $(seq 50); do [[ -e "$work/busy/checkpoint.bin" ]] && break; sleep 0.1; done
expect "run --resume on a folder a live run owns: refused (exit 4)" 4 "in use by another cellpotts process" "$bin" run --resume "$work/busy"
kill -9 $pb; wait $pb 2>/dev/null

# --- killing only the batch parent: no child outlives it; the next batch completes -----------
batch=(--preset R10-phi0.10-lambda200 --seeds 1-2 --jobs 2 --mcs 4000 --set lattice.lx=48 --set lattice.ly=48 --set record_every=10
       --set checkpoint_every=100 --set snapshot_every=0)
for sig in KILL TERM; do
  dir="$work/batch-$sig"
  "$bin" --log-level error batch "${batch[@]}" --out "$dir" &
  pb=$!
  for _ in $(seq 100); do [[ -e "$dir/R10-phi0.10-lambda200/seed-2/checkpoint.bin" ]] && break; sleep 0.05; done
  kill -$sig $pb
  wait $pb 2>/dev/null
  sleep 1
  left=$(pgrep -f -- "--out $dir/" | wc -l)
  [[ $left -eq 0 ]] && ok "batch parent killed with SIG$sig: no run outlives it" || bad "SIG$sig on the batch parent left $left runs"
  expect "batch after SIG$sig: the next call completes" 0 "" "$bin" --log-level error batch "${batch[@]}" --out "$dir"
  same=0
  for s in 1 2; do
    "$bin" --log-level error run --preset R10-phi0.10-lambda200 --seed $s --mcs 4000 --set lattice.lx=48 --set lattice.ly=48 \
      --set record_every=10 --set snapshot_every=0 --out "$dir-ref$s" >/dev/null 2>&1
    cmp -s "$dir/R10-phi0.10-lambda200/seed-$s/trajectory.csv" "$dir-ref$s/trajectory.csv" && same=$((same + 1))
  done
  [[ $same -eq 2 ]] && ok "batch after SIG$sig: both trajectories equal uninterrupted runs byte for byte" || bad "batch after SIG$sig: $same of 2 equal"
done
"$bin" --log-level error run --out "$work/held/R10-phi0.10-lambda200/seed-1" --mcs 100000 "${small[@]}" &
pb=$!
sleep 0.5
expect "batch leaves a folder a live run owns alone" 1 "in use by another process" \
  "$bin" batch --preset R10-phi0.10-lambda200 --seeds 1 --mcs 10 --out "$work/held" --set lattice.lx=48 --set lattice.ly=48
kill -9 $pb; wait $pb 2>/dev/null

# --- resume: a trajectory shorter than, or different from, what the checkpoint recorded ------
for damage in shorter changed; do
  dir="$work/resume-$damage"
  "$bin" --log-level error run --out "$dir" --mcs 100000 "${small[@]}" --set checkpoint_every=50 &
  pr=$!
  for _ in $(seq 100); do [[ -e "$dir/checkpoint.bin" ]] && break; sleep 0.05; done
  sleep 0.5
  kill -9 $pr; wait $pr 2>/dev/null
  size=$(stat -c %s "$dir/trajectory.csv.part")
  if [[ $damage == shorter ]]; then truncate -s 100 "$dir/trajectory.csv.part"
  else printf 'X' | dd of="$dir/trajectory.csv.part" bs=1 seek=200 conv=notrunc 2>/dev/null; fi
  expect "resume refuses a trajectory that is $damage than the checkpoint says (exit 4)" 4 "cannot resume" "$bin" run --resume "$dir"
  ! grep -qaP '\x00' "$dir/trajectory.csv.part" && [[ ! -e "$dir/trajectory.csv" ]] && ok "resume ($damage): nothing padded or finished" \
    || bad "resume ($damage) padded or finished the trajectory (was $size bytes)"
done
# A temporary file left by a kill is removed by the next owner of the folder.
touch "$work/resume-shorter/summary.json.tmp999999" "$work/resume-shorter/snapshots/mcs_000000100.png.tmp999998"
"$bin" --log-level error run --resume "$work/resume-shorter" >/dev/null 2>&1
[[ ! -e "$work/resume-shorter/summary.json.tmp999999" && ! -e "$work/resume-shorter/snapshots/mcs_000000100.png.tmp999998" ]] \
  && ok "stale *.tmpPID files are cleaned by the folder's next owner" || bad "stale temporaries left"

# --- configs: deep nesting, numbers the resolved config cannot hold, raw bytes ---------------
python3 -c "print('a' + '.a' * 17000 + ' = 1')" > "$work/deep-keys.toml"
python3 -c "print('x = ' + '[' * 17000 + ']' * 17000)" > "$work/deep-arrays.toml"
python3 -c "print('x = ' + '{a=' * 17000 + '1' + '}' * 17000)" > "$work/deep-tables.toml"
for f in deep-keys deep-arrays deep-tables; do
  expect "a config nested 17000 deep ($f) is rejected before parsing" 2 "$f.toml:1: nested more than 32 levels" \
    "$bin" run "$work/$f.toml" --out "$work/e-$f"
done
expect "--seed 2^63 is out of the range config.toml holds" 2 "--seed: 9223372036854775808: out of range for 'seed'" \
  "$bin" run --seed 9223372036854775808 --mcs 0 --out "$work/e-seed"
expect "--mcs above 1e12 is out of range" 2 "--mcs: 1000000000001: out of range for 'mcs'" \
  "$bin" run --mcs 1000000000001 --out "$work/e-mcs"
"$bin" --log-level error run --seed 9200000000000000000 --mcs 0 "${small[@]}" --out "$work/bigseed" \
  && "$bin" --log-level error run "$work/bigseed/config.toml" --out "$work/bigseed2" \
  && cmp -s "$work/bigseed/trajectory.csv" "$work/bigseed2/trajectory.csv" \
  && ok "the largest accepted seed is reproduced by its config.toml" || bad "large seed not reproducible"
printf 'track_id,t,x,y\n1,0,1,2\n1,1,\x01\xff\x1b[31m,2\n' > "$work/binary.csv"
capture "$bin" analyze --tracks "$work/binary.csv" --out "$work/e-bin"
if [[ $rc -eq 2 ]] && ! printf '%s' "$out" | grep -qaP '[\x01\xff\x1b]' && [[ "$out" == *"'\x01\xff\x1b[31m' is not a number"* ]]; then
  ok "error messages show raw bytes escaped (\\x01)"
else bad "raw bytes in an error message (rc $rc): $(printf '%s' "$out" | od -c | head -3)"; fi
expect "a lattice that does not fit in memory is rejected up front with the memory it needs" 2 "needs about" \
  "$bin" run --set lattice.lx=4096 --set lattice.ly=4096 --set lattice.lz=4096 --out "$work/e-mem"
expect "--out \"\" is rejected (run)" 2 "--out: empty folder name" "$bin" run --out ""
expect "--out \"\" is rejected (analyze)" 2 "--out: empty folder name" "$bin" analyze --tracks "$data/tracks/TCells.csv" --out ""
left=$(ls -d "$work"/e-* 2>/dev/null | wc -l)
[[ $left -eq 0 ]] && ok "rejected configs leave no output folder" || bad "rejected configs left $left folders"

# --- a run folder whose trajectory.csv has a non-finite time: rejected at its line ----------
"$bin" --log-level error run --out "$work/nanrun" --mcs 300 "${small[@]}" >/dev/null 2>&1
sed -i '5s/^[0-9]*,/nan,/' "$work/nanrun/trajectory.csv"
expect "analyze: a run with a NaN time is rejected naming the line" 2 "trajectory.csv:5: column 'mcs': 'nan' is not a finite time" \
  "$bin" analyze "$work/nanrun" --warmup 0 --bootstrap 0 --out "$work/e-nanrun"

# --- numbers on the command line ----------------------------------------------------------------
expect "batch --seeds range reaching 2^64 is rejected, not wrapped" 2 "--seeds" \
  "$bin" batch --preset R10-phi0.10-lambda200 --seeds 18446744073709551614-18446744073709551615 --out "$work/e-b1"
expect "batch --seeds range of 10^9 is rejected, not allocated" 2 "holds more than 100000 seeds" \
  "$bin" batch --preset R10-phi0.10-lambda200 --seeds 1-1000000000 --out "$work/e-b2"
for bad_value in 1e30 1.5 -3; do
  expect "analyze --bootstrap $bad_value is rejected" 2 "--bootstrap" \
    "$bin" analyze --tracks "$data/tracks/TCells.csv" --bootstrap $bad_value --out "$work/e-a"
done
expect "analyze --max-lag 1e300 is rejected" 2 "--max-lag" "$bin" analyze --tracks "$data/tracks/TCells.csv" --max-lag 1e300 --out "$work/e-a"
expect "analyze --max-lag beyond 10^7 is out of range" 2 "out of range" \
  "$bin" analyze --tracks "$data/tracks/TCells.csv" --max-lag 99999999999 --out "$work/e-a"

finish
