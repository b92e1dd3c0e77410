"""Forward (beam) search over channel subsets: pure functions on gain tables.

Alg. 1 of the thesis scores every channel subset of at most ``max_dims``
channels, ``sum_k C(n, k)`` of them, so its cost grows like ``n**max_dims``
with the number of channels ``n``. The forward search (not in the thesis)
scores, per label, only

1. every single channel (stage 1, ``n`` subsets);
2. then, stage by stage, the best :data:`BEAM_WIDTH` subsets of the previous
   stage extended by one channel among the label's :data:`TOP_CHANNELS` best
   single channels (screened by their own gain).

An extended subset is extended further when its best gain is larger than
the gain of every beam subset it extends, and it is *admitted* (its centres
may be chosen) only when its gain is also larger than that of every smaller
subset admitted before: a channel enters a shapelet only when it adds
information gain. Both comparisons require the child's gain to exceed the
other gain by more than the child's sampling error
(:func:`gain_standard_error`, the delta-method standard error of the
empirical mutual information of the child's split): a gain higher only by
chance, as a noise channel can add on a finite set of episodes, does not
admit a channel. The cost after stage 1 depends on the number of labels,
the beam and the channel shortlist, not on ``n``.

Gains here are each subset's best gain (Alg. 2's for the KDE method, whose
gains bound any threshold's) over the centres that can explain the label.
"""

from __future__ import annotations

import numpy as np

__all__ = ["BEAM_WIDTH", "TOP_CHANNELS", "subset_gains", "gain_standard_error",
           "split_standard_errors", "beats", "ForwardState"]

#: Subsets per label kept at every stage and extended by one channel.
BEAM_WIDTH = 3
#: Channels per label (best single-channel gains) that extend the beam.
TOP_CHANNELS = 6


def subset_gains(gains, possible, subset_index, n_subsets):
    """Best gain per label and subset.

    Parameters
    ----------
    gains : ndarray of shape (n_labels, n_centres)
    possible : ndarray of bool, shape (n_labels, n_centres)
        The centres that can explain each label.
    subset_index : ndarray of int, shape (n_centres,)
        The subset of every centre (an index below ``n_subsets``).
    n_subsets : int

    Returns
    -------
    best : ndarray of shape (n_labels, n_subsets)
        ``-inf`` where a subset has no centre that can explain the label.

    Examples
    --------
    >>> import numpy as np
    >>> gains = np.array([[0.1, 0.4, 0.3]])
    >>> possible = np.array([[True, False, True]])
    >>> subset_gains(gains, possible, np.array([0, 0, 1]), 3)
    array([[ 0.1,  0.3, -inf]])
    """
    best = np.full((gains.shape[0], n_subsets), -np.inf)
    for j in range(gains.shape[0]):
        at = np.flatnonzero(possible[j])
        np.maximum.at(best[j], subset_index[at], gains[j, at])
    return best


def split_standard_errors(n_pos, n):
    """Gain and its standard error for every split of ``n`` items.

    The gain of a split (Eq. 3.10) is the empirical mutual information, in
    bits, of the 2x2 table (side of the split) x (label) with cell
    frequencies ``p_ij``. Its delta-method variance is
    ``(sum_ij p_ij * log2(p_ij / (p_i. * p_.j))**2 - I**2) / n``.

    Parameters
    ----------
    n_pos, n : int
        Positives and items.

    Returns
    -------
    gain, se : ndarray of shape (n_pos + 1, n + 1)
        Entry ``[a, b]`` for a left side of ``b`` items of which ``a`` are
        positive; impossible entries are ``nan``.

    Examples
    --------
    >>> gain, se = split_standard_errors(2, 4)
    >>> float(gain[2, 2]), float(se[2, 2])
    (1.0, 0.0)
    """
    a = np.arange(n_pos + 1, dtype=float)[:, None]
    b = np.arange(n + 1, dtype=float)[None, :]
    ok = (a <= b) & (n_pos - a <= n - b)
    cells = [a, b - a, n_pos - a, (n - b) - (n_pos - a)]  # left+, left-, right+, right-
    side = [b, b, n - b, n - b]
    label = [n_pos, n - n_pos, n_pos, n - n_pos]
    gain = np.zeros(ok.shape)
    second = np.zeros(ok.shape)
    with np.errstate(divide="ignore", invalid="ignore"):
        for c, r, k in zip(cells, side, label):
            term = np.where(c > 0, np.log2(c * n / (r * k)), 0.0)
            gain += c / n * term
            second += c / n * term ** 2
        var = np.maximum(second - gain ** 2, 0.0) / n
    return np.where(ok, gain, np.nan), np.where(ok, np.sqrt(var), np.nan)


def gain_standard_error(gains, n_pos, n, grid=None):
    """Standard errors of gains of splits of ``n`` items with ``n_pos`` positives.

    A gain does not name its split: the standard error is the largest one
    among the splits whose gain equals it (the nearest gain when none does
    within rounding), so the margin is never smaller than the split's own.

    Parameters
    ----------
    gains : array-like of float
        Gains (``-inf`` or ``nan`` entries give ``nan``).
    n_pos, n : int
    grid : tuple of ndarray, optional
        :func:`split_standard_errors` ``(n_pos, n)``, computed if not given.

    Returns
    -------
    se : ndarray of the shape of ``gains``

    Examples
    --------
    A perfect split is certain; a weaker one of the same items is not:

    >>> import numpy as np
    >>> se = gain_standard_error(np.array([1.0, 0.3113]), 4, 8)
    >>> float(se[0]), bool(se[1] > 0.1)
    (0.0, True)
    """
    gain, se = split_standard_errors(n_pos, n) if grid is None else grid
    ok = np.isfinite(gain)
    flat_gain, flat_se = gain[ok], se[ok]
    order = np.argsort(flat_gain, kind="stable")
    flat_gain, flat_se = flat_gain[order], flat_se[order]
    values = np.asarray(gains, dtype=float)
    out = np.full(values.shape, np.nan)
    for idx in zip(*np.nonzero(np.isfinite(values))):
        v = values[idx]
        lo = np.searchsorted(flat_gain, v - 1e-9, side="left")
        hi = np.searchsorted(flat_gain, v + 1e-9, side="right")
        if hi <= lo:  # no split has this gain: the nearest ones
            near = np.abs(flat_gain - v)
            out[idx] = float(np.max(flat_se[near == near.min()]))
        else:
            out[idx] = float(np.max(flat_se[lo:hi]))
    return out


def beats(child, other, child_se):
    """Whether a child's gain exceeds ``other`` by more than its standard error.

    ``child > other + child_se``; a missing (``nan``) error counts as zero.

    Examples
    --------
    >>> beats(0.50, 0.45, 0.08), beats(0.70, 0.45, 0.08)
    (False, True)
    """
    margin = 0.0 if not np.isfinite(child_se) else float(child_se)
    return bool(child > other + margin)


def _ranked(subsets, gains, k):
    """The ``k`` subsets of positive gain with the largest gains, best first."""
    order = sorted((i for i, g in enumerate(gains) if g > 0),
                   key=lambda i: (-gains[i], subsets[i]))
    return [subsets[i] for i in order[:k]]


class ForwardState:
    """Per-label beams of the forward search, stage by stage.

    Feed every stage's best subset gains to :meth:`update`; :meth:`proposals`
    gives the subsets to score next (per label and their union) and
    :meth:`admitted` the subsets whose centres may be chosen for a label.

    Parameters
    ----------
    n_labels : int
    max_dims : int
        Largest subset.
    beam_width, top_channels : int
        See :data:`BEAM_WIDTH` and :data:`TOP_CHANNELS`.
    max_gains : array-like of shape (n_labels,), optional
        The largest gain each label can reach (its episodes split perfectly):
        a label whose best subset reaches it proposes no more subsets.

    Examples
    --------
    Two labels, four channels; label 0 gains from channels 0 and 1 together,
    label 1 only from channel 2 (channel 3 adds nothing to it):

    >>> import numpy as np
    >>> state = ForwardState(2, max_dims=2, beam_width=2, top_channels=2)
    >>> singles = [(0,), (1,), (2,), (3,)]
    >>> state.update(singles, np.array([[0.3, 0.2, 0.0, 0.0],
    ...                                  [0.0, 0.0, 0.5, 0.1]]))
    >>> state.proposals()
    [(0, 1), (2, 3)]
    >>> state.update([(0, 1), (2, 3)], np.array([[0.6, -np.inf],
    ...                                          [0.1, 0.5]]))
    >>> state.admitted(0), state.admitted(1)
    ([(0,), (1,), (2,), (3,), (0, 1)], [(0,), (1,), (2,), (3,)])
    >>> state.proposals()
    []
    """

    def __init__(self, n_labels, max_dims, beam_width=BEAM_WIDTH,
                 top_channels=TOP_CHANNELS, max_gains=None):
        self.max_dims = int(max_dims)
        self.max_gains = (np.full(n_labels, np.inf) if max_gains is None
                          else np.asarray(max_gains, dtype=float))
        self.beam_width = int(beam_width)
        self.top_channels = int(top_channels)
        self.size = 0
        self.channels = [[] for _ in range(n_labels)]
        self.beams = [[] for _ in range(n_labels)]  # (subset, gain)
        self.proposed = [set() for _ in range(n_labels)]
        self._admitted = [set() for _ in range(n_labels)]
        self.best = [-np.inf] * n_labels  # best gain of an admitted subset

    def update(self, subsets, gains, errors=None):
        """Record a stage: ``gains[j, i]`` is the best gain of ``subsets[i]``.

        The first stage holds every single channel (all admitted). In a later
        stage, per label, the proposed subsets whose gain exceeds the gain of
        every beam subset they extend form the next beam, and those whose gain
        also exceeds the best gain of every subset admitted before are
        admitted, both by more than ``errors[j, i]`` (the gain's standard
        error, see :func:`beats`; no margin when ``errors`` is None).
        """
        subsets = [tuple(s) for s in subsets]
        if errors is None:
            errors = np.zeros(np.shape(gains))
        self.size += 1
        for j in range(len(self.beams)):
            g = gains[j]
            if self.size == 1:
                self._admitted[j].update(subsets)
                self.channels[j] = [s[0] for s in _ranked(subsets, g,
                                                          self.top_channels)]
                self.beams[j] = [(s, g[subsets.index(s)])
                                 for s in _ranked(subsets, g, self.beam_width)]
                self.best[j] = float(np.max(g, initial=-np.inf))
                continue
            parents = dict(self.beams[j])
            grown, grown_gain, grown_se = [], [], []
            for i, s in enumerate(subsets):
                if s not in self.proposed[j]:
                    continue
                parent = max(parents[p] for p in _drop_one(s) if p in parents)
                if beats(g[i], parent, errors[j][i]):
                    grown.append(s)
                    grown_gain.append(g[i])
                    grown_se.append(errors[j][i])
            # chosen only above every smaller subset; extended when better
            # than the subsets it extends
            best = self.best[j]
            self._admitted[j].update(
                s for s, v, e in zip(grown, grown_gain, grown_se)
                if beats(v, best, e))
            self.best[j] = max([best] + grown_gain)
            self.beams[j] = [(s, grown_gain[grown.index(s)])
                             for s in _ranked(grown, grown_gain, self.beam_width)]

    def proposals(self):
        """The subsets of the next stage (union over labels, sorted).

        Empty once every beam is empty, reached its label's largest gain or
        ``max_dims`` channels.
        """
        out = set()
        for j, beam in enumerate(self.beams):
            self.proposed[j] = set()
            if (self.size >= self.max_dims
                    or self.best[j] >= self.max_gains[j] * (1 - 1e-9)):
                continue
            for s, _ in beam:
                for c in self.channels[j]:
                    if c not in s:
                        self.proposed[j].add(tuple(sorted(s + (c,))))
            out |= self.proposed[j]
        return sorted(out)

    def admitted(self, j):
        """The subsets whose centres may be chosen for label ``j``, sorted."""
        return sorted(self._admitted[j], key=lambda s: (len(s), s))


def _drop_one(subset):
    return [subset[:i] + subset[i + 1:] for i in range(len(subset))]
