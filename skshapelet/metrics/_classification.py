"""Event-aware precision, recall and F1 of timed event predictions (thesis §4.1).

The public functions validate ``y_true``/``y_pred`` with
:func:`skshapelet.core._data.check_events`, flatten them into arrays and hand those to
the matching kernels of :mod:`skshapelet.metrics._matching`.
"""

from __future__ import annotations

import numbers
from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np
import pandas as pd

from ..core._config import DEFAULT_DT_MAX
from ..core._data import check_events, check_label_names
from ._latency import detection_latency
from ._matching import match_greedy, match_optimal

__all__ = [
    "EventReport",
    "event_precision_recall_fscore",
    "event_report",
    "match_events",
]

_MATCHERS = {"greedy": match_greedy, "optimal": match_optimal}
_AVERAGES = (None, "macro", "micro", "weighted")


# ----------------------------------------------------------------- validation


def check_dt_max(dt_max) -> float:
    if isinstance(dt_max, (bool, np.bool_)) or not isinstance(
        dt_max, (numbers.Real, np.number)
    ):
        raise TypeError(f"dt_max must be a number of seconds, got {dt_max!r}")
    dt_max = float(dt_max)
    if not dt_max > 0:  # also rejects NaN
        raise ValueError(f"dt_max must be positive (seconds), got {dt_max!r}")
    return dt_max


def check_matching(matching) -> str:
    if not isinstance(matching, str) or matching not in _MATCHERS:
        raise ValueError(
            f"matching must be one of {sorted(_MATCHERS)}, got {matching!r}"
        )
    return matching


def check_average(average) -> str | None:
    if average is not None and (
        not isinstance(average, str) or average not in _AVERAGES
    ):
        raise ValueError(
            f"average must be one of {list(_AVERAGES)}, got {average!r}"
        )
    return average


def check_zero_division(zero_division) -> float:
    if isinstance(zero_division, (numbers.Real, np.number)) and not isinstance(
        zero_division, (bool, np.bool_)
    ):
        value = float(zero_division)
        if value in (0.0, 1.0) or np.isnan(value):
            return value
    raise ValueError(
        f"zero_division must be 0.0, 1.0 or np.nan, got {zero_division!r}"
    )


def check_label_list(labels) -> list[str] | None:
    if labels is None:
        return None
    out = check_label_names(labels, "labels")
    if len(set(out)) != len(out):
        dup = sorted({x for x in out if out.count(x) > 1})
        raise ValueError(f"labels has duplicated entries {dup}")
    return out


def _check_pair(y_true, y_pred, true_name="y_true", pred_name="y_pred"):
    """Validate both event lists and their lengths; return them sorted by time."""
    true = check_events(y_true, true_name)
    pred = check_events(y_pred, pred_name)
    if len(true) != len(pred):
        raise ValueError(
            f"{true_name} has {len(true)} episodes but {pred_name} has "
            f"{len(pred)}; pass one event list per episode to both"
        )
    return true, pred


# ------------------------------------------------------------------- matching


@dataclass(frozen=True)
class _Counts:
    """Matching result per label (internal)."""

    labels: list
    tp: np.ndarray
    fp: np.ndarray
    fn: np.ndarray
    dt: list  # per label: float array of pred - true, by (episode, true time)


def _flatten(events, code_of: dict):
    """Episode, label code and time arrays of validated events.

    Labels not yet in ``code_of`` get new codes after the existing ones.
    """
    lengths = np.fromiter(map(len, events), dtype=np.intp, count=len(events))
    n = int(lengths.sum())
    episode = np.repeat(np.arange(len(events), dtype=np.intp), lengths)
    code = np.fromiter(
        (code_of.setdefault(label, len(code_of)) for ev in events for label, _ in ev),
        dtype=np.intp,
        count=n,
    )
    time = np.fromiter((t for ev in events for _, t in ev), dtype=np.float64,
                       count=n)
    return episode, code, time


def default_labels(true, pred, extra=()) -> list:
    """The labels evaluated by default: the sorted union of true and predicted.

    As in scikit-learn's classification metrics, a label that is only
    predicted is evaluated too, so its false alarms count (thesis Fig. 4.1,
    case 2). ``extra`` adds further labels (the scorers add the estimator's
    ``classes_``, so that a cross-validation fold without a label still
    reports that label's false positives).

    Examples
    --------
    >>> default_labels([[("b", 1.0)]], [[("a", 2.0)]], extra=["c"])
    ['a', 'b', 'c']
    """
    found = {label for ev in true for label, *_ in ev}
    found.update(label for ev in pred for label, *_ in ev)
    found.update(str(label) for label in extra)
    return sorted(found)


def count_matches(true, pred, *, dt_max, matching, labels) -> _Counts:
    """Match validated events and count TP, FP, FN per label."""
    if labels is None:
        labels = default_labels(true, pred)
    n_labels = len(labels)
    code_of = {label: i for i, label in enumerate(labels)}
    t_ep, t_code, t_time = _flatten(true, code_of)
    p_ep, p_code, p_time = _flatten(pred, code_of)
    # Events of labels outside the report cannot change its rows.
    keep_t, keep_p = t_code < n_labels, p_code < n_labels
    t_ep, t_code, t_time = t_ep[keep_t], t_code[keep_t], t_time[keep_t]
    p_ep, p_code, p_time = p_ep[keep_p], p_code[keep_p], p_time[keep_p]

    true_index, pred_index = _MATCHERS[matching](
        t_ep * n_labels + t_code, t_time, p_ep * n_labels + p_code, p_time, dt_max
    )
    matched_code = t_code[true_index]
    order = np.lexsort((true_index, matched_code))
    matched_code = matched_code[order]
    dt = p_time[pred_index[order]] - t_time[true_index[order]]

    tp = np.bincount(matched_code, minlength=n_labels).astype(np.int64)
    n_true = np.bincount(t_code, minlength=n_labels).astype(np.int64)
    n_pred = np.bincount(p_code, minlength=n_labels).astype(np.int64)
    dts = np.split(dt, np.cumsum(tp)[:-1]) if n_labels else []
    return _Counts(list(labels), tp, n_pred - tp, n_true - tp, dts)


def _dt_stats(dts) -> tuple[np.ndarray, np.ndarray]:
    mean = np.array([d.mean() if d.size else np.nan for d in dts], dtype=float)
    std = np.array([d.std() if d.size else np.nan for d in dts], dtype=float)
    return mean, std


def match_events(
    y_true,
    y_pred,
    *,
    dt_max: float = DEFAULT_DT_MAX,
    matching: str = "greedy",
    labels: Iterable[str] | None = None,
) -> pd.DataFrame:
    """Match predicted events to labelled ones and count TP, FP and FN per label.

    Episodes and labels are evaluated separately: a prediction can only match a
    labelled event of the same label in the same episode, and only when their
    time difference is strictly less than ``dt_max`` (thesis §4.1).

    Parameters
    ----------
    y_true : sequence of list of (str, float)
        The labelled events of every episode, ``(label, time_seconds)`` tuples;
        fields after the first two are ignored.
    y_pred : sequence of list of (str, float)
        The predicted events, same form and length (e.g. the object array of
        ``predict_events``).
    dt_max : float, default=2.0
        Tolerance in seconds: a match needs ``|t_pred - t_true| < dt_max``.
    matching : {"greedy", "optimal"}, default="greedy"
        ``"greedy"`` is thesis Alg. 7: every labelled event, in time order,
        takes its nearest prediction of its label if that is within ``dt_max``
        and closer than the labelled event the prediction already accounts
        for (which then loses it); each prediction accounts for at most one
        labelled event. ``"optimal"`` is the one-to-one assignment with the most
        true positives and, among those, the smallest total ``|dt|``.
    labels : list of str, optional
        The labels to report, in this order. By default the sorted union of
        the labels of ``y_true`` and ``y_pred`` (as in scikit-learn): a label
        that is only predicted gets a row with its false positives.

    Returns
    -------
    result : DataFrame
        One row per label with the columns ``label``, ``tp``, ``fp``, ``fn``,
        ``mean_dt`` and ``std_dt`` (mean and population standard deviation of
        ``dt = t_pred - t_true`` over the true positives, seconds; NaN without
        true positives), ``n_true`` (= tp + fn), ``n_pred`` (= tp + fp) and
        ``dts`` (array of the true positives' dt, by episode and true time).

    See Also
    --------
    event_precision_recall_fscore : Precision, recall and F1 from these counts.
    event_report : The counts as a table like thesis Table 4.2.

    Notes
    -----
    Ties are broken towards the earlier event: of two predictions equally near
    a labelled event, Alg. 7 takes the earlier; of two labelled events equally
    near a prediction, the earlier keeps it.

    Examples
    --------
    >>> y_true = [[("A", 10.0), ("A", 11.5)], [("A", 3.0), ("B", 3.2)]]
    >>> y_pred = [[("A", 10.4)], [("A", 7.0), ("B", 3.0), ("B", 3.5)]]
    >>> match_events(y_true, y_pred)[["label", "tp", "fp", "fn", "mean_dt"]]
      label  tp  fp  fn  mean_dt
    0     A   1   1   2      0.4
    1     B   1   1   0     -0.2
    """
    dt_max = check_dt_max(dt_max)
    matching = check_matching(matching)
    labels = check_label_list(labels)
    true, pred = _check_pair(y_true, y_pred)
    counts = count_matches(true, pred, dt_max=dt_max, matching=matching, labels=labels)
    return _counts_frame(counts)


def _counts_frame(counts: _Counts) -> pd.DataFrame:
    mean, std = _dt_stats(counts.dt)
    dt = np.empty(len(counts.labels), dtype=object)
    dt[:] = counts.dt
    return pd.DataFrame({
        "label": pd.Series(counts.labels, dtype=object),
        "tp": counts.tp,
        "fp": counts.fp,
        "fn": counts.fn,
        "mean_dt": mean,
        "std_dt": std,
        "n_true": counts.tp + counts.fn,
        "n_pred": counts.tp + counts.fp,
        "dts": dt,
    })


# -------------------------------------------------------------------- metrics


def _divide(num: np.ndarray, den: np.ndarray, zero_division: float) -> np.ndarray:
    num = np.asarray(num, dtype=float)
    den = np.asarray(den, dtype=float)
    out = np.full(num.shape, zero_division, dtype=float)
    np.divide(num, den, out=out, where=den > 0)
    return out


def _ratios(tp, fp, fn, zero_division):
    precision = _divide(tp, tp + fp, zero_division)
    recall = _divide(tp, tp + fn, zero_division)
    fscore = _divide(2 * tp, 2 * tp + fp + fn, zero_division)
    return precision, recall, fscore


def _mean(values: np.ndarray, weights=None, empty: float = 0.0) -> float:
    """Weighted mean ignoring NaN (left by ``zero_division=np.nan``)."""
    ok = ~np.isnan(values)
    w = np.ones(values.shape) if weights is None else np.asarray(weights, float)
    if not ok.any() or w[ok].sum() == 0:
        return float(empty)
    return float(np.average(values[ok], weights=w[ok]))


def scores_of(counts: _Counts, average, zero_division):
    tp, fp, fn = counts.tp, counts.fp, counts.fn
    if average == "micro":
        p, r, f = _ratios(tp.sum(), fp.sum(), fn.sum(), zero_division)
        return float(p), float(r), float(f), None
    precision, recall, fscore = _ratios(tp, fp, fn, zero_division)
    support = tp + fn
    if average is None:
        return precision, recall, fscore, support
    weights = support if average == "weighted" else None
    empty = zero_division
    return (_mean(precision, weights, empty), _mean(recall, weights, empty),
            _mean(fscore, weights, empty), None)


def event_precision_recall_fscore(
    y_true,
    y_pred,
    *,
    dt_max: float = DEFAULT_DT_MAX,
    matching: str = "greedy",
    labels: Iterable[str] | None = None,
    average: str | None = None,
    zero_division: float = 0.0,
) -> tuple:
    """Event-aware precision, recall, F1 and support per label (thesis Eq. 4.4-4.5).

    Counts come from :func:`match_events` summed over the episodes:
    ``precision = TP / (TP + FP)``, ``recall = TP / (TP + FN)`` and
    ``F1 = 2 TP / (2 TP + FP + FN)``, like
    :func:`sklearn.metrics.precision_recall_fscore_support`.

    Parameters
    ----------
    y_true : sequence of list of (str, float)
        Labelled ``(label, time_seconds)`` events of every episode.
    y_pred : sequence of list of (str, float)
        Predicted events, same form and length.
    dt_max : float, default=2.0
        Tolerance in seconds: a match needs ``|t_pred - t_true| < dt_max``.
    matching : {"greedy", "optimal"}, default="greedy"
        Thesis Alg. 7, or the one-to-one assignment with the most true
        positives (see :func:`match_events`).
    labels : list of str, optional
        Labels to evaluate, in this order. By default the sorted union of the
        labels of ``y_true`` and ``y_pred``, as in scikit-learn: the false
        positives of a label that is only predicted count (precision 0,
        recall 0 for it). Events of labels not in ``labels`` are left out,
        also from the ``"micro"`` sums.
    average : {None, "macro", "micro", "weighted"}, default=None
        None returns arrays over ``labels``; ``"macro"`` the unweighted mean of
        the per-label scores, ``"weighted"`` their mean weighted by support,
        ``"micro"`` the scores of the TP, FP and FN summed over the labels.
    zero_division : {0.0, 1.0, np.nan}, default=0.0
        The value of a ratio whose denominator is zero: the precision of a label
        without predictions, the recall of a label without labelled events. No
        warning is raised. NaN values are left out of the averages.

    Returns
    -------
    precision : float or ndarray of shape (n_labels,)
    recall : float or ndarray of shape (n_labels,)
    fscore : float or ndarray of shape (n_labels,)
    support : ndarray of int of shape (n_labels,) or None
        Number of labelled events of every label; None when averaged.

    See Also
    --------
    match_events : The underlying TP, FP and FN counts.
    make_event_scorer : These scores as a scikit-learn scorer.

    Examples
    --------
    >>> y_true = [[("A", 10.0), ("A", 11.5)], [("A", 3.0), ("B", 3.2)]]
    >>> y_pred = [[("A", 10.4)], [("A", 7.0), ("B", 3.0), ("B", 3.5)]]
    >>> p, r, f, s = event_precision_recall_fscore(y_true, y_pred)
    >>> p, r, s
    (array([0.5, 0.5]), array([0.33333333, 1.        ]), array([3, 1]))
    >>> event_precision_recall_fscore(y_true, y_pred, average="micro")
    (0.5, 0.5, 0.5, None)
    """
    dt_max = check_dt_max(dt_max)
    matching = check_matching(matching)
    labels = check_label_list(labels)
    average = check_average(average)
    zero_division = check_zero_division(zero_division)
    true, pred = _check_pair(y_true, y_pred)
    counts = count_matches(true, pred, dt_max=dt_max, matching=matching, labels=labels)
    return scores_of(counts, average, zero_division)


# --------------------------------------------------------------------- report

_RATIO_COLUMNS = ("precision", "recall", "F1")
_TIME_COLUMNS = ("μtd [s]", "σtd", "latency [s]", "p95 latency")


class EventReport(pd.DataFrame):
    """Per-label event detection report in the layout of thesis Table 4.2.

    A :class:`pandas.DataFrame` with the columns ``label``, ``#`` (number of
    labelled events), ``precision``, ``recall``, ``F1``, ``μtd [s]`` (mean time
    difference of the true positives, predicted minus labelled, seconds) and
    ``σtd`` (its standard deviation), one row per label and a last
    ``macro avg`` row. ``str()`` prints it as a plain-text table with NaN shown
    as ``-``; every other operation returns an ordinary DataFrame.

    See Also
    --------
    event_report : Builds it.

    Examples
    --------
    >>> report = event_report([[("A", 1.0)]], [[("A", 1.25)]])
    >>> isinstance(report, pd.DataFrame), float(report.loc[0, "μtd [s]"])
    (True, 0.25)
    """

    @property
    def _constructor(self):
        return pd.DataFrame

    def _table(self) -> str:
        digits = int(self.attrs.get("digits", 3))

        def cell(column, value):
            if column == "label":
                return str(value)
            if value is None or (isinstance(value, float) and np.isnan(value)):
                return "-"
            if column in _RATIO_COLUMNS:
                return f"{value:.{digits}f}"
            if column in _TIME_COLUMNS:
                return f"{value:.{digits}g}"
            return str(value)

        columns = [str(c) for c in self.columns]
        rows = [[cell(c, v) for c, v in zip(columns, row, strict=True)]
                for row in self.itertuples(index=False, name=None)]
        widths = [max([len(c)] + [len(r[i]) for r in rows])
                  for i, c in enumerate(columns)]

        def line(cells):
            return "  ".join(
                x.ljust(w) if c == "label" else x.rjust(w)
                for c, x, w in zip(columns, cells, widths, strict=True)
            ).rstrip()

        return "\n".join([line(columns)] + [line(r) for r in rows])

    def __str__(self) -> str:
        return self._table()

    def __repr__(self) -> str:
        return self._table()


def event_report(
    y_true,
    y_pred,
    *,
    dt_max: float = DEFAULT_DT_MAX,
    matching: str = "greedy",
    labels: Iterable[str] | None = None,
    digits: int = 3,
    latency=None,
) -> EventReport:
    """Per-label precision, recall, F1 and time differences, like thesis Table 4.2.

    Parameters
    ----------
    y_true : sequence of list of (str, float)
        Labelled ``(label, time_seconds)`` events of every episode.
    y_pred : sequence of list of (str, float)
        Predicted events, same form and length.
    dt_max : float, default=2.0
        Tolerance in seconds: a match needs ``|t_pred - t_true| < dt_max``.
    matching : {"greedy", "optimal"}, default="greedy"
        Thesis Alg. 7, or the one-to-one assignment with the most true
        positives (see :func:`match_events`).
    labels : list of str, optional
        Labels to report; by default the sorted union of the labels of
        ``y_true`` and ``y_pred`` (see :func:`match_events`).
    digits : int, default=3
        Decimals of the ratios and significant digits of the times in ``str()``.
    latency : sequence of list of tuple, optional
        The events a stream returned for the same episodes,
        ``(label, time, distance, delay)`` as
        :meth:`skshapelet.OnlineEventDetector.update` gives them. Adds the
        columns ``latency [s]`` and ``p95 latency``: median and 95th
        percentile of confirmation time minus labelled time over the true
        positives (:func:`skshapelet.metrics.detection_latency`); the macro row
        holds their means over the labels.

    Returns
    -------
    report : EventReport
        A DataFrame with the columns ``label``, ``#``, ``precision``,
        ``recall``, ``F1``, ``μtd [s]`` and ``σtd``, one row per label plus a
        ``macro avg`` row: total ``#``, unweighted means of the ratios and of
        ``σtd`` over the labels, and NaN for ``μtd`` (signed means of different
        labels do not average meaningfully). Ratios with a zero denominator are
        0, time statistics of a label without true positives NaN.

    See Also
    --------
    match_events : The underlying counts and time differences.

    Examples
    --------
    >>> y_true = [[("wipe_start", 1.0), ("wipe_end", 9.0)], [("wipe_start", 0.5)]]
    >>> y_pred = [[("wipe_start", 0.6), ("wipe_end", 9.1), ("wipe_end", 5.0)], []]
    >>> print(event_report(y_true, y_pred))
    label       #  precision  recall     F1  μtd [s]  σtd
    wipe_end    1      0.500   1.000  0.667      0.1    0
    wipe_start  2      1.000   0.500  0.667     -0.4    0
    macro avg   3      0.750   0.750  0.667        -    0
    """
    dt_max = check_dt_max(dt_max)
    matching = check_matching(matching)
    labels = check_label_list(labels)
    if isinstance(digits, (bool, np.bool_)) or not isinstance(
        digits, (numbers.Integral, np.integer)
    ) or digits < 0:
        raise ValueError(f"digits must be a non-negative integer, got {digits!r}")
    true, pred = _check_pair(y_true, y_pred)
    counts = count_matches(true, pred, dt_max=dt_max, matching=matching, labels=labels)
    precision, recall, fscore, support = scores_of(counts, None, 0.0)
    mean, std = _dt_stats(counts.dt)
    macro = (_mean(precision), _mean(recall), _mean(fscore))
    std_macro = float(np.nanmean(std)) if np.isfinite(std).any() else np.nan
    report = EventReport({
        "label": pd.Series([*counts.labels, "macro avg"], dtype=object),
        "#": np.append(support, support.sum()).astype(np.int64),
        "precision": np.append(precision, macro[0]),
        "recall": np.append(recall, macro[1]),
        "F1": np.append(fscore, macro[2]),
        "μtd [s]": np.append(mean, np.nan),
        "σtd": np.append(std, std_macro),
    })
    if latency is not None:  # optional latency columns (see _latency.py)
        lat = detection_latency(y_true, latency, dt_max=dt_max, matching=matching,
                                labels=counts.labels)
        for column, values in (("latency [s]", lat["median"]),
                               ("p95 latency", lat["p95"])):
            values = values.to_numpy(dtype=float)
            report[column] = np.append(values, np.nanmean(values)
                                       if np.isfinite(values).any() else np.nan)
    report.attrs["digits"] = int(digits)
    return report
