#!/usr/bin/env python3
"""The tables and figures of docs/reproduction/ from the output of scripts/reproduce-paper.sh.

usage: reproduction_report.py OUT DOCS
OUT holds runs/<set>/seed-<n>/ and analysis-{cell,body}/<set>/ (cellpotts analyze outputs);
each analysed set is condensed into DOCS/data/<set>.json (the store, committed), and DOCS
receives README.md (tables, the paper's conclusions checked, costs) and figures/*.png, drawn
from the store alone. OUT = "-" renders the store without collecting.
       reproduction_report.py --done DOCS SET MCS RUNS MAX_SEEDS   "yes" when the stored set needs no runs
       reproduction_report.py --count RUNS_DIR MCS                  "complete tried" of a set's runs
       reproduction_report.py --choose RUNS_DIR MCS RUNS MAX_SEEDS  the runs to analyse; the censoring's
Needs numpy and matplotlib (Debian: python3-numpy python3-matplotlib).
"""
import csv
import glob
import itertools
import json
import math
import os
import re
import sys

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402

# The paper's own numbers (Thomas et al., Physica A 587 (2022) 126511): its text gives S for
# R15-phi0.30-lambda150 and, in the caption of Fig. 4, dtau_opt for two sets; Fig. 5 gives the
# power laws fitted to dtau_opt(S) and alpha_opt(S) over all its sets. Table S2 (all sets) is in
# the supplement, which we do not have.
PAPER = {
    "R15-phi0.30-lambda150": {"S": 9.46e-2, "tau_opt": 0.672},
    "R15-phi0.10-lambda200": {"tau_opt": 0.048},
}
QUANTITY = {"S": "S", "tau_opt": "Δτ_opt"}
# Fortuna et al. 2020, Table 2, as the paper quotes it (its S values come from there): P in MCS.
FORTUNA = {
    "R15-phi0.10-lambda150": {"P": 6878, "S": 9.68e-3},
    "R15-phi0.10-lambda175": {"P": 12546, "S": 9.84e-4},
    "R15-phi0.10-lambda200": {"P": 23265, "S": 3.93e-4},
    "R15-phi0.30-lambda150": {"P": 11987, "S": 9.46e-2},
}
RULE = "rule: the paper's value inside our 95 % interval"
TAU_LAW = (1.932, 0.455)            # dtau_opt = a S^b
ALPHA_LAW = (2.022, 1.115, 0.397)   # alpha_opt = c - d S^e
KINDS = ["L-N", "L-CN", "C-N", "CN-N", "C-CN"]
NAME = re.compile(r"R(\d+)-phi([0-9.]+)-lambda(\d+)")


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def num(x):
    try:
        return float(x)
    except (TypeError, ValueError):
        return math.nan


def g3(x):
    if x is None or not math.isfinite(x):
        return "–"
    if x != 0 and (abs(x) < 1e-3 or abs(x) >= 1e4):
        m, e = f"{x:.2e}".split("e")
        return f"{m}·10^{int(e)}"
    if abs(x) >= 1e3:
        return f"{x:.0f}"
    return f"{x:.3g}"


def ci(lo_hi):
    return f"[{g3(lo_hi[0])}, {g3(lo_hi[1])}]" if lo_hi else ""


# ----- the store: per-set results kept in the repository -----------------------------------------
#
# Raw runs (about 0.4-2 MB of trajectory per run) stay outside the repository; what the tables and
# figures need from a set's runs and its analyses is condensed into STORE/<set>.json (~30 kB), which
# is committed. A later sitting on another machine re-runs only the sets it needs and renders the
# page from the store, so a sweep accumulates across machines and sittings.

STORE_FORMAT = 2
MSD_POINTS = 160  # log-spaced lags kept of a set's MSD (the figures draw ~100)


def thin_log(rows, points):
    """The rows at about `points` log-spaced lags (always the first and the last)."""
    if len(rows) <= points:
        return rows
    keep = sorted({int(round(x)) for x in np.geomspace(1, len(rows), points)})
    return [rows[k - 1] for k in keep]


def compact(x):
    """A CSV field as a number with 7 significant digits (plenty for tables and figures), else as is."""
    v = num(x)
    return float(f"{v:.7g}") if math.isfinite(v) else x


def columns(rows, names, where=None):
    """Selected columns of CSV rows, stored column-wise ({"columns": [...], "rows": [[...], ...]})."""
    return {"columns": names, "rows": [[compact(r[k]) for k in names] for r in rows if where is None or where(r)]}


def correlation(rows, kind):
    pts = [(num(r["norm_polarization"]), num(r["speed"])) for r in rows if r["kind"] == kind]
    pts = [(a, b) for a, b in pts if math.isfinite(a) and math.isfinite(b)]
    if len(pts) <= 10:
        return {"n": len(pts), "r": None}
    a, b = np.array(pts).T
    return {"n": len(pts), "r": float(np.corrcoef(a, b)[0, 1])}


def centred_counts(run_dirs, R, warmup=1000, threshold=0.5):
    """Frames after the warm-up, and those in which the lamellipodium's centre lies within
    threshold·R of the body's (cytoplasm + nucleus) in the substrate plane: a lamellipodium around
    the body (the ring, or a symmetric spread) rather than a front."""
    near = total = 0
    for d in run_dirs:
        path = os.path.join(d, "trajectory.csv")
        if not os.path.exists(path):
            continue
        for r in read_csv(path):
            if num(r["mcs"]) < warmup or not math.isfinite(num(r["x_lamellipodium"])):
                continue
            total += 1
            near += math.hypot(num(r["x_lamellipodium"]) - num(r["x_body"]), num(r["y_lamellipodium"]) - num(r["y_body"])) < threshold * R
    return {"near": near, "total": total}


def run_records(run_dirs):
    out = []
    for d in run_dirs:
        path = os.path.join(d, "summary.json")
        if os.path.exists(path):
            j = json.load(open(path))
            out.append({k: j[k] for k in ("seed", "status", "mcs_done", "wall_seconds")})
    return out


def condense(out, name):
    """The store record of one set from OUT's runs/<set>/ and analysis-{cell,body}/<set>/."""
    R = int(NAME.fullmatch(name)[1])
    cell = os.path.join(out, "analysis-cell", name)
    table = lambda f: read_csv(os.path.join(cell, f))  # noqa: E731
    body = os.path.join(out, "analysis-body", name, "summary.json")
    run_dirs = sorted(glob.glob(os.path.join(out, "runs", name, "seed-*")))
    speed_polarization = table("speed_polarization.csv")
    return {
        "format": STORE_FORMAT, "set": name,
        "analysed_runs": [os.path.basename(x) for x in open(os.path.join(cell, "runs.txt")).read().split()] if os.path.exists(os.path.join(cell, "runs.txt")) else [],
        "runs": run_records(run_dirs),
        "centred": centred_counts(run_dirs, R),
        "summary": json.load(open(os.path.join(cell, "summary.json"))),
        "body_summary": json.load(open(body)) if os.path.exists(body) else None,
        "tables": {
            "msd.csv": columns(thin_log(table("msd.csv"), MSD_POINTS), ["lag", "lag_natural", "msd_natural", "model_modified", "model_classic"]),
            "speed.csv": columns(table("speed.csv"), ["lag", "delta_natural", "mean_speed", "mean_speed_natural"]),
            "polarization.csv": columns(table("polarization.csv"), ["kind", "lag", "delta_natural", "xi", "u_parallel"]),
            "speed_histograms.csv": columns(table("speed_histograms.csv"), ["kind", "pi_low", "pi_high", "u_low", "u_high", "fraction"],
                                            lambda r: r["kind"] == "CN-N"),
        },
        "speed_polarization_correlation": {k: correlation(speed_polarization, k) for k in KINDS},
    }


def write_json(path, record):
    """Atomically: a reader never sees half a record."""
    os.makedirs(os.path.dirname(path), exist_ok=True)
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        json.dump(record, f, indent=None, separators=(",", ":"), sort_keys=True)
        f.write("\n")
    os.replace(tmp, path)


def finished(record, mcs=0):
    """Runs of a stored set that completed (at least `mcs` MCS) or stopped at a detachment."""
    return sum(1 for r in record["runs"]
               if r["status"] == "stopped: detachment" or (r["status"] == "completed" and r["mcs_done"] >= mcs))


def share(counts):
    """near/total of centred_counts, None without frames."""
    return counts["near"] / counts["total"] if counts["total"] else None


def collect(out, store):
    """Condenses every analysed set of OUT into STORE. A stored set is replaced only by one with at
    least as many finished runs (a partial re-run elsewhere never overwrites a complete set)."""
    changed = 0
    for d in sorted(glob.glob(os.path.join(out, "analysis-cell", "R*"))):
        name = os.path.basename(d)
        if not (NAME.fullmatch(name) and os.path.exists(os.path.join(d, "summary.json"))):
            continue
        record = condense(out, name)
        path = os.path.join(store, name + ".json")
        if os.path.exists(path) and finished(json.load(open(path))) > finished(record):
            print(f"reproduction_report: keeping the stored {name} (more runs than {out})")
            continue
        write_json(path, record)
        changed += 1
    changed += collect_phi_question(out, store)
    return changed


class DataSet:
    def __init__(self, record):
        self.name = name = record["set"]
        m = NAME.fullmatch(name)
        self.R, self.phi, self.lam = int(m[1]), float(m[2]), int(m[3])
        self.record = record
        self.summary = record["summary"]
        self.body = record["body_summary"]
        self.runs = record["runs"]
        m = self.summary["modified_furth"]
        self.D, self.P, self.S = m["D"], m["P"], m["S"]
        b = m.get("bootstrap", {})
        self.ciD, self.ciP, self.ciS = b.get("D"), b.get("P"), b.get("S")
        o = self.summary["optimal_interval"]
        self.tau_opt, self.alpha_opt, self.dt_opt, self.lag_opt = o["tau_opt"], o["alpha_opt"], o["dt_opt"], o["lag_opt"]
        self.T, self.L = self.summary["natural_units"]["time"], self.summary["natural_units"]["length"]
        self.speed_opt = self.summary["speed_at_dt_opt"]["mean_speed_natural"]
        self.pol = self.summary["polarization_at_dt_opt"]
        self.finished = finished(record)
        self.detached = sum(1 for r in self.runs if r["status"].startswith("stopped"))
        self.wall = sum(r["wall_seconds"] for r in self.runs)
        c = share(record["centred"])
        self.centred = math.nan if c is None else c
        self.mcs = sum(r["mcs_done"] for r in self.runs)

    def table(self, name):
        t = self.record["tables"][name]
        return [dict(zip(t["columns"], row)) for row in t["rows"]]


def load(store):
    sets = []
    for path in sorted(glob.glob(os.path.join(store, "R*.json"))):
        record = json.load(open(path))
        if record.get("format") != STORE_FORMAT:
            sys.exit(f"reproduction_report: {path}: store format {record.get('format')}, this script reads {STORE_FORMAT}")
        sets.append(DataSet(record))
    return sets


# ----- figures ---------------------------------------------------------------------------------


def save(fig, docs, name):
    os.makedirs(os.path.join(docs, "figures"), exist_ok=True)
    path = os.path.join(docs, "figures", name)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return f"figures/{name}"


def fig_msd_speed(sets, R, docs):
    """Fig. 3: MSD and <u>_delta in natural units, phi = 0.10, the three lambda_F."""
    chosen = [s for s in sets if s.R == R and abs(s.phi - 0.10) < 1e-9]
    if not chosen:
        return None
    fig, ax = plt.subplots(1, 2, figsize=(12, 4.8))
    for s, c in zip(chosen, ["k", "r", "g"]):
        msd = s.table("msd.csv")
        x = np.array([num(r["lag_natural"]) for r in msd])
        y = np.array([num(r["msd_natural"]) for r in msd])
        model = np.array([num(r["model_modified"]) for r in msd]) / s.L**2
        classic = np.array([num(r["model_classic"]) for r in msd]) / s.L**2
        ax[0].loglog(x, y, "o", ms=3, color=c, label=f"λ_F = {s.lam}: measured")
        ax[0].loglog(x, model, "-", color=c, lw=1, label=f"λ_F = {s.lam}: modified Fürth, S = {g3(s.S)}")
        ax[0].loglog(x, classic, "--", color="0.6", lw=0.8)
        ax[0].axvline(s.tau_opt, color=c, ls=":", lw=1)
        sp = s.table("speed.csv")
        ax[1].loglog([num(r["delta_natural"]) for r in sp], [num(r["mean_speed_natural"]) for r in sp], "o-", ms=3, color=c,
                     label=f"λ_F = {s.lam}")
        ax[1].axvline(s.tau_opt, color=c, ls=":", lw=1)
    ax[0].set_xlabel("Δτ (units of P)")
    ax[0].set_ylabel("⟨|Δρ|²⟩ (units of 2DP/(1−S))")
    ax[0].legend(fontsize=7)
    ax[0].set_title(f"R = {R}, φ = 0.10: MSD (grey dashed: classic Fürth; dotted: Δτ_opt)", fontsize=9)
    ax[1].set_xlabel("δ (units of P)")
    ax[1].set_ylabel("⟨u⟩_δ (natural units)")
    ax[1].legend(fontsize=8)
    ax[1].set_title("mean speed over an interval δ", fontsize=9)
    # A speed axis often spans less than a decade: label 1, 2, 5 of every decade, not only powers of ten.
    ax[1].yaxis.set_major_locator(matplotlib.ticker.LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
    ax[1].yaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _: f"{v:g}"))
    ax[1].yaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    return save(fig, docs, f"fig3_R{R}.png")


def fig_xi(sets, R, docs):
    """Fig. 4: xi_beta(delta) for CN-N, L-CN, L-N at (0.10, 200) and (0.30, 150)."""
    wanted = [(0.10, 200, "filled"), (0.30, 150, "open")]
    fig, ax = plt.subplots(figsize=(7.5, 5))
    colours = {"CN-N": "g", "L-CN": "b", "L-N": "r"}
    drew = False
    for phi, lam, style in wanted:
        s = next((s for s in sets if s.R == R and abs(s.phi - phi) < 1e-9 and s.lam == lam), None)
        if not s:
            continue
        if not (num(s.P) >= 1.0):
            # A fit whose persistence time collapsed (P < 1 MCS: the cell does not move
            # persistently) has no meaningful δ/P axis: say so instead of drawing at δ/P ~ 10^12.
            ax.plot([], [], " ", label=f"φ = {phi:.2f}, λ_F = {lam}: not drawn (fitted P = {g3(num(s.P))} MCS)")
            continue
        rows = s.table("polarization.csv")
        for kind, c in colours.items():
            pts = [(num(r["delta_natural"]), num(r["xi"])) for r in rows if r["kind"] == kind]
            if not pts:
                continue
            x, y = zip(*pts)
            ax.semilogx(x, y, "o-" if style == "filled" else "o--", ms=4, color=c, mfc=c if style == "filled" else "none",
                        label=f"{kind}, φ = {phi:.2f}, λ_F = {lam}")
            drew = True
        # The value goes in the legend: a label beside the line would sit on the curves' peak.
        ax.axvline(s.tau_opt, color="m", ls=":", lw=1.2, label=f"Δτ_opt = {g3(s.tau_opt)}, φ = {phi:.2f}, λ_F = {lam}")
    if not drew:
        plt.close(fig)
        return None
    ax.set_xlabel("δ (units of P)")
    ax.set_ylabel("ξ = ⟨cos θ⟩ / ⟨|sin θ|⟩")
    ax.set_title(f"R = {R}: polarization against displacement (magenta: Δτ_opt)", fontsize=9)
    ax.legend(fontsize=7, loc="best")
    return save(fig, docs, f"fig4_R{R}.png")


def fit_power_laws(S, tau, alpha):
    """tau = a S^b (log-log line); alpha = c - d S^e (e on a grid, c and d by least squares)."""
    S, tau, alpha = map(np.asarray, (S, tau, alpha))
    b, loga = np.polyfit(np.log(S), np.log(tau), 1)
    best = None
    for e in np.linspace(0.1, 1.0, 901):
        A = np.column_stack([np.ones_like(S), -S**e])
        coef, res, *_ = np.linalg.lstsq(A, alpha, rcond=None)
        rss = float(np.sum((A @ coef - alpha) ** 2))
        if best is None or rss < best[0]:
            best = (rss, coef[0], coef[1], e)
    return (math.exp(loga), b), (best[1], best[2], best[3])


def fig_laws(sets, docs):
    """Fig. 5: dtau_opt and alpha_opt against S, every set; the paper's laws and ours."""
    pts = [s for s in sets if s.S > 0]
    if len(pts) < 3:
        return None, None
    S = np.array([s.S for s in pts])
    tau = np.array([s.tau_opt for s in pts])
    alpha = np.array([s.alpha_opt for s in pts])
    (a, b), (c, d, e) = fit_power_laws(S, tau, alpha)
    grid = np.geomspace(S.min() / 1.5, min(0.99, S.max() * 1.5), 200)
    fig, ax = plt.subplots(figsize=(7.5, 5))
    markers = {10: "s", 15: "o", 20: "^"}
    for R in sorted({s.R for s in pts}):
        sel = [i for i, s in enumerate(pts) if s.R == R]
        ax.loglog(S[sel], tau[sel], markers[R], color="m", mfc="none", label=f"Δτ_opt, R = {R}")
        ax.loglog(S[sel], alpha[sel], markers[R], color="purple", label=f"α_opt, R = {R}")
    ax.loglog(grid, TAU_LAW[0] * grid ** TAU_LAW[1], "-", color="m", lw=1, label="paper: 1.932 S^0.455")
    ax.loglog(grid, ALPHA_LAW[0] - ALPHA_LAW[1] * grid ** ALPHA_LAW[2], "-", color="purple", lw=1,
              label="paper: 2.022 − 1.115 S^0.397")
    ax.loglog(grid, a * grid**b, "--", color="k", lw=0.8, label=f"ours: {a:.3f} S^{b:.3f}")
    ax.loglog(grid, c - d * grid**e, ":", color="k", lw=0.8, label=f"ours: {c:.3f} − {d:.3f} S^{e:.3f}")
    for name, v in PAPER.items():
        if "S" in v:
            ax.loglog([v["S"]], [v["tau_opt"]], "*", ms=12, color="orange", label=f"paper, {name}")
    ax.set_xlabel("S")
    ax.set_ylabel("Δτ_opt (units of P), α_opt")
    ax.set_title("Optimal interval and slope against S (one point per parameter set)", fontsize=9)
    ax.legend(fontsize=7, loc="lower right")
    return save(fig, docs, "fig5.png"), ((a, b), (c, d, e))


def fig_speed_polarization(sets, docs):
    """Fig. 6: <u> at dt_opt against <|Pi_CN-N|>, one point per set."""
    fig, ax = plt.subplots(figsize=(7.5, 5))
    markers = {150: "s", 175: "o", 200: "^"}
    colours = {0.05: "tab:blue", 0.10: "tab:green", 0.20: "tab:orange", 0.30: "tab:red"}
    seen = set()
    for s in sets:
        p = s.pol.get("CN-N")
        if not p:
            continue
        label = f"φ = {s.phi:.2f}" if s.phi not in seen else None
        seen.add(s.phi)
        ax.plot(p["mean_norm"] / s.summary["settings"].get("length_scale", 1.0) if False else p["mean_norm"], s.speed_opt,
                markers.get(s.lam, "o"), color=colours.get(round(s.phi, 2), "k"), ms=4 + s.R / 5, label=label, mfc="none")
    for lam, mk in markers.items():
        ax.plot([], [], mk, color="k", mfc="none", label=f"λ_F = {lam}")
    ax.set_xlabel("⟨|Π_CN−N|⟩ at Δt_opt (units of R)")
    ax.set_ylabel("⟨u⟩ at Δt_opt (natural units)")
    ax.set_title("Speed against polarization, one point per set (marker size: R)", fontsize=9)
    ax.legend(fontsize=7)
    return save(fig, docs, "fig6.png")


def fig_histograms(sets, R, docs):
    """Fig. 7: |u| at dt_opt by quartile of |Pi_CN-N|, for the two sets of Fig. 4."""
    chosen = [s for s in sets if s.R == R and ((abs(s.phi - 0.10) < 1e-9 and s.lam == 200) or (abs(s.phi - 0.30) < 1e-9 and s.lam == 150))]
    if not chosen:
        return None
    fig, ax = plt.subplots(1, len(chosen), figsize=(6 * len(chosen), 4.5), squeeze=False)
    for a, s in zip(ax[0], chosen):
        rows = [r for r in s.table("speed_histograms.csv") if r["kind"] == "CN-N"]
        quartiles = sorted({(num(r["pi_low"]), num(r["pi_high"])) for r in rows})
        for (lo, hi), c in zip(quartiles, ["tab:blue", "tab:green", "tab:olive", "tab:red"]):
            q = [r for r in rows if num(r["pi_low"]) == lo and num(r["pi_high"]) == hi]
            x = [0.5 * (num(r["u_low"]) + num(r["u_high"])) * s.T / s.L for r in q]
            a.plot(x, [num(r["fraction"]) for r in q], "o-", ms=3, color=c, label=f"|Π| in [{g3(lo)}, {g3(hi)}] R")
        a.set_xlabel("|u| at Δt_opt (natural units)")
        a.set_ylabel("fraction of windows")
        # As in Fig. 4: with a collapsed P the natural speed unit L/T means nothing; say so.
        degenerate = "" if num(s.P) >= 1.0 else f"\nfit degenerate (P = {g3(num(s.P))} MCS): an immobile cell, no speed unit"
        a.set_title(f"R = {R}, φ = {s.phi:.2f}, λ_F = {s.lam}{degenerate}", fontsize=9)
        a.legend(fontsize=7)
    return save(fig, docs, f"fig7_R{R}.png")


# ----- the paper's conclusions, checked ---------------------------------------------------------


def conclusions(sets):
    """The four conclusions checked: (lines for the page, [(conclusion, ours in brief, agrees)]).
    Agreement is a stated rule, printed beside each verdict."""
    lines, verdicts = [], []
    # 1. Which polarization vector predicts displacement best: the largest xi at dt_opt.
    best = {}
    for s in sets:
        xs = {k: s.pol[k]["xi"] for k in KINDS if k in s.pol and math.isfinite(s.pol[k]["xi"])}
        if xs:
            k = max(xs, key=xs.get)
            best[k] = best.get(k, 0) + 1
    lines.append("1. **Best predictor of displacement** (largest ξ at Δt_opt, sets counted): " +
                 ", ".join(f"{k}: {best.get(k, 0)}" for k in KINDS) +
                 ". The paper: Π_C−N / Π_CN−N (same direction); L−N and L−CN weaker.")
    body_best = sum(best.get(k, 0) for k in ("C-N", "CN-N", "C-CN"))  # one direction when the nucleus is the body's centre
    counted = sum(best.values())
    top = max(best, key=best.get) if best else "–"
    verdicts.append(("Π_CN−N (= Π_C−N) predicts displacement best", f"{top} in {best.get(top, 0)} of {counted} sets; "
                     f"the C/CN−N direction in {body_best}", "most sets pick the C/CN−N direction", body_best * 2 > counted))
    # 2. dtau_opt from the fit against the delta of maximum xi (CN-N).
    ratios = []
    for s in sets:
        rows = [r for r in s.table("polarization.csv") if r["kind"] == "CN-N" and math.isfinite(num(r["xi"]))]
        if rows:
            top = max(rows, key=lambda r: num(r["xi"]))
            ratios.append((s.name, num(top["delta_natural"]) / s.tau_opt))
    within = [n for n, r in ratios if 0.5 <= r <= 2]
    med = float(np.median([r for _, r in ratios])) if ratios else math.nan
    lines.append(f"2. **Δτ_opt from the modified Fürth fit against the δ where ξ_CN−N peaks**: peak/Δτ_opt median "
                 f"{g3(med)}; within a factor 2 in {len(within)} of {len(ratios)} sets. The paper: the peak of ξ for Π_CN−N "
                 "is closest to Δτ_opt, except for the poorly polarized φ = 0.30, λ_F = 150.")
    verdicts.append(("Δτ_opt (modified Fürth) is where ξ_CN−N peaks", f"within a factor 2 in {len(within)} of {len(ratios)} sets",
                     "within a factor 2 in most sets", len(within) * 2 > len(ratios)))
    # 3. |Pi| as a predictor of speed only for polarized cells.
    corr = []
    for s in sets:
        c = s.record["speed_polarization_correlation"]["CN-N"]
        if c["r"] is not None and "CN-N" in s.pol:
            corr.append((s.pol["CN-N"]["mean_norm"], c["r"], s.name))
    if corr:
        corr.sort()
        half = len(corr) // 2
        lo = np.mean([c for _, c, _ in corr[:half]]) if half else math.nan
        hi = np.mean([c for _, c, _ in corr[half:]])
        lines.append(f"3. **|Π| as a predictor of speed**: correlation of |u| at Δt_opt with |Π_CN−N| over windows, mean "
                     f"{g3(lo)} over the less polarized half of the sets and {g3(hi)} over the more polarized half "
                     f"(⟨|Π|⟩ from {g3(corr[0][0])} to {g3(corr[-1][0])} R). The paper: |Π| predicts speed only for polarized cells.")
        verdicts.append(("\\|Π\\| predicts speed only for polarized cells", f"correlation {g3(lo)} (less polarized half) vs {g3(hi)} (more)",
                         "larger in the more polarized half", hi > lo))
    # 4. <u_par> converging while <u> diverges as delta -> 0.
    grow_u, grow_par = [], []
    for s in sets:
        sp = {int(r["lag"]): num(r["mean_speed"]) for r in s.table("speed.csv")}
        par = {int(r["lag"]): num(r["u_parallel"]) for r in s.table("polarization.csv") if r["kind"] == "CN-N"}
        if 1 in sp and s.lag_opt in sp and 1 in par and s.lag_opt in par and par[s.lag_opt] > 0:
            grow_u.append(sp[1] / sp[s.lag_opt])
            grow_par.append(par[1] / par[s.lag_opt])
    if grow_u:
        lines.append(f"4. **δ → 0**: from Δt_opt down to the shortest interval (50 MCS), ⟨u⟩_δ grows by a factor "
                     f"{g3(float(np.median(grow_u)))} (median over sets; up to {g3(max(grow_u))}), ⟨u∥⟩_δ (Π_CN−N) by "
                     f"{g3(float(np.median(grow_par)))} (up to {g3(max(grow_par))}). The paper: ⟨u∥⟩ converges, ⟨u⟩ diverges.")
        mu, mp = float(np.median(grow_u)), float(np.median(grow_par))
        verdicts.append(("⟨u∥⟩_δ converges while ⟨u⟩_δ diverges as δ → 0", f"×{g3(mp)} against ×{g3(mu)} (medians)",
                         "⟨u∥⟩ grows < 20 % and less than ⟨u⟩", mp < 1.2 and mp < mu))
    return lines, verdicts


FLAGS = [("P exceeds the longest fitted lag", "P > window"), ("did not converge", "no convergence"),
         ("P is shorter than two sampling intervals", "P < 2 samples: P, S not identifiable"),
         ("dt_opt is shorter than the sampling interval", "Δt_opt < sampling"), ("poorly determined", "S poorly determined"),
         ("S is at its lower bound", "S at 0"), ("S is at its upper bound", "S at bound"), ("at its lower bound", "at a bound"),
         ("at its upper bound", "at a bound")]


def fit_flags(s):
    """The modified fit's identifiability notes, short (none: "–")."""
    found = []
    for note in s.summary.get("notes", []):
        for text, short in FLAGS:
            if text in note and short not in found:
                found.append(short)
                break
    return ", ".join(found) or "–"


def theory():
    """Eq. 12 (dtau_opt(S)) and alpha_opt(S) from this build's cellpotts module: monotone in S, so
    an interval of S maps to an interval of each."""
    here = os.path.dirname(os.path.abspath(__file__))
    for d in (os.path.join(here, "..", "build", "python"),):
        if os.path.isdir(d) and d not in sys.path:
            sys.path.insert(0, d)
    import cellpotts  # noqa: E402 (the build's module: scripts/build.sh)
    return cellpotts.optimal_interval, cellpotts.optimal_slope


def verdict(met):
    return "met" if met else "**not met**"


def peak_delta(s, kind):
    """The delta (natural units) where xi of `kind` peaks, or None."""
    rows = [r for r in s.table("polarization.csv") if r["kind"] == kind and math.isfinite(num(r["xi"]))]
    return num(max(rows, key=lambda r: num(r["xi"]))["delta_natural"]) if rows else None


def closest_peaks(sets):
    """Conclusion 1 by the paper's criterion (Fig. 4): for each set, which polarization vector's
    xi peaks closest to dtau_opt (in log); C-N and C-CN point as CN-N (same direction), so the
    three distinct directions are L-N, L-CN and CN-N. Returns ({kind: sets}, {kind: within x2}, n)."""
    closest, within, n = {}, {}, 0
    for s in sets:
        d = {k: peak_delta(s, k) for k in ("L-N", "L-CN", "CN-N")}
        d = {k: v for k, v in d.items() if v and v > 0 and s.tau_opt > 0}
        if not d:
            continue
        n += 1
        dist = {k: abs(math.log(v / s.tau_opt)) for k, v in d.items()}
        best = min(dist, key=dist.get)
        closest[best] = closest.get(best, 0) + 1
        for k, x in dist.items():
            within[k] = within.get(k, 0) + (x <= math.log(2))
    return closest, within, n


def at_a_glance(sets, verdicts):
    """The first table of the page: every quantitative claim of the paper, ours beside it, one
    rule for a number (the paper's value inside our 95 % interval; intervals of dtau_opt and
    alpha_opt mapped from S's through Eq. 12), the paper's own criterion for a conclusion, and
    our stricter tests labelled as ours."""
    tau_of, alpha_of = theory()
    md = ["## At a glance", "",
          f"One {RULE} (bootstrap over runs; Δτ_opt's interval is S's mapped through Eq. 12, so a "
          "Δτ_opt row is not independent evidence from its S row). A conclusion is judged by the paper's own "
          "criterion; our additional tests are marked *ours*.", "",
          "| the paper says | ours [95 %] | verdict |", "|---|---|---|"]
    by_name = {s.name: s for s in sets}
    for name, vals in PAPER.items():
        s = by_name.get(name)
        for k, v in vals.items():
            if not s:
                md.append(f"| {name}: {QUANTITY[k]} = {g3(v)} | not run yet | – |")
                continue
            lo, hi = s.ciS or (math.nan, math.nan)
            if k == "S":
                md.append(f"| {name}: S = {g3(v)} | {g3(s.S)} {ci(s.ciS)} | {RULE}: {verdict(lo <= v <= hi)} |")
            else:
                tlo, thi = tau_of(lo), tau_of(hi)
                md.append(f"| {name}: Δτ_opt = {g3(v)} (Eq. 12 at S = {g3(FORTUNA.get(name, {}).get('S', math.nan))}) | "
                          f"{g3(s.tau_opt)} [{g3(tlo)}, {g3(thi)}] | {RULE}: {verdict(tlo <= v <= thi)} |")
    for name, vals in FORTUNA.items():
        s = by_name.get(name)
        if not s:
            continue
        plo, phi = s.ciP or (math.nan, math.nan)
        lo, hi = s.ciS or (math.nan, math.nan)
        md.append(f"| {name}: P = {vals['P']} MCS (Fortuna et al. 2020, as quoted) | {g3(s.P)} {ci(s.ciP)} | "
                  f"{RULE}: {verdict(plo <= vals['P'] <= phi)} |")
        if name not in PAPER or "S" not in PAPER[name]:
            md.append(f"| {name}: S = {g3(vals['S'])} (Fortuna et al. 2020, as quoted) | {g3(s.S)} {ci(s.ciS)} | "
                      f"{RULE}: {verdict(lo <= vals['S'] <= hi)} |")
    # Conclusion 1 by position (the paper's Fig. 4 argument).
    closest, within, n = closest_peaks(sets)
    if n:
        top = max(closest, key=closest.get)
        md.append(f"| 1. Π_CN−N predicts displacement best: its ξ peaks closest to Δτ_opt (Fig. 4) | closest: "
                  + ", ".join(f"{k} in {closest.get(k, 0)}" for k in ("CN-N", "L-N", "L-CN")) + f" of {n} sets; within a factor 2: "
                  + ", ".join(f"{k} {within.get(k, 0)}" for k in ("CN-N", "L-N", "L-CN")) +
                  f" | paper's criterion (the most sets' closest peak is CN−N's): {verdict(top == 'CN-N')} |")
    for claim, ours, rule, agrees in verdicts:
        md.append(f"| {claim} (*ours*) | {ours} | *ours*, {rule}: {verdict(agrees)} |")
    # The two theory statements, checked on Eq. 12-13 themselves.
    s_cross = next(x / 10000 for x in range(1, 10000) if tau_of(x / 10000) > 1)
    s_13 = next(x / 10000 for x in range(1, 10000) if alpha_of(x / 10000) < 1.3)
    md.append(f"| α peaks for S ≤ Δτ ≤ 1 | Δτ_opt(S) > 1 for S > {s_cross:.4f} (Δτ_opt(0.3) = {tau_of(0.3):.4f}) | "
              f"Eq. 12 for all S ≤ 1: {verdict(False)} |")
    md.append(f"| S > 0.3 ⇒ α_opt < 1.3 | α_opt(0.3) = {alpha_of(0.3):.4f}; α_opt < 1.3 from S = {s_13:.4f} | "
              f"Eq. 13: {verdict(alpha_of(0.3) < 1.3)} |")
    return md + [""]


# ----- what moves S: analysis choices and the paper-vs-code switches ----------------------------

SWITCHES = [("none", "the cc3d variant (default)"), ("internal_cl", "#1 internal J(C,L) = 20"), ("factin_source", "#2 every L site secretes F"),
            ("protrusion", "#3 extension only"), ("creation", "#4 paper's creation rule"), ("total_volume", "#5 V = 4/3 π R³"),
            ("lid", "#6 no lid"), ("nucleus", "#7 spherical nucleus"), ("all", "all seven (the paper variant)")]
CHOICES = [("default", "whole cell, warm-up 1000, window ¼ of a run, relative weights, pooled"), ("body-centre", "cytoplasm + nucleus centre"),
           ("warmup-10000", "warm-up 10 000 MCS"), ("window-1000", "fit window [0, 1000] MCS"), ("window-10000", "fit window [0, 10 000] MCS"),
           ("unweighted", "unweighted least squares"), ("per-track-msd", "per-track MSD convention")]


PHI_SETS = ["R15-phi0.30-lambda150", "R15-phi0.10-lambda200"]


def summary_row(path):
    if not os.path.exists(os.path.join(path, "summary.json")):
        return None
    j = json.load(open(os.path.join(path, "summary.json")))
    m = j["modified_furth"]
    b = m.get("bootstrap", {})
    cn = j["polarization_at_dt_opt"].get("CN-N", {})
    return [m["D"], m["P"], m["S"], b.get("S"), cn.get("mean_norm"), j["optimal_interval"]["tau_opt"]]


def collect_phi_question(out, store):
    """scripts/paper-variants.sh's analyses under OUT into STORE/phi-question.json (merged: entries
    OUT does not have are kept)."""
    path = os.path.join(store, "phi-question.json")
    record = json.load(open(path)) if os.path.exists(path) else {"format": STORE_FORMAT, "choices": {}, "variants": {}}
    changed = False
    for name in PHI_SETS:
        R = int(NAME.fullmatch(name)[1])
        for key, _ in CHOICES:
            r = summary_row(os.path.join(out, "choices", name, key))
            if r:
                record["choices"].setdefault(name, {})[key] = r
                changed = True
        for key, _ in SWITCHES:
            dest = os.path.join(out, "variants-analysis", key, name)
            r = summary_row(dest)
            failed = os.path.exists(os.path.join(dest, "failed.txt"))
            if not (r or failed):
                continue
            dirs = sorted(glob.glob(os.path.join(out, "variants", key, name, "seed-*")))
            runs = run_records(dirs)
            record["variants"].setdefault(name, {})[key] = {
                "row": r, "failed": failed and not r,
                "done": sum(1 for d in dirs if os.path.exists(os.path.join(d, "trajectory.csv"))),
                "early": sum(1 for x in runs if x["mcs_done"] < 1000),
                "centred": share(centred_counts(dirs, R)),
                "runs": runs}
            changed = True
    if changed:
        write_json(path, record)
    return int(changed)


def phi_question(store, sets):
    md = ["## The φ = 0.30 question: what moves S", ""]
    path = os.path.join(store, "phi-question.json")
    record = json.load(open(path)) if os.path.exists(path) else {"choices": {}, "variants": {}}
    have = False
    rows = ["| set | analysis | D (R²/MCS) | P (MCS) | S [95 %] | ⟨\\|Π_CN−N\\|⟩ | Δτ_opt |", "|---|---|---|---|---|---|---|"]
    for name in PHI_SETS:
        for key, label in CHOICES:
            r = record["choices"].get(name, {}).get(key)
            if not r:
                continue
            have = True
            rows.append(f"| {name} | {label} | {g3(r[0])} | {g3(r[1])} | {g3(r[2])} {ci(r[3])} | {g3(r[4])} | {g3(r[5])} |")
    if have:
        md += ["(a) **Analysis choices**, on the runs of 10⁵ MCS of the main sweep (as many as are done: the runs column of the R = 15 table) (`scripts/paper-variants.sh`):", ""] + rows + [""]
    have = False
    rows = ["| set | configuration | runs | D (R²/MCS) | P (MCS) | S [95 %] | ⟨\\|Π_CN−N\\|⟩ | L centred |", "|---|---|---|---|---|---|---|---|"]
    for name in PHI_SETS:
        for key, label in SWITCHES:
            v = record["variants"].get(name, {}).get(key)
            if not v:
                continue
            have = True
            done, early, r = v["done"], v["early"], v["row"]
            if v["failed"]:
                rows.append(f"| {name} | {label} | {done} ({early} detached before MCS 1000) | – | – | not analysable | – | – |")
                continue
            centred = f"{100 * v['centred']:.0f} %" if v["centred"] is not None else "–"
            rows.append(f"| {name} | {label} | {done}{f' ({early} detached before MCS 1000)' if early else ''} | {g3(r[0])} | {g3(r[1])} | {g3(r[2])} {ci(r[3])} | {g3(r[4])} | "
                        f"{centred} |")
    if have:
        md += ["(b) **The paper-vs-code switches**, each on its own (4 runs of 5·10⁴ MCS per configuration; "
               "`scripts/paper-variants.sh`; 'L centred': share of frames with the lamellipodium's centre within 0.5 R of the "
               "body's — the ring or a symmetric spread, not a front):", ""] + rows + [""]
    by_size = [s for s in sets if abs(s.phi - 0.30) < 1e-9 and s.lam == 150]
    if by_size:
        md += ["(c) **Size**: φ = 0.30, λ_F = 150 at each R: " +
               "; ".join(f"R = {s.R}: S = {g3(s.S)} {ci(s.ciS)}, L centred {100 * s.centred:.0f} %" for s in by_size) + ".", ""]
    return md if len(md) > 2 else []


# ----- the page ---------------------------------------------------------------------------------


def main(out, docs):
    store = os.path.join(docs, "data")
    if out != "-":
        print(f"reproduction_report: {collect(out, store)} records from {out} -> {store}")
    sets = load(store)
    if not sets:
        sys.exit(f"reproduction_report: no set in {store} (and none analysed under {out}/analysis-cell)")
    os.makedirs(docs, exist_ok=True)
    md = ["# The paper at full scale: our numbers beside the paper's", "",
          "Generated by `scripts/reproduction_report.py` from the per-set results in `data/` (written there from the "
          "output of `scripts/reproduce-paper.sh`) "
          "(every set: its runs of 10⁵ MCS, seeds 1–10, analysed together with `cellpotts analyze RUNS --scale auto "
          "--warmup 1000 --bootstrap 1000`: positions in units of R, times in MCS; 95 % bootstrap intervals over the runs). "
          "Do not edit by hand: run the script again.", ""]
    all_names = [f"R{R}-phi{phi}-lambda{lam}" for R in (10, 15, 20) for phi in ("0.05", "0.10", "0.20", "0.30")
                 for lam in (150, 175, 200)]
    have = {s.name for s in sets}
    missing = [n for n in all_names if n not in have]
    partial = [s.name for s in sets if s.finished < 10]
    md += [f"**Sets analysed: {len(sets)} of 36.**" + (f" Not yet run: {', '.join(missing)}." if missing else "") +
           (f" With fewer than 10 runs: {', '.join(partial)}." if partial else ""), ""]
    lines, verdicts = conclusions(sets)
    md += at_a_glance(sets, verdicts)
    for R in (10, 15, 20):
        rs = [s for s in sets if s.R == R]
        if not rs:
            continue
        md += [f"## R = {R}", "",
               "| set (φ, λ_F) | runs (detached) | D [95 %] (R²/MCS) | P [95 %] (MCS) | S [95 %] | S, body centre | Δτ_opt | α_opt | "
               "⟨\\|Π_CN−N\\|⟩ (R) | σ_θ CN−N | ξ L−N | ξ L−CN | ξ C−N | ξ CN−N | ξ C−CN | ⟨u⟩ at Δt_opt (nat.) | L centred | fit flags | paper |",
               "|---" * 19 + "|"]
        for s in rs:
            paper = PAPER.get(s.name, {})
            ptxt = ", ".join(f"{k} = {g3(v)}" for k, v in paper.items()) or ""
            sb = s.body["modified_furth"]["S"] if s.body else math.nan
            cn = s.pol.get("CN-N", {})
            md.append(f"| {s.phi:.2f}, {s.lam} | {s.finished} ({s.detached}) | {g3(s.D)} {ci(s.ciD)} | {g3(s.P)} {ci(s.ciP)} | "
                      f"{g3(s.S)} {ci(s.ciS)} | {g3(sb)} | {g3(s.tau_opt)} | {g3(s.alpha_opt)} | {g3(cn.get('mean_norm'))} | "
                      f"{g3(cn.get('sd_angle'))} | " + " | ".join(g3(s.pol.get(k, {}).get("xi")) for k in KINDS) +
                      f" | {g3(s.speed_opt)} | {100 * s.centred:.0f} % | {fit_flags(s)} | {ptxt} |")
        md.append("")
        for f in (fig_msd_speed(sets, R, docs), fig_xi(sets, R, docs), fig_histograms(sets, R, docs)):
            if f:
                md.append(f"![{os.path.basename(f)}]({f})")
        md.append("")
    md += ["## Across sets", ""]
    f5, laws = fig_laws(sets, docs)
    if f5:
        (a, b), (c, d, e) = laws
        md += [f"Power laws re-derived from our S values ({len(sets)} sets): Δτ_opt = {a:.3f}·S^{b:.3f} (paper 1.932·S^0.455), "
               f"α_opt = {c:.3f} − {d:.3f}·S^{e:.3f} (paper 2.022 − 1.115·S^0.397). Both are properties of Eq. 12 over the "
               "range of S the sets span, so agreement says the S ranges overlap, not that the simulations agree.", "",
               f"![fig5]({f5})", ""]
    md += [f"![fig6]({fig_speed_polarization(sets, docs)})", ""]
    md += ["## The paper's conclusions, with our numbers", ""] + lines + [""]
    md += phi_question(store, sets)
    # Where we stand against the paper's own numbers.
    md += ["## Against the paper's quoted values", "", "| set | quantity | paper | ours [95 %] |", "|---|---|---|---|"]
    by_name = {s.name: s for s in sets}
    for name, vals in PAPER.items():
        s = by_name.get(name)
        for k, v in vals.items():
            ours = "not run yet" if not s else (f"{g3(s.S)} {ci(s.ciS)}" if k == "S" else g3(s.tau_opt))
            md.append(f"| {name} | {k} | {g3(v)} | {ours} |")
    md.append("")
    # Costs.
    md += ["## Cost", "", "| R | sets | runs | CPU time (s) | per run (s) | MCS/s per run |", "|---|---|---|---|---|---|"]
    total = 0.0
    longest = 0.0
    for R in (10, 15, 20):
        rs = [s for s in sets if s.R == R]
        if not rs:
            continue
        runs = sum(len(s.runs) for s in rs)
        wall = sum(s.wall for s in rs)
        mcs = sum(s.mcs for s in rs)
        total += wall
        longest = max([longest] + [r["wall_seconds"] for s in rs for r in s.runs])
        md.append(f"| {R} | {len(rs)} | {runs} | {wall:.0f} | {wall / runs:.1f} | {mcs / wall:.0f} |")
    md += ["", f"Total CPU time of the runs done: {total / 3600:.2f} h (one run per core; this machine: 2 cores). On a 64-rank "
           f"MPI job the same runs take about max(total/64, longest run) = {max(total / 64, longest) / 60:.1f} min "
           "(docs/cluster.md).", ""]
    with open(os.path.join(docs, "README.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    print(f"reproduction_report: {len(sets)} sets -> {docs}/README.md")


# ----- for reproduce-paper.sh: which runs a set has, which to analyse ------------------------------


def run_states(runs_dir, mcs):
    """(run folder, "complete" | "detached") of seeds 1, 2, ... as long as each has finished: the
    seeds tried so far (a gap means a batch still to resume)."""
    states = []
    for seed in itertools.count(1):
        d = os.path.join(runs_dir, f"seed-{seed}")
        path = os.path.join(d, "summary.json")
        if not os.path.exists(path):
            return states
        j = json.load(open(path))
        if j["status"] == "completed" and j["mcs_done"] >= mcs:
            states.append((d, "complete"))
        elif j["status"] == "stopped: detachment":
            states.append((d, "detached"))
        else:
            return states


def choose_runs(runs_dir, mcs, target, max_seeds):
    """The runs to analyse — the first TARGET complete ones, or every run tried when MAX_SEEDS
    seeds gave fewer — and the comparison that measures the censoring: the first TARGET seeds as
    they came (detached ones truncated), or the complete runs alone; empty when none detached."""
    states = run_states(runs_dir, mcs)
    complete = [d for d, state in states if state == "complete"]
    if len(complete) >= target:
        first = states[:target]
        return complete[:target], [d for d, _ in first] if any(st == "detached" for _, st in first) else []
    if len(states) < max_seeds:
        return [], []  # runs still to do
    return [d for d, _ in states], complete if len(complete) < len(states) else []


def store_done(record, mcs, target, max_seeds):
    """A stored set needs no more runs: this format, and TARGET complete runs or MAX_SEEDS tried."""
    if record.get("format") != STORE_FORMAT:
        return False
    runs = record["runs"]
    complete = sum(1 for r in runs if r["status"] == "completed" and r["mcs_done"] >= mcs)
    return complete >= target or len(runs) >= max_seeds


if __name__ == "__main__":
    if len(sys.argv) == 7 and sys.argv[1] == "--done":  # --done DOCS SET MCS RUNS MAX_SEEDS
        path = os.path.join(sys.argv[2], "data", sys.argv[3] + ".json")
        print("yes" if os.path.exists(path) and store_done(json.load(open(path)), *map(int, sys.argv[4:])) else "no")
    elif len(sys.argv) == 4 and sys.argv[1] == "--count":  # --count RUNS_DIR MCS: "complete tried"
        states = run_states(sys.argv[2], int(sys.argv[3]))
        print(sum(1 for _, st in states if st == "complete"), len(states))
    elif len(sys.argv) == 6 and sys.argv[1] == "--choose":  # --choose RUNS_DIR MCS RUNS MAX_SEEDS
        main_runs, censoring = choose_runs(sys.argv[2], *map(int, sys.argv[3:]))
        print(" ".join(main_runs))
        print(" ".join(censoring))
    elif len(sys.argv) == 3:
        main(sys.argv[1], sys.argv[2])
    else:
        sys.exit(__doc__)
