"""One machine, one BLAS library: the same model bits whatever n_jobs and the
BLAS thread count (docs/reliability.md, "Which results are bitwise equal").

`.ci/run` runs this file again with ``OPENBLAS_CORETYPE=Haswell`` and with
``OPENBLAS_NUM_THREADS=1``: OpenBLAS's Haswell kernels round a float32 product
differently with its shape and its thread count, which the package must not
let through into a model.
"""

import numpy as np
import pytest
from threadpoolctl import threadpool_info, threadpool_limits

from skshapelet import WeakShapeletEventDetector
from skshapelet.core import _distance, _parallel
from skshapelet.core._distance import BmdPlan, bmd_block, bmd_chunks
from skshapelet.core._parallel import one_blas_thread, run_tasks, with_one_blas_thread

from ._synthetic import make_toy_events

CHEAP = dict(max_length=20, n_lengths=2, max_dims=2, random_state=0)


def _blas_threads():
    return [i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"]


def _same_model(a, b):
    assert list(a.classes_) == list(b.classes_)
    for lab in a.classes_:
        sa, sb = a.shapelets_[lab], b.shapelets_[lab]
        np.testing.assert_array_equal(sa.values, sb.values)
        assert (sa.channels, sa.delta, sa.info_gain, sa.quality, sa.source_episode,
                sa.source_start) == (sb.channels, sb.delta, sb.info_gain,
                                     sb.quality, sb.source_episode, sb.source_start)
    assert a.sigma_min_.tolist() == b.sigma_min_.tolist()


@pytest.fixture(scope="module")
def toy():
    return make_toy_events(40, seed=3)


@pytest.fixture
def forced(monkeypatch):
    """n_jobs=2 always uses two workers, and the episodes make several chunks."""
    monkeypatch.setattr(_parallel, "MIN_PARALLEL_EPISODES", 0)
    monkeypatch.setattr(_parallel, "idle_cores", lambda: 2)
    monkeypatch.setattr(_distance, "BMD_CHUNK_WINDOWS", 700)


@pytest.mark.parametrize("threshold", ["kde", 0.3])
def test_model_does_not_depend_on_n_jobs_or_blas_threads(toy, forced, threshold):
    X, y = toy
    assert len(bmd_chunks([x.to_numpy() for x in X], 10)) > 3
    params = dict(CHEAP, threshold=threshold)
    ref = WeakShapeletEventDetector(**params).fit(X, y)
    with threadpool_limits(limits=2, user_api="blas"):
        two_threads = WeakShapeletEventDetector(**params).fit(X, y)
        workers = WeakShapeletEventDetector(**params, n_jobs=2).fit(X, y)
    with threadpool_limits(limits=1, user_api="blas"):
        one_thread = WeakShapeletEventDetector(**params, n_jobs=2).fit(X, y)
    for other in (two_threads, workers, one_thread):
        _same_model(ref, other)
    assert list(ref.predict_events(X)) == list(workers.predict_events(X))


def test_screened_search_does_not_depend_on_n_jobs(toy, forced):
    X, y = toy
    params = dict(CHEAP, screen_size=16, screen_top_k=4)
    _same_model(WeakShapeletEventDetector(**params).fit(X, y),
                WeakShapeletEventDetector(**params, n_jobs=2).fit(X, y))


def test_fit_leaves_the_callers_blas_threads_alone(toy):
    X, y = toy
    before = _blas_threads()
    with threadpool_limits(limits=2, user_api="blas"):
        inside = _blas_threads()
        WeakShapeletEventDetector(**CHEAP).fit(X[:12], y[:12])
        assert _blas_threads() == inside
    assert _blas_threads() == before


def test_one_blas_thread_inside_tasks_and_fit():
    with threadpool_limits(limits=2, user_api="blas"):
        with one_blas_thread():
            assert set(_blas_threads()) == {1}
        # every task runs with one thread, in this process as in a worker
        from joblib import delayed
        assert set(run_tasks([delayed(_blas_threads)()])[0]) == {1}
        assert set(with_one_blas_thread(_blas_threads)()) == {1}


@pytest.mark.parametrize("sizes", [[5, 9, 30, 2, 2, 60, 1, 7], [200], [12] * 30])
@pytest.mark.parametrize("limit", [1, 10, 25, 64])
def test_bmd_chunks_of_whole_chunks_are_those_chunks(monkeypatch, sizes, limit):
    monkeypatch.setattr(_distance, "BMD_CHUNK_WINDOWS", limit)
    episodes = [np.zeros((n + 4, 1)) for n in sizes]
    chunks = bmd_chunks(episodes, 5)
    assert chunks[0][0] == 0 and chunks[-1][1] == len(episodes)
    assert all(b > a for a, b in chunks)
    assert all(b1 == a2 for (_, b1), (a2, _) in zip(chunks, chunks[1:]))
    for i in range(len(chunks)):
        for j in range(i + 1, len(chunks) + 1):
            start = chunks[i][0]
            sub = bmd_chunks(episodes[start:chunks[j - 1][1]], 5)
            assert [(a + start, b + start) for a, b in sub] == chunks[i:j]


def test_bmd_block_in_chunks_equals_one_call(monkeypatch):
    """A task made of whole chunks computes the products of one call."""
    rng = np.random.RandomState(0)
    episodes = [rng.normal(size=(n, 3)) for n in rng.randint(30, 90, size=25)]
    centers = np.stack([e[5:15] for e in episodes[:6]])[:, :, [0, 2]]
    centers = centers - centers.mean(axis=1, keepdims=True)
    centers /= np.linalg.norm(centers, axis=1, keepdims=True)
    plan = BmdPlan([((0, 2), centers)], "euclidean")
    monkeypatch.setattr(_distance, "BMD_CHUNK_WINDOWS", 300)
    sigma = np.full(3, 0.1)
    whole = bmd_block(episodes, plan, 10, 2, sigma)[0]
    parts = np.concatenate([bmd_block(episodes[a:b], plan, 10, 2, sigma)[0]
                            for a, b in bmd_chunks(episodes, 10)], axis=1)
    np.testing.assert_array_equal(parts, whole)
