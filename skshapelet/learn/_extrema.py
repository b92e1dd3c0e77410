"""Relative extrema for candidate pruning (thesis §3.4.4.1, Alg. 4 step 1)."""

from __future__ import annotations

import numpy as np
from scipy.ndimage import maximum_filter1d, minimum_filter1d

__all__ = ["relative_extrema", "episode_extrema"]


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


def episode_extrema(values: np.ndarray, window: int | None) -> list[np.ndarray]:
    """Extrema of every channel and of its derivative (thesis §3.4.4.1).

    Parameters
    ----------
    values : ndarray of shape (n_samples, n_channels)
    window : int or None

    Returns
    -------
    positions : list of ndarray
        For each channel, the sorted union of the extrema of the channel and of
        its derivative (central differences, :func:`numpy.gradient`).
    """
    out = []
    for x in range(values.shape[1]):
        sig = values[:, x]
        pos = relative_extrema(sig, window)
        if sig.size > 1:
            pos = np.union1d(pos, relative_extrema(np.gradient(sig), window))
        out.append(pos)
    return out
