"""Early confirmation of detections: a short look-ahead, then a causal hold.

Beyond the thesis. Alg. 6 confirms a minimum of ``min(delta, BMD)`` once
``len(s)`` further windows are known (thesis §3.5), so an event is reported a
whole shapelet after its match ends; §4.4 and §5 name this delay as the limit
of online detection. The *early* rule decides sooner, in two causal steps:

1. a window is a candidate when its clipped distance is a strict minimum of
   the ``±look_ahead`` windows around it (:func:`early_look_ahead`, a short
   fraction of the shapelet), so it is confirmed ``look_ahead`` windows after
   it starts;
2. a candidate that starts fewer than :func:`early_hold` windows (the
   shapelet's length) after the previous candidate of the same shapelet is
   dropped: the later minima of one occurrence are suppressed without waiting
   for them, and a run of minima each within a shapelet length of the last
   (an oscillating contact) gives one detection, its first.

Both steps only look at earlier windows or at the short look-ahead, and both
are pure functions of the window starts, so batch detection
(:func:`skshapelet.detect._minima.event_minima`) and the online detector
(which keeps the last kept start of every shapelet) give the same detections.
"""

from __future__ import annotations

import numpy as np

__all__ = ["EARLY_LOOK_AHEAD_FRACTION", "early_look_ahead", "early_hold",
           "suppress_following"]

#: Look-ahead of the early rule as a fraction of the shapelet length: a
#: candidate must be the strict minimum of ``±max(1, length * fraction)``
#: windows. A fraction (not seconds) keeps the rule the same at every
#: sampling rate, as the shapelet lengths are.
EARLY_LOOK_AHEAD_FRACTION = 0.125


def early_look_ahead(length: int) -> int:
    """Windows after a candidate that the early rule waits for.

    Parameters
    ----------
    length : int
        Shapelet length in samples.

    Returns
    -------
    look_ahead : int
        ``max(1, floor(length * EARLY_LOOK_AHEAD_FRACTION))``.

    Examples
    --------
    >>> early_look_ahead(50), early_look_ahead(17), early_look_ahead(3)
    (6, 2, 1)
    """
    return max(1, int(int(length) * EARLY_LOOK_AHEAD_FRACTION))


def early_hold(length: int) -> int:
    """Windows after a kept detection in which the early rule drops others.

    The shapelet's length, the extent of Alg. 6's neighbourhood on one side.

    Examples
    --------
    >>> early_hold(50), early_hold(0)
    (50, 1)
    """
    return max(1, int(length))


def suppress_following(starts: np.ndarray, hold: int) -> np.ndarray:
    """Drop candidates that start fewer than ``hold`` windows after the previous.

    Scanning in time order, a candidate is kept when it starts at least
    ``hold`` windows after the previous candidate (kept or not), so a run of
    candidates closer than ``hold`` to each other gives one detection, the
    first. The decision depends only on earlier candidates, so a stream can
    make it as soon as a candidate is confirmed.

    Parameters
    ----------
    starts : ndarray of int of shape (n,)
        Window starts of the candidates, increasing.
    hold : int

    Returns
    -------
    kept : ndarray of int
        The kept starts (a subset of ``starts``).

    Examples
    --------
    >>> import numpy as np
    >>> suppress_following(np.array([3, 5, 9, 14, 15, 30]), 6)
    array([ 3, 30])
    >>> suppress_following(np.array([], dtype=int), 6)
    array([], dtype=int64)
    """
    starts = np.asarray(starts, dtype=np.intp)
    if starts.size < 2:
        return starts
    keep = np.ones(starts.size, dtype=bool)
    keep[1:] = np.diff(starts) >= hold
    return starts[keep]
