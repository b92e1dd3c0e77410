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
:func:`early_choice`, the fit's hook, narrows that tolerance for every
candidate to the jackknife standard error of its F1 difference with the
chosen one (:func:`f1_difference_se`), so the preference never gives up
more detection F1 than the sample of episodes could explain.
"""

from __future__ import annotations

import numpy as np

from ..detect._minima import minima_order
from ._refine import _likely

__all__ = ["EARLY_ANCHORS", "NEAR_EQUAL_F1", "MIN_SHARED_FRACTION", "completion_lead",
           "f1_difference_se", "prefer_early", "early_choice"]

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


def f1_difference_se(counts, positive, likely, a, b):
    """Jackknife standard error of weak detection F1 of ``a`` minus ``b``.

    The weak detection F1 (:func:`skshapelet.learn._refine.weak_detection_scores`)
    sums hits, false alarms and misses over the sampled episodes; both
    candidates are scored on the same episodes, so the difference of their
    F1 is paired. Leaving out one episode at a time (the likely counts held
    fixed) gives its delete-one jackknife standard error: how much of the
    difference the sample of episodes alone could make.

    Parameters
    ----------
    counts : ndarray of int of shape (n_candidates, n_episodes)
        Detections of every candidate in every sampled episode.
    positive : ndarray of bool of shape (n_episodes,)
    likely : ndarray of int of shape (n_positive,)
        The likely (or known) number of events of every positive episode.
    a, b : int
        Rows of the two candidates.

    Returns
    -------
    float
        Zero when the two detect alike in every episode.

    Examples
    --------
    >>> import numpy as np
    >>> positive = np.array([True] * 4 + [False] * 4)
    >>> counts = np.array([[1, 1, 1, 1, 0, 0, 0, 0],
    ...                    [1, 1, 1, 1, 0, 0, 0, 0],
    ...                    [1, 1, 1, 0, 1, 0, 0, 0]])
    >>> likely = np.ones(4, dtype=int)
    >>> f1_difference_se(counts, positive, likely, 0, 1)
    0.0
    >>> round(f1_difference_se(counts, positive, likely, 0, 2), 3)
    0.195
    """
    counts = np.asarray(counts, dtype=np.int64)
    positive = np.asarray(positive, dtype=bool)
    n = counts.shape[1]
    if n < 2:
        return 0.0

    def parts(row):
        h = np.zeros(n)
        f = counts[row].astype(np.float64)   # negatives: every detection is false
        m = np.zeros(n)
        pos = counts[row, positive]
        h[positive] = np.minimum(pos, likely)
        f[positive] = np.maximum(pos - likely, 0)
        m[positive] = likely - h[positive]
        return h, f, m

    def f1_without(h, f, m):
        hits, false, missed = h.sum() - h, f.sum() - f, m.sum() - m
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(hits > 0, 2 * hits / (2 * hits + false + missed), 0.0)

    d = f1_without(*parts(a)) - f1_without(*parts(b))
    return float(np.sqrt((n - 1) / n * np.sum((d - d.mean()) ** 2)))


def prefer_early(found, scores, choice, lengths, waits,
                 tolerance=NEAR_EQUAL_F1, min_shared=MIN_SHARED_FRACTION,
                 deficit_se=None):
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
    deficit_se : sequence of float, optional
        Every candidate's standard error of its F1 difference with
        ``choice`` (:func:`f1_difference_se`). When given, a candidate may
        lose at most ``min(tolerance, deficit_se[i])`` of F1: no more than
        the sample of episodes could explain.

    Returns
    -------
    choice : int
        The candidate with the largest positive median lead over ``choice``
        (:func:`completion_lead`) among those within the tolerance of its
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
    >>> prefer_early([a, b, c], np.array([0.9, 0.89, 0.5]), 0, [20] * 3, [2] * 3,
    ...              deficit_se=[0.0, 0.005, 0.1])   # b's loss is not noise
    0
    """
    scores = np.asarray(scores, dtype=np.float64)
    allowed = np.full(len(found), float(tolerance))
    if deficit_se is not None:
        allowed = np.minimum(allowed, np.asarray(deficit_se, dtype=np.float64))
    best, best_lead = int(choice), 0.0
    for i in range(len(found)):
        if i == choice or scores[i] < scores[choice] - allowed[i]:
            continue
        lead, shared = completion_lead(found[choice], found[i], lengths[choice],
                                       lengths[i], waits[choice], waits[i])
        if shared >= min_shared and lead > best_lead:
            best, best_lead = i, lead
    return best


def early_choice(found, scores, choice, lengths, positive, n_episodes, known=None):
    """The fit's choice under the early rule: :func:`prefer_early` with errors.

    Parameters
    ----------
    found : list of tuples
        Detections of the shortlisted candidates under the early rule, on the
        sampled episodes (:func:`skshapelet.learn._refine.detections_of`).
    scores : ndarray of shape (n_candidates,)
        Their weak detection F1.
    choice : int
        The candidate of the best score.
    lengths : sequence of int
        The candidates' lengths.
    positive : ndarray of bool of shape (n_episodes,)
        Sampled episodes that hold the label.
    n_episodes : int
    known : ndarray of int of shape (n_episodes,), optional
        Known numbers of events (given times), -1 elsewhere.

    Returns
    -------
    int
        The chosen candidate: the soonest to complete among those whose F1
        deficit is within both :data:`NEAR_EQUAL_F1` and its standard error
        (:func:`f1_difference_se`).

    Examples
    --------
    >>> import numpy as np
    >>> positive = np.array([True] * 64 + [False] * 64)
    >>> ep = np.arange(64)
    >>> late = (ep, np.zeros(64), np.full(64, 20))
    >>> soon = (ep[1:], np.zeros(63), np.full(63, 14))   # 6 sooner, misses one
    >>> early_choice([late, soon], np.array([1.0, 126 / 127]), 0, [12, 12],
    ...              positive, 128)                    # within its error
    1
    >>> soon = (ep[2:], np.zeros(62), np.full(62, 14))   # misses two
    >>> early_choice([late, soon], np.array([1.0, 124 / 126]), 0, [12, 12],
    ...              positive, 128)        # within 0.02, beyond its error
    0
    """
    positive = np.asarray(positive, dtype=bool)
    counts = np.array([np.bincount(f[0], minlength=n_episodes) for f in found])
    likely = _likely(counts, positive, known)
    se = [f1_difference_se(counts, positive, likely, choice, i)
          for i in range(len(found))]
    return prefer_early(found, scores, choice, lengths,
                        [minima_order(n, "early") for n in lengths],
                        deficit_se=se)
