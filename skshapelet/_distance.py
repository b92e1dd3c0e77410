"""Distance kernels on n_p-normalised subsequences (thesis §3.4.2, Def. 15-16).

Three metric / normalisation pairs of thesis §3.4.2.2:

- ``"manhattan"``: n1-normalisation with the manhattan (L1) distance;
- ``"euclidean"``: n2-normalisation with the euclidean distance;
- ``"angular"``: n2-normalisation with the angular distance ``1 - x.y`` (Eq. 3.7,
  Eq. 3.24-3.26), 0 when both vectors are zero and 1 when exactly one is.

The distance between two multidimensional subsequences is the mean of the
per-channel distances over the shapelet's channels (Eq. 3.8). With matching
normalisation every per-channel distance is at most 2 (Theorem 1), hence so is
the mean.

Two families of kernels live here:

- batch kernels for learning (:func:`channel_distances`, :func:`group_distances`,
  :func:`best_match_distances`) that reduce euclidean and angular distances to
  dot products computed as matrix products (BLAS) over all windows and
  candidates of one length at once;
- the detection kernel :func:`distance_profile`, which computes every window's
  distance row by row (no BLAS), so that a window's distance is bitwise the same
  whether it is computed in a batch over a whole recording or alone in a stream.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.distance import cdist

from ._normalize import centred_scale, np_normalize

__all__ = [
    "METRICS",
    "METRIC_P",
    "channel_distances",
    "group_distances",
    "best_match_distances",
    "BmdPlan",
    "bmd_block",
    "distance_profile",
    "normalized_channel_windows",
]

METRICS = ("euclidean", "manhattan", "angular")

#: The norm order of the normalisation that matches each metric (Theorem 1).
METRIC_P = {"euclidean": 2, "manhattan": 1, "angular": 2}


def _from_dots(dot, sq_a, sq_b, metric):
    """Per-channel distance from dot products and squared norms, in place."""
    out = dot
    if metric == "euclidean":
        out *= -2.0
        out += sq_a[:, None]
        out += sq_b[None, :]
        np.maximum(out, 0.0, out=out)
        return np.sqrt(out, out=out)
    # angular, Eq. 3.24 with the zero-vector cases of Eq. 3.26
    inv_a = np.divide(1.0, np.sqrt(sq_a), out=np.zeros_like(sq_a), where=sq_a > 0)
    inv_b = np.divide(1.0, np.sqrt(sq_b), out=np.zeros_like(sq_b), where=sq_b > 0)
    out *= inv_a[:, None]
    out *= inv_b[None, :]
    np.subtract(1.0, out, out=out)
    zero_a = sq_a == 0
    zero_b = sq_b == 0
    if zero_a.any() and zero_b.any():
        out[np.ix_(zero_a, zero_b)] = 0.0
    return np.clip(out, 0.0, 2.0, out=out)


def channel_distances(a: np.ndarray, b: np.ndarray, metric: str,
                      dtype=np.float64) -> np.ndarray:
    """Distances between two sets of normalised one-channel subsequences.

    Parameters
    ----------
    a : ndarray of shape (n, length)
    b : ndarray of shape (m, length)
    metric : {"euclidean", "manhattan", "angular"}
    dtype : numpy dtype, default=float64
        Precision of the computation (learning uses float32 for speed).

    Returns
    -------
    distances : ndarray of shape (n, m)

    Examples
    --------
    >>> import numpy as np
    >>> a = np.array([[0.0, 0.0], [-0.5**0.5, 0.5**0.5]])
    >>> np.round(channel_distances(a, a, "euclidean"), 6)
    array([[0., 1.],
           [1., 0.]])
    >>> channel_distances(a, a, "angular")
    array([[0., 1.],
           [1., 0.]])
    """
    a = np.ascontiguousarray(a, dtype=dtype)
    b = np.ascontiguousarray(b, dtype=dtype)
    if metric == "manhattan":
        return cdist(a, b, "cityblock").astype(dtype, copy=False)
    dot = a @ b.T
    return _from_dots(dot, np.einsum("ij,ij->i", a, a), np.einsum("ij,ij->i", b, b),
                      metric)


def group_distances(a: np.ndarray, b: np.ndarray, metric: str) -> np.ndarray:
    """Mean per-channel distances between two sets of multidimensional subsequences.

    Parameters
    ----------
    a : ndarray of shape (n, length, n_dims)
    b : ndarray of shape (m, length, n_dims)
    metric : {"euclidean", "manhattan", "angular"}

    Returns
    -------
    distances : ndarray of shape (n, m)
        ``mean_x dist(a[:, :, x], b[:, :, x])`` (Eq. 3.8 without the minimum).
    """
    n_dims = a.shape[2]
    if metric == "manhattan":
        # L1 is additive over channels: one cityblock call on the flattened rows.
        flat_a = np.ascontiguousarray(a.reshape(a.shape[0], -1))
        flat_b = np.ascontiguousarray(b.reshape(b.shape[0], -1))
        return cdist(flat_a, flat_b, "cityblock") / n_dims
    total = np.zeros((a.shape[0], b.shape[0]))
    for x in range(n_dims):
        total += channel_distances(a[:, :, x], b[:, :, x], metric)
    total /= n_dims
    return total


def normalized_channel_windows(episodes, channel, length, p, sigma_min):
    """Normalised windows of one channel of several episodes, stacked.

    Parameters
    ----------
    episodes : sequence of ndarray of shape (n_samples_i, n_channels)
    channel : int
    length : int
    p : float
    sigma_min : float

    Returns
    -------
    windows : ndarray of shape (sum_i (n_samples_i - length + 1), length)
    """
    return np_normalize(_raw_channel_windows(episodes, channel, length), p,
                        sigma_min)


def _raw_channel_windows(episodes, channel, length):
    """All windows of one channel of every episode, stacked ``(n, length)``."""
    from numpy.lib.stride_tricks import sliding_window_view

    parts = [sliding_window_view(v[:, channel], length) for v in episodes]
    return np.concatenate(parts, axis=0) if len(parts) > 1 else parts[0]


def _zero_window_distance(stack, metric):
    """Distance of the zero vector to each shapelet channel.

    Its norm, or for the angular metric 1 (0 when the shapelet channel is zero
    too).
    """
    if metric == "manhattan":
        return np.abs(stack).sum(axis=1)
    norms = np.sqrt(np.einsum("ij,ij->i", stack, stack))
    return norms if metric == "euclidean" else (norms > 0).astype(np.float64)


#: Windows per tile of the BMD kernel (bounds the per-channel distance tiles).
BMD_TILE_WINDOWS = 1024
#: Windows normalised at once (bounds the memory of one call).
BMD_CHUNK_WINDOWS = 16384
#: Activity patterns with fewer windows share one tile (fewer, larger products).
BMD_MIN_PATTERN = 128


def _augment(v, metric, is_window, dtype):
    """Rows extended so that one matrix product yields the per-channel distance.

    euclidean: ``[w, |w|^2, 1] . [-2 s, 1, |s|^2] = |w - s|^2``;
    angular (Eq. 3.24/3.26 on unit directions ``u``, ``z = [u != 0]``):
    ``[u_w, z_w, 1] . [-u_s, 1 - z_s, z_s] = z_w + z_s - z_w z_s - u_w . u_s``.
    """
    v = np.asarray(v, dtype=np.float64)
    sq = np.einsum("ij,ij->i", v, v)
    out = np.empty((v.shape[0], v.shape[1] + 2), dtype=np.float64)
    if metric == "euclidean":
        if is_window:
            out[:, :-2], out[:, -2], out[:, -1] = v, sq, 1.0
        else:
            out[:, :-2], out[:, -2], out[:, -1] = -2.0 * v, 1.0, sq
    else:
        norm = np.sqrt(sq)
        nonzero = norm > 0
        unit = np.divide(v, norm[:, None], out=np.zeros_like(v),
                         where=nonzero[:, None])
        z = nonzero.astype(np.float64)
        if is_window:
            out[:, :-2], out[:, -2], out[:, -1] = unit, z, 1.0
        else:
            out[:, :-2], out[:, -2], out[:, -1] = -unit, 1.0 - z, z
    return out.astype(dtype)


class BmdPlan:
    """Shapelets of one length prepared for :func:`bmd_block`.

    The centres of all groups are split into channels; every channel keeps only
    its distinct shapelet channels (the same source window is a centre in many
    channel subsets, so this removes most of the work), and each group keeps
    for each of its channels the row of every centre in that channel's stack.

    Parameters
    ----------
    groups : sequence of (channels, centers)
        ``channels`` a tuple of channel indices, ``centers`` an array
        ``(n_centers, length, len(channels))`` of normalised shapelets.
    metric : {"euclidean", "manhattan", "angular"}
    dtype : numpy dtype, default=float32
    """

    def __init__(self, groups, metric, dtype=np.float32):
        self.metric = metric
        self.dtype = np.dtype(dtype)
        self.sizes = [len(c) for _, c in groups]
        self.n_dims = [len(ch) for ch, _ in groups]
        self.group_channels = [tuple(int(x) for x in ch) for ch, _ in groups]
        members = {}
        for g, (chans, _) in enumerate(groups):
            for j, x in enumerate(chans):
                members.setdefault(int(x), []).append((g, j))
        self.channels = sorted(members)
        self.stacks = {}  # channel -> distinct shapelet channels (rows)
        self.rows = [[None] * len(ch) for ch, _ in groups]
        base = [np.zeros(len(c)) for _, c in groups]
        self.zero = [[None] * len(ch) for ch, _ in groups]
        for x in self.channels:
            parts = [np.asarray(groups[g][1][:, :, j], dtype=np.float64)
                     for g, j in members[x]]
            stack = np.concatenate(parts, axis=0)
            uniq, inverse = np.unique(stack, axis=0, return_inverse=True)
            inverse = inverse.reshape(-1)
            zero = _zero_window_distance(uniq, metric)
            if metric == "manhattan":
                self.stacks[x] = uniq.astype(dtype)
            else:
                self.stacks[x] = _augment(uniq, metric, False, dtype)
            start = 0
            for (g, j), part in zip(members[x], parts):
                rows = inverse[start:start + len(part)]
                start += len(part)
                self.rows[g][j] = np.ascontiguousarray(rows, dtype=np.intp)
                self.zero[g][j] = zero[rows].astype(dtype)
                base[g] += zero[rows]
        # an all-quiet window: every channel is the zero vector
        self.base = [b.astype(dtype) for b in base]


def _prepared_windows(raw, p, sigma_min, metric, dtype):
    """n_p-normalised windows of one channel, ready for :func:`_channel_tile`.

    The arithmetic of :func:`~skshapelet._normalize.np_normalize`
    (:func:`~skshapelet._normalize.centred_scale`) on rows that are already
    contiguous (no transposed copies), followed for the
    euclidean and angular metrics by the window side of :func:`_augment`,
    written straight into one ``dtype`` array: ``[w, |w|^2, 1]`` or
    ``[w, z, 1]``, where a normalised window has ``|w|^2 = z = 1`` unless it is
    the zero vector. Learning only; detection uses ``np_normalize`` itself.

    Returns
    -------
    windows : ndarray of shape (n, length) (manhattan, float64) or
        (n, length + 2) (``dtype``)
    active : ndarray of bool of shape (n,)
        Windows that are not the zero vector.
    """
    raw = np.asarray(raw, dtype=np.float64)
    length = raw.shape[1]
    centred, scale, active = centred_scale(raw, p, sigma_min)
    if metric == "manhattan":
        centred *= scale[:, None]
        return centred, active
    if p != 2:  # unit-norm rows only for n2: keep the general augmentation
        return _augment(centred * scale[:, None], metric, True, dtype), active
    out = np.empty((raw.shape[0], length + 2), dtype=dtype)
    np.multiply(centred, scale[:, None], out=out[:, :length], casting="unsafe")
    out[:, length] = active
    out[:, length + 1] = 1.0
    return out, active


def _channel_tile(plan, x, windows):
    """Per-channel distances of the distinct shapelet channels to some windows.

    ``windows`` come from :func:`_prepared_windows`. Returns an array
    ``(n_distinct, n_windows)``.
    """
    stack = plan.stacks[x]
    if plan.metric == "manhattan":
        return cdist(stack, windows, "cityblock").astype(plan.dtype)
    out = stack @ windows.T
    if plan.metric == "euclidean":
        np.maximum(out, 0.0, out=out)
        np.sqrt(out, out=out)
    return out


def bmd_block(episodes, plan, length, p, sigma_min):
    """Best match distances of the shapelets of a :class:`BmdPlan` to episodes.

    A window channel below its noise floor is the zero vector, whose distance
    to a shapelet channel is a constant (``d(0, s_x)``). Windows are therefore
    sorted by their pattern of non-zero channels: a channel's distances are
    computed only for the windows where it is non-zero, a group's sum over its
    channels is formed only where two or more of them are non-zero (one non-zero
    channel: its per-episode minimum plus constants; none: the constant), and
    the minimum per episode is taken tile by tile.

    Parameters
    ----------
    episodes : sequence of ndarray of shape (n_samples_i, n_channels)
        Raw episodes, each at least ``length`` samples long.
    plan : BmdPlan
    length : int
    p : float
    sigma_min : ndarray of shape (n_channels,)

    Returns
    -------
    bmd : list of ndarray of shape (n_centers, n_episodes)
        One matrix per group of the plan.
    """
    n_ep = len(episodes)
    out = [np.full((k, n_ep), np.inf, dtype=plan.dtype) for k in plan.sizes]
    n_win = np.array([len(v) - length + 1 for v in episodes])
    a = 0
    while a < n_ep:
        b = a + max(1, int(np.searchsorted(np.cumsum(n_win[a:]), BMD_CHUNK_WINDOWS)))
        _bmd_chunk(episodes[a:b], plan, length, p, sigma_min,
                   [o[:, a:b] for o in out])
        a = b
    for o, d in zip(out, plan.n_dims):
        o /= d
        if plan.metric == "angular":
            np.clip(o, 0.0, 2.0, out=o)
    return out


def _bmd_chunk(episodes, plan, length, p, sigma_min, outs):
    n_win = np.array([len(v) - length + 1 for v in episodes])
    ep_of = np.repeat(np.arange(len(episodes)), n_win)
    wins, active = {}, {}
    pattern = np.zeros(int(n_win.sum()), dtype=np.int64)
    for bit, x in enumerate(plan.channels):
        wins[x], active[x] = _prepared_windows(
            _raw_channel_windows(episodes, x, length), p, sigma_min[x],
            plan.metric, plan.dtype)
        pattern |= active[x].astype(np.int64) << bit
    # windows with none of a group's channels non-zero: the constant base
    for g, o in enumerate(outs):
        quiet = ~np.any([active[x] for x in plan.group_channels[g]], axis=0)
        has_quiet = np.bincount(ep_of[quiet], minlength=len(episodes)) > 0
        o[:, has_quiet] = plan.base[g][:, None]
    # tiles of windows sharing a pattern (rare patterns pooled), each tile in
    # episode order
    order = np.argsort(pattern, kind="stable")
    values, starts, counts = np.unique(pattern[order], return_index=True,
                                       return_counts=True)
    blocks, pooled = [], []
    for val, st, cnt in zip(values, starts, counts):
        if val == 0:
            continue
        if cnt < BMD_MIN_PATTERN:
            pooled.append((val, order[st:st + cnt]))
        else:
            blocks.append((int(val), order[st:st + cnt]))
    if pooled:
        val = int(np.bitwise_or.reduce([v for v, _ in pooled]))
        blocks.append((val, np.sort(np.concatenate([i for _, i in pooled]))))
    for val, idx in blocks:
        chans = [x for bit, x in enumerate(plan.channels) if val >> bit & 1]
        for tile, seg, seg_eps in _tiles(idx, ep_of[idx]):
            _bmd_tile(plan, {x: wins[x][tile] for x in chans}, seg, seg_eps, outs)


def _tiles(idx, eps):
    """Tiles of whole runs of one episode's windows (``idx`` in episode order).

    Yields the windows of a tile, the start of each run in it (for
    ``np.minimum.reduceat``) and each run's episode.
    """
    starts = np.flatnonzero(np.r_[True, eps[1:] != eps[:-1]])
    lengths = np.diff(np.r_[starts, idx.size])
    a = 0
    while a < starts.size:
        b, count = a, 0
        while b < starts.size and (b == a or count + lengths[b] <= BMD_TILE_WINDOWS):
            count += lengths[b]
            b += 1
        seg = np.r_[0, np.cumsum(lengths[a:b])[:-1]]
        yield idx[starts[a]:starts[a] + count], seg, eps[starts[a:b]]
        a = b


def _bmd_tile(plan, tile_wins, seg, seg_eps, outs):
    """Fold one tile of windows into the running per-episode minima."""
    def reduce(m):
        return np.minimum.reduceat(m, seg, axis=1)

    dist = {x: _channel_tile(plan, x, w) for x, w in tile_wins.items()}
    single = {}
    for g, o in enumerate(outs):
        if not o.shape[0]:
            continue
        chans, rows_g = plan.group_channels[g], plan.rows[g]
        on = [j for j, x in enumerate(chans) if x in dist]
        if not on:
            continue
        if len(on) == 1:
            x = chans[on[0]]
            if x not in single:  # shared by every group on x
                single[x] = reduce(dist[x])
            best = single[x][rows_g[on[0]]]
        else:
            # (fancy indexing copies whole rows; faster than np.take here)
            acc = dist[chans[on[0]]][rows_g[on[0]]]
            for j in on[1:]:
                acc += dist[chans[j]][rows_g[j]]
            best = reduce(acc)
        off = [j for j in range(len(chans)) if j not in on]
        if off:  # channels that are zero in every window of the tile
            best += np.sum([plan.zero[g][j] for j in off], axis=0)[:, None]
        o[:, seg_eps] = np.minimum(o[:, seg_eps], best)


def best_match_distances(episodes, groups, length, p, sigma_min, metric,
                         dtype=np.float32):
    """Best match distances (Def. 16) of many shapelets of one length.

    Quiet windows (a channel below its noise floor is the zero vector) are
    common in force/torque data and their distance to a shapelet channel is a
    constant; windows whose channels are all quiet skip the computation, and
    each distinct shapelet channel is compared with the windows once, however
    many groups share it (see :class:`BmdPlan` and :func:`bmd_block`).

    Parameters
    ----------
    episodes : sequence of ndarray of shape (n_samples_i, n_channels)
        Raw episodes, each at least ``length`` samples long.
    groups : sequence of (channels, centers)
        ``channels`` is a tuple of channel indices, ``centers`` an array
        ``(n_centers, length, len(channels))`` of normalised shapelets.
    length : int
    p : float
        Normalisation order.
    sigma_min : ndarray of shape (n_channels,)
    metric : {"euclidean", "manhattan", "angular"}
    dtype : numpy dtype, default=float32
        Precision of the distance matrices; float32 halves memory traffic and
        its ~1e-6 error is far below any threshold's resolution.

    Returns
    -------
    bmd : list of ndarray of shape (n_episodes, n_centers)
        One matrix per group, ``bmd[g][i, k] = BMD(centers_k, episode_i)``.
    """
    plan = BmdPlan(groups, metric, dtype)
    return [b.T for b in bmd_block(episodes, plan, length, p, sigma_min)]


def distance_profile(values, channels, shapelet, p, sigma_min, metric):
    """Distance of a shapelet to every window of one recording (Alg. 6, line 3).

    Row-by-row arithmetic without BLAS, so that each window's value is the same
    bitwise in a batch and in a one-window stream update.

    Parameters
    ----------
    values : ndarray of shape (n_samples, n_channels)
        Raw samples.
    channels : sequence of int
        The shapelet's channel indices into ``values``.
    shapelet : ndarray of shape (length, n_dims)
        The normalised shapelet.
    p : float
        Normalisation order.
    sigma_min : ndarray of shape (n_dims,)
        Noise floor of the shapelet's channels.
    metric : {"euclidean", "manhattan", "angular"}

    Returns
    -------
    distances : ndarray of shape (n_samples - length + 1,)
        Empty when the recording is shorter than the shapelet.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.sin(np.linspace(0, 6, 40))[:, None]
    >>> from skshapelet._normalize import np_normalize
    >>> s = np_normalize(t[None, 10:20], 2, 0.0)[0]
    >>> d = distance_profile(t, [0], s, 2, np.zeros(1), "euclidean")
    >>> int(np.argmin(d)), bool(d[10] < 1e-7)
    (10, True)
    """
    from numpy.lib.stride_tricks import sliding_window_view

    length, n_dims = shapelet.shape
    n = values.shape[0] - length + 1
    if n <= 0:
        return np.empty(0)
    total = np.zeros(n)
    for j, x in enumerate(channels):
        w = np_normalize(sliding_window_view(values[:, x], length), p, sigma_min[j])
        s = shapelet[:, j]
        if metric == "manhattan":
            d = np.abs(w - s).sum(axis=1)
        elif metric == "euclidean":
            diff = w - s
            d = np.sqrt(np.einsum("ij,ij->i", diff, diff))
        else:
            # elementwise product, then a sum along the contiguous window axis:
            # the same bits whatever the layout of s (the stream relies on it)
            dot = np.add.reduce(w * s, axis=1)
            nw = np.sqrt(np.einsum("ij,ij->i", w, w))
            ns = float(np.sqrt(s @ s))
            denom = nw * ns
            d = np.ones(n)
            np.subtract(1.0, np.divide(dot, denom, out=np.zeros(n), where=denom > 0),
                        out=d, where=denom > 0)
            if ns == 0:
                d[nw == 0] = 0.0
            np.clip(d, 0.0, 2.0, out=d)
        total += d
    total /= n_dims
    return total
