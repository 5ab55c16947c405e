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
