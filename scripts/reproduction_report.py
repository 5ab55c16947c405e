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
       reproduction_report.py --collect OUT DOCS                    OUT's analysed sets into the store only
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

STORE_FORMAT = 2  # 2: intervals of speed/polarization, clouds, censoring, each run's sampler/variant
TARGET_RUNS = 10  # complete runs per set (reproduce-paper.sh RUNS)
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


def run_config(d):
    """The sampler and variant a run was made with (its config.toml: the resolved configuration)."""
    out = {}
    path = os.path.join(d, "config.toml")
    if os.path.exists(path):
        for line in open(path):
            m = re.match(r'\s*(sampler|variant)\s*=\s*"([^"]*)"', line)
            if m:
                out.setdefault(m[1], m[2])
    return out


def run_records(run_dirs):
    out = []
    for d in run_dirs:
        path = os.path.join(d, "summary.json")
        if os.path.exists(path):
            j = json.load(open(path))
            out.append({**{k: j[k] for k in ("seed", "status", "mcs_done", "wall_seconds")}, **run_config(d)})
    return out


CLOUD_SETS = [("0.30", 150), ("0.05", 200)]  # the two sets of Figs. 6D and 7A (inset), at every R
CLOUD_POINTS = 3000                          # windows kept of each (every k-th)


def cloud(rows):
    """The CN-N windows (|Π|, |u|, θ) of speed_polarization.csv, thinned to about CLOUD_POINTS."""
    pts = [r for r in rows if r["kind"] == "CN-N"]
    step = max(1, len(pts) // CLOUD_POINTS)
    names = ["norm_polarization", "speed"] + (["angle"] if pts and "angle" in pts[0] else [])
    return columns(pts[::step], names)


def interval_columns(rows, names):
    """The names whose _low/_high columns the rows have (an analysis with the bootstrap)."""
    return [n for n in names if rows and f"{n}_low" in rows[0]]


def condense(out, name):
    """The store record of one set from OUT's runs/<set>/ and analysis-{cell,body,censoring}/<set>/."""
    m = NAME.fullmatch(name)
    R = int(m[1])
    cell = os.path.join(out, "analysis-cell", name)
    table = lambda f: read_csv(os.path.join(cell, f))  # noqa: E731
    body = os.path.join(out, "analysis-body", name, "summary.json")
    censoring = os.path.join(out, "analysis-censoring", name)
    analysed = open(os.path.join(cell, "runs.txt")).read().split() if os.path.exists(os.path.join(cell, "runs.txt")) else []
    run_dirs = sorted(glob.glob(os.path.join(out, "runs", name, "seed-*")), key=lambda d: int(d.rsplit("-", 1)[1]))
    speed, pol = table("speed.csv"), table("polarization.csv")
    speed_cols = ["lag", "delta_natural", "mean_speed", "mean_speed_natural", "relative_error"]
    speed_cols += [f"{n}_{e}" for n in interval_columns(speed, ["mean_speed", "relative_error"]) for e in ("low", "high")]
    pol_cols = ["kind", "lag", "delta_natural", "xi", "u_parallel", "sd_angle", "mean_norm"]
    pol_cols += [f"{n}_{e}" for n in interval_columns(pol, ["xi", "u_parallel", "sd_angle", "mean_norm"]) for e in ("low", "high")]
    speed_polarization = table("speed_polarization.csv")
    record = {
        "format": STORE_FORMAT, "set": name,
        "analysed_runs": [os.path.basename(x) for x in analysed],
        "runs": run_records(run_dirs),
        "centred": centred_counts(analysed, R),
        "summary": json.load(open(os.path.join(cell, "summary.json"))),
        "body_summary": json.load(open(body)) if os.path.exists(body) else None,
        "tables": {
            "msd.csv": columns(thin_log(table("msd.csv"), MSD_POINTS), ["lag", "lag_natural", "msd_natural", "model_modified", "model_classic"]),
            "speed.csv": columns(speed, speed_cols),
            "polarization.csv": columns(pol, pol_cols),
            "speed_histograms.csv": columns(table("speed_histograms.csv"), ["kind", "pi_low", "pi_high", "u_low", "u_high", "fraction"],
                                            lambda r: r["kind"] == "CN-N"),
        },
    }
    if any(m[2] == phi and int(m[3]) == lam for phi, lam in CLOUD_SETS):
        record["tables"]["cloud.csv"] = cloud(speed_polarization)
    if os.path.exists(os.path.join(censoring, "summary.json")):
        c = json.load(open(os.path.join(censoring, "summary.json")))
        record["censoring"] = {"runs": [os.path.basename(x) for x in open(os.path.join(censoring, "runs.txt")).read().split()],
                               "modified_furth": c["modified_furth"]}
    return record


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
        stored = json.load(open(path)) if os.path.exists(path) else None
        if stored and stored.get("format") == STORE_FORMAT and finished(stored) > finished(record):
            print(f"reproduction_report: keeping the stored {name} (more runs than {out})")
            continue
        write_json(path, record)
        changed += 1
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
        self.format = record.get("format")
        self.finished = finished(record)
        self.detached = sum(1 for r in self.runs if r["status"].startswith("stopped"))
        self.complete = sum(1 for r in self.runs if r["status"] == "completed")
        self.tried = len(self.runs)
        self.analysed = len(record.get("analysed_runs", [])) or self.finished
        self.replaced = max(0, self.tried - TARGET_RUNS)
        self.censoring = record.get("censoring")
        # Intervals of the speed and polarization statistics (store format 2 on).
        self.speed_ci = self.summary["speed_at_dt_opt"].get("bootstrap")
        self.epsilon = self.summary["speed_at_dt_opt"].get("epsilon", math.nan)
        self.speed_lab = self.summary["speed_at_dt_opt"].get("mean_speed", math.nan)
        streams = {(r.get("sampler", "pairs*"), r.get("variant", "cc3d*")) for r in self.runs}
        self.streams = ", ".join(f"{a}/{b}" for a, b in sorted(streams))
        # A fit whose P collapsed (an immobile cell): its natural units mean nothing.
        # The speed-|Π| correlation over windows (format 1 stored it beside the summary).
        old = record.get("speed_polarization_correlation", {})
        self.r = {k: self.pol.get(k, {}).get("speed_norm_r", old.get(k, {}).get("r")) for k in KINDS}
        self.degenerate = not (num(self.P) >= 1.0) or self.S >= 0.9 - 1e-9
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
        if record.get("format") not in (1, STORE_FORMAT):  # 1: before the intervals; read, redone by reproduce-paper.sh
            sys.exit(f"reproduction_report: {path}: store format {record.get('format')}, this script reads {STORE_FORMAT}")
        sets.append(DataSet(record))
    return sets


# ----- figures ---------------------------------------------------------------------------------


def save(fig, docs, name):
    os.makedirs(os.path.join(docs, "figures"), exist_ok=True)
    path = os.path.join(docs, "figures", name)
    fig.tight_layout()
    fig.savefig(path, dpi=110, bbox_inches="tight")  # a figure-level legend below the panels included
    plt.close(fig)
    return f"figures/{name}"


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



LAMBDA_COLOUR = {150: "k", 175: "tab:red", 200: "tab:green"}        # the paper's Fig. 3 colours
PHI_MARKER = {0.05: "o", 0.10: "s", 0.20: "D", 0.30: "^"}
R_MARKER = {10: "s", 15: "o", 20: "^"}
KIND_STYLE = {"CN-N": ("tab:green", "D"), "L-CN": ("tab:blue", "o"), "L-N": ("tab:red", "^")}  # the paper's Fig. 4
PAPER_TAU = [("R15-phi0.10-lambda200", 0.048), ("R15-phi0.30-lambda150", 0.672)]


def panel(ax, title, xlabel, ylabel):
    """A panel's letter-and-title (left, small) and its axis labels."""
    ax.set(xlabel=xlabel, ylabel=ylabel)
    ax.set_title(title, fontsize=9, loc="left")


def numbered_log(ax, axis="both"):
    """Numbered ticks at 1, 2, 5 of every decade on a log axis (an axis spanning less than a
    decade otherwise shows no number at all)."""
    for which in ("x", "y") if axis == "both" else (axis,):
        a = ax.xaxis if which == "x" else ax.yaxis
        if (ax.get_xscale() if which == "x" else ax.get_yscale()) != "log":
            continue
        lo, hi = ax.get_xlim() if which == "x" else ax.get_ylim()
        subs = (1.0, 2.0, 3.0, 5.0, 7.0) if hi / lo < 10 else (1.0, 2.0, 5.0) if hi / lo < 1e4 else (1.0,)
        a.set_major_locator(matplotlib.ticker.LogLocator(base=10, subs=subs))
        a.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _: f"{v:g}"))
        a.set_minor_formatter(matplotlib.ticker.NullFormatter())


def col(rows, key):
    return np.array([num(r.get(key)) for r in rows])


def band(ax, x, rows, key, colour):
    """The bootstrap band of column `key` (its _low/_high columns), when the store has them."""
    if rows and f"{key}_low" in rows[0]:
        ax.fill_between(x, col(rows, f"{key}_low"), col(rows, f"{key}_high"), color=colour, alpha=0.18, lw=0)


def find(sets, R, phi, lam):
    return next((s for s in sets if s.R == R and abs(s.phi - phi) < 1e-9 and s.lam == lam), None)


def fig3(sets, R, docs):
    """Fig. 3 (S1-S3): MSD and <u>_delta at phi = 0.10 for the three lambda_F, in natural units (A, B,
    as the paper) and in lab units (C, D: R and MCS); the fit, the classic Fürth curve, dtau_opt."""
    chosen = [s for s in (find(sets, R, 0.10, lam) for lam in (150, 175, 200)) if s]
    if not chosen:
        return None
    fig, ax = plt.subplots(2, 2, figsize=(12, 9))
    for s, mk in zip(chosen, ["s", "o", "^"]):
        c = LAMBDA_COLOUR[s.lam]
        msd, sp = s.table("msd.csv"), s.table("speed.csv")
        x, y = col(msd, "lag_natural"), col(msd, "msd_natural")
        lab = f"λ_F = {s.lam}"
        for a, xs, scale in ((ax[0, 0], x, 1.0), (ax[1, 0], x * s.T, s.L**2)):
            a.loglog(xs, y * scale, mk, ms=3.5, color=c, mfc="none", label=f"{lab}: measured")
            a.loglog(xs, col(msd, "model_modified") / s.L**2 * scale, "-", color=c, lw=1.2, label=f"{lab}: modified Fürth, S = {g3(s.S)}")
            a.loglog(xs, col(msd, "model_classic") / s.L**2 * scale, "--", color="0.6", lw=0.9,
                     label="classic Fürth (Eq. 1)" if s is chosen[0] else None)
        ax[0, 0].axvline(s.tau_opt, color=c, ls=":", lw=1.2)
        ax[1, 0].axvline(s.dt_opt, color=c, ls=":", lw=1.2)
        dn, ul = col(sp, "delta_natural"), col(sp, "mean_speed")
        ax[0, 1].loglog(dn, col(sp, "mean_speed_natural"), mk + "-", ms=3.5, color=c, mfc="none", lw=0.8,
                        label=f"{lab} (Δτ_opt = {g3(s.tau_opt)})")
        if sp and "mean_speed_low" in sp[0]:
            k = s.T / s.L
            ax[0, 1].fill_between(dn, col(sp, "mean_speed_low") * k, col(sp, "mean_speed_high") * k, color=c, alpha=0.18, lw=0)
        ax[0, 1].axvline(s.tau_opt, color=c, ls=":", lw=1.2)
        ax[1, 1].loglog(dn * s.T, ul, mk + "-", ms=3.5, color=c, mfc="none",
                        lw=0.8, label=f"{lab} (Δt_opt = {g3(s.dt_opt)} MCS)")
        band(ax[1, 1], dn * s.T, sp, "mean_speed", c)
        ax[1, 1].axvline(s.dt_opt, color=c, ls=":", lw=1.2)
    for name, tau in PAPER_TAU:
        s = next((x for x in chosen if x.name == name), None)
        if s:
            ax[0, 0].axvline(tau, color="m", ls="-.", lw=1.2, label=f"paper: Δτ_opt = {tau} (λ_F = {s.lam})")
            ax[0, 1].axvline(tau, color="m", ls="-.", lw=1.2, label=f"paper: Δτ_opt = {tau} (λ_F = {s.lam})")
    panel(ax[0, 0], f"A  R = {R}, φ = 0.10: MSD (dotted: our Δτ_opt)", "Δτ (natural units: P)", "⟨|Δρ|²⟩ (natural units: 2DP/(1−S))")
    panel(ax[0, 1], "B  mean speed over δ (band: 95 % over runs)", "δ (natural units: P)", "⟨u⟩_δ (natural units)")
    panel(ax[1, 0], "C  = A in lab units", "Δt (MCS)", "⟨|Δr|²⟩ (R²)")
    panel(ax[1, 1], "D  = B in lab units", "δ (MCS)", "⟨u⟩_δ (R/MCS)")
    for a in ax.flat:
        a.legend(fontsize=7, loc="upper left" if a in (ax[0, 0], ax[1, 0]) else "lower left")  # the speeds fall to the right
        numbered_log(a)
    return save(fig, docs, f"fig3_R{R}.png")


def fig4(sets, R, docs):
    """Fig. 4 (S4-S6): xi_beta(delta) for CN-N, L-CN, L-N at (0.10, 200) (filled) and (0.30, 150)
    (open); bands: 95 % over runs; dotted: our dtau_opt; magenta arrows: the paper's."""
    fig, ax = plt.subplots(figsize=(10.5, 5.2))
    drew, notes = False, []
    for phi, lam, filled in ((0.10, 200, True), (0.30, 150, False)):
        s = find(sets, R, phi, lam)
        if not s:
            continue
        if s.degenerate:
            notes.append(f"φ = {phi:.2f}, λ_F = {lam}: fit degenerate (P = {g3(num(s.P))} MCS, S = {g3(s.S)}): no δ/P axis, not drawn")
            continue
        rows = s.table("polarization.csv")
        for kind, (c, mk) in KIND_STYLE.items():
            r = [x for x in rows if x["kind"] == kind]
            x = col(r, "delta_natural")
            ax.semilogx(x, col(r, "xi"), mk + ("-" if filled else "--"), ms=4.5, color=c, mfc=c if filled else "none", lw=0.8,
                        label=f"{kind}, φ = {phi:.2f}, λ_F = {lam}")
            band(ax, x, r, "xi", c)
            drew = True
        ax.axvline(s.tau_opt, color="0.3", ls=":" if filled else (0, (6, 3)), lw=1.3, label=f"ours: Δτ_opt = {g3(s.tau_opt)} (φ = {phi:.2f}, λ_F = {lam})")
    if not drew:
        plt.close(fig)
        return None
    if R == 15:
        lo, top = ax.get_ylim()
        ax.set_ylim(lo, top + 0.15 * (top - lo))  # room for the arrows inside the axes
        for name, tau in PAPER_TAU:
            ax.annotate("", xy=(tau, top), xytext=(tau, top + 0.13 * (top - lo)), arrowprops=dict(color="m", arrowstyle="-|>", lw=1.5))
            ax.plot([], [], "v", color="m", label=f"paper: Δτ_opt = {tau} ({name[4:]})")
    ax.set(xlabel="δ (natural units: P)", ylabel="ξ = ⟨cos θ⟩ / ⟨|sin θ|⟩")
    ax.set_title(f"R = {R}: polarization against displacement" + ("".join("\n" + n for n in notes)), fontsize=9)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    numbered_log(ax, "x")
    return save(fig, docs, f"fig4_R{R}.png")


def fig5(sets, docs, tau_of):
    """Fig. 5: dtau_opt and alpha_opt against S (two panels, one quantity each); error bars from
    S's interval through Eq. 12-13; degenerate fits marked and left out of the power-law fits."""
    good = [s for s in sets if 0 < s.S and not s.degenerate]
    bad = [s for s in sets if s.degenerate]
    if len(good) < 3:
        return None, None
    S = np.array([s.S for s in good])
    (a, b), (c, d, e) = fit_power_laws(S, [s.tau_opt for s in good], [s.alpha_opt for s in good])
    _, alpha_of = theory()
    grid = np.geomspace(min(S.min(), 3e-4) / 1.5, min(0.95, S.max() * 1.5), 200)
    fig, ax = plt.subplots(1, 2, figsize=(13, 5.2))
    for R in sorted({s.R for s in good}):
        rs = [s for s in good if s.R == R]
        xs = np.array([s.S for s in rs])
        xerr = np.array([[s.S - s.ciS[0], s.ciS[1] - s.S] if s.ciS else [0, 0] for s in rs]).T
        for k, (q, f) in enumerate(((lambda s: s.tau_opt, tau_of), (lambda s: s.alpha_opt, alpha_of))):
            ys = np.array([q(s) for s in rs])
            yerr = np.array([[abs(q(s) - f(s.ciS[0])), abs(f(s.ciS[1]) - q(s))] if s.ciS else [0, 0] for s in rs]).T
            ax[k].errorbar(xs, ys, xerr=xerr, yerr=yerr, fmt=R_MARKER[R], ms=5, mfc="none", color="m" if k == 0 else "purple",
                           elinewidth=0.6, capsize=1.5, label=f"ours, R = {R}")
    for s in bad:
        for k, q in enumerate((s.tau_opt, s.alpha_opt)):
            ax[k].plot([s.S], [q], "x", color="0.5", ms=8, label=f"{s.name}: degenerate fit (S at its bound), not fitted")
    ax[0].loglog(grid, TAU_LAW[0] * grid ** TAU_LAW[1], "-", color="m", lw=1.2, label="paper: 1.932 S^0.455")
    ax[0].loglog(grid, a * grid**b, "--", color="k", lw=0.9, label=f"ours: {a:.3f} S^{b:.3f}")
    ax[1].semilogx(grid, ALPHA_LAW[0] - ALPHA_LAW[1] * grid ** ALPHA_LAW[2], "-", color="purple", lw=1.2, label="paper: 2.022 − 1.115 S^0.397")
    ax[1].semilogx(grid, c - d * grid**e, "--", color="k", lw=0.9, label=f"ours: {c:.3f} − {d:.3f} S^{e:.3f}")
    for name, S_paper, tau in (("R15-phi0.10-lambda200", FORTUNA["R15-phi0.10-lambda200"]["S"], 0.048),
                               ("R15-phi0.30-lambda150", PAPER["R15-phi0.30-lambda150"]["S"], 0.672)):
        ax[0].plot([S_paper], [tau], "*", ms=13, color="orange", mec="k", label=f"paper: ({g3(S_paper)}, {tau}), {name}")
        ax[1].plot([S_paper], [alpha_of(S_paper)], "*", ms=13, color="orange", mec="k", label=f"paper's S, {name}")
    panel(ax[0], "A  optimal interval against S (one point per set; bars: 95 % of S through Eq. 12)", "S", "Δτ_opt (natural units: P)")
    panel(ax[1], "B  maximal MSD slope against S", "S", "α_opt")
    for k in (0, 1):
        ax[k].legend(fontsize=7, loc="upper left" if k == 0 else "lower left")
        numbered_log(ax[k])
    return save(fig, docs, "fig5.png"), ((a, b), (c, d, e))


def across(ax, rs, xq, yq, xci=None, yci=None, label=True):
    """One point per set, sets of one lambda_F joined by a line in the order of phi; error bars
    where the store has intervals; degenerate fits as grey crosses, not joined."""
    for lam, c in LAMBDA_COLOUR.items():
        line = sorted([s for s in rs if s.lam == lam and not s.degenerate], key=lambda s: s.phi)
        if not line:
            continue
        xs, ys = [xq(s) for s in line], [yq(s) for s in line]
        ax.plot(xs, ys, "-", color=c, lw=0.9, label=f"λ_F = {lam}" if label else None)
        for s, x, y in zip(line, xs, ys):
            xe = xci(s) if xci else None
            ye = yci(s) if yci else None
            ax.errorbar([x], [y], xerr=None if xe is None else [[x - xe[0]], [xe[1] - x]],
                        yerr=None if ye is None else [[y - ye[0]], [ye[1] - y]], fmt=PHI_MARKER[round(s.phi, 2)], color=c,
                        mfc="none", ms=6, elinewidth=0.7, capsize=2)
    for s in rs:
        if s.degenerate:
            ax.plot([xq(s)], [yq(s)], "x", color="0.5", ms=8)


def cn(s, key, low=False):
    """CN-N polarization at dt_opt: the value, or its interval (None without one)."""
    p = s.pol.get("CN-N", {})
    if not low:
        return p.get(key, math.nan)
    b = p.get("bootstrap", {}).get(key)
    return b if b and all(math.isfinite(v) for v in b) else None


def phi_legend(ax):
    for phi, mk in PHI_MARKER.items():
        ax.plot([], [], mk, color="0.3", mfc="none", label=f"φ = {phi:.2f}")
    ax.plot([], [], "x", color="0.5", label="degenerate fit (immobile; Δt_opt = the shortest lag)")


def shared_legend(fig, ax):
    """One legend for the panels of one figure (λ_F lines, φ markers), below them: clear of data."""
    phi_legend(ax)
    handles, labels = ax.get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=len(labels), fontsize=8, frameon=False, bbox_to_anchor=(0.5, -0.02))


def nat_speed_ci(s):
    b = s.speed_ci
    return b.get("mean_speed_natural") if b else None


def fig6(sets, R, docs):
    """Fig. 6 (S7): speed against polarization across the sets of one R: (A) <u> at dt_opt against
    <|Pi_CN-N|>, (B) its relative error, (C) <u> against phi, natural units and (C') lab units;
    (D) the clouds (|Pi|, u) of every window of two sets."""
    rs = [s for s in sets if s.R == R and "CN-N" in s.pol]
    if len(rs) < 3:
        return None
    fig, ax = plt.subplots(2, 3, figsize=(16, 9.5))
    norm = lambda s: cn(s, "mean_norm")  # noqa: E731
    norm_ci = lambda s: cn(s, "mean_norm", True)  # noqa: E731
    nat = [s for s in rs if not s.degenerate]
    across(ax[0, 0], nat, norm, lambda s: s.speed_opt, norm_ci, nat_speed_ci)
    across(ax[0, 1], nat, norm, lambda s: s.epsilon, norm_ci, lambda s: s.speed_ci.get("epsilon") if s.speed_ci else None)
    across(ax[0, 2], nat, lambda s: s.phi, lambda s: s.speed_opt, None, nat_speed_ci)
    across(ax[1, 0], rs, lambda s: s.phi, lambda s: s.speed_lab, None, lambda s: s.speed_ci.get("mean_speed") if s.speed_ci else None)
    dropped = ", ".join(s.name for s in rs if s.degenerate)
    fig.suptitle(f"R = {R}: speed against polarization" +
                 (f" ({dropped}: fit degenerate — drawn in lab units only, ×)" if dropped else ""), fontsize=10)
    panel(ax[0, 0], "A  speed against polarization", "⟨|Π_CN−N|⟩ (R)", "⟨u⟩ at Δτ_opt (natural units)")
    panel(ax[0, 1], "B  relative error of the speed", "⟨|Π_CN−N|⟩ (R)", "ε = σ(u)/⟨u⟩ at Δτ_opt")
    panel(ax[0, 2], "C  speed against the lamellipodium fraction", "φ", "⟨u⟩ at Δτ_opt (natural units)")
    panel(ax[1, 0], "C′  = C in lab units (every set)", "φ", "⟨u⟩ at Δt_opt (R/MCS)")
    shared_legend(fig, ax[0, 0])
    for a, (phi, lam) in zip((ax[1, 1], ax[1, 2]), CLOUD_SETS):
        s = find(sets, R, float(phi), lam)
        t = s.table("cloud.csv") if s and "cloud.csv" in s.record["tables"] else None
        if not t:
            a.text(0.5, 0.5, f"φ = {phi}, λ_F = {lam}: no window cloud in the store\n(made by reproduce-paper.sh, store format 2)",
                   ha="center", va="center", transform=a.transAxes, fontsize=8)
            a.set_axis_off()
            continue
        nat_units = not s.degenerate
        u = col(t, "speed") * (s.T / s.L if nat_units else 1.0)
        a.plot(col(t, "norm_polarization"), u, ".", ms=1.5, color=LAMBDA_COLOUR[lam], alpha=0.5)
        panel(a, f"D  φ = {phi}, λ_F = {lam}: {len(t)} windows (thinned), r = {g3(s.r.get('CN-N'))}", "|Π_CN−N| (R)", "u at Δτ_opt (" + ("natural units)" if nat_units else "R/MCS: fit degenerate)"))
    return save(fig, docs, f"fig6_R{R}.png")


def fig7(sets, R, docs):
    """Fig. 7 (S14-S15): direction against polarization: (A) sigma_theta at dtau_opt against
    <|Pi_CN-N|> (inset: theta against |Pi| of every window, two sets), (B) <|Pi|> against phi,
    (C) sigma_theta against phi, (D) <u_par,CN-N>_delta against delta."""
    rs = [s for s in sets if s.R == R and "CN-N" in s.pol]
    if len(rs) < 3:
        return None
    fig, ax = plt.subplots(2, 2, figsize=(13, 10))
    norm = lambda s: cn(s, "mean_norm")  # noqa: E731
    sd = lambda s: cn(s, "sd_angle")  # noqa: E731
    across(ax[0, 0], rs, norm, sd, lambda s: cn(s, "mean_norm", True), lambda s: cn(s, "sd_angle", True))
    across(ax[0, 1], rs, lambda s: s.phi, norm, None, lambda s: cn(s, "mean_norm", True))
    across(ax[1, 0], rs, lambda s: s.phi, sd, None, lambda s: cn(s, "sd_angle", True))
    fig.suptitle(f"R = {R}: direction of motion against polarization", fontsize=10)
    panel(ax[0, 0], "A  spread of the direction against polarization", "⟨|Π_CN−N|⟩ (R)", "σ_θ, CN−N at Δτ_opt (rad)")
    panel(ax[0, 1], "B  polarization against the lamellipodium fraction", "φ", "⟨|Π_CN−N|⟩ (R)")
    panel(ax[1, 0], "C  spread of the direction against φ", "φ", "σ_θ, CN−N (rad)")
    shared_legend(fig, ax[0, 1])
    inset = ax[0, 0].inset_axes([0.56, 0.56, 0.41, 0.41])  # the empty corner: polarized cells never spread widely
    drew = False
    for phi, lam in CLOUD_SETS:
        s = find(sets, R, float(phi), lam)
        t = s.table("cloud.csv") if s and "cloud.csv" in s.record["tables"] else None
        if t and "angle" in t[0]:
            inset.plot(col(t, "norm_polarization"), col(t, "angle"), ".", ms=1, alpha=0.4, color=LAMBDA_COLOUR[lam],
                       label=f"φ = {phi}, λ_F = {lam}")
            drew = True
    if drew:
        inset.set_xlabel("|Π_CN−N| (R)", fontsize=7)
        inset.set_ylabel("θ (rad)", fontsize=7)
        inset.tick_params(labelsize=6)
        inset.legend(fontsize=6, markerscale=6, loc="upper right")
    else:
        inset.remove()
    a = ax[1, 1]
    for s in sorted(rs, key=lambda s: (s.lam, s.phi)):
        if s.degenerate:
            continue
        r = [x for x in s.table("polarization.csv") if x["kind"] == "CN-N"]
        x = col(r, "delta_natural")
        a.semilogx(x, col(r, "u_parallel") * s.T / s.L, PHI_MARKER[round(s.phi, 2)] + "-", ms=3.5, mfc="none", lw=0.7,
                   color=LAMBDA_COLOUR[s.lam], label=f"φ = {s.phi:.2f}, λ_F = {s.lam}")
        if r and "u_parallel_low" in r[0]:
            a.fill_between(x, col(r, "u_parallel_low") * s.T / s.L, col(r, "u_parallel_high") * s.T / s.L, color=LAMBDA_COLOUR[s.lam],
                           alpha=0.12, lw=0)
    panel(a, "D  speed along Π_CN−N against δ (converges as δ → 0)", "δ (natural units: P)", "⟨u∥, CN−N⟩_δ (natural units)")
    a.legend(fontsize=6, ncol=2, loc="upper left", bbox_to_anchor=(0.0, -0.12))
    numbered_log(a, "x")
    return save(fig, docs, f"fig7_R{R}.png")


def fig_histograms(sets, R, docs):
    """Figs. S11-S13: |u| at dtau_opt by quartile of |Pi_CN-N|, for the two sets of Fig. 4; the
    overflow bin (above the 99th percentile of u) drawn apart and labelled."""
    chosen = [s for s in (find(sets, R, 0.10, 200), find(sets, R, 0.30, 150)) if s]
    if not chosen:
        return None
    fig, ax = plt.subplots(1, len(chosen), figsize=(6.5 * len(chosen), 4.8), squeeze=False)
    for a, s in zip(ax[0], chosen):
        rows = [r for r in s.table("speed_histograms.csv") if r["kind"] == "CN-N"]
        quartiles = sorted({(num(r["pi_low"]), num(r["pi_high"])) for r in rows})
        k = 1.0 if s.degenerate else s.T / s.L
        for (lo, hi), c in zip(quartiles, ["tab:blue", "tab:green", "tab:olive", "tab:red"]):
            q = [r for r in rows if num(r["pi_low"]) == lo and num(r["pi_high"]) == hi]
            regular = [r for r in q if math.isfinite(num(r["u_high"]))]
            over = [r for r in q if not math.isfinite(num(r["u_high"]))]
            x = [0.5 * (num(r["u_low"]) + num(r["u_high"])) * k for r in regular]
            a.plot(x, [num(r["fraction"]) for r in regular], "o-", ms=3, color=c, label=f"|Π| in [{g3(lo)}, {g3(hi)}] R")
            if over:
                top = num(over[0]["u_low"]) * k
                a.plot([top * 1.06], [num(over[0]["fraction"])], "s", color=c, mfc="none", ms=6)
        if any(not math.isfinite(num(r["u_high"])) for r in rows):
            a.axvline(top, color="0.5", ls=":", lw=1)
            a.text(top * 1.06, a.get_ylim()[1] * 0.95, "> u₉₉\n(overflow)", fontsize=7, ha="center", va="top")
        else:
            a.text(0.98, 0.6, "store format 1: the last bin\nholds every u above u₉₉", transform=a.transAxes, fontsize=7, ha="right")
        a.set(xlabel="|u| at Δτ_opt (" + ("R/MCS: fit degenerate" if s.degenerate else "natural units") + ")", ylabel="fraction of windows")
        a.set_title(f"R = {R}, φ = {s.phi:.2f}, λ_F = {s.lam}", fontsize=9)
        a.legend(fontsize=7)
    return save(fig, docs, f"figS11_R{R}.png")


# ----- the paper's conclusions, checked ---------------------------------------------------------


def ranks(v):
    return np.argsort(np.argsort(np.asarray(v, float))).astype(float)  # no ties in these statistics


def pval(p):
    return f"= {p:.3f}" if p >= 0.001 else "< 0.001"


def within_line_spearman(groups):
    """The trend along the paper's lines (one per lambda_F, its points ordered by phi): the mean
    of the lines' Spearman rho, and its exact two-sided p-value under the null that each line's y
    values are in random order (every permutation within every line enumerated)."""
    groups = [(ranks(x), ranks(y)) for x, y in groups if len(x) >= 3]
    rho = lambda gs: float(np.mean([np.corrcoef(rx, ry)[0, 1] for rx, ry in gs]))  # noqa: E731
    observed = rho(groups)
    per_line = [[np.corrcoef(rx, np.array(p))[0, 1] for p in itertools.permutations(ry)] for rx, ry in groups]
    null = np.array([float(np.mean(c)) for c in itertools.product(*per_line)])
    return observed, float(np.mean(np.abs(null) >= abs(observed) - 1e-12))


# The across-set trends the paper reads from Figs. 6-7 (R = 15): (label, figure, x, y, sign).
TRENDS = [("⟨u⟩ at Δτ_opt rises with ⟨|Π_CN−N|⟩", "6A", lambda s: cn(s, "mean_norm"), lambda s: s.speed_opt, +1),
          ("ε falls as ⟨|Π_CN−N|⟩ rises", "6B", lambda s: cn(s, "mean_norm"), lambda s: s.epsilon, -1),
          ("⟨u⟩ at Δτ_opt falls as φ rises", "6C", lambda s: s.phi, lambda s: s.speed_opt, -1),
          ("σ_θ falls as ⟨|Π_CN−N|⟩ rises", "7A", lambda s: cn(s, "mean_norm"), lambda s: cn(s, "sd_angle"), -1),
          ("⟨|Π_CN−N|⟩ falls as φ rises", "7B", lambda s: s.phi, lambda s: cn(s, "mean_norm"), -1),
          ("σ_θ rises with φ", "7C", lambda s: s.phi, lambda s: cn(s, "sd_angle"), +1)]


def peak_lag(s, kind):
    """The delta (MCS) where xi of `kind` peaks on the set's grid, or None."""
    d = peak_delta(s, kind)
    return d * s.T if d else None


def conclusions(sets):
    """The four conclusions, each by the paper's own criterion, and our additional tests labelled
    as ours: rows (claim, ours in brief, rule, met, ours?) and lines for the page."""
    rows, lines = [], []
    usable = [s for s in sets if not s.degenerate and "CN-N" in s.pol]
    # 1. By position (Fig. 4): whose xi peaks closest to dtau_opt.
    closest, within, n, winners = closest_peaks(usable)
    if n:
        top = max(closest, key=closest.get)
        inside = {k: 0 for k in ("CN-N", "L-N", "L-CN")}
        counted = 0
        for s in usable:
            ivs = {k: s.pol.get(k, {}).get("bootstrap", {}).get("xi_peak_delta") for k in inside}
            if all(ivs.values()):
                counted += 1
                for k, iv in ivs.items():
                    inside[k] += iv[0] <= s.dt_opt <= iv[1]
        extra = ("; Δt_opt inside the 95 % interval of the peak's δ: " + ", ".join(f"{k} {v}" for k, v in inside.items()) +
                 f" of {counted}") if counted else ""
        lo, hi = over_sets([w == "CN-N" for w in winners], np.mean)
        extra += f"; CN−N's share {closest.get('CN-N', 0) / n:.2f} [{lo:.2f}, {hi:.2f}] over resamples of the sets"
        lines.append("1. **Whose ξ peaks closest to Δτ_opt** (the paper's Fig. 4 argument; C−N and C−CN point as CN−N): "
                     + ", ".join(f"{k} in {closest.get(k, 0)}" for k in ("CN-N", "L-N", "L-CN")) + f" of {n} sets (within a factor 2: "
                     + ", ".join(f"{k} {within.get(k, 0)}" for k in ("CN-N", "L-N", "L-CN")) + ")" + extra + ". By the height of ξ "
                     "at Δt_opt instead (ours), the lamellipodium's vectors win: see the table above.")
        rows.append(("1. Π_CN−N predicts displacement best: its ξ peaks closest to Δτ_opt (Fig. 4)",
                     "closest: " + ", ".join(f"{k} in {closest.get(k, 0)}" for k in ("CN-N", "L-N", "L-CN")) + f" of {n} sets; "
                     "within a factor 2: " + ", ".join(f"{k} {within.get(k, 0)}" for k in ("CN-N", "L-N", "L-CN")) + extra,
                     "paper's criterion: CN−N's peak is the closest in most sets", top == "CN-N" and closest[top] * 2 > n, False))
    best = {}
    for s in usable:
        xs = {k: s.pol[k]["xi"] for k in KINDS if k in s.pol and math.isfinite(s.pol[k]["xi"])}
        if xs:
            k = max(xs, key=xs.get)
            best[k] = best.get(k, 0) + 1
    body_best = sum(best.get(k, 0) for k in ("C-N", "CN-N", "C-CN"))
    if best:
        top = max(best, key=best.get)
        rows.append(("Π_CN−N (= Π_C−N) has the largest ξ at Δt_opt", f"{top} in {best[top]} of {sum(best.values())} sets; the "
                     f"C/CN−N direction in {body_best}", "most sets pick the C/CN−N direction", body_best * 2 > sum(best.values()), True))
    # 2. dtau_opt locates the peak of xi_CN-N better than one fixed delta for every set.
    pairs = [(peak_lag(s, "CN-N"), s.dt_opt) for s in usable]
    pairs = [(p, d) for p, d in pairs if p and d > 0]
    if len(pairs) >= 3:  # the null needs other sets to predict from
        peaks = np.log([p for p, _ in pairs])
        fixed = float(np.exp(np.median(peaks)))  # the best single delta in hindsight (median of log peaks)
        err_opt = np.abs(np.log([p / d for p, d in pairs]))
        # The null predicts each set's peak from the other sets alone (leave one out), as Δt_opt
        # predicts it from the set's own fit without seeing the peak.
        err_fixed = np.abs([peaks[i] - np.median(np.delete(peaks, i)) for i in range(len(peaks))])
        m_opt, m_fixed = float(np.median(err_opt)), float(np.median(err_fixed))
        # The difference of the two medians over resamples of the sets (pairs kept together).
        pairs_err = np.column_stack([err_opt, err_fixed])
        g = np.random.default_rng(1)
        diffs = []
        for _ in range(2000):
            r = pairs_err[g.integers(0, len(pairs_err), len(pairs_err))]
            diffs.append(math.exp(np.median(r[:, 0])) - math.exp(np.median(r[:, 1])))
        d_lo, d_hi = float(np.percentile(diffs, 2.5)), float(np.percentile(diffs, 97.5))
        w_opt, w_fixed = int(np.sum(err_opt <= math.log(2))), int(np.sum(err_fixed <= math.log(2)))
        rows.append(("2. Δτ_opt from the modified Fürth fit is where polarization and displacement correlate best",
                     f"peak of ξ_CN−N within a factor 2 of Δt_opt in {w_opt} of {len(pairs)} sets (median factor "
                     f"{math.exp(m_opt):.2f}); of one fixed δ (≈ {fixed:.0f} MCS: the median peak of the other sets) in {w_fixed} "
                     f"(median factor {math.exp(m_fixed):.2f}); difference of the median factors {math.exp(m_opt) - math.exp(m_fixed):+.2f} "
                     f"[{d_lo:+.2f}, {d_hi:+.2f}] over resamples of the sets",
                     "paper's criterion against a null: Δt_opt's median distance to the peak (as a factor) is smaller than one fixed δ's",
                     m_opt < m_fixed, False))
        lines.append(f"2. **Δτ_opt against a fixed δ**: the δ at which ξ_CN−N peaks lies within a factor 2 of the set's Δt_opt in "
                     f"{w_opt} of {len(pairs)} sets (median distance a factor {math.exp(m_opt):.2f}); one δ for every set — the "
                     f"median peak of the other sets, ≈ {fixed:.0f} MCS — does so in {w_fixed} (median factor {math.exp(m_fixed):.2f}).")
    # 3. The across-set trends of Figs. 6-7 (R = 15, as the paper), and at R = 10, 20 (its supplement).
    for R in (15, 10, 20):
        rs = [s for s in usable if s.R == R]
        if len(rs) < 5:
            continue
        results = []
        for label, figure, xq, yq, sign in TRENDS:
            lines_of = [[(xq(s), yq(s)) for s in rs if s.lam == lam and math.isfinite(xq(s)) and math.isfinite(yq(s))]
                        for lam in (150, 175, 200)]
            rho, p = within_line_spearman([tuple(zip(*pts)) for pts in lines_of if pts])
            results.append((label, figure, rho, p, sign, rho * sign > 0 and p < 0.05, sum(len(x) for x in lines_of)))
        met = sum(r[5] for r in results)
        rows.append((f"3. Π predicts speed and direction for polarized cells: the trends of Figs. 6–7{'' if R == 15 else f' (R = {R}, supplement)'}",
                     "; ".join(f"{fig} ρ = {rho:+.2f} (p {pval(p)})" for _, fig, rho, p, *_ in results) + f" over {results[0][6]} sets",
                     "paper's criterion: each trend in the paper's direction along its lines of one λ_F (mean Spearman ρ "
                     "of the lines, exact permutation p < 0.05)", met == len(results), False))
        if R == 15:
            lines.append("3. **The trends of Figs. 6–7 at R = 15** (mean Spearman ρ along the lines of one λ_F, exact permutation p): " +
                         "; ".join(f"{label} (Fig. {fig}): ρ = {rho:+.2f}, p {pval(p)} — {'as the paper' if ok else '**not as the paper**'}"
                                   for label, fig, rho, p, _, ok, _ in results) + ".")
    corr = [(cn(s, "mean_norm"), s.r.get("CN-N"), cn(s, "speed_norm_r", True)) for s in usable]
    corr = sorted(c for c in corr if c[1] is not None and math.isfinite(c[1]))
    if len(corr) >= 2:
        half = len(corr) // 2
        lo, hi = float(np.mean([c[1] for c in corr[:half]])), float(np.mean([c[1] for c in corr[half:]]))
        positive = sum(1 for c in corr if c[2] and c[2][0] > 0)
        with_ci = sum(1 for c in corr if c[2])
        intervals = f"r's 95 % interval above 0 in {positive} of {with_ci} sets" if with_ci else "no intervals in store format 1"
        rows.append(("|Π| predicts speed within a set, more for polarized cells", f"within-set r(|u|, |Π_CN−N|): mean {g3(lo)} (less "
                     f"polarized half) vs {g3(hi)} (more); {intervals}",
                     "larger in the more polarized half", hi > lo, True))
    # 4. Fig. 7D: <u_par> converges while <u> diverges as delta -> 0.
    grow_u, grow_par = [], []
    for s in usable:
        sp = {int(r["lag"]): num(r["mean_speed"]) for r in s.table("speed.csv")}
        par = {int(r["lag"]): num(r["u_parallel"]) for r in s.table("polarization.csv") if r["kind"] == "CN-N"}
        if 1 in sp and s.lag_opt in sp and 1 in par and s.lag_opt in par and par[s.lag_opt] > 0:
            grow_u.append(sp[1] / sp[s.lag_opt])
            grow_par.append(par[1] / par[s.lag_opt])
    if grow_u:
        mu, mp = float(np.median(grow_u)), float(np.median(grow_par))
        rows.append(("4. ⟨u∥⟩_δ converges while ⟨u⟩_δ diverges as δ → 0 (Fig. 7D)", f"from Δt_opt to 50 MCS: ⟨u∥⟩ ×{g3(mp)}, ⟨u⟩ ×{g3(mu)} "
                     f"(medians over {len(grow_u)} sets; ⟨u⟩ up to ×{g3(max(grow_u))})",
                     "Fig. 7D read as a number: ⟨u∥⟩ grows < 20 % and less than ⟨u⟩", mp < 1.2 and mp < mu, False))
        lines.append(f"4. **δ → 0**: from Δt_opt down to the shortest interval (50 MCS), ⟨u⟩_δ grows by a factor {g3(mu)} (median "
                     f"over sets; up to {g3(max(grow_u))}), ⟨u∥⟩_δ (Π_CN−N) by {g3(mp)} (up to {g3(max(grow_par))}).")
    return lines, rows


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
    winners = []
    for s in sets:
        d = {k: peak_delta(s, k) for k in ("L-N", "L-CN", "CN-N")}
        d = {k: v for k, v in d.items() if v and v > 0 and s.tau_opt > 0}
        if not d:
            continue
        n += 1
        dist = {k: abs(math.log(v / s.tau_opt)) for k, v in d.items()}
        best = min(dist, key=dist.get)
        winners.append(best)
        closest[best] = closest.get(best, 0) + 1
        for k, x in dist.items():
            within[k] = within.get(k, 0) + (x <= math.log(2))
    return closest, within, n, winners


def over_sets(values, statistic, resamples=2000, seed=1):
    """The 95 % percentile interval of statistic(values) over resamples of the sets (with
    replacement, fixed seed): how much a conclusion-level number depends on which sets were run."""
    g = np.random.default_rng(seed)
    v = np.asarray(values, dtype=float)
    draws = [statistic(v[g.integers(0, len(v), len(v))]) for _ in range(resamples)]
    return float(np.percentile(draws, 2.5)), float(np.percentile(draws, 97.5))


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
    for claim, ours, rule, met, is_ours in verdicts:
        if is_ours:
            md.append(f"| {claim} (*ours*) | {ours} | *ours*, {rule}: {verdict(met)} |")
        else:
            md.append(f"| {claim} | {ours} | {rule}: {verdict(met)} |")
    # The two theory statements, checked on Eq. 12-13 themselves.
    s_cross = next(x / 10000 for x in range(1, 10000) if tau_of(x / 10000) > 1)
    s_13 = next(x / 10000 for x in range(1, 10000) if alpha_of(x / 10000) < 1.3)
    md.append(f"| α peaks for S ≤ Δτ ≤ 1 | Δτ_opt(S) > 1 for S > {s_cross:.4f} (Δτ_opt(0.3) = {tau_of(0.3):.4f}) | "
              f"Eq. 12 for all S ≤ 1: {verdict(False)} |")
    md.append(f"| S > 0.3 ⇒ α_opt < 1.3 | α_opt(0.3) = {alpha_of(0.3):.4f}; α_opt < 1.3 from S = {s_13:.4f} | "
              f"Eq. 13: {verdict(alpha_of(0.3) < 1.3)} |")
    return md + [""]


# ----- the phi = 0.30, lambda_F = 150 set across sizes -----------------------------------------


def phi_question(sets):
    """The set whose S the paper quotes (R = 15) at every R: size moves S."""
    by_size = [s for s in sets if abs(s.phi - 0.30) < 1e-9 and s.lam == 150]
    if not by_size:
        return []
    return ["## The φ = 0.30, λ_F = 150 set at each size", "",
            "The paper quotes S = 0.0946 (R = 15). Ours at each R (10 runs; 'L centred': share of frames with the lamellipodium's "
            "centre within 0.5 R of the body's — the ring or a symmetric spread, not a front): " +
            "; ".join(f"R = {s.R}: S = {g3(s.S)} {ci(s.ciS)}, Δτ_opt = {g3(s.tau_opt)}, L centred {100 * s.centred:.0f} %"
                      + (" (fit degenerate: an immobile cell)" if s.degenerate else "") for s in by_size) + ".", ""]


# ----- the S gap to Fortuna et al. 2020 (scripts/s-gap.sh's analyses, in STORE/s-gap/) -----------

GAP_SETS = ["R15-phi0.10-lambda150", "R15-phi0.10-lambda175", "R15-phi0.10-lambda200", "R15-phi0.30-lambda150"]
SAMPLING = [("every-50", "every 50 MCS (the store's)"), ("every-10", "every 10 MCS"), ("every-5", "every 5 MCS"), ("every-1", "every MCS")]
GAP_SWITCHES = [("internal_cl", "#1 internal J(C,L) = 20"), ("factin_source", "#2 F-actin from every L site"),
                ("protrusion", "#3 extension-only protrusion"), ("creation", "#4 the paper's creation rule"),
                ("total_volume", "#5 the paper's total volume"), ("lid", "#6 no lid"), ("nucleus", "#7 spherical nucleus"),
                ("all", "all seven")]
FITTING = [("default", "the default (whole cell, xy, window ¼ run, 1/MSD² weights, pooled, warm-up 1000)"),
           ("dims-3", "3D displacements (x, y, z)"), ("body-centre", "cytoplasm + nucleus centre"), ("warmup-10000", "warm-up 10 000 MCS"),
           ("window-1000", "fit window [0, 1 000] MCS"), ("window-5000", "fit window [0, 5 000] MCS"),
           ("window-10000", "fit window [0, 10 000] MCS"), ("window-50000", "fit window [0, 50 000] MCS"),
           ("unweighted", "unweighted least squares"), ("windows-weighted", "weights: windows per lag"),
           ("per-track-msd", "per-track MSD convention")]


def gap_summary(store, *parts):
    path = os.path.join(store, "s-gap", *parts) + ".json"
    return json.load(open(path)) if os.path.exists(path) else None


def gap_cell(j, key="S"):
    """'value [interval]' of a summary's modified fit, flagged ⚑ when the fit has a flag."""
    if not j:
        return "–"
    m = j["modified_furth"]
    flag = " ⚑" if m.get("flags") else ""
    return f"{g3(m[key])} {civ(m.get('bootstrap', {}).get(key))}{flag}"


def gap_contains(j, name):
    """Whether the summary's S interval holds Fortuna's S for the set."""
    iv = j and j["modified_furth"].get("bootstrap", {}).get("S")
    return bool(iv and name in FORTUNA and iv[0] <= FORTUNA[name]["S"] <= iv[1])


def gap_moves(j, name, default):
    """A change shown to bring S to Fortuna's: the interval holds Fortuna's S and excludes the
    default's point estimate (a wide interval that holds both shows nothing)."""
    iv = j and j["modified_furth"].get("bootstrap", {}).get("S")
    return gap_contains(j, name) and default is not None and not (iv[0] <= default <= iv[1])


def s_gap(store, sets):
    by_name = {s.name: s for s in sets}
    default_S = {n: by_name[n].S if n in by_name else None for n in GAP_SETS}
    md = ["## The S gap to Fortuna et al. 2020, with numbers", "",
          "The paper takes S from Fortuna et al. 2020 (Table 2, as quoted). For the four sets it quotes, each line below is 10 runs "
          "of 10⁵ MCS with the main sweep's seeds (`scripts/s-gap.sh`: stages sampling, switches, fitting), analysed as the store "
          "is; value [95 % bootstrap interval over runs]; ⚑: a fit flag (e.g. P beyond the fit window); **bold**: an interval that "
          "holds Fortuna's S.", ""]
    head = "| | " + " | ".join(n.replace("R15-", "") for n in GAP_SETS) + " |"
    rule = "|---" * (len(GAP_SETS) + 1) + "|"
    fortuna = "| Fortuna et al. (P; S) | " + " | ".join(f"{FORTUNA[n]['P']}; {g3(FORTUNA[n]['S'])}" for n in GAP_SETS) + " |"

    def cells(get):
        out = []
        for n in GAP_SETS:
            j = get(n)
            c = f"{gap_cell(j, 'P')}; {gap_cell(j)}" if j else "–"
            out.append(f"**{c}**" if gap_contains(j, n) else c)
        return out

    holds = {}
    # (a) sampling interval.
    md += ["(a) **Sampling interval**: the store's runs re-run with a row every MCS (the same stream) and analysed at 1, 5, 10 and 50 "
           "MCS, the fit from the first lag. P (MCS); S:", "", head, rule, fortuna]
    for key, label in SAMPLING:
        get = lambda n, key=key: gap_summary(store, "sampling", key, n)  # noqa: E731
        md.append(f"| {label} | " + " | ".join(cells(get)) + " |")
        holds[label] = [gap_moves(get(n), n, default_S[n]) for n in GAP_SETS[:3]]
    # (b) the seven switches.
    md += ["", "(b) **The paper-vs-code switches**, each alone and all together (`variant.<switch> = paper`). P (MCS); S:", "", head, rule,
           fortuna, "| the default (the main store) | " + " | ".join(
               (f"{g3(by_name[n].P)} {ci(by_name[n].ciP)}; {g3(by_name[n].S)} {ci(by_name[n].ciS)}" if n in by_name else "–") for n in GAP_SETS) + " |"]
    for key, label in GAP_SWITCHES:
        get = lambda n, key=key: gap_summary(store, "switches", key, n)  # noqa: E731
        md.append(f"| {label} | " + " | ".join(cells(get)) + " |")
        holds[label] = [gap_moves(get(n), n, default_S[n]) for n in GAP_SETS[:3]]
    # (c) the analysis's choices.
    md += ["", "(c) **Fitting**: the analysis's choices on the main store's runs. P (MCS); S:", "", head, rule, fortuna]
    for key, label in FITTING:
        get = lambda n, key=key: gap_summary(store, "fitting", key, n)  # noqa: E731
        md.append(f"| {label} | " + " | ".join(cells(get)) + " |")
        holds[label] = [gap_moves(get(n), n, default_S[n]) for n in GAP_SETS[:3]]
    recipe = [gap_summary(store, "fitting", "default", n) for n in GAP_SETS]
    md.append("| the authors' second-derivative recipe (point estimate) | " + " | ".join(
        f"{g3(j['second_derivative_recipe']['P'])}; {g3(j['second_derivative_recipe']['S'])}" if j else "–" for j in recipe) + " |")
    some = [label for label, h in holds.items() if any(h)]
    every = [label for label, h in holds.items() if all(h)]
    wide = [label for kind, opts in (("sampling", SAMPLING), ("switches", GAP_SWITCHES), ("fitting", FITTING)) for key, label in opts
            if all(gap_contains(gap_summary(store, kind, key, n), n) for n in GAP_SETS[:3]) and not all(holds[label])]
    md += ["", "**What moves S to Fortuna's values** (rule: at λ_F = 150, 175 and 200 the interval holds Fortuna's S *and* excludes "
           "the default's S, so that a change is shown): " + (
               f"{', '.join(every)}." if every else
               "nothing above" + (f" (at one or two of the three: {', '.join(some)})." if some else ".")) +
           (f" Intervals that hold Fortuna's S at all three only by being wide (they hold the default's S too): {', '.join(wide)}."
            if wide else ""), ""]
    return md


# ----- the page ---------------------------------------------------------------------------------


def wilson(k, n, z=1.96):
    """Wilson's 95 % score interval of a proportion k/n."""
    if n == 0:
        return (math.nan, math.nan)
    p = k / n
    c = (p + z * z / (2 * n)) / (1 + z * z / n)
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return (max(0.0, c - h), min(1.0, c + h))


def civ(iv):
    return ci(iv) if iv and all(v is not None and math.isfinite(v) for v in iv) else ""


def set_table(rs, tau_of):
    md = ["| set (φ, λ_F) | runs analysed / tried (detached, replaced) | stream | D [95 %] (R²/MCS) | P [95 %] (MCS) | S [95 %] | "
          "S, body centre | Δτ_opt [95 %] | α_opt | ⟨\\|Π_CN−N\\|⟩ [95 %] (R) | σ_θ CN−N [95 %] | ξ L−N | ξ L−CN | ξ CN−N [95 %] | "
          "⟨u⟩ at Δτ_opt [95 %] (nat.) | ⟨u⟩ (R/MCS) | ε | L centred | fit flags | paper |", "|---" * 20 + "|"]
    for s in rs:
        paper = PAPER.get(s.name, {})
        ptxt = ", ".join(f"{QUANTITY[k]} = {g3(v)}" for k, v in paper.items()) or ""
        sb = s.body["modified_furth"]["S"] if s.body else math.nan
        tau_ci = [tau_of(s.ciS[0]), tau_of(s.ciS[1])] if s.ciS and 0 < s.ciS[0] and s.ciS[1] < 1 else None
        flags = fit_flags(s) + ("; degenerate: an immobile cell, natural units void" if s.degenerate else "")
        md.append(f"| {s.phi:.2f}, {s.lam} | {s.analysed} / {s.tried} ({s.detached}, {s.replaced}) | {s.streams} | {g3(s.D)} {ci(s.ciD)} | "
                  f"{g3(s.P)} {ci(s.ciP)} | {g3(s.S)} {ci(s.ciS)} | {g3(sb)} | {g3(s.tau_opt)} {civ(tau_ci)} | {g3(s.alpha_opt)} | "
                  f"{g3(cn(s, 'mean_norm'))} {civ(cn(s, 'mean_norm', True))} | {g3(cn(s, 'sd_angle'))} {civ(cn(s, 'sd_angle', True))} | "
                  f"{g3(s.pol.get('L-N', {}).get('xi'))} | {g3(s.pol.get('L-CN', {}).get('xi'))} | {g3(cn(s, 'xi'))} {civ(cn(s, 'xi', True))} | "
                  f"{'–' if s.degenerate else g3(s.speed_opt)} {'' if s.degenerate else civ(nat_speed_ci(s))} | {g3(s.speed_lab)} | "
                  f"{g3(s.epsilon)} | {100 * s.centred:.0f} % | {flags} | {ptxt} |")
    return md + [""]


def censoring_table(sets):
    """Sets with detached runs: the detachment probability and what the censoring does to D, P, S."""
    rs = [s for s in sets if s.detached]
    if not rs:
        return []
    md = ["## Detached runs: replaced, and what censoring does", "",
          "A run stops when its lamellipodium detaches. `scripts/reproduce-paper.sh` replaces each detached run by the next unused "
          f"seed until a set has {TARGET_RUNS} complete runs of 10⁵ MCS, or 50 seeds were tried; the set is analysed over its complete "
          "runs (or, when complete runs are out of reach, over every run tried, detached ones as truncated tracks). The comparison "
          "column is the other analysis — the first 10 seeds as they came (truncated tracks kept, as the store did before), or the "
          "complete runs alone — so the effect of the censoring on D, P, S is measured, not assumed. P(detach) is per run of 10⁵ MCS "
          "(Wilson 95 % interval). Store format 1 sets (not yet re-run) have no replacement.", "",
          "| set | seeds tried | complete | detached | P(detach) [95 %] | analysed over | D | P (MCS) | S [95 %] | comparison over | D | P (MCS) | S [95 %] |",
          "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for s in rs:
        lo, hi = wilson(s.detached, s.tried)
        over = "complete runs" if s.complete >= TARGET_RUNS and s.format == STORE_FORMAT else "every run tried (truncated kept)"
        c = s.censoring
        if c:
            cm = c["modified_furth"]
            cover = "first 10 seeds as they came" if s.complete >= TARGET_RUNS else f"the {len(c['runs'])} complete runs"
            comp = f"{cover} | {g3(cm['D'])} | {g3(cm['P'])} | {g3(cm['S'])} {civ(cm.get('bootstrap', {}).get('S'))}"
        else:
            comp = "– | – | – | –"
        md.append(f"| {s.name} | {s.tried} | {s.complete} | {s.detached} | {s.detached / s.tried:.2f} [{lo:.2f}, {hi:.2f}] | {over} | "
                  f"{g3(s.D)} | {g3(s.P)} | {g3(s.S)} {ci(s.ciS)} | {comp} |")
    return md + [""]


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
          "(every set: 10 complete runs of 10⁵ MCS — seeds 1, 2, … with each detached run replaced by the next seed — analysed "
          "together with `cellpotts analyze RUNS --scale auto --warmup 1000 --bootstrap 1000`: positions in units of R, times in "
          "MCS; 95 % bootstrap intervals over the runs). Regenerate: `scripts/reproduce-paper.sh` (resumable; runs only the sets "
          "the store lacks), `scripts/s-gap.sh` (the S-gap studies), then `scripts/reproduction_report.py - docs/reproduction` "
          "renders this page from the store alone. Do not edit by hand.", ""]
    all_names = [f"R{R}-phi{phi}-lambda{lam}" for R in (10, 15, 20) for phi in ("0.05", "0.10", "0.20", "0.30")
                 for lam in (150, 175, 200)]
    have = {s.name for s in sets}
    missing = [n for n in all_names if n not in have]
    partial = [s.name for s in sets if s.finished < 10]
    md += [f"**Sets analysed: {len(sets)} of 36.**" + (f" Not yet run: {', '.join(missing)}." if missing else "") +
           (f" With fewer than 10 runs: {', '.join(partial)}." if partial else ""), ""]
    lines, verdicts = conclusions(sets)
    md += at_a_glance(sets, verdicts)
    tau_of, _ = theory()
    for R in (15, 10, 20):
        rs = [s for s in sets if s.R == R]
        if not rs:
            continue
        md += [f"## R = {R}" + (" (the paper's main figures)" if R == 15 else " (the paper's supplement)"), "",
               "Runs: analysed / seeds tried (detached, replaced by further seeds). Stream: sampler/variant of the runs (* = a run "
               "made before the store named them: the default of then, pairs/cc3d). ξ C−N and ξ C−CN equal ξ CN−N (the same "
               "direction). Intervals: 95 % bootstrap over runs (Δτ_opt: S's mapped through Eq. 12; speed and polarization at the "
               "point estimate's Δt_opt).", ""] + set_table(rs, tau_of)
        for f in (fig3(sets, R, docs), fig4(sets, R, docs), fig6(sets, R, docs), fig7(sets, R, docs), fig_histograms(sets, R, docs)):
            if f:
                md.append(f"![{os.path.basename(f)}]({f})")
        md.append("")
    md += censoring_table(sets)
    md += ["## Across sets", ""]
    f5, laws = fig5(sets, docs, tau_of)
    if f5:
        (a, b), (c, d, e) = laws
        md += [f"Power laws re-derived from our S values (every set but the degenerate fits): Δτ_opt = {a:.3f}·S^{b:.3f} "
               f"(paper 1.932·S^0.455), α_opt = {c:.3f} − {d:.3f}·S^{e:.3f} (paper 2.022 − 1.115·S^0.397). Both are properties "
               "of Eq. 12 over the range of S the sets span, so agreement says the S ranges overlap, not that the simulations agree.",
               "", f"![fig5]({f5})", ""]
    md += ["## The paper's conclusions, with our numbers", ""] + lines + [""]
    md += s_gap(store, sets)
    md += phi_question(sets)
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
    elif len(sys.argv) == 4 and sys.argv[1] == "--collect":  # --collect OUT DOCS: into the store, no page
        print(f"reproduction_report: {collect(sys.argv[2], os.path.join(sys.argv[3], 'data'))} records from {sys.argv[2]}")
    elif len(sys.argv) == 3:
        main(sys.argv[1], sys.argv[2])
    else:
        sys.exit(__doc__)
