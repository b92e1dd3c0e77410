"""Streaming kernels of the online detector (thesis §3.5): no sklearn, no state.

The online detector must reproduce batch detection *bitwise*. It
does so by construction: batch detection
(:func:`skshapelet.core._distance.distance_profile`) and the online detector call the
same window-distance kernel, :func:`skshapelet.core._distance.window_distances`, the
batch on every window of a recording in blocks, the stream on its newest windows,
and every step of that kernel reduces along the window axis of one window only.
This module groups the shapelets by length for the stream
(:class:`ShapeletGroup`, a :class:`~skshapelet.core._distance.WindowKernel` with the
thresholds and the relative-minimum neighbourhood), re-exports the kernel
(:func:`window_distances`, :func:`stream_windows`) and
:func:`confirmed_minima`, the incremental form of
:func:`skshapelet.detect._minima.relative_minima` (both live in
:mod:`skshapelet.detect._minima`, the home of the detection rules).

``tests/test_online.py`` asserts equality (``==``) of streamed and batch events
on many random streams and chunkings.
"""

from __future__ import annotations

import numpy as np

from ..core._distance import WindowKernel, window_distances
from ..core._distance import channel_windows as stream_windows
from ._minima import confirmed_minima, minima_order

__all__ = [
    "OnlineStepError",
    "ShapeletGroup",
    "make_groups",
    "window_distances",
    "stream_windows",
    "confirmed_minima",
]


class OnlineStepError(TypeError):
    """A pipeline step cannot run causally, sample by sample.

    Raised by a transformer's ``reset_stream`` (it lives here, beside the
    streaming kernels, so that transformers raise it without importing the
    online detector) and re-exported as ``skshapelet.OnlineStepError``, the
    name tracebacks show.
    """

    __module__ = "skshapelet"


class ShapeletGroup(WindowKernel):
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
    order : int, optional
        Half-width of the relative-minimum neighbourhood; by default
        ``minima_order(length)``.

    Attributes
    ----------
    length : int
        Window length.
    order : int
        Half-width of the relative-minimum neighbourhood
        (:func:`skshapelet.detect._minima.minima_order`).
    used : ndarray of int
        The stream channels any member uses, sorted.
    rows : slice or None
        ``used`` as a slice when the channels are consecutive (a cheaper view of
        the stream's buffer), else None.
    """

    def __init__(self, members, shapelets, channels, deltas, sigma_min, p, metric,
                 order=None):
        super().__init__(shapelets, channels, sigma_min, p, metric)
        self.members = np.asarray(members, dtype=np.intp)
        self.order = minima_order(self.length) if order is None else int(order)
        self.deltas = np.asarray(deltas, dtype=np.float64)
        first = int(self.used[0])
        consecutive = np.array_equal(self.used,
                                     np.arange(first, first + len(self.used)))
        self.rows = slice(first, first + len(self.used)) if consecutive else None


def make_groups(shapelets, channels, deltas, sigma_min, p, metric, orders=None):
    """Group shapelets by length and neighbourhood.

    Parameters
    ----------
    shapelets : sequence of ndarray of shape (length_i, n_dims_i)
    channels : sequence of tuple of int
    deltas : sequence of float
    sigma_min : ndarray of shape (n_channels,)
    p : float
    metric : str
    orders : sequence of int, optional
        Each shapelet's neighbourhood half-width (Alg. 6); by default
        ``minima_order(length)``.

    Returns
    -------
    groups : list of ShapeletGroup
        One group per distinct (length, order), longest first.

    Examples
    --------
    >>> import numpy as np
    >>> from skshapelet.core._distance import distance_profile
    >>> from skshapelet.core._normalization import np_normalize
    >>> rng = np.random.RandomState(0)
    >>> x = rng.normal(size=(30, 3))
    >>> s = np_normalize(x[None, 5:15, [0, 2]], 2, 0.0)[0]
    >>> g = make_groups([s], [(0, 2)], [0.5], np.zeros(3), 2, "euclidean")[0]
    >>> d = window_distances(stream_windows(x.T[g.used], 10), g)[:, 0]
    >>> bool(np.all(d == distance_profile(x, [0, 2], s, 2, np.zeros(2),
    ...                                   "euclidean")))
    True
    """
    if orders is None:
        orders = [minima_order(int(s.shape[0])) for s in shapelets]
    by_key: dict = {}
    for i, s in enumerate(shapelets):
        by_key.setdefault((int(s.shape[0]), int(orders[i])), []).append(i)
    groups = []
    for key in sorted(by_key, reverse=True):
        idx = by_key[key]
        groups.append(ShapeletGroup(
            idx, [shapelets[i] for i in idx], [tuple(channels[i]) for i in idx],
            [deltas[i] for i in idx], sigma_min, p, metric, order=key[1]))
    return groups


