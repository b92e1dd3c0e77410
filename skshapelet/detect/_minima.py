"""The detection rules, once: Alg. 6 and what is built on it (thesis §3.5).

Batch detection (:meth:`WeakShapeletEventDetector.predict_events`), the
online detector, the fit-time choices of :mod:`skshapelet.learn._fit` and the
plots all call the functions of this module, so a rule has one definition:

- **Alg. 6, relative minima** of ``min(delta, distance)`` within the
  neighbourhood of a rule (:data:`SUPPRESSION_WINDOWS`, :func:`minima_order`,
  :func:`shapelet_window`): on a whole series :func:`relative_minima` /
  :func:`event_minima` / :func:`detect_events`, on a stream's newest rows
  :func:`confirmed_minima` (the same strict minimum, decided once the
  neighbourhood is complete);
- **the event time** of a match (:func:`event_time`);
- **the merge of a label's shapelets** (:func:`cross_suppress`; on the
  detections of episodes :func:`merge_found`; the waiting time of a stream
  :func:`merge_offsets`, used by
  :class:`~skshapelet.detect._multi.StreamMerger`);
- **the timed F1** of detection times against given event times
  (:func:`timed_f1`), which the timed choice and the cover search score with.

The best match distance of a shapelet to an episode is the minimum of its
distance profile (:func:`skshapelet.core._distance.distance_profile`); its
arithmetic forms (learning, fit-time detection, batch and stream detection)
live in :mod:`skshapelet.core._distance`.
"""

from __future__ import annotations

import numpy as np
from scipy.ndimage import minimum_filter1d

from ._early import early_hold, early_look_ahead, suppress_following

__all__ = [
    "SUPPRESSION_WINDOWS",
    "HELD_WINDOWS",
    "minima_order",
    "minima_hold",
    "relative_minima",
    "AUTO_WINDOWS",
    "shapelet_window",
    "event_minima",
    "event_time",
    "detect_events",
    "confirmed_minima",
    "cross_suppress",
    "merge_offsets",
    "merge_found",
    "timed_f1",
]

#: Rules for the neighbourhood in which a detection must be the smallest value
#: of ``min(delta, BMD)`` (Alg. 6: "a relative minimum in an area the length
#: of the shapelet"), as the half-width in samples of a shapelet of length L:
#: ``"shapelet"`` is ``±L``, Alg. 6's pseudo-code read literally
#: (``relative_minima(d, len(s))``); ``"half_shapelet"`` is ``±L // 2``, a
#: window of total width L (skshapelet 0.1); ``"early"`` is the short
#: look-ahead of the early rule (:mod:`skshapelet.detect._early`), whose
#: detections are then thinned by :data:`HELD_WINDOWS`.
SUPPRESSION_WINDOWS = {
    "shapelet": lambda length: max(1, int(length)),
    "half_shapelet": lambda length: max(1, int(length) // 2),
    "early": early_look_ahead,
}

#: Rules whose relative minima are followed by a causal hold: a minimum
#: starting fewer than ``hold(L)`` windows after the previous one of the same
#: shapelet is dropped (:func:`skshapelet.detect._early.suppress_following`).
HELD_WINDOWS = {"early": early_hold}


#: The rules ``suppression_window="auto"`` chooses from, per label, in order
#: of preference; the last is the most permissive (it splits the most).
AUTO_WINDOWS = ("shapelet", "half_shapelet")


def shapelet_window(rule: str, shapelet) -> str:
    """The neighbourhood rule that detection applies to one shapelet.

    A fixed rule (``"shapelet"``, ``"half_shapelet"``) applies to every
    shapelet; ``"auto"`` applies the rule chosen for the shapelet at fit time
    (its ``window``), ``"shapelet"`` if it has none.

    Examples
    --------
    >>> from types import SimpleNamespace
    >>> s = SimpleNamespace(window="half_shapelet")
    >>> shapelet_window("auto", s), shapelet_window("shapelet", s)
    ('half_shapelet', 'shapelet')
    """
    if rule == "auto":
        return getattr(shapelet, "window", None) or AUTO_WINDOWS[0]
    return rule


def minima_order(length: int, window: str = "shapelet") -> int:
    """Half-width of the neighbourhood in which a detection must be minimal.

    Parameters
    ----------
    length : int
        Shapelet length in samples.
    window : {"shapelet", "half_shapelet", "early"}, default="shapelet"
        ``"shapelet"``: ``±length`` samples, Alg. 6's
        ``relative_minima(d, len(s))``; ``"half_shapelet"``: ``±length // 2``
        (skshapelet 0.1); ``"early"``: the early rule's short look-ahead
        (:func:`skshapelet.detect._early.early_look_ahead`). See
        :data:`SUPPRESSION_WINDOWS`.

    Returns
    -------
    order : int

    Examples
    --------
    >>> minima_order(50), minima_order(16), minima_order(1)
    (50, 16, 1)
    >>> minima_order(50, "half_shapelet"), minima_order(1, "half_shapelet")
    (25, 1)
    >>> minima_order(50, "early")
    6
    """
    try:
        rule = SUPPRESSION_WINDOWS[window]
    except (KeyError, TypeError):
        raise ValueError(f"window must be one of {sorted(SUPPRESSION_WINDOWS)}, "
                         f"got {window!r}") from None
    return rule(length)


def minima_hold(length: int, window: str = "shapelet") -> int:
    """Windows after a minimum in which a rule drops later ones (0: none).

    Examples
    --------
    >>> minima_hold(50), minima_hold(50, "early")
    (0, 50)
    """
    rule = HELD_WINDOWS.get(window)
    return 0 if rule is None else rule(length)


def strict_minima(values: np.ndarray, order: int) -> tuple[np.ndarray, np.ndarray]:
    """Alg. 6's rule: entries strictly below every other within ``±order`` rows.

    The one kernel of the relative-minimum rule, for a whole series
    (:func:`relative_minima`) and for the candidates of a stream
    (:func:`confirmed_minima`). Rows outside ``values`` count as ``+inf``, and
    an infinite entry is never a minimum. Only comparisons: the result does
    not depend on how the values were cut. The neighbourhood minimum comes from
    :func:`scipy.ndimage.minimum_filter1d`, whose cost does not grow with
    ``order``; the few entries that equal it and are below both direct
    neighbours are then checked for strictness.

    Parameters
    ----------
    values : ndarray of shape (n, k)
        ``k`` series of ``n`` values, each on its own.
    order : int
        Neighbourhood half-width (at least 1).

    Returns
    -------
    rows, cols : ndarray of int
        The minima, sorted by row.

    Examples
    --------
    >>> import numpy as np
    >>> strict_minima(np.array([[1.0, 2], [0.5, 1], [1.0, 1], [0.2, 3]]), 1)
    (array([1, 3]), array([0, 0]))
    """
    values = np.asarray(values, dtype=np.float64)
    n, order = values.shape[0], int(order)
    low = minimum_filter1d(values, 2 * order + 1, axis=0, mode="constant",
                           cval=np.inf)
    padded = np.full((n + 2 * order, values.shape[1]), np.inf)
    padded[order:order + n] = values
    # equal to the neighbourhood's minimum and below both direct neighbours
    at = (values == low) & (values < padded[order - 1:order - 1 + n]) & (
        values < padded[order + 1:order + 1 + n])
    rows, cols = np.nonzero(at)
    if rows.size:
        # strict: no other value of the neighbourhood equals the minimum
        hood = padded[rows[:, None] + np.arange(2 * order + 1), cols[:, None]]
        strict = (hood == values[rows, cols][:, None]).sum(axis=1) == 1
        rows, cols = rows[strict], cols[strict]
    return rows.astype(np.intp), cols.astype(np.intp)


def relative_minima(series: np.ndarray, order: int) -> np.ndarray:
    """Indices of strict relative minima within ``±order`` samples.

    ``series[i]`` is a minimum when it is strictly lower than every other value
    in ``[i - order, i + order]`` clipped to the series (:func:`strict_minima`),
    and it has a neighbour on both sides (a minimum at either end is not
    confirmed): the result of :func:`scipy.signal.argrelmin` with
    ``mode="clip"``.

    Parameters
    ----------
    series : ndarray of shape (n,)
        May hold ``+inf`` (no window there, e.g. between two episodes).
    order : int

    Returns
    -------
    indices : ndarray of int

    Examples
    --------
    >>> import numpy as np
    >>> relative_minima(np.array([1.0, 0.5, 1.0, 1.0, 0.2, 0.3, 1.0]), 2)
    array([1, 4])
    >>> relative_minima(np.array([1.0, 0.5, 1.0, 0.2, 0.3, 1.0]), 2)
    array([3])
    >>> relative_minima(np.array([1.0, 0.5, 0.4]), 1)  # lowest at the end
    array([], dtype=int64)
    >>> relative_minima(np.array([1.0, 0.5, 0.5, 1.0]), 1)  # a tie: not strict
    array([], dtype=int64)
    """
    series = np.asarray(series, dtype=np.float64)
    n = series.size
    if n < 3:
        return np.empty(0, dtype=np.intp)
    at, _ = strict_minima(series[:, None], order)
    return at[(at >= 1) & (at <= n - 2)]


def event_minima(clipped: np.ndarray, delta: float, length: int,
                 window: str = "shapelet", allowed=None) -> np.ndarray:
    """Positions of the detections in a clipped distance series ``min(delta, d)``.

    The one place where the neighbourhood rule of Alg. 6 is applied to a
    whole series; batch detection and the learner's detection-aware choice
    call it, the online detector applies the same rule incrementally
    (:func:`confirmed_minima` with the same order).
    ``delta`` is not needed by the current rules (a strict minimum of the
    clipped series is below it). ``allowed`` (bool per position, optional)
    marks the positions that may hold a detection (e.g. not an episode's
    first or last window in a series of several episodes); it applies before
    the hold of a held rule (:data:`HELD_WINDOWS`).
    """
    at = relative_minima(clipped, minima_order(length, window))
    if allowed is not None:
        at = at[allowed[at]]
    hold = minima_hold(length, window)
    return suppress_following(at, hold) if hold else at


def event_time(times: np.ndarray, start, length: int, offset=0.0):
    """Time of a match: window start plus half the shapelet length (Alg. 6).

    For an odd length the middle falls between two samples and the time is
    their mean. ``offset`` (seconds, a shapelet's ``time_offset`` learned from
    timed training episodes, see :mod:`skshapelet.learn._calibration`) is
    added to it; with the default 0.0 the time is the centre itself. Batch
    and online detection both call this function, so their event times agree
    exactly.

    Parameters
    ----------
    times : ndarray of shape (n_samples,)
    start : int or ndarray of int
    length : int
    offset : float or ndarray of float, default=0.0
        Added to the centre (broadcast against ``start``).

    Returns
    -------
    time : float or ndarray

    Examples
    --------
    >>> import numpy as np
    >>> t = np.arange(10) / 10
    >>> float(event_time(t, 2, 4)), float(event_time(t, 2, 3))
    (0.4, 0.35)
    >>> float(event_time(t, 2, 4, offset=-0.25))
    0.15000000000000002
    """
    mid = np.asarray(start) + length // 2
    if length % 2 == 0:
        centre = times[mid]
    else:
        centre = (times[mid] + times[mid + 1]) / 2.0
    if np.any(offset):
        return centre + offset
    return centre


def detect_events(distances: np.ndarray, delta: float, length: int,
                  window: str = "shapelet") -> np.ndarray:
    """Window starts of the events found in one distance series (Alg. 6).

    The events are the strict relative minima of ``min(delta, distances)``
    within ``±minima_order(length, window)`` windows (under ``"early"``,
    thinned by its hold); a series that never falls below ``delta`` is flat
    and has none.

    Parameters
    ----------
    distances : ndarray of shape (n_windows,)
        Distance of the shapelet to every window.
    delta : float
        The shapelet's threshold; the series is ``min(delta, distances)``.
    length : int
        Shapelet length.
    window : {"shapelet", "half_shapelet", "early"}, default="shapelet"
        The neighbourhood rule, see :func:`minima_order`.

    Returns
    -------
    starts : ndarray of int

    Examples
    --------
    >>> import numpy as np
    >>> d = np.array([0.9, 0.8, 0.1, 0.7, 0.9, 0.9, 0.15, 0.9, 0.9])
    >>> detect_events(d, 0.5, 2)
    array([2, 6])
    >>> detect_events(d, 0.5, 4), detect_events(d, 0.5, 4, "half_shapelet")
    (array([2]), array([2, 6]))
    >>> detect_events(d, 0.5, 4, "early")   # 6 starts 4 windows after 2
    array([2, 6])
    >>> detect_events(d, 0.5, 5, "early")   # within the hold of 5
    array([2])
    """
    clipped = np.minimum(distances, delta)
    return event_minima(clipped, delta, length, window)


# --------------------------------------------------------------- stream form


def confirmed_minima(history: np.ndarray, delta: np.ndarray, order: int,
                     first: int, n_candidates: int) -> tuple[np.ndarray, np.ndarray]:
    """Relative minima among candidate rows of a distance history.

    Parameters
    ----------
    history : ndarray of shape (n_rows, n_members)
        Unclipped distances of consecutive windows; rows outside the stream
        segment are ``+inf`` (the padding of
        :func:`~skshapelet.detect._minima.relative_minima`).
    delta : ndarray of shape (n_members,)
        Thresholds; the series compared is ``min(delta, history)``.
    order : int
        Neighbourhood half-width.
    first : int
        Row of the first candidate; ``first - order >= 0`` and
        ``first + n_candidates - 1 + order < n_rows``.
    n_candidates : int
        Number of consecutive candidate rows.

    Returns
    -------
    rows, members : ndarray of int
        Candidate rows (into ``history``) and member columns that are strict
        minima of their ``±order`` neighbourhood, sorted by row.
    """
    cand = history[first:first + n_candidates]
    below = cand < delta
    if not below.any():
        return np.empty(0, dtype=np.intp), np.empty(0, dtype=np.intp)
    cols = np.flatnonzero(below.any(axis=0))
    sub = np.minimum(history[first - order:first + n_candidates + order, cols],
                     delta[cols])
    r, c = strict_minima(sub, order)
    keep = (r >= order) & (r < order + n_candidates)
    return r[keep] + first - order, cols[c[keep]]


# ------------------------------------------- merge of a label's shapelets


def cross_suppress(centre2, score, rank, order) -> np.ndarray:
    """Which detections of one label survive the cross-shapelet suppression.

    Parameters
    ----------
    centre2 : array-like of int of shape (n,)
        ``2 * start + length`` of every detection (twice its centre, samples).
    score : array-like of float of shape (n,)
        ``distance / delta``; lower is better.
    rank : array-like of int of shape (n,)
        The position of the detection's shapelet among its label's shapelets;
        breaks ties of ``score`` (the earlier shapelet wins).
    order : array-like of int of shape (n,)
        The neighbourhood half-width of the detection's shapelet.

    Returns
    -------
    keep : ndarray of bool of shape (n,)
        True for a detection whose ``(score, rank)`` beats every detection of
        another shapelet within ``2 * max(order_i, order_j)`` of its
        ``centre2``.

    Examples
    --------
    Two shapelets fire at the same event (centres 2 samples apart); the one
    deeper below its threshold is kept. A third detection far away stays.

    >>> cross_suppress([40, 42, 200], [0.5, 0.3, 0.9], [0, 1, 0], [10, 8, 10])
    array([False,  True,  True])
    >>> cross_suppress([40, 42], [0.3, 0.3], [0, 1], [10, 8])  # a tie: rank 0
    array([ True, False])
    """
    centre2 = np.asarray(centre2, dtype=np.int64)
    score = np.asarray(score, dtype=np.float64)
    rank = np.asarray(rank, dtype=np.int64)
    order = np.asarray(order, dtype=np.int64)
    n = centre2.size
    keep = np.ones(n, dtype=bool)
    if n < 2 or np.all(rank == rank[0]):
        return keep
    by = np.argsort(centre2, kind="stable")
    c, s, r, o = centre2[by], score[by], rank[by], order[by]
    reach = 2 * int(o.max())
    lo = np.searchsorted(c, c - reach, side="left")
    hi = np.searchsorted(c, c + reach, side="right")
    out = np.ones(n, dtype=bool)
    for i in range(n):
        j = np.arange(lo[i], hi[i])
        j = j[(r[j] != r[i]) & (np.abs(c[j] - c[i]) <= 2 * np.maximum(o[j], o[i]))]
        if j.size and np.any((s[j] < s[i]) | ((s[j] == s[i]) & (r[j] < r[i]))):
            out[i] = False
    keep[by] = out
    return keep


def merge_offsets(lengths, orders) -> np.ndarray:
    """Per shapelet of a label, how far (doubled samples) its emission must wait.

    A detection of shapelet ``a`` with doubled centre ``c2`` can be emitted
    once a stream segment holds ``ceil((c2 + offset_a) / 2)`` samples: every
    detection of another shapelet ``b`` that could conflict with it (doubled
    centre at most ``c2 + 2 * max(order_a, order_b)``) is then confirmed,
    which takes ``order_b + len(b)`` samples after its window's start.

    Examples
    --------
    >>> merge_offsets([16, 33], [16, 33]).tolist()
    [165, 114]
    """
    lengths = np.asarray(lengths, dtype=np.int64)
    orders = np.asarray(orders, dtype=np.int64)
    out = np.zeros(lengths.size, dtype=np.int64)
    for a in range(lengths.size):
        others = [2 * max(orders[a], orders[b]) + 2 * orders[b] + lengths[b]
                  for b in range(lengths.size) if b != a]
        out[a] = max(others, default=0)
    return out


def merge_found(found, lengths, deltas, orders):
    """Cross-shapelet suppression of one label's detections on many episodes.

    Parameters
    ----------
    found : list of (ndarray of int, ndarray of float, ndarray of int)
        :func:`skshapelet.learn._refine.detections_of` of the label's shapelets, in
        rank order: episode, distance and window start of every detection.
    lengths, deltas, orders : sequence
        Every shapelet's length, threshold and neighbourhood half-width.

    Returns
    -------
    episode, start, rank : ndarray of int
        The kept detections (episode, window start and the rank of the
        shapelet that made each), sorted by episode and centre.

    Examples
    --------
    >>> import numpy as np
    >>> a = (np.array([0, 1]), np.array([0.1, 0.1]), np.array([10, 10]))
    >>> b = (np.array([0]), np.array([0.05]), np.array([12]))
    >>> ep, start, rank = merge_found([a, b], [8, 8], [0.5, 0.5], [8, 8])
    >>> ep.tolist(), start.tolist(), rank.tolist()
    ([0, 1], [12, 10], [1, 0])
    """
    ep = np.concatenate([np.asarray(f[0], np.int64) for f in found])
    dist = np.concatenate([np.asarray(f[1], np.float64) for f in found])
    start = np.concatenate([np.asarray(f[2], np.int64) for f in found])
    rank = np.concatenate([np.full(len(f[0]), r, np.int64)
                           for r, f in enumerate(found)])
    length = np.asarray(lengths, np.int64)[rank]
    score = dist / np.asarray(deltas, np.float64)[rank]
    order = np.asarray(orders, np.int64)[rank]
    c2 = 2 * start + length
    if ep.size:
        # episodes far apart in one axis: no conflict across episodes
        span = int(c2.max()) + 4 * int(order.max()) + 2
        keep = cross_suppress(ep * span + c2, score, rank, order)
    else:
        keep = np.ones(0, dtype=bool)
    idx = np.flatnonzero(keep)
    idx = idx[np.lexsort((c2[idx], ep[idx]))]
    return ep[idx], start[idx], rank[idx]


# ------------------------------------------------------------- timed F1


def timed_f1(at, given, dt_max):
    """Event F1 of detection times against the given times of some episodes.

    Parameters
    ----------
    at : list of ndarray
        Detection times (s) in every timed episode.
    given : list of ndarray
        The given times of the label in the same episodes.
    dt_max : float
        A detection within ``dt_max`` of a given time is its hit (each given
        time takes its nearest free detection,
        :func:`skshapelet.metrics._matching.match_nearest_free`); the others
        are false alarms.

    Returns
    -------
    f1 : float
        1.0 when nothing is given and nothing detected.

    Examples
    --------
    >>> import numpy as np
    >>> timed_f1([np.array([1.0, 5.0])], [np.array([1.2])], 0.5)
    0.6666666666666666
    """
    from ..metrics._matching import match_nearest_free

    pred = [np.asarray(det, dtype=np.float64).reshape(-1) for det in at]
    true = [np.asarray(want, dtype=np.float64).reshape(-1) for want in given]
    n_pred, n_given = sum(p.size for p in pred), sum(t.size for t in true)
    if n_pred + n_given == 0:
        return 1.0
    episode = np.arange(len(true))
    hits = len(match_nearest_free(
        np.repeat(episode, [t.size for t in true]), np.concatenate(true),
        np.repeat(episode, [p.size for p in pred]), np.concatenate(pred),
        dt_max)[0])
    false = n_pred - hits
    return 2 * hits / (2 * hits + false + (n_given - hits)) if hits else 0.0
