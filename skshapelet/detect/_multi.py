"""Several shapelets per label: the merge rule of their detections (beyond the thesis).

Thesis Def. 18 gives every label one shapelet. A label whose positive episodes
fall into families that no single shapelet covers (the simulator's box impact
at slow and at fast wiping) may get up to ``max_shapelets_per_label``
shapelets; their detections are reported as one label. Two detections of the
same label by *different* shapelets that lie within the suppression
neighbourhood of either are one event, and only the better one is kept.

**The rule** (:func:`cross_suppress`). Every detection has a doubled centre
``c2 = 2 * start + length`` (twice the sample position of its event time,
:func:`skshapelet.detect._minima.event_time`, in integers), a score
``distance / delta`` (how deep below its own threshold it is, so that
shapelets with different thresholds compare), the rank of its shapelet within
its label (0 for the first) and the half-width ``order`` of its shapelet's
neighbourhood (:func:`skshapelet.detect._minima.minima_order`). Detections ``i``
and ``j`` of different shapelets *conflict* when ``|c2_i - c2_j| <= 2 *
max(order_i, order_j)``. A detection is kept when its ``(score, rank)`` is
smaller than that of every detection it conflicts with. Like Alg. 6's
relative minima, the rule is local: whether a detection is kept depends only
on the detections within that distance, not on whether those are kept
themselves, so that a stream can decide it exactly after a bounded delay.
Detections of one shapelet never conflict (Alg. 6 keeps them more than
``order`` windows apart).

**Streams** (:class:`StreamMerger`). A detection of shapelet ``a`` is emitted
once every detection of the other shapelets ``b`` of its label that could
conflict with it has been confirmed: that is when the stream has reached
``ceil((c2 + offset_a) / 2)`` samples of its segment, with ``offset_a =
max_b (2 * max(order_a, order_b) + 2 * order_b + len(b))``, or at the end of
the segment. The extra latency is at most the neighbourhood plus the
confirmation delay of the label's slowest other shapelet.

Pure numpy; the batch detector (:func:`skshapelet.detect._detector._episode_events`)
and :class:`~skshapelet.OnlineEventDetector` both call :func:`cross_suppress`.
"""

from __future__ import annotations

import numpy as np

__all__ = ["all_shapelets", "cross_suppress", "merge_offsets", "merge_found",
           "timed_f1", "StreamMerger"]


def all_shapelets(detector) -> list:
    """Every shapelet of a fitted detector, label by label, first ones first.

    Labels follow ``classes_``; a label's further shapelets
    (``max_shapelets_per_label > 1``) come from ``shapelets_per_label_``
    (absent in models saved before it existed).
    """
    per_label = getattr(detector, "shapelets_per_label_", None) or {}
    out = []
    for c in detector.classes_:
        out += per_label.get(c) or [detector.shapelets_[c]]
    return out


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


class StreamMerger:
    """Cross-shapelet suppression on a stream, exactly as :func:`cross_suppress`.

    Parameters
    ----------
    members : dict of int to (hashable, int, int, int)
        For every shapelet (by its position in the detector's shapelet list)
        of a label with several shapelets: ``(label, rank, length, order)``,
        its rank within the label (0 for the first) and its neighbourhood
        half-width.
    deltas : dict of int to float
        The threshold of every such shapelet.

    Notes
    -----
    :meth:`add` takes a confirmed detection (Alg. 6) of one of these
    shapelets; :meth:`release` returns the detections whose fate is decided
    once the segment holds ``n_seen`` samples, :meth:`finish` those pending
    at the segment's end. Detections stay stored while a later one could
    conflict with them.
    """

    def __init__(self, members, deltas):
        self.members = dict(members)
        self.deltas = dict(deltas)
        by_label: dict = {}
        for m, (lab, rank, length, order) in self.members.items():
            by_label.setdefault(lab, []).append((rank, m, length, order))
        self.offset = {}
        self.reach = {}
        self.lead = {}
        for lab, items in by_label.items():
            items.sort()
            offs = merge_offsets([x[2] for x in items], [x[3] for x in items])
            for (_, m, _, _), off in zip(items, offs):
                self.offset[m] = int(off)
            self.reach[lab] = 2 * max(x[3] for x in items)
            # earliest doubled centre a detection confirmed later can have is
            # 2 * n_seen + 2 - lead
            self.lead[lab] = max(2 * x[3] + x[2] for x in items)
        self.reset()

    def takes(self, member: int) -> bool:
        """Whether detections of this shapelet go through the merger."""
        return member in self.members

    def reset(self):
        """Forget every stored detection (a new segment)."""
        # per label: columns c2, score, rank, order, due, released; payloads
        self._store = {lab: [] for lab in self.reach}

    def max_delay(self, member: int) -> int:
        """Samples from a match's first sample to its emission, at most."""
        _, _, length, order = self.members[member]
        return max(-(-(length + self.offset[member]) // 2), order + length) - 1

    def add(self, member, start, event):
        """Store a confirmed detection: shapelet ``member``, window ``start``."""
        lab, rank, length, order = self.members[member]
        c2 = 2 * int(start) + length
        due = max(-(-(c2 + self.offset[member]) // 2), int(start) + order + length)
        self._store[lab].append(
            [c2, float(event[2]) / self.deltas[member], rank, order, due, False,
             event])

    def release(self, n_seen):
        """Decided detections: list of ``(event, due)``, ``due`` the sample count.

        ``n_seen`` is the number of samples of the current segment seen so
        far; a kept detection is returned once ``due <= n_seen``.
        """
        out = []
        for lab, store in self._store.items():
            if not store:
                continue
            ready = [e for e in store if not e[5] and e[4] <= n_seen]
            if ready:
                keep = self._decide(store)
                for e, k in zip(store, keep):
                    if not e[5] and e[4] <= n_seen:
                        e[5] = True
                        if k:
                            out.append((e[6], e[4]))
            # drop what no pending or later detection can conflict with
            pending = [e[0] for e in store if not e[5]]
            floor = min(pending + [2 * n_seen + 2 - self.lead[lab]]) - self.reach[lab]
            self._store[lab] = [e for e in store if not e[5] or e[0] >= floor]
        return out

    def finish(self):
        """The kept detections still pending at the end of a segment."""
        out = []
        for store in self._store.values():
            if store:
                keep = self._decide(store)
                out += [e[6] for e, k in zip(store, keep) if k and not e[5]]
        self.reset()
        return out

    @staticmethod
    def _decide(store):
        cols = list(zip(*[e[:4] for e in store]))
        return cross_suppress(*cols)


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
        time takes its nearest free detection); the others are false alarms.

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
    hits = false = n_given = 0
    for det, want in zip(at, given):
        det = np.sort(np.asarray(det, dtype=np.float64))
        want = np.asarray(want, dtype=np.float64)
        n_given += want.size
        used = np.zeros(det.size, dtype=bool)
        for t in want:
            free = np.flatnonzero(~used & (np.abs(det - t) < dt_max))
            if free.size:
                used[free[np.argmin(np.abs(det[free] - t))]] = True
        hits += int(used.sum())
        false += int((~used).sum())
    if hits + false + n_given == 0:
        return 1.0
    return 2 * hits / (2 * hits + false + (n_given - hits)) if hits else 0.0
