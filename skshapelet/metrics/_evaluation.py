"""Out-of-fold event predictions: K-fold cross-validation that keeps the events.

:func:`cross_validate_events` fits a clone of an estimator on every training
fold and predicts (and optionally streams) the test fold, so that every episode
gets the events of a model that did not see it (thesis §4.1: random 10-fold
CV). scikit-learn's ``cross_val_predict`` cannot do this: it concatenates
arrays, while events are per-episode lists. The folds' warnings are recorded,
also in worker processes, and returned, for the caller to give once.
"""

from __future__ import annotations

import time
import warnings
from dataclasses import dataclass, field

from joblib import delayed
from sklearn.base import clone
from sklearn.model_selection import KFold

from ..core._parallel import run_tasks

__all__ = ["CrossValidation", "cross_validate_events"]


@dataclass(frozen=True)
class CrossValidation:
    """What :func:`cross_validate_events` returns."""

    #: Out-of-fold predicted events of every episode.
    y_pred: list
    #: Seconds of every fold's fit.
    fit_times: list
    #: The model of the last fold.
    last_estimator: object = field(repr=False)
    #: Per fold, the ``(category, message)`` of every warning it gave.
    warnings: list = field(repr=False)
    #: With ``stream=True``: the out-of-fold streamed events ``(label, time,
    #: distance, delay)`` of every episode, else None.
    y_stream: list | None = field(default=None, repr=False)


def _streamed(model, episodes):
    """The events of every episode streamed through ``model``, with delays."""
    online = model.stream()
    out = []
    for episode in episodes:
        out.append(online.update(episode) + online.flush())
    return out


def _fold(estimator, X, y, train, test, fit_labels, stream=False):
    est = clone(estimator)
    y_train = [y[i] for i in train]
    if fit_labels is not None:
        y_train = fit_labels(y_train, train)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        t0 = time.perf_counter()
        est.fit([X[i] for i in train], y_train)
        fit_time = time.perf_counter() - t0
        pred = est.predict([X[i] for i in test])  # events; Pipelines too
        streamed = _streamed(est, [X[i] for i in test]) if stream else None
    found = [(w.category, str(w.message)) for w in caught]
    return test, list(pred), fit_time, est, streamed, found


def cross_validate_events(estimator, X, y, *, cv=10, n_jobs=None, fit_labels=None,
                          progress=None, stream=False) -> CrossValidation:
    """K-fold predictions of every episode and the fit time of every fold.

    Parameters
    ----------
    estimator : estimator or Pipeline whose ``predict`` returns events
    X : list of episodes
    y : list of timed events
    cv : int or cross-validation splitter, default=10
        An int: a shuffled :class:`~sklearn.model_selection.KFold` seeded 0;
        else any splitter with ``split(X)`` and ``get_n_splits(X)``.
    n_jobs : int or None, default=None
        Folds run in parallel through :func:`skshapelet.core._parallel.run_tasks`.
    fit_labels : callable or None, default=None
        ``fit_labels(y_train, train)`` gives the labels a fold fits with (e.g.
        a few events timed, the rest weak); None: ``y``'s.
    progress : Progress or None, default=None
        Advanced once per finished fold (with its fit time).
    stream : bool, default=False
        Also stream every test episode through its fold's model
        (``CrossValidation.y_stream``).

    Returns
    -------
    result : CrossValidation

    Examples
    --------
    >>> from skshapelet import WeakShapeletEventDetector
    >>> from skshapelet.datasets import make_wiping_episodes
    >>> X, y = make_wiping_episodes(30, raw=False, random_state=0)
    >>> det = WeakShapeletEventDetector(threshold=0.2, random_state=0)
    >>> res = cross_validate_events(det, X, y, cv=2)
    >>> len(res.y_pred), len(res.fit_times)
    (30, 2)
    """
    if isinstance(cv, int):
        cv = KFold(cv, shuffle=True, random_state=0)
    n_splits = cv.get_n_splits(X)
    results = []
    try:
        for r in run_tasks((delayed(_fold)(estimator, X, y, train, test, fit_labels,
                                           stream) for train, test in cv.split(X)),
                           n_jobs=n_jobs, total=n_splits, generator=True):
            results.append(r)
            if progress is not None:
                progress.update(note=f"fit {r[2]:.1f} s")
    finally:
        if progress is not None:
            progress.close()
    y_pred = [None] * len(X)
    y_stream = [None] * len(X) if stream else None
    for test, pred, _, _, streamed, _ in results:
        for k, (i, p) in enumerate(zip(test, pred)):
            y_pred[i] = p
            if stream:
                y_stream[i] = streamed[k]
    return CrossValidation(y_pred, [r[2] for r in results], results[-1][3],
                           [r[5] for r in results], y_stream)
