"""Bag-level scores: is each label present in each episode, at any time.

The event metrics of :mod:`skshapelet.metrics._classification` ask *when*; these
ask only *whether*: an episode (a bag, thesis §2) is a true positive of a label
when the label is among its labelled events and among its predicted ones. The
scores are scikit-learn's multilabel
:func:`~sklearn.metrics.precision_recall_fscore_support` on the episode-by-label
indicator matrices.
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np
import pandas as pd
from sklearn.metrics import precision_recall_fscore_support

from ..core._data import check_labels
from ._classification import (
    EventReport,
    check_label_list,
    check_zero_division,
)

__all__ = ["bag_precision_recall_fscore", "bag_report"]

_BAG_AVERAGES = (None, "macro", "micro", "weighted", "samples")


def _label_sets(y, name):
    """The label set of every episode of ``y`` (weak or timed form)."""
    if isinstance(y, (str, bytes)) or y is None:
        raise TypeError(f"{name} must be a sequence with one label set or event "
                        f"list per episode, got {y!r}")
    entries = list(y)
    try:
        return list(check_labels(entries, len(entries)).sets)
    except (TypeError, ValueError) as exc:
        message = str(exc).replace("y[", f"{name}[").replace("y ", f"{name} ", 1)
        raise type(exc)(message) from None


def _indicators(y_true, y_pred, labels):
    true = _label_sets(y_true, "y_true")
    pred = _label_sets(y_pred, "y_pred")
    if len(true) != len(pred):
        raise ValueError(f"y_true has {len(true)} episodes but y_pred has "
                         f"{len(pred)}; pass one entry per episode to both")
    labels = check_label_list(labels)
    if labels is None:
        labels = sorted(set().union(*true, *pred))
    elif len(set(labels)) != len(labels):  # pragma: no cover - checked above
        raise ValueError("labels has duplicated entries")
    code = {label: j for j, label in enumerate(labels)}

    def matrix(sets):
        out = np.zeros((len(sets), len(labels)), dtype=np.int8)
        for i, labs in enumerate(sets):
            for label in labs:
                j = code.get(label)
                if j is not None:
                    out[i, j] = 1
        return out

    return matrix(true), matrix(pred), labels


def bag_precision_recall_fscore(
    y_true,
    y_pred,
    *,
    labels: Iterable[str] | None = None,
    average: str | None = None,
    zero_division: float = 0.0,
):
    """Precision, recall, F1 and support of label presence per episode.

    A label is *present* in an episode when the episode has at least one
    event of it, at any time. For every label the episodes are counted like a
    binary classification: TP when it is present in both ``y_true`` and
    ``y_pred``, FP when only predicted, FN when only labelled. This is the
    bag-level view of thesis §4.1, beside the event-level
    :func:`~skshapelet.metrics.event_precision_recall_fscore`.

    Parameters
    ----------
    y_true : sequence
        Per episode, a set of labels or a list of ``(label, time)`` events.
    y_pred : sequence
        Same form (e.g. ``predict_labels`` or ``predict_events`` output).
    labels : list of str, optional
        Labels to score, in this order; by default the sorted union of the
        labels of ``y_true`` and ``y_pred``.
    average : {None, "macro", "micro", "weighted", "samples"}, default=None
        As :func:`sklearn.metrics.precision_recall_fscore_support` on the
        episode-by-label indicator matrices: None gives per-label arrays.
    zero_division : {0.0, 1.0, np.nan}, default=0.0
        Value of a ratio with a zero denominator (no warning).

    Returns
    -------
    precision, recall, fscore : float or ndarray of shape (n_labels,)
    support : ndarray of int of shape (n_labels,) or None
        Number of episodes where the label is present in ``y_true``; None
        when averaged.

    See Also
    --------
    bag_report : The per-label table.

    Examples
    --------
    >>> y_true = [{"A"}, {"A", "B"}, set()]
    >>> y_pred = [[("A", 1.0)], [("A", 2.0)], [("B", 0.5)]]
    >>> p, r, f, s = bag_precision_recall_fscore(y_true, y_pred)
    >>> p, r, s
    (array([1., 0.]), array([1., 0.]), array([2, 1]))
    >>> bag_precision_recall_fscore(y_true, y_pred, average="macro")[2]
    0.5
    """
    if average is not None and (not isinstance(average, str)
                                or average not in _BAG_AVERAGES):
        raise ValueError(f"average must be one of {list(_BAG_AVERAGES)}, got "
                         f"{average!r}")
    zero_division = check_zero_division(zero_division)
    true, pred, labels = _indicators(y_true, y_pred, labels)
    if not labels:
        if average is None:
            empty = np.zeros(0)
            return empty, empty.copy(), empty.copy(), np.zeros(0, dtype=np.int64)
        return zero_division, zero_division, zero_division, None
    p, r, f, s = precision_recall_fscore_support(
        true, pred, average=average, zero_division=zero_division)
    if average is None:
        return p, r, f, np.asarray(s, dtype=np.int64)
    return float(p), float(r), float(f), None


def bag_report(y_true, y_pred, *, labels: Iterable[str] | None = None,
               digits: int = 3) -> EventReport:
    """Per-label precision, recall and F1 of label presence per episode.

    Parameters
    ----------
    y_true, y_pred, labels
        See :func:`bag_precision_recall_fscore`; ``labels`` defaults to the
        sorted labels of ``y_true`` here (as :func:`~skshapelet.metrics.event_report`).
    digits : int, default=3
        Decimals of the ratios in ``str()``.

    Returns
    -------
    report : DataFrame
        Columns ``label``, ``#`` (episodes with the label), ``precision``,
        ``recall`` and ``F1``, one row per label and a ``macro avg`` row
        (total ``#``, unweighted means). ``str()`` prints a plain table.

    Examples
    --------
    >>> print(bag_report([{"A"}, {"A", "B"}, set()],
    ...                  [[("A", 1.0)], [("A", 2.0)], [("B", 0.5)]]))
    label      #  precision  recall     F1
    A          2      1.000   1.000  1.000
    B          1      0.000   0.000  0.000
    macro avg  3      0.500   0.500  0.500
    """
    if isinstance(digits, (bool, np.bool_)) or not isinstance(
            digits, (int, np.integer)) or digits < 0:
        raise ValueError(f"digits must be a non-negative integer, got {digits!r}")
    if labels is None:
        labels = sorted(set().union(*_label_sets(y_true, "y_true")))
    p, r, f, s = bag_precision_recall_fscore(y_true, y_pred, labels=labels)
    labels = list(labels)

    def mean(values):
        return float(np.mean(values)) if len(values) else np.nan

    report = EventReport({
        "label": pd.Series([*labels, "macro avg"], dtype=object),
        "#": np.append(s, s.sum()).astype(np.int64),
        "precision": np.append(p, mean(p)),
        "recall": np.append(r, mean(r)),
        "F1": np.append(f, mean(f)),
    })
    report.attrs["digits"] = int(digits)
    return report
