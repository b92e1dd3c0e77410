"""scikit-learn ecosystem: Pipelines, searches, cross-validation, conventions (issue 6).

Small data and cheap detector settings keep the module fast: 40 task-frame
episodes (25 Hz) of the simulator, 12 raw ones (500 Hz) for the
preprocessing pipeline, one candidate length, one-channel shapelets, fixed
delta.
"""

import numpy as np
import pandas as pd
import pytest
from scipy.stats import uniform
from sklearn.base import BaseEstimator, TransformerMixin, clone, is_classifier
from sklearn.exceptions import NotFittedError
from sklearn.model_selection import (
    GridSearchCV,
    GroupKFold,
    KFold,
    RandomizedSearchCV,
    check_cv,
    cross_val_predict,
    cross_validate,
)
from sklearn.pipeline import Pipeline, make_pipeline
from sklearn.utils import get_tags
from sklearn.utils._param_validation import InvalidParameterError
from sklearn.utils.validation import check_is_fitted

from skshapelet import (
    Downsampler,
    GravityCompensator,
    NpNormalizer,
    OnlineEventDetector,
    TaskFrameTransformer,
    WeakShapeletEventDetector,
)
from skshapelet.datasets import make_wiping_episodes
from skshapelet.detect._online import OnlineStepError
from skshapelet.metrics import (
    event_precision_recall_fscore,
    event_scorers,
    make_event_scorer,
)
from skshapelet.pipeline import EventPipeline, make_event_pipeline

# labels absent from (or present in) every episode of a small training fold are
# skipped with a UserWarning by design; they are not what these tests check
pytestmark = pytest.mark.filterwarnings("ignore:label .* cannot be learned")

CHEAP = dict(max_length=20, n_lengths=1, max_dims=1, threshold=0.2, random_state=0)
FT = ["fx", "fy", "fz", "tx", "ty", "tz"]
RAW = FT + ["qx", "qy", "qz", "qw", "px", "py", "pz"]


def cheap_detector(**params):
    return WeakShapeletEventDetector(**{**CHEAP, **params})


def payload(episode):
    """The simulator's payload and sensor bias (drawn once per call, in attrs).

    A robot's payload is calibrated once, not in every CV fold; and the default
    calibration of ``GravityCompensator(mass=None)`` (the first 0.5 s of every
    episode) is wrong on the simulator's cut slide recordings, which start in
    contact.
    """
    a = episode.attrs
    return dict(mass=a["mass"], center_of_mass=a["center_of_mass"],
                bias=a["sensor_bias"])


def raw_pipeline(cls=EventPipeline, episode=None, **detector_params):
    if episode is None:
        episode = make_wiping_episodes(1, raw=True, random_state=1)[0][0]
    steps = [
        ("gravity", GravityCompensator(**payload(episode))),
        ("task", TaskFrameTransformer()),
        ("down", Downsampler(25.0)),
        ("detector", cheap_detector(**detector_params)),
    ]
    return cls(steps)


@pytest.fixture(scope="module")
def task_data():
    return make_wiping_episodes(40, raw=False, random_state=0)


@pytest.fixture(scope="module")
def raw_data():
    return make_wiping_episodes(12, raw=True, random_state=1)


@pytest.fixture(scope="module")
def fitted_raw_pipeline(raw_data):
    X, y = raw_data
    return raw_pipeline().fit(X, y)


def same_events(a, b):
    assert len(a) == len(b)
    for ea, eb in zip(a, b):
        assert [e[:2] for e in ea] == [e[:2] for e in eb]


class Gain(TransformerMixin, BaseEstimator):
    """Test-only causal transformer: multiplies every channel by ``gain``.

    It works on lists of DataFrames and offers ``stream_transform`` so that
    :class:`OnlineEventDetector` can run it sample by sample.
    """

    def __init__(self, gain=1.0):
        self.gain = gain

    def fit(self, X, y=None):
        self.feature_names_in_ = np.asarray(X[0].columns, dtype=object)
        self.n_features_in_ = len(self.feature_names_in_)
        return self

    def transform(self, X):
        check_is_fitted(self)
        return [x * self.gain for x in X]

    def get_feature_names_out(self, input_features=None):
        return self.feature_names_in_

    def stream_transform(self, values, times):
        return np.asarray(values) * self.gain


# ------------------------------------------------------------------- pipelines


def test_sklearn_pipeline_fit_predict_score(raw_data, fitted_raw_pipeline):
    X, y = raw_data
    pipe = raw_pipeline(Pipeline).fit(X, y)
    pred = pipe.predict(X)
    # predict of a plain Pipeline reaches the detector's predict = events
    assert pred.dtype == object and pred.shape == (len(X),)
    manual = pipe[-1].predict_events(pipe[:-1].transform(X))
    same_events(pred, manual)
    f1 = event_precision_recall_fscore(y, pred, average="macro")[2]
    assert pipe.score(X, y) == pytest.approx(f1)
    assert 0.0 < pipe.score(X, y) <= 1.0
    # EventPipeline fits the same model
    same_events(fitted_raw_pipeline.predict(X), pred)


def test_event_pipeline_exposes_event_methods(raw_data, fitted_raw_pipeline):
    X, y = raw_data
    pipe = fitted_raw_pipeline
    events = pipe.predict_events(X)
    same_events(events, pipe.predict(X))
    same_events(events, pipe[-1].predict_events(pipe[:-1].transform(X)))
    labels = pipe.predict_labels(X)
    assert list(labels) == [frozenset(e[0] for e in ev) for ev in events]
    # transform reaches the detector's shapelet transform
    assert pipe.transform(X).shape == (len(X), len(pipe[-1].classes_))
    # the sliced pipeline of transformers has no event methods
    assert isinstance(pipe[:-1], EventPipeline)
    assert not hasattr(pipe[:-1], "predict_events")
    assert not hasattr(pipe[:-1], "stream")
    with pytest.raises(AttributeError, match="predict_events"):
        pipe[:-1].predict_events(X)


def test_event_pipeline_stream_rejects_non_causal_steps(fitted_raw_pipeline):
    with pytest.raises(OnlineStepError, match="'task'.*cannot run online"):
        fitted_raw_pipeline.stream()


def test_event_pipeline_stream_equals_predict_events(task_data):
    X, y = task_data
    pipe = make_event_pipeline(Gain(2.0), cheap_detector(sigma_min=0.5)).fit(X, y)
    online = pipe.stream()
    assert isinstance(online, OnlineEventDetector)
    batch = pipe.predict_events(X[:3])
    assert sum(map(len, batch)) > 0
    for episode, expected in zip(X[:3], batch):
        online.reset()
        got = []
        for start in range(0, len(episode), 17):       # chunks of 17 samples
            got += online.update(episode.iloc[start:start + 17])
        got += online.flush()
        got.sort(key=lambda e: (e[1], e[0]))
        assert [e[:3] for e in got] == [e[:3] for e in expected]


def test_make_event_pipeline_names_like_make_pipeline():
    steps = [Downsampler(), Downsampler(12.5), cheap_detector()]
    ours = make_event_pipeline(*steps, verbose=True)
    theirs = make_pipeline(*steps)
    assert isinstance(ours, EventPipeline)
    assert [n for n, _ in ours.steps] == [n for n, _ in theirs.steps]
    assert ours.verbose is True


def test_event_pipeline_passthrough_final_step():
    pipe = EventPipeline([("down", Downsampler()), ("final", "passthrough")])
    assert not hasattr(pipe, "predict_events")


# ------------------------------------------------------------ model selection


def test_grid_search_detector_and_transformer_params_event_scorer(raw_data):
    X, y = raw_data
    grid = {"down__method": ["decimate", "poly"],
            "detector__threshold": [0.15, 0.25]}
    search = GridSearchCV(raw_pipeline(), grid, scoring=make_event_scorer(),
                          cv=KFold(2), n_jobs=2, refit=True).fit(X, y)
    scores = search.cv_results_["mean_test_score"]
    assert scores.shape == (4,) and np.all((scores >= 0) & (scores <= 1))
    assert search.best_params_ == search.cv_results_["params"][
        int(np.argmax(scores))]
    # refit: the best pipeline refitted on all data, still an EventPipeline
    best = search.best_estimator_
    assert isinstance(best, EventPipeline)
    assert best.get_params()["down__method"] == search.best_params_["down__method"]
    same_events(search.predict(X), best.predict_events(X))
    expected = clone(raw_pipeline()).set_params(**search.best_params_).fit(X, y)
    same_events(best.predict_events(X), expected.predict_events(X))


def test_grid_search_default_score_equals_event_f1(task_data):
    X, y = task_data
    grid = {"threshold": [0.15, 0.25], "max_length": [15, 20]}
    default = GridSearchCV(cheap_detector(), grid, cv=3, n_jobs=2).fit(X, y)
    scored = GridSearchCV(cheap_detector(), grid, cv=3,
                          scoring=make_event_scorer("f1", dt_max=2.0)).fit(X, y)
    np.testing.assert_allclose(default.cv_results_["mean_test_score"],
                               scored.cv_results_["mean_test_score"])
    assert default.best_params_ == scored.best_params_
    assert default.score(X, y) == pytest.approx(default.best_estimator_.score(X, y))


def test_randomized_search(task_data):
    X, y = task_data
    pipe = make_event_pipeline(Downsampler(25.0), cheap_detector(max_length=10))
    search = RandomizedSearchCV(
        pipe,
        {"weakshapeleteventdetector__threshold": uniform(0.1, 0.2),
         "weakshapeleteventdetector__metric": ["euclidean", "manhattan"],
         "downsampler__target_rate": [25.0, 12.5]},
        n_iter=3, cv=3, n_jobs=2, random_state=0, scoring=make_event_scorer(),
    ).fit(X, y)
    params = search.cv_results_["params"]
    assert len(params) == 3
    assert all(0.1 <= p["weakshapeleteventdetector__threshold"] <= 0.3
               for p in params)
    best = search.best_estimator_
    assert best[-1].threshold == search.best_params_[
        "weakshapeleteventdetector__threshold"]
    assert best[0].target_rate == search.best_params_["downsampler__target_rate"]
    # same draws, same scores on a second run
    again = clone(search).fit(X, y)
    np.testing.assert_array_equal(again.cv_results_["mean_test_score"],
                                  search.cv_results_["mean_test_score"])


def test_multimetric_search_refit_f1(task_data):
    X, y = task_data
    search = GridSearchCV(cheap_detector(), {"threshold": [0.1, 0.2, 0.3]},
                          scoring=event_scorers(), refit="f1", cv=3,
                          n_jobs=2).fit(X, y)
    res = search.cv_results_
    for metric in ("precision", "recall", "f1"):
        assert f"mean_test_{metric}" in res
        assert np.all((res[f"mean_test_{metric}"] >= 0)
                      & (res[f"mean_test_{metric}"] <= 1))
    assert search.best_index_ == int(np.argmin(res["rank_test_f1"]))
    assert search.best_score_ == pytest.approx(res["mean_test_f1"][search.best_index_])
    # the refit scorer is the f1 one
    f1 = event_precision_recall_fscore(y, search.predict(X), average="macro")[2]
    assert search.score(X, y) == pytest.approx(f1)


def test_cross_validate_return_estimator(task_data):
    X, y = task_data
    cv = KFold(4)
    res = cross_validate(cheap_detector(), X, y, cv=cv, scoring=event_scorers(),
                         return_estimator=True, return_train_score=True)
    assert len(res["estimator"]) == 4
    assert len({id(e) for e in res["estimator"]}) == 4
    for est, (train, test), f1 in zip(res["estimator"], cv.split(X),
                                      res["test_f1"]):
        check_is_fitted(est)
        X_test = [X[i] for i in test]
        y_test = [y[i] for i in test]
        assert est.score(X_test, y_test) == pytest.approx(f1)
        # each estimator saw its training fold only
        refit = cheap_detector().fit([X[i] for i in train], [y[i] for i in train])
        same_events(est.predict_events(X_test), refit.predict_events(X_test))
    assert np.all(res["train_f1"] >= 0)


def test_cross_val_predict_event_lists(task_data):
    X, y = task_data
    model = make_event_pipeline(Gain(1.0), cheap_detector())
    cv = KFold(4)
    # predict returns the events; cross_val_predict only accepts the methods
    # predict, predict_proba, predict_log_proba and decision_function
    pred = cross_val_predict(model, X, y, cv=cv)
    # an object array of per-episode event lists, in the order of X
    assert isinstance(pred, np.ndarray) and pred.dtype == object
    assert pred.shape == (len(X),)
    assert all(isinstance(ev, list) for ev in pred)
    for train, test in cv.split(X):
        fold = clone(model).fit([X[i] for i in train], [y[i] for i in train])
        same_events(pred[test], fold.predict_events([X[i] for i in test]))
    # and it feeds the event metrics directly
    p, r, f, s = event_precision_recall_fscore(y, pred, average="macro")
    assert 0 <= f <= 1


def test_cross_val_predict_with_no_events():
    # every fold predicts no event at all: still a 1-D object array of lists
    rng = np.random.RandomState(0)
    X = [rng.normal(0, 0.01, (60, 1)) for _ in range(6)]
    y = [{"a"} if i % 2 else set() for i in range(6)]
    det = WeakShapeletEventDetector(max_length=10, n_lengths=1, threshold=1e-9,
                                    sigma_min=1.0, random_state=0)
    with pytest.warns(UserWarning):
        pred = cross_val_predict(det, X, y, cv=3)
    assert pred.dtype == object and pred.shape == (6,)
    assert all(ev == [] for ev in pred)


def test_group_kfold(task_data):
    X, y = task_data
    groups = np.arange(len(X)) // 5                     # 8 "recording days"
    res = cross_validate(cheap_detector(), X, y, groups=groups, cv=GroupKFold(4),
                         return_indices=True, return_estimator=True)
    for train, test in zip(res["indices"]["train"], res["indices"]["test"]):
        assert not set(groups[train]) & set(groups[test])
        assert len(set(groups[test])) == 2
    assert res["test_score"].shape == (4,)
    search = GridSearchCV(cheap_detector(), {"threshold": [0.15, 0.25]},
                          cv=GroupKFold(4)).fit(X, y, groups=groups)
    np.testing.assert_allclose(
        search.cv_results_["split0_test_score"][1],
        cross_validate(cheap_detector(threshold=0.25), X, y, groups=groups,
                       cv=GroupKFold(4))["test_score"][0])


def test_not_a_classifier_so_folds_are_not_stratified(task_data):
    X, y = task_data
    det = cheap_detector()
    assert not is_classifier(det)
    assert isinstance(check_cv(3, y, classifier=is_classifier(det)), KFold)
    assert not is_classifier(make_event_pipeline(Downsampler(), det))


# ------------------------------------------------------------ params and clone


def test_clone_and_params_round_trip():
    pipe = make_event_pipeline(
        GravityCompensator(mass=1.0, center_of_mass=(0.0, 0.0, 0.05)),
        TaskFrameTransformer(direction=(1.0, 0.0)),
        Downsampler(25.0, method="poly"),
        cheap_detector(normalizer=NpNormalizer(p=2, sigma_min=0.3)),
    )
    params = pipe.get_params(deep=True)
    for key in ("weakshapeleteventdetector__threshold",
                "weakshapeleteventdetector__normalizer__p",
                "downsampler__method", "gravitycompensator__mass"):
        assert key in params
    assert params["weakshapeleteventdetector__normalizer__sigma_min"] == 0.3

    cloned = clone(pipe)
    assert cloned is not pipe
    assert cloned.named_steps["weakshapeleteventdetector"] is not pipe[-1]
    cloned_params = cloned.get_params(deep=True)
    for key, value in params.items():
        if not isinstance(value, BaseEstimator) and key != "steps":
            assert np.all(cloned_params[key] == value), key

    # nested set_params, two levels deep, and replacing a step
    cloned.set_params(weakshapeleteventdetector__normalizer__p=1,
                      weakshapeleteventdetector__metric="manhattan",
                      downsampler=Downsampler(12.5))
    assert cloned[-1].normalizer.p == 1
    assert cloned[-1].metric == "manhattan"
    assert cloned.named_steps["downsampler"].target_rate == 12.5
    assert pipe[-1].normalizer.p == 2            # the original is untouched
    assert pipe.named_steps["downsampler"].target_rate == 25.0


@pytest.mark.parametrize("estimator", [
    cheap_detector(sigma_min={"f": 0.3, "t": 0.05}, extrema_window=5),
    GravityCompensator(mass=1.0, center_of_mass=(0.0, 0.0, 0.05)),
    TaskFrameTransformer(direction=(1.0, 0.0), keep_pose=True),
    Downsampler(12.5, source_rate=25.0),
    NpNormalizer(p=1, sigma_min=0.2),
], ids=lambda e: type(e).__name__)
def test_get_set_params_round_trip(estimator):
    params = estimator.get_params(deep=False)
    rebuilt = type(estimator)(**params)
    assert rebuilt.get_params(deep=False) == params
    assert clone(estimator).get_params(deep=False) == params
    assert estimator.set_params(**params) is estimator


def test_clone_of_fitted_is_unfitted(task_data):
    X, y = task_data
    det = cheap_detector().fit(X, y)
    fresh = clone(det)
    with pytest.raises(NotFittedError):
        fresh.predict_events(X)


# ------------------------------------------------------- sklearn conventions


@pytest.mark.parametrize("estimator, params", [
    (WeakShapeletEventDetector(), {"metric": "cosine"}),
    (WeakShapeletEventDetector(), {"threshold": -0.1}),
    (WeakShapeletEventDetector(), {"threshold": "otsu"}),
    (WeakShapeletEventDetector(), {"max_length": 1}),
    (WeakShapeletEventDetector(), {"n_lengths": 0}),
    (WeakShapeletEventDetector(), {"max_dims": 2.5}),
    (WeakShapeletEventDetector(), {"cluster_radius": "large"}),
    (WeakShapeletEventDetector(), {"sampling_rate": 0}),
    (WeakShapeletEventDetector(), {"normalizer": "n2"}),
    (WeakShapeletEventDetector(), {"sigma_min": "median"}),
    (Downsampler(), {"method": "fft"}),
    (Downsampler(), {"target_rate": -1.0}),
    (Downsampler(), {"irregular": "drop"}),
    (GravityCompensator(), {"mass": 0.0}),
    (GravityCompensator(), {"bias": "zero"}),
    (TaskFrameTransformer(), {"direction": "forward"}),
    (TaskFrameTransformer(), {"keep_pose": "yes"}),
    (NpNormalizer(), {"p": 0}),
], ids=lambda v: type(v).__name__ if isinstance(v, BaseEstimator) else str(v))
def test_invalid_parameters(task_data, raw_data, estimator, params):
    X, y = raw_data if not isinstance(estimator, WeakShapeletEventDetector) \
        else task_data
    if isinstance(estimator, NpNormalizer):
        X = np.zeros((2, 5, 1))
    est = clone(estimator).set_params(**params)
    name = next(iter(params))
    with pytest.raises(InvalidParameterError, match=f"'{name}' parameter of "
                       f"{type(estimator).__name__} must be"):
        est.fit(X[:3], y[:3])


def test_invalid_parameter_inside_pipeline(task_data):
    X, y = task_data
    pipe = make_event_pipeline(Gain(), cheap_detector())
    pipe.set_params(weakshapeleteventdetector__metric="cosine")
    with pytest.raises(InvalidParameterError, match="'metric' parameter"):
        pipe.fit(X, y)
    with pytest.raises(InvalidParameterError, match="'steps' parameter"):
        EventPipeline(steps="not a list").fit(X, y)


def test_sklearn_tags():
    det = get_tags(WeakShapeletEventDetector())
    assert det.input_tags.three_d_array and not det.input_tags.two_d_array
    assert det.target_tags.required
    assert det.requires_fit and not det.non_deterministic
    assert det.estimator_type is None            # not a classifier (SPEC §3.1)
    for transformer in (GravityCompensator(), TaskFrameTransformer(), Downsampler()):
        tags = get_tags(transformer)
        assert tags.transformer_tags is not None
        assert tags.input_tags.three_d_array and not tags.input_tags.two_d_array
        assert not tags.target_tags.required and tags.requires_fit
    norm = get_tags(NpNormalizer())
    assert norm.input_tags.two_d_array and not norm.requires_fit
    # EventPipeline: input kinds of the first step, target of the detector
    pipe = get_tags(make_event_pipeline(Downsampler(), WeakShapeletEventDetector()))
    assert pipe.input_tags.three_d_array and not pipe.input_tags.two_d_array
    assert pipe.target_tags.required


def test_not_fitted_errors(task_data):
    X, y = task_data
    det = cheap_detector()
    with pytest.raises(NotFittedError):
        check_is_fitted(det)
    for method in ("predict", "predict_events", "predict_labels", "transform",
                   "stream", "get_feature_names_out"):
        with pytest.raises(NotFittedError):
            getattr(det, method)(*([X] if method not in ("stream",
                                   "get_feature_names_out") else []))
    with pytest.raises(NotFittedError):
        det.score(X, y)
    for transformer in (GravityCompensator(), TaskFrameTransformer(), Downsampler()):
        with pytest.raises(NotFittedError):
            transformer.transform(X)
    pipe = make_event_pipeline(Gain(), cheap_detector())
    with pytest.raises(NotFittedError):
        check_is_fitted(pipe)
    for method in ("predict", "predict_events", "predict_labels", "stream"):
        with pytest.raises(NotFittedError):
            getattr(pipe, method)(*([X] if method != "stream" else []))
    pipe.fit(X, y)
    check_is_fitted(pipe)
    check_is_fitted(pipe[-1])


def test_n_features_in_and_feature_names_in(task_data, raw_data,
                                            fitted_raw_pipeline):
    X, y = task_data
    det = cheap_detector().fit(X, y)
    assert det.n_features_in_ == 6
    assert list(det.feature_names_in_) == FT
    assert det.feature_names_in_.dtype == object
    # numpy input gets default channel names
    arrays = [x.to_numpy() for x in X]
    det_np = cheap_detector().fit(arrays, y)
    assert list(det_np.feature_names_in_) == FT
    two = [a[:, :2] for a in arrays]
    assert list(cheap_detector().fit(two, y).feature_names_in_) == ["ch0", "ch1"]
    # DataFrame columns are matched by name, in any order; a missing one raises
    shuffled = [x[FT[::-1]] for x in X]
    same_events(det.predict_events(shuffled), det.predict_events(X))
    with pytest.raises(ValueError, match="missing.*'tz'"):
        det.predict_events([x[FT[:5]] for x in X])
    # a pipeline reports its first step's input
    assert fitted_raw_pipeline.n_features_in_ == 13
    assert list(fitted_raw_pipeline.feature_names_in_) == RAW
    assert list(fitted_raw_pipeline[-1].feature_names_in_) == FT
    assert list(fitted_raw_pipeline[:-1].get_feature_names_out()) == FT


def test_set_output_pandas_transformers():
    rng = np.random.RandomState(0)
    X = rng.normal(size=(3, 100, 2))
    down = Downsampler(25.0, source_rate=50.0).fit(X)
    assert isinstance(down.transform(X), np.ndarray)
    out = down.set_output(transform="pandas").transform(X)
    assert isinstance(out, list) and all(isinstance(o, pd.DataFrame) for o in out)
    assert list(out[0].columns) == ["ch0", "ch1"]
    assert out[0].index.name == "time"
    np.testing.assert_allclose(out[0].index[:3], [0.0, 0.04, 0.08])
    assert isinstance(down.set_output(transform="default").transform(X), np.ndarray)
    # clone keeps the output configuration
    assert isinstance(clone(down.set_output(transform="pandas")).fit_transform(X),
                      list)
    with pytest.raises(ValueError, match="'default' or 'pandas'"):
        Downsampler().set_output(transform="polars")


def _bumps_at_50_hz():
    rng = np.random.RandomState(1)
    bump = np.sin(np.linspace(0, np.pi, 24)) * 3
    X, y = [], []
    for i in range(16):
        x = rng.normal(0, 0.05, (200, 1))
        if i % 2:
            x[60 + 4 * i:84 + 4 * i, 0] += bump
        X.append(x)
        y.append({"bump"} if i % 2 else set())
    return X, y


def _bump_detector():
    return WeakShapeletEventDetector(max_length=12, n_lengths=1, sigma_min=0.2,
                                     random_state=0)


@pytest.mark.parametrize("make", [make_event_pipeline, make_pipeline])
def test_set_output_pandas_event_pipeline(make):
    # numpy episodes in, pandas between the steps: the detector then reads the
    # time index, and events are unchanged; in skshapelet's EventPipeline and
    # in a plain scikit-learn Pipeline
    X, y = _bumps_at_50_hz()
    base = make(Downsampler(25.0, source_rate=50.0), _bump_detector())
    plain = clone(base).fit(X, y)
    pandas = clone(base).set_output(transform="pandas")
    assert pandas[0].get_params() == plain[0].get_params()
    pandas.fit(X, y)
    assert isinstance(pandas[:-1].transform(X)[0], pd.DataFrame)
    assert not isinstance(plain[:-1].transform(X)[0], pd.DataFrame)
    # (predict returns the events; a plain Pipeline has no predict_events)
    same_events(pandas.predict(X), plain.predict(X))
    assert sum(map(len, plain.predict(X))) > 0
