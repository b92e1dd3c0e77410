"""Shapelet search from weakly labelled episodes (thesis Alg. 1).

Numpy/joblib only: the estimator in ``detect/_detector.py`` validates input, resolves
parameters into a :class:`SearchSettings` and calls :func:`learn_shapelets` on
clean arrays; the candidates of Alg. 4 come from ``learn/_candidates.py``.

Work is organised so that the expensive parts are matrix products:

1. candidates (Alg. 4 steps 1-2) and their clustering (Alg. 5) run per
   (length, channel subset) group, in parallel over lengths and blocks of
   subsets; with many episodes the candidates come from a label-stratified
   sample of them (``max_sources``, not in the thesis);
2. optionally (``screen_size``, not in the thesis) every centre is first
   scored on a stratified sample of the episodes, in two rounds (all centres
   on half the sample, the best ``SCREEN_FIRST_ROUND * screen_top_k`` per
   label on all of it), and only the best ``screen_top_k`` per label go on to
   step 3, which reuses their distances to the sample;
3. best match distances of every cluster centre of one length to every
   episode are computed per channel as one matrix product of all normalised
   windows of a block of episodes with all centres using that channel
   (parallel over episode blocks, memory bounded by the block size);
4. thresholds and information gains are vectorised over candidates; the KDE
   method evaluates candidates in decreasing order of their best achievable
   gain (the max-IG gain bounds any threshold's gain) and stops once no
   remaining candidate can win, which gives exactly the result of Alg. 1's
   exhaustive loop over the centres of step 3.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from itertools import combinations
from typing import NamedTuple

import numpy as np
from joblib import delayed, effective_n_jobs

from ..core._distance import BmdPlan, bmd_block, bmd_chunks
from ..core._parallel import one_blas_thread, run_tasks, worker_pool
from ._candidates import (
    MAX_SUBSET_BLOCKS,
    Sources,
    length_groups,
    with_extra,
)
from ._channels import ForwardState, chance_gain, subset_gains
from ._extrema import episode_extrema
from ._thresholds import gain_table, kde_threshold, label_scores, split_gains
from ._thresholds import scoring_method as _scoring_method

__all__ = ["candidate_lengths", "channel_subsets", "learn_shapelets", "Choice",
           "SearchResult", "SearchSettings"]

def candidate_lengths(max_length: int, n_lengths: int) -> list[int]:
    """Shapelet lengths of Eq. 3.14: ``floor(max_length * i / n_lengths)``.

    Examples
    --------
    >>> candidate_lengths(50, 3)
    [16, 33, 50]
    >>> candidate_lengths(5, 4)
    [2, 3, 5]
    """
    lengths = {int(max_length * i // n_lengths) for i in range(1, n_lengths + 1)}
    return sorted(v for v in lengths if v >= 2)


def channel_subsets(n_channels: int, max_dims: int) -> list[tuple[int, ...]]:
    """Non-empty channel subsets of at most ``max_dims`` channels (Alg. 1, l. 5).

    Examples
    --------
    >>> channel_subsets(3, 2)
    [(0,), (1,), (2,), (0, 1), (0, 2), (1, 2)]
    """
    return [c for k in range(1, min(max_dims, n_channels) + 1)
            for c in combinations(range(n_channels), k)]


@dataclass(frozen=True, eq=False)
class SearchSettings:
    """The resolved parameters of one shapelet search (Alg. 1 and its aids).

    Built by the estimator from its (validated) parameters; every stage of
    the search reads what it needs from here instead of a long argument list.

    Attributes
    ----------
    lengths : tuple of int
        Candidate lengths (Eq. 3.14).
    subsets : tuple of tuple of int
        Channel subsets (Alg. 1, l. 5).
    p : float
        Normalisation order of Eq. 3.6 (the metric's, ``Metric.p``).
    sigma_min : ndarray of shape (n_channels,)
        Noise floor of Eq. 3.6 per channel.
    metric : str
        A key of :data:`skshapelet.core._distance.METRIC_TABLE`.
    threshold : "kde", "max_ig" or float
        The threshold method (Alg. 3, Alg. 2 or a fixed delta).
    extrema_window : int or None
        Neighbourhood of the extrema of Alg. 4 step 1 (None: every extremum).
    spread_window : int or None
        Also the extrema of the change of each channel's spread over this
        many samples (:func:`skshapelet.learn._extrema.spread_extrema`; None:
        the thesis's extrema only).
    cluster_radius : float
        Radius of Alg. 5 (0: no clustering).
    max_sources : int or None
        Candidates come from a :func:`stratified_sample` of at most about
        this many episodes (None: from every episode, as in the thesis).
    screen_size : int or None
        Score every centre on a :func:`stratified_sample` of about this many
        episodes first and only the ``screen_top_k`` best per label on all
        episodes (None: every centre on every episode, as in the thesis).
    screen_top_k : int
        Centres per label kept by the screening.
    shortlist : bool
        Also return, per label, the candidates of near-equal gain (see
        :data:`GAIN_TOLERANCE`), Alg. 1's choice first.
    channel_search : {"exhaustive", "forward"}
        ``"exhaustive"`` scores every subset of ``subsets`` (Alg. 1);
        ``"forward"`` starts from ``subsets`` (single channels) and extends
        them one channel at a time up to ``max_dims`` channels
        (:mod:`skshapelet.learn._channels`).
    max_dims : int
        Largest subset of the forward search.
    anchors : tuple of float
        Where candidate windows hold their extremum, as fractions of their
        length (:func:`skshapelet.learn._candidates.anchor_offsets`); the
        thesis centres them, ``(0.5,)``.
    n_jobs : int or None
        joblib workers.
    verbose : int
        Progress output (see :mod:`skshapelet.core._progress`).

    Examples
    --------
    >>> import numpy as np
    >>> s = SearchSettings(lengths=[8, 16], subsets=[(0,), (1,), (0, 1)], p=2,
    ...                    sigma_min=np.array([0.1, 0.1]), metric="euclidean",
    ...                    threshold="kde", extrema_window=None,
    ...                    cluster_radius=0.5)
    >>> s.lengths, s.screen_size is None, s.shortlist
    ((8, 16), True, False)
    """

    lengths: tuple
    subsets: tuple
    p: float
    sigma_min: np.ndarray
    metric: str
    threshold: str | float
    extrema_window: int | None
    cluster_radius: float
    max_sources: int | None = None
    screen_size: int | None = None
    screen_top_k: int = 256
    shortlist: bool = False
    channel_search: str = "exhaustive"
    max_dims: int = 1
    anchors: tuple = (0.5,)
    spread_window: int | None = None
    n_jobs: int | None = None
    verbose: int = 0

    def with_channel_search(self, channel_search, max_dims):
        """These settings for ``channel_search`` up to ``max_dims`` channels.

        The subsets are rebuilt from the channel count of ``sigma_min``: all of
        at most ``max_dims`` channels (exhaustive) or the single channels the
        forward search starts from.
        """
        n_channels = len(self.sigma_min)
        return replace(self, channel_search=channel_search, max_dims=int(max_dims),
                       subsets=channel_subsets(n_channels, max_dims
                                               if channel_search == "exhaustive"
                                               else 1))

    def __post_init__(self):
        object.__setattr__(self, "lengths", tuple(int(v) for v in self.lengths))
        object.__setattr__(self, "subsets",
                           tuple(tuple(int(c) for c in s) for s in self.subsets))


class Choice(NamedTuple):
    """A scored candidate: centre ``index`` of candidate group ``group``.

    A tuple, so ``g, k, delta, ig, q = choice`` works as well.
    """

    group: int
    index: int
    delta: float
    info_gain: float
    quality: float


@dataclass(frozen=True, eq=False)
class SearchResult:
    """What :func:`learn_shapelets` found.

    Attributes
    ----------
    best : dict of str to Choice
        Alg. 1's choice per label (labels without a separating candidate are
        missing). The estimator's detection-aware and timed selections
        replace entries of this dictionary.
    groups : list of Candidates
        The candidate groups a :class:`Choice` refers to.
    n_candidates : dict of str to int
        Candidates after each pruning stage.
    pools : dict of str to list of Choice
        Per label, the wider pool of near-best candidates
        (:meth:`_Scores.pool`), best first.
    shortlists : dict of str to list of Choice
        Per label, the candidates of near-equal gain, ``best`` first (empty
        unless :attr:`SearchSettings.shortlist`).
    """

    best: dict
    groups: list
    n_candidates: dict
    pools: dict
    shortlists: dict = field(default_factory=dict)


#: Centres whose best match distances are computed together (one plan); their
#: rows are scored and dropped before the next unit, so that the full
#: (centres x episodes) matrix is never held in memory.
UNIT_CENTRES = 16384


def _units(cand_groups):
    """Consecutive groups of one length with at most UNIT_CENTRES centres."""
    units, cur, size = [], [], 0
    for g, c in enumerate(cand_groups):
        if not len(c.values):
            continue
        if cur and (cand_groups[cur[0]].length != c.length
                    or size + len(c.values) > UNIT_CENTRES):
            units.append(cur)
            cur, size = [], 0
        cur.append(g)
        size += len(c.values)
    if cur:
        units.append(cur)
    return units


def _stream_bmd(episodes, cand_groups, settings, consume):
    """Best match distances of every centre to every episode, unit by unit.

    ``consume(start, rows)`` receives the float32 rows ``(n_centres_unit,
    n_episodes)`` of the centres ``start:start + n_centres_unit``. Each unit's
    :class:`BmdPlan` shares the distinct shapelet channels of its groups; the
    episodes are cut into the chunks of :func:`bmd_chunks`, which depend on
    the episodes alone: every task computes the products that a sequential
    run computes, so the rows are the same bits whatever ``n_jobs``.
    """
    n_ep = len(episodes)
    p, sigma_min, n_jobs = settings.p, settings.sigma_min, settings.n_jobs
    offsets = np.concatenate([[0], np.cumsum([len(c.values) for c in cand_groups])])
    units = _units(cand_groups)
    chunks = {}
    for unit in units:
        length = cand_groups[unit[0]].length
        if length not in chunks:
            chunks[length] = bmd_chunks(episodes, length)

    def tasks():
        for unit in units:
            plan = BmdPlan([(cand_groups[g].channels, cand_groups[g].values)
                            for g in unit], settings.metric, np.float32)
            length = cand_groups[unit[0]].length
            for a, b in chunks[length]:
                yield delayed(bmd_block)(episodes[a:b], plan, length, p, sigma_min)

    results = run_tasks(tasks(), n_jobs=n_jobs, verbose=settings.verbose,
                        generator=True,
                        desc="best match distances", n_episodes=n_ep,
                        total=sum(len(chunks[cand_groups[u[0]].length])
                                  for u in units))
    for unit in units:
        start, stop = offsets[unit[0]], offsets[unit[-1] + 1]
        rows = np.empty((stop - start, n_ep), dtype=np.float32)
        for a, b in chunks[cand_groups[unit[0]].length]:
            res = next(results)
            for g, r in zip(unit, res):
                rows[offsets[g] - start:offsets[g + 1] - start, a:b] = r
        consume(int(start), rows)


def _candidate_row(episodes, group, k, settings):
    """Best match distances of one centre to every episode (float32)."""
    plan = BmdPlan([(group.channels, group.values[k:k + 1])], settings.metric,
                   np.float32)
    return bmd_block(episodes, plan, group.length, settings.p,
                     settings.sigma_min)[0][0]


#: Candidates whose scores are computed at once (bounds the temporaries) ...
SELECT_CHUNK = 2048
#: ... and at most this many (candidate, episode) pairs per chunk, so that the
#: temporaries of the sort-based scoring stay small with many episodes.
SELECT_CHUNK_PAIRS = 2**21


#: Shortlist of Alg. 1 (``shortlist=True``, for the detection-aware choice of
#: :mod:`skshapelet.learn._refine`): the candidates whose gain is at least
#: ``(1 - GAIN_TOLERANCE)`` times the best gain of their label ...
GAIN_TOLERANCE = 0.05
#: ... at most this many, best first (Alg. 1's order) ...
SHORTLIST_SIZE = 8
#: ... and, for KDE-delta, at most this many KDE thresholds computed beyond
#: those the exact Alg. 1 choice needs.
SHORTLIST_EXTRA_KDE = 16
#: The wider pool searched for distinct alternatives and, with timed labels,
#: for the candidates that match the given times: gain (the max-IG gain for
#: KDE-delta) at least ``(1 - POOL_TOLERANCE)`` times the label's best ...
POOL_TOLERANCE = 0.2
#: ... at most this many, by decreasing gain.
POOL_SIZE = 256


def _decide(idx, delta, ig, q, rows, y, threshold, shortlist=False):
    """Alg. 1's rule among the candidates ``idx`` of one label.

    Returns the index, delta, ig and q of the first candidate (in candidate
    order) with the lexicographically largest ``(ig, q)`` among those that beat
    the initial ``(0, 0)``; None when no candidate does. ``rows(idx)`` gives
    the best match distances (KDE method only, whose ``ig`` is the max-IG gain
    that bounds any threshold's gain). With ``shortlist``, returns the list of
    candidates of near-equal gain instead (see :data:`GAIN_TOLERANCE`), Alg.
    1's choice first; an empty list when no candidate beats ``(0, 0)``.
    """
    if idx.size == 0:
        return [] if shortlist else None
    if threshold == "kde":
        return _select_kde(rows, idx, y, ig, shortlist)
    ok = (ig > 0) | ((ig == 0) & (q > 0))
    if not ok.any():
        return [] if shortlist else None
    # lexicographic max of (ig, q), first in candidate order on ties
    order = np.lexsort((np.arange(idx.size), -q, -ig))
    if not shortlist:
        best = order[0]
        return int(idx[best]), float(delta[best]), float(ig[best]), float(q[best])
    order = order[ok[order]]
    near = order[ig[order] >= (1.0 - GAIN_TOLERANCE) * ig[order[0]]]
    return [(int(idx[k]), float(delta[k]), float(ig[k]), float(q[k]))
            for k in near[:SHORTLIST_SIZE]]


#: KDE method: best match distances kept per label for the candidates with
#: the largest max-IG bounds (the order in which Alg. 3 evaluates them); a
#: candidate further down is recomputed.
KDE_KEEP_ROWS = 256


#: Forward channel search with the KDE method: centres per subset and label
#: whose KDE gain is computed to rank the subset (best bounds first).
SUBSET_KDE_EVALS = 8


class _Scores:
    """Alg. 1's scores of all candidates, fed rows of best match distances.

    ``add(start, rows)`` scores the candidates ``start:start + len(rows)`` for
    every label; ``select(row_of)`` applies the selection rule (``row_of(i)``
    recomputes candidate ``i``'s distances when the KDE method needs a row it
    did not keep).
    """

    def __init__(self, n_candidates, membership, cluster_radius, threshold,
                 allowed=None):
        self.membership = membership
        self.allowed = allowed
        self.radius = cluster_radius
        self.threshold = threshold
        self.method = _scoring_method(threshold)
        n_labels, n_ep = membership.shape
        self.tables = [gain_table(int(m.sum()), n_ep) for m in membership]
        self.possible = np.zeros((n_labels, n_candidates), dtype=bool)
        self.scores = np.zeros((3, n_labels, n_candidates))
        self.ind = membership.T.astype(np.float32)
        # KDE: per label, kept candidate indices, their bounds and rows
        self.kept = [(np.empty(0, np.intp), np.empty(0), np.empty((0, n_ep),
                                                                  np.float32))
                     for _ in range(n_labels)]

    def add(self, start, rows):
        step = max(16, min(SELECT_CHUNK, SELECT_CHUNK_PAIRS // max(1, rows.shape[1])))
        for a in range(0, len(rows), step):
            block = rows[a:a + step]
            d = np.asarray(block, dtype=np.float64)
            sl = slice(start + a, start + a + len(d))
            # Alg. 4, last line: the labels a centre can explain are those of
            # the episodes it matches within the cluster radius.
            if self.radius > 0:
                self.possible[:, sl] = ((d <= self.radius).astype(np.float32)
                                        @ self.ind).T > 0
            else:
                self.possible[:, sl] = True
            if self.allowed is not None:
                self.possible[:, sl] &= self.allowed[:, sl]
            self.scores[:, :, sl] = label_scores(d, self.membership, self.method,
                                                 self.tables)
            if self.threshold == "kde":
                self._keep(start + a, block, sl)

    def _keep(self, start, block, sl):
        for j, (idx, bound, kept) in enumerate(self.kept):
            new = np.flatnonzero(self.possible[j, sl])
            new_bound = self.scores[1, j, sl][new]
            if idx.size >= KDE_KEEP_ROWS:
                new = new[new_bound >= bound.min()]
                new_bound = self.scores[1, j, sl][new]
            if not new.size:
                continue
            all_idx = np.concatenate([idx, start + new])
            all_bound = np.concatenate([bound, new_bound])
            order = np.lexsort((all_idx, -all_bound))[:KDE_KEEP_ROWS]
            all_rows = np.concatenate([kept, block[new]])
            self.kept[j] = (all_idx[order], all_bound[order], all_rows[order])

    @classmethod
    def merged(cls, parts):
        """The scores of several candidate lists, one after the other."""
        first = parts[0]
        out = cls.__new__(cls)
        out.membership, out.radius = first.membership, first.radius
        out.threshold, out.method = first.threshold, first.method
        out.allowed = None
        out.tables, out.ind = first.tables, first.ind
        out.possible = np.concatenate([s.possible for s in parts], axis=1)
        out.scores = np.concatenate([s.scores for s in parts], axis=2)
        offsets = np.cumsum([0] + [s.possible.shape[1] for s in parts])
        out.kept = [tuple(np.concatenate(a) for a in zip(*(
            (s.kept[j][0] + off, s.kept[j][1], s.kept[j][2])
            for s, off in zip(parts, offsets))))
            for j in range(first.membership.shape[0])]
        return out

    def kde_subset_gains(self, subset_of, bounds):
        """Per label, each subset's best KDE gain among its kept centres.

        ``bounds`` are the subsets' best max-IG gains (which bound the KDE
        gains); a subset without a kept centre gets ``-inf``. The kept centres
        of a label are evaluated by decreasing bound, a subset's only while
        their bound can still beat its best KDE gain, at most
        :data:`SUBSET_KDE_EVALS` per subset.
        """
        out = np.full(bounds.shape, -np.inf)
        for j, (idx, bound, rows) in enumerate(self.kept):
            count = np.zeros(bounds.shape[1], np.intp)
            for i, b, row in zip(idx, bound, rows):
                s = subset_of[i]
                if count[s] >= SUBSET_KDE_EVALS or b <= out[j, s]:
                    continue
                count[s] += 1
                _, ig, q = kde_threshold(row, self.membership[j])
                if ig > 0 or (ig == 0 and q > 0):
                    out[j, s] = max(out[j, s], ig)
        return out

    def drop_impossible(self):
        """Keep (KDE method) only the rows of possible candidates, best first."""
        for j, (idx, bound, rows) in enumerate(self.kept):
            ok = self.possible[j, idx]
            idx, bound, rows = idx[ok], bound[ok], rows[ok]
            order = np.lexsort((idx, -bound))[:KDE_KEEP_ROWS]
            self.kept[j] = (idx[order], bound[order], rows[order])

    def pool(self, j):
        """Candidates of label ``j`` of near-best gain, best first.

        Returns ``(index, delta, gain, quality)`` tuples of the candidates
        whose gain is at least ``(1 - POOL_TOLERANCE)`` times the best (the
        method's gains; Alg. 2's max-IG gains and thresholds for KDE-delta).
        """
        idx = np.flatnonzero(self.possible[j])
        if not idx.size:
            return []
        delta, ig, q = (s[j, idx] for s in self.scores)
        order = np.lexsort((idx, -q, -ig))
        top = ig[order[0]]
        if not top > 0:
            return []
        order = order[ig[order] >= (1.0 - POOL_TOLERANCE) * top][:POOL_SIZE]
        return [(int(idx[k]), float(delta[k]), float(ig[k]), float(q[k]))
                for k in order]

    def select(self, row_of, shortlist=False):
        best = []
        for j in range(self.membership.shape[0]):
            idx = np.flatnonzero(self.possible[j])
            lookup = dict(zip(self.kept[j][0].tolist(), self.kept[j][2]))

            def rows(i, kept_only=False, lookup=lookup):
                if i in lookup:
                    return lookup[i]
                return None if kept_only else row_of(i)

            best.append(_decide(idx, *(s[j, idx] for s in self.scores), rows,
                                self.membership[j], self.threshold, shortlist))
        return best


def _select_kde(rows, idx, y, bound, shortlist=False):
    """KDE-delta selection; ``bound`` (the max-IG gain) bounds any delta's gain.

    Candidates are evaluated in decreasing order of the bound; once it falls
    below the best gain found no later candidate can win, which gives exactly
    the result of Alg. 1's exhaustive loop. ``rows(i)`` returns candidate
    ``i``'s best match distances (``rows(i, True)``: None unless they are at
    hand). With ``shortlist``, the evaluation goes on while the bound reaches
    ``(1 - GAIN_TOLERANCE)`` times the best gain (for at most
    :data:`SHORTLIST_EXTRA_KDE` more candidates whose distances are at hand)
    and the near-equal candidates are returned, best first.
    """
    best = None  # (ig, q, position, delta)
    found = []
    extra = 0
    for pos in np.lexsort((np.arange(len(idx)), -bound)):
        if best is not None and bound[pos] < best[0]:
            if not shortlist or bound[pos] < (1.0 - GAIN_TOLERANCE) * best[0]:
                break
            extra += 1
            if extra > SHORTLIST_EXTRA_KDE:
                break
        if extra:
            # beyond Alg. 1's own choice: only candidates whose distances are
            # kept (no recomputation for the shortlist)
            row = rows(idx[pos], True)
            if row is None:
                continue
        else:
            row = rows(idx[pos])
        delta, ig, q = kde_threshold(row, y)
        if not (ig > 0 or (ig == 0 and q > 0)):
            continue
        found.append((ig, q, pos, delta))
        key = (ig, q, -pos)
        if best is None or key > (best[0], best[1], -best[2]):
            best = (ig, q, pos, delta)
    if shortlist:
        if best is None:
            return []
        found.sort(key=lambda f: (-f[0], -f[1], f[2]))
        return [(int(idx[pos]), float(delta), float(ig), float(q))
                for ig, q, pos, delta in found
                if ig >= (1.0 - GAIN_TOLERANCE) * best[0]][:SHORTLIST_SIZE]
    if best is None:
        return None
    ig, q, pos, delta = best
    return int(idx[pos]), float(delta), float(ig), float(q)


def stratified_sample(membership, size, rng, min_per_class=16):
    """Indices of at most about ``size`` episodes that keep every label learnable.

    For every label (rarest first) the sample holds at least
    ``min(n_rare, max(min_per_class, size * n_rare // n))`` episodes of the
    label's rarer class (present or absent) and ``min(n_common,
    max(min_per_class, size - that))`` of the other, drawn in one random
    order; the rest of the sample is filled from the same order. Only the label
    sets are used.

    Examples
    --------
    >>> import numpy as np
    >>> membership = np.zeros((1, 100), dtype=bool)
    >>> membership[0, :5] = True  # a rare label
    >>> idx = stratified_sample(membership, 20, np.random.RandomState(0), 4)
    >>> len(idx), int(membership[0, idx].sum())
    (20, 4)
    """
    n = membership.shape[1]
    if size is None or size >= n:
        return np.arange(n)
    order = rng.permutation(n)
    chosen = np.zeros(n, dtype=bool)
    for row in membership[np.argsort(membership.sum(axis=1), kind="stable")]:
        rare, common = (row, ~row) if 2 * row.sum() <= n else (~row, row)
        n_rare, n_common = int(rare.sum()), int(common.sum())
        need_rare = min(n_rare, max(min_per_class, size * n_rare // n))
        need_common = min(n_common, max(min_per_class, size - need_rare))
        for cls, need in ((rare, need_rare), (common, need_common)):
            members = order[cls[order]]
            missing = need - int(chosen[members].sum())
            if missing > 0:
                chosen[members[~chosen[members]][:missing]] = True
    rest = order[~chosen[order]][:max(0, size - int(chosen.sum()))]
    chosen[rest] = True
    return np.flatnonzero(chosen)


#: The screening runs in two rounds: every centre on half of the screening
#: sample, then the ``SCREEN_FIRST_ROUND * top_k`` best per label on the whole
#: sample, of which the ``top_k`` best per label are kept (None: one round).
SCREEN_FIRST_ROUND = 4
#: Positives and negatives per label at least in the first round's half.
SCREEN_FIRST_MIN_PER_CLASS = 8


def _stream_scores(episodes, cand_groups, membership, cols, known, settings,
                   keep_rows=False, uses=None):
    """Alg. 1's scores of every centre on the episodes ``cols`` (sorted).

    The centres are scored by ``settings.threshold`` (a threshold method, or
    :func:`_scoring_method`'s for the screening).

    ``known`` is None or ``(known_cols, known_rows)``: best match distances
    already computed for the episodes ``known_cols`` (a sorted subset of
    ``cols``), one float32 row per centre; only the other episodes are
    streamed. Returns the :class:`_Scores` and, with ``keep_rows``, the rows
    ``(n_centres, len(cols))``. ``uses`` (see :func:`_label_uses`) limits the
    labels each centre is scored for.
    """
    n = int(sum(len(c.values) for c in cand_groups))
    known_cols, known_rows = known if known is not None else (
        np.empty(0, np.intp), np.empty((n, 0), np.float32))
    new = np.setdiff1d(cols, known_cols)
    at_new, at_known = np.searchsorted(cols, new), np.searchsorted(cols, known_cols)
    scores = _Scores(n, membership[:, cols], settings.cluster_radius,
                     settings.threshold, _label_uses(uses, cand_groups))
    saved = np.empty((n, len(cols)), dtype=np.float32) if keep_rows else None

    def consume(start, rows):
        stop = start + len(rows)
        if known_cols.size:
            full = np.empty((len(rows), len(cols)), dtype=np.float32)
            full[:, at_known] = known_rows[start:stop]
            full[:, at_new] = rows
        else:
            full = rows
        if saved is not None:
            saved[start:stop] = full
        scores.add(start, full)

    _stream_bmd([episodes[i] for i in new], cand_groups, settings, consume)
    return scores, saved


def _keep_centres(cand_groups, kept):
    """Keep the global centre indices ``kept`` (sorted) of every group."""
    offsets = np.cumsum([0] + [len(c.values) for c in cand_groups])
    for c, a, b in zip(cand_groups, offsets[:-1], offsets[1:]):
        c.keep_only(kept[(kept >= a) & (kept < b)] - a)


def _label_uses(uses, cand_groups):
    """Which labels may use each centre: ``(n_labels, n_centres)`` or None.

    ``uses`` maps a channel subset to the labels (a boolean row) that may
    choose its centres; None lets every label use every centre.

    Examples
    --------
    >>> import numpy as np
    >>> from types import SimpleNamespace as G
    >>> groups = [G(channels=(0,), values=np.zeros((2, 4, 1))),
    ...           G(channels=(0, 1), values=np.zeros((1, 4, 2)))]
    >>> uses = {(0,): np.array([True, True]), (0, 1): np.array([False, True])}
    >>> _label_uses(uses, groups).astype(int)
    array([[1, 1, 0],
           [1, 1, 1]])
    """
    if uses is None:
        return None
    n_labels = len(next(iter(uses.values())))
    return np.concatenate([np.repeat(uses[c.channels][:, None], len(c.values), 1)
                           for c in cand_groups]
                          + [np.zeros((n_labels, 0), dtype=bool)], axis=1)


def _screen(episodes, cand_groups, membership, settings, sample, random_state,
            uses=None):
    """Keep the centres worth scoring on every episode: the screening pass.

    Every centre is scored on the episodes ``sample`` only (best match
    distances to those episodes, Alg. 2 gains for the KDE method, the
    method's own gains otherwise); per label the ``top_k =
    settings.screen_top_k`` best by (gain, quality) among the centres that
    can explain it are kept. A centre can
    always explain the labels of its own source episode. With
    :data:`SCREEN_FIRST_ROUND`, a first round scores every centre on a
    stratified half of the sample and passes the ``SCREEN_FIRST_ROUND *
    top_k`` best per label on to the whole sample.

    Modifies ``cand_groups`` in place and returns ``(sample, rows)``: the best
    match distances of the kept centres to the sample, reused by the final
    pass.

    A label ranks only the centres it may use (``uses``, see
    :func:`_label_uses`).
    """
    top_k = settings.screen_top_k
    rounds = [(sample, top_k)]
    if SCREEN_FIRST_ROUND is not None:
        half = sample[stratified_sample(membership[:, sample], len(sample) // 2,
                                        random_state, SCREEN_FIRST_MIN_PER_CLASS)]
        if half.size < sample.size:
            rounds.insert(0, (half, SCREEN_FIRST_ROUND * top_k))
    scoring = replace(settings, threshold=_scoring_method(settings.threshold))
    known = None
    for cols, k in rounds:
        source_of = np.concatenate([c.episodes for c in cand_groups])
        scores, rows = _stream_scores(episodes, cand_groups, membership, cols,
                                      known, scoring, keep_rows=True, uses=uses)
        possible = scores.possible | membership[:, source_of]
        if scores.allowed is not None:
            possible &= scores.allowed
        keep = np.zeros(len(source_of), dtype=bool)
        for ranking in screen_rankings(scores.scores, possible):
            keep[ranking[:k]] = True
        kept = np.flatnonzero(keep)
        _keep_centres(cand_groups, kept)
        known = (cols, rows[kept])
    return known


def screen_rankings(scores, possible):
    """Per label, the centres that can explain it, best first.

    ``scores`` is ``(3, n_labels, n_centres)`` (delta, gain, quality); the
    order is by gain, then quality, then index (Alg. 1's preference).

    Examples
    --------
    >>> import numpy as np
    >>> scores = np.zeros((3, 1, 4))
    >>> scores[1, 0] = [0.2, 0.5, 0.5, 0.9]
    >>> scores[2, 0] = [0.0, 0.1, 0.3, 0.0]
    >>> screen_rankings(scores, np.array([[True, True, True, False]]))[0]
    array([2, 1, 0])
    """
    rankings = []
    for j in range(possible.shape[0]):
        idx = np.flatnonzero(possible[j])
        ig, q = scores[1, j, idx], scores[2, j, idx]
        rankings.append(idx[np.lexsort((idx, -q, -ig))])
    return rankings


def learn_shapelets(episodes, label_sets, labels, settings, *, random_state,
                    extra_positions=None):
    """Alg. 1: the best shapelet and its threshold for every label.

    Parameters
    ----------
    episodes : list of ndarray of shape (n_samples_i, n_channels)
        Training episodes, each at least ``max(settings.lengths)`` samples long.
    label_sets : list of frozenset
        Weak labels of every episode.
    labels : list of str
        Labels to learn (each in some but not all episodes).
    settings : SearchSettings
        The search's parameters.
    random_state : numpy.random.RandomState
        Seeds of the clustering and the samples, drawn in a fixed order (the
        result does not depend on ``settings.n_jobs``).
    extra_positions : dict of int to ndarray, optional
        Sample positions of given event times per episode (partial
        supervision): candidates are also centred there, on every channel.

    Returns
    -------
    result : SearchResult
        The choice per label, the candidate groups it refers to, the pools,
        the shortlists (with ``settings.shortlist``) and the candidate counts.
    """
    # The kernels call BLAS on many small products, and several processes
    # share the cores: one BLAS thread per worker, parallelism from joblib
    # (and one thread count, so one rounding, whatever n_jobs).
    with one_blas_thread(), \
            worker_pool(settings.n_jobs, len(episodes)):
        return _learn(episodes, label_sets, labels, settings, random_state,
                      extra_positions or {})


def _candidate_groups(episodes, membership, settings, random_state,
                      extra_positions, prepared=None, seeds=None, uses=None):
    """Alg. 4 and 5 on every (length, channel subset): the candidate groups.

    One task per length and block of channel subsets; each task cuts its own
    candidates, so only the source episodes travel to the workers and only
    the centres come back (interleaved blocks: the subsets grow in size along
    the list; at most :data:`MAX_SUBSET_BLOCKS` per length, as every task
    holds its length's windows). ``prepared`` (from :func:`_prepare_sources`)
    and ``seeds`` (one per length and subset) are drawn here when not given.
    With ``uses`` (see :func:`_label_uses`), a subset's candidates are cut
    only from the source episodes that hold a label which uses it.
    """
    lengths, subsets = settings.lengths, settings.subsets
    # Alg. 4 step 3 / Alg. 5, one seed per group drawn up front so that the
    # result does not depend on n_jobs
    if seeds is None:
        seeds = random_state.randint(np.iinfo(np.int32).max,
                                     size=(len(lengths), len(subsets)))
    if prepared is None:
        prepared = _prepare_sources(episodes, membership, settings, random_state,
                                    extra_positions)
    src, sources, n_windows = prepared
    masks = None
    if uses is not None:
        masks = [(uses[s][:, None] & membership[:, src]).any(axis=0)
                 for s in subsets]
    n_blocks = min(effective_n_jobs(settings.n_jobs), MAX_SUBSET_BLOCKS,
                   len(subsets))
    tasks = [(li, np.arange(b, len(subsets), n_blocks))
             for li in range(len(lengths)) for b in range(n_blocks)]
    results = run_tasks(
        (delayed(length_groups)(
            sources, src, lengths[li], [subsets[j] for j in idx],
            seeds[li, idx], settings, n_windows[li],
            None if masks is None else [masks[j] for j in idx])
         for li, idx in tasks), n_jobs=settings.n_jobs, verbose=settings.verbose,
        desc="candidates and clustering", total=len(tasks), n_episodes=len(src))
    slots = {}
    for (li, idx), groups in zip(tasks, results):
        slots.update({(li, int(j)): c for j, c in zip(idx, groups)})
    return [slots[key] for key in sorted(slots)]


def _prepare_sources(episodes, membership, settings, random_state,
                     extra_positions):
    """The candidate source episodes (a stratified sample), packed with extrema.

    Returns ``(src, sources, n_windows)``: the sources' indices, the packed
    :class:`Sources` and the number of windows of every length.
    """
    src = stratified_sample(membership, settings.max_sources, random_state)
    if extra_positions:  # episodes with given event times are always sources
        src = np.union1d(src, list(extra_positions)).astype(np.intp)
    sources = Sources.pack([episodes[i] for i in src], [
        with_extra(episode_extrema(episodes[i], settings.extrema_window,
                                   settings.spread_window),
                   extra_positions.get(int(i))) for i in src])
    n_windows = [int(sum(len(v) - length + 1 for v in episodes))
                 for length in settings.lengths]
    return src, sources, n_windows


def _learn(episodes, label_sets, labels, settings, random_state, extra_positions):
    membership = np.array([[lab in s for s in label_sets] for lab in labels],
                          dtype=bool).reshape(len(labels), len(episodes))
    if settings.channel_search == "forward":
        return _learn_forward(episodes, membership, labels, settings, random_state,
                              extra_positions)
    cand_groups = _candidate_groups(episodes, membership, settings, random_state,
                                    extra_positions)
    n_candidates = _counts(cand_groups)
    sample = None
    if _screens(settings, episodes, cand_groups):
        sample = stratified_sample(membership, settings.screen_size, random_state)
    scores = _score_groups(episodes, cand_groups, membership, settings, sample,
                           random_state)
    n_candidates["screened"] = int(sum(len(c.values) for c in cand_groups))
    return _choices(scores, episodes, cand_groups, labels, settings, n_candidates)


def _screens(settings, episodes, cand_groups):
    """Whether the screening pass runs (see :attr:`SearchSettings.screen_size`)."""
    return (settings.screen_size is not None and len(episodes) > settings.screen_size
            and any(len(c.values) for c in cand_groups))


def _counts(cand_groups):
    """Candidates after Alg. 4's steps and Alg. 5 (before the screening)."""
    return {"windows": int(sum(c.n_windows for c in cand_groups)),
            "extrema": int(sum(c.n_extrema for c in cand_groups)),
            "nonzero": int(sum(c.n_nonzero for c in cand_groups)),
            "clusters": int(sum(len(c.values) for c in cand_groups))}


def _score_groups(episodes, cand_groups, membership, settings, sample,
                  random_state, uses=None):
    """The screening pass on ``sample`` (if not None), then scores on all episodes.

    Keeps only the screened centres in ``cand_groups`` (in place).
    """
    known = None
    if sample is not None:
        known = _screen(episodes, cand_groups, membership, settings, sample,
                        random_state, uses)
    # the screening sample's distances are known: only the rest is computed
    scores, _ = _stream_scores(episodes, cand_groups, membership,
                               np.arange(len(episodes)), known, settings,
                               uses=uses)
    return scores


def _subset_seeds(base, n_lengths, subsets):
    """Alg. 5 seeds of the forward search per (length, subset).

    Each is a function of ``base`` and the group: the forward search scores
    subsets stage by stage, and a subset's seed does not depend on the stage
    or on the other subsets scored with it.
    """
    return np.array([[np.random.SeedSequence([base, li, *s]).generate_state(1)[0]
                      for s in subsets] for li in range(n_lengths)],
                    dtype=np.int64)


def _learn_forward(episodes, membership, labels, settings, random_state,
                   extra_positions):
    """Alg. 1 on the channel subsets of a forward (beam) search.

    Stage 1 scores every subset of ``settings.subsets`` (single channels),
    every later stage the extensions proposed by
    :class:`~skshapelet.learn._channels.ForwardState`; each stage is a full
    candidate search (Alg. 4, 5, screening, scores on all episodes) on its
    subsets, from the same source episodes and screening sample. After stage
    1 a subset serves only the labels that proposed it: its candidates are
    cut from the source episodes holding one of them, and only they rank and
    may choose its centres (``uses``). A label's choice is made among the
    centres of the subsets admitted for it.
    """
    base = int(random_state.randint(np.iinfo(np.int32).max))
    prepared = _prepare_sources(episodes, membership, settings, random_state,
                                extra_positions)
    sample = None
    if settings.screen_size is not None and len(episodes) > settings.screen_size:
        sample = stratified_sample(membership, settings.screen_size, random_state)
    n_pos, n_ep = membership.sum(axis=1), membership.shape[1]
    # the gain of a perfect split bounds every gain of a label
    perfect = [float(split_gains(None, np.array([k]), np.array([k]), k, n_ep)[0])
               for k in n_pos]
    state = ForwardState(len(labels), settings.max_dims, max_gains=perfect,
                         margin=chance_gain(n_ep))
    stage_subsets = list(settings.subsets)
    groups, parts, counts, subset_of = [], [], [], []
    while stage_subsets:
        stage = replace(settings, subsets=stage_subsets)
        # after stage 1, a label scores only the subsets it proposed, cut from
        # the episodes that hold it
        uses = state.users(stage_subsets) if state.size else None
        cand_groups = _candidate_groups(
            episodes, membership, stage, random_state, extra_positions, prepared,
            _subset_seeds(base, len(settings.lengths), stage_subsets), uses)
        counts.append(_counts(cand_groups))
        screened = sample if _screens(stage, episodes, cand_groups) else None
        scores = _score_groups(episodes, cand_groups, membership, stage, screened,
                               random_state, uses)
        index = {s: i for i, s in enumerate(stage_subsets)}
        of = np.concatenate([np.full(len(c.values), index[c.channels], np.intp)
                             for c in cand_groups] + [np.empty(0, np.intp)])
        gains = subset_gains(scores.scores[1], scores.possible, of,
                             len(stage_subsets))
        if settings.threshold == "kde":
            gains = scores.kde_subset_gains(of, gains)
        state.update(stage_subsets, gains)
        groups += cand_groups
        parts.append(scores)
        subset_of += [stage_subsets[i] for i in of]
        stage_subsets = state.proposals()
    scores = _Scores.merged(parts)
    for j in range(len(labels)):
        admitted = state.admitted(j)
        scores.possible[j] &= np.isin(np.arange(len(subset_of)), [
            i for i, s in enumerate(subset_of) if s in admitted])
    scores.drop_impossible()
    n_candidates = {key: int(sum(c[key] for c in counts)) for key in counts[0]}
    n_candidates["screened"] = int(sum(len(c.values) for c in groups))
    return _choices(scores, episodes, groups, labels, settings, n_candidates)


def _choices(scores, episodes, cand_groups, labels, settings, n_candidates):
    """Alg. 1's rule on the scores, as a :class:`SearchResult`."""
    owner = np.concatenate([np.full(len(c.values), g)
                            for g, c in enumerate(cand_groups)]).astype(np.intp)
    local = np.concatenate([np.arange(len(c.values)) for c in cand_groups]
                           ).astype(np.intp)

    def row_of(i):
        return _candidate_row(episodes, cand_groups[owner[i]], local[i], settings)

    def choice(k, delta, ig, q):
        return Choice(int(owner[k]), int(local[k]), delta, ig, q)

    best, shortlists, pools = {}, {}, {}
    for j, (lab, sel) in enumerate(zip(labels, scores.select(row_of,
                                                              settings.shortlist))):
        pools[lab] = [choice(*c) for c in scores.pool(j)]
        if settings.shortlist:
            shortlists[lab] = [choice(*c) for c in sel]
            sel = sel[0][:4] if sel else None
        if sel is not None:
            best[lab] = choice(*sel)
    return SearchResult(best=best, groups=cand_groups, n_candidates=n_candidates,
                        pools=pools, shortlists=shortlists)
