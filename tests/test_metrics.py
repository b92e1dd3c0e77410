"""Tests of skshapelet.metrics: event matching, scores, report and scorers."""

import pickle
from fractions import Fraction

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from sklearn.model_selection import GridSearchCV, KFold, cross_validate
from sklearn.pipeline import make_pipeline

from skshapelet.metrics import (
    EVENT_SCORERS,
    EventReport,
    event_precision_recall_fscore,
    event_report,
    event_scorers,
    make_event_scorer,
    match_events,
)
from skshapelet.metrics._matching import (
    _dp_batch,
    _dp_one,
    match_greedy,
    match_nearest_free,
    match_optimal,
    nearest_in_group,
)
from tests._dummy import (
    CountingDetector,
    Identity,
    PredictEventsFirst,
    PredictOnly,
    StepDetector,
    make_step_data,
)
from tests._naive_matching import (
    lsa_optimal,
    naive_greedy,
    naive_optimal,
    nearest_free_one,
)

MATCHINGS = ["greedy", "optimal"]


def counts(y_true, y_pred, **kwargs):
    """{label: (tp, fp, fn)} of match_events."""
    df = match_events(y_true, y_pred, **kwargs)
    return {row.label: (row.tp, row.fp, row.fn) for row in df.itertuples()}


# ---------------------------------------------------------------- thesis Fig. 4.1

# The six situations of thesis Fig. 4.1 (dt_max = 2 s) with the outcome stated in
# §4.1. Each: (y_true, y_pred, {label: (tp, fp, fn)}, {label: dts of the TPs}).
FIG_4_1 = {
    # 1. the prediction is further than dt_max from the labelled event: FP for A
    "1_too_far": ([[("A", 10.0)]], [[("A", 12.5)]], {"A": (0, 1, 1)}, {"A": []}),
    # 2. TP for A and FP for B
    "2_wrong_class": (
        [[("A", 10.0)]],
        [[("B", 10.2), ("A", 10.5)]],
        {"A": (1, 0, 0), "B": (0, 1, 0)},
        {"A": [0.5], "B": []},
    ),
    # 3. two predictions of one labelled event: the closer is TP, the other FP
    "3_trivial_match": (
        [[("A", 10.0)]],
        [[("A", 10.3), ("A", 11.0)]],
        {"A": (1, 1, 0)},
        {"A": [0.3]},
    ),
    # 4. classes are evaluated separately: TP for both A and B
    "4_classes_separate": (
        [[("A", 10.0), ("B", 10.4)]],
        [[("B", 10.1), ("A", 10.5)]],
        {"A": (1, 0, 0), "B": (1, 0, 0)},
        {"A": [0.5], "B": [-0.3]},
    ),
    # 5. one prediction, two labelled events: TP for the closer, FN for the other
    "5_one_prediction_two_labels": (
        [[("A", 10.0), ("A", 11.5)]],
        [[("A", 10.4)]],
        {"A": (1, 0, 1)},
        {"A": [0.4]},
    ),
    # 6. two predictions, two labelled events, each within dt_max of both: 2 TP
    "6_two_and_two": (
        [[("A", 10.0), ("A", 12.0)]],
        [[("A", 10.8), ("A", 11.4)]],
        {"A": (2, 0, 0)},
        {"A": [0.8, -0.6]},
    ),
}


@pytest.mark.parametrize("matching", MATCHINGS)
@pytest.mark.parametrize("case", sorted(FIG_4_1))
def test_fig_4_1_situations(case, matching):
    y_true, y_pred, expected, expected_dt = FIG_4_1[case]
    labels = sorted(expected)
    df = match_events(y_true, y_pred, dt_max=2.0, matching=matching, labels=labels)
    assert list(df["label"]) == labels
    for row in df.itertuples():
        assert (row.tp, row.fp, row.fn) == expected[row.label]
        np.testing.assert_allclose(row.dts, expected_dt[row.label], atol=1e-12)
        if row.tp:
            assert row.mean_dt == pytest.approx(np.mean(expected_dt[row.label]))
            assert row.std_dt == pytest.approx(np.std(expected_dt[row.label]))
        else:
            assert np.isnan(row.mean_dt) and np.isnan(row.std_dt)
    # the naive twin of Alg. 7 agrees
    naive = naive_greedy(y_true, y_pred, 2.0)
    assert {k: (v["tp"], v["fp"], v["fn"]) for k, v in naive.items()} == expected


def test_fig_4_1_situation_2_default_labels_include_predicted_only_label():
    # thesis Fig. 4.1 case 2: the prediction of B, absent from y_true, is a
    # false positive of B with default arguments (as in scikit-learn, the
    # default labels are the union of true and predicted labels)
    y_true, y_pred, _, _ = FIG_4_1["2_wrong_class"]
    assert counts(y_true, y_pred) == {"A": (1, 0, 0), "B": (0, 1, 0)}
    for labels in (None, ["A", "B"]):
        p, r, f, s = event_precision_recall_fscore(y_true, y_pred, labels=labels)
        np.testing.assert_array_equal(p, [1.0, 0.0])  # B: only a false positive
        np.testing.assert_array_equal(r, [1.0, 0.0])  # B: no true events -> 0
        np.testing.assert_array_equal(s, [1, 0])
    assert event_precision_recall_fscore(y_true, y_pred, average="macro")[2] == 0.5
    assert list(event_report(y_true, y_pred)["label"]) == ["A", "B", "macro avg"]
    # naming the labels still restricts the evaluation to them
    assert counts(y_true, y_pred, labels=["A"]) == {"A": (1, 0, 0)}


def test_scorer_counts_false_alarms_of_labels_absent_from_the_fold():
    from sklearn.base import BaseEstimator

    class Fixed(BaseEstimator):
        classes_ = np.array(["A", "B", "C"], dtype=object)

        def fit(self, X, y=None):
            return self

        def predict_events(self, X):
            return [[("A", 1.0), ("B", 5.0)] for _ in X]

    X = np.zeros((2, 10, 1))
    y = [[("A", 1.0)], [("A", 1.2)]]  # no B, no C in this fold
    est = Fixed()
    # A perfect, B: 2 false alarms (precision 0), C: predicted never, no events
    assert make_event_scorer("precision")(est, X, y) == pytest.approx(1 / 3)
    assert make_event_scorer("f1")(est, X, y) == pytest.approx(1 / 3)
    assert make_event_scorer("f1", average="micro")(est, X, y) == pytest.approx(
        2 * 2 / (2 * 2 + 2))
    # the multi-metric dict gives the same numbers through cross_validate's path
    from sklearn.model_selection import cross_validate

    res = cross_validate(est, X, y, cv=[(np.array([0, 1]), np.array([0, 1]))],
                         scoring=event_scorers())
    assert res["test_precision"][0] == pytest.approx(1 / 3)


# ----------------------------------------------------------- greedy vs optimal


def test_greedy_and_optimal_differ():
    # Labelled A at 0 and 1.5; predictions at -1.5 and 1.0. Alg. 7 sends both
    # labelled events to 1.0, the later one keeps it (closer) and the earlier is
    # a FN; the optimal assignment also uses -1.5.
    y_true = [[("A", 0.0), ("A", 1.5)]]
    y_pred = [[("A", -1.5), ("A", 1.0)]]
    greedy = match_events(y_true, y_pred, matching="greedy").iloc[0]
    optimal = match_events(y_true, y_pred, matching="optimal").iloc[0]
    assert (greedy.tp, greedy.fp, greedy.fn) == (1, 1, 1)
    np.testing.assert_allclose(greedy.dts, [-0.5])
    assert (optimal.tp, optimal.fp, optimal.fn) == (2, 0, 0)
    np.testing.assert_allclose(optimal.dts, [-1.5, -0.5])
    assert event_precision_recall_fscore(
        y_true, y_pred, average="macro", matching="greedy")[2] == 0.5
    assert event_precision_recall_fscore(
        y_true, y_pred, average="macro", matching="optimal")[2] == 1.0


def test_optimal_prefers_smaller_total_dt_among_max_matchings():
    # Both matchings of two labelled and two predicted events are valid; the
    # uncrossed one has the smaller total |dt|.
    y_true = [[("A", 0.0), ("A", 1.0)]]
    y_pred = [[("A", 0.2), ("A", 1.1)]]
    row = match_events(y_true, y_pred, matching="optimal").iloc[0]
    assert row.tp == 2
    np.testing.assert_allclose(row.dts, [0.2, 0.1])


def test_optimal_dynamic_program_on_a_dense_component():
    # Alternating labelled/predicted events 0.5 s apart form one component.
    y_true = [[("A", float(t)) for t in range(0, 10)]]
    y_pred = [[("A", t + 0.5) for t in range(-1, 10)]]
    row = match_events(y_true, y_pred, matching="optimal").iloc[0]
    assert (row.tp, row.fp, row.fn) == (10, 1, 0)
    assert np.abs(row.dts).sum() == pytest.approx(5.0)


def test_greedy_loser_does_not_look_for_another_prediction():
    # Labelled 0 takes 0.9, labelled 1 is closer to 0.9 and takes it over;
    # labelled 0 does not fall back to 2.5 (Alg. 7 is greedy).
    y_true = [[("A", 0.0), ("A", 1.0)]]
    y_pred = [[("A", 0.9), ("A", 2.5)]]
    assert counts(y_true, y_pred) == {"A": (1, 1, 1)}
    assert counts(y_true, y_pred, matching="optimal") == {"A": (2, 0, 0)}


def test_ties_go_to_the_earlier_event():
    # two predictions equally near one labelled event: the earlier is the TP
    row = match_events([[("A", 1.0)]], [[("A", 1.5), ("A", 0.5)]]).iloc[0]
    np.testing.assert_allclose(row.dts, [-0.5])
    # two labelled events equally near one prediction: the earlier keeps it
    row = match_events([[("A", 0.5), ("A", 1.5)]], [[("A", 1.0)]]).iloc[0]
    assert (row.tp, row.fn) == (1, 1)
    np.testing.assert_allclose(row.dts, [0.5])


@pytest.mark.parametrize("matching", MATCHINGS)
def test_dt_exactly_dt_max_is_not_a_match(matching):
    y_true = [[("A", 1.0), ("B", 1.0)]]
    y_pred = [[("A", 3.0), ("B", 2.75)]]
    assert counts(y_true, y_pred, dt_max=2.0, matching=matching) == {
        "A": (0, 1, 1), "B": (1, 0, 0)}
    assert counts(y_true, y_pred, dt_max=2.0 + 1e-9, matching=matching)["A"] == (
        1, 0, 0)
    assert counts([[("A", 3.0)]], [[("A", 1.0)]], matching=matching)["A"] == (
        0, 1, 1)


@pytest.mark.parametrize("matching", MATCHINGS)
def test_episodes_are_matched_separately(matching):
    y_true = [[("A", 1.0)], []]
    y_pred = [[], [("A", 1.0)]]
    assert counts(y_true, y_pred, matching=matching) == {"A": (0, 1, 1)}


# ------------------------------------------------------------------ naive twins


def _fast(y_true, y_pred, dt_max, matching):
    labels = sorted({e[0] for ep in [*y_true, *y_pred] for e in ep})
    df = match_events(y_true, y_pred, dt_max=dt_max, matching=matching,
                      labels=labels)
    return {row.label: {"tp": row.tp, "fp": row.fp, "fn": row.fn,
                        "dt": list(row.dts)} for row in df.itertuples()}


def _assert_same_greedy(fast, naive):
    assert fast.keys() == naive.keys()
    for label in naive:
        assert {k: fast[label][k] for k in ("tp", "fp", "fn")} == {
            k: naive[label][k] for k in ("tp", "fp", "fn")}, label
        assert fast[label]["dt"] == naive[label]["dt"], label


def _assert_same_optimal(fast, naive):
    assert fast.keys() == naive.keys()
    for label in naive:
        assert {k: fast[label][k] for k in ("tp", "fp", "fn")} == {
            k: naive[label][k] for k in ("tp", "fp", "fn")}, label
        assert sum(map(abs, fast[label]["dt"])) == pytest.approx(
            sum(map(abs, naive[label]["dt"])), abs=1e-9), label


def _random_events(rng, n_episodes, max_events, labels, grid):
    y_true, y_pred = [], []
    for _ in range(n_episodes):
        n = int(rng.integers(0, max_events + 1))
        if grid:  # multiples of 0.25 s: many ties and exact dt_max distances
            t = rng.integers(0, 40, size=n) / 4.0
        else:
            t = rng.uniform(0.0, 10.0, size=n)
        true = [(str(rng.choice(labels)), float(x)) for x in t]
        pred = []
        for label, x in true:  # missed, found (jittered, maybe twice)
            for _ in range(int(rng.integers(0, 3))):
                jitter = rng.integers(-10, 11) / 4.0 if grid else rng.normal(0, 1.2)
                pred.append((label, float(x + jitter)))
        for _ in range(int(rng.integers(0, 3))):  # spurious predictions
            x = rng.integers(0, 40) / 4.0 if grid else rng.uniform(0, 10)
            pred.append((str(rng.choice(labels)), float(x)))
        rng.shuffle(pred)
        y_true.append(true)
        y_pred.append(pred)
    return y_true, y_pred


@pytest.mark.parametrize("grid", [True, False])
def test_fast_greedy_and_optimal_match_naive_on_seeded_random_cases(grid):
    rng = np.random.default_rng(12345 + grid)
    # 3000 episodes in one call: the kernels work across episodes at once.
    y_true, y_pred = _random_events(rng, 3000, 5, ["A", "B", "C"], grid)
    for dt_max in (0.5, 2.0):
        fast_g = _fast(y_true, y_pred, dt_max, "greedy")
        _assert_same_greedy(fast_g, naive_greedy(y_true, y_pred, dt_max))
        fast_o = _fast(y_true, y_pred, dt_max, "optimal")
        _assert_same_optimal(fast_o, naive_optimal(y_true, y_pred, dt_max))
        for label in fast_o:  # the optimal matching never has fewer TPs
            assert fast_o[label]["tp"] >= fast_g[label]["tp"]


def test_fast_optimal_matches_linear_sum_assignment_on_dense_episodes():
    rng = np.random.default_rng(7)
    y_true, y_pred = [], []
    for _ in range(40):  # crowded episodes: large components for the DP
        t = np.sort(rng.uniform(0, 20, size=int(rng.integers(5, 25))))
        y_true.append([("A", float(x)) for x in t])
        p = rng.uniform(-1, 21, size=int(rng.integers(5, 25)))
        y_pred.append([("A", float(x)) for x in p])
    for dt_max in (0.3, 1.0, 3.0):
        _assert_same_optimal(_fast(y_true, y_pred, dt_max, "optimal"),
                             lsa_optimal(y_true, y_pred, dt_max))


def test_each_episode_separately_equals_all_at_once():
    rng = np.random.default_rng(3)
    y_true, y_pred = _random_events(rng, 50, 6, ["A", "B"], grid=True)
    for matching in MATCHINGS:
        total = match_events(y_true, y_pred, matching=matching, labels=["A", "B"])
        parts = [match_events([t], [p], matching=matching, labels=["A", "B"])
                 for t, p in zip(y_true, y_pred, strict=True)]
        for col in ("tp", "fp", "fn"):
            np.testing.assert_array_equal(
                total[col], np.sum([part[col] for part in parts], axis=0))


_times = st.integers(0, 48).map(lambda k: k / 4.0)
_event = st.tuples(st.sampled_from(["A", "B"]), _times)
_episode = st.lists(_event, max_size=6)


@settings(max_examples=200, deadline=None, derandomize=True)
@given(
    episodes=st.lists(st.tuples(_episode, _episode), min_size=1, max_size=4),
    dt_max=st.sampled_from([0.25, 1.0, 2.0, 3.5]),
)
def test_hypothesis_fast_equals_naive(episodes, dt_max):
    y_true = [t for t, _ in episodes]
    y_pred = [p for _, p in episodes]
    _assert_same_greedy(_fast(y_true, y_pred, dt_max, "greedy"),
                        naive_greedy(y_true, y_pred, dt_max))
    _assert_same_optimal(_fast(y_true, y_pred, dt_max, "optimal"),
                         naive_optimal(y_true, y_pred, dt_max))


@settings(max_examples=100, deadline=None, derandomize=True)
@given(
    times=st.lists(st.floats(-1e3, 1e3), min_size=1, max_size=8),
    pred=st.lists(st.floats(-1e3, 1e3), min_size=0, max_size=8),
    dt_max=st.floats(1e-3, 50.0),
)
def test_hypothesis_arbitrary_floats_one_label(times, pred, dt_max):
    y_true = [[("A", t) for t in times]]
    y_pred = [[("A", t) for t in pred]]
    # distances are compared exactly, e.g. 0.5 - 1.5e-261 is nearer than 0.5 - 0
    _assert_same_greedy(_fast(y_true, y_pred, dt_max, "greedy"),
                        naive_greedy(y_true, y_pred, dt_max))
    _assert_same_optimal(_fast(y_true, y_pred, dt_max, "optimal"),
                         naive_optimal(y_true, y_pred, dt_max))


def test_distances_are_compared_without_rounding():
    # 0.5 - 1.5e-261 rounds to 0.5, yet 1.5e-261 is the nearer prediction
    y_true, y_pred = [[("A", 0.0), ("A", 0.5)]], [[("A", 0.0), ("A", 1.5e-261)]]
    for matching in MATCHINGS:
        assert counts(y_true, y_pred, dt_max=1.0, matching=matching) == {
            "A": (2, 0, 0)}
    # 0.1 + 0.2 - 0.1 is 0.20000000000000004 > 0.2 in floats, but the exact
    # difference of the two floats is below 0.2 (float 0.2 is above 1/5)
    t = 0.1 + 0.2
    exact_below = (Fraction(t) - Fraction(0.1)) < Fraction(0.2)
    assert counts([[("A", 0.1)]], [[("A", t)]], dt_max=0.2)["A"][0] == int(
        exact_below)


def test_kernels_on_empty_and_duplicate_input():
    empty = np.zeros(0, dtype=np.intp)
    for kernel in (match_greedy, match_optimal, match_nearest_free):
        ti, pi = kernel(empty, np.zeros(0), np.zeros(1, np.intp), np.ones(1), 2.0)
        assert ti.size == pi.size == 0
        ti, pi = kernel(np.zeros(1, np.intp), np.ones(1), empty, np.zeros(0), 2.0)
        assert ti.size == pi.size == 0
    # duplicated prediction times: the first of them is the nearest
    nearest, d, err = nearest_in_group(np.array([0]), np.array([1.0]),
                                  np.array([0, 0, 0]), np.array([2.0, 0.0, 0.0]))
    assert nearest.tolist() == [1] and d.tolist() == [1.0] and err.tolist() == [0]


def test_nearest_free_rule_equals_its_loop():
    # the rule the fit-time timed F1 counts with (detect._minima.timed_f1):
    # on a coarse grid, with ties and crowded groups, pair for pair
    rng = np.random.default_rng(5)
    for dt_max in (0.25, 1.0, 3.0):
        tg, tt, pg, pt, expected = [], [], [], [], []
        n_true = n_pred = 0
        for group in range(60):
            r = np.sort(rng.integers(0, 16, size=int(rng.integers(0, 6))) / 4.0)
            p = rng.integers(0, 16, size=int(rng.integers(0, 6))) / 4.0
            by_time = np.argsort(p, kind="stable")
            expected += [(n_true + i, n_pred + int(by_time[j])) for i, j in
                         nearest_free_one(r.tolist(), p[by_time].tolist(), dt_max)]
            tg += [group] * r.size
            pg += [group] * p.size
            tt += r.tolist()
            pt += p.tolist()
            n_true, n_pred = n_true + r.size, n_pred + p.size
        ti, pi = match_nearest_free(np.array(tg), np.array(tt), np.array(pg),
                                    np.array(pt), dt_max)
        assert sorted(zip(ti.tolist(), pi.tolist())) == sorted(expected)


def test_vectorised_dynamic_program_equals_the_loop():
    rng = np.random.default_rng(11)
    for n_true, n_pred in [(2, 2), (2, 5), (4, 3), (6, 6)]:
        true = np.sort(rng.integers(0, 12, size=(40, n_true)) / 4.0, axis=1)
        pred = np.sort(rng.integers(0, 12, size=(40, n_pred)) / 4.0, axis=1)
        for dt_max in (0.25, 1.0, 5.0):
            row, i, j = _dp_batch(true, pred, dt_max)
            batch = sorted(zip(row.tolist(), i.tolist(), j.tolist(), strict=True))
            loop = sorted((r, a, b) for r in range(40)
                          for a, b in _dp_one(true[r], pred[r], dt_max))
            assert batch == loop


def test_optimal_on_many_equal_components_uses_the_batch_path():
    # 30 identical episodes: 30 components of shape (2, 2) -> vectorised DP
    y_true = [[("A", 0.0), ("A", 1.5)]] * 30
    y_pred = [[("A", -1.5), ("A", 1.0)]] * 30
    assert counts(y_true, y_pred, matching="optimal") == {"A": (60, 0, 0)}
    assert counts(y_true[:3], y_pred[:3], matching="optimal") == {"A": (6, 0, 0)}


def test_integer_labels_are_converted_like_check_events():
    with pytest.warns(UserWarning, match="converted with str"):
        df = match_events([[(1, 1.0)]], [[(1, 1.5)]], labels=[1])
    assert df["label"].tolist() == ["1"] and df["tp"].tolist() == [1]


# ----------------------------------------------------------- edge cases, input


@pytest.mark.parametrize("matching", MATCHINGS)
def test_empty_predictions(matching):
    y_true = [[("A", 1.0), ("B", 2.0)], [("A", 3.0)]]
    y_pred = [[], []]
    assert counts(y_true, y_pred, matching=matching) == {
        "A": (0, 0, 2), "B": (0, 0, 1)}
    p, r, f, s = event_precision_recall_fscore(y_true, y_pred, matching=matching)
    np.testing.assert_array_equal(p, [0.0, 0.0])  # no predictions -> 0
    np.testing.assert_array_equal(r, [0.0, 0.0])
    np.testing.assert_array_equal(s, [2, 1])


@pytest.mark.parametrize("matching", MATCHINGS)
def test_empty_truth(matching):
    y_true = [[], []]
    y_pred = [[("A", 1.0)], []]
    # no labelled event: the predicted label is still evaluated by default
    df = match_events(y_true, y_pred, matching=matching)
    assert list(df.columns[:6]) == ["label", "tp", "fp", "fn", "mean_dt", "std_dt"]
    assert counts(y_true, y_pred, matching=matching) == {"A": (0, 1, 0)}
    p, r, f, s = event_precision_recall_fscore(y_true, y_pred)
    assert p.shape == r.shape == f.shape == s.shape == (1,)
    assert event_precision_recall_fscore(y_true, y_pred, average="macro") == (
        0.0, 0.0, 0.0, None)
    assert event_precision_recall_fscore(y_true, y_pred, average="micro") == (
        0.0, 0.0, 0.0, None)
    # nothing labelled, nothing predicted: no label at all
    assert len(match_events(y_true, [[], []], matching=matching)) == 0
    p, r, f, s = event_precision_recall_fscore(y_true, [[], []])
    assert p.shape == (0,)
    assert counts(y_true, y_pred, labels=["A"]) == {"A": (0, 1, 0)}
    p, r, f, s = event_precision_recall_fscore(y_true, y_pred, labels=["A"])
    assert (p[0], r[0], f[0], s[0]) == (0.0, 0.0, 0.0, 0)


def test_no_episodes_at_all():
    assert len(match_events([], [])) == 0
    assert event_precision_recall_fscore([], [], average="macro")[2] == 0.0


def test_unknown_predicted_labels():
    y_true = [[("A", 1.0)], [("A", 5.0)]]
    y_pred = [[("A", 1.1), ("ghost", 1.0)], [("ghost", 5.0), ("ghost", 6.0)]]
    # in the default label list (union of true and predicted labels), so in
    # the micro sums too
    assert counts(y_true, y_pred) == {"A": (1, 0, 1), "ghost": (0, 3, 0)}
    assert event_precision_recall_fscore(
        y_true, y_pred, average="micro")[0] == pytest.approx(1 / 4)
    # left out when the labels are named without it
    assert counts(y_true, y_pred, labels=["A"]) == {"A": (1, 0, 1)}
    assert event_precision_recall_fscore(y_true, y_pred, labels=["A"],
                                         average="micro")[0] == 1.0
    assert counts(y_true, y_pred, labels=["A", "ghost"]) == {
        "A": (1, 0, 1), "ghost": (0, 3, 0)}
    p_micro = event_precision_recall_fscore(
        y_true, y_pred, labels=["A", "ghost"], average="micro")[0]
    assert p_micro == pytest.approx(1 / 4)
    # a named label nobody uses gives a zero row; labels also select and order
    assert counts(y_true, y_pred, labels=["none", "A"]) == {
        "none": (0, 0, 0), "A": (1, 0, 1)}
    assert list(match_events(y_true, y_pred, labels=["ghost"])["label"]) == [
        "ghost"]


def test_averages_none_macro_micro_weighted():
    # A: tp 2, fp 1, fn 0 ; B: tp 1, fp 0, fn 3
    y_true = [[("A", 1.0), ("A", 5.0), ("B", 1.0), ("B", 9.0)],
              [("B", 2.0), ("B", 7.0)]]
    y_pred = [[("A", 1.5), ("A", 4.0), ("A", 20.0), ("B", 1.2)], []]
    assert counts(y_true, y_pred) == {"A": (2, 1, 0), "B": (1, 0, 3)}
    p, r, f, s = event_precision_recall_fscore(y_true, y_pred, average=None)
    np.testing.assert_allclose(p, [2 / 3, 1.0])
    np.testing.assert_allclose(r, [1.0, 1 / 4])
    np.testing.assert_allclose(f, [4 / 5, 2 / 5])
    np.testing.assert_array_equal(s, [2, 4])
    assert s.dtype.kind == "i"
    macro = event_precision_recall_fscore(y_true, y_pred, average="macro")
    assert macro == pytest.approx(((2 / 3 + 1) / 2, (1 + 1 / 4) / 2, 0.6, None))
    micro = event_precision_recall_fscore(y_true, y_pred, average="micro")
    assert micro == pytest.approx((3 / 4, 3 / 6, 6 / 10, None))
    weighted = event_precision_recall_fscore(y_true, y_pred, average="weighted")
    assert weighted[2] == pytest.approx((2 * 4 / 5 + 4 * 2 / 5) / 6)
    assert all(isinstance(x, float) for x in macro[:3] + micro[:3])
    # F1 is the harmonic mean of precision and recall per label
    np.testing.assert_allclose(f, 2 * p * r / (p + r))


def test_zero_division():
    y_true = [[("A", 1.0)]]
    y_pred = [[]]
    for zd, expected in [(0.0, 0.0), (1.0, 1.0)]:
        p, r, f, _ = event_precision_recall_fscore(y_true, y_pred,
                                                   zero_division=zd)
        assert (p[0], r[0], f[0]) == (expected, 0.0, 0.0)
    p, _, _, _ = event_precision_recall_fscore(y_true, y_pred,
                                               zero_division=np.nan)
    assert np.isnan(p[0])
    assert np.isnan(event_precision_recall_fscore(
        y_true, y_pred, average="macro", zero_division=np.nan)[0])
    with pytest.raises(ValueError, match="zero_division"):
        event_precision_recall_fscore(y_true, y_pred, zero_division="warn")


def test_extra_fields_object_arrays_and_order():
    y_true = [[("B", 2.0), ("A", 1.0)], [("A", 3.0)]]
    y_pred = np.empty(2, dtype=object)
    y_pred[0] = [("A", 1.2, 0.05), ("B", 2.5, 0.1)]
    y_pred[1] = [("A", 3.1, 0.0, "extra")]
    df = match_events(y_true, y_pred)
    assert df[["tp", "fp", "fn"]].to_numpy().tolist() == [[2, 0, 0], [1, 0, 0]]
    np.testing.assert_allclose(df.loc[0, "dts"], [0.2, 0.1])  # by episode, time
    # the event order inside an episode does not matter
    shuffled = [list(reversed(ep)) for ep in y_true]
    pd.testing.assert_frame_equal(
        match_events(shuffled, y_pred).drop(columns="dts"), df.drop(columns="dts"))


def test_match_events_frame():
    df = match_events([[("A", 1.0), ("A", 5.0)]], [[("A", 1.5), ("A", 4.0)]])
    assert list(df.columns) == ["label", "tp", "fp", "fn", "mean_dt", "std_dt",
                                "n_true", "n_pred", "dts"]
    row = df.iloc[0]
    assert (row.tp, row.n_true, row.n_pred) == (2, 2, 2)
    assert row.mean_dt == pytest.approx(-0.25)
    assert row.std_dt == pytest.approx(0.75)  # population std of [0.5, -1.0]
    for col in ("tp", "fp", "fn", "n_true", "n_pred"):
        assert df[col].dtype == np.int64


@pytest.mark.parametrize(
    "kwargs, exc, match",
    [
        ({"dt_max": 0.0}, ValueError, "dt_max must be positive"),
        ({"dt_max": -1}, ValueError, "dt_max must be positive"),
        ({"dt_max": float("nan")}, ValueError, "dt_max must be positive"),
        ({"dt_max": "2"}, TypeError, "dt_max must be a number"),
        ({"dt_max": True}, TypeError, "dt_max must be a number"),
        ({"matching": "hungarian"}, ValueError, "matching must be one of"),
        ({"labels": "A"}, TypeError, r"use \['A'\]"),
        ({"labels": ["A", "A"]}, ValueError, "duplicated"),
        ({"labels": [1.5]}, TypeError, "labels must be strings"),
        ({"labels": [None]}, TypeError, "labels must be strings"),
    ],
)
def test_parameter_validation(kwargs, exc, match):
    with pytest.raises(exc, match=match):
        match_events([[("A", 1.0)]], [[("A", 1.0)]], **kwargs)


def test_input_validation():
    with pytest.raises(ValueError, match="y_true has 2 episodes but y_pred has 1"):
        match_events([[], []], [[]])
    with pytest.raises(ValueError, match="y_true holds label sets only"):
        match_events([{"A"}], [[("A", 1.0)]])
    with pytest.raises(ValueError, match="y_pred holds label sets only"):
        event_precision_recall_fscore([[("A", 1.0)]], [["A"]])
    with pytest.raises(TypeError, match=r"y_pred\[0\]"):
        match_events([[("A", 1.0)]], [[("A", "soon")]])
    with pytest.raises(ValueError, match="non-finite"):
        match_events([[("A", np.inf)]], [[]])
    with pytest.raises(ValueError, match="average must be one of"):
        event_precision_recall_fscore([[]], [[]], average="samples")
    with pytest.raises(ValueError, match="digits"):
        event_report([[]], [[]], digits=-1)


# -------------------------------------------------------------------- report


def test_event_report_layout():
    y_true = [[("wipe_start", 1.0), ("wipe_end", 9.0), ("fixed_screw", 4.0)],
              [("wipe_start", 0.5), ("wipe_end", 7.0)]]
    y_pred = [[("wipe_start", 0.5), ("wipe_end", 9.1)],
              [("wipe_start", 0.3), ("wipe_end", 7.3), ("wipe_end", 3.0)]]
    report = event_report(y_true, y_pred)
    assert isinstance(report, EventReport) and isinstance(report, pd.DataFrame)
    assert list(report.columns) == ["label", "#", "precision", "recall", "F1",
                                    "μtd [s]", "σtd"]
    assert list(report["label"]) == ["fixed_screw", "wipe_end", "wipe_start",
                                     "macro avg"]
    assert report["#"].tolist() == [1, 2, 2, 5]
    wipe_end = report.iloc[1]
    assert wipe_end["precision"] == pytest.approx(2 / 3)
    assert wipe_end["μtd [s]"] == pytest.approx(0.2)
    assert wipe_end["σtd"] == pytest.approx(0.1)
    macro = report.iloc[-1]
    assert macro["precision"] == pytest.approx((0 + 2 / 3 + 1) / 3)
    assert macro["recall"] == pytest.approx(2 / 3)
    assert np.isnan(macro["μtd [s]"])
    assert macro["σtd"] == pytest.approx((0.1 + 0.15) / 2)  # labels with TPs
    text = str(report)
    lines = text.splitlines()
    assert lines[0].split() == ["label", "#", "precision", "recall", "F1", "μtd",
                                "[s]", "σtd"]
    assert lines[1].split() == ["fixed_screw", "1", "0.000", "0.000", "0.000",
                                "-", "-"]
    assert lines[-1].startswith("macro avg")
    assert repr(report) == text
    assert len({len(line) for line in lines}) <= len(lines)  # aligned columns
    # ordinary DataFrame operations give plain DataFrames
    assert type(report[["label", "F1"]]) is pd.DataFrame
    assert type(pickle.loads(pickle.dumps(report))) is EventReport


def test_event_report_digits_and_empty():
    report = event_report([[("A", 1.0)]], [[("A", 1.123456)]], digits=5)
    assert "1.00000" in str(report) and "0.12346" in str(report)
    empty = event_report([[]], [[]])
    assert list(empty["label"]) == ["macro avg"]
    assert empty["#"].tolist() == [0]


# -------------------------------------------------------------------- scorers


@pytest.fixture(scope="module")
def step_data():
    return make_step_data(n_episodes=12, seed=0)


def test_scorer_values_and_repr(step_data):
    X, y = step_data
    scorer = make_event_scorer()
    assert scorer(StepDetector(), X, y) == 1.0
    assert scorer(StepDetector(shift=5.0), X, y) == 0.0
    assert make_event_scorer(dt_max=0.6)(StepDetector(shift=0.5), X, y) == 1.0
    assert make_event_scorer(dt_max=0.5)(StepDetector(shift=0.75), X, y) == 0.0
    text = repr(scorer)
    assert "predict_events" in text and "f1" in text and "dt_max=2.0" in text
    # precision and recall of a detector that finds only the rises
    y_rise_pred = StepDetector().predict_events(X)
    direct = event_precision_recall_fscore(
        y, [[e for e in ep if e[0] == "rise"] for ep in y_rise_pred],
        average="macro")
    assert direct[:3] == (0.5, 0.5, 0.5)


def test_scorer_prefers_predict_events_and_falls_back_to_predict(step_data):
    X, y = step_data
    scorer = make_event_scorer()
    assert scorer(PredictEventsFirst(), X, y) == 1.0
    assert scorer(PredictOnly(), X, y) == 1.0
    # a Pipeline has no predict_events: its predict reaches the detector's
    pipe = make_pipeline(Identity(), StepDetector()).fit(X, y)
    assert not hasattr(pipe, "predict_events")
    assert scorer(pipe, X, y) == 1.0


def test_scorer_needs_timed_labels(step_data):
    X, y = step_data
    weak = [{label for label, _ in ep} for ep in y]
    for scorer in [make_event_scorer(), *EVENT_SCORERS.values()]:
        with pytest.raises(ValueError, match="timed form"):
            scorer(StepDetector(), X, weak)
    with pytest.raises(ValueError, match="timed form"):
        cross_validate(StepDetector(), X, weak, cv=2, scoring=make_event_scorer(),
                       error_score="raise")


def test_scorer_parameter_validation():
    with pytest.raises(ValueError, match="metric must be one of"):
        make_event_scorer("accuracy")
    with pytest.raises(ValueError, match="one number"):
        make_event_scorer(average=None)
    with pytest.raises(ValueError, match="average must be one of"):
        make_event_scorer(average="samples")
    with pytest.raises(ValueError, match="dt_max must be positive"):
        make_event_scorer(dt_max=0)
    with pytest.raises(ValueError, match="matching must be one of"):
        event_scorers(matching="best")


def test_scorers_pickle(step_data):
    X, y = step_data
    for scorer in [make_event_scorer("recall", average="micro", dt_max=0.5,
                                     matching="optimal"), *EVENT_SCORERS.values()]:
        clone = pickle.loads(pickle.dumps(scorer))
        assert clone(StepDetector(shift=0.3), X, y) == scorer(
            StepDetector(shift=0.3), X, y)


def test_event_scorers_dict():
    scorers = event_scorers(dt_max=0.5)
    assert list(scorers) == ["precision", "recall", "f1"]
    assert list(EVENT_SCORERS) == ["precision", "recall", "f1"]
    assert "dt_max=0.5" in repr(scorers["f1"])
    assert event_scorers() is not event_scorers()


def test_grid_search_with_event_scorer_in_two_processes(step_data):
    X, y = step_data
    search = GridSearchCV(
        make_pipeline(Identity(), StepDetector()),
        {"stepdetector__threshold": [0.5, 2.0],
         "stepdetector__shift": [0.0, 3.0]},
        scoring=make_event_scorer(dt_max=1.0),
        cv=KFold(3),
        n_jobs=2,
    ).fit(X, y)
    assert search.best_params_ == {"stepdetector__shift": 0.0,
                                   "stepdetector__threshold": 0.5}
    assert search.best_score_ == 1.0
    scores = search.cv_results_["mean_test_score"]
    assert sorted(scores.tolist()) == [0.0, 0.0, 0.0, 1.0]


def test_cross_validate_multimetric_in_two_processes(step_data):
    X, y = step_data
    res = cross_validate(StepDetector(shift=0.3, threshold=0.5), X, y, cv=3,
                         scoring=EVENT_SCORERS, n_jobs=2)
    for name in ("test_precision", "test_recall", "test_f1"):
        np.testing.assert_array_equal(res[name], [1.0, 1.0, 1.0])
    res = cross_validate(StepDetector(shift=0.3), X, y, cv=3, n_jobs=2,
                         scoring=event_scorers(dt_max=0.25))
    np.testing.assert_array_equal(res["test_f1"], [0.0, 0.0, 0.0])


def test_multimetric_scoring_predicts_once_per_fold(step_data):
    X, y = step_data
    CountingDetector.calls = 0
    cross_validate(CountingDetector(), X, y, cv=3, scoring=EVENT_SCORERS)
    assert CountingDetector.calls == 3
