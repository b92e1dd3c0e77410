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
"""

from __future__ import annotations

import numpy as np

__all__ = ["EARLY_ANCHORS", "NEAR_EQUAL_F1", "MIN_SHARED_FRACTION", "completion_lead",
           "prefer_early"]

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
