"""Parameters, labels and persistence that used to give silently wrong answers
(issue 26): each is now the right answer, a warning or a clear error."""

import enum
import pickle
import warnings

import numpy as np
import pandas as pd
import pytest
from sklearn.utils._param_validation import InvalidParameterError

from skshapelet import WeakShapeletEventDetector
from skshapelet.core._persistence import load_model, model_format, save_model

from ._synthetic import make_toy_events

CHEAP = dict(max_length=20, n_lengths=1, max_dims=1, random_state=0)
COLUMNS = ["fz", "fx", "fy", "tx", "ty", "tz"]  # not sorted


@pytest.fixture(scope="module")
def toy():
    return make_toy_events(16, seed=0)


@pytest.fixture(scope="module")
def model(toy):
    X, y = toy
    return WeakShapeletEventDetector(**CHEAP).fit(X, y)


# ------------------------------------------------------------- fitted values
@pytest.mark.parametrize("name,value", [("metric", "manhattan"),
                                        ("metric", "angular")])
def test_prediction_uses_the_fitted_values(toy, name, value):
    X, y = toy
    det = WeakShapeletEventDetector(**CHEAP).fit(X, y)
    ref = [list(e) for e in det.predict_events(X[:6])]
    ref_stream = det.stream()
    det.set_params(**{name: value})
    with pytest.warns(UserWarning, match=f"{name}=.* was set after fit"):
        assert [list(e) for e in det.predict_events(X[:6])] == ref
    with pytest.warns(UserWarning, match="was set after fit"):
        online = det.stream()
    events = online.update(X[1]) + online.flush()
    expect = ref_stream.update(X[1]) + ref_stream.flush()
    assert events == expect


# ---------------------------------------------------------------- booleans
@pytest.mark.parametrize("name", ["threshold", "sampling_rate", "working_rate",
                                  "cluster_radius", "extrema_window", "sigma_min",
                                  "max_length", "n_lengths", "screen_size"])
@pytest.mark.parametrize("value", [True, False, np.True_])
def test_bools_are_not_numbers(toy, name, value):
    X, y = toy
    det = WeakShapeletEventDetector(**CHEAP).set_params(**{name: value})
    with pytest.raises(InvalidParameterError, match=name):
        det.fit(X, y)


@pytest.mark.parametrize("stamp", [True, False, np.True_, [True]])
def test_bool_timestamps_are_refused(model, toy, stamp):
    X, _ = toy
    online = model.stream()
    with pytest.raises(TypeError, match="bool"):
        online.update(X[0].to_numpy()[0], stamp)
    assert online.n_samples_seen_ == 0


@pytest.mark.parametrize("bad", [-1, 0, "x", np.nan, True, None])
def test_one_gap_tolerance_rule_for_batch_and_stream(model, toy, bad):
    X, _ = toy
    if bad is None:  # the default works in both
        model.predict_events(X[:1], gap_tolerance=None)
        model.stream(gap_tolerance=None)
        return
    with pytest.raises(ValueError, match="gap_tolerance must be a positive"):
        model.predict_events(X[:1], gap_tolerance=bad)
    with pytest.raises(ValueError, match="gap_tolerance must be a positive"):
        model.stream(gap_tolerance=bad)


def test_extrema_window_inf_means_global_extrema(toy):
    X, y = toy
    a = WeakShapeletEventDetector(**CHEAP, extrema_window=np.inf).fit(X, y)
    b = WeakShapeletEventDetector(**CHEAP, extrema_window=None).fit(X, y)
    assert [s.delta for s in a.shapelets_.values()] == [
        s.delta for s in b.shapelets_.values()]


# ------------------------------------------------------------------ sigma_min
def test_sigma_min_array_follows_the_users_column_order(toy):
    X, y = toy
    reordered = [x[COLUMNS] for x in X]
    sigma = [0.5, 0.01, 0.02, 0.03, 0.04, 0.05]
    det = WeakShapeletEventDetector(**CHEAP, sigma_min=sigma).fit(reordered, y)
    assert list(det.feature_names_in_) == COLUMNS
    assert det.sigma_min_.tolist() == sigma


@pytest.mark.parametrize("order", [COLUMNS, sorted(COLUMNS), COLUMNS[::-1]])
def test_sigma_min_series_is_read_by_name(toy, order):
    X, y = toy
    values = dict(zip(COLUMNS, [0.5, 0.01, 0.02, 0.03, 0.04, 0.05]))
    series = pd.Series({c: values[c] for c in order})
    det = WeakShapeletEventDetector(**CHEAP, sigma_min=series).fit(X, y)
    assert dict(zip(det.feature_names_in_, det.sigma_min_)) == values


@pytest.mark.parametrize("shape", [(6, 1), (1, 6), (2, 3)])
def test_sigma_min_of_the_wrong_shape_says_so(toy, shape):
    X, y = toy
    det = WeakShapeletEventDetector(**CHEAP, sigma_min=np.full(shape, 0.1))
    with pytest.raises(ValueError, match=rf"shape \({shape[0]}, {shape[1]}\).*"
                                         r"one value per channel, shape \(6,\)"):
        det.fit(X, y)


# --------------------------------------------------------------------- labels
@pytest.mark.parametrize("y_pair", [
    ({1}, {"1"}), ({np.int64(7)}, {"7"}), ([(1, 1.0)], [("1", 1.0)]),
    ({"1", 1}, set())])
def test_int_and_str_label_collision_is_named(toy, y_pair):
    X, _ = toy
    y = list(y_pair) + [set()] * (len(X) - 2)
    with pytest.raises(ValueError, match="would merge into one label"):
        WeakShapeletEventDetector(**CHEAP).fit(X, y)


def test_metric_labels_collision_is_named(model, toy):
    from skshapelet.metrics import event_precision_recall_fscore

    X, y = toy
    with pytest.raises(ValueError, match="would merge"):
        event_precision_recall_fscore(y[:2], y[:2], labels=["1", 1])


class Kind(str, enum.Enum):
    BUMP = "bump"
    STEP = "step"


def test_str_enum_labels_become_plain_strings_and_load(tmp_path, toy):
    X, y = toy
    names = {"bump": Kind.BUMP, "step": Kind.STEP}
    y_enum = [[(names.get(lab, lab), t) for lab, t in ev] for ev in y]
    det = WeakShapeletEventDetector(**CHEAP).fit(X, y_enum)
    assert all(type(c) is str for c in det.classes_)
    assert "bump" in det.classes_
    path = save_model(det, tmp_path / "m.joblib")
    assert load_model(tmp_path / "m.joblib", trust_pickle=True).classes_.tolist() \
        == det.classes_.tolist()
    assert path == "joblib"
    pytest.importorskip("skops.io")
    save_model(det, tmp_path / "m.skops")
    loaded = load_model(tmp_path / "m.skops")
    assert loaded.classes_.tolist() == det.classes_.tolist()


# ---------------------------------------------------------------- persistence
@pytest.mark.parametrize("name,fmt", [("m.skops", "joblib"), ("m.joblib", "skops"),
                                      ("m.pkl", "skops"), ("m.pickle", "skops")])
def test_format_contradicting_the_suffix_is_refused(tmp_path, model, name, fmt):
    with pytest.raises(ValueError, match="suffix"):
        model_format(name, fmt)
    with pytest.raises(ValueError, match="suffix"):
        save_model(model, tmp_path / name, format=fmt)
    assert not (tmp_path / name).exists()


@pytest.mark.parametrize("name,fmt", [("m.bin", "joblib"), ("m.skops", "skops"),
                                      ("m.joblib", "joblib"), ("model", "joblib")])
def test_format_without_conflict(name, fmt):
    assert model_format(name, fmt) == fmt


@pytest.mark.parametrize("flag", ["no", "yes", "False", 1, 0, None, [True]])
def test_trust_pickle_must_be_a_bool(tmp_path, model, flag):
    path = tmp_path / "m.joblib"
    save_model(model, path)
    with pytest.raises(TypeError, match="trust_pickle must be True or False"):
        load_model(path, trust_pickle=flag)
    assert load_model(path, trust_pickle=np.True_).classes_.tolist() == \
        model.classes_.tolist()


def test_cli_fit_refuses_a_pickle_named_skops(tmp_path, toy):
    from skshapelet.cli._main import main

    X, y = toy
    folder = tmp_path / "eps"
    folder.mkdir()
    rows = []
    for i, (x, ev) in enumerate(zip(X[:8], y[:8])):
        x.to_csv(folder / f"e{i}.csv")
        rows += [{"episode": f"e{i}", "label": lab, "time": t} for lab, t in ev]
    pd.DataFrame(rows).to_csv(tmp_path / "labels.csv", index=False)
    code = main(["fit", str(folder), "--labels", str(tmp_path / "labels.csv"),
                 "-o", str(tmp_path / "m.skops"), "--format", "joblib"])
    assert code == 2
    assert not (tmp_path / "m.skops").exists()


def test_stream_pickles_and_resumes_with_the_same_events(model, toy):
    X, _ = toy
    x = X[3]
    ref = model.stream()
    expect = ref.update(x) + ref.flush()
    online = model.stream()
    head = []
    for i in range(70):
        head += online.update(x.to_numpy()[i])
    blob = pickle.dumps(online)
    tail = []
    for copy in (online, pickle.loads(blob)):
        rest = []
        for v in x.to_numpy()[70:]:
            rest += copy.update(v)
        tail.append(rest + copy.flush())
    assert tail[0] == tail[1]
    assert [e[:3] for e in head + tail[1]] == [e[:3] for e in expect]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        pickle.loads(pickle.dumps(model.stream()))
