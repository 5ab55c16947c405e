#!/usr/bin/env python3
"""The cost of Python steppables (docs/benchmarks.md): CompuCell3D's cellsort_2D
(examples/models/cellsort_2d.toml) stepped from Python alone, and with a steppable every 10 MCS
that reads every cell and sets every cell's volume constraint (CompuCell3D's
`for cell in self.cell_list: cell.targetVolume = ...`), alternating A/B rounds, medians.

    PYTHONPATH=build/python python3 benchmarks/python_steppable.py [ROUNDS] [MCS]
"""
import os
import statistics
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


def main():
    rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 5
    mcs = int(sys.argv[2]) if len(sys.argv) > 2 else 2000
    plain, stepped, ratios = [], [], []
    for r in range(rounds):
        order = (False, True) if r % 2 == 0 else (True, False)
        got = {w: timed(w, mcs) for w in order}
        plain.append(got[False])
        stepped.append(got[True])
        ratios.append(got[True] / got[False])
    print(f"cellsort_2D from Python, {mcs} MCS x {rounds} rounds: alone {statistics.median(plain):.0f} MCS/s, "
          f"with a steppable every 10 MCS touching all 193 cells {statistics.median(stepped):.0f} MCS/s; "
          f"ratio {statistics.median(ratios):.3f} (range {min(ratios):.3f}-{max(ratios):.3f})")


if __name__ == "__main__":
    main()
