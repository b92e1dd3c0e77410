"""The forward channel search (issue 28) against the exhaustive one of Alg. 1."""

import numpy as np
import pandas as pd
import pytest

from skshapelet import WeakShapeletEventDetector
from skshapelet.learn._channels import ForwardState, subset_gains

from ._synthetic import make_toy_events

CHANNEL_OF = {"bump": "fx", "step": "fz", "wave": "ty"}


def _with_walks(X, n_walks, seed=1):
    rng = np.random.default_rng(seed)
    return [pd.concat([x, pd.DataFrame(
        {f"n{j}": np.cumsum(rng.normal(0.0, 0.05, len(x))) for j in range(n_walks)},
        index=x.index)], axis=1) for x in X]


@pytest.fixture(scope="module")
def toy():
    X, y = make_toy_events(40, seed=0)
    return X, [{lab for lab, _ in ev} for ev in y], y


@pytest.mark.parametrize("threshold, screen", [("kde", {}), (0.2, {}),
                                               ("kde", {"screen_size": 16})])
def test_forward_and_exhaustive_find_the_same_shapelets(toy, threshold, screen):
    X, sets, _ = toy
    fits = {mode: WeakShapeletEventDetector(threshold=threshold, random_state=0,
                                            channel_search=mode, **screen
                                            ).fit(X, sets)
            for mode in ("forward", "exhaustive")}
    fw, ex = fits["forward"].shapelets_, fits["exhaustive"].shapelets_
    assert sorted(fw) == sorted(ex) == sorted(CHANNEL_OF)
    for lab, channel in CHANNEL_OF.items():
        assert channel in fw[lab].channels
        # the same candidate group and the same gain
        assert fw[lab].channels == ex[lab].channels
        assert len(fw[lab].values) == len(ex[lab].values)
        assert fw[lab].info_gain == pytest.approx(ex[lab].info_gain)
    # fewer subsets scored, fewer centres clustered
    assert (fits["forward"].n_candidates_["clusters"]
            <= fits["exhaustive"].n_candidates_["clusters"])


def test_noise_channels_do_not_enter_the_shapelets(toy):
    X, sets, y = toy
    Xn = _with_walks(X, 6)
    det = WeakShapeletEventDetector(random_state=0).fit(Xn, sets)
    assert det.channel_search_ == "forward"  # "auto" with 12 channels
    for lab, s in det.shapelets_.items():
        assert not [c for c in s.channels if c.startswith("n")], (lab, s.channels)
        assert CHANNEL_OF[lab] in s.channels
    clean = WeakShapeletEventDetector(random_state=0).fit(X, sets)
    assert clean.channel_search_ == "exhaustive"  # "auto" with 6 channels
    assert det.score(Xn, y) >= clean.score(X, y) - 0.05


def test_forward_state_adds_a_channel_only_when_it_adds_gain():
    state = ForwardState(1, max_dims=3, beam_width=2, top_channels=3)
    state.update([(0,), (1,), (2,)], np.array([[0.5, 0.2, 0.1]]))
    assert state.proposals() == [(0, 1), (0, 2), (1, 2)]
    # (0, 1) ties with channel 0 alone: not admitted, not extended; (1, 2)
    # beats its parent (1,) but not channel 0: extended, not admitted
    state.update([(0, 1), (0, 2), (1, 2)], np.array([[0.5, 0.45, 0.3]]))
    assert state.admitted(0) == [(0,), (1,), (2,)]
    assert state.proposals() == [(0, 1, 2)]
    state.update([(0, 1, 2)], np.array([[0.7]]))
    assert state.admitted(0) == [(0,), (1,), (2,), (0, 1, 2)]
    assert state.proposals() == []  # max_dims reached


def test_forward_state_without_gain_proposes_nothing():
    state = ForwardState(2, max_dims=3)
    state.update([(0,), (1,)], np.array([[0.0, 0.0], [-np.inf, 0.3]]))
    assert state.proposals() == []  # label 0: no gain; label 1: one channel
    assert subset_gains(np.zeros((1, 0)), np.zeros((1, 0), bool),
                        np.empty(0, np.intp), 2).tolist() == [[-np.inf, -np.inf]]


def test_channel_search_is_validated(toy):
    X, sets, _ = toy
    with pytest.raises(ValueError, match="channel_search"):
        WeakShapeletEventDetector(channel_search="greedy").fit(X, sets)


def test_gain_standard_error_matches_gains_and_admission_margin():
    from skshapelet.learn._channels import (
        beats,
        gain_standard_error,
        split_standard_errors,
    )
    from skshapelet.learn._thresholds import gain_table

    gain, se = split_standard_errors(30, 120)
    ok = np.isfinite(gain)
    np.testing.assert_allclose(gain[ok], gain_table(30, 120)[ok], atol=1e-9)
    # the delta method against the spread of the empirical gain of resampled splits
    rng = np.random.default_rng(0)
    p = np.array([0.15, 0.1, 0.1, 0.65])  # left+, left-, right+, right-
    draws = rng.multinomial(120, p, size=300)
    a, b, k = draws[:, 0], draws[:, 0] + draws[:, 1], draws[:, 0] + draws[:, 2]
    g = np.array([split_standard_errors(int(ki), 120)[0][ai, bi]
                  for ai, bi, ki in zip(a, b, k)])
    expected = gain_standard_error(np.array([gain[18, 30]]), 30, 120)[0]
    assert 0.5 * expected < g.std() < 2 * expected
    # admission: above the parent by less than the child's error is refused
    child = gain[18, 30]
    child_se = gain_standard_error(np.array([child]), 30, 120)[0]
    assert child_se > 0
    assert not beats(child, child - 0.5 * child_se, child_se)
    assert beats(child, child - 3 * child_se, child_se)


def test_forward_state_margin_refuses_a_chance_gain():
    from skshapelet.learn._channels import ForwardState

    singles = [(0,), (1,), (2,)]
    first = np.array([[0.30, 0.20, 0.10]])
    for errors, expected in [(np.array([[0.0, 0.0]]), [(0, 1), (0, 2)]),
                             (np.array([[0.05, 0.05]]), [(0, 1)])]:
        state = ForwardState(1, max_dims=2, beam_width=1, top_channels=3)
        state.update(singles, first, np.zeros((1, 3)))
        assert state.proposals() == [(0, 1), (0, 2)]
        # (0, 1) far above its parent (0,); (0, 2) above it by less than its error
        state.update([(0, 1), (0, 2)], np.array([[0.60, 0.33]]), errors)
        assert [s for s in state.admitted(0) if len(s) == 2] == expected
