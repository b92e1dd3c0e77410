"""Streaming kernels of the online detector (thesis §3.5): no sklearn, no state.

The online detector must reproduce batch detection *bitwise* (SPEC §3.4, §5).
Batch detection computes every window's distance with
:func:`skshapelet._distance.distance_profile`, one shapelet and one channel at
a time. Calling it once per shapelet per update would cost tens of numpy calls
per shapelet; :func:`window_distances` computes the distances of the newest
windows of *all* shapelets of one length in one pass instead, with the same
floating-point operations on the same operand layouts:

- every reduction runs along a C-contiguous window axis of the same length as
  in the batch kernel (numpy's pairwise summation and einsum's inner loops
  depend only on the row length and the operands' strides, not on how many
  rows there are), and the angular dot product keeps the batch kernel's stride
  class for the shapelet vector (contiguous for one-channel shapelets, strided
  for multi-channel ones), because einsum picks a different summation loop for
  each;
- element-wise steps (centring, scaling, clipping) are exact whatever the
  batching;
- per-channel distances are added in the shapelet's channel order, starting
  from zero, and divided by the number of channels, as in the batch kernel.

``tests/test_online.py`` asserts equality (``==``) with ``distance_profile`` on
many random inputs, the streaming twin of the batch kernel.

:func:`confirmed_minima` is the incremental form of
:func:`skshapelet._detection.relative_minima`.
"""

from __future__ import annotations

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view

try:  # np.einsum(..., optimize=False) is this function behind a dispatcher,
    # whose Python overhead is a third of a one-window update
    from numpy._core.multiarray import c_einsum as _einsum
except ImportError:  # pragma: no cover - other numpy layouts
    _einsum = np.einsum

__all__ = [
    "ShapeletGroup",
    "make_groups",
    "window_distances",
    "stream_windows",
    "confirmed_minima",
]


class ShapeletGroup:
    """The shapelets of one length, stacked for :func:`window_distances`.

    Parameters
    ----------
    members : sequence of int
        Positions of the shapelets in the detector's shapelet list.
    shapelets : sequence of ndarray of shape (length, n_dims_i)
        Their normalised values.
    channels : sequence of tuple of int
        Their channel indices (into the stream's channels).
    deltas : sequence of float
        Their thresholds.
    sigma_min : ndarray of shape (n_channels,)
        Noise floor of every stream channel.
    p : float
        Normalisation order.
    metric : {"euclidean", "manhattan", "angular"}

    Attributes
    ----------
    length : int
        Window length.
    order : int
        Half-width of the relative-minimum neighbourhood
        (:func:`skshapelet._detection.minima_order`).
    used : ndarray of int
        The stream channels any member uses, sorted.
    """

    def __init__(self, members, shapelets, channels, deltas, sigma_min, p, metric):
        from ._detection import minima_order

        self.members = np.asarray(members, dtype=np.intp)
        self.length = int(shapelets[0].shape[0])
        self.order = minima_order(self.length)
        self.metric = metric
        self.p = float(p)
        self.deltas = np.asarray(deltas, dtype=np.float64)
        self.used = np.array(sorted({c for ch in channels for c in ch}), dtype=np.intp)
        self.sigma = np.asarray(sigma_min, dtype=np.float64)[self.used]
        self.positive_floor = bool(np.all(self.sigma > 0))
        # smallest sum of squares that passes the noise floor (see _normalize)
        self.sumsq_floor = np.array([_sumsq_floor(s, self.length)
                                     for s in self.sigma])
        if self.p == 2:
            self.sumsq_floor = np.maximum(self.sumsq_floor, _TINY)
        first = int(self.used[0])
        #: the used channels as a slice when they are consecutive, else None
        self.rows = (slice(first, first + len(self.used))
                     if np.array_equal(self.used, np.arange(first, first
                                                            + len(self.used)))
                     else None)
        position = {int(c): k for k, c in enumerate(self.used)}
        n_dims = [len(ch) for ch in channels]
        self.n_dims = np.asarray(n_dims, dtype=np.float64)
        max_dims = max(n_dims)
        # (shapelet, channel) pairs, split by the stride class the batch kernel
        # gives the shapelet vector: contiguous for one channel, else strided.
        # Only the angular dot product depends on that class; the other metrics
        # reduce contiguous differences and take one block.
        pairs = {True: [], False: []}
        for g, (s, ch) in enumerate(zip(shapelets, channels)):
            for j, c in enumerate(ch):
                contiguous = len(ch) == 1 or metric != "angular"
                pairs[contiguous].append((g, j, position[int(c)], s[:, j]))
        self.blocks = []
        # column of every (member, j) in the concatenated distance matrix; the
        # extra last column holds zeros (padding of members with fewer channels)
        column = np.full((len(channels), max_dims), -1, dtype=np.intp)
        offset = 0
        for contiguous in (True, False):
            block = pairs[contiguous]
            if not block:
                continue
            window_rows = np.array([b[2] for b in block], dtype=np.intp)
            stacked = np.stack([b[3] for b in block])  # (m, length), contiguous
            if contiguous:
                vectors = np.ascontiguousarray(stacked)
            else:
                # strided along the window axis, like ``shapelet[:, j]``
                spaced = np.zeros(stacked.shape + (2,))
                spaced[..., 0] = stacked
                vectors = spaced[..., 0]
            norms = np.array([float(np.sqrt(b[3] @ b[3])) for b in block])
            if np.array_equal(window_rows, np.arange(len(self.used))):
                window_rows = None  # every used channel once, in order
            self.blocks.append((window_rows, vectors, norms, bool(np.any(norms == 0))))
            for k, b in enumerate(block):
                column[b[0], b[1]] = offset + k
            offset += len(block)
        column[column < 0] = offset
        self.n_pairs = offset
        #: (max_dims, n_members) columns of the per-channel distances to add
        self.columns = np.ascontiguousarray(column.T)
        #: every member has one channel and its column is its position
        self.one_channel = bool(max_dims == 1 and np.array_equal(
            column[:, 0], np.arange(len(channels))))


def make_groups(shapelets, channels, deltas, sigma_min, p, metric):
    """Group shapelets by length.

    Parameters
    ----------
    shapelets : sequence of ndarray of shape (length_i, n_dims_i)
    channels : sequence of tuple of int
    deltas : sequence of float
    sigma_min : ndarray of shape (n_channels,)
    p : float
    metric : str

    Returns
    -------
    groups : list of ShapeletGroup
        One group per distinct length, longest first.
    """
    by_length: dict = {}
    for i, s in enumerate(shapelets):
        by_length.setdefault(int(s.shape[0]), []).append(i)
    groups = []
    for length in sorted(by_length, reverse=True):
        idx = by_length[length]
        groups.append(ShapeletGroup(
            idx, [shapelets[i] for i in idx], [tuple(channels[i]) for i in idx],
            [deltas[i] for i in idx], sigma_min, p, metric))
    return groups


#: The smallest positive double: ``sumsq >= _TINY`` is ``sumsq > 0``.
_TINY = float(np.nextafter(0.0, 1.0))


def _sumsq_floor(sigma: float, length: int) -> float:
    """Smallest ``y`` with ``sqrt(y / length) >= sigma`` in float64 arithmetic.

    :func:`~skshapelet._normalize.np_normalize` keeps a window's channel when
    ``std = sqrt(sumsq / length) >= sigma``. Division by a positive constant
    and the square root are monotone (correctly rounded), so that test is
    ``sumsq >= _sumsq_floor(sigma, length)``, exactly, for every ``sumsq``
    (NaN fails both). Found by bisection over the ordered bit patterns of the
    non-negative doubles.

    Examples
    --------
    >>> y = _sumsq_floor(0.4, 16)
    >>> bool(np.sqrt(y / 16) >= 0.4), bool(np.sqrt(np.nextafter(y, 0) / 16) >= 0.4)
    (True, False)
    """
    if not sigma > 0:
        return 0.0

    def passes(bits):
        y = np.array(bits, dtype=np.int64).view(np.float64)
        return bool(np.sqrt(y / length) >= sigma)

    lo = 0
    hi = int(np.array(np.inf).view(np.int64))
    while lo < hi:
        mid = (lo + hi) // 2
        if passes(mid):
            hi = mid
        else:
            lo = mid + 1
    return float(np.array(lo, dtype=np.int64).view(np.float64))


def _normalize(windows, group):
    """n_p normalisation of ``(n, n_channels, length)`` windows, rows contiguous.

    The same floating-point results as
    :func:`skshapelet._normalize.np_normalize` (which takes ``(n, length,
    n_channels)`` input and moves the window axis last), with fewer calls:

    - ``mean`` is numpy's pairwise sum divided by the length, which is what
      :meth:`numpy.ndarray.mean` computes;
    - ``keep = (sqrt(sumsq / length) >= sigma) & (norm > 0)`` is
      ``sumsq >= floor`` with ``floor`` from :func:`_sumsq_floor` (for p=2,
      where ``norm > 0`` is ``sumsq > 0``; a positive floor implies it for any
      p <= 2);
    - the scale is ``1 / norm`` where the channel is kept and 0 elsewhere.

    The result may hold ``-0.0`` where ``np_normalize`` holds ``+0.0``; no
    distance depends on the sign of a zero (squares, absolute values, and a
    dot product that is a signed zero only when it is zero).
    """
    length = windows.shape[-1]
    p = group.p
    centred = windows - np.add.reduce(windows, axis=-1, keepdims=True) / length
    sumsq = _einsum("ijk,ijk->ij", centred, centred)
    keep = sumsq >= group.sumsq_floor
    if p == 2:
        norm = np.sqrt(sumsq)
    else:
        if p == 1:
            norm = np.abs(centred).sum(axis=-1)
        else:
            norm = (np.abs(centred) ** p).sum(axis=-1) ** (1.0 / p)
        if not (group.positive_floor and p <= 2):
            keep &= norm > 0
    scale = keep / np.where(keep, norm, 1.0)
    centred *= scale[..., None]
    return centred


def window_distances(windows: np.ndarray, group: ShapeletGroup) -> np.ndarray:
    """Distances of raw windows to every shapelet of a group.

    Parameters
    ----------
    windows : ndarray of shape (n_windows, len(group.used), length)
        Raw windows of the group's channels (``group.used``), each channel's
        window contiguous in memory (C order), see :func:`stream_windows`.
    group : ShapeletGroup

    Returns
    -------
    distances : ndarray of shape (n_windows, n_members)
        Bitwise equal to :func:`skshapelet._distance.distance_profile` of each
        member on the same windows.

    Examples
    --------
    >>> import numpy as np
    >>> from skshapelet._distance import distance_profile
    >>> from skshapelet._normalize import np_normalize
    >>> rng = np.random.RandomState(0)
    >>> x = rng.normal(size=(30, 3))
    >>> s = np_normalize(x[None, 5:15, [0, 2]], 2, 0.0)[0]
    >>> g = make_groups([s], [(0, 2)], [0.5], np.zeros(3), 2, "euclidean")[0]
    >>> d = window_distances(stream_windows(x.T[g.used], 10), g)[:, 0]
    >>> bool(np.all(d == distance_profile(x, [0, 2], s, 2, np.zeros(2),
    ...                                   "euclidean")))
    True
    """
    windows = _normalize(windows, group)
    n = windows.shape[0]
    per_pair = np.zeros((n, group.n_pairs + 1))
    offset = 0
    for rows, vectors, norms, zero_norms in group.blocks:
        m = len(norms)
        w = windows if rows is None else windows[:, rows]
        out = per_pair[:, offset:offset + m]
        if group.metric == "manhattan":
            diff = w - vectors
            np.add.reduce(np.abs(diff, out=diff), axis=-1, out=out)
        elif group.metric == "euclidean":
            diff = w - vectors
            np.sqrt(_einsum("ijk,ijk->ij", diff, diff), out=out)
        else:
            dot = np.add.reduce(w * vectors, axis=-1)  # as distance_profile
            nw = np.sqrt(_einsum("ijk,ijk->ij", w, w))
            denom = nw * norms
            positive = denom > 0
            d = np.where(positive, 1.0 - dot / np.where(positive, denom, 1.0), 1.0)
            if zero_norms:  # both zero vectors: distance 0 (Eq. 3.26)
                d[(nw == 0) & (norms == 0)] = 0.0
            np.clip(d, 0.0, 2.0, out=out)
        offset += m
    if group.one_channel:
        return per_pair[:, :-1]
    # sum over each member's channels in channel order, then the mean (Eq. 3.8)
    per_member = per_pair[:, group.columns]  # (n, max_dims, n_members)
    total = per_member[:, 0]
    for j in range(1, per_member.shape[1]):
        total = total + per_member[:, j]
    total /= group.n_dims
    return total


def stream_windows(samples: np.ndarray, length: int) -> np.ndarray:
    """All windows of a channel-major block of samples, C-contiguous.

    Parameters
    ----------
    samples : ndarray of shape (n_channels, n_samples)
        Consecutive samples, one row per channel.
    length : int

    Returns
    -------
    windows : ndarray of shape (n_samples - length + 1, n_channels, length)

    Examples
    --------
    >>> stream_windows(np.arange(8.0).reshape(2, 4), 3)[1]
    array([[1., 2., 3.],
           [5., 6., 7.]])
    """
    samples = np.ascontiguousarray(samples, dtype=np.float64)
    n_channels, n = samples.shape
    if n == length:
        return samples[None]
    step = samples.itemsize
    view = np.ndarray((n - length + 1, n_channels, length), np.float64,
                      buffer=samples, strides=(step, n * step, step))
    return np.ascontiguousarray(view)


def confirmed_minima(history: np.ndarray, delta: np.ndarray, order: int,
                     first: int, n_candidates: int) -> tuple[np.ndarray, np.ndarray]:
    """Relative minima among candidate rows of a distance history.

    Parameters
    ----------
    history : ndarray of shape (n_rows, n_members)
        Unclipped distances of consecutive windows; rows outside the stream
        segment are ``+inf`` (the padding of
        :func:`~skshapelet._detection.relative_minima`).
    delta : ndarray of shape (n_members,)
        Thresholds; the series compared is ``min(delta, history)``.
    order : int
        Neighbourhood half-width.
    first : int
        Row of the first candidate; ``first - order >= 0`` and
        ``first + n_candidates - 1 + order < n_rows``.
    n_candidates : int
        Number of consecutive candidate rows.

    Returns
    -------
    rows, members : ndarray of int
        Candidate rows (into ``history``) and member columns that are strict
        minima of their ``±order`` neighbourhood, sorted by row.
    """
    cand = history[first:first + n_candidates]
    below = cand < delta
    if not below.any():
        return np.empty(0, dtype=np.intp), np.empty(0, dtype=np.intp)
    cols = np.flatnonzero(below.any(axis=0))
    sub = np.minimum(history[first - order:first + n_candidates + order, cols],
                     delta[cols])
    centre = sub[order:order + n_candidates]
    win = sliding_window_view(sub, order, axis=0)  # (n_rows - order + 1, k, order)
    left = win[:n_candidates].min(axis=-1)
    right = win[order + 1:order + 1 + n_candidates].min(axis=-1)
    is_min = (centre < left) & (centre < right)
    r, c = np.nonzero(is_min)
    return r + first, cols[c]
