"""Run tasks through joblib only when workers make them faster.

Every parallel loop of the package goes through :func:`run_tasks`. It

- runs the tasks in the calling process when joblib would use one worker,
  when the work is small (fewer episodes than a measured size: below it, the
  cost of sending episodes to the workers and their results back exceeds the
  gain), or when the machine has no idle core for a second worker (the
  one-minute load average; several busy processes on a small machine), all
  three for joblib's default process backend only: an explicitly chosen
  backend (``joblib.parallel_config(backend="dask")``, threads, ...) is always
  honoured with the requested ``n_jobs``;
- reuses one :class:`joblib.Parallel` (one worker pool, one decision) across
  the phases of a fit inside :func:`worker_pool`;
- reports progress through :mod:`skshapelet.core._progress` for ``verbose > 0``
  and never passes ``verbose`` to joblib (no "Done 1 tasks" lines, none of
  joblib 1.6's ``_pre_dispatch_amount`` warnings).

The tasks and their order never depend on the decision, so neither do the
results: callers draw their seeds up front and cut their work into tasks that
do not depend on ``n_jobs`` at all. BLAS (float32 matrix products of the
learning kernels) rounds differently with the shape of a product and with its
number of threads, so every task runs with one BLAS thread
(:func:`one_blas_thread`), in the calling process as in a worker, and a fit
runs entirely with one BLAS thread (:func:`with_one_blas_thread`): a model
is then the same bits whatever ``n_jobs`` and ``OPENBLAS_NUM_THREADS`` are
(see ``docs/reliability.md``).

The sizes below come from ``benchmarks/bench_fit.py``; the command and its
figures are in ``docs/tuning.md``.
"""

from __future__ import annotations

import contextvars
import functools
import os
import threading
from contextlib import contextmanager

from joblib import Parallel, cpu_count, delayed, effective_n_jobs
from joblib.parallel import BACKENDS, get_active_backend
from threadpoolctl import ThreadpoolController

from ._progress import fit_progress

__all__ = ["MIN_PARALLEL_EPISODES", "MIN_PARALLEL_PREDICT_EPISODES", "idle_cores",
           "one_blas_thread", "run_tasks", "with_one_blas_thread",
           "worker_count", "worker_pool"]

#: A fit's phases use workers from this many training episodes on (below it
#: two workers did not pay on 2 cores, see ``docs/tuning.md``).
MIN_PARALLEL_EPISODES = 300
#: Prediction (a few milliseconds per episode) uses workers from this many
#: episodes on (see ``docs/tuning.md``).
MIN_PARALLEL_PREDICT_EPISODES = 500

_SEQUENTIAL = "sequential"
#: The pool of the enclosing :func:`worker_pool` (a Parallel or _SEQUENTIAL)
#: and its owner (process id, thread id).
_ACTIVE_POOL: contextvars.ContextVar = contextvars.ContextVar(
    "skshapelet_worker_pool", default=None)


#: The BLAS libraries of this process (found once: scanning them costs about
#: a millisecond, limiting them through the controller a few microseconds).
_CONTROLLER: dict = {}


@contextmanager
def one_blas_thread():
    """Run the body with one BLAS thread (restored afterwards).

    A float32 matrix product may round differently with its number of BLAS
    threads (OpenBLAS with ``OPENBLAS_CORETYPE=Haswell`` does), so the
    learning kernels always use one thread: the parallelism comes from joblib.

    Examples
    --------
    >>> with one_blas_thread():
    ...     pass
    """
    pid = os.getpid()
    controller = _CONTROLLER.get(pid)
    if controller is None:
        controller = _CONTROLLER[pid] = ThreadpoolController()
    with controller.limit(limits=1, user_api="blas"):
        yield


def with_one_blas_thread(method):
    """Decorate ``method`` to run inside :func:`one_blas_thread`.

    Examples
    --------
    >>> @with_one_blas_thread
    ... def double(x):
    ...     return 2 * x
    >>> double(3)
    6
    """
    @functools.wraps(method)
    def wrapper(*args, **kwargs):
        with one_blas_thread():
            return method(*args, **kwargs)
    return wrapper


def _call_with_one_blas_thread(func, args, kwargs):
    with one_blas_thread():
        return func(*args, **kwargs)


def idle_cores() -> int:
    """Cores not busy with other processes, from the one-minute load average.

    The calling process is assumed to be one of the busy ones (it is running),
    so a load of 1 on a 2-core machine leaves 2 cores for it.
    """
    cpus = cpu_count()
    try:
        load = os.getloadavg()[0]
    except (OSError, AttributeError):  # not available on this platform
        return cpus
    return max(1, min(cpus, int(cpus - max(0.0, load - 1.0) + 0.5)))


def _default_process_backend() -> bool:
    backend, _ = get_active_backend()
    return type(backend) is BACKENDS.get("loky")


def worker_count(n_jobs, n_episodes=None, *, min_episodes=None) -> int:
    """The number of workers :func:`run_tasks` uses for ``n_jobs``.

    Parameters
    ----------
    n_jobs : int or None
        As in joblib (None: the active backend's default, usually 1).
    n_episodes : int or None
        Episodes the work covers; below ``min_episodes`` one worker.
    min_episodes : int or None
        None: :data:`MIN_PARALLEL_EPISODES`.

    Returns
    -------
    n_workers : int
        1 means: run in the calling process.

    Examples
    --------
    >>> worker_count(None)
    1
    >>> worker_count(2, n_episodes=10)
    1
    """
    n = effective_n_jobs(n_jobs)
    if n == 1 or not _default_process_backend():
        return n
    if min_episodes is None:
        min_episodes = MIN_PARALLEL_EPISODES
    if n_episodes is not None and n_episodes < min_episodes:
        return 1
    return min(n, idle_cores())


def _pool_here():
    """The enclosing worker_pool's pool, if this thread of this process owns it.

    A context variable can travel with tasks that a backend (e.g. dask) runs
    elsewhere; only the thread that entered :func:`worker_pool` uses its pool.
    """
    active = _ACTIVE_POOL.get()
    if active is None:
        return None
    pool, owner = active
    return pool if owner == (os.getpid(), threading.get_ident()) else None


def _sequential(tasks):
    for func, args, kwargs in tasks:
        yield _call_with_one_blas_thread(func, args, kwargs)


def _reported(results, progress):
    try:
        for res in results:
            progress.update()
            yield res
    finally:
        progress.close()


def run_tasks(tasks, *, n_jobs=None, verbose=0, desc="tasks", total=None,
              n_episodes=None, min_episodes=None, generator=False):
    """Run ``delayed`` tasks in order, in parallel only when it pays.

    Parameters
    ----------
    tasks : iterable of tuple
        ``joblib.delayed(func)(*args, **kwargs)`` items.
    n_jobs : int or None, default=None
    verbose : int, default=0
        Progress lines on stderr (:func:`skshapelet.core._progress.fit_progress`).
    desc : str, default="tasks"
        What the tasks compute, for the progress lines.
    total : int or None, default=None
        Number of tasks (for the ETA when ``tasks`` is a generator).
    n_episodes, min_episodes : int or None
        See :func:`worker_count`.
    generator : bool, default=False
        Return a generator of the results (in task order) instead of a list
        (e.g. to report each result as it comes).

    Returns
    -------
    results : list or generator

    Examples
    --------
    >>> from joblib import delayed
    >>> run_tasks(delayed(pow)(2, k) for k in range(4))
    [1, 2, 4, 8]
    """
    if total is None and hasattr(tasks, "__len__"):
        total = len(tasks)
    label = desc if n_episodes is None else f"{desc} ({n_episodes} episodes)"
    progress = fit_progress(verbose, label, total)
    pool = _pool_here()  # inside worker_pool: its decision and workers
    if pool is None:
        n = worker_count(n_jobs, n_episodes, min_episodes=min_episodes)
        pool = _SEQUENTIAL if n == 1 else Parallel(n_jobs=n, return_as="generator")
    if pool is _SEQUENTIAL:
        results = _sequential(tasks)
    else:  # a worker may have several BLAS threads (loky: cores / n_jobs)
        results = pool(delayed(_call_with_one_blas_thread)(func, args, kwargs)
                       for func, args, kwargs in tasks)
    if progress.enabled:
        results = _reported(results, progress)
    return results if generator else list(results)


@contextmanager
def worker_pool(n_jobs, n_episodes=None, *, min_episodes=None):
    """One decision and one worker pool for every :func:`run_tasks` inside.

    The phases of a fit run one after another; inside this context they share
    one :class:`joblib.Parallel` (its workers stay up between the phases) or
    all run in the calling process, as :func:`worker_count` decides once.

    Examples
    --------
    >>> from joblib import delayed
    >>> with worker_pool(2, n_episodes=1000):
    ...     a = run_tasks(delayed(abs)(v) for v in (-1, 2))
    ...     b = run_tasks(delayed(abs)(v) for v in (-3,))
    >>> a, b
    ([1, 2], [3])
    """
    n = worker_count(n_jobs, n_episodes, min_episodes=min_episodes)
    owner = (os.getpid(), threading.get_ident())
    if n == 1:
        token = _ACTIVE_POOL.set((_SEQUENTIAL, owner))
        try:
            yield _SEQUENTIAL
        finally:
            _ACTIVE_POOL.reset(token)
        return
    with Parallel(n_jobs=n, return_as="generator") as parallel:
        token = _ACTIVE_POOL.set((parallel, owner))
        try:
            yield parallel
        finally:
            _ACTIVE_POOL.reset(token)

