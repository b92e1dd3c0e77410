"""Detection latency of a stream: when a user hears of an event (thesis §4.4, §5).

The event time of a detection is the middle of the matched window; an online
detector can only report it once the window and the following half window
have been seen (:class:`~skshapelet.OnlineEventDetector` returns this delay
with every event). The latency a user feels is the *confirmation time* (event
time plus delay) minus the *labelled* time of the event it detects, measured
on the true positives of the same matching the scores use (thesis Alg. 7).
"""

from __future__ import annotations

import numbers
from collections.abc import Iterable

import numpy as np
import pandas as pd

from ..core._data import check_events
from ._matching import match_greedy, match_optimal

__all__ = ["detection_latency"]

_MATCHERS = {"greedy": match_greedy, "optimal": match_optimal}
#: Percentile of the latency reported beside its median.
LATENCY_PERCENTILE = 95.0


def _stream_events(y_stream) -> list[list[tuple[str, float, float]]]:
    """Validate stream events; ``(label, time, confirmation time)`` sorted by time."""
    if y_stream is None or isinstance(y_stream, (str, bytes, numbers.Number)):
        raise TypeError("the stream's events must be a sequence of per-episode "
                        f"event lists, got {y_stream!r}")
    out = []
    for i, events in enumerate(y_stream):
        episode = []
        for j, event in enumerate(events):
            try:
                label, time, delay = event[0], float(event[1]), float(event[3])
            except (TypeError, ValueError, IndexError):
                raise ValueError(
                    f"stream event {j} of episode {i} must be a (label, time, "
                    "distance, delay) tuple as OnlineEventDetector.update returns, "
                    f"got {event!r}") from None
            if not isinstance(label, str) or not (np.isfinite(time)
                                                   and np.isfinite(delay)
                                                   and delay >= 0):
                raise ValueError(
                    f"stream event {j} of episode {i} needs a str label, a finite "
                    f"time and a finite delay >= 0, got {event!r}")
            episode.append((label, time, time + delay))
        episode.sort(key=lambda e: (e[1], e[0]))
        out.append(episode)
    return out


def detection_latency(
    y_true,
    y_stream,
    *,
    dt_max: float = 2.0,
    matching: str = "greedy",
    labels: Iterable[str] | None = None,
) -> pd.DataFrame:
    """Latency of the true positives of a stream, per label.

    Parameters
    ----------
    y_true : sequence of list of (str, float)
        Labelled ``(label, time)`` events of every episode.
    y_stream : sequence of list of tuple
        The stream's events of every episode, ``(label, time, distance, delay)``
        as :meth:`~skshapelet.OnlineEventDetector.update` and ``flush`` return
        them (any order).
    dt_max : float, default=2.0
        Matching tolerance (s), as in :func:`~skshapelet.metrics.match_events`.
    matching : {"greedy", "optimal"}, default="greedy"
        The matching rule, as in :func:`~skshapelet.metrics.match_events`.
    labels : list of str, optional
        Labels to report; by default the sorted labels of ``y_true``.

    Returns
    -------
    latency : DataFrame
        One row per label: ``label``, ``n`` (true positives), ``median`` and
        ``p95`` of the latency (confirmation time minus labelled time, s;
        NaN without true positives), and ``latencies`` (the values).

    Examples
    --------
    >>> y_true = [[("touch", 1.0), ("lift", 5.0)]]
    >>> y_stream = [[("touch", 1.1, 0.2, 0.6), ("lift", 4.9, 0.1, 0.8)]]
    >>> detection_latency(y_true, y_stream)[["label", "n", "median"]].round(3)
       label  n  median
    0   lift  1     0.7
    1  touch  1     0.7
    """
    if matching not in _MATCHERS:
        raise ValueError(f"matching must be 'greedy' or 'optimal', got {matching!r}")
    if not (isinstance(dt_max, numbers.Real) and dt_max > 0):
        raise ValueError(f"dt_max must be a positive number, got {dt_max!r}")
    true = check_events(y_true, "y_true")
    stream = _stream_events(y_stream)
    if len(true) != len(stream):
        raise ValueError(f"y_true has {len(true)} episodes but the stream's events "
                         f"{len(stream)}; pass one event list per episode to both")
    if labels is None:
        labels = sorted({label for ev in true for label, _ in ev})
    labels = [str(label) for label in labels]
    code_of = {label: k for k, label in enumerate(labels)}
    n = len(labels)

    def flat(episodes, field):
        rows = [(i, code_of[e[0]], e[field]) for i, ev in enumerate(episodes)
                for e in ev if e[0] in code_of]
        arr = np.array(rows, dtype=np.float64).reshape(-1, 3)
        return arr[:, 0].astype(np.intp), arr[:, 1].astype(np.intp), arr[:, 2]

    t_ep, t_code, t_time = flat(true, 1)
    p_ep, p_code, p_time = flat(stream, 1)
    _, _, p_confirm = flat(stream, 2)
    ti, pi = _MATCHERS[matching](t_ep * n + t_code, t_time, p_ep * n + p_code,
                                 p_time, float(dt_max))
    latency = p_confirm[pi] - t_time[ti]
    codes = t_code[ti]
    per_label = [latency[codes == k] for k in range(n)]
    return pd.DataFrame({
        "label": pd.Series(labels, dtype=object),
        "n": np.array([len(v) for v in per_label], dtype=np.int64),
        "median": [float(np.median(v)) if len(v) else np.nan for v in per_label],
        "p95": [float(np.percentile(v, LATENCY_PERCENTILE)) if len(v) else np.nan
                for v in per_label],
        "latencies": per_label,
    })
