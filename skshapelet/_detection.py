"""Event detection from a distance series (thesis §3.5, Alg. 6)."""

from __future__ import annotations

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view

__all__ = ["minima_order", "relative_minima", "event_time", "detect_events"]


def minima_order(length: int) -> int:
    """Half-width of the neighbourhood in which a detection must be minimal.

    Alg. 6 asks for a relative minimum "in an area the length of the
    shapelet": the neighbourhood ``[i - length // 2, i + length // 2]``.

    Examples
    --------
    >>> minima_order(50), minima_order(16), minima_order(1)
    (25, 8, 1)
    """
    return max(1, int(length) // 2)


def relative_minima(series: np.ndarray, order: int) -> np.ndarray:
    """Indices of strict relative minima within ``±order`` samples.

    ``series[i]`` is a minimum when it is strictly lower than every other value
    in ``[i - order, i + order]`` clipped to the series, and it has a neighbour
    on both sides (a minimum at either end is not confirmed). This is
    :func:`scipy.signal.argrelmin` with ``mode="clip"``.

    Parameters
    ----------
    series : ndarray of shape (n,)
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
    """
    n = series.size
    if n < 3:
        return np.empty(0, dtype=np.intp)
    padded = np.concatenate([np.full(order, np.inf), series, np.full(order, np.inf)])
    win = sliding_window_view(padded, 2 * order + 1)
    centre = series[:, None]
    others = np.concatenate([win[:, :order], win[:, order + 1:]], axis=1)
    is_min = (centre < others).all(axis=1)
    is_min[0] = is_min[-1] = False
    return np.flatnonzero(is_min)


def event_time(times: np.ndarray, start, length: int):
    """Time of a match: window start plus half the shapelet length (Alg. 6).

    For an odd length the middle falls between two samples and the time is
    their mean. Batch and online detection both call this function, so their
    event times agree exactly.

    Parameters
    ----------
    times : ndarray of shape (n_samples,)
    start : int or ndarray of int
    length : int

    Returns
    -------
    time : float or ndarray

    Examples
    --------
    >>> import numpy as np
    >>> t = np.arange(10) / 10
    >>> float(event_time(t, 2, 4)), float(event_time(t, 2, 3))
    (0.4, 0.35)
    """
    mid = np.asarray(start) + length // 2
    if length % 2 == 0:
        return times[mid]
    return (times[mid] + times[mid + 1]) / 2.0


def detect_events(distances: np.ndarray, delta: float, length: int) -> np.ndarray:
    """Window starts of the events found in one distance series (Alg. 6).

    Parameters
    ----------
    distances : ndarray of shape (n_windows,)
        Distance of the shapelet to every window.
    delta : float
        The shapelet's threshold; the series is ``min(delta, distances)``.
    length : int
        Shapelet length.

    Returns
    -------
    starts : ndarray of int

    Examples
    --------
    >>> import numpy as np
    >>> d = np.array([0.9, 0.8, 0.1, 0.7, 0.9, 0.9, 0.15, 0.9, 0.9])
    >>> detect_events(d, 0.5, 2)
    array([2, 6])
    """
    clipped = np.minimum(distances, delta)
    return relative_minima(clipped, minima_order(length))
