"""Fitting as pure functions: Alg. 1 and the choices beyond it over one context.

:class:`~skshapelet.WeakShapeletEventDetector` validates its parameters and
its input, resolves the defaults and builds one :class:`FitContext` (the
training episodes at the working rate, their times, label sets and given
event times, and the resolved :class:`FitSettings`). :func:`fit_shapelets`
then runs, in this order:

1. Alg. 1 (:func:`~skshapelet.learn._search.learn_shapelets`) on every
   episode, cutting candidates also at the given event times;
2. ``selection="detections"``: the detection-aware choice among each label's
   near-equal candidates (:func:`choose_by_detections`, rules of
   :mod:`skshapelet.learn._refine`), which also picks the Alg. 6 rule under
   ``suppression_window="auto"``;
3. with given event times: the timed choice (:func:`choose_with_times`);
4. the distinct near-equal alternatives of every shapelet
   (:func:`find_alternatives`);
5. ``max_shapelets_per_label > 1``: further shapelets for the positive
   episodes a label's shapelets miss (:func:`cover`);
6. with given event times: where each shapelet's event lies relative to its
   match (:func:`calibrate_times`, :mod:`skshapelet.learn._calibration`).

Every step takes records and returns new ones (a new
:class:`~skshapelet.learn._search.SearchResult` with other ``best`` entries,
a new selection report); nothing is modified in place. The estimator stores
what :class:`FitOutcome` holds as its fitted attributes.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ..core._config import DEFAULT_DT_MAX
from ..core._shapelet import Shapelet
from ..detect._minima import (
    AUTO_WINDOWS,
    event_time,
    merge_found,
    minima_order,
    timed_f1,
)
from ._ambiguity import MAX_CHECKED, alternatives, match_times
from ._calibration import calibrate_shapelet, calibrated_timed_scores
from ._early_choice import prefer_early
from ._refine import (
    SampleWindows,
    best_match_of,
    choose_rule_and_candidate,
    detections_by_rule,
    detections_of,
    likely_counts,
    weak_detection_scores,
)
from ._refine import choose_by_detections as _choose_among
from ._search import (
    SHORTLIST_SIZE,
    Choice,
    SearchSettings,
    learn_shapelets,
    stratified_sample,
)
from ._thresholds import threshold_of

__all__ = ["FitSettings", "FitContext", "FitOutcome", "fit_shapelets", "search",
           "choose_by_detections", "choose_with_times", "find_alternatives",
           "cover", "calibrate_times", "window_of", "make_shapelet",
           "event_positions"]

#: selection="detections": detections are counted on a label-stratified sample
#: of about this many training episodes ...
REFINE_EPISODES = 128
#: ... that keeps at least this many positive and negative episodes per label.
REFINE_MIN_PER_CLASS = 16

#: use_event_times: candidates whose event F1 on the timed episodes is within
#: this of the best (at most ``SHORTLIST_SIZE``, by gain) are compared by
#: their weak detection F1.
TIMED_F1_TOLERANCE = 0.1

#: max_shapelets_per_label > 1: a further shapelet is searched for when at
#: least this many positive training episodes (and this share of them) have
#: no detection of the label's shapelets ...
MIN_UNCOVERED = 5
MIN_UNCOVERED_SHARE = 0.05
#: ... its search cuts candidates from those episodes and from a
#: label-stratified sample of about this many others ...
COVER_SOURCES = 16
#: ... and it is kept only when the weak detection F1 of the label's merged
#: detections on the training episodes rises by at least this much (and the
#: event F1 on the timed episodes, if any, does not fall).
MIN_COVER_GAIN = 0.02


@dataclass(frozen=True, eq=False)
class FitSettings:
    """The resolved parameters of a fit beyond those of the search.

    Attributes
    ----------
    search : SearchSettings
        The settings of Alg. 1 on every training episode (its ``max_sources``
        is ``max_source_episodes``; the cover search replaces it).
    selection : {"detections", "gain"}
    suppression_window : {"shapelet", "half_shapelet", "auto"}
    max_shapelets_per_label : int
    """

    search: SearchSettings
    selection: str = "detections"
    suppression_window: str = "shapelet"
    max_shapelets_per_label: int = 1


@dataclass(frozen=True, eq=False)
class FitContext:
    """Everything a fit looks at, fixed before Alg. 1 starts.

    Attributes
    ----------
    episodes : list of ndarray of shape (n_samples_i, n_channels)
        The usable training episodes at the working rate, channels in the
        learned (sorted) order.
    times : list of ndarray
        Their sample times (s).
    sets : list of set
        Their label sets.
    given : list
        Per episode its given ``(label, time)`` events, or None (weakly
        supervised).
    settings : FitSettings
    keep : ndarray of int
        The position of every episode in the fitted collection (a shapelet's
        ``source_episode``).
    all_times : list of ndarray
        The times of every episode of the fitted collection.
    channels : tuple of str
        The learned channel order.
    fit_order : tuple of str
        The user's column order, which ``Shapelet.channel_indices`` refer to.
    sample : ndarray of int or None
        The label-stratified sample of episodes that the detection-aware
        steps look at (set by :func:`with_sample`).
    prepared : SampleWindows or None
        The sample's windows, prepared once for every detection-aware step.
    """

    episodes: list
    times: list
    sets: list
    given: list
    settings: FitSettings
    keep: np.ndarray
    all_times: list
    channels: tuple
    fit_order: tuple
    sample: np.ndarray | None = None
    prepared: SampleWindows | None = None

    @property
    def timed(self) -> bool:
        """Whether any episode has given event times."""
        return any(g is not None for g in self.given)

    def windows(self, episodes) -> SampleWindows:
        """Prepared windows of some episodes under this fit's normalisation."""
        s = self.settings.search
        return SampleWindows(episodes, s.p, s.sigma_min, s.metric)

    def subset(self, idx) -> FitContext:
        """The context restricted to the episodes ``idx`` (no sample)."""
        return replace(self, episodes=[self.episodes[i] for i in idx],
                       times=[self.times[i] for i in idx],
                       sets=[self.sets[i] for i in idx],
                       given=[self.given[i] for i in idx],
                       keep=self.keep[idx], sample=None, prepared=None)


@dataclass(frozen=True, eq=False)
class FitOutcome:
    """What :func:`fit_shapelets` learned.

    Attributes
    ----------
    shapelets : dict of str to Shapelet
        Every learned label's (first) shapelet.
    per_label : dict of str to list of Shapelet
        Every shapelet of every learned label, the first one first.
    alternatives : dict of str to list of dict
        The distinct near-equal alternatives (``alternatives_``).
    report : dict
        The selection report (``selection_report_``).
    unseparated : list of str
        Labels for which no candidate separates the episodes.
    n_candidates : dict of str to int
        Candidate counts after each stage of the first search.
    """

    shapelets: dict
    per_label: dict
    alternatives: dict
    report: dict
    unseparated: list
    n_candidates: dict


def _spec(groups, choice):
    """``(values, channels, delta)`` of a :class:`Choice`."""
    group = groups[choice.group]
    return (group.values[choice.index], group.channels, choice.delta)


def _key(choice):
    return (choice.group, choice.index)


def _with_entries(report, name, values):
    """A copy of ``report`` with ``report[label][name] = values[label]``."""
    out = {lab: dict(entry) for lab, entry in report.items()}
    for lab, value in values.items():
        out.setdefault(lab, {})[name] = value
    return out


def window_of(settings, report, label):
    """Alg. 6's rule for a label during fit (the "auto" choice, if any)."""
    if settings.suppression_window != "auto":
        return settings.suppression_window
    return report.get(label, {}).get("window", AUTO_WINDOWS[0])


def learned_window(settings, report, label):
    """The rule a shapelet of ``label`` keeps: the "auto" choice, else None."""
    if settings.suppression_window != "auto":
        return None
    return window_of(settings, report, label)


def make_shapelet(ctx, label, choice, groups, window=None):
    """The :class:`Shapelet` of a :class:`Choice` among ``groups``.

    ``window`` is the Alg. 6 rule chosen by ``suppression_window="auto"``
    (None otherwise).
    """
    group = groups[choice.group]
    k = choice.index
    ep = int(ctx.keep[group.episodes[k]])
    start = int(group.starts[k])
    channels, fit_order = ctx.channels, list(ctx.fit_order)
    return Shapelet(
        label=label,
        values=np.array(group.values[k]),
        channels=tuple(channels[c] for c in group.channels),
        channel_indices=tuple(fit_order.index(channels[c]) for c in group.channels),
        delta=float(choice.delta),
        info_gain=float(choice.info_gain),
        quality=float(choice.quality),
        source_episode=ep,
        source_start=start,
        source_time=float(event_time(ctx.all_times[ep], start, group.length)),
        window=window,
    )


def event_positions(given, times):
    """Sample positions of the given event times, per timed episode."""
    out = {}
    for i, (ev, t) in enumerate(zip(given, times)):
        if ev:
            at = np.searchsorted(t, [time for _, time in ev])
            out[i] = np.clip(at, 0, len(t) - 1).astype(np.intp)
    return out or None


def known_counts(label, given, sample):
    """Events of ``label`` in every sampled episode with given times, else -1."""
    return np.array([-1 if given[i] is None else
                     sum(lab == label for lab, _ in given[i]) for i in sample])


def search(ctx, labels, rng, extra_positions, max_sources):
    """Alg. 1 on the context's episodes: the one call of :func:`learn_shapelets`.

    The first search runs on every training episode with ``max_sources`` of
    the settings, the cover search of ``max_shapelets_per_label`` on a subset
    with :data:`COVER_SOURCES`.
    """
    settings = replace(ctx.settings.search, max_sources=max_sources)
    return learn_shapelets(ctx.episodes, ctx.sets, labels, settings,
                           random_state=rng, extra_positions=extra_positions)


def with_sample(ctx, labels, rng):
    """The context with the label-stratified sample of the detection-aware steps."""
    membership = np.array([[lab in s for s in ctx.sets] for lab in labels],
                          dtype=bool).reshape(len(labels), len(ctx.episodes))
    sample = stratified_sample(membership, REFINE_EPISODES, rng,
                               REFINE_MIN_PER_CLASS)
    return replace(ctx, sample=sample,
                   prepared=ctx.windows([ctx.episodes[i] for i in sample]))


def choose_by_detections(ctx, result):
    """Alg. 1's choices replaced by the shortlisted candidates that detect best.

    The detections are counted on ``ctx.sample``, a label-stratified sample of
    at most about :data:`REFINE_EPISODES` training episodes (every label keeps
    at least :data:`REFINE_MIN_PER_CLASS` of its positive and negative
    episodes or all of them). In episodes with given times
    (``use_event_times=True``), the number of given events replaces the
    likely count.

    Returns
    -------
    best : dict of str to Choice
        A new ``best`` mapping for the search result.
    report : dict
        Per label, the size of the shortlist, the rank of the chosen
        candidate in it, the weak detection F1 of Alg. 1's choice and of
        the chosen one (and the chosen rule under ``"auto"``) and the median
        likely count of the sampled positive episodes (``likely_count``).
    """
    rule_setting = ctx.settings.suppression_window
    auto = rule_setting == "auto"
    best = dict(result.best)
    # one candidate leaves nothing to choose, except the rule under "auto"
    labels = [lab for lab, short in result.shortlists.items()
              if len(short) > 1 or (auto and short)]
    if not labels:
        return best, {}
    sample = ctx.sample
    membership = np.array([[lab in s for s in ctx.sets] for lab in labels])
    cands, owner = [], []
    for j, lab in enumerate(labels):
        for choice in result.shortlists[lab]:
            cands.append(_spec(result.groups, choice))
            owner.append(j)
    rules = AUTO_WINDOWS if auto else (rule_setting,)
    found = detections_by_rule(ctx.prepared, cands, rules)
    owner = np.array(owner)
    report = {}
    for j, lab in enumerate(labels):
        short = result.shortlists[lab]
        mine = {w: [found[w][i] for i in np.flatnonzero(owner == j)]
                for w in rules}
        known = known_counts(lab, ctx.given, sample)
        if auto:
            rule, choice, f1 = choose_rule_and_candidate(
                mine, membership[j, sample], len(sample), known)
            f1 = f1[rule]
        else:
            choice, f1 = _choose_among(
                mine[rules[0]], membership[j, sample], len(sample), known)
            if rules[0] == "early":   # the soonest of the near-equal ones
                lengths = [int(cands[i][0].shape[0])
                           for i in np.flatnonzero(owner == j)]
                choice = prefer_early(mine[rules[0]], f1, choice, lengths,
                                      [minima_order(n, "early") for n in lengths])
        best[lab] = short[choice]
        counts = np.array([np.bincount(f[0], minlength=len(sample))
                           for f in mine[rules[-1]]])
        report[lab] = {"likely_count": float(np.median(likely_counts(
                           counts[:, membership[j, sample]]))),
                       "shortlisted": len(short), "chosen_rank": choice,
                       "weak_f1_gain_choice": float(f1[0]),
                       "weak_f1": float(f1[choice])}
        if auto:
            report[lab]["window"] = rule
    return best, report


def _rethreshold(ctx, label, spec, choice):
    """``(delta, ig, q)`` of the threshold method on a candidate's distances.

    A fixed threshold keeps the candidate's own scores.
    """
    s = ctx.settings.search
    if s.threshold not in ("kde", "max_ig"):
        return choice.delta, choice.info_gain, choice.quality
    y_lab = np.array([label in x for x in ctx.sets])
    bmd = best_match_of(ctx.episodes, spec, s.p, s.sigma_min, s.metric)
    return threshold_of(bmd, y_lab, s.threshold)


def choose_with_times(ctx, result, labels, report):
    """Partial supervision: prefer the candidates that match the given times.

    For every label with given times, the candidates of the wider pool
    (gain within 20 % of the best) and the shortlist are scored on the
    timed episodes, each after its own time calibration
    (:func:`~skshapelet.learn._calibration.calibrated_timed_scores`: the
    event F1 of its offset detections, averaged over tolerances from
    2 s down to 0.5 s; a detection far from every given time of its label is
    a false alarm), so a candidate whose event lies at the same place in
    every match wins over one that only comes near the given times;
    among those within
    :data:`TIMED_F1_TOLERANCE` of the best, at most ``SHORTLIST_SIZE`` by gain
    go on to the weak detection F1 on ``ctx.sample`` (as for
    ``selection="detections"``). The chosen candidate's threshold comes
    from the threshold method on its best match distances to all
    training episodes. Episodes without times stay weakly supervised.
    ``report`` gives the Alg. 6 rule of every label.

    Returns
    -------
    result : SearchResult
        A new result with the timed choices in ``best``.
    timed_f1 : dict of str to float
        The score of every label's chosen candidate on the timed episodes
        (the calibrated event F1, mean over the tolerances).
    """
    groups = result.groups
    best = dict(result.best)
    timed = np.array([i for i, g in enumerate(ctx.given) if g is not None])
    # the timed episodes' windows, prepared once for every label
    timed_windows = ctx.windows([ctx.episodes[i] for i in timed])
    sample = ctx.sample
    out = {}
    for lab in labels:
        want = [np.array([t for label, t in ctx.given[i] if label == lab])
                for i in timed]
        if not any(w.size for w in want):
            continue
        seen, cands = set(), []
        for c in (result.shortlists.get(lab, [])
                  + [result.best[lab]] + result.pools.get(lab, [])):
            if _key(c) not in seen:
                seen.add(_key(c))
                cands.append(c)
        specs = [_spec(groups, c) for c in cands]
        rule = window_of(ctx.settings, report, lab)
        found = detections_by_rule(timed_windows, specs, (rule,))[rule]
        f1, _ = calibrated_timed_scores(found, [ctx.times[i] for i in timed],
                                        [groups[c.group].length for c in cands],
                                        want, DEFAULT_DT_MAX)
        good = np.flatnonzero(f1 >= f1.max() - TIMED_F1_TOLERANCE)
        good = good[np.argsort(-np.array([cands[i].info_gain for i in good]),
                               kind="stable")][:SHORTLIST_SIZE]
        found = detections_by_rule(ctx.prepared, [specs[i] for i in good],
                                   (rule,))[rule]
        positive = np.array([lab in ctx.sets[i] for i in sample])
        choice = good[_choose_among(
            found, positive, len(sample),
            known_counts(lab, ctx.given, sample))[0]]
        c = cands[choice]
        delta, ig, q = _rethreshold(ctx, lab, specs[choice], c)
        if np.isfinite(delta):
            best[lab] = Choice(c.group, c.index, float(delta), float(ig), float(q))
        out[lab] = float(f1[choice])
    return replace(result, best=best), out


def _distinct_pool(ctx, result, lab, report):
    """Pool candidates of ``lab`` not cut at its chosen shapelet's own match."""
    groups = result.groups
    best = result.best[lab]
    chosen = groups[best.group]
    spec = _spec(groups, best)
    pool = [c for c in result.pools.get(lab, []) if _key(c) != _key(best)]
    if not pool:
        return spec, []
    s = ctx.settings.search
    # the chosen shapelet's match in each pool candidate's source episode
    src = np.array([groups[c.group].episodes[c.index] for c in pool])
    uniq = np.unique(src)
    found = detections_of([ctx.episodes[i] for i in uniq], [spec], s.p,
                          s.sigma_min, s.metric,
                          window_of(ctx.settings, report, lab))[0]
    at = match_times(found, [ctx.times[i] for i in uniq], chosen.length,
                     len(uniq))
    where = dict(zip(uniq.tolist(), at))
    distinct = []
    for c, e in zip(pool, src):
        group = groups[c.group]
        t_src = float(event_time(ctx.times[e], int(group.starts[c.index]),
                                 group.length))
        if abs(t_src - where[int(e)]) <= DEFAULT_DT_MAX:
            continue  # cut at the chosen shapelet's own match
        distinct.append(c)
        if len(distinct) == MAX_CHECKED:
            break
    return spec, distinct


def find_alternatives(ctx, result, report):
    """Distinct near-equal alternatives of every label's shapelet.

    Pool candidates cut within ``DEFAULT_DT_MAX`` of the chosen
    shapelet's match in their own source episode see the same moment;
    the best :data:`~skshapelet.learn._ambiguity.MAX_CHECKED` others are
    compared with it on ``ctx.sample`` by
    :func:`~skshapelet.learn._ambiguity.alternatives`.
    """
    out = {}
    groups = result.groups
    todo = []  # (label, chosen group, its spec, distinct pool candidates)
    for lab in result.best:
        out[lab] = []
        spec, distinct = _distinct_pool(ctx, result, lab, report)
        if distinct:
            todo.append((lab, groups[result.best[lab].group], spec, distinct))
    # one pass over the sample for every label's candidates (the windows
    # of each length and channel are normalised once)
    specs, owner = [], []
    for j, (_, _, spec, distinct) in enumerate(todo):
        specs += [spec] + [_spec(groups, c) for c in distinct]
        owner += [j] * (1 + len(distinct))
    rules = sorted({window_of(ctx.settings, report, lab) for lab, *_ in todo})
    found_all = detections_by_rule(ctx.prepared, specs, rules) if specs else {}
    owner = np.array(owner, dtype=np.intp)
    sample = ctx.sample
    sample_times = [ctx.times[i] for i in sample]
    for j, (lab, chosen, _, distinct) in enumerate(todo):
        found = [found_all[window_of(ctx.settings, report, lab)][i]
                 for i in np.flatnonzero(owner == j)]
        positive = np.array([lab in ctx.sets[i] for i in sample])
        described = [{"channels": tuple(groups[c.group].channels),
                      "length": groups[c.group].length, "found": f}
                     for c, f in zip(distinct, found[1:])]
        picked = alternatives(
            {"channels": tuple(chosen.channels), "length": chosen.length,
             "found": found[0]},
            described, positive, sample_times, DEFAULT_DT_MAX)
        for pos, offset, n_shared in picked:
            c = distinct[pos]
            out[lab].append({
                "shapelet": make_shapelet(ctx, lab, c, groups),
                "info_gain": float(c.info_gain),
                "offset": offset,
                "n_episodes": n_shared,
                "n_positive": int(positive.sum()),
            })
    return out


def _merged_scores(ctx, window, timed, want, found, specs):
    """Detection counts per episode and the timed F1 of a label's merged shapelets."""
    lengths = [v.shape[0] for v, _, _ in specs]
    ep, start, rank = merge_found(
        found, lengths, [d for _, _, d in specs],
        [minima_order(n, window) for n in lengths])
    counts = np.bincount(ep, minlength=len(ctx.episodes))
    at = [np.array([float(event_time(ctx.times[i], int(st), lengths[r]))
                    for st, r in zip(start[ep == i], rank[ep == i])])
          for i in timed]
    return counts, timed_f1(at, want, DEFAULT_DT_MAX)


def _cover_candidates(ctx, lab, uncovered, positive, report, rng):
    """The cover search's candidates for ``lab``, or None when it finds none.

    Alg. 1 runs on the ``uncovered`` positive episodes and every episode
    without the label, cutting candidates from them (and from about
    :data:`COVER_SOURCES` others). Returns the sub-context, the sub-search
    result and its candidates: the shortlist (Alg. 1's choice first) and,
    with given times, the candidate that matches them best.
    """
    subset = np.union1d(uncovered, np.flatnonzero(~positive))
    sub_ctx = ctx.subset(subset)
    # the uncovered episodes are always candidate sources (and the
    # timed ones are also cut at their given events)
    forced = {int(j): np.empty(0, np.intp)
              for j in np.searchsorted(subset, uncovered)}
    forced.update(event_positions(sub_ctx.given, sub_ctx.times) or {})
    sub = search(sub_ctx, [lab], rng, forced, COVER_SOURCES)
    if lab not in sub.best:
        return None
    cands = list(sub.shortlists.get(lab) or [sub.best[lab]])
    if sub_ctx.timed:
        sub_ctx = with_sample(sub_ctx, [lab], rng)
        timed_best = choose_with_times(sub_ctx, sub, [lab], report)[0].best[lab]
        if _key(timed_best) not in [_key(c) for c in cands]:
            cands.append(timed_best)
    return sub_ctx, sub, cands


def cover(ctx, lab, first, first_found, report, rng):
    """Further shapelets of ``lab`` for the positive episodes it misses.

    ``first`` is the label's chosen candidate ``(values, channels, delta)``,
    ``first_found`` its detections on ``ctx.episodes``.

    While the label has fewer than ``max_shapelets_per_label`` shapelets
    and at least :data:`MIN_UNCOVERED` (and :data:`MIN_UNCOVERED_SHARE`)
    of its positive training episodes hold no detection of them, the
    cover search (:func:`_cover_candidates`) runs. Among its candidates
    the one whose addition gives the label's merged detections
    (:func:`~skshapelet.detect._minima.merge_found`) the best weak detection F1
    on every training episode, without lowering the event F1 on the timed
    episodes, is kept when that F1 rises by at least :data:`MIN_COVER_GAIN`.

    Returns
    -------
    extra : list of Shapelet
        The further shapelets.
    steps : list of dict
        What each step bought (``selection_report_[lab]["cover"]``).
    """
    s = ctx.settings.search
    positive = np.array([lab in x for x in ctx.sets])
    window = window_of(ctx.settings, report, lab)
    specs, found = [first], [first_found]
    # with given times of the label: every timed episode is checked
    timed = [i for i, g in enumerate(ctx.given) if g is not None]
    if not any(label == lab for i in timed for label, _ in ctx.given[i]):
        timed = []
    want = [np.array([t for label, t in ctx.given[i] if label == lab])
            for i in timed]
    counts, t_f1 = _merged_scores(ctx, window, timed, want, found, specs)
    steps, extra = [], []
    while len(specs) < ctx.settings.max_shapelets_per_label:
        uncovered = np.flatnonzero(positive & (counts == 0))
        step = {"n_positive": int(positive.sum()),
                "n_uncovered": int(uncovered.size)}
        steps.append(step)
        if uncovered.size < max(MIN_UNCOVERED,
                                MIN_UNCOVERED_SHARE * positive.sum()):
            step["kept"] = False
            break
        found_cands = _cover_candidates(ctx, lab, uncovered, positive, report, rng)
        if found_cands is None:
            step["kept"] = False
            break
        sub_ctx, sub, cands = found_cands
        cand_specs = [_spec(sub.groups, c) for c in cands]
        new_found = detections_of(ctx.episodes, cand_specs, s.p, s.sigma_min,
                                  s.metric, window)
        rows, t_with = [counts], []
        for spec, f in zip(cand_specs, new_found):
            c, t = _merged_scores(ctx, window, timed, want, found + [f],
                                  specs + [spec])
            rows.append(c)
            t_with.append(t)
        f1 = weak_detection_scores(np.stack(rows), positive)[0]
        ok = np.array(t_with) >= t_f1
        choice = int(np.argmax(np.where(ok, f1[1:], -1.0)))
        new_t_f1 = t_with[choice]
        f1 = f1[[0, choice + 1]]
        step.update(weak_f1=float(f1[0]), weak_f1_with=float(f1[1]),
                    candidates=len(cands))
        if timed:
            step.update(timed_f1=float(t_f1), timed_f1_with=float(new_t_f1))
        step["kept"] = bool(f1[1] >= f1[0] + MIN_COVER_GAIN and new_t_f1 >= t_f1)
        if not step["kept"]:
            break
        specs.append(cand_specs[choice])
        found = found + [new_found[choice]]
        counts, t_f1 = rows[choice + 1], new_t_f1
        extra.append(make_shapelet(sub_ctx, lab, cands[choice], sub.groups,
                                   learned_window(ctx.settings, report, lab)))
    return extra, steps


def _cover_all(ctx, result, shapelets, report, rng):
    """Every label's further shapelets (``max_shapelets_per_label > 1``)."""
    per_label = {lab: [s] for lab, s in shapelets.items()}
    if ctx.settings.max_shapelets_per_label <= 1:
        return per_label, {}
    labs = sorted(shapelets)
    firsts = [_spec(result.groups, result.best[lab]) for lab in labs]
    firsts = [(v, c, float(d)) for v, c, d in firsts]
    # every label's first shapelet on every episode, in one pass
    rules = sorted({window_of(ctx.settings, report, lab) for lab in labs})
    by_rule = detections_by_rule(ctx.windows(ctx.episodes), firsts, rules)
    steps = {}
    for j, (lab, spec) in enumerate(zip(labs, firsts)):
        f = by_rule[window_of(ctx.settings, report, lab)][j]
        extra, steps[lab] = cover(ctx, lab, spec, f, report, rng)
        per_label[lab] += extra
    return per_label, steps


def calibrate_times(ctx, per_label, report):
    """Every shapelet with its event's place in it, from the given times.

    :func:`~skshapelet.learn._calibration.calibrate_shapelet` pairs the given
    times of a label in the timed episodes with the detections of each of its
    shapelets there; the median difference becomes the shapelet's
    ``time_offset`` (a label without given times keeps the match centre).

    Returns
    -------
    per_label : dict of str to list of Shapelet
        New shapelets with ``time_offset``, ``time_offset_spread`` and
        ``n_time_pairs``.
    calibration : dict of str to dict
        Those three of every calibrated label's first shapelet.
    """
    timed = [i for i, g in enumerate(ctx.given) if g is not None]
    windows = ctx.windows([ctx.episodes[i] for i in timed])
    times = [ctx.times[i] for i in timed]
    out, calibration = {}, {}
    for lab, shapes in per_label.items():
        want = [np.array([t for label, t in ctx.given[i] if label == lab])
                for i in timed]
        if not any(w.size for w in want):
            out[lab] = shapes
            continue
        rule = window_of(ctx.settings, report, lab)
        specs = [(s.values, tuple(ctx.channels.index(c) for c in s.channels),
                  s.delta) for s in shapes]
        found = detections_by_rule(windows, specs, (rule,))[rule]
        out[lab] = []
        for s, f in zip(shapes, found):
            cal = calibrate_shapelet(f, times, want, s.length, DEFAULT_DT_MAX)
            out[lab].append(replace(s, time_offset=cal.offset,
                                    time_offset_spread=cal.spread,
                                    n_time_pairs=cal.n_pairs))
        first = out[lab][0]
        calibration[lab] = {"time_offset": first.time_offset,
                            "time_offset_spread": first.time_offset_spread,
                            "n_time_pairs": first.n_time_pairs}
    return out, calibration


def fit_shapelets(ctx: FitContext, labels, rng) -> FitOutcome:
    """Learn the shapelets of ``labels``: every step of a fit after validation.

    Parameters
    ----------
    ctx : FitContext
    labels : list of str
        The learnable labels (present in some but not every episode).
    rng : RandomState
        Drawn from in a fixed order (search, sample, cover searches).

    Returns
    -------
    outcome : FitOutcome
    """
    settings = ctx.settings
    result = search(ctx, labels, rng, event_positions(ctx.given, ctx.times),
                    settings.search.max_sources)
    learned = [lab for lab in labels if lab in result.best]
    ctx = with_sample(ctx, learned, rng)
    report = {}
    if settings.selection == "detections":
        best, report = choose_by_detections(ctx, result)
        result = replace(result, best=best)
    if ctx.timed:
        result, timed = choose_with_times(ctx, result, learned, report)
        report = _with_entries(report, "timed_f1", timed)
    shapelets = {lab: make_shapelet(ctx, lab, result.best[lab], result.groups,
                                    learned_window(settings, report, lab))
                 for lab in labels if lab in result.best}
    found_alternatives = find_alternatives(ctx, result, report)
    per_label, steps = _cover_all(ctx, result, shapelets, report, rng)
    report = _with_entries(report, "cover", steps)
    if ctx.timed:
        per_label, calibration = calibrate_times(ctx, per_label, report)
        shapelets = {lab: shapes[0] for lab, shapes in per_label.items()}
        for name in ("time_offset", "time_offset_spread", "n_time_pairs"):
            report = _with_entries(report, name, {
                lab: entry[name] for lab, entry in calibration.items()})
    return FitOutcome(
        shapelets=shapelets, per_label=per_label,
        alternatives=found_alternatives,
        report=report,
        unseparated=[lab for lab in labels if lab not in result.best],
        n_candidates=result.n_candidates)
