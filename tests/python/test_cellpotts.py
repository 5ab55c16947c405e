"""The Python module against the C++ library (tests/python/reference.cpp) to 1e-12, its error
mapping, numpy views and checkpoints. Run by ctest (test `python_module`), which sets
PYTHONPATH, CELLPOTTS_REFERENCE (the reference program) and CELLPOTTS_TEST_DATA."""
import csv
import json
import math
import os
import subprocess

import numpy as np
import pytest

import cellpotts

DATA = os.environ.get("CELLPOTTS_TEST_DATA", os.path.join(os.path.dirname(__file__), "..", "data"))


@pytest.fixture(scope="module")
def cpp():
    exe = os.environ.get("CELLPOTTS_REFERENCE")
    if not exe:
        pytest.fail("CELLPOTTS_REFERENCE is not set (run through ctest)")
    return json.loads(subprocess.run([exe, DATA], check=True, capture_output=True, text=True).stdout)


def close(a, b, rel=1e-12):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    assert a.shape == b.shape
    assert np.allclose(a, b, rtol=rel, atol=0), f"max relative difference {np.max(np.abs(a - b) / np.abs(b))}"


@pytest.fixture(scope="module")
def tcells():
    return cellpotts.read_tracks_csv(os.path.join(DATA, "tracks", "TCells.csv"), time_scale=1 / 60)


def test_msd_every_convention_equals_cpp(tcells, cpp):
    for convention in ("pooled", "per-track", "weighted"):
        close(cellpotts.msd(tcells, convention=convention)["msd"], cpp["msd_" + convention])


def test_pipeline_fits_bootstrap_and_speeds_equal_cpp(tcells, cpp):
    r = cellpotts.analyze(tcells, bootstrap=100, seed=7)
    for name in ("D", "P", "S"):
        close(getattr(r["modified"], name), cpp["modified_" + name])
    close(r["classic"].D, cpp["classic_D"])
    close(r["classic"].P, cpp["classic_P"])
    close(r["ci"]["S"], cpp["ci_S"])
    close(r["tau_opt"], cpp["tau_opt"])
    close(r["dt_opt"], cpp["dt_opt"])
    close(r["speed"]["mean_speed"], cpp["mean_speed"])
    assert r["modified"].covariance.shape == (3, 3)


def test_fit_functions_on_an_msd_table(tcells, cpp):
    table = cellpotts.msd(tcells)
    r = cellpotts.analyze(tcells, bootstrap=0)
    lo, hi = r["fit_window"]
    f = cellpotts.fit_modified(table["lag_time"], table["msd"], table["windows"], sampling=r["sampling_interval"],
                               window=(lo, hi), weighting="relative")
    close([f.D, f.P, f.S], [cpp["modified_D"], cpp["modified_P"], cpp["modified_S"]])


def test_per_cell_fits_equal_cpp(cpp):
    bt = cellpotts.read_tracks_csv(os.path.join(DATA, "tracks", "BT549.csv"), time="t_min", pos=["x_um", "y_um"])
    pop = cellpotts.per_cell_fits(bt)
    assert pop.fitted == cpp["population_fitted"]
    close(pop.values("D"), cpp["population_D"])
    close(pop.summary("S")["median"], cpp["population_S_median"])
    assert len(pop.cells) == 350
    assert {c["status"] for c in pop.cells} <= {"fitted", "flagged", "not-converged", "too-short"}


def test_permutation_test_and_theory_equal_cpp(cpp):
    x = np.array([1.3, 2.9, 0.4, 3.8, 2.2, 5.1, 0.7])
    y = np.array([0.1, 0.9, -0.4, 1.7, 0.6, 1.1, 2.0, 0.2])
    exact = cellpotts.permutation_test(x, y, permutations=100000)
    mc = cellpotts.permutation_test(x, y, statistic="mean-difference", permutations=500, seed=9)
    assert exact["exact"] and exact["permutations"] == math.comb(15, 7)
    close([exact["observed"], exact["p_value"], exact["permutations"], mc["p_value"]], cpp["permutation"])
    close(cellpotts.optimal_interval(0.0946), cpp["optimal_interval"])
    assert abs(cellpotts.optimal_interval(0.0946) - 0.6725) < 1e-4  # the paper's value


def test_simulation_equals_cpp_and_views_are_live(cpp):
    sim = cellpotts.Simulation(preset="R10-phi0.10-lambda200", set=["lattice.lx=48", "lattice.ly=48"], seed=3)
    labels = sim.labels
    assert labels.shape == (21, 48, 48) and labels.dtype == np.uint16
    assert not labels.flags.writeable and not labels.flags.owndata
    before = labels.copy()
    sim.step(30)
    assert sim.mcs == 30
    assert not np.array_equal(before, labels)  # a view of the engine's lattice, not a copy
    rec = sim.record()
    close([rec["cell"]["volume"], *rec["cell"]["centre"], rec["lamellipodium"]["volume"]], cpp["sim_cell"])
    k = np.arange(1, labels.size + 1, dtype=float)
    close(np.sum(labels.ravel().astype(float) * k), cpp["sim_label_checksum"])
    close(np.sum(sim.factin), cpp["sim_field_sum"])
    ids = sim.compartment_labels
    assert np.count_nonzero(labels == ids["lamellipodium"]) == rec["lamellipodium"]["volume"]


def test_save_and_load_continue_identically(tmp_path):
    a = cellpotts.Simulation(preset="R10-phi0.10-lambda200", set=["lattice.lx=40", "lattice.ly=40"], seed=5)
    a.step(15)
    a.save(str(tmp_path / "c.bin"))
    b = cellpotts.Simulation.load(str(tmp_path / "c.bin"))
    assert b.mcs == 15
    a.step(20)
    b.step(20)
    assert a.record() == b.record()
    assert np.array_equal(a.labels, b.labels)
    (tmp_path / "bad.bin").write_bytes(b"not a checkpoint")
    with pytest.raises(cellpotts.IOError, match="bad.bin"):
        cellpotts.Simulation.load(str(tmp_path / "bad.bin"))


def test_errors_are_python_exceptions_with_the_librarys_messages(tmp_path):
    with pytest.raises(cellpotts.ConfigError, match="lattice.lx"):
        cellpotts.Simulation(set=["lattice.lx=abc"])
    with pytest.raises(cellpotts.ConfigError, match="unknown preset"):
        cellpotts.Simulation(preset="R99")
    bad = tmp_path / "bad.csv"
    bad.write_text("track_id,t,x,y\n1,0,0,0\n1,1,abc,0\n")
    with pytest.raises(cellpotts.ConfigError, match=r"bad.csv:3: column 'x': 'abc' is not a number"):
        cellpotts.read_tracks_csv(str(bad))
    short = cellpotts.TrackSet(["a", "a"], np.array([0.0, 1.0]), np.zeros((2, 2)))
    with pytest.raises(cellpotts.AnalysisError, match="fewer than 4 MSD lags"):
        cellpotts.analyze(short)
    with pytest.raises(ValueError):  # both error kinds are ValueErrors
        cellpotts.msd(short, convention="nonsense")
    with pytest.raises(cellpotts.AnalysisError, match="duplicates"):
        cellpotts.TrackSet(["a", "a", "a"], np.array([0.0, 1.0, 1.0]), np.zeros((3, 2)))


def test_tracks_from_arrays_and_data_frames_equal_the_csv_reader(tcells):
    with open(os.path.join(DATA, "tracks", "TCells.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    frame = {name: np.array([r[name] for r in rows]) for name in rows[0]}
    frame["t"] = frame["t"].astype(float) / 60
    order = np.random.default_rng(1).permutation(len(rows))  # shuffled rows: sorted back per track
    shuffled = {k: v[order] for k, v in frame.items()}
    from_frame = cellpotts.TrackSet.from_dataframe(frame, id="track_id", t="t", pos=("x", "y"))
    from_shuffled = cellpotts.tracks_from_dataframe(shuffled, id="track_id", t="t", pos=("x", "y"))
    a = cellpotts.msd(tcells)["msd"]
    assert np.array_equal(cellpotts.msd(from_frame)["msd"], a)
    assert np.allclose(cellpotts.msd(from_shuffled)["msd"], a, rtol=1e-12)
    assert from_frame.ids == tcells.ids
    with pytest.raises(cellpotts.ConfigError, match="no column 'z'"):
        cellpotts.tracks_from_dataframe(frame, pos=("x", "z"))


def test_trackmate_xml(tmp_path):
    xml = tmp_path / "tm.xml"
    spots = "".join(
        f'<SpotsInFrame frame="{k}"><Spot ID="{k}" POSITION_X="{0.5 * k}" POSITION_Y="{0.1 * k * k}" POSITION_Z="0" '
        f'POSITION_T="{2.0 * k}" FRAME="{k}"/></SpotsInFrame>'
        for k in range(12))
    edges = "".join(f'<Edge SPOT_SOURCE_ID="{k}" SPOT_TARGET_ID="{k + 1}"/>' for k in range(11))
    xml.write_text('<?xml version="1.0"?><TrackMate version="7.11.1"><Model spatialunits="micron" timeunits="min">'
                   f'<AllSpots>{spots}</AllSpots><AllTracks><Track name="T0" TRACK_ID="0">{edges}</Track></AllTracks>'
                   '<FilteredTracks><TrackID TRACK_ID="0"/></FilteredTracks></Model>'
                   '<Settings><ImageData timeinterval="2.0"/></Settings></TrackMate>')
    tracks, report = cellpotts.read_trackmate_xml(str(xml))
    assert len(tracks) == 1 and report["spots"] == 12 and report["time_units"] == "min"
    track = tracks[0]
    assert np.allclose(track["t"], 2.0 * np.arange(12)) and np.allclose(track["r"][:, 0], 0.5 * np.arange(12))
    m = cellpotts.msd(tracks)
    assert m["lag"][0] == 1 and np.isclose(m["msd"][0], np.mean(np.diff(0.5 * np.arange(12))**2 + np.diff(0.1 * np.arange(12)**2)**2))


def test_synthetic_population_round_trip():
    tracks = cellpotts.generate_aou(D=1.0, P=2.0, S=0.15, dt=0.2, points=2000, tracks=40, seed=4)
    r = cellpotts.analyze(tracks, bootstrap=0)
    assert abs(r["modified"].S - 0.15) < 0.05
    pop = cellpotts.per_cell_fits(tracks)
    assert pop.fitted + pop.flagged == 40
    assert abs(pop.summary("P")["median"] / 2.0 - 1) < 0.15


def _write_run(folder, seed, rows=400):
    """A run folder as `cellpotts run` writes it (trajectory.csv only): a random walk."""
    rng = np.random.default_rng(seed)
    folder.mkdir()
    parts = ["nucleus", "cytoplasm", "lamellipodium", "body", "cell"]
    cols = ["mcs"] + [f"{k}_{p}" for p in parts for k in ("V", "x", "y", "z")]
    walk = np.cumsum(rng.normal(size=(rows, 2)), axis=0) + 50.0
    with open(folder / "trajectory.csv", "w") as f:
        f.write(",".join(cols) + "\n")
        for i in range(rows):
            vals = [str(i * 10)]
            for j, p in enumerate(parts):
                off = 0.3 * j
                vals += ["100", str(walk[i, 0] + off), str(walk[i, 1] - off), "5.0"]
            f.write(",".join(vals) + "\n")


def test_read_runs_gives_the_cli_inputs(tmp_path):
    dirs = []
    for k in range(3):
        _write_run(tmp_path / f"seed-{k + 1}", k)
        dirs.append(str(tmp_path / f"seed-{k + 1}"))
    tracks, polarized = cellpotts.read_runs(dirs, warmup=100, scale="2.0")
    assert sorted(polarized) == ["C-CN", "C-N", "CN-N", "L-CN", "L-N"]
    r = cellpotts.analyze(tracks, bootstrap=20, polarized=polarized)
    assert sorted(r["polarization"]) == ["C-CN", "C-N", "CN-N", "L-CN", "L-N"]
    plain = cellpotts.analyze(tracks, bootstrap=20)
    assert r["modified"].D == plain["modified"].D
    with pytest.raises(ValueError, match="scale"):
        cellpotts.read_runs(dirs, scale="-1")
    with pytest.raises(ValueError, match="position"):
        cellpotts.read_runs(dirs, scale="1", position="nucleus")
