"""The Python example runs end to end on a TrackMate file (the T-cell tracks written in
TrackMate's XML by tests/support/write_trackmate.py) and agrees with the module."""
import os
import subprocess
import sys

import cellpotts

HERE = os.path.dirname(__file__)
DATA = os.environ.get("CELLPOTTS_TEST_DATA", os.path.join(HERE, "..", "data"))


def test_trackmate_example(tmp_path):
    xml, spots = tmp_path / "tcells.xml", tmp_path / "spots.csv"
    subprocess.run([sys.executable, os.path.join(HERE, "..", "support", "write_trackmate.py"),
                    os.path.join(DATA, "tracks", "TCells.csv"), str(xml), str(spots), "24"], check=True)
    out = subprocess.run([sys.executable, os.path.join(HERE, "..", "..", "examples", "python", "trackmate_fit.py"),
                          str(xml), str(tmp_path / "out"), "--time-scale", str(1 / 60), "--time-unit", "min", "--bootstrap", "50",
                          "--min-points", "20"],
                         check=True, capture_output=True, text=True).stdout
    png = tmp_path / "out" / "trackmate_fit.png"
    assert png.stat().st_size > 10000 and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "199 tracks -> 199 linear segments" in out
    csv_fit = cellpotts.analyze(cellpotts.read_tracks_csv(os.path.join(DATA, "tracks", "TCells.csv"), time_scale=1 / 60),
                                bootstrap=0)["modified"]
    assert f"S = {csv_fit.S:.4g}" in out  # the XML, rescaled, gives the CSV's fit
    assert "micron^2/min" in out
    assert "per-cell fits: 0 clean" not in out


def test_growing_tissue_example(tmp_path):
    """examples/python/growing_tissue.py: a model from a dict with a field, a Python steppable that
    grows and divides, frames rendered into a matplotlib figure."""
    out = subprocess.run([sys.executable, os.path.join(HERE, "..", "..", "examples", "python", "growing_tissue.py"),
                          str(tmp_path), "--mcs", "900"], check=True, capture_output=True, text=True).stdout
    png = tmp_path / "tissue.png"
    assert png.stat().st_size > 10000 and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    first, last = (int(x) for x in out.split(": ")[1].split(" cells")[0].split(" -> "))
    assert first == 25 and last > first
