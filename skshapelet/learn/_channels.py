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
other gain by more than :func:`chance_gain`, the gain a split carrying no
information reaches by chance on the episodes (a G-test at the 5 % level):
a gain higher only by chance, as a noise channel can add on a finite set of
episodes, does not admit a channel. The cost after stage 1 depends on the
number of labels, the beam and the channel shortlist, not on ``n``; a later
stage's subset is scored only for the labels that proposed it
(:meth:`ForwardState.users`).

Gains here are each subset's best gain (Alg. 2's for the KDE method, whose
gains bound any threshold's) over the centres that can explain the label.
"""

from __future__ import annotations

import numpy as np
from scipy.stats import chi2

__all__ = ["BEAM_WIDTH", "TOP_CHANNELS", "subset_gains", "chance_gain", "beats",
           "ForwardState"]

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


def chance_gain(n, level=0.95):
    """The gain a split of ``n`` items that carries no information stays below.

    Under independence of the split and the label, ``2 * n * ln(2) * I`` (the
    G statistic of the 2x2 table, with ``I`` the gain in bits, Eq. 3.10) is
    asymptotically chi-squared with one degree of freedom, so an added
    channel that carries no information raises the gain by less than the
    ``level`` quantile of that law over ``2 * n * ln(2)`` with probability
    ``level``. The forward search admits a channel only above this margin.

    Parameters
    ----------
    n : int
        Items (episodes) split.
    level : float, default=0.95

    Returns
    -------
    margin : float

    Examples
    --------
    >>> round(chance_gain(520), 4)
    0.0053
    """
    return float(chi2.ppf(level, 1) / (2.0 * n * np.log(2.0)))


def beats(child, other, margin):
    """Whether a child's gain exceeds ``other`` by more than ``margin``.

    Examples
    --------
    >>> beats(0.50, 0.45, 0.08), beats(0.70, 0.45, 0.08)
    (False, True)
    """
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
    margin : float, default=0.0
        How much a subset's gain must exceed the gains it is compared with
        (see :func:`chance_gain`).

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
                 top_channels=TOP_CHANNELS, max_gains=None, margin=0.0):
        self.margin = float(margin)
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

    def update(self, subsets, gains):
        """Record a stage: ``gains[j, i]`` is the best gain of ``subsets[i]``.

        The first stage holds every single channel (all admitted). In a later
        stage, per label, the proposed subsets whose gain exceeds the gain of
        every beam subset they extend form the next beam, and those whose gain
        also exceeds the best gain of every subset admitted before are
        admitted, both by more than the state's ``margin``.
        """
        subsets = [tuple(s) for s in subsets]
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
            grown, grown_gain = [], []
            for i, s in enumerate(subsets):
                if s not in self.proposed[j]:
                    continue
                parent = max(parents[p] for p in _drop_one(s) if p in parents)
                if beats(g[i], parent, self.margin):
                    grown.append(s)
                    grown_gain.append(g[i])
            # chosen only above every smaller subset; extended when better
            # than the subsets it extends
            best = self.best[j]
            self._admitted[j].update(s for s, v in zip(grown, grown_gain)
                                     if beats(v, best, self.margin))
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

    def users(self, subsets):
        """Per subset of the last :meth:`proposals`, the labels that proposed it.

        Returns a dict of subset to a boolean array of shape ``(n_labels,)``.
        """
        return {tuple(s): np.array([tuple(s) in p for p in self.proposed])
                for s in subsets}

    def admitted(self, j):
        """The subsets whose centres may be chosen for label ``j``, sorted."""
        return sorted(self._admitted[j], key=lambda s: (len(s), s))


def _drop_one(subset):
    return [subset[:i] + subset[i + 1:] for i in range(len(subset))]
