#!/usr/bin/env python3
"""The statistical guard of a change of sampler (or of anything that changes the random stream):
the same model run with two samplers, SEEDS runs each, and every statistic that describes its
dynamics compared between the two by a two-sample test on the per-run values. Exact samplers
sample the same Markov chain, so every statistic must agree within the runs' own spread.

usage: sampler_guard.py A B [--seeds N] [--mcs N] [--out DIR] [--preset NAME] [--model FILE...]
                            [--key KEY] [--tissues-only] [--model-set KEY=VALUE...]
  A, B      two values of potts.sampler (e.g. pairs uniform: today's default and the reference), or
            of --key (e.g. --key potts.uniform_draws serial lanes --tissues-only: the tissues' draws)
The paper's cell (--preset, default R15-phi0.10-lambda200): compartment volumes, the cell's speed
over 10, 100 and 1 000 MCS, its MSD at 100, 1 000 and 10 000 MCS, |Π_CN−N|, the lamellipodium
volume and the share of runs that detached. Each tissue model (--model, default cellsort 2D and 3D):
the like-contact share of cell-cell bonds and the bond counts at a quarter, half and the end of
the run. Rule: Welch's t of the two samplers' per-run means within ±TOLERANCE (3: about one false
alarm in 400 per statistic for equal samplers); the detachment shares by Fisher's exact test, p > 0.01.
Writes DIR/guard.md (the table) and exits 1 when a statistic fails.
"""
import argparse
import csv
import glob
import json
import math
import os
import subprocess
import sys

TOLERANCE = 3.0
HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def mean(v):
    return sum(v) / len(v) if v else math.nan


def welch(a, b):
    """(difference of means, its standard error, t) of two samples of per-run values."""
    na, nb = len(a), len(b)
    if na < 2 or nb < 2:
        return math.nan, math.nan, math.nan
    ma, mb = mean(a), mean(b)
    va = sum((x - ma) ** 2 for x in a) / (na - 1)
    vb = sum((x - mb) ** 2 for x in b) / (nb - 1)
    se = math.sqrt(va / na + vb / nb)
    d = ma - mb
    return d, se, (d / se if se > 0 else (0.0 if d == 0 else math.inf))


def fisher_two_sided(k1, n1, k2, n2):
    """Fisher's exact test of two proportions k1/n1, k2/n2 (two-sided, by summing the tables no
    more probable than the observed one)."""
    k = k1 + k2
    comb = math.comb
    total = comb(n1 + n2, k)
    p_obs = comb(n1, k1) * comb(n2, k2) / total
    p = 0.0
    for x in range(max(0, k - n2), min(k, n1) + 1):
        px = comb(n1, x) * comb(n2, k - x) / total
        if px <= p_obs * (1 + 1e-9):
            p += px
    return min(1.0, p)


def run_batch(binary, args, out):
    cmd = [binary, "--log-level", "warn", "batch", *args, "--out", out]
    code = subprocess.call(cmd)
    if code not in (0, 3):  # 3: some runs stopped at a detachment (they count)
        sys.exit(f"sampler_guard: {' '.join(cmd)} exited {code}")


# ----- the paper's cell ------------------------------------------------------------------------


def cell_statistics(run_dir, warmup=1000):
    """Per-run statistics of one crawling-cell run (a row every 10 MCS)."""
    rows = [r for r in read_csv(os.path.join(run_dir, "trajectory.csv")) if float(r["mcs"]) >= warmup]
    status = json.load(open(os.path.join(run_dir, "summary.json")))["status"]
    t = [float(r["mcs"]) for r in rows]
    xy = [(float(r["x_cell"]), float(r["y_cell"])) for r in rows]
    dt = t[1] - t[0]
    out = {"detached": status.startswith("stopped")}
    for name in ("nucleus", "cytoplasm", "lamellipodium"):
        out[f"V_{name}"] = mean([float(r[f"V_{name}"]) for r in rows])
    for delta in (10, 100, 1000):
        k = int(round(delta / dt))
        d = [math.dist(xy[i], xy[i + k]) / delta for i in range(len(xy) - k)]
        out[f"speed over {delta} MCS"] = mean(d)
    for lag in (100, 1000, 10000):
        k = int(round(lag / dt))
        d = [math.dist(xy[i], xy[i + k]) ** 2 for i in range(len(xy) - k)]
        out[f"MSD at {lag} MCS"] = mean(d) if d else math.nan
    pi = []
    for r in rows:
        pi.append(math.hypot(float(r["x_body"]) - float(r["x_nucleus"]), float(r["y_body"]) - float(r["y_nucleus"])))
    out["|Pi_CN-N|"] = mean(pi)
    return out


# ----- tissue models -----------------------------------------------------------------------------


def tissue_statistics(run_dir):
    rows = read_csv(os.path.join(run_dir, "contacts.csv"))
    pairs = [k for k in rows[0] if k != "mcs" and "medium" not in k.split("-")]
    like = [k for k in pairs if k.split("-")[0] == k.split("-")[1]]
    out = {}
    for share in (0.25, 0.5, 1.0):
        r = rows[min(len(rows) - 1, int(round(share * (len(rows) - 1))))]
        total = sum(float(r[k]) for k in pairs)
        out[f"like share at MCS {r['mcs']}"] = sum(float(r[k]) for k in like) / total if total else math.nan
        for k in pairs:
            out[f"{k} bonds at MCS {r['mcs']}"] = float(r[k])
    return out


def compare(label, a_runs, b_runs):
    """Markdown rows comparing per-run statistics; (rows, failures)."""
    rows, fails = [], 0
    keys = [k for k in a_runs[0] if k != "detached"]
    for k in keys:
        va = [r[k] for r in a_runs if math.isfinite(r[k])]
        vb = [r[k] for r in b_runs if math.isfinite(r[k])]
        d, se, t = welch(va, vb)
        ok = math.isfinite(t) and abs(t) <= TOLERANCE
        fails += not ok
        rows.append(f"| {label} | {k} | {mean(va):.6g} | {mean(vb):.6g} | {d:+.3g} ± {se:.2g} | {t:+.2f} | {'ok' if ok else '**fails**'} |")
    if "detached" in a_runs[0]:
        ka, kb = sum(r["detached"] for r in a_runs), sum(r["detached"] for r in b_runs)
        p = fisher_two_sided(ka, len(a_runs), kb, len(b_runs))
        ok = p > 0.01
        fails += not ok
        rows.append(f"| {label} | runs detached | {ka}/{len(a_runs)} | {kb}/{len(b_runs)} | | Fisher p = {p:.3g} | {'ok' if ok else '**fails**'} |")
    return rows, fails


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--seeds", type=int, default=8)
    ap.add_argument("--mcs", type=int, default=30000)
    ap.add_argument("--preset", default="R15-phi0.10-lambda200")
    ap.add_argument("--model", nargs="*", default=[os.path.join(ROOT, "examples", "models", "cellsort_2d.toml"),
                                                   os.path.join(ROOT, "examples", "models", "cellsort_3d.toml")])
    ap.add_argument("--model-steps", type=int, default=2000, help="potts.steps of the tissue models (0: the file's)")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "sampler-guard"))
    ap.add_argument("--key", default="potts.sampler", help="the key A and B are values of (the paper's cell: potts.sampler only)")
    ap.add_argument("--tissues-only", action="store_true", help="only the tissue models (for a key the paper's cell does not have)")
    ap.add_argument("--model-set", action="append", default=[], metavar="KEY=VALUE", help="an override for both sides' tissue runs")
    ap.add_argument("--b-set", action="append", default=[], metavar="KEY=VALUE",
                    help="an override for B's runs of the paper's cell only: a known difference, to check that the guard sees it")
    ap.add_argument("--binary", default=os.environ.get("CELLPOTTS_BIN", os.path.join(ROOT, "build", "bin", "cellpotts")))
    o = ap.parse_args()
    if o.seeds < 2:
        sys.exit("sampler_guard: --seeds must be at least 2 (the test needs each sampler's spread)")
    seeds = f"1-{o.seeds}"
    md = [f"# Sampler guard: {o.key} = {o.a} against {o.b}" + (f" ({', '.join(o.model_set)})" if o.model_set else ""), "",
          f"{o.seeds} runs per sampler (seeds {seeds}); Welch's t of the per-run values within ±{TOLERANCE}; "
          "detachments by Fisher's exact test (p > 0.01). Generated by `scripts/sampler_guard.py`.", "",
          "| model | statistic | " + o.a + " | " + o.b + " | difference ± SE | t | verdict |", "|---|---|---|---|---|---|---|"]
    fails = 0
    per = {}
    if o.key != "potts.sampler" and not o.tissues_only:
        sys.exit("sampler_guard: --key other than potts.sampler needs --tissues-only (the paper's cell has no such key)")
    for side, s, extra in (() if o.tissues_only else (("A", o.a, []), ("B", o.b, [x for kv in o.b_set for x in ("--set", kv)]))):
        out = os.path.join(o.out, "cell", s + "".join("," + kv for kv in (o.b_set if side == "B" else [])))
        run_batch(o.binary, ["--preset", o.preset, "--seeds", seeds, "--mcs", str(o.mcs), "--jobs", str(o.jobs),
                             "--set", f"potts.sampler={s}", "--set", "record_every=10", "--set", "snapshot_every=0", *extra], out)
        per[side] = [cell_statistics(d) for d in sorted(glob.glob(os.path.join(out, o.preset, "seed-*")))]
    if o.b_set:
        o.model = []  # a power check of the cell's statistics only
    if not o.tissues_only:
        rows, f = compare(o.preset, per["A"], per["B"])
        md += rows
        fails += f
    for model in o.model:
        name = os.path.splitext(os.path.basename(model))[0]
        per = {}
        for side, s in (("A", o.a), ("B", o.b)):
            out = os.path.join(o.out, name, s)
            extra = ["--set", f"potts.steps={o.model_steps}"] if o.model_steps else []
            both = [x for kv in o.model_set for x in ("--set", kv)]
            run_batch(o.binary, ["--model", model, "--seeds", seeds, "--jobs", str(o.jobs), "--set", f"{o.key}={s}",
                                 "--set", "output.frame_every=0", *both, *extra], out)
            dirs = sorted(d for d in glob.glob(os.path.join(out, "**", "contacts.csv"), recursive=True))
            per[side] = [tissue_statistics(os.path.dirname(d)) for d in dirs]
        rows, f = compare(name, per["A"], per["B"])
        md += rows
        fails += f
    md += ["", f"**{'every statistic agrees' if fails == 0 else f'{fails} statistic(s) fail'}.**", ""]
    os.makedirs(o.out, exist_ok=True)
    with open(os.path.join(o.out, "guard.md"), "w") as fh:
        fh.write("\n".join(md) + "\n")
    print("\n".join(md))
    sys.exit(1 if fails else 0)


if __name__ == "__main__":
    main()
