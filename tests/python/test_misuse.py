"""Python misuses (issue 25's Python half): negative counts, seeds and lags are ConfigErrors that
name the function and the parameter, never a bare TypeError or a silent 'all lags'."""
import numpy as np
import pytest

import cellpotts


@pytest.fixture(scope="module")
def tracks():
    return cellpotts.generate_aou(D=1.0, P=2.0, S=0.2, points=200, tracks=4, seed=2)


@pytest.mark.parametrize("call, message", [
    (lambda t: cellpotts.msd(t, max_lag=-1), "msd: max_lag = -1 is not allowed: an integer >= 0 (0: every lag)"),
    (lambda t: cellpotts.analyze(t, bootstrap=-5), "analyze: bootstrap = -5 is not allowed"),
    (lambda t: cellpotts.analyze(t, seed=-1), "analyze: seed = -1 is not allowed"),
    (lambda t: cellpotts.analyze(t, max_lag=-2), "analyze: max_lag = -2 is not allowed"),
    (lambda t: cellpotts.per_cell_fits(t, min_points=-3), "per_cell_fits: min_points = -3 is not allowed"),
    (lambda t: cellpotts.permutation_test(np.ones(3), np.zeros(3), permutations=-1), "permutation_test: permutations = -1"),
    (lambda t: cellpotts.permutation_test(np.ones(3), np.zeros(3), seed=-7), "permutation_test: seed = -7"),
    (lambda t: cellpotts.Simulation(seed=-1), "Simulation: seed = -1 is not allowed"),
    (lambda t: cellpotts.Simulation(set=["lattice.lx=40", "lattice.ly=40"], preset="R10-phi0.10-lambda200").step(-2),
     "step: mcs = -2 is not allowed"),
])
def test_negative_counts_are_config_errors(tracks, call, message):
    with pytest.raises(cellpotts.ConfigError) as e:
        call(tracks)
    assert message in str(e.value)
    assert isinstance(e.value, ValueError)


def test_valid_counts_still_work(tracks):
    assert len(cellpotts.msd(tracks, max_lag=5)["lag"]) == 5
    assert len(cellpotts.msd(tracks, max_lag=0)["lag"]) > 5


def test_a_small_radius_in_range_builds():
    """cell.radius's range is [3, 100]: R = 5 used to be refused (the derived Lz = floor(2.1 R) = 10
    is below the ball's height 2 floor(R) + 1 = 11); the derived height is now at least that."""
    s = cellpotts.Simulation(set=["cell.radius=5"])
    assert s.labels.shape[0] == 11
    s.step(5)
    assert s.record()["cell"]["volume"] > 0


@pytest.mark.parametrize("call, names", [
    (lambda t: cellpotts.msd("tracks"), "msd"),
    (lambda t: cellpotts.msd(t, max_lag=2.5), "msd"),
    (lambda t: cellpotts.analyze(t, bootstrap="many"), "analyze"),
    (lambda t: cellpotts.Model(path=3), "Model: path = 3"),
    (lambda t: cellpotts.Model(toml=b"[model]"), "Model: toml"),
    (lambda t: cellpotts.Model.load(3), "Model.load"),
    (lambda t: cellpotts.Simulation(seed="x"), "Simulation"),
    (lambda t: cellpotts.Simulation(preset=3), "Simulation: preset = 3"),
    (lambda t: cellpotts.Simulation(config=3.0), "Simulation: config = 3.0"),
    (lambda t: cellpotts.Model.from_dict(SMALL_MODEL).step(1.5), "Model.step"),
    (lambda t: cellpotts.Model.from_dict(SMALL_MODEL).set_volume(2, "a", 3), "Model.set_volume"),
    (lambda t: cellpotts.Model.from_dict(SMALL_MODEL).divide("2"), "Model.divide"),
])
def test_a_value_of_the_wrong_type_is_a_config_error_naming_the_function(tracks, call, names):
    # Never pybind11's own TypeError ("incompatible function arguments"): the library's error,
    # with the function, what it takes and what it was given.
    with pytest.raises(cellpotts.ConfigError) as e:
        call(tracks)
    assert names in str(e.value)
    assert "incompatible function arguments" not in str(e.value)


SMALL_MODEL = {
    "model": {"name": "small"},
    "potts": {"dimensions": [30, 30], "temperature": 10, "copy_order": 2},
    "cell_types": [{"name": "A", "volume": {"target": 16, "lambda": 2}}],
    "contact": {"order": 2, "energies": [["Medium", "A", 12], ["A", "A", 4]]},
    "initializers": [{"kind": "uniform", "box_min": [8, 8], "box_max": [20, 20], "width": 4, "types": ["A"]}],
}
