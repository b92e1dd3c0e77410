"""Detection-aware choice among shapelets of near-equal gain (beyond the thesis).

Alg. 1 ranks a candidate by the information gain of one number per episode,
its best match distance (BMD). A shapelet that also matches other moments of
the episodes that hold its label costs nothing there, although each such
match is a false detection (thesis §4.3 notes the look-alike problem). Weak
labels still say something about detections:

- a detection in an episode without the label is a false positive;
- an episode with the label holds at least one event of it, and detections
  beyond its likely number of events are surplus.

Among the candidates whose gain is near the best (the shortlist of
:func:`skshapelet.learn._search.learn_shapelets`), :func:`choose_by_detections` runs
Alg. 6 on the training episodes and picks the one with the best *weak
detection F1*: hits are detections up to the likely count of a positive
episode, false alarms are the surplus and every detection in a negative
episode, misses are the likely events without a detection. The likely count
of a positive episode is the smallest number of detections by which a
shortlisted candidate explains it (at least 1): a candidate that fires once in
every positive episode shows that one event per episode suffices, while a
label whose events really repeat (several screws in one wipe) makes every
candidate fire several times. Ties keep Alg. 1's order.

All functions are pure numpy on clean arrays.
"""

from __future__ import annotations

import numpy as np

from ..core._distance import (
    channel_distances,
    prepare_rows,
    prepared_distances,
    stacked_windows,
)
from ..core._normalization import normalize_rows
from ..detect._minima import (
    SUPPRESSION_WINDOWS,
    event_minima,
    event_time,
    minima_order,
    timed_f1,
)

__all__ = ["SampleWindows", "detections_of", "detections_by_rule", "likely_counts",
           "weak_detection_scores", "choose_by_detections",
           "choose_rule_and_candidate", "timed_detection_scores", "best_match_of"]

#: Candidates whose distance rows are computed at once (bounds the memory of
#: the (windows x candidates) block).
PROFILE_BLOCK = 32


def detections_of(episodes, candidates, p, sigma_min, metric, window):
    """Alg. 6 for many shapelets on many episodes: where each one fires.

    Parameters
    ----------
    episodes : sequence of ndarray of shape (n_samples_i, n_channels)
    candidates : sequence of (values, channels, delta)
        ``values`` the normalised shapelet ``(length, n_dims)``, ``channels``
        its channel indices, ``delta`` its threshold.
    p : float
    sigma_min : ndarray of shape (n_channels,)
    metric : {"euclidean", "manhattan", "angular"}
    window : {"shapelet", "half_shapelet"}
        The neighbourhood rule of Alg. 6 (:func:`minima_order`).

    Returns
    -------
    found : list of (ndarray of int, ndarray of float, ndarray of int)
        For every candidate, the episode, the distance and the window start
        (within its episode) of each detection.

    Examples
    --------
    >>> import numpy as np
    >>> from skshapelet.core._normalization import np_normalize
    >>> rng = np.random.RandomState(0)
    >>> x = rng.normal(0, 0.05, (60, 1))
    >>> x[20:30, 0] += np.sin(np.linspace(0, np.pi, 10))
    >>> s = np_normalize(x[None, 20:30], 2, 0.1)[0]
    >>> (ep, dist, start), = detections_of([x, x[::-1]], [(s, (0,), 0.5)], 2,
    ...                                    np.array([0.1]), "euclidean", "shapelet")
    >>> ep.tolist(), start.tolist(), bool(dist[0] < 1e-6)
    ([0, 1], [20, 30], True)
    """
    return detections_by_rule(SampleWindows(episodes, p, sigma_min, metric),
                              candidates, (window,))[window]


#: Bytes of prepared window rows :class:`SampleWindows` keeps between calls
#: (the oldest (length, channel) entries go first beyond it).
CACHE_BYTES = 2 ** 28


class SampleWindows:
    """The windows of a fixed set of episodes, prepared once for many calls.

    :func:`detections_by_rule` needs, for every (length, channel), the
    n_p-normalised windows of all episodes (Eq. 3.6) in the matrix-product form
    of the metric, and the layout of all episodes in one series. The
    detection-aware choice, the timed choice and the search for alternatives
    of one fit all look at the same sample of episodes; this object computes
    each of those arrays once and keeps the recent ones (``CACHE_BYTES``).

    Parameters
    ----------
    episodes : sequence of ndarray of shape (n_samples_i, n_channels)
    p : float
    sigma_min : ndarray of shape (n_channels,)
    metric : {"euclidean", "manhattan", "angular"}
    """

    def __init__(self, episodes, p, sigma_min, metric):
        self.episodes = list(episodes)
        self.p, self.sigma_min, self.metric = p, sigma_min, metric
        self._layouts: dict = {}
        self._rows: dict = {}

    def layout(self, length):
        """All episodes' windows in one series, or None if none is long enough.

        Returns ``(ep_of, first_of, edge, position, size)``: the episode and
        the episode's first window of every window, the first and last window
        of every episode (never minima), every window's place in a series of
        ``size`` where episodes are separated by ``+inf`` runs wider than the
        widest neighbourhood of Alg. 6.
        """
        if length not in self._layouts:
            n_win = np.array([max(0, len(v) - length + 1) for v in self.episodes])
            if not (n_win > 0).any():
                self._layouts[length] = None
                return None
            order = max(minima_order(length, w) for w in SUPPRESSION_WINDOWS)
            n_win = n_win[n_win > 0]
            ep_of = np.repeat(np.flatnonzero(
                [len(v) >= length for v in self.episodes]), n_win)
            first = np.cumsum(n_win) - n_win
            position = np.arange(ep_of.size) + order * np.searchsorted(
                first, np.arange(ep_of.size), side="right")
            edge = np.zeros(ep_of.size, dtype=bool)
            edge[first] = edge[first + n_win - 1] = True
            self._layouts[length] = (ep_of, np.repeat(first, n_win), edge,
                                     position, int(position[-1]) + 1 + order)
        return self._layouts[length]

    def rows(self, length, channel):
        """Prepared rows (:func:`prepare_rows`) of one channel's windows."""
        key = (length, channel)
        if key in self._rows:
            return self._rows[key]
        usable = [v for v in self.episodes if len(v) >= length]
        raw = np.ascontiguousarray(stacked_windows(usable, channel, length))
        rows = prepare_rows(normalize_rows(raw, self.p, self.sigma_min[channel]),
                            self.metric)
        self._rows[key] = rows
        total = sum(r.nbytes for r in self._rows.values())
        while total > CACHE_BYTES and len(self._rows) > 1:
            oldest = next(iter(self._rows))
            total -= self._rows.pop(oldest).nbytes
        return rows


def _distance_series(sample, candidates):
    """Every candidate's distance to every window of the sample, length by length.

    Yields ``(length, layout, i, series)``: the sample's layout for the
    candidate's length (:meth:`SampleWindows.layout`) and the candidate's
    mean per-channel distance to each of its windows (the channels added in
    increasing order, as the candidates of a search hold them); ``series`` is
    None when no episode is long enough. Distances of up to
    :data:`PROFILE_BLOCK` candidates are computed in one matrix product.
    """
    by_length: dict = {}
    for i, (values, _, _) in enumerate(candidates):
        by_length.setdefault(int(values.shape[0]), []).append(i)
    for length, members in by_length.items():
        layout = sample.layout(length)
        if layout is None:
            for i in members:
                yield length, None, i, None
            continue
        n_windows = layout[0].size
        used = sorted({int(c) for i in members for c in candidates[i][1]})
        for a in range(0, len(members), PROFILE_BLOCK):
            block = members[a:a + PROFILE_BLOCK]
            total = np.zeros((len(block), n_windows))  # a row per candidate
            for c in used:
                cols = [k for k, i in enumerate(block) if c in candidates[i][1]]
                if not cols:
                    continue
                shapes = np.stack([
                    candidates[block[k]][0][:, list(candidates[block[k]][1]).index(c)]
                    for k in cols])
                total[cols] += prepared_distances(sample.rows(length, c), shapes,
                                                  sample.metric).T
            n_dims = np.array([len(candidates[i][1]) for i in block], dtype=np.float64)
            for k, i in enumerate(block):
                yield length, layout, i, total[k] / n_dims[k]


def detections_by_rule(sample, candidates, windows):
    """:func:`detections_of` under several neighbourhood rules at once.

    The distances are computed once; only Alg. 6's relative minima are
    searched once per rule.

    Parameters
    ----------
    sample : SampleWindows
        The episodes (and their prepared windows).
    candidates : sequence of (values, channels, delta)
    windows : sequence of str
        Rules of :func:`minima_order`.

    Returns
    -------
    found : dict
        ``window -> list`` as returned by :func:`detections_of`.
    """
    windows = tuple(windows)
    found = {w: [None] * len(candidates) for w in windows}
    padded, padded_for = None, None
    for length, layout, i, series in _distance_series(sample, candidates):
        if layout is None:
            for w in windows:
                found[w][i] = (np.empty(0, np.intp), np.empty(0),
                               np.empty(0, np.intp))
            continue
        ep_of, first_of, edge, position, size = layout
        if padded_for != length:
            padded, padded_for = np.full(size, np.inf), length
            # an episode's first and last windows are never detections (as
            # in batch); they are excluded before a held rule's hold sees them
            allowed = np.zeros(size, dtype=bool)
            allowed[position[~edge]] = True
        delta = candidates[i][2]
        series = np.minimum(series, np.float64(delta))
        padded[position] = series
        for w in windows:
            at = event_minima(padded, delta, length, w, allowed)
            win = np.searchsorted(position, at)
            win = win[~edge[win]]
            found[w][i] = (ep_of[win], series[win], win - first_of[win])
    return found


def likely_counts(pos):
    """Likely number of events of every positive episode (columns of ``pos``).

    ``pos`` holds the detection counts of the shortlisted candidates (rows) in
    the positive episodes (columns): the fewest detections, at least 1, by
    which some candidate explains the episode. (A median of the counts was
    measured and rejected, see ``docs/precision.md``.)
    """
    fired = np.where(pos > 0, pos, np.nan).astype(np.float64)
    none = np.all(pos == 0, axis=0)
    fired[:, none] = 1.0
    return np.maximum(1, np.nanmin(fired, axis=0)).astype(np.int64)


def weak_detection_scores(counts, positive, likely=None):
    """Weak detection F1 of candidates from their detection counts.

    Parameters
    ----------
    counts : ndarray of int of shape (n_candidates, n_episodes)
        Detections of every candidate in every training episode.
    positive : ndarray of bool of shape (n_episodes,)
        Episodes that hold the label.
    likely : ndarray of int of shape (n_positive,), optional
        The likely number of events of every positive episode; by default
        estimated from ``counts`` (:func:`likely_counts`).

    Returns
    -------
    f1, precision, recall : ndarray of shape (n_candidates,)
        Hits are detections up to each positive episode's likely count (the
        fewest detections, at least 1, by which some candidate explains the
        episode), false alarms the surplus beyond it plus all detections in
        negative episodes, misses the likely events without a detection.

    Examples
    --------
    >>> import numpy as np
    >>> positive = np.array([True, True, False, False])
    >>> counts = np.array([[1, 1, 0, 0],    # once per positive episode
    ...                    [2, 2, 0, 0],    # fires twice: surplus
    ...                    [1, 1, 1, 0]])   # a false alarm in a negative
    >>> f1, precision, recall = weak_detection_scores(counts, positive)
    >>> np.round(f1, 3).tolist(), precision.tolist()
    ([1.0, 0.667, 0.8], [1.0, 0.5, 0.6666666666666666])
    """
    counts = np.asarray(counts, dtype=np.int64)
    pos = counts[:, positive]
    likely = likely_counts(pos) if likely is None else np.asarray(likely)
    hits = np.minimum(pos, likely).sum(axis=1)
    surplus = np.maximum(pos - likely, 0).sum(axis=1)
    false = counts[:, ~positive].sum(axis=1) + surplus
    missed = likely.sum() - hits
    with np.errstate(invalid="ignore", divide="ignore"):
        precision = np.where(hits + false > 0, hits / (hits + false), 0.0)
        recall = hits / max(1, likely.sum())
        f1 = np.where(hits > 0, 2 * hits / (2 * hits + false + missed), 0.0)
    return f1, precision, recall


def _likely(counts, positive, known):
    """Likely counts of the positive episodes; ``known`` ones (>= 1) win."""
    likely = likely_counts(counts[:, positive])
    if known is not None:
        given = np.asarray(known)[positive]
        likely = np.where(given >= 1, given, likely)
    return likely


def choose_by_detections(found, positive, n_episodes, known=None):
    """Position in the shortlist of the candidate with the best weak detection F1.

    Parameters
    ----------
    found : list of tuples
        :func:`detections_of` of the shortlist, in Alg. 1's order.
    positive : ndarray of bool of shape (n_episodes,)
    n_episodes : int
    known : ndarray of int of shape (n_episodes,), optional
        The number of events of the label where it is known (episodes with
        given event times), -1 elsewhere; a known count replaces the likely
        count of its episode.

    Returns
    -------
    choice : int
        The first of the best (ties keep Alg. 1's order).
    scores : ndarray of shape (n_candidates,)
        Their weak detection F1.
    """
    counts = np.array([np.bincount(f[0], minlength=n_episodes) for f in found])
    positive = np.asarray(positive, dtype=bool)
    f1 = weak_detection_scores(counts, positive,
                               _likely(counts, positive, known))[0]
    return int(np.argmax(f1)), f1


def choose_rule_and_candidate(found, positive, n_episodes, known=None):
    """The best (neighbourhood rule, candidate) pair by weak detection F1.

    Used by ``suppression_window="auto"``: every label gets the rule of Alg.
    6's neighbourhood under which one of its shortlisted candidates detects
    best. The likely counts come from the *last* (the most permissive, e.g.
    ``"half_shapelet"``) rule, under which repeated events close together
    (several screws in a second) are still told apart; a rule that merges
    them then misses events, while a rule that splits one event in two pays
    a surplus detection.

    Parameters
    ----------
    found : dict
        ``rule -> list`` of :func:`detections_of` results of the shortlist, in
        Alg. 1's order; rules in order of preference (ties keep the first).
    positive : ndarray of bool of shape (n_episodes,)
    n_episodes : int
    known : ndarray of int of shape (n_episodes,), optional
        Known numbers of events (given event times), -1 elsewhere; they replace
        the likely counts, so a few timed episodes tell repeated events from
        an event with two minima.

    Returns
    -------
    rule : str
    choice : int
        Position of the chosen candidate in the shortlist.
    scores : dict
        ``rule -> ndarray`` of the candidates' weak detection F1.

    Examples
    --------
    >>> import numpy as np
    >>> positive = np.array([True, True, False])
    >>> one = (np.array([0, 1]), np.zeros(2), np.array([5, 5]))
    >>> two = (np.array([0, 0, 1, 1]), np.zeros(4), np.array([5, 9, 5, 9]))
    >>> found = {"shapelet": [one, one], "half_shapelet": [two, one]}
    >>> rule, choice, _ = choose_rule_and_candidate(found, positive, 3)
    >>> rule, choice   # a candidate fires once: one event per episode
    ('shapelet', 0)
    >>> found = {"shapelet": [one, one], "half_shapelet": [two, two]}
    >>> choose_rule_and_candidate(found, positive, 3)[:2]   # two events
    ('half_shapelet', 0)
    >>> known = np.array([1, 1, -1])    # timed episodes: one event each
    >>> choose_rule_and_candidate(found, positive, 3, known)[:2]
    ('shapelet', 0)
    """
    positive = np.asarray(positive, dtype=bool)
    rules = list(found)
    counts = {w: np.array([np.bincount(f[0], minlength=n_episodes)
                           for f in found[w]]) for w in rules}
    likely = _likely(counts[rules[-1]], positive, known)
    scores = {w: weak_detection_scores(counts[w], positive, likely)[0]
              for w in rules}
    best = max(float(scores[w].max()) for w in rules)
    rule = next(w for w in rules if scores[w].max() == best)
    return rule, int(np.argmax(scores[rule])), scores


def timed_detection_scores(found, times, length, given, dt_max):
    """Event F1 of candidates on the episodes whose event times are given.

    Parameters
    ----------
    found : list of tuples
        :func:`detections_of` of the candidates on some episodes.
    times : sequence of ndarray
        Those episodes' time indexes.
    length : sequence of int
        Each candidate's length (its detection time is the window's middle).
    given : sequence of ndarray or None
        Per episode, the given times of the label (an empty array: the episode
        was timed and holds none); None for episodes without times, which are
        skipped.
    dt_max : float
        A detection within ``dt_max`` of a given time is a hit (one per given
        time); every other detection is a false alarm.

    Returns
    -------
    f1 : ndarray of shape (n_candidates,)
        1.0 for every candidate when no episode has times.

    Examples
    --------
    >>> import numpy as np
    >>> t = [np.arange(100) * 0.1]
    >>> near = (np.array([0]), np.array([0.1]), np.array([48]))   # at 5.0 s
    >>> far = (np.array([0]), np.array([0.1]), np.array([8]))     # at 1.0 s
    >>> timed_detection_scores([near, far], t, [4, 4], [np.array([5.1])], 0.5)
    array([1., 0.])
    """
    timed = [i for i, g in enumerate(given) if g is not None]
    if not timed:
        return np.ones(len(found))
    want = [np.asarray(given[i], dtype=np.float64) for i in timed]
    if not sum(w.size for w in want):
        return np.zeros(len(found))
    return np.array([timed_f1([event_time(times[i], start[ep == i], length[c])
                               for i in timed], want, dt_max)
                     for c, (ep, _, start) in enumerate(found)])


def best_match_of(episodes, candidate, p, sigma_min, metric):
    """Best match distance (Def. 16) of one candidate to every episode.

    The same steps as :func:`detections_of` (n_p-normalised windows,
    per-channel distances averaged over the channels) with the shapelet's
    channel as a strided column of the product: rounding one bit away from
    :func:`_distance_series`, which the KDE threshold of the timed choice
    amplifies, so models fitted with ``use_event_times`` keep this form.
    2.0, the largest distance, for an episode shorter than the candidate.
    """
    values, channels, _ = candidate
    length = values.shape[0]
    out = np.full(len(episodes), 2.0)
    for i, v in enumerate(episodes):
        if len(v) < length:
            continue
        total = np.zeros(len(v) - length + 1)
        for j, c in enumerate(channels):
            w = normalize_rows(np.ascontiguousarray(stacked_windows([v], c, length)),
                               p, sigma_min[c])
            total += channel_distances(w, values[None, :, j], metric)[:, 0]
        out[i] = total.min() / len(channels)
    return out
