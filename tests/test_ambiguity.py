"""Confounded labels and partial supervision (issue 16 parts 1-2)."""

import pickle
import warnings

import numpy as np
import pytest

from skshapelet import AmbiguousLabelWarning, WeakShapeletEventDetector
from skshapelet.datasets import make_contact_episodes
from skshapelet.metrics import event_precision_recall_fscore


def weak(y):
    return [{label for label, _ in ev} for ev in y]


@pytest.fixture(scope="module")
def confound():
    # an impact always followed 2-3 s later by an unlabelled push
    return make_contact_episodes(60, kinds=("confound",), p_event=0.5,
                                 random_state=0)


def fit(X, y, **params):
    return WeakShapeletEventDetector(max_dims=2, random_state=0, **params).fit(X, y)


def f1(det, X, y):
    return float(event_precision_recall_fscore(
        y, det.predict_events(X), labels=["confound"])[2][0])


def test_co_occurring_shapes_are_found_and_warned(confound):
    X, y = confound
    with pytest.warns(AmbiguousLabelWarning, match="'confound'.*use_event_times"):
        det = fit(X[:40], weak(y[:40]))
    (alt,) = det.alternatives_["confound"]
    assert abs(alt["offset"]) > 2.0  # the other shape, 2-3 s away
    assert alt["n_episodes"] >= 0.5 * alt["n_positive"]
    assert alt["shapelet"].label == "confound"
    assert set(det.alternatives_) == set(det.classes_)


def test_no_alternatives_without_a_confound():
    X, y = make_contact_episodes(40, kinds=("lookalike",), p_event=0.5,
                                 random_state=0)
    with warnings.catch_warnings():
        warnings.simplefilter("error", AmbiguousLabelWarning)
        det = fit(X[:30], weak(y[:30]), max_length=25, n_lengths=2)
    assert all(len(a) == 0 or abs(a[0]["offset"]) > 2
               for a in det.alternatives_.values())


def test_a_few_timed_episodes_pick_the_intended_shape(confound):
    X, y = confound
    yy = weak(y[:40])
    timed = [i for i in range(40) if y[i]][:5]
    for i in timed:
        yy[i] = y[i]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AmbiguousLabelWarning)
        weak_model = fit(X[:40], weak(y[:40]))
        partial = fit(X[:40], yy, use_event_times=True)
    assert f1(weak_model, X[40:], y[40:]) < 0.5  # the push wins the weak split
    assert f1(partial, X[40:], y[40:]) >= 0.9
    assert "timed_f1" in partial.selection_report_["confound"]


def test_without_the_opt_in_times_do_not_change_the_model(confound):
    X, y = confound
    sets = weak(y[:40])
    mixed = list(sets)
    for i in range(0, 40, 3):
        mixed[i] = y[i]
    shifted = [[(label, t + 0.3) for label, t in ev] if ev else ev
               for ev in y[:40]]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AmbiguousLabelWarning)
        models = [fit(X[:40], target) for target in (sets, mixed, shifted, y[:40])]
    ref = models[0].shapelets_["confound"]
    for m in models[1:]:
        s = m.shapelets_["confound"]
        assert np.array_equal(s.values, ref.values) and s.delta == ref.delta


def test_alternatives_survive_pickling(confound):
    X, y = confound
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AmbiguousLabelWarning)
        det = fit(X[:40], weak(y[:40]))
    again = pickle.loads(pickle.dumps(det))
    assert again.alternatives_.keys() == det.alternatives_.keys()
    assert np.array_equal(again.alternatives_["confound"][0]["shapelet"].values,
                          det.alternatives_["confound"][0]["shapelet"].values)


def test_plot_alternatives(confound):
    pytest.importorskip("matplotlib")
    import matplotlib

    matplotlib.use("Agg")
    from skshapelet.plotting import plot_alternatives

    X, y = confound
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AmbiguousLabelWarning)
        det = fit(X[:40], weak(y[:40]))
    i = next(i for i in range(40, 60) if y[i])
    fig = plot_alternatives(det, X[i], "confound", events=y[i])
    assert len(fig.axes) == 2 + len(det.alternatives_["confound"]) - 1 + 1
    assert "alternative 1" in fig.axes[2].get_title()
    with pytest.raises(ValueError):
        plot_alternatives(det, X[i], "nope")
