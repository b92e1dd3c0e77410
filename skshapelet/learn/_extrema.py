"""Relative extrema for candidate pruning (thesis §3.4.4.1, Alg. 4 step 1)."""

from __future__ import annotations

import numpy as np
from scipy.ndimage import maximum_filter1d, minimum_filter1d, uniform_filter1d

__all__ = ["relative_extrema", "episode_extrema", "moving_std", "spread_extrema"]


def relative_extrema(x: np.ndarray, window: int | None) -> np.ndarray:
    """Positions of the extrema of a 1-D signal within ``±window`` samples.

    A sample is kept when it is the largest (or smallest) value within
    ``±window`` samples of itself; of a run of equal extreme values only the
    first is kept. ``window=None`` returns the global maximum and minimum only
    (thesis §4.2.6, ``w_ext = inf``).

    Parameters
    ----------
    x : ndarray of shape (n_samples,)
    window : int or None

    Returns
    -------
    positions : ndarray of int
        Sorted, unique.

    Examples
    --------
    >>> import numpy as np
    >>> x = np.array([0.0, 3.0, 0.0, 1.0, 0.0, -2.0, 0.0])
    >>> relative_extrema(x, None)
    array([1, 5])
    >>> relative_extrema(x, 1)
    array([0, 1, 2, 3, 5, 6])
    >>> relative_extrema(x, 2)  # ties count: the zeros are minima of their window
    array([0, 1, 2, 5, 6])
    """
    if x.size == 0:
        return np.empty(0, dtype=np.intp)
    if window is None:
        return np.unique([int(np.argmax(x)), int(np.argmin(x))])
    size = 2 * int(window) + 1
    is_max = x == maximum_filter1d(x, size, mode="nearest")
    is_min = x == minimum_filter1d(x, size, mode="nearest")
    keep = is_max | is_min
    # first of a run of equal values
    same_as_prev = np.zeros_like(keep)
    same_as_prev[1:] = (x[1:] == x[:-1]) & keep[:-1]
    return np.flatnonzero(keep & ~same_as_prev)


def moving_std(x: np.ndarray, size: int) -> np.ndarray:
    """Standard deviation of the ``size`` samples around every sample.

    Examples
    --------
    >>> import numpy as np
    >>> np.round(moving_std(np.array([0.0, 0.0, 0.0, 1.0, -1.0, 1.0, -1.0]), 3), 2)
    array([0.  , 0.  , 0.47, 0.82, 0.94, 0.94, 0.94])
    """
    x = np.asarray(x, dtype=np.float64)
    x = x - x.mean()  # the same spread, less cancellation
    mean = uniform_filter1d(x, int(size), mode="nearest")
    square = uniform_filter1d(x * x, int(size), mode="nearest")
    return np.sqrt(np.maximum(square - mean * mean, 0.0))


def spread_extrema(x: np.ndarray, size: int, window: int | None) -> np.ndarray:
    """Extrema of the derivative of the moving standard deviation of ``x``.

    An oscillation that starts or stops (a gait, a vibration, a wiping
    motion) changes the signal's spread, not its level or slope: neither the
    signal nor its derivative has an extremum there, but the derivative of
    its spread over ``size`` samples has one where it rises (start) or falls
    (stop) fastest. ``window`` as in :func:`relative_extrema`.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.arange(200)
    >>> x = np.where((t > 60) & (t < 140), np.sin(t), 0.0)
    >>> spread_extrema(x, 20, None).tolist()  # within half a window of 60, 140
    [52, 149]
    """
    if x.size <= 2 or size < 2:
        return np.empty(0, dtype=np.intp)
    return relative_extrema(np.gradient(moving_std(x, size)), window)


def episode_extrema(values: np.ndarray, window: int | None,
                    spread: int | None = None) -> list[np.ndarray]:
    """Extrema of every channel and of its derivative (thesis §3.4.4.1).

    Parameters
    ----------
    values : ndarray of shape (n_samples, n_channels)
    window : int or None
    spread : int or None, default=None
        Also the extrema of the derivative of each channel's moving standard
        deviation over this many samples (:func:`spread_extrema`; not in the
        thesis). None: the thesis's extrema only.

    Returns
    -------
    positions : list of ndarray
        For each channel, the sorted union of the extrema of the channel and of
        its derivative (central differences, :func:`numpy.gradient`), and of
        its spread's derivative with ``spread``.
    """
    out = []
    for x in range(values.shape[1]):
        sig = values[:, x]
        pos = relative_extrema(sig, window)
        if sig.size > 1:
            pos = np.union1d(pos, relative_extrema(np.gradient(sig), window))
        if spread is not None:
            pos = np.union1d(pos, spread_extrema(sig, spread, window))
        out.append(pos.astype(np.intp))
    return out
