#!/usr/bin/env python3
"""The cost of Python (docs/benchmarks.md): CompuCell3D's cellsort_2D
(examples/models/cellsort_2d.toml) stepped from Python alone, and with a steppable every 10 MCS
that reads every cell and sets every cell's volume constraint (CompuCell3D's
`for cell in self.cell_list: cell.targetVolume = ...`), alternating A/B rounds, medians.
With BENCH_MODEL_FILE set to benchmarks/bench_model_file, each round also runs the same model in
C++ alone — the file model and the hand assembly of its pieces (Google Benchmark, its JSON) — so
that Python alone is compared with C++ in the same sitting.

    PYTHONPATH=build/python [BENCH_MODEL_FILE=build/benchmarks/bench_model_file] \
        python3 benchmarks/python_steppable.py [ROUNDS] [MCS]
"""
import json
import os
import statistics
import subprocess
import sys
import time

import cellpotts

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
MODEL = os.path.join(ROOT, "examples", "models", "cellsort_2d.toml")


def touch_every_cell(m):
    c = m.cells()
    for label, lam, target in zip(c["label"].tolist(), c["lambda_volume"].tolist(), c["target_volume"].tolist()):
        m.set_volume(label, lam, target)


def timed(with_steppable, mcs):
    m = cellpotts.Model(path=MODEL)
    m.step(20)  # the benchmarks' warm-up
    start = time.perf_counter()
    if with_steppable:
        m.run(mcs, (10, touch_every_cell))
    else:
        m.step(mcs)
    return mcs / (time.perf_counter() - start)


def cpp_rates(bench):
    """MCS/s of model_file/2d/hand and model_file/2d/file from one run of bench_model_file."""
    out = subprocess.run([bench, "--benchmark_filter=model_file/2d/(hand|file)$", "--benchmark_format=json",
                          "--benchmark_min_time=1"], check=True, capture_output=True, text=True).stdout
    return {b["name"].rsplit("/", 1)[1]: b["MCS/s"] for b in json.loads(out)["benchmarks"]}


def main():
    rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 5
    mcs = int(sys.argv[2]) if len(sys.argv) > 2 else 2000
    bench = os.environ.get("BENCH_MODEL_FILE")
    plain, stepped, ratios, vs_file, vs_hand = [], [], [], [], []
    for r in range(rounds):
        order = (False, True) if r % 2 == 0 else (True, False)
        if bench and r % 2 == 1:
            cpp = cpp_rates(bench)
        got = {w: timed(w, mcs) for w in order}
        if bench and r % 2 == 0:
            cpp = cpp_rates(bench)
        plain.append(got[False])
        stepped.append(got[True])
        ratios.append(got[True] / got[False])
        if bench:
            vs_file.append(got[False] / cpp["file"])
            vs_hand.append(got[False] / cpp["hand"])
    def summary(x):
        return f"{statistics.median(x):.3f} (range {min(x):.3f}-{max(x):.3f})"
    print(f"cellsort_2D from Python, {mcs} MCS x {rounds} rounds: alone {statistics.median(plain):.0f} MCS/s, "
          f"with a steppable every 10 MCS touching all 193 cells {statistics.median(stepped):.0f} MCS/s; "
          f"ratio {summary(ratios)}")
    if bench:
        print(f"Python alone / C++ file model {summary(vs_file)}; Python alone / C++ hand assembly {summary(vs_hand)}")


if __name__ == "__main__":
    main()
