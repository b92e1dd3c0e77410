"""Loop-based reference implementations of the learning kernels (thesis §3.4-3.5).

Written for obviousness, not speed: every fast kernel of
``skshapelet.core._normalization``, ``core._distance``, ``learn._clustering``,
``learn._thresholds``, ``learn._extrema``, ``detect._minima`` and ``learn._search`` is
asserted against its twin here (``tests/test_kernels.py``) on many seeded random inputs.
Each function follows the thesis text line by line and uses plain Python loops over
windows, candidates and thresholds.
"""

import math

import numpy as np
from scipy.optimize import brentq
from scipy.stats import gaussian_kde, norm

#: Same tie resolution as the kernels: gains equal to 12 decimals are equal.
IG_DECIMALS = 12


# --------------------------------------------------------------- Eq. 3.6
def np_normalize_1d(x, p, sigma_min):
    """n_p normalisation of one channel of one subsequence (Def. 14, Eq. 3.6)."""
    x = [float(v) for v in x]
    n = len(x)
    mu = sum(x) / n
    centred = [v - mu for v in x]
    sigma = math.sqrt(sum(c * c for c in centred) / n)  # population std, Def. 9
    size = sum(abs(c) ** p for c in centred) ** (1.0 / p)
    if sigma < sigma_min or size == 0:
        return np.zeros(n)
    return np.array([c / size for c in centred])


def np_normalize(window, p, sigma_min):
    """Every channel of a ``(length, n_channels)`` window, one at a time."""
    window = np.asarray(window, dtype=np.float64)
    sig = np.broadcast_to(np.asarray(sigma_min, dtype=np.float64), window.shape[1:])
    out = np.zeros_like(window)
    for x in range(window.shape[1]):
        out[:, x] = np_normalize_1d(window[:, x], p, sig[x])
    return out


# ------------------------------------------------------- Def. 15, Eq. 3.26
def channel_distance(a, b, metric):
    """Distance of two normalised one-channel subsequences."""
    a = [float(v) for v in a]
    b = [float(v) for v in b]
    if metric == "euclidean":
        return math.sqrt(sum((u - v) ** 2 for u, v in zip(a, b)))
    if metric == "manhattan":
        return sum(abs(u - v) for u, v in zip(a, b))
    # angular, Eq. 3.24 with the special cases of Eq. 3.26
    na = math.sqrt(sum(u * u for u in a))
    nb = math.sqrt(sum(v * v for v in b))
    if na == 0 and nb == 0:
        return 0.0
    if na == 0 or nb == 0:
        return 1.0
    cos = sum(u * v for u, v in zip(a, b)) / (na * nb)
    return min(2.0, max(0.0, 1.0 - cos))


def subsequence_distance(s, u, metric):
    """Mean per-channel distance of two ``(length, n_dims)`` subsequences (Eq. 3.8)."""
    n_dims = s.shape[1]
    return sum(channel_distance(s[:, x], u[:, x], metric)
               for x in range(n_dims)) / n_dims


# ----------------------------------------------------------- Def. 16
def best_match_distance(shapelet, series, channels, p, sigma_min, metric):
    """BMD (Def. 16): the shapelet against every normalised window of ``series``.

    ``series`` is raw ``(n_samples, n_channels)``; ``channels`` the shapelet's
    channels; ``sigma_min`` the noise floor of every channel of ``series``.
    """
    return min(distance_series(shapelet, series, channels, p, sigma_min, metric))


def distance_series(shapelet, series, channels, p, sigma_min, metric):
    """Distance of the shapelet to every window of ``series`` (Alg. 6, line 3)."""
    length = shapelet.shape[0]
    sig = np.broadcast_to(np.asarray(sigma_min, dtype=np.float64),
                          series.shape[1:])
    out = []
    for start in range(series.shape[0] - length + 1):
        total = 0.0
        for j, x in enumerate(channels):
            u = np_normalize_1d(series[start:start + length, x], p, sig[x])
            total += channel_distance(shapelet[:, j], u, metric)
        out.append(total / len(channels))
    return out


# ------------------------------------------------------ Def. 17 and 18
def entropy(labels):
    """Entropy of a two-class set (Eq. 3.9)."""
    n = len(labels)
    if n == 0:
        return 0.0
    h = 0.0
    for cls in (0, 1):
        share = sum(1 for v in labels if v == cls) / n
        if share > 0:
            h -= share * math.log2(share)
    return h


def information_gain(d, y, delta):
    """IG (Def. 18) of the split ``d < delta`` of the labelled distances."""
    y = [int(v) for v in y]
    left = [c for v, c in zip(d, y) if v < delta]
    right = [c for v, c in zip(d, y) if not v < delta]
    n = len(y)
    return (entropy(y) - (len(left) / n * entropy(left)
                          + len(right) / n * entropy(right)))


def quality(d, y):
    """Secondary measure of Alg. 2: mu(D0) - sigma(D0) - (mu(D1) + sigma(D1))."""
    d1 = [v for v, c in zip(d, y) if c]
    d0 = [v for v, c in zip(d, y) if not c]

    def mu(a):
        return sum(a) / len(a)

    def sd(a):
        m = mu(a)
        return math.sqrt(sum((v - m) ** 2 for v in a) / len(a))

    return mu(d0) - sd(d0) - (mu(d1) + sd(d1))


# ------------------------------------------------------------- Alg. 2
def max_ig_threshold(d, y):
    """Alg. 2, literally: test the midpoint of every consecutive sorted pair."""
    pairs = sorted(zip((float(v) for v in d), (int(c) for c in y)),
                   key=lambda t: t[0])
    bsf_delta, bsf_ig, bsf_q = 0.0, 0.0, 0.0
    for i in range(len(pairs) - 1):
        delta = (pairs[i][0] + pairs[i + 1][0]) / 2
        ig = round(information_gain(d, y, delta), IG_DECIMALS) + 0.0
        q = quality(d, y)
        if ig > bsf_ig or (ig == bsf_ig and q > bsf_q):
            bsf_delta, bsf_ig, bsf_q = delta, ig, q
    return bsf_delta, bsf_ig, bsf_q


def fixed_threshold(d, y, delta):
    """Fixed delta (thesis §3.4.3.3): one IG, the secondary measure of Alg. 2."""
    return delta, round(information_gain(d, y, delta), IG_DECIMALS) + 0.0, quality(d, y)


# ------------------------------------------------------------- Alg. 3
def class_density(values, degenerate_std):
    """f1 or f0 of Alg. 3: scipy's Gaussian KDE (Scott's rule), or a narrow
    Gaussian when all values are equal (thesis §3.4.3.2)."""
    values = np.asarray(values, dtype=np.float64)
    if values.size < 2 or values.max() - values.min() <= 1e-12:
        return norm(loc=values.mean(), scale=degenerate_std).pdf
    return gaussian_kde(values).pdf


def kde_threshold(d, y, degenerate_std, grid_size):
    """Alg. 3: delta where P1(d) = 0.5 with the best IG, q = -f1(delta).

    The roots of ``p1 f1 - p0 f0`` are bracketed on ``grid_size`` points
    between the smallest and the largest distance and refined with Brent's
    method; compared as ``log(p1 f1) - log(p0 f0)`` so that densities which
    underflow in a wide gap still cross (thesis Fig. 3.9 right). Returns
    ``(nan, 0.0, -inf)`` without a crossing.
    """
    d = np.asarray(d, dtype=np.float64)
    y = np.asarray(y, dtype=bool)
    d1 = [v for v, c in zip(d, y) if c]
    d0 = [v for v, c in zip(d, y) if not c]
    if not d1 or not d0:
        return math.nan, 0.0, -math.inf
    f1 = class_density(d1, degenerate_std)
    f0 = class_density(d0, degenerate_std)
    p1 = len(d1) / len(d)
    p0 = len(d0) / len(d)

    def g(x):
        x = np.atleast_1d(np.asarray(x, dtype=np.float64))
        with np.errstate(divide="ignore"):
            out = (math.log(p1) + np.log(f1(x))) - (math.log(p0) + np.log(f0(x)))
        return out if out.size > 1 else float(out[0])

    lo, hi = float(d.min()), float(d.max())
    grid = np.linspace(lo, hi, grid_size)
    vals = list(g(grid))
    roots = [float(x) for x, v in zip(grid, vals) if v == 0]
    for i in range(grid_size - 1):
        if np.sign(vals[i]) * np.sign(vals[i + 1]) < 0:
            roots.append(brentq(g, float(grid[i]), float(grid[i + 1]), xtol=1e-10))
    if not roots:
        return math.nan, 0.0, -math.inf
    best_delta, best_ig = None, -1.0
    for r in sorted(set(roots)):
        ig = round(information_gain(d, y, r), IG_DECIMALS) + 0.0
        if ig > best_ig:
            best_delta, best_ig = r, ig
    return best_delta, best_ig, -float(f1(np.array([best_delta]))[0])


# ------------------------------------------------------------- Alg. 5
def radius_clustering(candidates, radius, metric, order, nn_tie_tol=1e-9):
    """Alg. 5 with ``outs`` visited in the seeded ``order``.

    ``outs[1]`` is the first remaining candidate in ``order``; the nearest
    neighbour of the cluster mean (Eq. 3.28) is the first remaining candidate
    (by index) whose distance is within ``nn_tie_tol`` of the smallest (both
    members of a two-member cluster are exactly equidistant from its mean).
    """
    outs = [int(i) for i in order]
    centers = []
    while outs:
        seed = outs[0]
        ins = [t for t in outs
               if subsequence_distance(candidates[t], candidates[seed], metric)
               <= radius]
        mean = sum(candidates[t] for t in ins) / len(ins)
        dists = {t: subsequence_distance(mean, candidates[t], metric) for t in outs}
        best = min(dists.values())
        center = min(t for t in outs if dists[t] <= best + nn_tie_tol)
        centers.append(center)
        outs = [t for t in outs
                if subsequence_distance(candidates[t], candidates[center], metric)
                > radius]
    return centers


# ------------------------------------------------------------- Alg. 6
def relative_minima(series, order):
    """Strict relative minima in ``±order`` samples, not at either end (loops)."""
    series = [float(v) for v in series]
    n = len(series)
    found = []
    for i in range(1, n - 1):
        others = [series[k] for k in range(max(0, i - order), min(n, i + order + 1))
                  if k != i]
        if all(series[i] < v for v in others):
            found.append(i)
    return np.array(found, dtype=np.intp)


def detect_events(distances, delta, length, window="shapelet"):
    """Alg. 6: relative minima of ``min(delta, d)`` within ``±len`` (or half)."""
    clipped = [min(delta, float(v)) for v in distances]
    order = max(1, length) if window == "shapelet" else max(1, length // 2)
    return relative_minima(clipped, order)


# ------------------------------------------------------- extrema (Alg. 4)
def relative_extrema(x, window):
    """Samples that are the max or min of their ``±window`` neighbourhood
    (first of a run of equal values); global max and min for ``None``."""
    x = [float(v) for v in x]
    n = len(x)
    if n == 0:
        return []
    if window is None:
        return sorted({max(range(n), key=lambda i: (x[i], -i)),
                       min(range(n), key=lambda i: (x[i], i))})
    extreme = []
    for i in range(n):
        hood = x[max(0, i - window):i + window + 1]
        extreme.append(x[i] == max(hood) or x[i] == min(hood))
    return [i for i in range(n)
            if extreme[i] and not (i > 0 and extreme[i - 1] and x[i - 1] == x[i])]


# ------------------------------------------------------------- Alg. 1
def select(d, y, possible, threshold_fn):
    """Alg. 1's loop over candidates for one label.

    ``d`` is ``(n_candidates, n_episodes)``; ``threshold_fn(d_row, y)`` returns
    ``(delta, ig, q)``. Returns ``(index, delta, ig, q)`` or None.
    """
    bsf_ig, bsf_q, best = 0.0, 0.0, None
    for k in range(len(d)):
        if not possible[k]:
            continue
        delta, ig, q = threshold_fn(d[k], y)
        if ig > bsf_ig or (ig == bsf_ig and q > bsf_q):
            bsf_ig, bsf_q, best = ig, q, (k, delta, ig, q)
    return best
