import os

import joblib
import numpy as np
import pytest
from joblib import delayed

from skshapelet import WeakShapeletEventDetector
from skshapelet.core import _parallel
from skshapelet.core._parallel import (
    MIN_PARALLEL_EPISODES,
    idle_cores,
    run_tasks,
    worker_count,
    worker_pool,
)

from ._synthetic import make_toy_events

CHEAP = dict(max_length=20, n_lengths=2, max_dims=2, random_state=0)


@pytest.fixture
def forced(monkeypatch):
    """No size or load rule: n_jobs=2 always uses two workers."""
    monkeypatch.setattr(_parallel, "MIN_PARALLEL_EPISODES", 0)
    monkeypatch.setattr(_parallel, "idle_cores", lambda: 2)


def _pid(_):
    return os.getpid()


def test_sequential_below_the_size_and_without_idle_cores(monkeypatch):
    monkeypatch.setattr(os, "getloadavg", lambda: (0.0, 0.0, 0.0))
    monkeypatch.setattr(_parallel, "cpu_count", lambda: 2)
    assert idle_cores() == 2
    assert worker_count(None) == 1
    assert worker_count(1, n_episodes=10**6) == 1
    assert worker_count(2, n_episodes=MIN_PARALLEL_EPISODES - 1) == 1
    assert worker_count(2, n_episodes=MIN_PARALLEL_EPISODES) == 2
    assert worker_count(2, n_episodes=50, min_episodes=10) == 2
    # one other busy process on 2 cores: not worth a second worker
    monkeypatch.setattr(os, "getloadavg", lambda: (2.0, 2.0, 2.0))
    assert idle_cores() == 1 and worker_count(2, n_episodes=10**6) == 1
    monkeypatch.setattr(os, "getloadavg", lambda: (1.2, 1.0, 1.0))
    assert worker_count(-1, n_episodes=10**6) == 2


def test_explicit_backend_is_honoured(monkeypatch):
    monkeypatch.setattr(os, "getloadavg", lambda: (50.0, 50.0, 50.0))
    with joblib.parallel_config(backend="threading", n_jobs=2):
        assert worker_count(None, n_episodes=1) == 2
        pids = run_tasks((delayed(_pid)(k) for k in range(4)), n_episodes=1)
    assert pids == [os.getpid()] * 4  # threads of this process
    assert worker_count(2, n_episodes=1) == 1


def test_results_in_order_sequential_and_parallel(forced):
    tasks = [delayed(pow)(2, k) for k in range(7)]
    assert run_tasks(tasks) == [2**k for k in range(7)]
    assert run_tasks(tasks, n_jobs=2) == [2**k for k in range(7)]
    gen = run_tasks(iter(tasks), n_jobs=2, generator=True)
    assert not isinstance(gen, list) and list(gen) == [2**k for k in range(7)]


def test_worker_pool_reuses_one_pool_across_calls(forced):
    with worker_pool(2, n_episodes=10) as pool:
        assert isinstance(pool, joblib.Parallel)
        first = set(run_tasks(delayed(_pid)(k) for k in range(6)))
        second = set(run_tasks(delayed(_pid)(k) for k in range(6)))
        assert _parallel._pool_here() is pool
    assert os.getpid() not in first | second
    assert first & second  # the same worker processes
    assert _parallel._pool_here() is None
    # a sequential decision holds for every call inside
    with worker_pool(2, n_episodes=10, min_episodes=100):
        assert set(run_tasks(delayed(_pid)(k) for k in range(3))) == {os.getpid()}


def test_a_pool_serves_only_the_thread_that_opened_it(forced):
    import contextvars
    import threading

    seen = {}
    with worker_pool(2, n_episodes=10) as pool:
        ctx = contextvars.copy_context()  # as a backend may carry it along

        def elsewhere():
            seen["pool"] = ctx.run(_parallel._pool_here)
            seen["pids"] = ctx.run(run_tasks, [delayed(_pid)(0)])

        t = threading.Thread(target=elsewhere)
        t.start()
        t.join()
        assert _parallel._pool_here() is pool
    assert seen["pool"] is None and seen["pids"] == [os.getpid()]


def test_verbose_shows_our_progress_and_none_of_joblibs(forced, capfd):
    X, y = make_toy_events(40, seed=0)
    WeakShapeletEventDetector(**CHEAP, n_jobs=2, verbose=10).fit(X, y)
    captured = capfd.readouterr()
    text = captured.out + captured.err
    assert "[skshapelet] candidates and clustering" in text
    assert "[skshapelet] best match distances (40 episodes)" in text
    assert "ETA" in text
    assert "Parallel(" not in text and "Done" not in text
    assert "_pre_dispatch_amount" not in text
    WeakShapeletEventDetector(**CHEAP, n_jobs=2, verbose=0).fit(X, y)
    captured = capfd.readouterr()
    assert "[skshapelet]" not in captured.out + captured.err


def test_predict_on_workers_equals_sequential(forced, monkeypatch):
    # fits on workers: tests/test_reliability_determinism.py
    from skshapelet.detect import _detector

    monkeypatch.setattr(_detector, "MIN_PARALLEL_PREDICT_EPISODES", 0)
    X, y = make_toy_events(40, seed=1)
    det = WeakShapeletEventDetector(**CHEAP).fit(X, y)
    seq = list(det.predict_events(X))
    assert list(det.set_params(n_jobs=2).predict_events(X)) == seq
    np.testing.assert_array_equal(det.transform(X),
                                  det.set_params(n_jobs=None).transform(X))


def test_small_predictions_stay_in_process(monkeypatch):
    X, y = make_toy_events(30, seed=0)
    det = WeakShapeletEventDetector(**CHEAP).fit(X, y)

    def no_workers(*a, **k):
        raise AssertionError("workers started for a small prediction")

    monkeypatch.setattr(_parallel, "Parallel", no_workers)
    det.set_params(n_jobs=2)
    assert len(det.predict_events(X)) == 30
