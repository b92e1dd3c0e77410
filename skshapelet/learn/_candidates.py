"""Candidate shapelets (Alg. 4): windows at the extrema, clustered by Alg. 5.

For one candidate length, step 1 cuts the normalised windows centred on the
extrema (for the early rule also ending at them) of every channel
(:func:`skshapelet.learn._extrema.episode_extrema`) of the source episodes;
step 2 drops the windows that are the zero vector on every channel of a
subset; step 3 clusters the rest with Alg. 5
(:func:`skshapelet.learn._clustering.radius_clustering`). The last line of Alg. 4
(the labels a centre can explain) needs the best match distances and is
scored by the search (``skshapelet.learn._search._Scores.add``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..core._normalization import np_normalize
from ._clustering import radius_clustering

__all__ = ["Candidates", "MAX_SUBSET_BLOCKS", "anchor_offsets"]


@dataclass
class Candidates:
    """Cluster centres of one (length, channel subset) group."""

    length: int
    channels: tuple
    values: np.ndarray  # (n, length, n_dims)
    episodes: np.ndarray  # source episode of each centre
    starts: np.ndarray  # source offset of each centre
    n_windows: int
    n_extrema: int
    n_nonzero: int

    def keep_only(self, idx):
        """Keep the centres ``idx`` (indices or a boolean mask), in place."""
        self.values, self.episodes, self.starts = (
            self.values[idx], self.episodes[idx], self.starts[idx])


@dataclass
class _LengthCandidates:
    """Normalised windows at the extrema of every channel, for one length."""

    episodes: np.ndarray  # (n,) source episode
    starts: np.ndarray  # (n,) window start
    values: np.ndarray  # (n, length, n_channels) normalised windows
    found_by: np.ndarray  # (n, n_channels) bool: extremum of that channel
    n_windows: int  # windows of this length in the episodes given
    positions: np.ndarray = None  # (n,) start in the concatenated episodes


@dataclass
class Sources:
    """The source episodes and their extrema in a few flat arrays.

    ``values`` holds the episodes one after another (``offsets`` their starts,
    with the total at the end); every extremum of Alg. 4 step 1 is an
    (``ext_episode``, ``ext_channel``, ``ext_position``) triple, episode by
    episode and channel by channel. Flat arrays cost little to send to a
    joblib worker, unlike thousands of small ones.
    """

    values: np.ndarray
    offsets: np.ndarray
    ext_episode: np.ndarray
    ext_channel: np.ndarray
    ext_position: np.ndarray

    @classmethod
    def pack(cls, episodes, extrema):
        eps, chans, pos = [np.empty(0, np.intp)], [np.empty(0, np.intp)], [
            np.empty(0, np.intp)]
        for i, ext in enumerate(extrema):
            for x, at in enumerate(ext):
                eps.append(np.full(at.size, i))
                chans.append(np.full(at.size, x))
                pos.append(at)
        return cls(np.concatenate(episodes, axis=0),
                   np.concatenate([[0], np.cumsum([len(v) for v in episodes])]
                                  ).astype(np.intp),
                   *(np.concatenate(a).astype(np.intp) for a in (eps, chans, pos)))


def anchor_offsets(length: int, anchors=(0.5,)) -> list:
    """Samples from a window's start to its extremum, for every anchor.

    An anchor is the extremum's place in the window as a fraction of its
    length: 0.5 centres the window on it (Alg. 4, ``length // 2``), 1.0 ends
    the window at it (beyond the thesis: such a shapelet's match is complete,
    and can be confirmed, as soon as the extremum is seen).

    Examples
    --------
    >>> anchor_offsets(16), anchor_offsets(16, (0.5, 0.75, 1.0))
    ([8], [8, 12, 15])
    """
    return [min(int(length) - 1, int(a * int(length))) for a in anchors]


def _length_candidates(sources, length, p, sigma_min, channels=None,
                       normalise=True, anchors=(0.5,)):
    """Alg. 4 step 1 for some channels at once: windows at the extrema.

    Centred on them by default; ``anchors`` places the extremum elsewhere in
    the window too (:func:`anchor_offsets`). Only the windows at an extremum
    of one of ``channels`` are cut, and only those channels of them are
    normalised (Eq. 3.6 treats every channel on its own), so the work grows
    with the channels a task needs (None: every channel). Without
    ``normalise``, ``values`` is None.
    """
    n_channels = sources.values.shape[1]
    channels = np.arange(n_channels) if channels is None else np.asarray(
        channels, dtype=np.intp)
    column = np.full(n_channels, -1, dtype=np.intp)
    column[channels] = np.arange(channels.size)
    on = column[sources.ext_channel] >= 0
    offsets = anchor_offsets(length, anchors)
    eps = np.tile(sources.ext_episode[on], len(offsets))
    chans = np.tile(column[sources.ext_channel[on]], len(offsets))
    lengths = np.diff(sources.offsets)
    position = np.concatenate([sources.ext_position[on] - o for o in offsets])
    starts = np.clip(position, 0, lengths[eps] - length)
    key = sources.offsets[eps] + starts  # position in the concatenated episodes
    uniq, inverse = np.unique(key, return_inverse=True)
    found_by = np.zeros((uniq.size, channels.size), dtype=bool)
    found_by[inverse, chans] = True
    first = np.zeros(uniq.size, dtype=np.intp)
    first[inverse[::-1]] = np.arange(key.size)[::-1]
    values = None
    if normalise:
        windows = sources.values[:, channels][uniq[:, None] + np.arange(length)]
        values = np_normalize(windows, p, _floors(sigma_min, n_channels)[channels])
    return _LengthCandidates(
        episodes=eps[first], starts=starts[first], values=values,
        found_by=found_by, n_windows=int((lengths - length + 1).sum()),
        positions=uniq)


def _floors(sigma_min, n_channels):
    return np.broadcast_to(np.asarray(sigma_min, dtype=np.float64), (n_channels,))


def _channel_planes(sources, lc, length, p, sigma_min, channels, subsets):
    """Normalised windows of every channel, only where a subset needs them.

    Channel ``channels[i]`` is cut at the windows found by an extremum of a
    channel it shares a subset with (single channels: its own extrema).
    Returns per channel ``(index, plane, active)``: the plane's row of every
    window (-1: not cut), the ``(n_cut, length)`` normalised windows and
    whether each window is non-zero there.
    """
    floors = _floors(sigma_min, sources.values.shape[1])
    partners = {x: set() for x in channels}
    for subset in subsets:
        for x in subset:
            partners[x].update(subset)
    column = {c: i for i, c in enumerate(channels)}
    out = {}
    n = lc.found_by.shape[0]
    for x in channels:
        rows = np.flatnonzero(lc.found_by[:, [column[c] for c in sorted(partners[x])]]
                              .any(axis=1))
        plane = np_normalize(sources.values[lc.positions[rows][:, None]
                                            + np.arange(length), x], p, floors[x])
        index = np.full(n, -1, dtype=np.intp)
        index[rows] = np.arange(rows.size)
        active = np.zeros(n, dtype=bool)
        active[rows] = np.any(plane != 0, axis=1)
        out[x] = (index, plane, active)
    return out


def _cluster_group(values, radius, metric, seed):
    if radius > 0 and len(values):
        return radius_clustering(values, radius, metric, np.random.RandomState(seed))
    return np.arange(len(values))


#: Tasks per candidate length in the clustering phase (each cuts and
#: normalises the windows at the extrema of its length once).
MAX_SUBSET_BLOCKS = 4


def length_groups(sources, source_index, length, subsets, seeds, settings,
                   n_windows, source_masks=None):
    """Alg. 4 for one length and some channel subsets: the cluster centres.

    Candidates at the extrema (step 1), without the zero vector (step 2),
    clustered by Alg. 5 with one seed per subset (step 3). ``sources`` are the
    packed source episodes (:class:`Sources`), ``source_index`` their
    indices among all episodes; ``settings`` a :class:`SearchSettings`.
    ``source_masks`` (one boolean array over the sources per subset, or
    None) restricts the sources each subset's candidates are cut from.
    """
    needed = sorted({c for subset in subsets for c in subset})
    column = {c: i for i, c in enumerate(needed)}
    lc = _length_candidates(sources, length, settings.p, settings.sigma_min, needed,
                            normalise=False, anchors=settings.anchors)
    planes = _channel_planes(sources, lc, length, settings.p, settings.sigma_min,
                             needed, subsets)
    groups = []
    for i, (subset, seed) in enumerate(zip(subsets, seeds)):
        mask = lc.found_by[:, [column[c] for c in subset]].any(axis=1)
        if source_masks is not None:
            mask &= source_masks[i][lc.episodes]
        # without the candidates that are the zero vector on every channel
        keep = np.flatnonzero(mask & np.any([planes[x][2] for x in subset], axis=0))
        values = np.stack([planes[x][1][planes[x][0][keep]] for x in subset],
                          axis=2)
        c = Candidates(length, tuple(subset), values,
                       source_index[lc.episodes[keep]], lc.starts[keep],
                       n_windows, int(mask.sum()), int(keep.size))
        c.keep_only(_cluster_group(c.values, settings.cluster_radius,
                                   settings.metric, seed))
        groups.append(c)
    return groups


def with_extra(extrema, extra):
    """Extrema of every channel plus the given positions."""
    if extra is None or not len(extra):
        return extrema
    return [np.union1d(pos, extra).astype(np.intp) for pos in extrema]
