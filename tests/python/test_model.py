"""Tissue models from Python (cellpotts.Model, docs/models.md): the same model as `cellpotts run`
for the same file and seed, from a dict as from a file, steppables (Python between steps) that
grow, divide and remove cells with every invariant kept (recounted from the labels after every
callback), checkpoints that continue identically, and bad input refused naming the key."""
import csv
import os
import subprocess

import numpy as np
import pytest

import cellpotts

ROOT = os.path.join(os.path.dirname(__file__), "..", "..")
CELLSORT_2D = os.path.join(ROOT, "examples", "models", "cellsort_2d.toml")
DATA = os.environ.get("CELLPOTTS_TEST_DATA", os.path.join(ROOT, "tests", "data"))

SMALL = {
    "model": {"name": "small"},
    "potts": {"dimensions": [40, 40], "temperature": 10, "copy_order": 2, "steps": 1000, "seed": 3},
    "cell_types": [
        {"name": "A", "volume": {"target": 25, "lambda": 2}, "surface": {"target": 20, "lambda": 0.5}, "connected": True},
        {"name": "B", "volume": {"target": 25, "lambda": 2}},
    ],
    "contact": {"order": 2, "energies": [["Medium", "A", 12], ["Medium", "B", 14], ["A", "A", 4], ["B", "B", 8], ["A", "B", 10]]},
    "initializers": [{"kind": "uniform", "box_min": [10, 10], "box_max": [30, 30], "width": 5, "types": ["A", "B"]}],
}


def recounted_volumes(m):
    """Every cell's volume counted from the labels (an oracle independent of the engine's counts)."""
    counts = np.bincount(m.labels.ravel().astype(np.int64))
    c = m.cells()
    return c["volume"], counts[c["label"]]


def recounted_surfaces(m):
    """Every cell's surface counted from the labels in numpy (face neighbours of another label,
    nothing beyond the bounded edges): for the cells the surface term constrains, cells()
    reports the term's kept count, so this checks the term's incremental state."""
    lab = m.labels.astype(np.int64)
    padded = np.pad(lab, 1, constant_values=-1)
    h, w = lab.shape
    counts = np.zeros(lab.max() + 1, dtype=np.int64)
    for dy, dx in ((0, 1), (0, -1), (1, 0), (-1, 0)):
        n = padded[1 + dy:1 + dy + h, 1 + dx:1 + dx + w]
        counts += np.bincount(lab[(n != lab) & (n != -1)], minlength=counts.size)
    c = m.cells()
    return c["surface"], counts[c["label"]]


def test_the_same_model_as_cellpotts_run(tmp_path):
    cli = os.environ.get("CELLPOTTS_CLI")
    if not cli:
        pytest.fail("CELLPOTTS_CLI is not set (run through ctest)")
    subprocess.run([cli, "--log-level", "warn", "run", CELLSORT_2D, "--out", str(tmp_path / "run"), "--steps", "200",
                    "--set", "output.frame_every=0"], check=True)
    with open(tmp_path / "run" / "cells.csv") as f:
        rows = [r for r in csv.DictReader(f) if r["mcs"] == "200"]
    m = cellpotts.Model(path=CELLSORT_2D, set=["potts.steps=200"])
    m.step(200)
    c = m.cells()
    assert len(rows) == len(c["label"]) == 193
    assert [int(r["volume"]) for r in rows] == c["volume"].tolist()
    assert np.array_equal(np.array([[float(r["x"]), float(r["y"])] for r in rows]), c["centre"])
    assert [r["type"] for r in rows] == c["type"]


@pytest.mark.parametrize("name", ["cellsort_2d", "act_cell_2d", "growing_tissue"])
def test_the_python_model_is_the_cli_s_lattice_site_for_site(tmp_path, name):
    # `cellpotts run` (C++ alone) and the same model built in Python from a dict: after N MCS
    # the CLI's final checkpoint, loaded in Python, holds the lattice the Python model has.
    cli = os.environ.get("CELLPOTTS_CLI")
    if not cli:
        pytest.fail("CELLPOTTS_CLI is not set (run through ctest)")
    path = os.path.join(ROOT, "examples", "models", name + ".toml")
    subprocess.run([cli, "--log-level", "warn", "run", path, "--out", str(tmp_path / "run"), "--steps", "300",
                    "--set", "output.frame_every=0"], check=True)
    cpp = cellpotts.Model.load(str(tmp_path / "run" / "checkpoint.bin"))
    py = cellpotts.Model.from_dict(cellpotts.Model(path=path).to_dict())
    py.step(300)
    assert cpp.mcs == py.mcs == 300
    assert np.array_equal(cpp.labels, py.labels)
    assert cpp.total_energy() == py.total_energy()
    assert cpp.cells()["type"] == py.cells()["type"]


def test_the_act_cell_from_python_migrates():
    # Artistoo's Act model (examples/models/act_cell_2d.toml) built from a dict: over 300 MCS its
    # path (centres every 10 MCS) is several times that of the same cell with lambda_act = 0.
    d = cellpotts.Model(path=os.path.join(ROOT, "examples", "models", "act_cell_2d.toml")).to_dict()
    def path_length(lambda_act):
        d["cell_types"][0]["act"]["lambda"] = lambda_act
        m = cellpotts.Model.from_dict(d)
        centres = []
        for _ in range(30):
            m.step(10)
            centres.append(m.cells()["centre"][0].copy())
            assert abs(m.cells()["volume"][0] - 500) < 40  # the volume constraint holds
        return float(np.sum(np.linalg.norm(np.diff(centres, axis=0), axis=1)))
    active, passive = path_length(300.0), path_length(0.0)
    assert active > 25 and active > 4 * passive, (active, passive)


def test_compucell3d_xml_and_its_toml_twin():
    xml = cellpotts.Model(path=os.path.join(DATA, "cc3d", "cellsort_2D.xml"))
    toml = cellpotts.Model(path=CELLSORT_2D)
    assert xml.types == toml.types == ["Medium", "Condensing", "NonCondensing"]
    xml.step(30)
    toml.step(30)
    assert np.array_equal(xml.labels, toml.labels)


def test_from_dict_is_the_model_file():
    a = cellpotts.Model.from_dict(SMALL)
    b = cellpotts.Model(toml=cellpotts.Model.to_toml_text(SMALL))
    assert a.toml == b.toml
    assert a.cell_count == 16
    a.step(40)
    b.step(40)
    assert np.array_equal(a.labels, b.labels)
    assert a.total_energy() == b.total_energy()


def test_labels_are_a_read_only_view_that_follows_the_steps():
    m = cellpotts.Model.from_dict(SMALL)
    view = m.labels
    before = view.copy()
    assert not view.flags.writeable
    with pytest.raises(ValueError):
        view[0, 0] = 1
    m.step(20)
    assert not np.array_equal(view, before)  # no copy: the same memory, now changed
    assert np.array_equal(view, m.labels)
    assert view.shape == (40, 40)


def test_a_steppable_grows_divides_and_removes_cells_keeping_every_invariant():
    """CompuCell3D's growth-and-mitosis steppable: every 10 MCS each A cell's target grows by 2;
    a cell above 40 sites divides along its minor axis; the largest B cell is removed once."""
    m = cellpotts.Model.from_dict(SMALL, set=["potts.temperature=8"])
    start = m.cell_count
    divided = removed = 0
    for k in range(40):
        m.step(10)
        c = m.cells()
        for label, typ, volume, target, lam in zip(c["label"], c["type"], c["volume"], c["target_volume"], c["lambda_volume"]):
            if typ == "A":
                m.set_volume(int(label), lam, target + 2.0)
                if volume > 40:
                    d = m.divide(int(label), "minor")
                    divided += d is not None
        if k == 20 and removed == 0:
            b = [(v, int(l)) for l, t, v in zip(c["label"], c["type"], c["volume"]) if t == "B"]
            m.remove(max(b)[1])
            removed = 1
        kept, counted = recounted_volumes(m)
        assert np.array_equal(kept, counted)  # the engine's volumes are the labels' after every callback
        kept, counted = recounted_surfaces(m)
        assert np.array_equal(kept, counted)  # and the surface term's kept surfaces (type A) too
    assert divided >= 5
    assert m.cell_count == start + divided - removed
    c = m.cells()
    # CompuCell3D's default after a division: the mother's target halved and copied to the daughter.
    assert np.all(c["target_volume"][np.array(c["type"]) == "A"] > 0)
    assert np.all(c["lambda_surface"][np.array(c["type"]) == "A"] == 0.5)  # daughters keep the surface constraint


def test_save_and_load_continue_identically(tmp_path):
    m = cellpotts.Model.from_dict(SMALL)
    m.step(15)
    d = m.divide(int(m.cells()["label"][0]), "random")
    assert d is not None
    m.save(str(tmp_path / "m.bin"))
    n = cellpotts.Model.load(str(tmp_path / "m.bin"))
    assert n.mcs == 15 and n.cell_count == m.cell_count
    m.step(30)
    n.step(30)
    assert np.array_equal(m.labels, n.labels)
    assert m.total_energy() == n.total_energy()
    with pytest.raises(cellpotts.IOError):
        cellpotts.Model.load(str(tmp_path / "missing.bin"))


def test_bad_input_is_refused_naming_the_key():
    bad = dict(SMALL, potts=dict(SMALL["potts"], temprature=3))
    with pytest.raises(cellpotts.ConfigError, match="unknown key 'potts.temprature'"):
        cellpotts.Model.from_dict(bad)
    with pytest.raises(cellpotts.ConfigError, match="potts.temperature"):
        cellpotts.Model.from_dict(SMALL, set=["potts.temperature=nan"])
    with pytest.raises(cellpotts.ConfigError, match="exactly one of"):
        cellpotts.Model()
    with pytest.raises(cellpotts.ConfigError, match="has no TOML form"):
        cellpotts.Model.from_dict(dict(SMALL, potts=dict(SMALL["potts"], seed=object())))
    m = cellpotts.Model.from_dict(SMALL)
    with pytest.raises(cellpotts.ConfigError, match="label 0 is no cell's"):
        m.divide(0)
    with pytest.raises(cellpotts.ConfigError, match="axis"):
        m.divide(int(m.cells()["label"][0]), "diagonal")
    with pytest.raises(ValueError, match="volume_constraint: lambda"):
        m.set_volume(int(m.cells()["label"][0]), float("nan"), 25)
    with pytest.raises(cellpotts.ConfigError, match="step: mcs = -1 is not allowed"):
        m.step(-1)
    # The paper's cell as a model file is Simulation's, not a tissue: refused by Model, run by Simulation.
    cell_file = os.path.join(ROOT, "examples", "models", "crawling_cell.toml")
    with pytest.raises(cellpotts.ConfigError, match="crawling_cell"):
        cellpotts.Model(path=cell_file)
    a = cellpotts.Simulation(config=cell_file, set=["lattice.lx=48", "lattice.ly=48", "cell.radius=10"], seed=2)
    b = cellpotts.Simulation(set=["lattice.lx=48", "lattice.ly=48", "cell.radius=10"], seed=2)
    a.step(30), b.step(30)
    assert np.array_equal(a.labels, b.labels)


def test_rules_in_the_file_are_the_python_steppable():
    """examples/models/growing_tissue.toml's growth and division rules, and the same steppable
    written in Python (CompuCell3D style) on the same model without rules: the same lattice."""
    path = os.path.join(ROOT, "examples", "models", "growing_tissue.toml")
    ruled = cellpotts.Model(path=path)
    plain = cellpotts.Model(toml=ruled.toml.split("[[rules]]")[0] + "[output]\nrecord_every = 100\n")
    rate = 0.05  # the file's growth rule (examples/models/growing_tissue.toml)
    assert 'kind = "growth"\ntypes = ["Dividing"]\nrate = 0.05\nevery = 10' in ruled.toml
    start = ruled.cell_count
    for _ in range(100):
        ruled.step(10)
        plain.step(10)
        c = plain.cells()  # growth: every Dividing cell's target + rate x 10 MCS
        for label, typ, lam, target in zip(c["label"], c["type"], c["lambda_volume"], c["target_volume"]):
            if typ == "Dividing":
                plain.set_volume(int(label), lam, max(0.0, target + rate * 10))
        c = plain.cells()  # division: the Dividing cells of 50 sites or more, in label order
        for label, typ, volume in zip(c["label"], c["type"], c["volume"]):
            if typ == "Dividing" and volume >= 50:
                plain.divide(int(label), "minor")
        assert np.array_equal(ruled.labels, plain.labels)
    assert ruled.cell_count > start + 3


def test_the_field_is_a_live_read_only_view():
    m = cellpotts.Model(path=os.path.join(ROOT, "examples", "models", "chemotaxis_2d.toml"))
    f = m.field
    assert f.shape == m.labels.shape == (60, 120) and not f.flags.writeable
    assert f.sum() == 0
    m.step(5)
    assert f.sum() > 0  # the view follows the solver
    sources = m.labels == m.labels[10, 3]  # the Source column at x = 2..5
    assert np.all(f[sources] > 0)
    assert cellpotts.Model.from_dict(SMALL).field is None


def test_uptake_by_type_from_a_dict_and_per_cell_through_set_field():
    # CompuCell3D's <Uptake>: a Source site that secretes 1 and takes up min(1, 1 x F) holds
    # exactly 1 from the first MCS (no diffusion); a type that only takes up, on a field
    # set by hand, loses min(max, relative x F) per MCS.
    d = cellpotts.Model(path=os.path.join(ROOT, "examples", "models", "chemotaxis_2d.toml")).to_dict()
    d["field"].update(diffusion=0.0, decay=0.0,
                      uptake=[{"type": "Source", "max": 1.0, "relative": 1.0}, {"type": "Mobile", "max": 0.3, "relative": 0.5}])
    m = cellpotts.Model.from_dict(d)
    m.step(3)
    c = m.cells()
    source = np.isin(m.labels, c["label"][np.array(c["type"]) == "Source"])
    assert source.sum() == 200
    assert np.all(m.field[source] == 1.0) and np.all(m.field[~source] == 0.0)
    mobile = np.isin(m.labels, c["label"][np.array(c["type"]) == "Mobile"])
    f = m.field.copy()
    f[mobile] = 2.0  # CompuCell3D's per-cell uptakeInsideCell: edit the cell's sites, commit
    m.set_field(f)
    m.step(1)
    moved = mobile & np.isin(m.labels, c["label"][np.array(c["type"]) == "Mobile"])
    assert np.allclose(m.field[moved], 2.0 - 0.3)
    d["field"]["uptake"][1]["relative"] = 1.5
    with pytest.raises(cellpotts.ConfigError, match=r"field.uptake\[1\].relative"):
        cellpotts.Model.from_dict(d)


def test_several_fields_by_name():
    # [[fields]]: m.fields by name, set_field and set_chemotaxis name the field; m.field and an
    # unnamed call are refused when there are several (never a silent first field).
    d = cellpotts.Model(path=os.path.join(ROOT, "examples", "models", "chemotaxis_2d.toml")).to_dict()
    repellent = dict(d["field"], name="repellent", diffusion=0.1, secretion=[{"type": "Mobile", "rate": 0.2}],
                     chemotaxis=[{"type": "Mobile", "lambda": -30.0}], uptake=[])
    d["fields"] = [d.pop("field"), repellent]
    m = cellpotts.Model.from_dict(d)
    assert sorted(m.fields) == ["attractant", "repellent"]
    m.step(5)
    mobile_sites = np.isin(m.labels, m.cells()["label"][np.array(m.cells()["type"]) == "Mobile"])
    assert m.fields["repellent"][mobile_sites].min() > 0  # the Mobile cells secrete it
    with pytest.raises(cellpotts.ConfigError, match="several fields"):
        m.field
    f = m.fields["repellent"].copy()
    f[:] = 1.0
    m.set_field(f, field="repellent")
    assert np.all(m.fields["repellent"] == 1.0) and not np.all(m.fields["attractant"] == 1.0)
    with pytest.raises(cellpotts.ConfigError, match="several fields"):
        m.set_field(f)
    with pytest.raises(cellpotts.ConfigError, match="no field called"):
        m.set_field(f, field="nothing")
    label = int(m.cells()["label"][np.array(m.cells()["type"]) == "Mobile"][0])
    m.set_chemotaxis(label, 70.0, field="repellent")
    c = m.cells()
    row = list(c["label"]).index(label)
    assert np.isnan(c["chemotaxis_lambda"][row]) and c["chemotaxis_lambda.repellent"][row] == 70.0


def test_set_field_is_a_validated_commit():
    m = cellpotts.Model(path=os.path.join(ROOT, "examples", "models", "chemotaxis_2d.toml"))
    m.step(5)
    f = m.field.copy()
    f[:] = np.arange(f.size, dtype=float).reshape(f.shape) / f.size
    m.set_field(f)
    assert np.array_equal(m.field, f)
    # A wrong shape, a negative or a NaN value: refused whole, the field unchanged.
    bad_nan = f.copy()
    bad_nan[7, 9] = np.nan
    for bad in (f[:-1], -f - 1, bad_nan):
        with pytest.raises(ValueError):
            m.set_field(bad)
    assert np.array_equal(m.field, f)
    # The edited field drives the model: a copy made after the edit steps identically.
    twin = cellpotts.Model(path=os.path.join(ROOT, "examples", "models", "chemotaxis_2d.toml"))
    twin.step(5)
    twin.set_field(f)
    m.step(20), twin.step(20)
    assert np.array_equal(m.labels, twin.labels) and np.array_equal(m.field, twin.field)
    with pytest.raises(ValueError, match="no field"):
        cellpotts.Model.from_dict(SMALL).set_field(f)


def test_set_type_neighbours_and_run_with_steppables():
    m = cellpotts.Model.from_dict(SMALL)
    c = m.cells()
    b = int(c["label"][list(c["type"]).index("B")])
    m.set_type(b, "A")  # takes A's defaults: the surface constraint and connectivity
    c = m.cells()
    i = list(c["label"]).index(b)
    assert c["type"][i] == "A" and c["lambda_surface"][i] == 0.5
    with pytest.raises(ValueError, match="no type called"):
        m.set_type(b, "C")
    # Neighbours and shared areas: symmetric, and each cell's areas sum to its face bonds with others.
    nb = m.neighbours()
    assert set(nb) == set(int(x) for x in m.cells()["label"])
    labels = m.labels.astype(np.int64)
    for cell, row in nb.items():
        for other, area in row:
            if other != 0:
                assert (cell, area) in nb[other]
        mine = labels == cell
        bonds = 0
        for axis in (0, 1):
            a, bb = np.swapaxes(labels, 0, axis), np.swapaxes(mine, 0, axis)
            bonds += np.sum(bb[:-1] & (a[1:] != cell)) + np.sum(bb[1:] & (a[:-1] != cell))
        assert sum(area for _, area in row) == bonds
    # run() calls each steppable at multiples of its frequency, in order.
    calls = []
    m.run(30, (10, lambda mm: calls.append(("a", mm.mcs))), (15, lambda mm: calls.append(("b", mm.mcs))))
    assert m.mcs == 30
    assert calls == [("a", 10), ("b", 15), ("a", 20), ("a", 30), ("b", 30)]
    with pytest.raises(cellpotts.ConfigError, match="every = 0"):
        m.run(10, (0, print))


def test_render_is_the_png_frames_picture():
    m = cellpotts.Model(path=CELLSORT_2D)
    img = m.render(scale=1, borders=False, legend=False)
    assert img.shape == (100, 100, 3) and img.dtype == np.uint8
    assert np.all(img[0, 0] == 255)  # medium is white
    labels = m.labels
    # Row 0 of the picture is the largest y; cells are coloured by type, not white.
    assert np.all((img[::-1].sum(axis=2) < 765) == (labels != 0))
    with pytest.raises(cellpotts.ConfigError, match="view"):
        m.render(view="side")


def test_new_cell_and_set_labels_paint_cells_keeping_every_invariant():
    # CompuCell3D's cell = self.new_cell(A); cell_field[x0:x1, y0:y1, 0] = cell: a validated
    # commit of the whole label array; the new cell has its type's defaults and the engine's
    # volumes and surfaces follow (recounted in numpy).
    m = cellpotts.Model.from_dict(SMALL)
    m.step(10)
    lab = m.labels.copy()
    new = m.new_cell("A")
    lab[2:7, 2:7] = new           # a 5 x 5 square in the medium corner
    lab[lab == lab[12, 12]] = 0   # and one cell painted over with medium
    gone = int(m.labels[12, 12])
    m.set_labels(lab)
    assert np.array_equal(m.labels, lab)
    c = m.cells()
    row = list(c["label"]).index(new)
    assert c["type"][row] == "A" and c["volume"][row] == 25
    assert c["target_volume"][row] == 25 and c["lambda_surface"][row] == 0.5
    assert gone not in list(c["label"])
    for check in (recounted_volumes, recounted_surfaces):
        kept, counted = check(m)
        assert np.array_equal(kept, counted)
    # The same paint on a twin gives the same run.
    twin = cellpotts.Model.from_dict(SMALL)
    twin.step(10)
    assert twin.new_cell("A") == new
    twin.set_labels(lab)
    m.step(30), twin.step(30)
    assert np.array_equal(m.labels, twin.labels)
    for check in (recounted_volumes, recounted_surfaces):
        kept, counted = check(m)
        assert np.array_equal(kept, counted)
    # Refused whole, the lattice unchanged: a wrong shape, floats, a label that is no label.
    before = m.labels.copy()
    bad_label = before.astype(np.int64)
    bad_label[0, 0] = 9999
    for bad, message in ((before[:-1], "shape"), (before.astype(float), "integers"), (bad_label, "no label")):
        with pytest.raises(cellpotts.ConfigError, match=message):
            m.set_labels(bad)
    assert np.array_equal(m.labels, before)
    with pytest.raises(cellpotts.ConfigError, match="no cell type"):
        m.new_cell("Medium")


def test_the_driver_s_triggers_every_at_after_and_stop_when():
    # The C++ driver's triggers (run::every, at, after, stop_when) from Python: each steppable is
    # called exactly at the MCS its trigger names, and the lattice is that of plain steps.
    m = cellpotts.Model.from_dict(SMALL)
    calls = {"at": [], "after": [], "every": []}
    end = m.run(30, (cellpotts.at(5, 12, 99), lambda m: calls["at"].append(m.mcs)),
                (cellpotts.after(25), lambda m: calls["after"].append(m.mcs)),
                (3, lambda m: calls["every"].append(m.mcs)))
    assert end == 30
    assert calls == {"at": [5, 12], "after": [26, 27, 28, 29, 30], "every": list(range(3, 31, 3))}
    plain = cellpotts.Model.from_dict(SMALL)
    plain.step(30)
    assert np.array_equal(plain.labels, m.labels)
    stopped = cellpotts.Model.from_dict(SMALL)
    assert stopped.run(100, cellpotts.stop_when(lambda m: m.mcs >= 17)) == 17
    for bad in (lambda: cellpotts.at(0), lambda: cellpotts.after(-1), lambda: cellpotts.every(0),
                lambda: m.run(5, ("often", print)), lambda: m.run(5, (2,)), lambda: cellpotts.stop_when(3)):
        with pytest.raises(cellpotts.ConfigError):
            bad()


def test_a_steppable_stops_the_run():
    m = cellpotts.Model(path=os.path.join(ROOT, "examples", "models", "growing_tissue.toml"))
    start = m.cell_count
    calls = []

    def enough(model):
        return cellpotts.Model.STOP if model.cell_count >= start + 5 else None

    reached = m.run(2000, (10, enough), (10, lambda model: calls.append(model.mcs)))
    assert reached == m.mcs < 2000 and reached % 10 == 0 and m.cell_count >= start + 5
    assert calls[-1] == reached - 10  # the later steppable of the stopping MCS was not called


def test_a_cell_s_own_chemotaxis_steers_it_and_is_saved(tmp_path):
    path = os.path.join(ROOT, "examples", "models", "chemotaxis_2d.toml")
    m, plain = cellpotts.Model(path=path), cellpotts.Model(path=path)
    m.step(500), plain.step(500)  # the attractant reaches the cells
    c = m.cells()
    assert np.all(np.isnan(c["chemotaxis_lambda"]))
    movers = [int(l) for l, t in zip(c["label"], c["type"]) if t != "Source"]
    x0 = dict(zip(c["label"], c["centre"][:, 0]))
    # Half the cells chemotax ten times as strongly (CompuCell3D's cd.setLambda in a steppable).
    for label in movers[::2]:
        m.set_chemotaxis(label, 500.0)
    own = dict(zip(m.cells()["label"], m.cells()["chemotaxis_lambda"]))
    assert own[movers[0]] == 500.0 and np.isnan(own[movers[1]])
    m.step(100)
    m.save(str(tmp_path / "m.bin"))
    back = cellpotts.Model.load(str(tmp_path / "m.bin"))
    m.step(200), back.step(200), plain.step(300)
    assert np.array_equal(m.labels, back.labels)  # the own lambdas are in the checkpoint
    # The strongly chemotaxing cells moved towards the sources (x falls) several times further.
    x = lambda model: dict(zip(model.cells()["label"], model.cells()["centre"][:, 0]))  # noqa: E731
    strong = np.mean([x0[l] - x(m)[l] for l in movers[::2]])
    assert strong > 3 * np.mean([x0[l] - x(plain)[l] for l in movers[::2]]) and strong > 3
    with pytest.raises(ValueError):
        m.set_chemotaxis(movers[0], float("inf"))
    m.set_chemotaxis(movers[0], float("nan"))
    assert np.isnan(dict(zip(m.cells()["label"], m.cells()["chemotaxis_lambda"]))[movers[0]])


def test_the_side_by_side_snippets_of_docs_python_md_run():
    # docs/python.md's CompuCell3D side by side, as written there: growth and division, then
    # per-cell secretion and chemotaxis.
    m = cellpotts.Model(path=CELLSORT_2D)

    def grow(m):
        c = m.cells()
        for label, typ, lam, target in zip(c["label"], c["type"], c["lambda_volume"], c["target_volume"]):
            if typ == "Condensing":
                m.set_volume(int(label), lam, target + 1)

    def divide(m):
        c = m.cells()
        for label in c["label"][c["volume"] > 50]:
            m.divide(int(label), "random")

    start = m.cell_count
    m.run(100, (1, grow), (10, divide))
    assert m.cell_count > start
    m = cellpotts.Model(path=os.path.join(ROOT, "examples", "models", "chemotaxis_2d.toml"))
    plain = cellpotts.Model(path=os.path.join(ROOT, "examples", "models", "chemotaxis_2d.toml"))

    def secrete_and_steer(m):
        c = m.cells()
        types = np.array(c["type"])
        f = m.field.copy()
        f[np.isin(m.labels, c["label"][types == "Source"])] += 0.5
        m.set_field(f)
        for label, volume in zip(c["label"][types == "Mobile"], c["volume"][types == "Mobile"]):
            m.set_chemotaxis(int(label), 100.0 if volume > 30 else 0.0)

    m.run(20, (1, secrete_and_steer))
    plain.step(20)
    assert m.field.sum() > plain.field.sum() * 1.4  # 1.5 per Source site per MCS instead of 1
    assert set(m.cells()["chemotaxis_lambda"][np.array(m.cells()["type"]) == "Mobile"]) <= {0.0, 100.0}


def test_the_parallel_sweep_from_python_is_the_cli_s_and_ignores_the_threads(tmp_path):
    """potts.subdomains / potts.threads as in a model file (and Model.threads between steps): the
    output depends on the subdomains only; `cellpotts run --threads 2` gives the same lattice."""
    one = cellpotts.Model(path=CELLSORT_2D, set=["potts.subdomains=2", "potts.threads=1"])
    two = cellpotts.Model(path=CELLSORT_2D, set=["potts.threads=2"])
    assert one.sweep_layout == two.sweep_layout == "1 x 2 subdomains, 2 colours"
    assert cellpotts.Model(path=CELLSORT_2D).sweep_layout == ""
    one.step(40), two.step(40)
    two.threads = 1
    one.step(40), two.step(40)
    assert two.threads == 1
    assert np.array_equal(one.labels, two.labels)
    cli = os.environ.get("CELLPOTTS_CLI")
    if not cli:
        pytest.fail("CELLPOTTS_CLI is not set (run through ctest)")
    subprocess.run([cli, "--log-level", "warn", "run", CELLSORT_2D, "--out", str(tmp_path / "run"), "--steps", "80",
                    "--threads", "2", "--set", "output.frame_every=0"], check=True)
    with open(tmp_path / "run" / "cells.csv") as f:
        rows = [r for r in csv.DictReader(f) if r["mcs"] == "80"]
    assert [int(r["volume"]) for r in rows] == one.cells()["volume"].tolist()
    with pytest.raises(cellpotts.ConfigError, match="threads"):
        one.threads = 0
    with pytest.raises(cellpotts.ConfigError, match="subdomains"):
        cellpotts.Model(path=CELLSORT_2D, set=["potts.subdomains=1000"])


def test_a_tissue_of_more_than_65534_cells_has_32_bit_labels_and_the_same_run():
    """potts.label_bits: automatic (32 bits when the initialisers place more cells than 16 bits
    hold), or given; the run does not depend on it; Model.labels is then a uint32 view."""
    many = {**SMALL, "potts": {**SMALL["potts"], "dimensions": [600, 600], "steps": 10},
            "initializers": [{"kind": "uniform", "box_min": [0, 0], "box_max": [600, 600], "width": 2, "types": ["A", "B"]}]}
    m = cellpotts.Model.from_dict(many)
    assert m.cell_count == 90000
    assert m.labels.dtype == np.uint32 and int(m.labels.max()) > 65535
    assert "label_bits = 32" in m.toml
    m.step(2)
    volumes, recounted = recounted_volumes(m)
    assert np.array_equal(volumes, recounted)
    narrow = cellpotts.Model.from_dict(SMALL)
    wide = cellpotts.Model.from_dict({**SMALL, "potts": {**SMALL["potts"], "label_bits": 32}})
    assert narrow.labels.dtype == np.uint16 and wide.labels.dtype == np.uint32
    narrow.step(40), wide.step(40)
    assert np.array_equal(narrow.labels.astype(np.int64), wide.labels.astype(np.int64))
    assert narrow.total_energy() == wide.total_energy()
    with pytest.raises(cellpotts.ConfigError, match="potts.label_bits"):
        cellpotts.Model.from_dict({**many, "potts": {**many["potts"], "label_bits": 16}})
    with pytest.raises(cellpotts.ConfigError, match="potts.label_bits"):
        cellpotts.Model.from_dict({**SMALL, "potts": {**SMALL["potts"], "label_bits": 8}})
