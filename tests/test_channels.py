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


def test_chance_gain_is_the_null_quantile_and_the_admission_margin():
    from skshapelet.learn._channels import beats, chance_gain
    from skshapelet.learn._thresholds import information_gain

    # splits independent of the label: 95 % of their gains stay below the margin
    rng = np.random.default_rng(0)
    n = 400
    gains = np.array([float(information_gain(rng.random(n), rng.random(n) < 0.3,
                                             0.5)) for _ in range(2000)])
    margin = chance_gain(n)
    assert 0.93 < np.mean(gains < margin) < 0.97
    assert chance_gain(2 * n) == pytest.approx(margin / 2)
    # a child above its parent by less than the margin is refused, far above admitted
    assert not beats(0.40 + 0.5 * margin, 0.40, margin)
    assert beats(0.40 + 3 * margin, 0.40, margin)


def test_forward_state_margin_refuses_a_chance_gain():
    from skshapelet.learn._channels import ForwardState

    singles = [(0,), (1,), (2,)]
    first = np.array([[0.30, 0.20, 0.10]])
    for margin, expected in [(0.0, [(0, 1), (0, 2)]), (0.05, [(0, 1)])]:
        state = ForwardState(1, max_dims=2, beam_width=1, top_channels=3,
                             margin=margin)
        state.update(singles, first)
        assert state.proposals() == [(0, 1), (0, 2)]
        # (0, 1) far above its parent (0,); (0, 2) above it by less than the margin
        state.update([(0, 1), (0, 2)], np.array([[0.60, 0.33]]))
        assert [s for s in state.admitted(0) if len(s) == 2] == expected


def test_forward_state_users_are_the_labels_that_proposed_a_subset():
    state = ForwardState(2, max_dims=2, beam_width=1, top_channels=2)
    state.update([(0,), (1,), (2,)], np.array([[0.5, 0.2, 0.0], [0.0, 0.1, 0.4]]))
    proposals = state.proposals()
    assert proposals == [(0, 1), (1, 2)]
    users = state.users(proposals)
    assert users[(0, 1)].tolist() == [True, False]
    assert users[(1, 2)].tolist() == [False, True]


def test_later_stages_serve_only_the_labels_that_proposed_them(monkeypatch):
    """After stage 1, a subset's candidates come from the episodes of the labels
    that proposed it, and only those labels rank and may choose its centres."""
    from skshapelet.datasets import make_wiping_episodes
    from skshapelet.learn import _search

    X, y = make_wiping_episodes(60, raw=False, random_state=0)
    sets = [{lab for lab, _ in ev} for ev in y]
    Xn = _with_walks(X, 6)
    seen = []
    candidate_groups, score_groups = _search._candidate_groups, _search._score_groups

    def record_candidates(*args, **kwargs):
        groups = candidate_groups(*args, **kwargs)
        seen.append({"uses": kwargs.get("uses", args[7] if len(args) > 7 else None),
                     "membership": args[1],
                     "sources": [set(c.episodes.tolist()) for c in groups],
                     "channels": [c.channels for c in groups]})
        return groups

    def record_scores(episodes, groups, membership, settings, sample, rs, uses=None):
        scores = score_groups(episodes, groups, membership, settings, sample, rs,
                              uses)
        seen[-1]["possible"] = scores.possible.copy()
        seen[-1]["kept_channels"] = [c.channels for c in groups
                                     for _ in range(len(c.values))]
        return scores

    monkeypatch.setattr(_search, "_candidate_groups", record_candidates)
    monkeypatch.setattr(_search, "_score_groups", record_scores)
    WeakShapeletEventDetector(random_state=0, channel_search="forward").fit(Xn, sets)
    assert seen[0]["uses"] is None and len(seen) >= 2
    for stage in seen[1:]:
        uses, membership = stage["uses"], stage["membership"]
        for channels, sources in zip(stage["channels"], stage["sources"]):
            holds = membership[uses[channels]].any(axis=0)
            assert all(holds[e] for e in sources), channels
        for j in range(membership.shape[0]):
            mine = np.array([uses[c][j] for c in stage["kept_channels"]], bool)
            assert not stage["possible"][j, ~mine].any()
