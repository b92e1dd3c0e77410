"""Radius clustering of shapelet candidates (thesis §3.4.4.2, Alg. 5, Eq. 3.28)."""

from __future__ import annotations

import numpy as np

from ._distance import group_distances

__all__ = ["radius_clustering"]


def radius_clustering(candidates, radius, metric, rng, block_size=32):
    """Prune similar candidates: Alg. 5 of the thesis.

    While candidates are left outside every cluster ("outs"): take the first
    remaining one in a random order as seed, gather every remaining candidate
    within ``radius`` of it, move the centre to the remaining candidate nearest
    to their mean (Eq. 3.28), and drop every remaining candidate within
    ``radius`` of that centre. The loop ends because the centre itself is
    always dropped.

    Two exact shortcuts keep this near-linear: distances from the seeds are
    computed for blocks of upcoming seeds with one matrix product, and since
    the mean of the gathered candidates lies within ``radius`` of the seed, the
    centre lies within ``2 radius`` of it and everything it drops within
    ``3 radius``; the search for the centre and the drop are therefore limited
    to the seed's ``3 radius`` neighbourhood.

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
    >>> from skshapelet._normalize import np_normalize
    >>> up = np_normalize(np.linspace(0, 1, 8)[None, :, None], 2, 0.0)
    >>> cands = np.concatenate([up, 0.98 * up + 0.02 * up[:, ::-1], -up])
    >>> centers = radius_clustering(cands, 0.5, "euclidean", np.random.RandomState(0))
    >>> len(centers), 2 in centers
    (2, True)
    """
    n = len(candidates)
    if n == 0:
        return np.empty(0, dtype=np.intp)
    order = rng.permutation(n)
    alive = np.ones(n, dtype=bool)
    centers = []
    # The angular distance breaks the triangle inequality, so the neighbourhood
    # shortcut is exact only for the euclidean and manhattan metrics.
    reach = 3 * radius if metric in ("euclidean", "manhattan") else np.inf
    pos = 0
    while True:
        upcoming = np.flatnonzero(alive[order[pos:]])
        if upcoming.size == 0:
            break
        pos += int(upcoming[0])
        block = order[pos + upcoming[:block_size] - upcoming[0]]
        rows = group_distances(candidates[block], candidates, metric)
        for seed, row in zip(block, rows):
            # Alg. 5 keeps taking the first remaining candidate as seed, so a
            # seed that its own centre does not absorb seeds the next cluster.
            while alive[seed]:
                hood = np.flatnonzero(alive & (row <= reach))
                ins = hood[row[hood] <= radius]
                mean = candidates[ins].mean(axis=0)  # Eq. 3.28
                d_mean = group_distances(mean[None], candidates[hood], metric)[0]
                center = int(hood[np.argmin(d_mean)])
                centers.append(center)
                d_center = group_distances(candidates[center][None],
                                           candidates[hood], metric)[0]
                alive[hood[d_center <= radius]] = False
                alive[center] = False
    return np.asarray(centers, dtype=np.intp)
