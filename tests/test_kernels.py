"""Every fast learning/detection kernel against its loop twin in ``tests/_naive.py``."""


import numpy as np
import pytest
from scipy.stats import gaussian_kde

import tests._naive as naive
from skshapelet.core._distance import (
    METRIC_P,
    METRICS,
    best_match_distances,
    channel_distances,
    channel_windows,
    distance_profile,
    group_distances,
)
from skshapelet.core._normalization import (
    estimate_noise_floor,
    normalize_rows,
    np_normalize,
)
from skshapelet.detect._minima import (
    detect_events,
    event_time,
    minima_order,
    relative_minima,
)
from skshapelet.learn._candidates import Sources, _length_candidates
from skshapelet.learn._clustering import radius_clustering
from skshapelet.learn._extrema import episode_extrema, relative_extrema
from skshapelet.learn._search import (
    SearchSettings,
    _decide,
    _Scores,
    _scoring_method,
    candidate_lengths,
    channel_subsets,
    learn_shapelets,
)
from skshapelet.learn._thresholds import (
    KDE_DEGENERATE_STD,
    KDE_GRID_SIZE,
    _log_density,
    binary_entropy,
    information_gain,
    kde_threshold,
    label_scores,
    scott_bandwidth,
    separation_quality,
    sorted_splits,
)

SEEDS = range(12)


def _walk(rng, n, c, quiet=0.3):
    """Random walk episodes with quiet stretches (zero vectors after norm)."""
    v = np.cumsum(rng.normal(size=(n, c)), axis=0)
    for x in range(c):
        a = rng.randint(0, n)
        v[a:a + int(quiet * n), x] = v[a, x] + 0.01 * rng.normal(
            size=v[a:a + int(quiet * n), x].shape)
    return v


def _normalised(rng, n, length, n_dims, p, zero_share=0.2):
    w = rng.normal(size=(n, length, n_dims))
    quiet = rng.rand(n, n_dims) < zero_share
    w.transpose(0, 2, 1)[quiet] = 1.5  # constant channel -> zero vector
    return np_normalize(w, p, 0.0)


# ---------------------------------------------------------------- normalise
@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("p", [1, 2, 3])
def test_np_normalize_matches_naive(seed, p):
    rng = np.random.RandomState(seed)
    n, length, c = 30, rng.randint(2, 20), rng.randint(1, 4)
    w = rng.normal(scale=rng.uniform(0.05, 3), size=(n, length, c))
    w[0] = 2.0  # constant window
    sigma = rng.uniform(0, 1, size=c)
    fast = np_normalize(w, p, sigma)
    slow = np.stack([naive.np_normalize(x, p, sigma) for x in w])
    np.testing.assert_allclose(fast, slow, rtol=1e-12, atol=1e-14)
    assert not np.signbit(fast[fast == 0]).any()  # zero vectors are +0.0
    np.testing.assert_allclose(np_normalize(w[:, :, 0], p, sigma[0]), slow[:, :, 0],
                               rtol=1e-12, atol=1e-14)


@pytest.mark.parametrize("seed", SEEDS)
def test_np_normalize_is_per_window(seed):
    rng = np.random.RandomState(seed)
    w = rng.normal(size=(25, 9, 3))
    full = np_normalize(w, 2, 0.3)
    for i in range(0, 25, 6):
        assert np.array_equal(np_normalize(w[i:i + 1], 2, 0.3)[0], full[i])


def test_channel_windows_and_normalize_rows():
    rng = np.random.RandomState(0)
    v = rng.normal(size=(40, 3))
    win = channel_windows(v.T, 7)
    assert win.shape == (34, 3, 7) and win.flags.c_contiguous
    for s in (0, 13, 33):
        np.testing.assert_array_equal(win[s], v[s:s + 7].T)
    assert channel_windows(v[:7].T, 7).shape == (1, 3, 7)
    sig = np.array([0.1, 0.5, 2.0])
    # channel-major and sample-major layouts: the same bits (one copy of Eq. 3.6)
    np.testing.assert_array_equal(
        normalize_rows(win, 2, sig) + 0.0,
        np_normalize(np.ascontiguousarray(win.transpose(0, 2, 1)), 2, sig)
        .transpose(0, 2, 1))
    for s in (0, 20):
        np.testing.assert_allclose(normalize_rows(win, 1, sig)[s, 1],
                                   naive.np_normalize_1d(v[s:s + 7, 1], 1, 0.5))


def test_estimate_noise_floor_is_quantile_of_window_std():
    rng = np.random.RandomState(3)
    eps = [rng.normal(0, 0.2, size=(60, 2)) for _ in range(3)]
    stds = [np.std(e[s:s + 8, 1]) for e in eps for s in range(53)]
    expected = 3.0 * np.quantile(stds, 0.10)
    assert np.isclose(estimate_noise_floor(eps, 1, 8), expected)
    assert estimate_noise_floor([np.ones((30, 1))], 0, 8) == 0.0


# ---------------------------------------------------------------- distances
@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("metric", METRICS)
def test_channel_and_group_distances_match_naive(seed, metric):
    rng = np.random.RandomState(seed)
    p = METRIC_P[metric]
    length, n_dims = rng.randint(2, 30), rng.randint(1, 4)
    a = _normalised(rng, 17, length, n_dims, p)
    b = _normalised(rng, 11, length, n_dims, p)
    b[3] = a[5]  # identical pair
    slow = np.array([[naive.subsequence_distance(s, u, metric) for u in b] for s in a])
    np.testing.assert_allclose(group_distances(a, b, metric), slow, atol=1e-7)
    for x in range(n_dims):
        ch = np.array([[naive.channel_distance(s, u, metric) for u in b[:, :, x]]
                       for s in a[:, :, x]])
        np.testing.assert_allclose(channel_distances(a[:, :, x], b[:, :, x], metric),
                                   ch, atol=1e-7)
        d32 = channel_distances(a[:, :, x], b[:, :, x], metric, dtype=np.float32)
        assert d32.dtype == np.float32
        tol = 2e-3 if metric == "euclidean" else 1e-5
        np.testing.assert_allclose(d32, ch, atol=tol)


@pytest.mark.parametrize("seed", range(40))
@pytest.mark.parametrize("metric", METRICS)
def test_theorem_1_distances_at_most_two(seed, metric):
    rng = np.random.RandomState(seed)
    p = METRIC_P[metric]
    length = rng.randint(2, 60)
    a = _normalised(rng, 40, length, 2, p)
    # antipodal pairs reach the bound
    b = np.concatenate([-a[:10], _normalised(rng, 30, length, 2, p)])
    d = group_distances(a, b, metric)
    assert d.max() <= 2.0 + 1e-12 and d.min() >= 0.0
    for x in range(2):
        assert channel_distances(a[:, :, x], b[:, :, x], metric).max() <= 2.0 + 1e-12
    nonzero = np.any(a[:10] != 0, axis=1).all(axis=1)
    np.testing.assert_allclose(np.diagonal(d[:10, :10])[nonzero], 2.0, atol=1e-12)


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("metric", METRICS)
def test_best_match_distances_match_naive(seed, metric):
    rng = np.random.RandomState(seed)
    p = METRIC_P[metric]
    c = 3
    episodes = [_walk(rng, rng.randint(12, 40), c) for _ in range(5)]
    sigma = np.array([0.3, 0.8, 0.05])
    length = rng.randint(2, 12)
    groups = []
    for chans in [(0,), (1, 2), (0, 1, 2), (2,)]:
        centers = []
        for _ in range(rng.randint(1, 5)):
            e = episodes[rng.randint(len(episodes))]
            s = rng.randint(0, len(e) - length + 1)
            centers.append(np_normalize(e[s:s + length, list(chans)][None], p,
                                        sigma[list(chans)])[0])
        centers = np.array(centers)
        centers[0, :, 0] += 0.0  # keep zero channels as they come
        groups.append((chans, centers))
    fast = best_match_distances(episodes, groups, length, p, sigma, metric)
    for (chans, centers), got in zip(groups, fast):
        assert got.shape == (len(episodes), len(centers))
        for i, e in enumerate(episodes):
            for k, s in enumerate(centers):
                want = naive.best_match_distance(s, e, chans, p, sigma, metric)
                assert abs(got[i, k] - want) < 2e-3, (i, k, got[i, k], want)
    # float64 precision is exact up to rounding
    fast64 = best_match_distances(episodes, groups, length, p, sigma, metric,
                                  dtype=np.float64)
    for (chans, centers), got in zip(groups, fast64):
        want = np.array([[naive.best_match_distance(s, e, chans, p, sigma, metric)
                          for s in centers] for e in episodes])
        np.testing.assert_allclose(got, want, atol=1e-6)


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("metric", METRICS)
def test_distance_profile_matches_naive_and_is_rowwise(seed, metric):
    rng = np.random.RandomState(seed)
    p = METRIC_P[metric]
    v = _walk(rng, 60, 3)
    sigma = np.array([0.3, 0.8, 0.05])
    chans = [2, 0] if seed % 2 else [1]
    length = rng.randint(2, 15)
    s0 = rng.randint(0, 60 - length)
    shapelet = np_normalize(v[s0:s0 + length, chans][None], p, sigma[chans])[0]
    got = distance_profile(v, chans, shapelet, p, sigma[chans], metric)
    want = naive.distance_series(shapelet, v, chans, p, sigma, metric)
    np.testing.assert_allclose(got, want, atol=1e-9)
    # bitwise the same for one window alone (streaming relies on it)
    for s in (0, 7, len(got) - 1):
        one = distance_profile(v[s:s + length], chans, shapelet, p, sigma[chans],
                               metric)
        assert one.shape == (1,) and one[0] == got[s]
    assert distance_profile(v[:length - 1], chans, shapelet, p, sigma[chans],
                            metric).size == 0


# ---------------------------------------------------------------- clustering
@pytest.mark.parametrize("seed", range(20))
@pytest.mark.parametrize("metric", METRICS)
def test_radius_clustering_matches_naive(seed, metric):
    rng = np.random.RandomState(seed)
    p = METRIC_P[metric]
    n = rng.randint(1, 70)
    length, n_dims = rng.randint(2, 8), rng.randint(1, 3)
    # a few tight clusters plus noise, with exact duplicates
    base = rng.normal(size=(4, length, n_dims))
    raw = base[rng.randint(0, 4, n)] + rng.uniform(0.05, 1.0) * rng.normal(
        size=(n, length, n_dims))
    cands = np_normalize(raw, p, 0.0)
    if n > 3:
        cands[n - 1] = cands[1]
        cands[n - 2, :, 0] = 0.0
    radius = rng.choice([0.05, 0.15, 0.3, 0.5, 0.8, 1.2])
    state = rng.randint(1 << 30)
    fast = radius_clustering(cands, radius, metric, np.random.RandomState(state))
    order = np.random.RandomState(state).permutation(n)
    slow = naive.radius_clustering(cands, radius, metric, order)
    assert fast.tolist() == slow


@pytest.mark.parametrize("block_size", [1, 3, 32])
def test_radius_clustering_block_size_does_not_matter(block_size):
    rng = np.random.RandomState(7)
    cands = np_normalize(rng.normal(size=(300, 6, 2)), 2, 0.0)
    ref = radius_clustering(cands, 0.7, "euclidean", np.random.RandomState(1))
    got = radius_clustering(cands, 0.7, "euclidean", np.random.RandomState(1),
                            block_size=block_size)
    assert got.tolist() == ref.tolist()


# ---------------------------------------------------------------- thresholds
def _split_data(rng, n):
    y = rng.rand(n) < rng.uniform(0.2, 0.8)
    y[0], y[1] = True, False
    d = np.where(y, rng.normal(0.3, 0.15, n), rng.normal(0.7, 0.2, n))
    if rng.rand() < 0.5:  # ties, as zero windows give many equal distances
        d[rng.rand(n) < 0.3] = 1.0
    return np.clip(d, 0, 2), y


@pytest.mark.parametrize("seed", range(30))
def test_information_gain_and_quality_match_naive(seed):
    rng = np.random.RandomState(seed)
    d, y = _split_data(rng, rng.randint(2, 40))
    delta = float(rng.choice(d)) if seed % 2 else rng.uniform(0, 1)
    assert np.isclose(information_gain(d, y, delta),
                      naive.information_gain(d, y, delta), atol=1e-12)
    assert np.isclose(separation_quality(d, y), naive.quality(d, y))
    assert np.isclose(float(binary_entropy(int(y.sum()), y.size)), naive.entropy(y))
    dd, ig, q = label_scores(d[None], y[None], 0.4)
    nd, nig, nq = naive.fixed_threshold(d, y, 0.4)
    assert dd[0, 0] == nd and np.isclose(ig[0, 0], nig, atol=1e-12)
    assert np.isclose(q[0, 0], nq)


@pytest.mark.parametrize("seed", range(40))
def test_max_ig_matches_alg2_loop(seed):
    rng = np.random.RandomState(seed)
    n = rng.randint(2, 30)
    rows = [_split_data(rng, n)[0] for _ in range(6)]
    y = _split_data(rng, n)[1]
    d = np.array(rows)
    d[1] = np.round(d[1], 1)  # heavy ties
    if seed % 5 == 0:
        d[2] = d[2][::-1]
    (delta,), (ig,), (q,) = label_scores(d, y[None], "max_ig")
    for k in range(len(d)):
        nd, nig, nq = naive.max_ig_threshold(d[k], y)
        assert ig[k] == pytest.approx(nig, abs=1e-12)
        assert delta[k] == pytest.approx(nd, abs=1e-12), (k, delta[k], nd)
        assert q[k] == pytest.approx(nq, abs=1e-12)
    order, mids, n_left = sorted_splits(d)
    np.testing.assert_array_equal(np.take_along_axis(d, order, axis=1), np.sort(d))
    for k in range(len(d)):  # n_left counts the distances strictly below
        assert n_left[k].tolist() == [int((d[k] < m).sum()) for m in mids[k]]


@pytest.mark.parametrize("threshold", ["max_ig", 0.4])
def test_label_scores_without_gain_tables(threshold, monkeypatch):
    """Above GAIN_TABLE_MAX the gains are computed from the counts: same result."""
    import skshapelet.learn._thresholds as thr

    rng = np.random.RandomState(3)
    n = 60
    d = np.round(rng.rand(40, n), 2)  # ties
    labels = rng.rand(3, n) < np.array([[0.1], [0.5], [0.9]])
    with_tables = thr.label_scores(d, labels, threshold)
    monkeypatch.setattr(thr, "GAIN_TABLE_MAX", 10)
    assert thr.gain_table(5, n) is None
    without = thr.label_scores(d, labels, threshold)
    for a, b in zip(with_tables, without):
        np.testing.assert_array_equal(a, b)
    for k in range(len(d)):  # and both are Alg. 2 / the fixed split
        if threshold == "max_ig":
            nd, nig, nq = naive.max_ig_threshold(d[k], labels[1])
        else:
            nd, nig, nq = naive.fixed_threshold(d[k], labels[1], threshold)
        assert without[1][1, k] == pytest.approx(nig, abs=1e-12)


def test_scott_bandwidth_and_log_density_match_scipy():
    rng = np.random.RandomState(0)
    for n in (2, 5, 50, 400):
        v = rng.gamma(2.0, 0.2, n)
        kde = gaussian_kde(v)
        assert np.isclose(scott_bandwidth(v), np.sqrt(kde.covariance[0, 0]))
        x = np.linspace(-0.5, 2.5, 97)
        np.testing.assert_allclose(_log_density(v)(x), kde.logpdf(x), rtol=1e-9,
                                   atol=1e-9)
    from scipy.stats import norm
    x = np.linspace(0.99, 1.01, 11)
    np.testing.assert_allclose(_log_density(np.ones(7))(x),
                               norm(1.0, KDE_DEGENERATE_STD).logpdf(x), rtol=1e-10)


@pytest.mark.parametrize("seed", range(30))
def test_kde_threshold_matches_alg3(seed):
    rng = np.random.RandomState(seed)
    n = rng.randint(4, 50)
    d, y = _split_data(rng, n)
    if seed % 6 == 0:
        d[~y] = 1.0  # degenerate class (thesis §3.4.3.2)
    if seed % 6 == 1:
        d[y] = 1.0
    got = kde_threshold(d, y)
    want = naive.kde_threshold(d, y, KDE_DEGENERATE_STD, KDE_GRID_SIZE)
    if np.isnan(want[0]):
        assert np.isnan(got[0]) and got[1] == 0.0 and got[2] == -np.inf
        return
    assert got[0] == pytest.approx(want[0], abs=1e-7)
    assert got[1] == pytest.approx(want[1], abs=1e-12)
    assert got[2] == pytest.approx(want[2], rel=1e-6)


def test_kde_threshold_without_both_classes():
    d = np.array([0.1, 0.2, 0.3])
    delta, ig, q = kde_threshold(d, np.ones(3, bool))
    assert np.isnan(delta) and ig == 0.0 and q == -np.inf


# ---------------------------------------------------------------- extrema
@pytest.mark.parametrize("seed", range(20))
@pytest.mark.parametrize("window", [None, 1, 2, 5, 50])
def test_relative_extrema_match_naive(seed, window):
    rng = np.random.RandomState(seed)
    x = np.round(rng.normal(size=rng.randint(1, 60)), 1)  # ties and plateaus
    assert relative_extrema(x, window).tolist() == naive.relative_extrema(x, window)


def test_episode_extrema():
    rng = np.random.RandomState(1)
    v = _walk(rng, 50, 2)
    ext = episode_extrema(v, 4)
    for x in range(2):
        want = sorted(set(naive.relative_extrema(v[:, x], 4))
                      | set(naive.relative_extrema(np.gradient(v[:, x]), 4)))
        assert ext[x].tolist() == want


# ---------------------------------------------------------------- detection
@pytest.mark.parametrize("seed", range(30))
@pytest.mark.parametrize("order", [1, 2, 3, 8])
def test_relative_minima_match_argrelmin(seed, order):
    from scipy.signal import argrelmin

    rng = np.random.RandomState(seed)
    s = np.round(rng.rand(rng.randint(0, 80)), 1)  # many ties
    want = naive.relative_minima(s, order).tolist()
    assert relative_minima(s, order).tolist() == want
    if s.size >= 3:
        assert argrelmin(s, order=order, mode="clip")[0].tolist() == want
    # +inf marks the absence of windows: never a minimum, never a blocker
    s[rng.rand(s.size) < 0.2] = np.inf
    assert relative_minima(s, order).tolist() == naive.relative_minima(
        s, order).tolist()


@pytest.mark.parametrize("seed", range(20))
@pytest.mark.parametrize("window", ["shapelet", "half_shapelet"])
def test_detect_events_match_alg6(seed, window):
    rng = np.random.RandomState(seed)
    d = rng.rand(rng.randint(1, 120))
    length = rng.randint(1, 20)
    got = detect_events(d, 0.3, length, window)
    assert got.tolist() == naive.detect_events(d, 0.3, length, window).tolist()
    expected = max(1, length) if window == "shapelet" else max(1, length // 2)
    assert minima_order(length, window) == expected


def test_minima_order_rejects_unknown_rule():
    with pytest.raises(ValueError, match="window must be one of"):
        minima_order(10, "full")


def test_event_time_is_window_middle():
    t = np.arange(20) * 0.04
    assert event_time(t, 3, 6) == t[6]
    assert event_time(t, 3, 5) == pytest.approx((t[5] + t[6]) / 2)


# ---------------------------------------------------------------- learning
def test_candidate_lengths_and_subsets():
    assert candidate_lengths(50, 3) == [16, 33, 50]
    assert candidate_lengths(50, 1) == [50]
    subs = channel_subsets(6, 3)
    assert len(subs) == 6 + 15 + 20 and subs[0] == (0,) and subs[-1] == (3, 4, 5)


@pytest.mark.parametrize("seed", range(6))
def test_length_candidates_match_naive(seed):
    rng = np.random.RandomState(seed)
    episodes = [_walk(rng, rng.randint(20, 50), 3) for _ in range(4)]
    ext = [episode_extrema(v, 3) for v in episodes]
    sigma = np.array([0.2, 0.5, 0.1])
    lc = _length_candidates(Sources.pack(episodes, ext), 8, 2, sigma)
    want = []
    for i, (v, e) in enumerate(zip(episodes, ext)):
        by_start = {}
        for x, pos in enumerate(e):
            for s in np.clip(pos - 4, 0, len(v) - 8):
                by_start.setdefault(int(s), set()).add(x)
        want += [(i, s, sorted(xs)) for s, xs in sorted(by_start.items())]
    assert [(int(a), int(b)) for a, b in zip(lc.episodes, lc.starts)] == [
        (i, s) for i, s, _ in want]
    for k, (i, s, xs) in enumerate(want):
        assert np.flatnonzero(lc.found_by[k]).tolist() == xs
        np.testing.assert_allclose(
            lc.values[k], naive.np_normalize(episodes[i][s:s + 8], 2, sigma),
            atol=1e-12)
    assert lc.n_windows == sum(len(v) - 7 for v in episodes)


def _select(bmd, possible, y, threshold):
    """Alg. 1's choice for one label among the rows ``possible`` of ``bmd``."""
    idx = np.flatnonzero(possible)
    if idx.size == 0:
        return None
    d = np.asarray(bmd[idx], dtype=np.float64)
    delta, ig, q = (a[0] for a in label_scores(d, np.asarray(y, bool)[None],
                                               _scoring_method(threshold)))
    return _decide(idx, delta, ig, q, lambda rows: bmd[rows], y, threshold)


def _select_all(bmd, membership, cluster_radius, threshold):
    """:func:`_select` for every label, through the learner's ``_Scores``."""
    scores = _Scores(len(bmd), membership, cluster_radius, threshold)
    scores.add(0, bmd)
    return scores.select(lambda i: bmd[i])


@pytest.mark.parametrize("seed", range(25))
@pytest.mark.parametrize("threshold", [0.3, "max_ig", "kde"])
def test_select_matches_alg1_loop(seed, threshold):
    rng = np.random.RandomState(seed)
    n_ep = rng.randint(3, 25)
    y = rng.rand(n_ep) < 0.4
    y[0], y[1] = True, False
    bmd = np.clip(rng.normal(0.6, 0.3, size=(rng.randint(1, 40), n_ep)), 0, 2)
    bmd[:, y] -= rng.uniform(0, 0.4)
    bmd = np.clip(np.round(bmd, 2), 0, 2)
    bmd[len(bmd) // 2:] = bmd[: len(bmd) - len(bmd) // 2]  # duplicate rows: ties
    possible = rng.rand(len(bmd)) < 0.8
    got = _select(bmd, possible, y, threshold)
    both = _select_all(bmd, np.array([y, ~y]), 0.0, threshold)
    # _select_all with no radius considers every candidate
    alone = _select(bmd, np.ones(len(bmd), bool), y, threshold)
    assert (both[0] is None) == (alone is None)
    if alone is not None:
        assert both[0][0] == alone[0]
        np.testing.assert_allclose(both[0][1:], alone[1:], rtol=1e-9, atol=1e-12)
    if threshold == "max_ig":
        fn = naive.max_ig_threshold
    elif threshold == "kde":
        def fn(d, yy):
            return naive.kde_threshold(d, yy, KDE_DEGENERATE_STD, KDE_GRID_SIZE)
    else:
        def fn(d, yy):
            return naive.fixed_threshold(d, yy, 0.3)
    want = naive.select(bmd, y, possible, fn)
    if want is None:
        assert got is None
        return
    assert got[0] == want[0]
    assert got[1] == pytest.approx(want[1], abs=1e-7)
    assert got[2] == pytest.approx(want[2], abs=1e-12)
    assert got[3] == pytest.approx(want[3], rel=1e-6, abs=1e-12)


def _naive_learn(episodes, sets, labels, lengths, subsets, p, sigma, metric,
                 threshold, window, radius, seed):
    """Alg. 1 + Alg. 4 + Alg. 5 with the naive kernels, same seeds as the fast one."""
    rng = np.random.RandomState(seed)
    groups = []
    for length in lengths:
        for subset in subsets:
            cands = {}
            for i, v in enumerate(episodes):
                for x in subset:
                    e = naive.relative_extrema(v[:, x], window)
                    e = sorted(set(e) | set(naive.relative_extrema(
                        np.gradient(v[:, x]), window)))
                    for pos in e:
                        s = int(np.clip(pos - length // 2, 0, len(v) - length))
                        cands[(i, s)] = None
            keys = sorted(cands)
            vals = [naive.np_normalize(episodes[i][s:s + length, list(subset)], p,
                                       sigma[list(subset)]) for i, s in keys]
            keep = [k for k, w in enumerate(vals) if np.any(w != 0)]
            groups.append((length, subset, [keys[k] for k in keep],
                           np.array([vals[k] for k in keep])))
    seeds = rng.randint(np.iinfo(np.int32).max, size=len(groups))
    centres = []
    for (length, subset, keys, vals), s in zip(groups, seeds):
        if not len(vals):
            continue
        order = np.random.RandomState(s).permutation(len(vals))
        for k in naive.radius_clustering(vals, radius, metric, order):
            centres.append((length, subset, keys[k], vals[k]))
    bmd = np.array([[naive.best_match_distance(c[3], v, c[1], p, sigma, metric)
                     for v in episodes] for c in centres])
    out = {}
    for lab in labels:
        y = np.array([lab in s for s in sets])
        possible = ((bmd <= radius) & y[None]).any(axis=1)
        if threshold == "max_ig":
            fn = naive.max_ig_threshold
        else:
            def fn(d, yy):
                return naive.fixed_threshold(d, yy, threshold)
        best = naive.select(bmd, y, possible, fn)
        if best is not None:
            c = centres[best[0]]
            out[lab] = (c[0], c[1], c[2], best[1], best[2], best[3])
    return out


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("metric", METRICS)
@pytest.mark.parametrize("threshold", [0.25, "max_ig"])
def test_learn_shapelets_matches_naive_pipeline(seed, metric, threshold):
    rng = np.random.RandomState(seed)
    n_ep, c = 10, 2
    episodes, sets = [], []
    bump = np.sin(np.linspace(0, np.pi, 6)) * 4
    for i in range(n_ep):
        v = _walk(rng, rng.randint(24, 36), c, quiet=0.2) * 0.3
        lab = set()
        if i % 2 == 0:
            s = rng.randint(0, len(v) - 6)
            v[s:s + 6, i % c] += bump
            lab.add("a")
        if i % 3 == 0:
            lab.add("b")
        episodes.append(v)
        sets.append(frozenset(lab))
    sigma = np.array([0.2, 0.3])
    p = METRIC_P[metric]
    radius = 0.15 if metric == "angular" else 0.5
    settings = SearchSettings(lengths=[4, 7], subsets=channel_subsets(c, 2), p=p,
                              sigma_min=sigma, metric=metric, threshold=threshold,
                              extrema_window=3, cluster_radius=radius)
    res = learn_shapelets(episodes, sets, ["a", "b"], settings,
                          random_state=np.random.RandomState(seed))
    want = _naive_learn(episodes, sets, ["a", "b"], [4, 7], settings.subsets, p,
                        sigma, metric, threshold, 3, radius, seed)
    got = {}
    for lab, choice in res.best.items():
        grp = res.groups[choice.group]
        k, delta, ig, q = choice.index, choice.delta, choice.info_gain, choice.quality
        got[lab] = (grp.length, grp.channels,
                    (int(grp.episodes[k]), int(grp.starts[k])), delta, ig, q)
    assert got.keys() == want.keys()
    for lab in got:
        assert got[lab][:3] == want[lab][:3], lab
        # float32 best match distances: ~1e-4 near zero (sqrt of rounding)
        np.testing.assert_allclose(got[lab][3:], want[lab][3:], atol=1e-3)
    # n_jobs (ten episodes: it would run in process anyway): once, with the work
    # really on two workers, in tests/test_reliability_determinism.py


@pytest.mark.parametrize("metric", METRICS)
@pytest.mark.parametrize("tiles", [(1, 5, 1, 2), (3, 17, 40, 4), (2, 9, 80, 1000),
                                   (128, 1024, 16384, 64)])
def test_best_match_distances_tiling_does_not_matter(metric, tiles, monkeypatch):
    import skshapelet.core._distance as dist_mod

    rng = np.random.RandomState(5)
    p = METRIC_P[metric]
    episodes = [_walk(rng, rng.randint(15, 50), 3) for _ in range(9)]
    sigma = np.array([0.3, 0.8, 0.05])
    groups = []
    for chans in [(0,), (1, 2), (0, 1, 2), (2,), (0, 2)]:
        cs = []
        for _ in range(3):
            e = episodes[rng.randint(len(episodes))]
            s = rng.randint(0, len(e) - 6)
            cs.append(np_normalize(e[s:s + 6, list(chans)][None], p,
                                   sigma[list(chans)])[0])
        groups.append((chans, np.array(cs)))
    want = [np.array([[naive.best_match_distance(c, e, ch, p, sigma, metric)
                       for c in cs] for e in episodes]) for ch, cs in groups]
    pool, tile, chunk, _ = tiles
    monkeypatch.setattr(dist_mod, "BMD_MIN_PATTERN", pool)
    monkeypatch.setattr(dist_mod, "BMD_TILE_WINDOWS", tile)
    monkeypatch.setattr(dist_mod, "BMD_CHUNK_WINDOWS", chunk)
    got = best_match_distances(episodes, groups, 6, p, sigma, metric,
                               dtype=np.float64)
    for g, w in zip(got, want):
        np.testing.assert_allclose(g, w, atol=1e-6)


@pytest.mark.parametrize("threshold", ["kde", "max_ig", 0.3])
def test_learn_shapelets_streaming_settings_do_not_matter(threshold, monkeypatch):
    import skshapelet.learn._search as learn_mod

    rng = np.random.RandomState(11)
    episodes, sets = [], []
    bump = np.sin(np.linspace(0, np.pi, 6)) * 4
    for i in range(16):
        v = _walk(rng, rng.randint(24, 36), 2, quiet=0.2) * 0.3
        if i % 2 == 0:
            s = rng.randint(0, len(v) - 6)
            v[s:s + 6, i % 2] += bump
        episodes.append(v)
        sets.append(frozenset({"a"} if i % 2 == 0 else set())
                    | ({"b"} if i % 3 == 0 else set()))
    settings = SearchSettings(lengths=[4, 7], subsets=channel_subsets(2, 2), p=2,
                              sigma_min=np.array([0.2, 0.3]), metric="euclidean",
                              threshold=threshold, extrema_window=3,
                              cluster_radius=0.5)
    ref = learn_shapelets(episodes, sets, ["a", "b"], settings,
                          random_state=np.random.RandomState(0))
    monkeypatch.setattr(learn_mod, "UNIT_CENTRES", 3)
    monkeypatch.setattr(learn_mod, "SELECT_CHUNK", 2)
    monkeypatch.setattr(learn_mod, "KDE_KEEP_ROWS", 1)
    got = learn_shapelets(episodes, sets, ["a", "b"], settings,
                          random_state=np.random.RandomState(0))
    assert got.best.keys() == ref.best.keys()
    for lab in ref.best:
        assert got.best[lab][:2] == ref.best[lab][:2]
        # a recomputed row (KDE_KEEP_ROWS=1) differs by float32 rounding
        np.testing.assert_allclose(got.best[lab][2:], ref.best[lab][2:],
                                   rtol=1e-5, atol=1e-6)


# ------------------------------------------------- the detector's normaliser
def test_detector_detects_with_its_fitted_normalizer():
    """``normalizer_`` (Eq. 3.6 with sigma_min_) is what detection applies."""
    from skshapelet import NpNormalizer, WeakShapeletEventDetector
    from tests._synthetic import make_toy_events

    X, y = make_toy_events(30, seed=4)
    det = WeakShapeletEventDetector(max_length=16, n_lengths=1, max_dims=1,
                                    threshold=0.3, sigma_min=0.1,
                                    random_state=0).fit(X, y)
    norm = det.normalizer_
    assert isinstance(norm, NpNormalizer) and norm.p == METRIC_P[det.metric]
    np.testing.assert_array_equal(norm.sigma_min, det.sigma_min_)
    events = det.predict_events(X)
    assert sum(map(len, events)) > 0
    # a normaliser whose noise floor silences every window detects nothing
    det.normalizer_ = NpNormalizer(p=norm.p, sigma_min=np.full(6, 1e6))
    assert sum(map(len, det.predict_events(X))) == 0
    det.normalizer_ = norm
    # a model pickled before normalizer_ existed gets it back on loading
    state = det.__getstate__()
    del state["normalizer_"]
    old = WeakShapeletEventDetector.__new__(WeakShapeletEventDetector)
    old.__setstate__(state)
    np.testing.assert_array_equal(old.normalizer_.sigma_min, det.sigma_min_)
    for a, b in zip(old.predict_events(X), events):
        assert a == b
