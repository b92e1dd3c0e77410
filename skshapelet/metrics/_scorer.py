"""Event-aware scorers for ``GridSearchCV`` and ``cross_validate`` (thesis §4.1).

The scorers are ordinary scikit-learn scorers made with
:func:`sklearn.metrics.make_scorer`. They ask the estimator for
``predict_events`` and fall back to ``predict`` (a ``Pipeline`` has no
``predict_events``, but its ``predict`` reaches the detector's, which returns the
same events), so they pickle and run in joblib worker processes like any
built-in scorer, and a multi-metric ``scoring`` dict predicts only once.
"""

from __future__ import annotations

from sklearn.metrics import make_scorer

from ..core._config import DEFAULT_DT_MAX
from ..core._data import check_events
from ._classification import (
    check_average,
    check_dt_max,
    check_matching,
    count_matches,
    default_labels,
    scores_of,
)

__all__ = ["EVENT_SCORERS", "event_scorers", "make_event_scorer"]

_METRICS = {"precision": 0, "recall": 1, "f1": 2}

#: Estimator methods a scorer tries, first available wins.
RESPONSE_METHODS = ("predict_events", "predict")


def _event_score(y_true, y_pred, *, metric, average, dt_max, matching,
                 classes=()) -> float:
    """Score function of the event scorers: one averaged event-aware metric.

    The labels averaged over are those of ``y_true``, of ``y_pred`` and the
    estimator's ``classes``: in a fold without some label, that label's false
    alarms still count.
    """
    true = check_events(y_true, "y")
    pred = check_events(y_pred, "the predicted events")
    if len(true) != len(pred):
        raise ValueError(
            f"the estimator predicted events for {len(pred)} episodes but y has "
            f"{len(true)} entries"
        )
    labels = default_labels(true, pred, classes)
    counts = count_matches(true, pred, dt_max=dt_max, matching=matching, labels=labels)
    return scores_of(counts, average, 0.0)[_METRICS[metric]]


def _estimator_classes(estimator) -> tuple:
    """The labels an estimator can predict: its ``classes_``, if it has them."""
    try:
        classes = getattr(estimator, "classes_", None)
    except (AttributeError, TypeError):  # e.g. a Pipeline whose last step has none
        classes = None
    if classes is None:
        return ()
    return tuple(str(c) for c in classes)


_SklearnScorer = type(make_scorer(_event_score))


class _EventScorer(_SklearnScorer):
    """scikit-learn's scorer, with the estimator's ``classes_`` in the labels.

    A plain :func:`~sklearn.metrics.make_scorer` scorer only sees ``y_true``
    and the predictions; this subclass also passes the estimator's
    ``classes_`` to the score function. It stays a scikit-learn scorer, so a
    multi-metric ``scoring`` dict still predicts only once.
    """

    def _score(self, method_caller, estimator, X, y_true, **kwargs):
        return super()._score(method_caller, estimator, X, y_true,
                              classes=_estimator_classes(estimator), **kwargs)


def make_event_scorer(
    metric: str = "f1",
    average: str = "macro",
    dt_max: float = DEFAULT_DT_MAX,
    matching: str = "greedy",
):
    """Make a scorer ``scorer(estimator, X, y)`` of event-aware precision, recall or F1.

    The scorer predicts events with ``estimator.predict_events(X)`` (or
    ``estimator.predict(X)`` when there is no ``predict_events``, e.g. on a
    ``Pipeline``), matches them to the timed labels ``y`` and returns
    :func:`event_precision_recall_fscore` averaged over the labels of ``y``,
    of the predictions and of the estimator's ``classes_`` (a label absent
    from a cross-validation fold still counts its false alarms).
    It works as ``scoring=`` of ``GridSearchCV``, ``cross_validate`` and
    ``cross_val_score``, also with ``n_jobs > 1``.

    Parameters
    ----------
    metric : {"f1", "precision", "recall"}, default="f1"
        The score to return (greater is better).
    average : {"macro", "micro", "weighted"}, default="macro"
        How to average over the labels (see
        :func:`event_precision_recall_fscore`).
    dt_max : float, default=2.0
        Tolerance in seconds: a match needs ``|t_pred - t_true| < dt_max``.
    matching : {"greedy", "optimal"}, default="greedy"
        Thesis Alg. 7, or the one-to-one assignment with the most true
        positives (see :func:`match_events`).

    Returns
    -------
    scorer : callable
        A picklable scikit-learn scorer with the signature
        ``scorer(estimator, X, y)``. ``y`` must be the timed form, one list of
        ``(label, time_seconds)`` events per episode; label sets alone raise
        a ``ValueError``.

    See Also
    --------
    event_scorers : Precision, recall and F1 scorers for multi-metric scoring.
    event_precision_recall_fscore : The metric behind the scorer.

    Examples
    --------
    A toy detector that reports event ``"peak"`` at the maximum of each
    episode's first channel, ``shift`` seconds late:

    >>> import numpy as np
    >>> from sklearn.base import BaseEstimator
    >>> from sklearn.model_selection import GridSearchCV
    >>> class PeakDetector(BaseEstimator):
    ...     def __init__(self, shift=0.0):
    ...         self.shift = shift
    ...     def fit(self, X, y=None):
    ...         return self
    ...     def predict_events(self, X):
    ...         return [[("peak", np.argmax(x[:, 0]) / 25.0 + self.shift)]
    ...                 for x in X]
    >>> rng = np.random.default_rng(0)
    >>> X = rng.normal(size=(8, 100, 1))
    >>> y = [[("peak", np.argmax(x[:, 0]) / 25.0)] for x in X]
    >>> scorer = make_event_scorer(dt_max=0.5)
    >>> search = GridSearchCV(PeakDetector(), {"shift": [-1.0, 0.2, 3.0]},
    ...                       scoring=scorer, cv=2).fit(X, y)
    >>> search.best_params_, float(search.best_score_)
    ({'shift': 0.2}, 1.0)
    >>> scorer(PeakDetector(shift=3.0), X, y)
    0.0
    """
    if not isinstance(metric, str) or metric not in _METRICS:
        raise ValueError(f"metric must be one of {list(_METRICS)}, got {metric!r}")
    if average is None:
        raise ValueError(
            "average=None gives one score per label; a scorer needs one number: "
            "use 'macro', 'micro' or 'weighted'"
        )
    average = check_average(average)
    dt_max = check_dt_max(dt_max)
    matching = check_matching(matching)
    scorer = make_scorer(
        _event_score,
        response_method=RESPONSE_METHODS,
        metric=metric,
        average=average,
        dt_max=dt_max,
        matching=matching,
    )
    event_scorer = _EventScorer.__new__(_EventScorer)
    event_scorer.__dict__.update(scorer.__dict__)
    return event_scorer


def event_scorers(
    dt_max: float = DEFAULT_DT_MAX,
    *,
    average: str = "macro",
    matching: str = "greedy",
) -> dict:
    """Precision, recall and F1 event scorers for multi-metric ``scoring=``.

    Parameters
    ----------
    dt_max : float, default=2.0
        Tolerance in seconds: a match needs ``|t_pred - t_true| < dt_max``.
    average : {"macro", "micro", "weighted"}, default="macro"
        How to average over the labels.
    matching : {"greedy", "optimal"}, default="greedy"
        Thesis Alg. 7, or the one-to-one assignment with the most true
        positives.

    Returns
    -------
    scorers : dict
        ``{"precision": ..., "recall": ..., "f1": ...}`` of
        :func:`make_event_scorer` scorers. scikit-learn calls
        ``predict_events`` once for all three.

    See Also
    --------
    make_event_scorer : One of these scorers.

    Examples
    --------
    >>> import numpy as np
    >>> from sklearn.model_selection import cross_validate
    >>> from sklearn.base import BaseEstimator
    >>> class Constant(BaseEstimator):  # predicts event "a" at 1 s everywhere
    ...     def fit(self, X, y=None):
    ...         return self
    ...     def predict_events(self, X):
    ...         return [[("a", 1.0)] for _ in X]
    >>> X = np.zeros((4, 10, 1))
    >>> y = [[("a", 1.5)], [("a", 9.0)], [("a", 1.0)], []]
    >>> res = cross_validate(Constant(), X, y, cv=2, scoring=event_scorers())
    >>> res["test_precision"], res["test_recall"]
    (array([0.5, 0.5]), array([0.5, 1. ]))
    """
    return {
        metric: make_event_scorer(metric, average=average, dt_max=dt_max,
                                  matching=matching)
        for metric in _METRICS
    }


#: Ready ``scoring=`` dict of macro event precision, recall and F1, dt_max = 2 s.
EVENT_SCORERS = event_scorers()
