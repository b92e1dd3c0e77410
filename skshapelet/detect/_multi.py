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

The rule itself lives with the other detection rules in
:mod:`skshapelet.detect._minima` (imported here under the same names); the
batch detector, the fit-time cover search and :class:`StreamMerger` call it.
"""

from __future__ import annotations

from ._minima import cross_suppress, merge_found, merge_offsets, timed_f1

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


