"""Separation thresholds and split quality (thesis §3.4.3, Alg. 2-3, Def. 17-18).

Every function takes best match distances ``d`` of training episodes to one
shapelet candidate (or a matrix of them, one row per candidate) and the binary
labels ``y`` of the weak split D_binary (True: the episode has the label). The
split at ``delta`` puts ``d < delta`` on the "has the event" side, as detection
does (an event needs a distance strictly below delta).

Information gains are rounded to 12 decimals so that splits whose gains are
equal in exact arithmetic compare equal (the tie-breaks of Alg. 1 and 2 then do
not depend on floating-point noise).
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import brentq

__all__ = [
    "binary_entropy",
    "information_gain",
    "separation_quality",
    "sorted_splits",
    "kde_threshold",
    "scott_bandwidth",
    "gain_table",
    "split_gains",
    "separation_quality_many",
    "label_scores",
    "scoring_method",
    "threshold_of",
    "KDE_DEGENERATE_STD",
    "KDE_GRID_SIZE",
]

#: Standard deviation of the narrow Gaussian that replaces the KDE of a class
#: whose distances are all equal (thesis §3.4.3.2, e.g. all exactly 1).
KDE_DEGENERATE_STD = 1e-3

#: Grid points on which the class densities are compared before root refinement.
KDE_GRID_SIZE = 256

_IG_DECIMALS = 12


def binary_entropy(n_pos, n):
    """Entropy of a two-class set with ``n_pos`` of ``n`` positives (Eq. 3.9).

    Parameters
    ----------
    n_pos, n : array-like of int

    Returns
    -------
    entropy : ndarray
        0 for empty or pure sets.

    Examples
    --------
    >>> float(binary_entropy(7, 14)), float(binary_entropy(0, 5))
    (1.0, 0.0)
    """
    n_pos = np.asarray(n_pos, dtype=np.float64)
    n = np.asarray(n, dtype=np.float64)
    with np.errstate(divide="ignore", invalid="ignore"):
        p = np.where(n > 0, n_pos / np.where(n > 0, n, 1.0), 0.0)
        q = 1.0 - p
        h = -(np.where(p > 0, p * np.log2(np.where(p > 0, p, 1.0)), 0.0)
              + np.where(q > 0, q * np.log2(np.where(q > 0, q, 1.0)), 0.0))
    return h


def _gain(n_left_pos, n_left, n_pos, n):
    """Information gain of a split from its counts (Eq. 3.10)."""
    n_right = n - n_left
    n_right_pos = n_pos - n_left_pos
    ig = binary_entropy(n_pos, n) - (
        n_left / n * binary_entropy(n_left_pos, n_left)
        + n_right / n * binary_entropy(n_right_pos, n_right)
    )
    return np.round(ig, _IG_DECIMALS) + 0.0


def information_gain(d, y, delta):
    """Information gain of splitting ``d`` at ``delta`` (Def. 18).

    Parameters
    ----------
    d : ndarray of shape (n,) or (n_candidates, n)
    y : ndarray of bool of shape (n,)
    delta : float or ndarray of shape (n_candidates,)

    Returns
    -------
    ig : float or ndarray of shape (n_candidates,)

    Examples
    --------
    >>> import numpy as np
    >>> d = np.array([0.1, 0.2, 0.8, 0.9])
    >>> float(information_gain(d, np.array([1, 1, 0, 0], bool), 0.5))
    1.0
    """
    d = np.asarray(d, dtype=np.float64)
    y = np.asarray(y, dtype=bool)
    delta = np.asarray(delta, dtype=np.float64)
    left = d < delta[..., None] if d.ndim == 2 else d < delta
    n = y.size
    out = _gain((left & y).sum(axis=-1), left.sum(axis=-1), y.sum(), n)
    return float(out) if out.ndim == 0 else out


def separation_quality(d, y):
    """Secondary measure of Alg. 2: ``mu(D0) - sigma(D0) - (mu(D1) + sigma(D1))``.

    Parameters
    ----------
    d : ndarray of shape (n,) or (n_candidates, n)
    y : ndarray of bool of shape (n,)

    Returns
    -------
    q : float or ndarray of shape (n_candidates,)
        Large when the class without the label lies far above the class with it.
    """
    d = np.asarray(d, dtype=np.float64)
    y = np.asarray(y, dtype=bool)
    d1 = d[..., y]
    d0 = d[..., ~y]
    q = d0.mean(axis=-1) - d0.std(axis=-1) - (d1.mean(axis=-1) + d1.std(axis=-1))
    return float(q) if np.ndim(q) == 0 else q


def sorted_splits(d):
    """The label-independent part of Alg. 2 for many candidates.

    Parameters
    ----------
    d : ndarray of shape (n_candidates, n)

    Returns
    -------
    splits : tuple of ndarray
        ``order`` (argsort of each row; the order within a run of equal
        distances is unspecified), ``mids`` (midpoints of consecutive sorted
        distances, the thresholds Alg. 2 tests) and ``n_left`` (how many
        distances lie strictly below each midpoint). Every ``n_left`` ends a
        run of equal distances, so the first ``n_left`` entries of ``order``
        are the same set whatever the order within runs.
    """
    d = np.atleast_2d(np.asarray(d, dtype=np.float64))
    k, n = d.shape
    order = np.argsort(d, axis=1)
    ds = np.take_along_axis(d, order, axis=1)
    mids = (ds[:, :-1] + ds[:, 1:]) / 2.0
    # strictly below each midpoint: i + 1, unless the midpoint equals ds[i]
    # (equal neighbours, or neighbours one rounding apart), then everything
    # before the run of ds[i]; the runs are searched in the rows that need them
    below = ds[:, :-1] < mids
    n_left = np.broadcast_to(np.arange(1, n, dtype=np.intp), (k, n - 1)).copy()
    rows = np.flatnonzero(~below.all(axis=1))
    if rows.size:
        sub = ds[rows]
        idx = np.arange(n, dtype=np.intp)
        new_run = np.ones((rows.size, n), dtype=bool)
        new_run[:, 1:] = sub[:, 1:] != sub[:, :-1]
        # the running maximum along the contiguous axis of the transpose
        run_start = np.maximum.accumulate(
            np.where(new_run, idx, 0).T, axis=0).T
        n_left[rows] = np.where(below[rows], idx[:-1] + 1, run_start[:, :-1])
    return order, mids, n_left


#: Largest gain table (entries) that :func:`gain_table` builds; above it the
#: gains are computed from the counts when needed (same values). The table has
#: ``(n_pos + 1) * (n + 1)`` entries, which grows with the square of the data.
GAIN_TABLE_MAX = 2**22


def gain_table(n_pos, n):
    """Information gain of every split of ``n`` items with ``n_pos`` positives.

    ``table[a, b]`` is the (rounded) gain of a split whose left side holds
    ``b`` items of which ``a`` are positive, as :func:`information_gain`
    computes it; impossible entries (``a > b``) are 0. Returns None when the
    table would have more than :data:`GAIN_TABLE_MAX` entries: callers then
    compute the gains they need with :func:`split_gains`.

    Examples
    --------
    >>> import numpy as np
    >>> t = gain_table(2, 4)
    >>> float(t[2, 2]), float(t[1, 2])
    (1.0, 0.0)
    """
    if (n_pos + 1) * (n + 1) > GAIN_TABLE_MAX:
        return None
    a = np.arange(n_pos + 1)[:, None]
    b = np.arange(n + 1)[None, :]
    ok = (a <= b) & (n_pos - a <= n - b)
    table = _gain(np.where(ok, a, 0), np.where(ok, b, 0), n_pos, n)
    return np.where(ok, table, 0.0)


def split_gains(table, n_left_pos, n_left, n_pos, n):
    """Gains of splits given by their counts.

    Looked up in ``table`` if there is one (see :func:`gain_table`), computed
    otherwise (the same values).

    Examples
    --------
    >>> import numpy as np
    >>> a, b = np.array([2, 1]), np.array([2, 2])
    >>> np.array_equal(split_gains(gain_table(2, 4), a, b, 2, 4),
    ...                split_gains(None, a, b, 2, 4))
    True
    """
    if table is not None:
        return table[n_left_pos, n_left]
    return _gain(n_left_pos, n_left, n_pos, n)


def separation_quality_many(d, labels):
    """:func:`separation_quality` of many candidates for many labels at once.

    Class means and standard deviations from sums and sums of squares
    (matrix products with the label indicators).

    Parameters
    ----------
    d : ndarray of shape (n_candidates, n)
    labels : ndarray of bool of shape (n_labels, n)
        Each row a weak split with both classes non-empty.

    Returns
    -------
    q : ndarray of shape (n_labels, n_candidates)
    """
    d = np.asarray(d, dtype=np.float64)
    ind = np.asarray(labels, dtype=np.float64).T  # (n, n_labels)
    n = d.shape[1]
    n1 = ind.sum(axis=0)
    n0 = n - n1
    sq = d * d
    s1, s2 = d @ ind, sq @ ind
    total, total_sq = d.sum(axis=1)[:, None], sq.sum(axis=1)[:, None]
    m1 = s1 / n1
    m0 = (total - s1) / n0
    sd1 = np.sqrt(np.maximum(s2 / n1 - m1 * m1, 0.0))
    sd0 = np.sqrt(np.maximum((total_sq - s2) / n0 - m0 * m0, 0.0))
    return (m0 - sd0 - (m1 + sd1)).T


def label_scores(d, labels, threshold, tables=None):
    """Alg. 2 (``"max_ig"``) or the fixed-delta method for many labels.

    Alg. 2 tests the midpoint between every pair of consecutive sorted
    distances and keeps the first (smallest) one with the highest information
    gain; the secondary measure ``q`` (:func:`separation_quality_many`) does not
    depend on delta, and with no positive gain and ``q <= 0`` the result is
    ``(0, 0, 0)``, exactly Alg. 2's bookkeeping. The fixed-delta method
    (§3.4.3.3) scores the given threshold. The sort is shared by the labels
    and the gains are looked up in :func:`gain_table`; ``tests/_naive.py``
    holds the loop twins.

    Parameters
    ----------
    d : ndarray of shape (n_candidates, n)
    labels : ndarray of bool of shape (n_labels, n)
    threshold : "max_ig" or float
    tables : list of ndarray, optional
        ``gain_table`` of every label, to share between calls.

    Returns
    -------
    delta, ig, q : ndarray of shape (n_labels, n_candidates)

    Examples
    --------
    >>> import numpy as np
    >>> d = np.array([[0.1, 0.3, 0.7, 0.9]])
    >>> delta, ig, q = label_scores(d, np.array([[1, 1, 0, 0]], bool), "max_ig")
    >>> float(delta[0, 0]), float(ig[0, 0])
    (0.5, 1.0)
    """
    d = np.atleast_2d(np.asarray(d, dtype=np.float64))
    labels = np.atleast_2d(np.asarray(labels, dtype=bool))
    k, n = d.shape
    n_pos = labels.sum(axis=1)
    if tables is None:
        tables = [gain_table(int(m), n) for m in n_pos]
    q = separation_quality_many(d, labels)
    delta = np.empty((len(labels), k))
    ig = np.empty((len(labels), k))
    if threshold != "max_ig":
        left = d < float(threshold)
        n_left = left.sum(axis=1)
        n_left_pos = (left.astype(np.float64) @ labels.T.astype(np.float64)
                      ).round().astype(np.intp)
        for j, table in enumerate(tables):
            ig[j] = split_gains(table, n_left_pos[:, j], n_left, int(n_pos[j]), n)
        delta[:] = float(threshold)
        return delta, ig, q
    if n < 2:
        return np.zeros_like(delta), np.zeros_like(ig), np.where(q > 0, q, 0.0)
    order, mids, n_left = sorted_splits(d)
    # positives left of each split: the cumulated labels in sorted order at
    # n_left, which is i + 1 at the i-th split except where distances tie
    # (or round together); only those rows are gathered. Labels are packed
    # into bit fields of one integer (a field holds counts up to n), so one
    # gather and one cumulative sum serve several labels.
    rows = np.arange(k)
    tied = np.flatnonzero((n_left != np.arange(1, n, dtype=np.intp)).any(axis=1))
    bits = int(n).bit_length()
    per_word = max(1, 63 // bits)
    mask = (1 << bits) - 1
    cum = np.zeros((k, n + 1), dtype=np.int64)
    for first in range(0, len(labels), per_word):
        group = range(first, min(len(labels), first + per_word))
        word = np.zeros(n, dtype=np.int64)
        for f, j in enumerate(group):
            word |= labels[j].astype(np.int64) << (f * bits)
        np.cumsum(word[order], axis=1, out=cum[:, 1:])
        packed = cum[:, 1:n].copy()
        if tied.size:
            packed[tied] = np.take_along_axis(cum[tied], n_left[tied], axis=1)
        for f, j in enumerate(group):
            left_pos = (packed >> (f * bits)) & mask
            table = tables[j]
            if table is not None:  # flat look-up: table[left_pos, n_left]
                left_pos *= n + 1
                left_pos += n_left
                gains = table.ravel()[left_pos]
            else:
                gains = split_gains(None, left_pos, n_left, int(n_pos[j]), n)
            best = np.argmax(gains, axis=1)
            ig[j] = gains[rows, best]
            delta[j] = mids[rows, best]
    none = (ig <= 0) & (q <= 0)
    return (np.where(none, 0.0, delta), np.where(none, 0.0, ig),
            np.where(none, 0.0, q))


def scott_bandwidth(values) -> float:
    """Gaussian KDE bandwidth of Scott's rule, as :class:`scipy.stats.gaussian_kde`.

    ``std(values, ddof=1) * n ** (-1 / 5)``.

    Examples
    --------
    >>> import numpy as np
    >>> from scipy.stats import gaussian_kde
    >>> v = np.random.RandomState(0).rand(50)
    >>> bool(np.isclose(scott_bandwidth(v), np.sqrt(gaussian_kde(v).covariance[0, 0])))
    True
    """
    values = np.asarray(values, dtype=np.float64)
    return float(values.std(ddof=1) * values.size ** (-1.0 / 5.0))


def _log_density(values):
    """Log-density of one class: 1-D Gaussian KDE with Scott's rule.

    Numerically the same estimate as ``scipy.stats.gaussian_kde(values).logpdf``
    (checked in the tests) but evaluated with one vectorised log-sum-exp, which
    is much cheaper for the 1-D case that Alg. 3 evaluates thousands of times.
    A class whose values are all equal gets a narrow Gaussian instead
    (thesis §3.4.3.2).
    """
    values = np.asarray(values, dtype=np.float64)
    if values.size < 2 or np.ptp(values) <= 1e-12:
        centres = np.array([values.mean()])
        h = KDE_DEGENERATE_STD
    else:
        centres = values
        h = scott_bandwidth(values)
    log_norm = np.log(centres.size * h * np.sqrt(2.0 * np.pi))

    def logpdf(x):
        z = (np.atleast_1d(np.asarray(x, dtype=np.float64))[:, None] - centres) / h
        e = -0.5 * z * z
        m = e.max(axis=1, keepdims=True)
        return (m[:, 0] + np.log(np.exp(e - m).sum(axis=1))) - log_norm

    return logpdf


def kde_threshold(d, y, grid_size=KDE_GRID_SIZE):
    """KDE method, Alg. 3, for one candidate.

    Estimates each class's density with a Gaussian KDE, and takes as delta the
    distance where the posterior ``P1(d) = p1 f1 / (p0 f0 + p1 f1)`` equals 0.5
    (Eq. 3.27) with the highest information gain. The comparison
    ``log(p1 f1) = log(p0 f0)`` is made in log space so that well separated
    classes, whose densities underflow in the gap, still cross (the problem
    thesis Fig. 3.9 right describes). Crossings are bracketed on a grid over the
    observed distances and refined with Brent's method.

    Parameters
    ----------
    d : ndarray of shape (n,)
    y : ndarray of bool of shape (n,)
    grid_size : int, default=256

    Returns
    -------
    delta, ig, q : float
        ``q = -f1(delta)`` (Alg. 3). Without a crossing the candidate cannot
        separate the classes: ``(nan, 0.0, -inf)``.

    Examples
    --------
    >>> import numpy as np
    >>> rng = np.random.RandomState(0)
    >>> d = np.r_[rng.normal(0.2, 0.03, 30), rng.normal(0.8, 0.05, 30)]
    >>> y = np.r_[np.ones(30, bool), np.zeros(30, bool)]
    >>> delta, ig, q = kde_threshold(d, y)
    >>> bool(0.3 < delta < 0.7), ig
    (True, 1.0)
    """
    d = np.asarray(d, dtype=np.float64)
    y = np.asarray(y, dtype=bool)
    n = d.size
    n1 = int(y.sum())
    if n1 == 0 or n1 == n:
        return np.nan, 0.0, -np.inf
    logf1 = _log_density(d[y])
    logf0 = _log_density(d[~y])
    shift = np.log(n1) - np.log(n - n1)

    def g(x):
        return logf1(x) - logf0(x) + shift

    lo, hi = float(d.min()), float(d.max())
    if hi <= lo:
        return np.nan, 0.0, -np.inf
    grid = np.linspace(lo, hi, grid_size)
    vals = g(grid)
    roots = list(grid[vals == 0])
    sign = np.sign(vals)
    for i in np.flatnonzero(sign[:-1] * sign[1:] < 0):
        a, b = float(grid[i]), float(grid[i + 1])
        roots.append(brentq(lambda x: float(g(x)[0]), a, b, xtol=1e-10))
    if not roots:
        return np.nan, 0.0, -np.inf
    roots = np.unique(roots)
    gains = information_gain(np.broadcast_to(d, (roots.size, n)), y, roots)
    best = int(np.argmax(gains))
    delta = float(roots[best])
    q = -float(np.exp(logf1(np.array([delta]))[0]))
    return delta, float(gains[best]), q


def scoring_method(threshold):
    """The gains candidates are ranked with under a threshold method.

    Alg. 2's for the KDE method too (they bound any threshold's gain), the
    fixed split for a float.

    Examples
    --------
    >>> scoring_method("kde"), scoring_method("max_ig"), scoring_method(0.2)
    ('max_ig', 'max_ig', 0.2)
    """
    return "max_ig" if threshold in ("max_ig", "kde") else float(threshold)


def threshold_of(d, y, threshold):
    """``(delta, ig, q)`` of one candidate under a threshold method (§3.4.3).

    The one dispatch on the name of a threshold method for a single
    candidate: Alg. 3 (``"kde"``, :func:`kde_threshold`), Alg. 2
    (``"max_ig"``) or a fixed delta (a float), the last two through
    :func:`label_scores`.

    Parameters
    ----------
    d : ndarray of shape (n,)
        The candidate's best match distances to the training episodes.
    y : ndarray of bool of shape (n,)
        Which episodes hold the label.
    threshold : "kde", "max_ig" or float

    Returns
    -------
    delta, ig, q : float

    Examples
    --------
    >>> import numpy as np
    >>> d, y = np.array([0.1, 0.3, 0.7, 0.9]), np.array([1, 1, 0, 0], bool)
    >>> threshold_of(d, y, "max_ig")[:2], threshold_of(d, y, 0.2)[:2]
    ((0.5, 1.0), (0.2, 0.311278124459))
    """
    d = np.asarray(d, dtype=np.float64)
    y = np.asarray(y, dtype=bool)
    if isinstance(threshold, str) and threshold == "kde":
        return kde_threshold(d, y)
    delta, ig, q = label_scores(d[None], y[None], scoring_method(threshold))
    return float(delta[0, 0]), float(ig[0, 0]), float(q[0, 0])
