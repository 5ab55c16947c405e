"""scripts/reproduction_report.py's store: a set's runs and analyses condensed into
DOCS/data/<set>.json, read back unchanged, never replaced by a set with fewer runs, and the
page drawn from the store alone once the raw output is gone."""
import csv
import importlib.util
import json
import math
import os
import shutil

import pytest

HERE = os.path.dirname(__file__)
SCRIPT = os.path.join(HERE, "..", "..", "scripts", "reproduction_report.py")
SET = "R10-phi0.10-lambda200"


@pytest.fixture(scope="module")
def report():
    spec = importlib.util.spec_from_file_location("reproduction_report", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def write_csv(path, header, rows):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)


def summary(D, P, S):
    pol = {k: {"xi": 1.5 + i, "mean_cos": 0.8, "sd_angle": 0.6, "u_parallel": 1e-3, "mean_norm": 0.4 + i, "windows": 100,
               "speed_norm_r": 0.1 * i, "bootstrap": {"xi": [1.0 + i, 2.0 + i], "speed_norm_r": [0.05 * i, 0.2 * i]}}
           for i, k in enumerate(["L-N", "L-CN", "C-N", "CN-N", "C-CN"])}
    return {"modified_furth": {"D": D, "P": P, "S": S, "bootstrap": {"D": [D / 2, 2 * D], "P": [P / 2, 2 * P], "S": [S / 2, 2 * S]}},
            "optimal_interval": {"tau_opt": 0.2, "alpha_opt": 1.9, "dt_opt": 600.0, "lag_opt": 3},
            "natural_units": {"time": P, "length": 4.0},
            "speed_at_dt_opt": {"mean_speed_natural": 0.7, "mean_speed": 1e-3, "epsilon": 0.3},
            "polarization_at_dt_opt": pol, "settings": {}}


def fake_out(root, runs, D=0.002, P=4000.0, S=0.005):
    """OUT as scripts/reproduce-paper.sh leaves it, for one set with `runs` runs."""
    for seed in range(1, runs + 1):
        d = os.path.join(root, "runs", SET, f"seed-{seed}")
        os.makedirs(d)
        json.dump({"seed": seed, "status": "completed" if seed > 1 else "stopped: detachment", "mcs_done": 100000 if seed > 1 else 4000,
                   "wall_seconds": 10.0 * seed}, open(os.path.join(d, "summary.json"), "w"))
        with open(os.path.join(d, "config.toml"), "w") as f:
            f.write('seed = 1\n[potts]\nsampler = "pairs"\n[variant]\nvariant = "cc3d"\n')
        # Frames after the warm-up: lamellipodium within 0.5 R = 5 of the body in 2 of 3.
        write_csv(os.path.join(d, "trajectory.csv"), ["mcs", "x_lamellipodium", "y_lamellipodium", "x_body", "y_body"],
                  [[500, 0, 0, 0, 0], [1000, 1, 1, 0, 0], [1050, 3, 4, 0, 0.5], [1100, 9, 0, 0, 0]])
    for position in ("cell", "body"):
        a = os.path.join(root, f"analysis-{position}", SET)
        os.makedirs(a)
        json.dump(summary(D, P, S if position == "cell" else S / 2), open(os.path.join(a, "summary.json"), "w"))
    a = os.path.join(root, "analysis-cell", SET)
    write_csv(os.path.join(a, "msd.csv"), ["lag", "lag_natural", "msd_natural", "model_modified", "model_classic", "windows"],
              [[k, k / 80, (k / 80) ** 1.5, 16 * (k / 80) ** 1.5, 16 * (k / 80) ** 2, 10] for k in range(1, 1001)])
    write_csv(os.path.join(a, "speed.csv"), ["lag", "delta_natural", "mean_speed", "mean_speed_natural", "relative_error", "windows",
                                             "mean_speed_low", "mean_speed_high", "relative_error_low", "relative_error_high"],
              [[k, k / 80, 1e-3 / k**0.5, 0.7 / k**0.5, 0.3, 10, 0.9e-3 / k**0.5, 1.1e-3 / k**0.5, 0.2, 0.4] for k in (1, 2, 3, 5, 10)])
    write_csv(os.path.join(a, "polarization.csv"), ["kind", "lag", "delta_natural", "xi", "u_parallel", "sd_angle", "mean_norm", "windows"],
              [[kind, k, k / 80, 2.0 - abs(k - 3) / 10, 1e-3, 0.6, 0.4, 10] for kind in ["L-N", "L-CN", "C-N", "CN-N", "C-CN"]
               for k in (1, 2, 3, 5, 10)])
    write_csv(os.path.join(a, "speed_histograms.csv"), ["kind", "pi_low", "pi_high", "u_low", "u_high", "count", "fraction"],
              [[kind, 0, 1, 0, 1e-3, 5, 0.5] for kind in ("L-N", "CN-N")])
    write_csv(os.path.join(a, "speed_polarization.csv"), ["kind", "norm_polarization", "speed", "angle"],
              [["CN-N", x, 2 * x + (0.1 if x % 2 else -0.1), 0.01 * x] for x in range(20)] + [["L-N", 1, 1, 0]])
    with open(os.path.join(a, "runs.txt"), "w") as f:
        f.write(" ".join(os.path.join(root, "runs", SET, f"seed-{s}") for s in range(1, runs + 1)) + "\n")


def test_store_round_trip(report, tmp_path):
    out, docs = str(tmp_path / "out"), str(tmp_path / "docs")
    fake_out(out, runs=3)
    assert report.collect(out, os.path.join(docs, "data")) == 1
    record = json.load(open(os.path.join(docs, "data", SET + ".json")))
    assert record["analysed_runs"] == ["seed-1", "seed-2", "seed-3"]  # no machine's paths in the store
    (s,) = report.load(os.path.join(docs, "data"))
    assert (s.R, s.phi, s.lam) == (10, 0.10, 200)
    assert (s.D, s.P, s.S, s.ciS) == (0.002, 4000.0, 0.005, [0.0025, 0.01])
    assert (s.finished, s.detached, s.wall, s.mcs) == (3, 1, 60.0, 204000)
    assert (s.tried, s.complete, s.analysed, s.streams) == (3, 2, 3, "pairs/cc3d")
    assert s.centred == pytest.approx(2 / 3)
    assert s.body["modified_furth"]["S"] == 0.0025
    msd = s.table("msd.csv")
    assert len(msd) <= report.MSD_POINTS and msd[0]["lag"] == 1 and msd[-1]["lag"] == 1000
    assert msd[-1]["msd_natural"] == pytest.approx((1000 / 80) ** 1.5, rel=1e-6)
    assert [r["kind"] for r in s.table("speed_histograms.csv")] == ["CN-N"]
    assert s.r["CN-N"] == pytest.approx(0.3)  # the analysis's r (C++), not a second computation here
    cloud = s.table("cloud.csv") if "cloud.csv" in record["tables"] else None
    assert cloud is None  # only the sets of Figs. 6D/7A keep their windows


def test_fewer_runs_never_replace_more(report, tmp_path, capsys):
    store = str(tmp_path / "data")
    fake_out(str(tmp_path / "a"), runs=4, S=0.005)
    fake_out(str(tmp_path / "b"), runs=2, S=0.009)
    fake_out(str(tmp_path / "c"), runs=4, S=0.007)
    report.collect(str(tmp_path / "a"), store)
    report.collect(str(tmp_path / "b"), store)
    assert "keeping the stored" in capsys.readouterr().out
    assert report.load(store)[0].S == 0.005
    report.collect(str(tmp_path / "c"), store)  # as many runs: the newer analysis wins
    assert report.load(store)[0].S == 0.007


def test_page_from_the_store_alone(report, tmp_path):
    out, docs = str(tmp_path / "out"), str(tmp_path / "docs")
    fake_out(out, runs=3)
    report.main(out, docs)
    first = open(os.path.join(docs, "README.md")).read()
    shutil.rmtree(out)
    report.main("-", docs)
    assert open(os.path.join(docs, "README.md")).read() == first
    assert "| 0.10, 200 | 3 / 3 (1, 0) | pairs/cc3d |" in first and "67 %" in first
    assert "| R10-phi0.10-lambda200 | 3 | 2 | 1 | 0.33 [" in first  # the censoring table
    # Conclusion 1 by the paper's criterion: every kind peaks at the same delta here (a tie: L-N first).
    assert "| 1. Π_CN−N predicts displacement best: its ξ peaks closest to Δτ_opt (Fig. 4) | closest: CN-N in 0, L-N in 1, L-CN in 0 of 1 sets" in first
    # The theory statements, from Eq. 12-13 themselves.
    assert "| S > 0.3 ⇒ α_opt < 1.3 | α_opt(0.3) = 1.3328; α_opt < 1.3 from S = 0.3420 | Eq. 13: **not met** |" in first
    assert "| fit flags |" in first
    assert "| R15-phi0.30-lambda150: S = 0.0946 | not run yet | – |" in first
    assert os.path.getsize(os.path.join(docs, "figures", "fig3_R10.png")) > 10000
    assert not math.isnan(report.load(os.path.join(docs, "data"))[0].centred)


def fake_runs(root, states):
    """runs/<set>/seed-<n>/summary.json with the given states ("c" complete, "d" detached)."""
    for seed, st in enumerate(states, 1):
        d = os.path.join(root, f"seed-{seed}")
        os.makedirs(d)
        json.dump({"seed": seed, "status": "completed" if st == "c" else "stopped: detachment",
                   "mcs_done": 100000 if st == "c" else 500, "wall_seconds": 1.0}, open(os.path.join(d, "summary.json"), "w"))


def test_detached_runs_are_replaced_by_the_next_seeds(report, tmp_path):
    runs = str(tmp_path / "runs")
    fake_runs(runs, "cdcccdcccccc")  # 12 seeds: two detached, the 10 complete ones are seeds 1, 3-5, 7-12
    main, censoring = report.choose_runs(runs, 100000, 10, 50)
    assert [os.path.basename(d) for d in main] == [f"seed-{k}" for k in (1, 3, 4, 5, 7, 8, 9, 10, 11, 12)]
    assert [os.path.basename(d) for d in censoring] == [f"seed-{k}" for k in range(1, 11)]  # the first 10 as they came
    assert report.choose_runs(runs, 100000, 11, 50) == ([], [])  # an eleventh complete run still to do
    # Out of reach: 50 seeds tried, 3 complete: every run tried is analysed, the complete ones compared.
    out = str(tmp_path / "out")
    fake_runs(out, "d" * 20 + "c" + "d" * 20 + "cc" + "d" * 7)
    main, censoring = report.choose_runs(out, 100000, 10, 50)
    assert len(main) == 50 and [os.path.basename(d) for d in censoring] == ["seed-21", "seed-42", "seed-43"]
    # A gap (a batch to resume) ends the seeds tried.
    os.remove(os.path.join(out, "seed-30", "summary.json"))
    assert len(report.run_states(out, 100000)) == 29


def test_store_done_needs_the_format_and_the_runs(report):
    ok = {"format": report.STORE_FORMAT, "runs": [{"status": "completed", "mcs_done": 100000}] * 10}
    assert report.store_done(ok, 100000, 10, 50)
    assert not report.store_done({**ok, "format": 1}, 100000, 10, 50)  # redone with the intervals
    few = {**ok, "runs": [{"status": "completed", "mcs_done": 100000}] * 9 + [{"status": "stopped: detachment", "mcs_done": 10}]}
    assert not report.store_done(few, 100000, 10, 50)
    assert report.store_done({**few, "runs": few["runs"] * 5}, 100000, 10, 50)  # 50 seeds tried: out of reach


def test_trend_test_is_exact_within_lines(report):
    # Three lines, each perfectly increasing: the mean rho is 1 and only the identity permutations reach it.
    lines = [((0.05, 0.1, 0.2, 0.3), (1.0, 2.0, 3.0, 4.0))] * 3
    rho, p = report.within_line_spearman(lines)
    assert rho == pytest.approx(1.0) and p == pytest.approx(2 / 24**3)
    rho, p = report.within_line_spearman([((1, 2, 3, 4), (1, 3, 2, 4)), ((1, 2, 3, 4), (4, 3, 2, 1))])
    assert abs(rho) < 0.5 and p > 0.3
