"""Among near-equal candidates, the one whose matches complete earliest.

Beyond the thesis, for the early confirmation rule
(:mod:`skshapelet.detect._early`). A detection can be reported once its
window is complete and the rule's look-ahead has passed, so of two
candidates that detect the same occurrences equally well, the one whose
window ends sooner after the occurrence is the more responsive. Weak labels
do not say where an occurrence is, but two candidates that fire on the same
episode near the same place detect the same occurrence: the difference of
their completion samples there is measured without knowing the event's time.

:func:`completion_lead` compares a candidate with a reference on the episodes
where both fire; :func:`prefer_early` picks, among the candidates whose weak
detection F1 is within :data:`NEAR_EQUAL_F1` of the chosen one, the one that
completes earliest relative to it (the chosen one when none is earlier).

The candidates that end at an extremum, not centred on it, make the choice
sooner, and also bigger: with three windows per extremum, one of them can win
the in-sample comparison by chance. :func:`guard_anchored` keeps such a win
only where choosing among all the candidates does at least as well as
choosing among the centred ones on episodes that did not take part in the
choice (a stratified 2-fold split of the sampled episodes).
"""

from __future__ import annotations

import numpy as np

__all__ = ["EARLY_ANCHORS", "NEAR_EQUAL_F1", "MIN_SHARED_FRACTION", "completion_lead",
           "prefer_early", "early_choice", "guard_anchored", "two_folds"]

#: Where the early rule's candidate windows hold their extremum (fractions of
#: the length, :func:`skshapelet.learn._candidates.anchor_offsets`): centred
#: as in Alg. 4, a quarter before the end, and at the end, so that a shape
#: whose match completes soon after the extremum can be chosen.
EARLY_ANCHORS = (0.5, 0.75, 1.0)

#: Candidates whose weak detection F1 is at most this far below the chosen
#: one's are near-equal: the early choice may take any of them.
NEAR_EQUAL_F1 = 0.02

#: A candidate is compared with the chosen one only if it detects (near the
#: same place) at least this fraction of the chosen one's detections.
MIN_SHARED_FRACTION = 0.8


def completion_lead(ref, other, ref_length, other_length, ref_wait, other_wait):
    """How many samples sooner ``other`` completes the detections of ``ref``.

    Parameters
    ----------
    ref, other : tuple of (ndarray of int, ndarray, ndarray of int)
        Detections ``(episode, distance, window start)`` of two candidates
        (:func:`skshapelet.learn._refine.detections_of`).
    ref_length, other_length : int
        Their lengths.
    ref_wait, other_wait : int
        Windows each waits after a window before confirming it (the rule's
        look-ahead).

    Returns
    -------
    lead : float
        Median over the shared detections of (``ref``'s confirmation sample
        minus ``other``'s), positive when ``other`` is sooner; NaN without
        shared detections.
    shared : float
        Fraction of ``ref``'s detections that ``other`` shares: an ``other``
        detection in the same episode whose window overlaps ``ref``'s.

    Examples
    --------
    >>> import numpy as np
    >>> ref = (np.array([0, 1, 2]), np.zeros(3), np.array([10, 40, 70]))
    >>> other = (np.array([0, 1]), np.zeros(2), np.array([4, 30]))
    >>> lead, shared = completion_lead(ref, other, 20, 12, 2, 1)
    >>> float(lead), round(shared, 3)   # completes 15 and 19 samples sooner
    (17.0, 0.667)
    """
    r_ep, _, r_start = ref
    o_ep, _, o_start = other
    if not len(r_ep) or not len(o_ep):
        return float("nan"), 0.0
    r_end = np.asarray(r_start) + ref_length - 1 + ref_wait
    o_end = np.asarray(o_start) + other_length - 1 + other_wait
    # order the other's detections by (episode, start) to look up neighbours
    key_o = np.asarray(o_ep, dtype=np.int64) * (1 << 32) + np.asarray(o_start)
    order = np.argsort(key_o, kind="stable")
    key_o = key_o[order]
    key_r = np.asarray(r_ep, dtype=np.int64) * (1 << 32) + np.asarray(r_start)
    at = np.searchsorted(key_o, key_r)
    leads = np.full(len(r_ep), np.nan)
    best_gap = np.full(len(r_ep), np.inf)
    for k in (at - 1, at):
        ok = (k >= 0) & (k < len(key_o))
        kk = np.clip(k, 0, len(key_o) - 1)
        j = order[kk]
        same = ok & (np.asarray(o_ep)[j] == np.asarray(r_ep))
        # windows overlap: each starts before the other ends
        overlap = same & (np.asarray(o_start)[j] < np.asarray(r_start) + ref_length) \
            & (np.asarray(r_start) < np.asarray(o_start)[j] + other_length)
        gap = np.abs(np.asarray(o_start)[j] - np.asarray(r_start))
        better = overlap & (gap < best_gap)
        best_gap[better] = gap[better]
        leads[better] = (r_end - o_end[j])[better]
    found = np.isfinite(leads)
    if not found.any():
        return float("nan"), 0.0
    return float(np.median(leads[found])), float(found.mean())


def prefer_early(found, scores, choice, lengths, waits,
                 tolerance=NEAR_EQUAL_F1, min_shared=MIN_SHARED_FRACTION):
    """The near-equal candidate that completes earliest relative to ``choice``.

    Parameters
    ----------
    found : list of tuples
        Detections of every shortlisted candidate
        (:func:`skshapelet.learn._refine.detections_of`).
    scores : ndarray of shape (n_candidates,)
        Their weak detection F1.
    choice : int
        The candidate chosen by score.
    lengths, waits : sequence of int
        Every candidate's length and the rule's look-ahead for it.
    tolerance : float, default=NEAR_EQUAL_F1
    min_shared : float, default=MIN_SHARED_FRACTION

    Returns
    -------
    choice : int
        The candidate with the largest positive median lead over ``choice``
        (:func:`completion_lead`) among those within ``tolerance`` of its
        score that share at least ``min_shared`` of its detections; ties keep
        the earlier position; ``choice`` itself when none completes sooner.

    Examples
    --------
    >>> import numpy as np
    >>> a = (np.array([0, 1]), np.zeros(2), np.array([10, 40]))
    >>> b = (np.array([0, 1]), np.zeros(2), np.array([5, 35]))   # sooner
    >>> c = (np.array([0, 1]), np.zeros(2), np.array([2, 30]))   # worse F1
    >>> prefer_early([a, b, c], np.array([0.9, 0.89, 0.5]), 0, [20] * 3, [2] * 3)
    1
    """
    scores = np.asarray(scores, dtype=np.float64)
    best, best_lead = int(choice), 0.0
    for i in range(len(found)):
        if i == choice or scores[i] < scores[choice] - tolerance:
            continue
        lead, shared = completion_lead(found[choice], found[i], lengths[choice],
                                       lengths[i], waits[choice], waits[i])
        if shared >= min_shared and lead > best_lead:
            best, best_lead = i, lead
    return best


def _on_episodes(found, keep):
    """Detections restricted to the episodes where ``keep`` (bool per episode)."""
    out = []
    for ep, dist, start in found:
        m = keep[np.asarray(ep, dtype=np.intp)]
        out.append((ep[m], dist[m], start[m]))
    return out


def early_choice(found, positive, lengths, waits, known=None, among=None):
    """The early rule's choice: best weak detection F1, then :func:`prefer_early`.

    Parameters
    ----------
    found : list of tuples
        Detections of every shortlisted candidate.
    positive : ndarray of bool of shape (n_episodes,)
    lengths, waits : sequence of int
    known : ndarray of int of shape (n_episodes,), optional
        Known event counts (-1 where unknown).
    among : ndarray of bool of shape (n_candidates,), optional
        Only these candidates may be chosen (default: all).

    Returns
    -------
    choice : int
    scores : ndarray of shape (n_candidates,)
        Every candidate's weak detection F1 (the likely counts come from all
        of them, whatever ``among`` says).

    Examples
    --------
    >>> import numpy as np
    >>> a = (np.array([0, 1]), np.zeros(2), np.array([10, 40]))
    >>> b = (np.array([0, 2]), np.zeros(2), np.array([10, 40]))  # a false alarm
    >>> positive = np.array([True, True, False])
    >>> early_choice([b, a], positive, [20, 20], [2, 2])[0]
    1
    >>> early_choice([b, a], positive, [20, 20], [2, 2],
    ...              among=np.array([True, False]))[0]
    0
    """
    from ._refine import _likely, weak_detection_scores

    positive = np.asarray(positive, dtype=bool)
    n = positive.size
    counts = np.array([np.bincount(f[0], minlength=n) for f in found])
    f1 = weak_detection_scores(counts, positive, _likely(counts, positive, known))[0]
    allowed = np.ones(len(found), dtype=bool) if among is None else np.asarray(among)
    masked = np.where(allowed, f1, -np.inf)
    choice = int(np.argmax(masked))
    return prefer_early(found, masked, choice, lengths, waits), f1


def two_folds(positive):
    """A stratified split of the episodes in two halves (bool: in the second).

    Positive and negative episodes alternate between the halves in their
    order, so each half holds half of each (deterministic, no random state).

    Examples
    --------
    >>> import numpy as np
    >>> two_folds(np.array([True, True, False, True, False])).tolist()
    [False, True, False, False, True]
    """
    positive = np.asarray(positive, dtype=bool)
    second = np.zeros(positive.size, dtype=bool)
    for group in (np.flatnonzero(positive), np.flatnonzero(~positive)):
        second[group[1::2]] = True
    return second


def guard_anchored(found, positive, lengths, waits, centred, known=None):
    """Whether the end-anchored candidates may take part in the early choice.

    The choice of :func:`early_choice` among all candidates and among the
    centred ones only is made on one half of the episodes (:func:`two_folds`)
    and scored by weak detection F1 on the other, both ways round.

    Parameters
    ----------
    found : list of tuples
        Detections of every shortlisted candidate.
    positive : ndarray of bool of shape (n_episodes,)
    lengths, waits : sequence of int
    centred : ndarray of bool of shape (n_candidates,)
        Which candidates are centred on an extremum.
    known : ndarray of int of shape (n_episodes,), optional

    Returns
    -------
    keep : bool
        True unless choosing among all the candidates is worse held out (the
        summed F1 of the two halves is lower) than choosing among the centred
        ones; True also when there is nothing to compare (no centred or no
        anchored candidate, or fewer than two positive or negative episodes).
    margin : float
        The summed held-out F1 of the choice among all minus that among the
        centred ones (NaN when nothing was compared).

    Examples
    --------
    >>> import numpy as np
    >>> positive = np.arange(16) < 8       # 8 positive, 8 negative episodes
    >>> centre = (np.arange(2, 8), np.zeros(6), np.full(6, 30))   # misses 0, 1
    >>> # fires in every positive episode, and falsely in 9 and 11 (both in
    >>> # the second half): better on all episodes, worse on the second half
    >>> ends = np.r_[np.arange(8), 9, 11]
    >>> anchored = (ends, np.zeros(10), np.full(10, 4))
    >>> keep, margin = guard_anchored([centre, anchored], positive, [20, 20],
    ...                               [2, 2], np.array([True, False]))
    >>> keep
    False
    """
    centred = np.asarray(centred, dtype=bool)
    positive = np.asarray(positive, dtype=bool)
    if centred.all() or not centred.any() or min(
            positive.sum(), (~positive).sum()) < 2:
        return True, float("nan")
    second = two_folds(positive)
    margin = 0.0
    for held in (second, ~second):
        train = ~held
        on_train = _on_episodes(found, train)
        on_held = _on_episodes(found, held)
        idx_t, idx_h = np.flatnonzero(train), np.flatnonzero(held)
        remap_t = np.full(positive.size, -1, dtype=np.intp)
        remap_t[idx_t] = np.arange(idx_t.size)
        remap_h = np.full(positive.size, -1, dtype=np.intp)
        remap_h[idx_h] = np.arange(idx_h.size)
        on_train = [(remap_t[e], d, s) for e, d, s in on_train]
        on_held = [(remap_h[e], d, s) for e, d, s in on_held]
        k_t = None if known is None else np.asarray(known)[train]
        k_h = None if known is None else np.asarray(known)[held]
        pick_all = early_choice(on_train, positive[train], lengths, waits, k_t)[0]
        pick_centred = early_choice(on_train, positive[train], lengths, waits, k_t,
                                    among=centred)[0]
        f1_held = early_choice(on_held, positive[held], lengths, waits, k_h)[1]
        margin += float(f1_held[pick_all] - f1_held[pick_centred])
    return margin >= 0, margin
