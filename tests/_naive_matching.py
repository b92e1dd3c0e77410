"""Loop-based reference implementations of the event matching (thesis §4.1).

Written for obviousness, not speed: the fast kernels of
``skshapelet.metrics._matching`` are asserted against these on many random cases.
Distances are compared exactly (``fractions.Fraction``), like the kernels do;
reported ``dt`` values are the float differences. Every function takes
per-episode lists of ``(label, time, ...)`` tuples and returns
``{label: {"tp": int, "fp": int, "fn": int, "dt": [pred - true, ...]}}`` over
the sorted union of all labels, ``dt`` ordered by episode and true time.
"""

import functools
import itertools
import math
from fractions import Fraction

import numpy as np
from scipy.optimize import linear_sum_assignment


def _labels(y_true, y_pred):
    return sorted({e[0] for ep in itertools.chain(y_true, y_pred) for e in ep})


def _times(episode, label):
    return sorted(float(e[1]) for e in episode if e[0] == label)


def _run(y_true, y_pred, dt_max, match_one):
    out = {}
    for label in _labels(y_true, y_pred):
        tp = fp = fn = 0
        dts = []
        for true_ep, pred_ep in zip(y_true, y_pred, strict=True):
            r = _times(true_ep, label)
            p = _times(pred_ep, label)
            pairs = sorted(match_one(r, p, dt_max))  # (true pos, pred pos)
            tp += len(pairs)
            fp += len(p) - len(pairs)
            fn += len(r) - len(pairs)
            dts += [p[j] - r[i] for i, j in pairs]
        out[label] = {"tp": tp, "fp": fp, "fn": fn, "dt": dts}
    return out


def _exact_distances(r, p):
    """``D[i][j] = |p[j] - r[i]|`` as exact fractions."""
    fr = [Fraction(x) for x in r]
    fp = [Fraction(x) for x in p]
    return [[abs(b - a) for b in fp] for a in fr]


def greedy_one(r, p, dt_max):
    """Alg. 7 on the sorted true times r and predicted times p of one label."""
    dist = _exact_distances(r, p)
    limit = Fraction(dt_max)
    tps = {}  # prediction position -> true position it accounts for
    for i in range(len(r)):
        if not p:
            break
        best = 0
        for j in range(1, len(p)):
            if dist[i][j] < dist[i][best]:  # the first minimum wins
                best = j
        d = dist[i][best]
        owner = dist[tps[best]][best] if best in tps else math.inf
        if d < limit and d < owner:
            tps[best] = i
    return [(i, j) for j, i in tps.items()]


def nearest_free_one(r, p, dt_max):
    """Every true time in order takes its nearest free prediction (ties: the first)."""
    dist = _exact_distances(r, p)
    limit = Fraction(dt_max)
    used, pairs = set(), []
    for i in range(len(r)):
        free = [j for j in range(len(p)) if j not in used and dist[i][j] < limit]
        if free:
            j = min(free, key=lambda j: dist[i][j])  # min keeps the first of ties
            used.add(j)
            pairs.append((i, j))
    return pairs


def optimal_one(r, p, dt_max):
    """Exhaustive search over all one-to-one matchings: most pairs, then least |dt|.

    Memoised on (true position, set of used predictions), so it visits every
    matching implicitly but each state once.
    """
    dist = _exact_distances(r, p)
    limit = Fraction(dt_max)

    @functools.cache
    def search(i, used):
        if i == len(r):
            return 0, Fraction(0), ()
        best = search(i + 1, used)  # true i unmatched
        for j in range(len(p)):
            d = dist[i][j]
            if not used >> j & 1 and d < limit:
                n, cost, pairs = search(i + 1, used | 1 << j)
                if (n + 1, -(cost + d)) > (best[0], -best[1]):
                    best = (n + 1, cost + d, ((i, j),) + pairs)
        return best

    return list(search(0, 0)[2])


def lsa_one(r, p, dt_max):
    """The optimal matching via scipy's linear_sum_assignment (larger cases)."""
    if not r or not p:
        return []
    d = np.abs(np.subtract.outer(np.asarray(r), np.asarray(p)))
    valid = d < dt_max
    big = (min(len(r), len(p)) + 1) * dt_max + 1.0
    cost = np.where(valid, d - big, 0.0)
    rows, cols = linear_sum_assignment(cost)
    return [(i, j) for i, j in zip(rows, cols, strict=True) if valid[i, j]]


def naive_greedy(y_true, y_pred, dt_max):
    return _run(y_true, y_pred, dt_max, greedy_one)


def naive_optimal(y_true, y_pred, dt_max):
    return _run(y_true, y_pred, dt_max, optimal_one)


def lsa_optimal(y_true, y_pred, dt_max):
    return _run(y_true, y_pred, dt_max, lsa_one)
