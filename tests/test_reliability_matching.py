"""match_events(matching="optimal") on long dense runs (issue 26): a sparse
assignment problem instead of the quadratic dynamic program, the same optimum."""

import numpy as np
import pytest

from skshapelet.metrics import _matching, match_events

from ._naive_matching import lsa_optimal, naive_optimal
from .test_metrics import _assert_same_optimal, _fast, _random_events


@pytest.fixture
def assignment_everywhere(monkeypatch):
    """Every component with several events of both kinds: the assignment."""
    monkeypatch.setattr(_matching, "_DP_MAX_CELLS", 0)


@pytest.mark.parametrize("grid", [True, False])
@pytest.mark.parametrize("dt_max", [0.5, 2.0])
def test_assignment_equals_the_exhaustive_optimum(assignment_everywhere, grid,
                                                  dt_max):
    rng = np.random.default_rng(26 + grid)
    y_true, y_pred = _random_events(rng, 400, 5, ["A", "B"], grid)
    _assert_same_optimal(_fast(y_true, y_pred, dt_max, "optimal"),
                         naive_optimal(y_true, y_pred, dt_max))


@pytest.mark.parametrize("seed", range(4))
def test_long_dense_run_matches_the_assignment_reference(seed):
    """One component of 2 x 1500 events: the reference is scipy's dense LSA."""
    rng = np.random.default_rng(seed)
    t = np.arange(1500) * 0.5
    p = t + rng.uniform(-0.9, 0.9, t.size)
    p = p[rng.random(t.size) > 0.1]
    y_true = [[("A", float(x)) for x in t]]
    y_pred = [[("A", float(x)) for x in p]]
    fast = _fast(y_true, y_pred, 1.0, "optimal")
    _assert_same_optimal(fast, lsa_optimal(y_true, y_pred, 1.0))
    greedy = _fast(y_true, y_pred, 1.0, "greedy")
    assert fast["A"]["tp"] >= greedy["A"]["tp"]


def test_six_thousand_events_every_half_second():
    t = np.arange(6000) * 0.5
    y_true = [[("A", float(x)) for x in t]]
    y_pred = [[("A", float(x + 0.3)) for x in t]]
    row = match_events(y_true, y_pred, matching="optimal").iloc[0]
    assert (row.tp, row.fp, row.fn) == (6000, 0, 0)
    np.testing.assert_allclose(row.dts, 0.3)


def test_assignment_with_no_valid_pair_and_exact_bounds(assignment_everywhere):
    # |dt| == dt_max is not a match, one ulp below is; decided exactly
    below = float(np.nextafter(1.0, 0.0))
    y_true = [[("A", 0.0), ("A", 0.5), ("A", 1.0)], [("A", 0.0), ("A", 0.1)]]
    y_pred = [[("A", 2.0), ("A", 2.5), ("A", 1.5)],
              [("A", below), ("A", 1.1), ("A", -below)]]
    fast = _fast(y_true, y_pred, 1.0, "optimal")
    _assert_same_optimal(fast, naive_optimal(y_true, y_pred, 1.0))
    assert fast["A"]["tp"] == 3
