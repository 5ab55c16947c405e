"""The paper's protocol on a TrackMate file, from Python: read the tracks, fit the modified
Fürth equation with a bootstrap over tracks, find the optimal interval, fit every cell on its
own, and plot (matplotlib) the MSD with both fits and the per-cell distributions of D, P, S.

usage: python3 examples/python/trackmate_fit.py TRACKS.xml|TRACKS.csv OUT_DIR
           [--time-scale X --time-unit NAME] [--min-points N] [--bootstrap N]
(after the README's build, `import cellpotts` finds the module of build/python).
"""
import argparse
import os

import matplotlib

matplotlib.use(os.environ.get("MPLBACKEND", "Agg"))
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import cellpotts  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("tracks")
    ap.add_argument("out")
    ap.add_argument("--time-scale", type=float, default=1.0, help="multiply times by this (e.g. 1/60: s -> min)")
    ap.add_argument("--time-unit", help="the unit of the scaled times (e.g. min)")
    ap.add_argument("--bootstrap", type=int, default=200)
    ap.add_argument("--min-points", type=int, default=50, help="shortest track fitted on its own")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)

    if args.tracks.endswith(".xml"):
        tracks, report = cellpotts.read_trackmate_xml(args.tracks)
        units = (report["spatial_units"] or "length", report["time_units"] or "time")
        print(f"{args.tracks}: {report['spots']} spots, {report['tracks']} tracks -> {len(tracks)} linear segments")
    else:
        tracks = cellpotts.read_tracks_csv(args.tracks)
        units = ("length", "time")
    if args.time_scale != 1.0:  # rebuild with scaled times
        rows = [tracks[i] for i in range(len(tracks))]
        ids = np.concatenate([[r["id"]] * len(r["t"]) for r in rows])
        t = np.concatenate([r["t"] for r in rows]) * args.time_scale
        xy = np.concatenate([r["r"][:, :2] for r in rows])
        tracks = cellpotts.TrackSet(list(ids), t, xy)
    length, time = units[0], args.time_unit or (units[1] if args.time_scale == 1.0 else f"{args.time_scale:g} {units[1]}")

    r = cellpotts.analyze(tracks, bootstrap=args.bootstrap, seed=1)
    m, ci = r["modified"], r["ci"]
    print(f"modified Fürth: D = {m.D:.4g} {length}^2/{time}, P = {m.P:.4g} {time}, S = {m.S:.4g}")
    if ci:
        print(f"  95 % bootstrap intervals: D {ci['D']}, P {ci['P']}, S {ci['S']}")
    print(f"optimal interval: dtau_opt = {r['tau_opt']:.4g} P, dt_opt = {r['dt_opt']:.4g} {time}")

    pop = cellpotts.per_cell_fits(tracks, min_points=args.min_points)
    print(f"per-cell fits: {pop.fitted} clean, {pop.flagged} flagged, {pop.not_converged} not converged, "
          f"{pop.too_short} too short")

    table = r["msd"]
    fig, ax = plt.subplots(1, 4, figsize=(16, 4))
    lag = table["lag_time"]
    ax[0].loglog(lag, table["msd"], "o", ms=3, label="measured")
    tau = lag / m.P
    fit = 2 * m.D * m.P / (1 - m.S) * np.array([cellpotts.theory_msd(x, m.S) for x in tau])
    ax[0].loglog(lag, fit, "-", label="modified Fürth")
    ax[0].axvline(r["dt_opt"], ls="--", c="grey", label="dt_opt")
    ax[0].set_xlabel(f"lag ({time})")
    ax[0].set_ylabel(f"MSD ({length}$^2$)")
    ax[0].legend()
    for k, (name, log) in enumerate((("D", True), ("P", True), ("S", False))):
        v = pop.values(name)
        if len(v) == 0:
            continue
        bins = np.geomspace(v.min(), v.max(), 20) if log else 20
        ax[k + 1].hist(v, bins=bins)
        ax[k + 1].axvline(pop.summary(name)["median"], c="k", ls="--", label="median")
        ax[k + 1].axvline(getattr(m, name), c="r", ls=":", label="pooled fit")
        if log:
            ax[k + 1].set_xscale("log")
        ax[k + 1].set_xlabel(name)
        ax[k + 1].set_ylabel("cells")
        ax[k + 1].legend()
    fig.tight_layout()
    path = os.path.join(args.out, "trackmate_fit.png")
    fig.savefig(path, dpi=100)
    print(f"figure: {path}")


if __name__ == "__main__":
    main()
