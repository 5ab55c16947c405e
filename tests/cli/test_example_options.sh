#!/usr/bin/env bash
# Every example's command line (examples/command_line.hpp): --help prints the usage and exits 0
# without running anything; an unknown option, a missing value or a value of the wrong type is
# an error (exit 2) that names it. And 030's --resume of a finished run says it is complete.
# usage: test_example_options.sh EXAMPLE_BIN_DIR
set -uo pipefail
dir=$1
source "$(dirname "$0")/common.sh"
cd "$work"
for ex in 010-single-cell 030-cell-sorting-2d 040-act-cell-2d 050-growing-cluster 060-custom-driver 070-large-tissue; do
  bin="$dir/$ex"
  [[ -x $bin ]] || { bad "$ex not built"; continue; }
  out=$(timeout 20 "$bin" --help 2>&1); code=$?
  [[ $code -eq 0 && $out == *usage:* && $out == *--mcs* ]] && [[ -z $(ls "$work") ]] \
    && ok "$ex --help: usage, exit 0, nothing written" || bad "$ex --help (exit $code): $out"
  err=$(timeout 20 "$bin" --no-such-flag 3 2>&1); code=$?
  [[ $code -eq 2 && $err == *"unknown option '--no-such-flag'"* ]] && ok "$ex: unknown option, exit 2" || bad "$ex unknown option (exit $code): $err"
  err=$(timeout 20 "$bin" --mcs 2>&1); code=$?
  [[ $code -eq 2 && $err == *"--mcs needs a value"* ]] && ok "$ex: missing value, exit 2" || bad "$ex missing value (exit $code): $err"
  err=$(timeout 20 "$bin" --mcs ten 2>&1); code=$?
  [[ $code -eq 2 && $err == *"'ten' is not"* ]] && ok "$ex: --mcs ten, exit 2" || bad "$ex bad value (exit $code): $err"
  rm -rf "${work:?}"/*
done
# 030: resuming a finished run is no error.
"$dir/030-cell-sorting-2d" --mcs 200 --every 100 --checkpoint-every 100 --out "$work/done" > /dev/null || bad "030 short run"
out=$("$dir/030-cell-sorting-2d" --resume "$work/done" 2>&1); code=$?
[[ $code -eq 0 && $out == *"complete"* ]] && ok "030 --resume of a finished run: $out" || bad "030 --resume finished (exit $code): $out"
finish
