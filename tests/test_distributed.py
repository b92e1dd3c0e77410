"""Distributed model selection on dask through joblib (SPEC §3.1, §6; issue 6).

A ``dask.distributed.LocalCluster`` with two worker processes is started by the
module fixture. Under ``joblib.parallel_backend("dask")``:

- ``GridSearchCV`` gives the same ``cv_results_`` scores as a local run;
- the detector's own ``n_jobs`` work (candidate clustering, best match
  distances, per-episode detection) runs as tasks on the cluster, with the
  same result as locally.

Skipped when ``distributed`` (the ``skshapelet[distributed]`` extra) is not
installed.
"""

import logging

import joblib
import numpy as np
import pytest
from sklearn.model_selection import GridSearchCV, KFold

from skshapelet import Downsampler, WeakShapeletEventDetector
from skshapelet.datasets import make_wiping_episodes
from skshapelet.metrics import event_scorers, make_event_scorer
from skshapelet.pipeline import make_event_pipeline

distributed = pytest.importorskip("distributed")

pytestmark = pytest.mark.filterwarnings("ignore:label .* cannot be learned")

CHEAP = dict(max_length=20, n_lengths=1, max_dims=1, threshold=0.2, random_state=0)


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True,
        dashboard_address=None, silence_logs=logging.ERROR)
    client = distributed.Client(cluster)
    try:
        yield client
    finally:
        client.close()
        cluster.close()


@pytest.fixture(scope="module")
def data():
    return make_wiping_episodes(30, raw=False, random_state=0)


def task_names(stream):
    """Function names of the tasks a ``get_task_stream`` recorded."""
    return {str(record["key"]) for record in stream.data}


def score_columns(cv_results):
    return {k: v for k, v in cv_results.items() if "test_" in k}


def assert_same_cv_results(local, remote):
    a, b = score_columns(local), score_columns(remote)
    assert a.keys() == b.keys() and a
    for key in a:
        np.testing.assert_array_equal(a[key], b[key], err_msg=key)
    assert local["params"] == remote["params"]


def assert_same_shapelets(a, b):
    assert list(a.classes_) == list(b.classes_)
    for label in a.classes_:
        s, t = a.shapelets_[label], b.shapelets_[label]
        np.testing.assert_array_equal(s.values, t.values)
        assert (s.delta, s.channels, s.source_episode, s.source_start) == (
            t.delta, t.channels, t.source_episode, t.source_start)


def test_grid_search_on_dask_equals_local(client, data):
    X, y = data
    pipe = make_event_pipeline(Downsampler(25.0),
                               WeakShapeletEventDetector(**CHEAP))
    grid = {"weakshapeleteventdetector__threshold": [0.15, 0.25],
            "downsampler__method": ["decimate", "poly"]}

    def search(n_jobs):
        return GridSearchCV(pipe, grid, cv=KFold(2), scoring=event_scorers(),
                            refit="f1", n_jobs=n_jobs)

    local = search(None).fit(X, y)                  # sequential, this process
    with distributed.get_task_stream(client) as stream, \
            joblib.parallel_backend("dask"):
        remote = search(2).fit(X, y)
    assert any("fit_and_score" in name for name in task_names(stream))
    assert_same_cv_results(local.cv_results_, remote.cv_results_)
    assert remote.best_params_ == local.best_params_
    assert_same_shapelets(remote.best_estimator_[-1], local.best_estimator_[-1])


def test_grid_search_default_score_on_dask(client, data):
    X, y = data
    grid = {"max_length": [15, 20]}
    local = GridSearchCV(WeakShapeletEventDetector(**CHEAP), grid, cv=3).fit(X, y)
    with joblib.parallel_backend("dask"):
        remote = GridSearchCV(WeakShapeletEventDetector(**CHEAP), grid, cv=3,
                              n_jobs=-1).fit(X, y)
    assert_same_cv_results(local.cv_results_, remote.cv_results_)
    assert remote.score(X, y) == local.score(X, y)
    assert remote.score(X, y) == pytest.approx(
        make_event_scorer()(remote.best_estimator_, X, y))


def test_detector_n_jobs_uses_active_backend(client, data):
    X, y = data
    local = WeakShapeletEventDetector(**CHEAP, n_jobs=1).fit(X, y)
    workers = set(client.scheduler_info()["workers"])
    with joblib.parallel_backend("dask"):
        # nothing else runs in these blocks: every recorded task is the
        # detector's own joblib work (clustering and distance blocks in fit,
        # one batch of episodes per task in predict_events)
        with distributed.get_task_stream(client) as fit_stream:
            remote = WeakShapeletEventDetector(**CHEAP, n_jobs=2).fit(X, y)
        with distributed.get_task_stream(client) as predict_stream:
            events = remote.predict_events(X)
    for stream in (fit_stream, predict_stream):
        assert stream.data, "no task ran on the cluster"
        assert all(name.startswith("batch_of_") for name in task_names(stream))
        assert {record["worker"] for record in stream.data} <= workers
    assert_same_shapelets(remote, local)
    for a, b in zip(events, local.predict_events(X)):
        assert a == b


def test_detector_n_jobs_none_fits_on_the_cluster(client, data):
    # n_jobs=None means "the active backend's default" inside the block
    X, y = data
    with joblib.parallel_backend("dask"), \
            distributed.get_task_stream(client) as stream:
        remote = WeakShapeletEventDetector(**CHEAP).fit(X, y)
    assert stream.data
    assert_same_shapelets(remote, WeakShapeletEventDetector(**CHEAP).fit(X, y))
