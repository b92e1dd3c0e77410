"""Which few training episodes are worth timing (after a weak fit).

Timing events by hand is slow, so a user times a handful of episodes per
label, not hundreds. Which handful matters: given times calibrate where the
event lies in the shapelet (:mod:`skshapelet.learn._calibration`) and choose
among near-equal candidates (``use_event_times=True``), and both are served
best by episodes that show the label's matches in their variety and by the
episodes where weak labels cannot decide. Per label, this module picks

1. the positive episodes where an alternative shapelet of the label
   (``alternatives_``, a distinct shape that explains the weak labels almost as
   well) and the chosen one disagree: they match more than ``dt_max`` apart, or
   only one of them matches; a given time there says which shape is the event;
2. then, up to the budget, positive episodes that cover the label's matches:
   each episode is described by its match (distance relative to delta, 1 for
   a missed episode; number of detections; place in the episode; each scaled
   by its spread). The default, ``strategy="quantiles"``, orders the episodes
   by the match distance and takes evenly spaced ranks (a systematic sample:
   good matches, poor ones and misses in proportion to their number, which
   the timed choice and the calibration need; a random sample has that on
   average only). ``"medoids"`` picks typical members of the groups the
   descriptions form by greedy k-medoids (the BUILD step of PAM, Kaufman and
   Rousseeuw 1990), starting from the medoid of all; ``"farthest"`` the
   extremes by farthest points (a greedy k-centre cover, Gonzalez 1985).
   Both give one pick to a group of identical descriptions (e.g. all misses)
   however large it is, and measure lower (``benchmarks/bench_timed.py``).

Episodes picked for one label count for every label they hold (the user times
all events of a picked episode), and labels with fewer positive episodes are
served first, so frequent labels are mostly covered by the others' picks.
These are pure functions on arrays.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.distance import cdist

__all__ = ["MAX_DISAGREEMENTS", "STRATEGIES", "farthest_points", "medoid_points",
           "quantile_points", "match_features", "pick_episodes"]

#: At most this many of a label's picks come from the episodes where an
#: alternative shapelet and the chosen one disagree.
MAX_DISAGREEMENTS = 2



def _pairwise(features, start):
    """Euclidean distances between the points, and the picks as a list."""
    f = np.asarray(features, dtype=np.float64)
    if f.ndim == 1:
        f = f[:, None]
    return cdist(f, f), [int(i) for i in start]

def farthest_points(features, n: int, start=()) -> list:
    """Greedy farthest-point selection: each pick is farthest from the picked.

    Parameters
    ----------
    features : ndarray of shape (n_points, n_features)
        Scaled features (Euclidean distance).
    n : int
        Number of points to add.
    start : sequence of int, default=()
        Points already picked; with none, the first pick is the medoid (the
        point with the smallest sum of distances to all others).

    Returns
    -------
    picked : list of int
        The new points, in the order picked (never one of ``start``; fewer
        than ``n`` when the points run out). Ties go to the lowest index.

    Examples
    --------
    >>> import numpy as np
    >>> f = np.array([[0.0], [0.1], [0.2], [5.0], [9.0]])
    >>> farthest_points(f, 3)
    [2, 4, 3]
    >>> farthest_points(f, 1, start=[4])
    [0]
    """
    dist, picked = _pairwise(features, start)
    m = dist.shape[0]
    new = []
    if m == 0 or n <= 0:
        return new
    if not picked:
        first = int(np.argmin(dist.sum(axis=1)))
        picked.append(first)
        new.append(first)
    nearest = dist[:, picked].min(axis=1)
    nearest[picked] = -np.inf
    while len(new) < n:
        j = int(np.argmax(nearest))
        if nearest[j] == -np.inf:
            break
        new.append(j)
        nearest = np.minimum(nearest, dist[:, j])
        nearest[j] = -np.inf
    return new


def medoid_points(features, n: int, start=()) -> list:
    """Greedy k-medoids (the BUILD step of PAM): each pick serves the most points.

    Every new point is the one that lowers the total distance of all points
    to their nearest picked point the most, so the picks are typical members
    of the groups the points form, not their outliers (as
    :func:`farthest_points` would pick).

    Parameters
    ----------
    features : ndarray of shape (n_points, n_features)
    n : int
        Number of points to add.
    start : sequence of int, default=()
        Points already picked.

    Returns
    -------
    picked : list of int
        The new points in the order picked (fewer than ``n`` when the points
        run out). Ties go to the lowest index.

    Examples
    --------
    >>> import numpy as np
    >>> f = np.array([[0.0], [0.1], [0.2], [0.3], [5.0], [5.1]])
    >>> medoid_points(f, 2)
    [2, 4]
    >>> medoid_points(f, 1, start=[1])
    [4]
    """
    dist, picked = _pairwise(features, start)
    m = dist.shape[0]
    new = []
    if m == 0 or n <= 0:
        return new
    nearest = dist[:, picked].min(axis=1) if picked else np.full(m, np.inf)
    free = np.ones(m, dtype=bool)
    free[picked] = False
    while len(new) < n and free.any():
        # total distance to the nearest pick if column j were added
        total = np.minimum(nearest[:, None], dist).sum(axis=0)
        total[~free] = np.inf
        j = int(np.argmin(total))
        new.append(j)
        free[j] = False
        nearest = np.minimum(nearest, dist[:, j])
    return new


def quantile_points(features, n: int, start=()) -> list:
    """A systematic sample along the match quality: evenly spaced ranks.

    The points not in ``start`` are ordered by their first feature (the
    match distance relative to delta; ties by the others, then by index) and
    taken at the ranks ``(k + 1/2) m / n``, ``k = 0 .. n - 1``: good matches,
    poor ones and misses each get picks in proportion to their number, as a
    random sample would on average, without its chance of missing a group
    (systematic sampling of an ordered list stratifies it implicitly).

    Parameters
    ----------
    features : ndarray of shape (n_points, n_features)
    n : int
        Number of points to add.
    start : sequence of int, default=()
        Points already picked (left out).

    Returns
    -------
    picked : list of int
        In rank order; all remaining points when there are at most ``n``.

    Examples
    --------
    >>> import numpy as np
    >>> f = np.array([[0.9], [0.1], [1.0], [1.0], [0.3], [1.0]])
    >>> quantile_points(f, 3)
    [4, 2, 5]
    >>> quantile_points(f, 10, start=[2])
    [1, 4, 0, 3, 5]
    """
    f = np.asarray(features, dtype=np.float64)
    if f.ndim == 1:
        f = f[:, None]
    taken = {int(i) for i in start}
    free = np.array([i for i in range(f.shape[0]) if i not in taken], dtype=np.intp)
    if n <= 0 or not free.size:
        return []
    keys = [free] + [f[free, j] for j in range(f.shape[1] - 1, -1, -1)]
    order = free[np.lexsort(keys)]
    m = order.size
    if n >= m:
        return order.tolist()
    ranks = ((np.arange(n) + 0.5) * m / n).astype(np.intp)
    return order[ranks].tolist()


def match_features(events, duration, delta) -> np.ndarray:
    """The features of a label's match in every episode, for farthest points.

    Parameters
    ----------
    events : sequence of sequence of (time, distance)
        Per episode, the label's detections.
    duration : sequence of (start, end)
        Per episode, its first and last time.
    delta : float
        The label's threshold.

    Returns
    -------
    features : ndarray of shape (n_episodes, 3)
        Distance of the best detection over delta (1.0 without a detection),
        number of detections (at most 3), place of the best detection in the
        episode (0 start, 1 end; 0.5 without a detection), each divided by
        its standard deviation over the episodes (when it is not 0).

    Examples
    --------
    >>> match_features([[(2.0, 0.1)], [], [(1.0, 0.3), (8.0, 0.2)]],
    ...                [(0, 10), (0, 10), (0, 10)], 0.4).round(2).tolist()
    [[0.8, 1.22, 0.82], [3.21, 0.0, 2.04], [1.6, 2.45, 3.27]]
    """
    rows = []
    for ev, (t0, t1) in zip(events, duration):
        if len(ev):
            t, d = min(ev, key=lambda e: e[1])
            span = max(float(t1) - float(t0), 1e-9)
            rows.append((float(d) / delta, min(len(ev), 3), (t - t0) / span))
        else:
            rows.append((1.0, 0, 0.5))
    f = np.array(rows, dtype=np.float64).reshape(-1, 3)
    scale = f.std(axis=0)
    scale[scale == 0] = 1.0
    return f / scale


def _best_time(ev):
    return min(ev, key=lambda e: e[1])[0] if len(ev) else None


#: How the picks after the disagreements cover a label's matches: evenly
#: spaced ranks of the match quality, greedy k-medoids (typical members of
#: every group) or farthest points (the extremes).
STRATEGIES = {"quantiles": quantile_points, "medoids": medoid_points,
              "farthest": farthest_points}


def pick_episodes(chosen, alternatives, features, n_per_label: int,
                  dt_max: float, timed=(), strategy: str = "quantiles"):
    """Per label, the episodes to time and why.

    Parameters
    ----------
    chosen : dict
        label -> per episode the chosen shapelet's detections ``(time,
        distance)``.
    alternatives : dict
        label -> list of (description, per episode detections) of its
        alternative shapelets.
    features : dict
        label -> (positive episode indices, their :func:`match_features`).
    n_per_label : int
        Timed episodes wanted per label.
    dt_max : float
        Matches farther apart than this disagree.
    timed : sequence of int, default=()
        Episodes whose times are already given; they count for their labels.
    strategy : {"quantiles", "medoids", "farthest"}, default="quantiles"
        How the picks after the disagreements cover the matches
        (:func:`quantile_points`, :func:`medoid_points` or
        :func:`farthest_points`).

    Returns
    -------
    picks : list of (int, str, str)
        ``(episode, label it was picked for, why)`` in the order picked.
    """
    labels = sorted(features, key=lambda lab: (len(features[lab][0]), lab))
    taken = {int(i): None for i in timed}
    picks = []
    for lab in labels:
        pos, feats = features[lab]
        pos = np.asarray(pos, dtype=np.intp)
        where = {int(e): j for j, e in enumerate(pos)}
        have = [where[e] for e in taken if e in where]
        want = n_per_label - len(have)
        if want <= 0:
            continue
        # 1. where an alternative shape and the chosen one disagree
        mine = chosen[lab]
        disagree, reason = [], {}
        for desc, found in alternatives.get(lab, []):
            for j, e in enumerate(pos):
                a, b = _best_time(mine[e]), _best_time(found[e])
                if a is None and b is None:
                    continue
                if a is None or b is None:
                    text = ("only the alternative shapelet" if a is None else
                            "only the chosen shapelet") + f" ({desc}) matches"
                elif abs(b - a) > dt_max:
                    text = (f"the alternative shapelet ({desc}) matches "
                            f"{b - a:+.1f} s from the chosen one")
                else:
                    continue
                if j not in reason and j not in have:
                    disagree.append(j)
                    reason[j] = text
        new = []
        if disagree:
            sub = farthest_points(feats[disagree], min(MAX_DISAGREEMENTS, want))
            new = [disagree[k] for k in sub]
            for j in new:
                picks.append((int(pos[j]), lab, "disagreement: " + reason[j]))
        # 2. cover the label's matches
        rest = STRATEGIES[strategy](feats, want - len(new), start=have + new)
        for k, j in enumerate(rest):
            ev = mine[pos[j]]
            if strategy == "medoids" and not have and not new and k == 0:
                why = "typical match (the medoid of the label's matches)"
            elif not len(ev):
                why = "coverage: no detection (a missed event?)"
            else:
                d = min(ev, key=lambda e: e[1])[1]
                why = (f"coverage: {len(ev)} detection(s), best distance "
                       f"{d:.3g}")
            picks.append((int(pos[j]), lab, why))
        for j in new + rest:
            taken[int(pos[j])] = lab
    return picks

