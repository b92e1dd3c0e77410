"""Confounded labels: distinct shapelets that explain a label equally well.

Weak labels cannot separate two shapes that always occur together (thesis
§4.3, §5: the box impact and the push that follows it). The library can
notice it: among the candidates whose gain is near the chosen one's (the pool
of :func:`skshapelet.learn._search.learn_shapelets`), an *alternative* is one whose
matches in the same positive episodes lie more than ``dt_max`` away from the
chosen shapelet's. A candidate that matches the same moments on other
channels sees the same event and is not a rival: detections of either would
be right. :func:`alternatives`
finds them; the detector keeps them in ``alternatives_`` and warns with
:class:`AmbiguousLabelWarning`.

Pure numpy on clean arrays (detections from
:func:`skshapelet.learn._refine.detections_of`).
"""

from __future__ import annotations

import numpy as np

__all__ = ["AmbiguousLabelWarning", "match_times", "alternatives"]

#: Candidates of the pool whose detections are compared with the chosen one's.
MAX_CHECKED = 12
#: Alternatives kept per label, by decreasing gain.
MAX_ALTERNATIVES = 3
#: An alternative must fire in at least this share of the positive episodes in
#: which the chosen shapelet fires ...
MIN_SHARED = 0.5
#: ... and in at least this many of them (fewer say nothing about a confound).
MIN_EPISODES = 5


class AmbiguousLabelWarning(UserWarning):
    """Weak labels do not tell which of several distinct shapes is the event."""


def match_times(found, times, length, n_episodes):
    """Time of the best (lowest-distance) detection in every episode.

    Parameters
    ----------
    found : (ndarray of int, ndarray of float, ndarray of int)
        Episodes, distances and window starts of the detections
        (:func:`skshapelet.learn._refine.detections_of`).
    times : sequence of ndarray
        The episodes' time indexes.
    length : int
        The shapelet's length (the event time is the window's middle).
    n_episodes : int

    Returns
    -------
    best : ndarray of shape (n_episodes,)
        NaN where the shapelet does not fire.

    Examples
    --------
    >>> import numpy as np
    >>> found = (np.array([0, 0, 2]), np.array([0.3, 0.1, 0.2]), np.array([5, 9, 1]))
    >>> match_times(found, [np.arange(20.0)] * 3, 4, 3).tolist()
    [11.0, nan, 3.0]
    """
    from ..detect._minima import event_time

    ep, dist, start = found
    best = np.full(n_episodes, np.nan)
    lowest = np.full(n_episodes, np.inf)
    for e, d, s in zip(ep, dist, start):
        if d < lowest[e]:
            lowest[e] = d
            best[e] = float(event_time(times[e], int(s), length))
    return best


def _close(a, b, mask, dt_max):
    """Whether two shapelets' matches are within ``dt_max`` (median) where both fire."""
    mask = mask & ~np.isnan(b)
    return bool(mask.any()) and abs(float(np.median(a[mask] - b[mask]))) <= dt_max


def alternatives(chosen, pool, positive, times, dt_max):
    """Distinct alternatives of a chosen shapelet among near-equal candidates.

    Parameters
    ----------
    chosen : dict
        ``channels`` (tuple of int), ``length`` (int) and ``found`` (its
        detections on the episodes).
    pool : list of dict
        The same for the candidates to compare, by decreasing gain, each also
        with its ``gain``.
    positive : ndarray of bool of shape (n_episodes,)
        Episodes with the label.
    times : sequence of ndarray
        The episodes' time indexes.
    dt_max : float
        Matches farther apart than this (s) are distinct events.

    Returns
    -------
    picked : list of (int, float, int)
        Position in ``pool``, median time offset of its matches from the
        chosen one's (s) and the number of positive episodes where both fire.
    """
    n = len(times)
    base = match_times(chosen["found"], times, chosen["length"], n)
    fires = positive & ~np.isnan(base)
    if not fires.any():
        return []
    picked, kept_times = [], []
    for pos, cand in enumerate(pool):
        at = match_times(cand["found"], times, cand["length"], n)
        both = fires & ~np.isnan(at)
        if both.sum() < max(MIN_EPISODES, MIN_SHARED * fires.sum()):
            continue
        offset = float(np.median(at[both] - base[both]))
        if abs(offset) <= dt_max:
            continue  # the same moment (maybe on other channels): not a rival
        # not a copy of an alternative already kept
        if any(_close(at, prev, both, dt_max) for prev in kept_times):
            continue
        picked.append((pos, offset, int(both.sum())))
        kept_times.append(at)
        if len(picked) == MAX_ALTERNATIVES:
            break
    return picked
