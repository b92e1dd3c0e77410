"""Which episodes to time, and timed labels back in (issue 29 part 2)."""

import warnings

import numpy as np
import pandas as pd
import pytest

from skshapelet import WeakShapeletEventDetector
from skshapelet import io as skio
from skshapelet.cli._main import EXIT_INPUT, EXIT_OK
from skshapelet.datasets import make_contact_episodes
from skshapelet.learn._suggest import (
    MAX_DISAGREEMENTS,
    STRATEGIES,
    farthest_points,
    match_features,
    medoid_points,
    pick_episodes,
)

from ._synthetic import make_toy_events
from .test_cli import run_cli


def weak(y):
    return [{label for label, _ in ev} for ev in y]


@pytest.fixture(scope="module")
def confound():
    # an impact always followed 2-3 s later by an unlabelled push: the
    # alternative shapelet and the chosen one disagree
    X, y = make_contact_episodes(60, kinds=("confound",), p_event=0.5,
                                 random_state=0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        det = WeakShapeletEventDetector(max_dims=2, random_state=0).fit(
            X[:40], weak(y[:40]))
    return X[:40], y[:40], det


def test_farthest_points_cover_the_spread():
    f = np.array([[0.0, 0.0], [0.1, 0.0], [5.0, 0.0], [0.0, 5.0], [0.05, 0.05]])
    first, *rest = farthest_points(f, 3)
    assert first in (0, 4)  # the medoid: among the cluster of three
    assert set(rest) == {2, 3}
    assert farthest_points(f, 10, start=[2]) == [3, 0, 1, 4]
    assert farthest_points(f, 0) == [] and farthest_points(np.empty((0, 2)), 3) == []


def test_medoids_pick_typical_members_not_extremes():
    # two groups: the medoids are their centres, farthest points their ends
    f = np.array([[0.0], [0.1], [0.2], [5.0], [5.1], [5.2], [5.3]])
    picks = medoid_points(f, 2)
    assert 1 in picks and picks[0] in (3, 4)  # the medoid of all first
    assert 0 in farthest_points(f, 2)  # an end of the first group
    rest = medoid_points(f, 10, start=[1])
    assert rest[0] == 4 and sorted(rest) == [0, 2, 3, 4, 5, 6]
    assert medoid_points(f, 0) == [] and set(STRATEGIES) == {"medoids", "quantiles",
                                                         "farthest"}


def test_match_features_mark_a_missed_episode():
    f = match_features([[(1.0, 0.2)], []], [(0, 10), (0, 10)], 0.4)
    assert f.shape == (2, 3)
    assert f[1, 0] > f[0, 0] and f[1, 1] == 0  # distance 1.0 (a miss), 0 hits


def test_picks_count_shared_episodes_and_respect_the_budget():
    # episodes 0-5 hold "a" and "b", 6-11 only "a"
    found = [[(1.0, 0.1 * (i % 4))] for i in range(12)]
    chosen = {"a": found, "b": found}
    feats = {lab: (pos, match_features([found[i] for i in pos],
                                       [(0, 10)] * len(pos), 0.5))
             for lab, pos in (("a", np.arange(12)), ("b", np.arange(6)))}
    picks = pick_episodes(chosen, {}, feats, 3, 2.0)
    # "b" (fewer positives) first; its 3 episodes also hold "a"
    assert [p[1] for p in picks] == ["b"] * 3
    assert all(p[0] < 6 for p in picks)
    assert pick_episodes(chosen, {}, feats, 3, 2.0, timed=range(12)) == []


def test_disagreeing_episodes_come_first(confound):
    X, y, det = confound
    assert det.alternatives_["confound"]
    table = det.suggest_episodes_to_time(X, weak(y), n_per_label=4)
    assert list(table.columns) == ["episode", "label", "why", "suggested_time",
                                   "time"]
    first = table.drop_duplicates("episode")
    assert len(first) == 4
    assert all(weak(y)[e] for e in first["episode"])  # positive episodes
    why = first["why"].tolist()
    assert why[0].startswith("disagreement")
    assert sum(w.startswith("disagreement") for w in why) <= MAX_DISAGREEMENTS
    assert table["time"].isna().all()
    # timing them (their true times) is accepted by fit as given
    picked = sorted(set(table["episode"]))
    rows = [(i, lab, t) for i in picked for lab, t in y[i]]
    filled = skio.with_event_times(weak(y), pd.DataFrame(
        rows, columns=["episode", "label", "time"]))
    assert [filled[i] for i in picked] == [y[i] for i in picked]
    # episodes already timed count: nothing more to suggest
    assert det.suggest_episodes_to_time(X, filled, n_per_label=4).empty


def test_bad_n_per_label_and_y(confound):
    X, y, det = confound
    for bad in (0, -1, 2.5, True):
        with pytest.raises(ValueError, match="n_per_label"):
            det.suggest_episodes_to_time(X, weak(y), n_per_label=bad)
    with pytest.raises(ValueError):
        det.suggest_episodes_to_time(X, weak(y)[:-1])


def test_with_event_times_errors_name_the_episode():
    y = [{"a"}, {"a", "b"}]
    table = pd.DataFrame({"episode": [1], "label": ["a"], "time": [1.0]})
    with pytest.raises(ValueError, match=r"episode 1 has no time for \['b'\]"):
        skio.with_event_times(y, table)
    blank = pd.DataFrame({"episode": [0], "label": ["a"], "time": [np.nan]})
    with pytest.raises(ValueError, match="episode 0 has no time for 'a'"):
        skio.with_event_times(y, blank)
    unknown = pd.DataFrame({"episode": ["x"], "label": ["a"], "time": [1.0]})
    with pytest.raises(ValueError, match="episode 'x' is not one of"):
        skio.with_event_times(y, unknown, episodes=["e0", "e1"])
    extra = pd.DataFrame({"episode": [0, 0], "label": ["a", "c"],
                          "time": [1.0, 2.0]})
    with pytest.raises(ValueError, match=r"times for \['c'\]"):
        skio.with_event_times(y, extra)


def test_read_event_times_rejects_a_bad_time(tmp_path):
    path = tmp_path / "t.csv"
    path.write_text("episode,label,time\nep0,a,soon\n")
    with pytest.raises(ValueError, match="row 2 has a time"):
        skio.read_event_times(path)
    path.write_text("episode,label\nep0,a\n")
    with pytest.raises(ValueError, match="needs columns"):
        skio.read_event_times(path)
    path.write_text("episode,label,time,why\nep0,a,,typical\n")
    assert np.isnan(skio.read_event_times(path)["time"].iloc[0])


def test_cli_suggests_then_fits_the_filled_times(tmp_path):
    X, y = make_toy_events(16, seed=0, length=150)
    folder = tmp_path / "episodes"
    folder.mkdir()
    for i, x in enumerate(X):
        x.to_csv(folder / f"ep{i}.csv")
    labels = tmp_path / "labels.csv"
    pd.DataFrame([(f"ep{i}", lab) for i, ev in enumerate(y) for lab, _ in ev],
                 columns=["episode", "label"]).to_csv(labels, index=False)
    tiny = ["--param", "max_length=10", "--param", "n_lengths=1",
            "--param", "max_dims=1", "--param", "random_state=0"]
    times = tmp_path / "times.csv"
    code, out, err = run_cli(["fit", folder, "--labels", labels, "-o",
                              tmp_path / "weak.skops", "--suggest-times", times,
                              "--n-per-label", "2", *tiny])
    assert code == EXIT_OK, err
    assert "fill in the time column" in out
    table = pd.read_csv(times)
    assert list(table.columns) == ["episode", "label", "time", "suggested_time",
                                   "why"]
    assert table["time"].isna().all()
    # a blank time is refused, naming the episode
    code, _, err = run_cli(["fit", folder, "--labels", labels, "-o",
                            tmp_path / "m.skops", "--times", times, *tiny])
    assert code == EXIT_INPUT and "has no time for" in err
    # the user fills in every event of the suggested episodes
    picked = sorted(set(table["episode"]))
    filled = pd.DataFrame([(e, lab, t) for e in picked
                           for lab, t in y[int(e[2:])]],
                          columns=["episode", "label", "time"])
    filled.to_csv(times, index=False)
    code, out, err = run_cli(["fit", folder, "--labels", labels, "-o",
                              tmp_path / "timed.skops", "--times", times, *tiny])
    assert code == EXIT_OK, err
    model = skio.load_model(tmp_path / "timed.skops")
    assert model.use_event_times
    assert any(s.n_time_pairs for s in model.shapelets_.values())


def test_quantiles_sample_every_part_of_the_match_quality():
    from skshapelet.learn._suggest import quantile_points

    # half the episodes are misses (distance 1): about half the picks are
    f = np.concatenate([np.linspace(0.1, 0.5, 10), np.ones(10)])[:, None]
    picks = quantile_points(f, 4)
    assert sum(f[picks, 0] == 1.0) == 2
    assert quantile_points(f, 30, start=[0]) == list(range(1, 20))
