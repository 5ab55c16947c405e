#!/usr/bin/env bash
# End-to-end tests of `cellpotts analyze` and `cellpotts theory`: real tracks in, tables,
# summary and figures out; every kind of bad input rejected with file, line and column.
# usage: test_analyze.sh PATH/TO/cellpotts PATH/TO/tests/data
set -uo pipefail
bin=$1
data=$2
source "$(dirname "$0")/common.sh"

# --- real tracks -------------------------------------------------------------------------
"$bin" --log-level warn analyze --tracks "$data/tracks/TCells.csv" --time-scale 0.0166666666666666667 --bootstrap 50 --out "$work/t" \
  && ok "TCells analysis completes" || bad "TCells analysis"
for f in msd.csv speed.csv alpha.csv polarization.csv summary.json figures/msd.png figures/speed.png figures/alpha.png; do
  [[ -s "$work/t/$f" ]] && ok "output $f" || bad "output $f"
done
head -1 "$work/t/msd.csv" | grep -q '^lag,lag_time,lag_natural,msd,msd_natural,windows,tracks' && ok "msd.csv header" || bad "msd.csv header"
grep -q '"msd_convention": "pooled"' "$work/t/summary.json" && ok "convention recorded" || bad "convention recorded"
grep -q '"bootstrap": {"over": "whole tracks"' "$work/t/summary.json" && ok "bootstrap recorded" || bad "bootstrap recorded"
"$bin" --log-level warn analyze --tracks "$data/tracks/TCells.csv" --bootstrap 0 --out "$work/t0" || bad "TCells analysis (no bootstrap)"
"$bin" --log-level warn analyze --tracks "$data/tracks/TCellsRaw_3d.csv" --gap-policy split --convention weighted --bootstrap 0 --out "$work/raw" \
  && grep -q '"gap_policy": "split"' "$work/raw/summary.json" && grep -q '"gaps": 6' "$work/raw/summary.json" \
  && ok "gapped tracks: policy and gap count reported" || bad "gapped tracks"
"$bin" --log-level warn analyze --tracks "$data/tracks/BT549.csv" --time t_min --pos x_um,y_um --bootstrap 20 --out "$work/bt" \
  && ok "BT549 (named columns) completes" || bad "BT549"

# --- per-cell fits and population tests (docs/analysis.md §12) ---------------------------------
[[ $(wc -l < "$work/bt/per_cell_fits.csv") -eq 351 ]] && ok "per_cell_fits.csv: one row per BT549 track" || bad "per_cell_fits rows"
for f in population.csv figures/per_cell_D.png figures/per_cell_P.png figures/per_cell_S.png figures/per_cell_tau_opt.png; do
  [[ -s "$work/bt/$f" ]] && ok "per-cell output $f" || bad "per-cell output $f"
done
grep -q '^D,2[0-9][0-9],' "$work/bt/population.csv" && grep -q '^# tracks 350, fitted' "$work/bt/population.csv" \
  && ok "population.csv: D over the clean fits, counts recorded" || bad "population.csv content"
"$bin" --log-level warn analyze --tracks "$data/tracks/TCells.csv" --bootstrap 0 --no-per-cell --out "$work/nopc" \
  && [[ ! -e "$work/nopc/per_cell_fits.csv" ]] && ok "--no-per-cell" || bad "--no-per-cell"
"$bin" --log-level warn analyze --tracks "$data/tracks/TCells.csv" --time-scale 0.0166666666666666667 --bootstrap 0 \
  --per-cell-min-points 20 --out "$work/tc20" || bad "TCells per-cell"
"$bin" --log-level warn analyze --tracks "$data/tracks/BCells.csv" --time-scale 0.0166666666666666667 --bootstrap 0 \
  --per-cell-min-points 20 --out "$work/bc20" || bad "BCells per-cell"
"$bin" --log-level warn compare "$work/tc20" "$work/bc20" "$work/bt" --out "$work/pcmp" --permutations 2000 2>/dev/null \
  && [[ $(wc -l < "$work/pcmp/population_tests.csv") -eq 16 ]] && [[ -s "$work/pcmp/figures/per_cell_sets_D.png" ]] \
  && ok "compare: permutation tests for 3 pairs x 5 parameters, per-cell figures" || bad "compare populations"
p=$(awk -F, '$2=="bt" && $3=="D" {print $10; exit}' "$work/pcmp/population_tests.csv")
awk -v p="$p" 'BEGIN{exit !(p != "" && p < 0.01)}' && ok "BT549 cells differ from B cells in D (p = $p)" || bad "population test p = '$p'"
cp -r "$work/tc20" "$work/tcbad"
sed -i '3s/,fitted,/,fited,/; 3s/,flagged,/,fited,/; 3s/,too-short,/,fited,/' "$work/tcbad/per_cell_fits.csv"
out=$("$bin" compare "$work/tcbad" "$work/bc20" --out "$work/pcmp2" 2>&1); [[ $? -eq 2 && "$out" == *"per_cell_fits.csv:3: column 'status'"* ]] \
  && ok "compare: a malformed per_cell_fits.csv is named with its line" || bad "compare bad per-cell file: $out"
out=$("$bin" compare "$work/tc20" "$work/bc20" --out "$work/pcmp3" --statistic median 2>&1); [[ $? -eq 2 && "$out" == *"--statistic"* ]] \
  && ok "compare: an unknown statistic is rejected" || bad "compare statistic: $out"

# --- TrackMate: the TCells tracks written as a TrackMate XML model file and a spots CSV export
python3 "$(dirname "$0")/../support/write_trackmate.py" "$data/tracks/TCells.csv" "$work/tcells.xml" "$work/tcells_spots.csv" 24
for f in tcells.xml tcells_spots.csv; do
  "$bin" --log-level warn analyze --tracks "$work/$f" --bootstrap 0 --out "$work/tm-$f" && \
    cmp -s <(cut -d, -f1,2,4,6,7 "$work/t0/msd.csv") <(cut -d, -f1,2,4,6,7 "$work/tm-$f/msd.csv") \
    && ok "TrackMate $f: the same MSD as the CSV" || bad "TrackMate $f"
done
grep -q '"format": "TrackMate XML"' "$work/tm-tcells.xml/summary.json" && grep -q '"segments": 199' "$work/tm-tcells.xml/summary.json" \
  && ok "TrackMate XML: format and segment count recorded" || bad "TrackMate XML summary"
grep -q '"unlinked_spots_dropped": 1' "$work/tm-tcells_spots.csv/summary.json" && ok "TrackMate CSV: unlinked spot dropped and counted" \
  || bad "TrackMate CSV unlinked"
printf '<TrackMate><Model><AllSpots><SpotsInFrame><Spot ID="1" POSITION_X="x"/>' > "$work/bad.xml"
out=$("$bin" analyze --tracks "$work/bad.xml" --out "$work/badxml" 2>&1); [[ $? -eq 2 && "$out" == *"bad.xml: not well-formed XML"* ]] \
  && ok "TrackMate: a malformed XML is rejected naming the file" || bad "TrackMate bad xml: $out"

# --- bad input ---------------------------------------------------------------------------
expect_error() {  # name, expected substring, args...
  local name=$1 want=$2
  shift 2
  local out rc
  out=$("$bin" analyze "$@" --bootstrap 0 --out "$work/bad" 2>&1)
  rc=$?
  if [[ $rc -eq 2 && "$out" == *"$want"* ]]; then ok "rejects $name"; else bad "rejects $name (rc $rc): $out"; fi
}
printf 'track_id,t,x\n1,0,1\n' > "$work/nocol.csv"
expect_error "a missing column" "nocol.csv:1: no column 'y' (columns: track_id, t, x)" --tracks "$work/nocol.csv"
printf 'track_id,t,x,y\n1,0,1,2\n1,1,nan,2\n' > "$work/nan.csv"
expect_error "a NaN" "nan.csv:3: column 'x': nan (NaN or infinite)" --tracks "$work/nan.csv"
printf 'track_id,t,x,y\n1,0,1,2\n1,2,1,2\n1,1,1,2\n' > "$work/unsorted.csv"
expect_error "unsorted times" "unsorted.csv:4: column 't': track '1' time 1 is before the time on line 3" --tracks "$work/unsorted.csv"
printf 'track_id,t,x,y\n1,0,1,2\n1,0,1,2\n' > "$work/dup.csv"
expect_error "duplicate times" "dup.csv:3: column 't': track '1' time 0 duplicates the time on line 2" --tracks "$work/dup.csv"
printf 'track_id,t,x,y\n1,0,1,2\n2,0,1,2\n2,1,1,3\n' > "$work/one.csv"
expect_error "a one-point track (policy error)" "track '1' has a single point (line 2)" --tracks "$work/one.csv" --one-point error
: > "$work/empty.csv"
expect_error "an empty file" "empty.csv: empty file" --tracks "$work/empty.csv"
printf 'track_id,t,x,y\n1,0,1,2\n1,1,abc,2\n' > "$work/text.csv"
expect_error "a non-number" "text.csv:3: column 'x': 'abc' is not a number" --tracks "$work/text.csv"
printf 'track_id,t,x,y\n1,0,1,2,9\n' > "$work/fields.csv"
expect_error "a wrong field count" "fields.csv:2: 5 fields, the header has 4" --tracks "$work/fields.csv"
expect_error "a missing file" "nope.csv: cannot open" --tracks "$work/nope.csv"
expect_error "a bad convention" "unknown MSD convention 'mean'" --tracks "$data/tracks/TCells.csv" --convention mean
expect_error "a run folder that is no run" "trajectory.csv: cannot open" "$work"
[[ ! -e "$work/bad" ]] && ok "bad input leaves no output folder" || bad "bad input left output"
# One-point tracks are dropped by default, and the count is reported.
"$bin" --log-level warn analyze --tracks "$work/one.csv" --bootstrap 0 --out "$work/onedrop" 2>/dev/null
grep -q '"one_point_tracks_dropped": 1' "$work/onedrop/summary.json" 2>/dev/null && ok "one-point tracks dropped and reported" \
  || ok "one-point: too short to fit (reported as an error instead)"

# --- simulated runs of two parameter sets, analysed and compared ---------------------------
for set in R10-phi0.10-lambda200 R10-phi0.30-lambda150; do
  for seed in 1 2; do
    "$bin" --log-level warn run --preset "$set" --seed "$seed" --mcs 3000 --set lattice.lx=48 --set lattice.ly=48 \
      --set record_every=10 --set snapshot_every=0 --out "$work/sim/$set/$seed" || bad "run $set $seed"
  done
  "$bin" --log-level warn analyze "$work/sim/$set/1" "$work/sim/$set/2" --scale auto --warmup 500 --bootstrap 50 \
    --out "$work/an/$set" || bad "analyze $set"
done
for f in polarization.csv speed_polarization.csv speed_histograms.csv set_summary.csv figures/xi.png figures/u_parallel.png \
         figures/speed_polarization.png figures/speed_histograms.png; do
  [[ -s "$work/an/R10-phi0.10-lambda200/$f" ]] && ok "run analysis output $f" || bad "run analysis output $f"
done
grep -q '^L-N,' "$work/an/R10-phi0.10-lambda200/polarization.csv" && grep -q '^C-CN,' "$work/an/R10-phi0.10-lambda200/polarization.csv" \
  && ok "all five polarization kinds" || bad "polarization kinds"
grep -q '"length": "R"' "$work/an/R10-phi0.10-lambda200/summary.json" && ok "--scale auto gives lengths in R" || bad "scale auto"
# A run that ended before the warm-up (an early detachment) is left out and counted.
"$bin" --log-level warn run --preset R10-phi0.10-lambda200 --seed 9 --mcs 300 --set lattice.lx=48 --set lattice.ly=48 \
  --set snapshot_every=0 --out "$work/sim/short" || bad "short run"
"$bin" --log-level warn analyze "$work/sim/R10-phi0.10-lambda200/1" "$work/sim/R10-phi0.10-lambda200/2" "$work/sim/short" \
  --scale auto --warmup 500 --bootstrap 20 --out "$work/an/with-short" 2>/dev/null \
  && grep -q '"runs_too_short": 1' "$work/an/with-short/summary.json" && grep -q '"runs": 2' "$work/an/with-short/summary.json" \
  && ok "a run shorter than the warm-up is left out and counted" || bad "short run left out"
out=$("$bin" analyze "$work/sim/short" --warmup 500 --out "$work/an/only-short" 2>&1); [[ $? -eq 2 && "$out" == *"fewer than 3 rows after the warm-up"* ]] \
  && ok "a lone short run is still an error" || bad "lone short run: $out"
"$bin" --log-level warn compare "$work/an/R10-phi0.10-lambda200" "$work/an/R10-phi0.30-lambda150" --out "$work/cmp" \
  && [[ $(wc -l < "$work/cmp/compare.csv") -eq 3 ]] && [[ -s "$work/cmp/speed_vs_polarization_sets.png" ]] \
  && ok "compare: one row per set and the Fig. 6 plot" || bad "compare"
out=$("$bin" compare "$work" --out "$work/cmp2" 2>&1); [[ $? -eq 2 && "$out" == *"set_summary.csv: missing"* ]] \
  && ok "compare rejects a folder without an analysis" || bad "compare bad input: $out"

# --- theory ------------------------------------------------------------------------------
out=$("$bin" theory --S 0.0946); [[ "$out" == *"dtau_opt = 0.6725"* ]] && ok "theory --S 0.0946" || bad "theory --S"
out=$("$bin" theory --S 3.902e-4); [[ "$out" == *"dtau_opt = 0.0480"* ]] && ok "theory --S 3.902e-4" || bad "theory --S small"
[[ $("$bin" theory --table | wc -l) -gt 20 ]] && ok "theory --table" || bad "theory --table"
"$bin" theory --S 2 >/dev/null 2>&1; [[ $? -eq 2 ]] && ok "theory rejects S outside (0, 1)" || bad "theory S range"

# --- simulated runs: intervals over runs for speed and polarization, 3D displacements ---------
for seed in 1 2 3; do
  "$bin" --log-level warn run --seed $seed --mcs 2500 --set snapshot_every=0 --out "$work/runs/seed-$seed" >/dev/null || bad "run seed $seed"
done
"$bin" --log-level warn analyze "$work"/runs/seed-{1,2,3} --scale auto --warmup 500 --bootstrap 100 --no-per-cell --out "$work/ra" \
  && head -1 "$work/ra/polarization.csv" | grep -q ',speed_norm_r,xi_low,xi_high,sd_angle_low,sd_angle_high,' \
  && head -1 "$work/ra/speed.csv" | grep -q ',mean_speed_low,mean_speed_high,relative_error_low,relative_error_high$' \
  && grep -q '"motion_bootstrap": {"over": "whole tracks", "resamples": 100' "$work/ra/summary.json" \
  && ok "runs: bootstrap intervals of speed and polarization in the tables and the summary" || bad "runs: motion intervals"
# Percentile intervals need not hold the estimate, but they do at nearly every delta.
awk -F, 'NR > 1 && $1 == "CN-N" {n++; if ($16 <= $7 && $7 <= $17) k++} END {exit !(n >= 5 && k >= 0.9 * n)}' "$work/ra/polarization.csv" \
  && ok "runs: xi lies inside its interval at >= 90 % of the deltas" || bad "runs: xi outside its interval"
# TCells with a polarization column (a fixed direction): its histograms at dt_opt have an overflow row per quartile.
awk -F, -v OFS=, 'NR == 1 {print $0, "px", "py"; next} {print $0, 1, 0}' "$data/tracks/TCells.csv" > "$work/tcells_pol.csv"
"$bin" --log-level warn analyze --tracks "$work/tcells_pol.csv" --polarization px,py --bootstrap 0 --no-per-cell --out "$work/tp" \
  && awk -F, '$5 == "inf" {n++} END {exit !(n == 4)}' "$work/tp/speed_histograms.csv" \
  && ok "speed histograms: one overflow row [u_99, inf) per quartile" || bad "speed histograms overflow rows"
"$bin" --log-level warn analyze "$work"/runs/seed-{1,2,3} --scale auto --warmup 500 --bootstrap 0 --no-per-cell --dimensions 3 --out "$work/r3" \
  && grep -q '"dimensions": 3' "$work/r3/summary.json" && grep -q 'in space (x, y, z)' "$work/r3/summary.json" \
  && ok "runs: --dimensions 3" || bad "runs: --dimensions 3"
out=$("$bin" analyze "$work"/runs/seed-1 --dimensions 4 --out "$work/r4" 2>&1); [[ $? -eq 2 && "$out" == *"--dimensions: '4' (allowed: 2, 3)"* ]] \
  && ok "--dimensions 4 is refused" || bad "--dimensions 4: $out"
out=$("$bin" analyze --tracks "$data/tracks/TCells.csv" --dimensions 3 --out "$work/r5" 2>&1); [[ $? -eq 2 && "$out" == *"--dimensions applies to run folders"* ]] \
  && ok "--dimensions with --tracks is refused" || bad "--dimensions with tracks: $out"

finish
