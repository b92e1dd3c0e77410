"""Distances between n_p-normalised subsequences (thesis §3.4.2, Def. 15-16, Eq. 3.8).

Three metric / normalisation pairs of thesis §3.4.2.2:

- ``"manhattan"``: n1-normalisation with the manhattan (L1) distance;
- ``"euclidean"``: n2-normalisation with the euclidean distance;
- ``"angular"``: n2-normalisation with the angular distance ``1 - x.y`` (Eq. 3.7,
  Eq. 3.24-3.26), 0 when both vectors are zero and 1 when exactly one is.

The distance between two multidimensional subsequences is the mean of the
per-channel distances over the shapelet's channels (Eq. 3.8). With matching
normalisation every per-channel distance is at most 2 (Theorem 1), hence so is
the mean.

Everything metric-specific is one :class:`Metric` entry of :data:`METRIC_TABLE`:
the per-channel distance in its row-wise form (:attr:`Metric.pair`, also the
zero-vector rules) and in its matrix-product form for learning
(:attr:`Metric.window_rows`, :attr:`Metric.shapelet_rows`, :attr:`Metric.tile`).
On top of the table:

- the window-distance kernel :func:`window_distances` on a
  :class:`WindowKernel`: raw windows ``(n, channels, length)`` in, distances to
  every shapelet of one length out. Batch detection (:func:`distance_profile`,
  :func:`distance_profiles`, in blocks), online detection
  (:mod:`skshapelet.detect._incremental`, on the newest windows) and plotting all call
  it, and every step reduces along the window axis of one window only, so a window's
  distance is the same bits in a batch of any size (stream == batch);
- the learning kernels (:func:`channel_distances`, :func:`group_distances`,
  :func:`best_match_distances`, :func:`bmd_block`), which reduce euclidean and
  angular distances to matrix products (BLAS) over all windows and candidates of
  one length at once, in float32 by default.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view
from scipy.spatial.distance import cdist

from ._normalization import SUMSQ_SUBSCRIPTS as _SUMSQ
from ._normalization import centred_scale, normalize_rows
from ._normalization import sum_of_squares as _sumsq

__all__ = [
    "Metric",
    "METRIC_TABLE",
    "METRICS",
    "METRIC_P",
    "get_metric",
    "channel_distances",
    "group_distances",
    "best_match_distances",
    "BmdPlan",
    "bmd_block",
    "bmd_chunks",
    "WindowKernel",
    "window_distances",
    "channel_windows",
    "prepare_rows",
    "prepared_distances",
    "distance_profile",
    "distance_profiles",
]


# --------------------------------------------------------------- the metrics
def _euclidean_pair(a, b, out=None):
    diff = a - b
    return np.sqrt(np.einsum(_SUMSQ[diff.ndim], diff, diff), out=out)


def _manhattan_pair(a, b, out=None):
    diff = a - b
    return np.add.reduce(np.abs(diff, out=diff), axis=-1, out=out)


def _angular_pair(a, b, out=None):
    # Eq. 3.24 with the zero-vector cases of Eq. 3.26
    dot = np.add.reduce(a * b, axis=-1)
    norm_a, norm_b = np.sqrt(_sumsq(a)), np.sqrt(_sumsq(b))
    denom = norm_a * norm_b
    # one zero vector: the dot product is zero too, so the distance is 1 ...
    d = 1.0 - dot / np.where(denom > 0, denom, 1.0)
    zero_b = norm_b == 0
    if zero_b.any():  # ... and both zero vectors: 0
        d[np.broadcast_to((norm_a == 0) & zero_b, d.shape)] = 0.0
    np.maximum(d, 0.0, out=d)
    return np.minimum(d, 2.0, out=d if out is None else out)


def _euclidean_rows(v, sq, unit_norm, dtype, window):
    """``[w, |w|^2, 1] . [-2 s, 1, |s|^2] = |w - s|^2``."""
    out = np.empty((v.shape[0], v.shape[1] + 2), dtype=dtype)
    if window:
        out[:, :-2], out[:, -2], out[:, -1] = v, sq, 1.0
    else:  # -2 v written in place (no temporary of the size of v)
        np.multiply(v, -2.0, out=out[:, :-2])
        out[:, -2], out[:, -1] = 1.0, sq
    return out


def _angular_rows(v, sq, unit_norm, dtype, window):
    """Eq. 3.24/3.26 on unit directions ``u``, ``z = [u != 0]``.

    ``[u_w, z_w, 1] . [-u_s, 1 - z_s, z_s] = z_w + z_s - z_w z_s - u_w . u_s``.
    """
    nonzero = sq > 0
    if unit_norm:  # rows of norm 1 or 0 already
        unit = v
    else:
        norm = np.sqrt(sq)
        unit = np.divide(v, norm[:, None], out=np.zeros_like(v),
                         where=nonzero[:, None])
    z = nonzero.astype(np.float64)
    out = np.empty((v.shape[0], v.shape[1] + 2), dtype=dtype)
    if window:
        out[:, :-2], out[:, -2], out[:, -1] = unit, z, 1.0
    else:
        out[:, :-2], out[:, -2], out[:, -1] = -unit, 1.0 - z, z
    return out


def _plain_rows(v, sq, unit_norm, dtype, window):
    return np.asarray(v, dtype=dtype)


def _euclidean_tile(stack, windows):
    out = stack @ windows.T
    np.maximum(out, 0.0, out=out)
    return np.sqrt(out, out=out)


def _angular_tile(stack, windows):
    return stack @ windows.T


def _manhattan_tile(stack, windows):
    return cdist(stack, windows, "cityblock").astype(stack.dtype, copy=False)


def _identity(d, n_dims):
    return d


def _angular_to_metric(d, n_dims):
    # unit (or zero) channels: |a - b|^2 / 2 per channel, so sqrt(2 n_dims d) is
    # the euclidean product metric of the per-channel direction distances
    return np.sqrt(2.0 * n_dims * np.maximum(d, 0.0))


@dataclass(frozen=True)
class Metric:
    """Everything that is specific to one distance measure.

    Attributes
    ----------
    name : str
    p : float
        Order of the matching n_p normalisation (Theorem 1).
    cluster_radius : float
        Default ``d_max`` of Alg. 5 (thesis §3.4.4.2 / §4.2).
    pair : callable ``(a, b, out=None) -> d``
        Per-channel distance of normalised vectors along the last axis
        (broadcasting), including the zero-vector rules. Row-wise: every value
        depends on its own two vectors only.
    window_rows, shapelet_rows : callable ``(v, sq, unit_norm, dtype) -> rows``
        The two sides of the matrix-product form: ``tile(shapelet_rows(s),
        window_rows(w))`` is ``pair(s, w)`` up to rounding. ``sq`` holds the
        squared norms of the rows of ``v``; ``unit_norm`` says that every row
        has norm 1 or 0 (then ``sq`` is its 0/1 indicator).
    tile : callable ``(stack, windows) -> (n_stack, n_windows)``
        Per-channel distances from the prepared rows.
    clip_mean : bool
        The mean over channels of the product form is clipped to [0, 2]
        (rounding can push it outside).
    additive : bool
        The distance is a sum over samples (L1), so a multi-channel sum is one
        ``tile`` over the flattened rows.
    to_metric : callable ``(d, n_dims) -> m``
        A monotone map of the mean distance onto a true metric (triangle
        inequality), used to prune Alg. 5.
    """

    name: str
    p: float
    cluster_radius: float
    pair: Callable
    window_rows: Callable
    shapelet_rows: Callable
    tile: Callable
    clip_mean: bool = False
    additive: bool = False
    to_metric: Callable = _identity

    def __reduce__(self):
        # pickled by name: the table entry (its functions include closures)
        return get_metric, (self.name,)


def _sides(rows):
    return (lambda v, sq, unit_norm, dtype: rows(v, sq, unit_norm, dtype, True),
            lambda v, sq, unit_norm, dtype: rows(v, sq, unit_norm, dtype, False))


#: The metric table: adding a metric is adding one entry (docs/architecture.md).
METRIC_TABLE = {
    "euclidean": Metric("euclidean", 2, 0.5, _euclidean_pair,
                        *_sides(_euclidean_rows), _euclidean_tile),
    "manhattan": Metric("manhattan", 1, 0.5, _manhattan_pair,
                        *_sides(_plain_rows), _manhattan_tile, additive=True),
    "angular": Metric("angular", 2, 0.15, _angular_pair,
                      *_sides(_angular_rows), _angular_tile, clip_mean=True,
                      to_metric=_angular_to_metric),
}

METRICS = tuple(METRIC_TABLE)

#: The norm order of the normalisation that matches each metric (Theorem 1).
METRIC_P = {name: m.p for name, m in METRIC_TABLE.items()}


def get_metric(metric) -> Metric:
    """The :class:`Metric` entry of a name (or the entry itself).

    Examples
    --------
    >>> get_metric("angular").p
    2
    """
    if isinstance(metric, Metric):
        return metric
    try:
        return METRIC_TABLE[metric]
    except (KeyError, TypeError):
        raise ValueError(f"unknown metric {metric!r}; expected one of "
                         f"{', '.join(METRICS)}") from None


def zero_window_distance(stack, metric) -> np.ndarray:
    """Distance of the zero vector to each row of ``stack`` (a quiet window)."""
    stack = np.asarray(stack, dtype=np.float64)
    return get_metric(metric).pair(np.zeros_like(stack), stack)


# --------------------------------------------------------- learning kernels
def channel_distances(a: np.ndarray, b: np.ndarray, metric: str,
                      dtype=np.float64) -> np.ndarray:
    """Distances between two sets of normalised one-channel subsequences.

    The matrix-product form of the metric (:attr:`Metric.tile`).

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
    >>> np.round(channel_distances(a, a, "angular"), 6)
    array([[0., 1.],
           [1., 0.]])
    """
    return prepared_distances(prepare_rows(a, metric, dtype), b, metric, dtype)


def prepare_rows(a: np.ndarray, metric: str, dtype=np.float64) -> np.ndarray:
    """The left side of :func:`channel_distances`, to reuse for many ``b``.

    ``prepared_distances(prepare_rows(a, metric), b, metric)`` equals
    ``channel_distances(a, b, metric)`` bit for bit; preparing the rows of a
    large ``a`` once saves their copy for every further ``b``.
    """
    m = get_metric(metric)
    a = np.asarray(a, dtype=np.float64)
    return m.shapelet_rows(a, _sumsq(a), False, dtype)


def prepared_distances(rows: np.ndarray, b: np.ndarray, metric: str,
                       dtype=np.float64) -> np.ndarray:
    """:func:`channel_distances` from the rows of :func:`prepare_rows`."""
    m = get_metric(metric)
    b = np.asarray(b, dtype=np.float64)
    out = m.tile(rows, m.window_rows(b, _sumsq(b), False, dtype))
    if m.clip_mean:
        np.clip(out, 0.0, 2.0, out=out)
    return out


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
    if get_metric(metric).additive:
        # additive over channels: one call on the flattened rows
        flat_a = np.ascontiguousarray(a.reshape(a.shape[0], -1))
        flat_b = np.ascontiguousarray(b.reshape(b.shape[0], -1))
        return channel_distances(flat_a, flat_b, metric) / n_dims
    total = np.zeros((a.shape[0], b.shape[0]))
    for x in range(n_dims):
        total += channel_distances(a[:, :, x], b[:, :, x], metric)
    total /= n_dims
    return total


def stacked_windows(episodes, channel: int, length: int) -> np.ndarray:
    """All windows of one channel of every episode, stacked ``(n, length)``.

    Episode after episode, each episode's windows in order (episodes shorter
    than ``length`` have none). The channel of all episodes is joined into one
    series first and its windows gathered at once, so the cost does not grow
    with a per-episode overhead.

    Examples
    --------
    >>> import numpy as np
    >>> a, b = np.arange(4.0)[:, None], 10 + np.arange(3.0)[:, None]
    >>> stacked_windows([a, b], 0, 3)
    array([[ 0.,  1.,  2.],
           [ 1.,  2.,  3.],
           [10., 11., 12.]])
    >>> stacked_windows([b, b], 0, 4).shape
    (0, 4)
    """
    n = np.array([len(v) for v in episodes], dtype=np.intp)
    n_win = np.maximum(n - length + 1, 0)
    if not n_win.sum():
        return np.empty((0, length))
    if len(episodes) == 1:
        return sliding_window_view(episodes[0][:, channel], length)
    shift = np.repeat((np.cumsum(n) - n) - (np.cumsum(n_win) - n_win), n_win)
    series = np.concatenate([v[:, channel] for v in episodes])
    return sliding_window_view(series, length)[np.arange(shift.size) + shift]


#: Windows per tile of the BMD kernel (bounds the per-channel distance tiles).
BMD_TILE_WINDOWS = 1024
#: Windows normalised at once (bounds the memory of one call).
BMD_CHUNK_WINDOWS = 16384
#: Activity patterns with fewer windows share one tile (fewer, larger products).
BMD_MIN_PATTERN = 128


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
        self.metric = get_metric(metric)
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
            zero = zero_window_distance(uniq, self.metric)
            self.stacks[x] = self.metric.shapelet_rows(uniq, _sumsq(uniq), False,
                                                       dtype)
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
    """n_p-normalised windows of one channel, ready for :attr:`Metric.tile`.

    Eq. 3.6 (:func:`~skshapelet.core._normalization.centred_scale`) on rows that are
    already contiguous, then the window side of the metric's product form
    (:attr:`Metric.window_rows`); for ``p=2`` the rows have norm 1 or 0, so
    their indicator stands for the squared norm.

    Returns
    -------
    windows : ndarray of shape (n, length) or (n, length + 2), ``dtype``
        (manhattan keeps float64)
    active : ndarray of bool of shape (n,)
        Windows that are not the zero vector.
    """
    raw = np.asarray(raw, dtype=np.float64)
    centred, scale, active = centred_scale(raw, p, sigma_min)
    centred *= scale[:, None]
    if metric.additive:
        return centred, active
    if p == 2:
        return metric.window_rows(centred, active, True, dtype), active
    return metric.window_rows(centred, _sumsq(centred), False, dtype), active


def bmd_chunks(episodes, length):
    """The consecutive chunks of episodes that :func:`bmd_block` computes at once.

    Greedy from the first episode: each chunk ends before its windows reach
    :data:`BMD_CHUNK_WINDOWS` (an episode with more windows is a chunk of its
    own). The matrix products of a chunk, and so their rounding, depend on the
    chunk's episodes only; and the chunks of any run of whole chunks are those
    chunks again, so parallel tasks made of whole chunks compute the bits of a
    sequential call.

    Parameters
    ----------
    episodes : sequence of ndarray of shape (n_samples_i, n_channels)
    length : int

    Returns
    -------
    chunks : list of (start, stop)

    Examples
    --------
    >>> import numpy as np
    >>> bmd_chunks([np.zeros((10, 1))] * 3, 5)
    [(0, 3)]
    """
    n_win = np.array([len(v) - length + 1 for v in episodes], dtype=np.int64)
    chunks, a, n_ep = [], 0, len(episodes)
    while a < n_ep:
        b = a + max(1, int(np.searchsorted(np.cumsum(n_win[a:]), BMD_CHUNK_WINDOWS)))
        chunks.append((a, b))
        a = b
    return chunks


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
    for a, b in bmd_chunks(episodes, length):
        _bmd_chunk(episodes[a:b], plan, length, p, sigma_min,
                   [o[:, a:b] for o in out])
    for o, d in zip(out, plan.n_dims):
        o /= d
        if plan.metric.clip_mean:
            np.clip(o, 0.0, 2.0, out=o)
    return out


def _bmd_chunk(episodes, plan, length, p, sigma_min, outs):
    n_win = np.array([len(v) - length + 1 for v in episodes])
    ep_of = np.repeat(np.arange(len(episodes)), n_win)
    wins, active = {}, {}
    pattern = np.zeros(int(n_win.sum()), dtype=np.int64)
    for bit, x in enumerate(plan.channels):
        wins[x], active[x] = _prepared_windows(
            stacked_windows(episodes, x, length), p, sigma_min[x],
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

    dist = {x: plan.metric.tile(plan.stacks[x], w) for x, w in tile_wins.items()}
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




# ----------------------------------------------------- window-distance kernel
class WindowKernel:
    """Shapelets of one length, prepared for :func:`window_distances`.

    Parameters
    ----------
    shapelets : sequence of ndarray of shape (length, n_dims_i)
        Normalised shapelets, all of the same length.
    channels : sequence of tuple of int
        Their channel indices (into the recording's channels).
    sigma_min : ndarray of shape (n_channels,)
        Noise floor of every channel of the recording.
    p : float
        Normalisation order.
    metric : {"euclidean", "manhattan", "angular"} or Metric

    Attributes
    ----------
    length : int
        Window length.
    used : ndarray of int
        The channels any shapelet uses, sorted: the rows of the windows that
        :func:`window_distances` takes.
    sigma : ndarray of shape (len(used),)
        Their noise floors.
    """

    def __init__(self, shapelets, channels, sigma_min, p, metric):
        self.metric = get_metric(metric)
        self.p = float(p)
        self.length = int(shapelets[0].shape[0])
        self.used = np.array(sorted({int(c) for ch in channels for c in ch}),
                             dtype=np.intp)
        self.sigma = np.asarray(sigma_min, dtype=np.float64)[self.used]
        self.floor_positive = bool(np.all(self.sigma > 0))
        position = {int(c): k for k, c in enumerate(self.used)}
        n_dims = [len(ch) for ch in channels]
        # one (shapelet, channel) pair per row of ``vectors``; ``columns`` maps
        # every member's j-th channel to its pair (the last, all-zero column of
        # the distance matrix pads members with fewer channels)
        pair_rows, vectors = [], []
        columns = np.full((len(channels), max(n_dims)), -1, dtype=np.intp)
        for g, (s, ch) in enumerate(zip(shapelets, channels)):
            s = np.asarray(s, dtype=np.float64)
            if s.shape != (self.length, len(ch)):
                raise ValueError(f"shapelet {g} has shape {s.shape}, expected "
                                 f"({self.length}, {len(ch)})")
            for j, c in enumerate(ch):
                columns[g, j] = len(vectors)
                pair_rows.append(position[int(c)])
                vectors.append(s[:, j])
        self.n_pairs = len(vectors)
        columns[columns < 0] = self.n_pairs
        self.vectors = np.ascontiguousarray(np.stack(vectors))  # (n_pairs, length)
        pair_rows = np.asarray(pair_rows, dtype=np.intp)
        #: rows of the normalised windows per pair; None: every used channel once
        self.pair_rows = (None if np.array_equal(pair_rows, np.arange(len(self.used)))
                          else pair_rows)
        self.columns = np.ascontiguousarray(columns.T)  # (max_dims, n_members)
        self.n_dims = np.asarray(n_dims, dtype=np.float64)
        #: every member has one channel and its pair is its position
        self.one_channel = bool(max(n_dims) == 1 and np.array_equal(
            columns[:, 0], np.arange(len(channels))))


def window_distances(windows: np.ndarray, kernel: WindowKernel) -> np.ndarray:
    """Distances of raw windows to every shapelet of a kernel (Eq. 3.6, 3.8).

    The one window-distance kernel of the package: each window is normalised
    (:func:`~skshapelet.core._normalization.normalize_rows`), compared per channel with
    every shapelet channel (:attr:`Metric.pair`), and the per-channel distances
    of a shapelet are added in its channel order and divided by their number.
    Every reduction runs along the window axis of one window, so a window's
    distance does not depend on how many windows are passed at once: a stream
    that passes its newest windows gets the bits of a batch over the recording.

    Parameters
    ----------
    windows : ndarray of shape (n_windows, len(kernel.used), length)
        Raw windows of the kernel's channels (``kernel.used``), the window axis
        last (see :func:`channel_windows`); copied to C order if they are not.
    kernel : WindowKernel

    Returns
    -------
    distances : ndarray of shape (n_windows, n_shapelets)

    Examples
    --------
    >>> import numpy as np
    >>> from skshapelet.core._normalization import np_normalize
    >>> rng = np.random.RandomState(0)
    >>> x = rng.normal(size=(30, 3))
    >>> s = np_normalize(x[None, 5:15, [0, 2]], 2, 0.0)[0]
    >>> k = WindowKernel([s], [(0, 2)], np.zeros(3), 2, "euclidean")
    >>> d = window_distances(channel_windows(x.T[k.used], 10), k)[:, 0]
    >>> int(np.argmin(d)), bool(d[5] < 1e-7)
    (5, True)
    """
    # one memory layout for every caller: the reductions below then run the
    # same loops on each window whatever the batch
    windows = np.ascontiguousarray(windows, dtype=np.float64)
    normalized = normalize_rows(windows, kernel.p, kernel.sigma,
                                floor_positive=kernel.floor_positive)
    if kernel.pair_rows is not None:
        normalized = normalized[:, kernel.pair_rows]
    if kernel.one_channel:
        return kernel.metric.pair(normalized, kernel.vectors)
    # (n, n_pairs) per-channel distances, and a zero column for the members
    # with fewer channels
    per_pair = np.empty((normalized.shape[0], kernel.n_pairs + 1))
    per_pair[:, -1] = 0.0
    kernel.metric.pair(normalized, kernel.vectors, out=per_pair[:, :-1])
    # sum over each shapelet's channels in channel order, then the mean (Eq. 3.8)
    per_member = per_pair[:, kernel.columns]  # (n, max_dims, n_members)
    total = per_member[:, 0]
    for j in range(1, per_member.shape[1]):
        total = total + per_member[:, j]
    total /= kernel.n_dims
    return total


def channel_windows(samples: np.ndarray, length: int) -> np.ndarray:
    """All windows of a channel-major block of samples, the window axis last.

    Parameters
    ----------
    samples : ndarray of shape (n_channels, n_samples)
        Consecutive samples, one row per channel.
    length : int

    Returns
    -------
    windows : ndarray of shape (n_samples - length + 1, n_channels, length)
        C-contiguous (a view of ``samples`` itself when it holds one window).

    Examples
    --------
    >>> channel_windows(np.arange(8.0).reshape(2, 4), 3)[1]
    array([[1., 2., 3.],
           [5., 6., 7.]])
    """
    samples = np.ascontiguousarray(samples, dtype=np.float64)
    n_channels, n = samples.shape
    if n == length:
        return samples[None]
    # the sliding-window view of sliding_window_view, built by the ndarray
    # constructor (sliding_window_view's argument checks cost more than the
    # rest of a 25-sample update), then copied
    step = samples.itemsize
    view = np.ndarray((n - length + 1, n_channels, length), np.float64,
                      buffer=samples, strides=(step, n * step, step))
    return view.copy()


#: Windows per call of the kernel in batch detection (bounds its temporaries).
DETECT_BLOCK_WINDOWS = 4096


def distance_profiles(values: np.ndarray, kernel: WindowKernel) -> np.ndarray:
    """Distances of every shapelet of a kernel to every window of one recording.

    :func:`window_distances` over the windows of ``values`` in blocks of
    :data:`DETECT_BLOCK_WINDOWS`.

    Parameters
    ----------
    values : ndarray of shape (n_samples, n_channels)
        Raw samples.
    kernel : WindowKernel

    Returns
    -------
    distances : ndarray of shape (n_samples - length + 1, n_shapelets)
        No rows when the recording is shorter than the shapelets.
    """
    length = kernel.length
    n = values.shape[0] - length + 1
    n_members = len(kernel.n_dims)
    if n <= 0:
        return np.empty((0, n_members))
    rows = np.ascontiguousarray(np.asarray(values, dtype=np.float64)[:, kernel.used].T)
    out = np.empty((n, n_members))
    for a in range(0, n, DETECT_BLOCK_WINDOWS):
        b = min(n, a + DETECT_BLOCK_WINDOWS)
        out[a:b] = window_distances(channel_windows(rows[:, a:b + length - 1],
                                                    length), kernel)
    return out


def distance_profile(values, channels, shapelet, p, sigma_min, metric):
    """Distance of a shapelet to every window of one recording (Alg. 6, line 3).

    :func:`distance_profiles` for one shapelet.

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
    >>> from skshapelet.core._normalization import np_normalize
    >>> s = np_normalize(t[None, 10:20], 2, 0.0)[0]
    >>> d = distance_profile(t, [0], s, 2, np.zeros(1), "euclidean")
    >>> int(np.argmin(d)), bool(d[10] < 1e-7)
    (10, True)
    """
    channels = [int(c) for c in channels]
    # the kernel sees the shapelet's channels only, in its order
    values = np.asarray(values, dtype=np.float64)[:, channels]
    kernel = WindowKernel([shapelet], [tuple(range(len(channels)))],
                          np.asarray(sigma_min, dtype=np.float64), p, metric)
    return distance_profiles(values, kernel)[:, 0]
