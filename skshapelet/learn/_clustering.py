"""Radius clustering of shapelet candidates (thesis §3.4.4.2, Alg. 5, Eq. 3.28)."""

from __future__ import annotations

import numpy as np

from ..core._distance import get_metric, group_distances

__all__ = ["radius_clustering", "NN_TIE_TOL"]

#: Distances to the cluster mean within this of the smallest one are ties;
#: the first such candidate by index becomes the centre. A two-member cluster
#: has both members exactly equidistant from its mean, so without a tolerance
#: the centre would be decided by floating-point rounding.
NN_TIE_TOL = 1e-9

# Bound on the rounding error of the seed rows (matrix products); pruning
# decisions keep this margin so that they never drop a candidate that the
# plain algorithm would consider.
_SLACK = 1e-6


class _Direct:
    """Row-wise distances of one vector to many candidates, without BLAS.

    Every distance is the metric's row-wise form (:attr:`Metric.pair`) of its
    own row only, so its value does not depend on which other candidates are in
    the batch; ties to the cluster mean are then resolved the same way however
    the search is pruned.
    """

    def __init__(self, candidates, metric):
        self.pair = get_metric(metric).pair
        # (n, n_dims, length): reductions along the contiguous last axis
        self.c = np.ascontiguousarray(np.moveaxis(candidates, 1, 2), dtype=np.float64)
        self.n_dims = self.c.shape[1]

    def __call__(self, vec, idx):
        v = np.ascontiguousarray(vec.T, dtype=np.float64)  # (n_dims, length)
        d = self.pair(self.c[idx], v)
        # one channel: the mean over channels is the value itself
        return d[:, 0] if self.n_dims == 1 else d.sum(axis=1) / self.n_dims


def radius_clustering(candidates, radius, metric, rng, block_size=32):
    """Prune similar candidates: Alg. 5 of the thesis.

    While candidates are left outside every cluster ("outs"): take the first
    remaining one in a random order as seed, gather every remaining candidate
    within ``radius`` of it, move the centre to the remaining candidate nearest
    to their mean (Eq. 3.28; among candidates within :data:`NN_TIE_TOL` of
    the nearest, the first by index), and drop every remaining candidate within
    ``radius`` of that centre. The loop ends because the centre itself is
    always dropped.

    Exact shortcuts keep this fast without changing the result: distances
    from the seeds are computed for blocks of upcoming seeds with one matrix
    product over the remaining candidates only, and the triangle inequality
    (on a metric that is a monotone function of the distance,
    :attr:`~skshapelet.core._distance.Metric.to_metric`) bounds the distances to the
    mean and to the centre from
    the seed's row, so that only candidates that can be nearest to the mean or
    lie within ``radius`` of the centre are evaluated.

    Parameters
    ----------
    candidates : ndarray of shape (n, length, n_dims)
        Normalised candidates of one length and channel subset.
    radius : float
        ``d_max`` of Alg. 5.
    metric : {"euclidean", "manhattan", "angular"}
    rng : numpy.random.RandomState
        Source of the random seed order.
    block_size : int, default=32
        Seeds whose distance rows are computed at once.

    Returns
    -------
    centers : ndarray of int
        Indices of the cluster centres, in the order they were found.

    Examples
    --------
    >>> import numpy as np
    >>> from skshapelet.core._normalization import np_normalize
    >>> up = np_normalize(np.linspace(0, 1, 8)[None, :, None], 2, 0.0)
    >>> cands = np.concatenate([up, 0.98 * up + 0.02 * up[:, ::-1], -up])
    >>> centers = radius_clustering(cands, 0.5, "euclidean", np.random.RandomState(0))
    >>> len(centers), 2 in centers
    (2, True)
    """
    n = len(candidates)
    if n == 0:
        return np.empty(0, dtype=np.intp)
    run = _Alg5(np.asarray(candidates, dtype=np.float64), radius, metric)
    order = rng.permutation(n)
    pos = 0
    while True:
        upcoming = np.flatnonzero(run.alive[order[pos:]])
        if upcoming.size == 0:
            break
        pos += int(upcoming[0])
        run.cluster_block(order[pos + upcoming[:block_size] - upcoming[0]])
    return np.asarray(run.centers, dtype=np.intp)


class _Alg5:
    """One run of Alg. 5: the candidates still outside every cluster, the centres.

    ``cluster_block`` computes the distance rows of a block of upcoming seeds
    over the remaining candidates at once and forms their clusters in order;
    each cluster is one :meth:`_cluster` step (:meth:`_nearest_to_mean` finds
    its centre, :meth:`_within_radius` what the centre absorbs).
    """

    def __init__(self, candidates, radius, metric):
        self.candidates = candidates
        self.radius = radius
        self.metric = metric
        self.n_dims = candidates.shape[2]
        self.alive = np.ones(len(candidates), dtype=bool)
        self.direct = _Direct(candidates, metric)
        self.to_metric = get_metric(metric).to_metric
        self.m_radius = float(self.to_metric(np.float64(radius), self.n_dims))
        self.centers = []

    def cluster_block(self, block):
        """The clusters seeded by the candidates ``block``, in order."""
        # rows over the candidates still alive when the block starts; a
        # candidate that dies later gets an infinite distance in every row
        idx = np.flatnonzero(self.alive)
        rows = group_distances(self.candidates[block], self.candidates[idx],
                               self.metric)
        m_rows = self.to_metric(rows, self.n_dims)
        # a seed with nothing but itself within radius when the block starts
        # stays so (rows only lose entries): if still remaining at its turn,
        # it is its own cluster and centre. Their columns are struck from the
        # rows in one step before the next cluster that reads them.
        near = rows <= self.radius + _SLACK
        own = np.searchsorted(idx, block)
        lonely = (np.count_nonzero(near, axis=1) == 1) & near[np.arange(len(block)),
                                                               own]
        struck = []
        for b, seed in enumerate(block):
            if lonely[b]:
                if self.alive[seed]:
                    self.centers.append(int(seed))
                    self.alive[seed] = False
                    struck.append(own[b])
                continue
            if struck:
                rows[:, struck] = np.inf
                if m_rows is not rows:
                    m_rows[:, struck] = np.inf
                struck = []
            # Alg. 5 keeps taking the first remaining candidate as seed, so a
            # seed that its own centre does not absorb seeds the next cluster.
            while self.alive[seed]:
                self._cluster(seed, idx, rows, m_rows, b)

    def _cluster(self, seed, idx, rows, m_rows, b):
        """One cluster around ``seed`` (row ``b``): its centre and what it drops."""
        row, m_row = rows[b], m_rows[b]
        if np.count_nonzero(row <= self.radius + _SLACK) == 1:
            # isolated seed (nothing else within radius, even allowing for
            # rounding): its cluster is itself, so is its centre
            first = int(np.searchsorted(idx, seed))
            self.centers.append(int(seed))
            self.alive[seed] = False
            rows[:, first] = np.inf
            if m_rows is not rows:
                m_rows[:, first] = np.inf
            return
        first = self._nearest_to_mean(seed, idx, row, m_row)
        center = int(idx[first])
        self.centers.append(center)
        dead = self._within_radius(center, first, idx, m_row)  # holds the centre
        self.alive[idx[dead]] = False
        self.alive[center] = False
        rows[b, first] = np.inf
        rows[:, dead] = np.inf
        if m_rows is not rows:
            m_rows[:, dead] = np.inf

    def _nearest_to_mean(self, seed, idx, row, m_row):
        """Position in ``idx`` of the remaining candidate nearest the cluster mean.

        First the members, then only the candidates whose bound ``|m(seed, t)
        - m(seed, mean)|`` does not exceed the best distance found among the
        members; ties within :data:`NN_TIE_TOL`: the first by index.
        """
        at = np.flatnonzero(row <= self.radius)  # the members, in idx
        ins = idx[at]
        mean = self.candidates[ins].sum(axis=0) / len(ins)  # Eq. 3.28
        d_ins = self.direct(mean, ins)
        to_mean = float(self.to_metric(d_ins[ins == seed][0], self.n_dims))
        best = float(self.to_metric(d_ins.min() + NN_TIE_TOL, self.n_dims))
        hood = np.flatnonzero(np.abs(m_row - to_mean) <= best + _SLACK)
        # row-wise distances: those of members are known already
        known = np.searchsorted(at, hood)
        if known.size and known[-1] < at.size and np.array_equal(at[known], hood):
            d_hood = d_ins[known]
        else:
            d_hood = self.direct(mean, idx[hood])
        return hood[np.flatnonzero(d_hood <= d_hood.min() + NN_TIE_TOL)[0]]

    def _within_radius(self, center, first, idx, m_row):
        """Positions in ``idx`` of the remaining candidates within radius of the centre.

        Only those with ``|m(seed, t) - m(seed, centre)| <= radius`` can be.
        """
        reach = np.flatnonzero(np.abs(m_row - m_row[first])
                               <= self.m_radius + _SLACK)
        d_center = self.direct(self.candidates[center], idx[reach])
        return reach[d_center <= self.radius]
