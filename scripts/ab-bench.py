#!/usr/bin/env python3
"""Alternating A/B runs of Google Benchmark binaries, for a noisy machine (docs/benchmarks.md).

    scripts/ab-bench.py FILTER ROUNDS MIN_TIME BASELINE CANDIDATE [CANDIDATE ...]

Each round runs every binary once on core 1 (`taskset -c 1`), in reversed order every other
round, with --benchmark_filter=FILTER and --benchmark_min_time=MIN_TIME. Prints, per
benchmark, the baseline's median real time and, per candidate, its median and the median of
the per-round ratios candidate/baseline (with their range): two binaries measured minutes
apart on this machine can differ by 1.5x, two measured in the same round rarely do.
"""
import json
import statistics
import subprocess
import sys


def run(binary, flt, min_time):
    out = subprocess.run(["taskset", "-c", "1", binary, f"--benchmark_filter={flt}",
                          f"--benchmark_min_time={min_time}", "--benchmark_format=json"],
                         capture_output=True, text=True, check=True).stdout
    scale = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}
    return {b["name"]: b["real_time"] * scale[b["time_unit"]] for b in json.loads(out)["benchmarks"]}


def main(argv):
    if len(argv) < 6:
        sys.exit(__doc__)
    flt, rounds, min_time, binaries = argv[1], int(argv[2]), argv[3], argv[4:]
    times = {b: {} for b in binaries}
    for r in range(rounds):
        for b in binaries if r % 2 == 0 else binaries[::-1]:
            for name, t in run(b, flt, min_time).items():
                times[b].setdefault(name, []).append(t)
    base = binaries[0]
    for name, ts in times[base].items():
        line = f"{name:44s} {statistics.median(ts):10.2f} us"
        for b in binaries[1:]:
            ratios = [y / x for x, y in zip(ts, times[b][name])]
            line += (f" | {b}: {statistics.median(times[b][name]):10.2f} us, ratio {statistics.median(ratios):.3f}"
                     f" ({min(ratios):.3f}-{max(ratios):.3f})")
        print(line, flush=True)


if __name__ == "__main__":
    main(sys.argv)
