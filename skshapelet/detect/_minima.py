"""Event detection from a distance series (thesis §3.5, Alg. 6)."""

from __future__ import annotations

import numpy as np
from scipy.ndimage import minimum_filter1d

__all__ = [
    "SUPPRESSION_WINDOWS",
    "minima_order",
    "relative_minima",
    "AUTO_WINDOWS",
    "shapelet_window",
    "event_minima",
    "event_time",
    "detect_events",
]

#: Rules for the neighbourhood in which a detection must be the smallest value
#: of ``min(delta, BMD)`` (Alg. 6: "a relative minimum in an area the length
#: of the shapelet"), as the half-width in samples of a shapelet of length L:
#: ``"shapelet"`` is ``±L``, Alg. 6's pseudo-code read literally
#: (``relative_minima(d, len(s))``); ``"half_shapelet"`` is ``±L // 2``, a
#: window of total width L (skshapelet 0.1).
SUPPRESSION_WINDOWS = {
    "shapelet": lambda length: max(1, int(length)),
    "half_shapelet": lambda length: max(1, int(length) // 2),
}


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
    window : {"shapelet", "half_shapelet"}, default="shapelet"
        ``"shapelet"``: ``±length`` samples, Alg. 6's
        ``relative_minima(d, len(s))``; ``"half_shapelet"``: ``±length // 2``
        (skshapelet 0.1). See :data:`SUPPRESSION_WINDOWS`.

    Returns
    -------
    order : int

    Examples
    --------
    >>> minima_order(50), minima_order(16), minima_order(1)
    (50, 16, 1)
    >>> minima_order(50, "half_shapelet"), minima_order(1, "half_shapelet")
    (25, 1)
    """
    try:
        rule = SUPPRESSION_WINDOWS[window]
    except (KeyError, TypeError):
        raise ValueError(f"window must be one of {sorted(SUPPRESSION_WINDOWS)}, "
                         f"got {window!r}") from None
    return rule(length)


def relative_minima(series: np.ndarray, order: int) -> np.ndarray:
    """Indices of strict relative minima within ``±order`` samples.

    ``series[i]`` is a minimum when it is strictly lower than every other value
    in ``[i - order, i + order]`` clipped to the series, and it has a neighbour
    on both sides (a minimum at either end is not confirmed): the result of
    :func:`scipy.signal.argrelmin` with ``mode="clip"``. It is computed with
    :func:`scipy.ndimage.minimum_filter1d`, whose cost does not grow with
    ``order``, and a strictness check of the few positions that equal their
    neighbourhood's minimum.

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
    order = int(order)
    if n < 3:
        return np.empty(0, dtype=np.intp)
    low = minimum_filter1d(series, 2 * order + 1, mode="constant", cval=np.inf)
    inner = series[1:-1]
    # equal to the neighbourhood's minimum and below both direct neighbours
    at = 1 + np.flatnonzero((inner == low[1:-1]) & (inner < series[:-2])
                            & (inner < series[2:]))
    if not at.size:
        return at.astype(np.intp)
    # strict: no other value of the neighbourhood equals the minimum
    padded = np.concatenate([np.full(order, np.inf), series, np.full(order, np.inf)])
    hood = padded[at[:, None] + np.arange(2 * order + 1)]
    strict = (hood == series[at, None]).sum(axis=1) == 1
    return at[strict].astype(np.intp)


def event_minima(clipped: np.ndarray, delta: float, length: int,
                 window: str = "shapelet") -> np.ndarray:
    """Positions of the detections in a clipped distance series ``min(delta, d)``.

    The one place where the neighbourhood rule of Alg. 6 is applied to a
    whole series; batch detection and the learner's detection-aware choice
    call it, the online detector applies the same rule incrementally
    (:func:`skshapelet.detect._incremental.confirmed_minima` with the same order).
    ``delta`` is not needed by the current rules (a strict minimum of the
    clipped series is below it).
    """
    return relative_minima(clipped, minima_order(length, window))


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
    within ``±minima_order(length, window)`` windows; a series that never
    falls below ``delta`` is flat and has none.

    Parameters
    ----------
    distances : ndarray of shape (n_windows,)
        Distance of the shapelet to every window.
    delta : float
        The shapelet's threshold; the series is ``min(delta, distances)``.
    length : int
        Shapelet length.
    window : {"shapelet", "half_shapelet"}, default="shapelet"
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
    """
    clipped = np.minimum(distances, delta)
    return event_minima(clipped, delta, length, window)
