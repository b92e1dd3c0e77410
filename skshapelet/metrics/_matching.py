"""Matching kernels of the event-aware metrics (thesis §4.1, Alg. 7).

Pure functions on numpy arrays, no scikit-learn imports. The public wrappers in
:mod:`skshapelet.metrics._classification` validate user input and flatten it into
the arrays used here:

- ``true_group``, ``pred_group``: an integer per event naming its (episode,
  label) group; only events of the same group can be matched, which evaluates the
  classes and the episodes separately;
- ``true_time``, ``pred_time``: the event times in seconds (finite floats).

Both kernels return the matched pairs as two index arrays into the true and the
predicted events. Nothing here loops over all pairs: events are sorted once by
(group, time) and the nearest neighbours are found with ``searchsorted``, so the
cost is ``O(n log n)`` in the number of events.

Time differences are *compared* exactly, free of floating-point rounding: every
difference is kept as the pair ``(s, e)`` of its rounded value ``s`` and rounding
error ``e`` (Knuth's error-free TwoSum), so that, e.g., a prediction that is
nearer by less than one ulp still counts as nearer, and ``|dt| < dt_max`` is
decided on the exact ``dt``.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

__all__ = ["match_greedy", "match_nearest_free", "match_optimal",
           "nearest_in_group"]

_EMPTY = np.zeros(0, dtype=np.intp)


def _abs_diff(a, b):
    """``|a - b|`` as ``(s, e)`` with ``s = fl(|a - b|)`` and ``|a - b| = s + e``.

    Knuth's TwoSum on ``a + (-b)``: exact for all finite float64 input that does
    not overflow. Works on numpy arrays and on Python floats.
    """
    s = a - b
    bb = s - a
    e = (a - (s - bb)) + (-b - bb)
    if isinstance(s, np.ndarray):
        neg = s < 0
        return np.where(neg, -s, s), np.where(neg, -e, e)
    return (-s, -e) if s < 0 else (s, e)


def _less(s1, e1, s2, e2):
    """Exact ``s1 + e1 < s2 + e2`` for TwoSum pairs."""
    return (s1 < s2) | ((s1 == s2) & (e1 < e2))


def _within(s, e, dt_max):
    """Exact ``s + e < dt_max``."""
    return (s < dt_max) | ((s == dt_max) & (e < 0))


def _sort_keys(
    groups: tuple[np.ndarray, ...], times: tuple[np.ndarray, ...]
) -> list[np.ndarray]:
    """Exact int64 keys that order events by (group, time).

    Times are replaced by their rank among all given times (equal times get the
    same rank), so the keys keep ties exactly; floating-point offsets would not.
    """
    all_groups = np.concatenate(groups)
    all_times = np.concatenate(times)
    _, time_rank = np.unique(all_times, return_inverse=True)
    n_ranks = int(time_rank.max()) + 1
    if all_groups.max() >= np.iinfo(np.int64).max // n_ranks:
        _, all_groups = np.unique(all_groups, return_inverse=True)
    keys = all_groups.astype(np.int64) * n_ranks + time_rank.reshape(-1)
    return np.split(keys, np.cumsum([len(g) for g in groups])[:-1])


def _first_of_runs(values: np.ndarray) -> np.ndarray:
    """For a sorted array, the position of the first element equal to each one."""
    new = np.ones(values.size, dtype=bool)
    new[1:] = values[1:] != values[:-1]
    return np.maximum.accumulate(np.where(new, np.arange(values.size), 0))


def _nearest(qkey, qgroup, qtime, rkey, rgroup, rtime):
    """:func:`nearest_in_group` on keys of :func:`_sort_keys` made together."""
    n_ref = len(rtime)
    order = np.argsort(rkey, kind="stable")
    rkey_sorted = rkey[order]
    rgroup_sorted = rgroup[order]
    rtime_sorted = rtime[order]

    right = np.searchsorted(rkey_sorted, qkey, side="left")
    left = right - 1
    left_c = np.maximum(left, 0)
    right_c = np.minimum(right, n_ref - 1)
    has_left = (left >= 0) & (rgroup_sorted[left_c] == qgroup)
    has_right = (right < n_ref) & (rgroup_sorted[right_c] == qgroup)
    s_left, e_left = _abs_diff(rtime_sorted[left_c], qtime)
    s_right, e_right = _abs_diff(rtime_sorted[right_c], qtime)
    s_left = np.where(has_left, s_left, np.inf)
    s_right = np.where(has_right, s_right, np.inf)
    e_left = np.where(has_left, e_left, 0.0)
    e_right = np.where(has_right, e_right, 0.0)
    take_left = ~_less(s_right, e_right, s_left, e_left)  # ties: the earlier
    # Of several reference events at the same time take the first one.
    nearest_sorted = _first_of_runs(rkey_sorted)[np.where(take_left, left_c,
                                                          right_c)]
    nearest = np.where(has_left | has_right, order[nearest_sorted], -1)
    distance = np.where(take_left, s_left, s_right)
    error = np.where(take_left, e_left, e_right)
    return nearest.astype(np.intp), distance, error


def nearest_in_group(
    query_group: np.ndarray,
    query_time: np.ndarray,
    ref_group: np.ndarray,
    ref_time: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Nearest reference event of the same group for every query event.

    Parameters
    ----------
    query_group, query_time : ndarray of shape (n_query,)
        Groups and times of the query events.
    ref_group, ref_time : ndarray of shape (n_ref,)
        Groups and times of the reference events.

    Returns
    -------
    nearest : ndarray of int of shape (n_query,)
        Index into the reference events of the nearest one of the same group
        (exactly nearest, see the module notes), ``-1`` when the group has no
        reference event. Of two equally near ones the earlier wins, and of
        several at the same time the first in the input order (numpy's
        ``argmin`` convention over a time-sorted list).
    distance : ndarray of float of shape (n_query,)
        ``|ref_time[nearest] - query_time|`` rounded to float64, ``inf`` where
        ``nearest`` is -1.
    error : ndarray of float of shape (n_query,)
        Its rounding error: the exact distance is ``distance + error``.

    Examples
    --------
    >>> import numpy as np
    >>> nearest_in_group(np.array([0, 0, 1]), np.array([1.0, 4.0, 1.0]),
    ...                  np.array([0, 0]), np.array([3.0, 0.0]))
    (array([ 1,  0, -1]), array([ 1.,  1., inf]), array([0., 0., 0.]))
    """
    n_query, n_ref = len(query_time), len(ref_time)
    if n_query == 0 or n_ref == 0:
        return (np.full(n_query, -1, dtype=np.intp), np.full(n_query, np.inf),
                np.zeros(n_query))
    qkey, rkey = _sort_keys((query_group, ref_group), (query_time, ref_time))
    return _nearest(qkey, query_group, query_time, rkey, ref_group, ref_time)


def match_greedy(
    true_group: np.ndarray,
    true_time: np.ndarray,
    pred_group: np.ndarray,
    pred_time: np.ndarray,
    dt_max: float,
) -> tuple[np.ndarray, np.ndarray]:
    """Match predictions to true events with thesis Alg. 7.

    For every true event in time order, its nearest prediction of the same group
    is a true positive if ``|dt| < dt_max`` and if it is strictly closer than the
    true event that prediction already accounts for, which then loses it. Each
    prediction accounts for at most one true event. A true event that lost its
    prediction does not look for another one.

    Parameters
    ----------
    true_group, true_time : ndarray of shape (n_true,)
        Groups (episode and label) and times of the true events.
    pred_group, pred_time : ndarray of shape (n_pred,)
        Groups and times of the predicted events.
    dt_max : float
        Strict upper bound on ``|pred_time - true_time|`` of a match.

    Returns
    -------
    true_index, pred_index : ndarray of int of shape (n_matches,)
        The matched pairs, ordered by group and true time.

    Notes
    -----
    Alg. 7 assigns every true event to its nearest prediction, so the true
    events competing for one prediction are known in advance, and the
    sequential "closer than the current owner" rule leaves the prediction with
    the first true event (in time order) of smallest distance below
    ``dt_max``. Within a group, later true events never have an earlier nearest
    prediction, so the competitors for one prediction are neighbours in time
    order: one sort and segmented minima give all owners at once.

    Examples
    --------
    >>> import numpy as np
    >>> match_greedy(np.zeros(2, int), np.array([0.0, 1.5]),
    ...              np.zeros(2, int), np.array([-1.5, 1.0]), dt_max=2.0)
    (array([1]), array([1]))
    """
    if len(true_time) == 0 or len(pred_time) == 0:
        return _EMPTY, _EMPTY
    tkey, pkey = _sort_keys((true_group, pred_group), (true_time, pred_time))
    nearest, distance, error = _nearest(tkey, true_group, true_time, pkey,
                                        pred_group, pred_time)
    cand = np.flatnonzero((nearest >= 0) & _within(distance, error, dt_max))
    if cand.size == 0:
        return _EMPTY, _EMPTY
    cand = cand[np.argsort(tkey[cand], kind="stable")]  # by group, then time
    owner_of = nearest[cand]
    dist, err = distance[cand], error[cand]
    starts = np.flatnonzero(np.r_[True, owner_of[1:] != owner_of[:-1]])
    run = np.repeat(np.arange(starts.size), np.diff(np.r_[starts, cand.size]))
    # exact minimum of each run, then its first position
    at_min = dist == np.minimum.reduceat(dist, starts)[run]
    min_err = np.minimum.reduceat(np.where(at_min, err, np.inf), starts)
    at_min &= err == min_err[run]
    first = np.minimum.reduceat(np.where(at_min, np.arange(cand.size), cand.size),
                                starts)
    return cand[first], owner_of[starts]


def match_nearest_free(
    true_group: np.ndarray,
    true_time: np.ndarray,
    pred_group: np.ndarray,
    pred_time: np.ndarray,
    dt_max: float,
) -> tuple[np.ndarray, np.ndarray]:
    """Match with the nearest-free greedy rule (beyond the thesis).

    Every true event, in time order within its group, takes the nearest
    prediction of its group that no earlier true event has taken, if
    ``|dt| < dt_max`` (ties: the earlier prediction). Unlike Alg. 7
    (:func:`match_greedy`), a true event whose nearest prediction is taken
    looks for the next free one, and nobody loses a prediction once taken.
    The fit-time choices score detections with it
    (:func:`skshapelet.detect._minima.timed_f1`).

    Parameters and returns as :func:`match_greedy`.

    Examples
    --------
    >>> import numpy as np
    >>> args = (np.zeros(2, int), np.array([0.0, 0.5]),
    ...         np.zeros(2, int), np.array([-1.0, 0.4]))
    >>> match_nearest_free(*args, dt_max=2.0)
    (array([0, 1]), array([1, 0]))
    >>> match_greedy(*args, dt_max=2.0)  # Alg. 7: 0.5 takes 0.4 from 0.0
    (array([1]), array([1]))
    """
    if len(true_time) == 0 or len(pred_time) == 0:
        return _EMPTY, _EMPTY
    tkey, pkey = _sort_keys((true_group, pred_group), (true_time, pred_time))
    by_pred = np.argsort(pkey, kind="stable")
    # every (true, prediction) pair of a group, nearest first for each true event
    sorted_group = pred_group[by_pred]
    lo = np.searchsorted(sorted_group, true_group, side="left")
    count = np.searchsorted(sorted_group, true_group, side="right") - lo
    ti = np.repeat(np.arange(len(true_time)), count)
    pos = np.arange(ti.size) - np.repeat(np.cumsum(count) - count, count) + \
        np.repeat(lo, count)
    s, e = _abs_diff(pred_time[by_pred[pos]], true_time[ti])
    ok = _within(s, e, dt_max)
    ti, pos, s, e = ti[ok], pos[ok], s[ok], e[ok]
    true_rank = np.empty(len(true_time), dtype=np.intp)
    true_rank[np.argsort(tkey, kind="stable")] = np.arange(len(true_time))
    order = np.lexsort((pos, e, s, true_rank[ti]))  # ties: the earlier prediction
    free = np.ones(by_pred.size, dtype=bool)
    done = np.zeros(len(true_time), dtype=bool)
    true_index, pred_index = [], []
    for i, j in zip(ti[order].tolist(), pos[order].tolist()):
        if not done[i] and free[j]:
            done[i], free[j] = True, False
            true_index.append(i)
            pred_index.append(by_pred[j])
    return (np.asarray(true_index, dtype=np.intp),
            np.asarray(pred_index, dtype=np.intp))


def _dp_one(
    true_time: np.ndarray, pred_time: np.ndarray, dt_max: float
) -> list[tuple[int, int]]:
    """Optimal order-preserving matching of one component (dynamic program).

    ``true_time`` and ``pred_time`` are sorted. Returns (true, pred) position
    pairs maximising the number of pairs with ``|dt| < dt_max``, then minimising
    their total ``|dt|``. In one dimension an optimal matching never crosses:
    uncrossing two pairs never increases the total ``|dt|`` and keeps both pairs
    within ``dt_max``. :func:`_dp_batch` is the same program, vectorised.
    """
    n_true, n_pred = len(true_time), len(pred_time)
    # best[i][j] = (n_pairs, -total_abs_dt) on true[:i] and pred[:j]
    best = [[(0, 0.0)] * (n_pred + 1) for _ in range(n_true + 1)]
    move = [[0] * (n_pred + 1) for _ in range(n_true + 1)]
    for i in range(1, n_true + 1):
        row, prev = best[i], best[i - 1]
        t = float(true_time[i - 1])
        for j in range(1, n_pred + 1):
            value, how = prev[j], 1  # true i-1 unmatched
            if row[j - 1] > value:
                value, how = row[j - 1], 2  # pred j-1 unmatched
            d, err = _abs_diff(float(pred_time[j - 1]), t)
            if d < dt_max or (d == dt_max and err < 0):
                pair = (prev[j - 1][0] + 1, prev[j - 1][1] - d)
                if pair > value:
                    value, how = pair, 3
            row[j] = value
            move[i][j] = how
    pairs = []
    i, j = n_true, n_pred
    while i > 0 and j > 0:
        how = move[i][j]
        if how == 3:
            pairs.append((i - 1, j - 1))
            i, j = i - 1, j - 1
        elif how == 1:
            i -= 1
        else:
            j -= 1
    return pairs[::-1]


def _dp_batch(
    true_time: np.ndarray, pred_time: np.ndarray, dt_max: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`_dp_one` on many components of the same shape at once.

    ``true_time`` is ``(n, a)`` and ``pred_time`` ``(n, b)``, rows sorted.
    Returns ``(row, true_position, pred_position)`` of all matched pairs.
    """
    n, n_true = true_time.shape
    n_pred = pred_time.shape[1]
    dist, err = _abs_diff(pred_time[:, None, :], true_time[:, :, None])
    valid = _within(dist, err, dt_max).transpose(1, 2, 0)
    dist = dist.transpose(1, 2, 0)
    count = np.zeros((n_true + 1, n_pred + 1, n), dtype=np.int64)
    cost = np.zeros((n_true + 1, n_pred + 1, n))
    move = np.zeros((n_true + 1, n_pred + 1, n), dtype=np.int8)
    for i in range(1, n_true + 1):
        for j in range(1, n_pred + 1):
            c, w = count[i - 1, j], cost[i - 1, j]
            how = np.ones(n, dtype=np.int8)
            c2, w2 = count[i, j - 1], cost[i, j - 1]
            better = (c2 > c) | ((c2 == c) & (w2 < w))
            c, w = np.where(better, c2, c), np.where(better, w2, w)
            how[better] = 2
            c3 = count[i - 1, j - 1] + 1
            w3 = cost[i - 1, j - 1] + dist[i - 1, j - 1]
            better = valid[i - 1, j - 1] & ((c3 > c) | ((c3 == c) & (w3 < w)))
            count[i, j] = np.where(better, c3, c)
            cost[i, j] = np.where(better, w3, w)
            how[better] = 3
            move[i, j] = how
    rows = np.arange(n)
    i = np.full(n, n_true)
    j = np.full(n, n_pred)
    out_row, out_i, out_j = [], [], []
    while True:
        active = (i > 0) & (j > 0)
        if not active.any():
            break
        how = np.where(active, move[i, j, rows], 0)
        pair = how == 3
        out_row.append(rows[pair])
        out_i.append(i[pair] - 1)
        out_j.append(j[pair] - 1)
        i = i - ((how == 3) | (how == 1))
        j = j - ((how == 3) | (how == 2))
    return np.concatenate(out_row), np.concatenate(out_i), np.concatenate(out_j)


#: Components of one shape solved with the vectorised DP from this many on.
_BATCH_MIN = 16
#: Components with more (true x predicted) pairs than this are solved as a
#: sparse assignment problem (:func:`_assignment_one`) instead of the
#: quadratic dynamic program.
_DP_MAX_CELLS = 4096


def _assignment_one(
    true_time: np.ndarray, pred_time: np.ndarray, dt_max: float
) -> list[tuple[int, int]]:
    """:func:`_dp_one` for a large component, as a sparse assignment problem.

    Only the pairs closer than ``dt_max`` (decided exactly) are edges, so the
    graph of a long dense run is a band. Every true event ``i`` also gets a
    private "unmatched" node, every prediction ``j`` one too, and the two
    private nodes of a valid pair are joined, so a full matching always
    exists and each matching of the events extends to one. A matched pair
    costs ``|dt| + 1``, every other edge ``B + 1`` with ``B`` above any total
    ``|dt|``: the minimum-cost full matching
    (:func:`scipy.sparse.csgraph.min_weight_full_bipartite_matching`) has the
    most pairs, then the least total ``|dt|`` -- the dynamic program's optimum
    (the same number of pairs; a tie in total ``|dt|`` may pick other pairs).
    """
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import min_weight_full_bipartite_matching

    n_true, n_pred = len(true_time), len(pred_time)
    margin = 2.0 * dt_max  # candidates by float, then the exact test
    lo = np.searchsorted(pred_time, true_time - margin, side="left")
    hi = np.searchsorted(pred_time, true_time + margin, side="right")
    ti = np.repeat(np.arange(n_true), hi - lo)
    pj = (np.arange(ti.size) - np.repeat(np.cumsum(hi - lo) - (hi - lo), hi - lo)
          + np.repeat(lo, hi - lo))
    dist, err = _abs_diff(pred_time[pj], true_time[ti])
    ok = _within(dist, err, dt_max)
    ti, pj, dist = ti[ok], pj[ok], dist[ok]
    if not ti.size:
        return []
    big = float(min(n_true, n_pred)) * float(dt_max) + 1.0
    n_edges = ti.size
    rows = np.concatenate([ti, np.arange(n_true), n_true + np.arange(n_pred),
                           n_true + pj])
    cols = np.concatenate([pj, n_pred + np.arange(n_true), np.arange(n_pred),
                           n_pred + ti])
    weights = np.concatenate([dist + 1.0, np.full(n_true + n_pred + n_edges,
                                                  big + 1.0)])
    graph = csr_matrix((weights, (rows, cols)),
                       shape=(n_true + n_pred, n_pred + n_true))
    row_of, col_of = min_weight_full_bipartite_matching(graph)
    real = (row_of < n_true) & (col_of < n_pred)
    return sorted(zip(row_of[real].tolist(), col_of[real].tolist()))


def _ranks_in_runs(sorted_ids: np.ndarray) -> np.ndarray:
    """Position of every element within its run of equal (sorted) ids."""
    return np.arange(sorted_ids.size) - _first_of_runs(sorted_ids)


def match_optimal(
    true_group: np.ndarray,
    true_time: np.ndarray,
    pred_group: np.ndarray,
    pred_time: np.ndarray,
    dt_max: float,
) -> tuple[np.ndarray, np.ndarray]:
    """One-to-one matching with the most true positives, then the least total |dt|.

    Parameters
    ----------
    true_group, true_time : ndarray of shape (n_true,)
        Groups (episode and label) and times of the true events.
    pred_group, pred_time : ndarray of shape (n_pred,)
        Groups and times of the predicted events.
    dt_max : float
        Strict upper bound on ``|pred_time - true_time|`` of a match.

    Returns
    -------
    true_index, pred_index : ndarray of int of shape (n_matches,)
        The matched pairs, sorted by ``true_index``.

    Notes
    -----
    Sorted by (group, time), the events split into components wherever the
    group changes or two neighbours are ``dt_max`` or more apart: no match can
    cross such a gap. A component with one true event (or one prediction) is
    solved by its nearest prediction (or nearest true event), for all such
    components at once. Components with several of both are solved exactly by
    a dynamic program over their order-preserving matchings, vectorised over
    the components of equal size; a component with more than
    ``_DP_MAX_CELLS`` pairs (a long dense run) as a sparse assignment problem,
    whose cost grows with its valid pairs rather than with all pairs. Among
    equally good matchings one is returned deterministically.

    Examples
    --------
    >>> import numpy as np
    >>> match_optimal(np.zeros(2, int), np.array([0.0, 1.5]),
    ...               np.zeros(2, int), np.array([-1.5, 1.0]), dt_max=2.0)
    (array([0, 1]), array([0, 1]))
    """
    n_true, n_pred = len(true_time), len(pred_time)
    if n_true == 0 or n_pred == 0:
        return _EMPTY, _EMPTY
    true, pred = (true_group, true_time), (pred_group, pred_time)
    keys = _sort_keys((true_group, pred_group), (true_time, pred_time))
    comps = _Components.of(true, pred, keys, dt_max)
    parts = [(_EMPTY, _EMPTY)]
    # Components with one true event: its nearest prediction, if close enough.
    single = np.flatnonzero(((comps.true_count == 1) & (comps.pred_count >= 1))
                            [comps.of_true])
    parts.append(_nearest_within(single, keys[0], true, keys[1], pred, dt_max))
    # Components with one prediction and several true events: likewise.
    single = np.flatnonzero(((comps.pred_count == 1) & (comps.true_count >= 2))
                            [comps.of_pred])
    parts.append(_nearest_within(single, keys[1], pred, keys[0], true,
                                 dt_max)[::-1])
    # The rest, several of both: a dynamic program per shape (a, b).
    parts += _match_several(comps, true_time, pred_time, dt_max)
    true_index = np.concatenate([p[0] for p in parts]).astype(np.intp)
    pred_index = np.concatenate([p[1] for p in parts]).astype(np.intp)
    by_true = np.argsort(true_index, kind="stable")
    return true_index[by_true], pred_index[by_true]


class _Components(NamedTuple):
    """The connected components of the true and predicted events.

    Sorted by (group, time), the events (true ones first, then predictions)
    are ``order``; ``sorted_comp`` is the component of each sorted event,
    ``of_true`` / ``of_pred`` the component of each true / predicted event,
    and ``true_count`` / ``pred_count`` the events of each component.
    """

    order: np.ndarray
    sorted_comp: np.ndarray
    of_true: np.ndarray
    of_pred: np.ndarray
    true_count: np.ndarray
    pred_count: np.ndarray

    @classmethod
    def of(cls, true, pred, keys, dt_max):
        """Split where the group changes or neighbours are ``dt_max`` apart."""
        (true_group, true_time), (pred_group, pred_time) = true, pred
        n_true = len(true_time)
        tkey, pkey = keys
        order = np.argsort(np.concatenate([tkey, pkey]), kind="stable")
        g = np.concatenate([true_group, pred_group])[order]
        t = np.concatenate([true_time, pred_time])[order]
        gap, gap_error = _abs_diff(t[1:], t[:-1])
        starts = np.ones(order.size, dtype=bool)
        starts[1:] = (g[1:] != g[:-1]) | ~_within(gap, gap_error, dt_max)
        sorted_comp = np.cumsum(starts) - 1
        n_components = int(sorted_comp[-1]) + 1
        component = np.empty(order.size, dtype=np.intp)
        component[order] = sorted_comp
        of_true, of_pred = component[:n_true], component[n_true:]
        return cls(order, sorted_comp, of_true, of_pred,
                   np.bincount(of_true, minlength=n_components),
                   np.bincount(of_pred, minlength=n_components))


def _nearest_within(single, qkey, query, rkey, ref, dt_max):
    """The events ``single`` of ``query`` matched to their nearest ``ref`` events.

    Returns the pairs ``(query_index, ref_index)`` closer than ``dt_max``.
    """
    if not single.size:
        return _EMPTY, _EMPTY
    (qgroup, qtime), (rgroup, rtime) = query, ref
    nearest, dist, err = _nearest(qkey[single], qgroup[single], qtime[single],
                                  rkey, rgroup, rtime)
    ok = _within(dist, err, dt_max)
    return single[ok], nearest[ok]


def _match_several(comps, true_time, pred_time, dt_max):
    """The dynamic program on the components with several events of both kinds.

    Components of the same shape (a true, b predicted events) are solved
    together: by :func:`_dp_batch` when there are at least ``_BATCH_MIN`` of
    them, one by one by :func:`_dp_one` otherwise. Returns a list of
    ``(true_index, pred_index)`` parts.
    """
    true_count, pred_count, sorted_comp = (comps.true_count, comps.pred_count,
                                           comps.sorted_comp)
    several = (true_count >= 2) & (pred_count >= 2)
    if not several.any():
        return []
    n_true = len(true_time)
    members = several[sorted_comp]
    comp, index = sorted_comp[members], comps.order[members]
    is_true = index < n_true
    t_comp, t_index = comp[is_true], index[is_true]
    p_comp, p_index = comp[~is_true], index[~is_true] - n_true
    t_rank, p_rank = _ranks_in_runs(t_comp), _ranks_in_runs(p_comp)
    shape = true_count * (int(pred_count.max()) + 1) + pred_count
    row_of = np.full(len(true_count), -1, dtype=np.intp)
    parts = []
    for value in np.unique(shape[several]):
        same = np.flatnonzero(several & (shape == value))
        n_a, n_b = int(true_count[same[0]]), int(pred_count[same[0]])
        row_of[same] = np.arange(same.size)
        tm, pm = shape[t_comp] == value, shape[p_comp] == value
        ti = np.empty((same.size, n_a), dtype=np.intp)
        ti[row_of[t_comp[tm]], t_rank[tm]] = t_index[tm]
        pi = np.empty((same.size, n_b), dtype=np.intp)
        pi[row_of[p_comp[pm]], p_rank[pm]] = p_index[pm]
        if n_a * n_b > _DP_MAX_CELLS:
            solve = _assignment_one
        elif same.size >= _BATCH_MIN:
            row, i, j = _dp_batch(true_time[ti], pred_time[pi], dt_max)
            parts.append((ti[row, i], pi[row, j]))
            continue
        else:
            solve = _dp_one
        for r in range(same.size):
            pairs = solve(true_time[ti[r]], pred_time[pi[r]], dt_max)
            if pairs:
                i, j = np.array(pairs, dtype=np.intp).T
                parts.append((ti[r, i], pi[r, j]))
    return parts
