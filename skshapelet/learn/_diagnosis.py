"""Will a label work? Its estimated quality and what a shapelet cannot represent.

Weak labels (the set of events of every episode) are enough to estimate how a
fitted shapelet detects, as the detection-aware choice of
:mod:`skshapelet.learn._refine` already uses them: a detection in an episode
without the label is a false alarm, a positive episode without a detection is
a miss, and detections beyond the likely number of events of a positive
episode are surplus. :func:`weak_quality` turns detection counts into such a
precision and recall.

To keep the estimate off the episodes that chose it, the threshold is chosen
again without the scored episodes (:func:`fold_deltas`: a stratified split of
the training episodes in :data:`N_FOLDS` parts; every part is scored at the
threshold that the threshold method gives on the others), and the shapelet's
own source episode is never scored. One run of Alg. 6 at the largest
threshold serves every fold: the detections at a lower threshold are exactly
the relative minima below it (a strict minimum of ``min(delta, d)`` below
``delta`` is a strict minimum of ``d``, and back). The shapelet itself was
chosen on all training episodes, so the estimate is optimistic where that
choice over many candidates fits chance (few positive episodes).

Some labels cannot be represented by a shapelet at all, and the data tell it
(:func:`label_causes`):

- a **quiet shapelet**: its distance to a quiet window (the zero vector on
  every channel, Eq. 3.6) is below its threshold, so it matches every quiet
  stretch of every stream (:func:`matches_quiet`): typically an *absence*
  event, such as a grasp on nothing;
- a **co-occurring label**: another label occurs in exactly the same training
  episodes (:func:`cooccurring_labels`): weak labels cannot tell which of the
  shapes is which;
- a **wide timing spread**: with timed training episodes, the detections lie
  at a varying distance from the given times (:func:`timing_spread`): a
  software tag whose physical trace follows at a varying delay;
- **few positive episodes** (fewer than :data:`MIN_POSITIVE`): the estimate
  itself is uncertain.

:func:`assess_labels` puts these together for every label of a fit; the
estimator keeps its result (``label_quality_``) and :func:`report_rows` turns
it into the rows of the label report. The other functions are pure numpy on
clean arrays.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..core._config import DEFAULT_DT_MAX
from ..core._distance import zero_window_distance
from ..detect._minima import event_time, merge_found, minima_order
from ._refine import detections_by_rule
from ._search import stratified_sample
from ._thresholds import threshold_of

__all__ = ["UnreliableLabelWarning", "ScoredEpisodes",
           "assess_fit", "leave_out", "assess_labels",
           "warning_text",
           "report_rows", "QUALITY_FLOOR", "MIN_POSITIVE", "WIDE_SPREAD", "N_FOLDS",
           "cooccurring_labels", "matches_quiet", "fold_of", "fold_deltas",
           "weak_quality", "chance_corrected_recall", "timing_spread",
           "label_causes", "below_floor"]

#: A label whose estimated precision or recall is below this is named in the
#: fit's warning (below 0.5 precision: more false alarms than hits).
QUALITY_FLOOR = 0.5
#: Fewer positive training episodes than this make the estimate uncertain.
MIN_POSITIVE = 10
#: Interquartile range (s) of the offsets of detections from given event times
#: above which the timing is called wide: half the scorer's default tolerance
#: of 2 s, so that a quarter of the events lie farther than it from the rest.
WIDE_SPREAD = 1.0
#: :func:`assess_fit` scores a label-stratified sample of about this many
#: training episodes ...
QUALITY_EPISODES = 256
#: ... with at least this many positive and negative episodes per label.
QUALITY_MIN_PER_CLASS = 32
#: Parts of the stratified split of :func:`fold_deltas`.
N_FOLDS = 2
#: Distance at which Alg. 6 runs once for every fold: the largest distance of
#: two normalised subsequences (Theorem 1).
_ALL_MINIMA = 2.0


class UnreliableLabelWarning(UserWarning):
    """A label whose estimated quality is low, or that a shapelet cannot represent."""


def cooccurring_labels(membership, labels) -> dict:
    """Labels that occur in exactly the same training episodes as another.

    Parameters
    ----------
    membership : ndarray of bool of shape (n_labels, n_episodes)
    labels : sequence of str

    Returns
    -------
    partners : dict of str to list of str
        For every label that has some, the others with the same episodes.

    Examples
    --------
    >>> import numpy as np
    >>> m = np.array([[1, 1, 0], [1, 1, 0], [0, 1, 1]], dtype=bool)
    >>> cooccurring_labels(m, ["a", "b", "c"])
    {'a': ['b'], 'b': ['a']}
    """
    membership = np.asarray(membership, dtype=bool)
    out = {}
    for i, lab in enumerate(labels):
        same = [labels[j] for j in range(len(labels))
                if j != i and np.array_equal(membership[i], membership[j])]
        if same:
            out[lab] = same
    return out


def matches_quiet(values, delta, metric) -> bool:
    """Whether a shapelet matches a quiet window (the zero vector on every channel).

    Parameters
    ----------
    values : ndarray of shape (length, n_dims)
        The normalised shapelet.
    delta : float
    metric : {"euclidean", "manhattan", "angular"}

    Returns
    -------
    bool
        True when the distance (Eq. 3.8, the mean over channels) of the zero
        window to the shapelet is below ``delta``: then every window that is
        quiet on the shapelet's channels is a detection.

    Examples
    --------
    >>> import numpy as np
    >>> unit = np.sin(np.linspace(0, np.pi, 10))[:, None]
    >>> unit /= np.linalg.norm(unit)
    >>> matches_quiet(unit, 0.5, "euclidean"), matches_quiet(0.1 * unit, 0.5,
    ...                                                      "euclidean")
    (False, True)
    """
    d = zero_window_distance(np.asarray(values, dtype=np.float64).T, metric)
    return bool(np.mean(d) < delta)


def fold_of(positive, n_folds=N_FOLDS) -> np.ndarray:
    """A stratified split: positive and negative episodes dealt out in turn.

    Examples
    --------
    >>> fold_of([True, False, True, True, False]).tolist()
    [0, 0, 1, 0, 1]
    """
    positive = np.asarray(positive, dtype=bool)
    out = np.empty(positive.size, dtype=np.intp)
    for cls in (True, False):
        idx = np.flatnonzero(positive == cls)
        out[idx] = np.arange(idx.size) % n_folds
    return out


def fold_deltas(bmd, positive, folds, choose, fallback) -> np.ndarray:
    """The threshold of every fold, chosen on the other folds' episodes.

    Parameters
    ----------
    bmd : ndarray of shape (n_episodes,)
        Best match distance of the shapelet to every episode.
    positive : ndarray of bool of shape (n_episodes,)
    folds : ndarray of int of shape (n_episodes,)
    choose : callable ``(bmd, positive) -> delta``
        The threshold method of the fit.
    fallback : float
        Used when the other folds hold only one class or the method gives no
        finite threshold (the fitted threshold).

    Returns
    -------
    deltas : ndarray of shape (n_folds,)
    """
    positive = np.asarray(positive, dtype=bool)
    n_folds = int(folds.max()) + 1 if folds.size else 0
    out = np.full(n_folds, float(fallback))
    for k in range(n_folds):
        rest = folds != k
        if positive[rest].all() or not positive[rest].any():
            continue
        delta = float(choose(bmd[rest], positive[rest]))
        if np.isfinite(delta) and delta > 0:
            out[k] = delta
    return out


def chance_corrected_recall(detected, false_rate):
    """Recall without the positive episodes that false alarms alone detect.

    A positive episode counts as detected when it holds a detection, but a
    detection there may be a false alarm: if false alarms occur at the rate
    ``false_rate`` per episode that negative episodes show (Poisson, apart
    from the event), an episode whose event is missed still holds one with
    probability ``c = 1 - exp(-false_rate)``, so the detected share is
    ``R + (1 - R) c`` for a true recall ``R``; this returns
    ``(detected - c) / (1 - c)``, at least 0.

    Examples
    --------
    >>> chance_corrected_recall(0.9, 0.0)
    0.9
    >>> round(chance_corrected_recall(0.5, np.log(2)), 3)  # c = 0.5
    0.0
    """
    c = 1.0 - float(np.exp(-max(float(false_rate), 0.0)))
    if c >= 1.0:
        return 0.0
    return float(max(0.0, (float(detected) - c) / (1.0 - c)))


def weak_quality(counts, positive, likely):
    """Weak precision, recall and false alarms per event from detection counts.

    Parameters
    ----------
    counts : ndarray of int of shape (n_episodes,)
        Detections of the label in every scored episode.
    positive : ndarray of bool of shape (n_episodes,)
    likely : float
        Likely number of events of a positive episode (at least 1).

    Returns
    -------
    quality : dict
        ``precision`` (hits are detections up to ``likely`` in a positive
        episode; false alarms are every detection in a negative episode plus
        the surplus beyond ``likely``), ``recall`` (the share of likely
        events with a hit, less those that false alarms at the rate of the
        negative episodes would explain, :func:`chance_corrected_recall`),
        ``detected_share`` (that share uncorrected, the earlier recall),
        ``false_per_event`` (false alarms per likely event),
        ``false_negative`` (false alarms in negative episodes only, per
        negative episode) and the counts ``hits``, ``false``, ``missed``.

    Examples
    --------
    >>> import numpy as np
    >>> q = weak_quality(np.array([1, 2, 0, 0, 1]),
    ...                  np.array([True, True, True, False, False]), 1)
    >>> q["precision"], round(q["detected_share"], 3), round(q["recall"], 3)
    (0.5, 0.667, 0.45)
    >>> q["false_per_event"]
    0.6666666666666666
    """
    counts = np.asarray(counts, dtype=np.int64)
    positive = np.asarray(positive, dtype=bool)
    likely = max(1, int(round(likely)))
    pos = counts[positive]
    hits = int(np.minimum(pos, likely).sum())
    surplus = int(np.maximum(pos - likely, 0).sum())
    in_negative = int(counts[~positive].sum())
    false = in_negative + surplus
    events = likely * int(positive.sum())
    per_negative = (in_negative / int((~positive).sum())
                    if (~positive).any() else float("nan"))
    share = hits / events if events else 0.0
    return {
        "precision": hits / (hits + false) if hits + false else 0.0,
        "recall": (chance_corrected_recall(share, per_negative / likely)
                   if np.isfinite(per_negative) else share),
        "detected_share": share,
        "false_per_event": false / events if events else float("nan"),
        "false_negative": per_negative,
        "hits": hits, "false": false, "missed": events - hits,
    }


def timing_spread(detected, given):
    """Interquartile range (s) of the offsets of detections from given times.

    Parameters
    ----------
    detected : sequence of ndarray
        Per timed positive episode, the times of the label's detections.
    given : sequence of ndarray
        Per episode, the given times of the label.

    Returns
    -------
    spread : float
        Of the offsets (detection minus given time) of the detection nearest
        to every given time; NaN with fewer than 4 such pairs.

    Examples
    --------
    >>> import numpy as np
    >>> det = [np.array([t + d]) for t, d in zip(range(8), np.linspace(0.5, 3, 8))]
    >>> round(timing_spread(det, [np.array([float(t)]) for t in range(8)]), 2)
    1.25
    """
    offsets = []
    for at, want in zip(detected, given):
        at = np.asarray(at, dtype=np.float64)
        if at.size == 0:
            continue
        for t in np.asarray(want, dtype=np.float64):
            offsets.append(float(at[np.argmin(np.abs(at - t))] - t))
    if len(offsets) < 4:
        return float("nan")
    q1, q3 = np.quantile(offsets, [0.25, 0.75])
    return float(q3 - q1)


def timed_quality(detected, given, dt_max=DEFAULT_DT_MAX):
    """Event precision and recall (Alg. 7) on episodes whose times are given.

    Parameters
    ----------
    detected : sequence of ndarray
        Per timed episode (with or without the label), the detection times.
    given : sequence of ndarray
        Per episode, the given times of the label.
    dt_max : float

    Returns
    -------
    precision, recall : float
        NaN when no episode is timed.

    Examples
    --------
    >>> import numpy as np
    >>> timed_quality([np.array([1.0, 5.0]), np.array([2.0])],
    ...               [np.array([1.2]), np.array([])])
    (0.3333333333333333, 1.0)
    """
    from ..metrics._matching import match_greedy

    if not len(detected):
        return float("nan"), float("nan")
    pred_g = np.concatenate([np.full(len(d), i) for i, d in enumerate(detected)])
    true_g = np.concatenate([np.full(len(g), i) for i, g in enumerate(given)])
    pred_t = np.concatenate([np.asarray(d, np.float64) for d in detected])
    true_t = np.concatenate([np.asarray(g, np.float64) for g in given])
    tp = match_greedy(true_g.astype(np.int64), true_t, pred_g.astype(np.int64),
                      pred_t, dt_max)[0].size
    return (tp / pred_t.size if pred_t.size else 0.0,
            tp / true_t.size if true_t.size else float("nan"))


def below_floor(quality) -> bool:
    """Whether an estimated precision or recall is below :data:`QUALITY_FLOOR`."""
    return bool(quality["precision"] < QUALITY_FLOOR
                or quality["recall"] < QUALITY_FLOOR)


def label_causes(*, quiet, partners, spread, n_positive) -> list:
    """The reasons, as text, why a label may not be learnable by a shapelet.

    Examples
    --------
    >>> label_causes(quiet=True, partners=["b"], spread=float("nan"),
    ...              n_positive=40)
    ['quiet shapelet', "co-occurring label ('b')"]
    """
    out = []
    if quiet:
        out.append("quiet shapelet")
    if partners:
        out.append("co-occurring label (" + ", ".join(map(repr, partners)) + ")")
    if np.isfinite(spread) and spread > WIDE_SPREAD:
        out.append(f"wide timing spread ({spread:.1f} s)")
    if n_positive < MIN_POSITIVE:
        out.append(f"few positive episodes ({n_positive})")
    return out


def _bmd(ep, dist, n):
    out = np.full(n, _ALL_MINIMA)
    np.minimum.at(out, ep, dist)
    return out


class ScoredEpisodes(NamedTuple):
    """The training episodes :func:`assess_labels` scores.

    Attributes
    ----------
    windows : SampleWindows
        The episodes (their prepared windows).
    times : sequence of ndarray
        Their time indexes.
    sets : sequence of frozenset
        Their label sets.
    events : sequence of list of (str, float) or None
        Their given event times where ``y`` was timed (None elsewhere); used
        for the timed columns and the timing spread only.
    keep : ndarray of int
        Index in the user's ``X`` of every episode (for the shapelets'
        source episodes).
    """

    windows: object
    times: list
    sets: list
    events: list
    keep: np.ndarray


def _detections(found, shapelets, positive, threshold, rule):
    """A label's detections ``(episode, start, rank)`` at the fold thresholds.

    ``found`` holds every shapelet's relative minima below the largest
    distance. One shapelet: each fold is cut at the threshold chosen on the
    other folds (:func:`fold_deltas`); several: at their fitted thresholds,
    merged (:func:`~skshapelet.detect._minima.merge_found`).
    """
    if len(shapelets) == 1:
        ep, dist, start = found[0]
        folds = fold_of(positive)
        deltas = fold_deltas(_bmd(ep, dist, positive.size), positive, folds,
                             lambda d, y: threshold_of(d, y, threshold)[0],
                             shapelets[0].delta)
        hit = dist < deltas[folds[ep]]
        return ep[hit], start[hit], np.zeros(int(hit.sum()), dtype=np.int64)
    lengths = [s.length for s in shapelets]
    kept = [(e[d < s.delta], d[d < s.delta], st[d < s.delta])
            for (e, d, st), s in zip(found, shapelets)]
    return merge_found(kept, lengths, [s.delta for s in shapelets],
                       [minima_order(m, rule) for m in lengths])


def assess_labels(scored_episodes, per_label, channels, rules, metric, threshold,
                  likely_hint, n_positive):
    """Estimated quality and causes of every learned label of one fit.

    Parameters
    ----------
    scored_episodes : ScoredEpisodes
    per_label : dict of str to list of Shapelet
    channels : sequence of str
        The channel order of the episodes.
    rules : dict of str to str
        Alg. 6's neighbourhood rule of every label.
    metric : str
    threshold : "kde", "max_ig" or float
        The fit's threshold method, applied again per fold.
    likely_hint : dict of str to float or None
        The likely count of a label's positive episodes from the detection-
        aware choice (its shortlisted candidates, :mod:`._refine`); without
        one, the median detection count of the positive episodes that hold a
        detection.
    n_positive : dict of str to int
        Positive episodes of every label in the whole training set (the
        episodes scored here may be a sample of it).

    Returns
    -------
    quality : dict of str to dict
        Per label: ``precision``, ``recall``, ``detected_share``,
        ``false_per_event`` (see :func:`weak_quality`), ``likely_count``,
        ``n_positive``,
        ``n_scored``, ``timed_precision`` and ``timed_recall`` (the event
        precision and recall, Alg. 7 with a 2 s tolerance, on the scored
        episodes whose times are given; NaN without any),
        ``timing_spread`` (s, NaN without timed episodes),
        ``causes`` (list of str), ``below_floor``, ``warn`` and a one-line
        ``summary``.
    """
    windows, times, sets, events, keep = scored_episodes
    labs = sorted(per_label)
    n = len(sets)
    membership = np.array([[lab in s for s in sets] for lab in labs],
                          dtype=bool).reshape(len(labs), n)
    partners = cooccurring_labels(membership, labs)
    specs, owner = [], []
    for j, lab in enumerate(labs):
        for s in per_label[lab]:
            specs.append((s.values, tuple(channels.index(c) for c in s.channels),
                          _ALL_MINIMA))
            owner.append(j)
    owner = np.array(owner, dtype=np.intp)
    found = detections_by_rule(windows, specs, sorted(set(rules.values())))
    source = {int(e): i for i, e in enumerate(keep)}
    out = {}
    for j, lab in enumerate(labs):
        shapelets = per_label[lab]
        mine = [found[rules[lab]][i] for i in np.flatnonzero(owner == j)]
        positive = membership[j]
        scored = np.ones(n, dtype=bool)
        for s in shapelets:
            if s.source_episode in source:
                scored[source[s.source_episode]] = False
        lengths = [s.length for s in shapelets]
        ep, start, rank = _detections(mine, shapelets, positive, threshold,
                                      rules[lab])
        counts = np.bincount(ep, minlength=n)
        likely = likely_hint.get(lab)
        if likely is None:
            fired = counts[positive & (counts > 0)]
            likely = float(np.median(fired)) if fired.size else 1.0
        q = weak_quality(counts[scored], positive[scored], likely)
        timed = [i for i in range(n) if events[i] is not None and scored[i]]
        detected = [np.array([float(event_time(times[i], int(st), lengths[r]))
                              for st, r in zip(start[ep == i], rank[ep == i])])
                    for i in timed]
        given = [np.array([t for label, t in events[i] if label == lab])
                 for i in timed]
        with_label = [k for k, i in enumerate(timed) if positive[i]]
        spread = timing_spread([detected[k] for k in with_label],
                               [given[k] for k in with_label])
        timed_p, timed_r = timed_quality(detected, given)
        quiet = any(matches_quiet(s.values, s.delta, metric) for s in shapelets)
        causes = label_causes(quiet=quiet, partners=partners.get(lab, []),
                              spread=spread, n_positive=n_positive[lab])
        low = below_floor(q)
        timed_low = bool(timed_p < QUALITY_FLOOR or timed_r < QUALITY_FLOOR)
        summary = (f"estimated precision {q['precision']:.2f}, recall "
                   f"{q['recall']:.2f}")
        if np.isfinite(timed_p):
            summary += (f" (on the timed episodes {timed_p:.2f}, "
                        f"{timed_r:.2f})")
        if causes:
            summary += ": " + ", ".join(causes)
        out[lab] = {
            "precision": float(q["precision"]), "recall": float(q["recall"]),
            "detected_share": float(q["detected_share"]),
            "false_per_event": float(q["false_per_event"]),
            "likely_count": max(1.0, float(round(likely))),
            "n_positive": int(n_positive[lab]), "n_scored": int(scored.sum()),
            "timed_precision": timed_p, "timed_recall": timed_r,
            "timing_spread": spread, "causes": causes, "below_floor": low,
            "warn": bool(low or timed_low or causes), "dropped": False,
            "summary": summary,
        }
    return out


def assess_fit(ctx, outcome, events, rng):
    """:func:`assess_labels` for the outcome of one fit.

    Parameters
    ----------
    ctx : FitContext
        The fit's episodes and settings (:mod:`._fit`).
    outcome : FitOutcome
        What the fit learned.
    events : list
        The given event times of every training episode (None where ``y``
        gave a label set), used for the timed columns only.
    rng : RandomState
        Draws the scored sample (after every draw of the fit itself).

    Returns
    -------
    quality : dict of str to dict
    """
    from ._fit import window_of

    per_label = outcome.per_label
    if not per_label:
        return {}
    labs = sorted(per_label)
    membership = np.array([[lab in s for s in ctx.sets] for lab in labs],
                          dtype=bool)
    scored = stratified_sample(membership, QUALITY_EPISODES, rng,
                               QUALITY_MIN_PER_CLASS)
    search = ctx.settings.search
    return assess_labels(
        ScoredEpisodes(ctx.windows([ctx.episodes[i] for i in scored]),
                       [ctx.times[i] for i in scored],
                       [ctx.sets[i] for i in scored],
                       [events[i] for i in scored], ctx.keep[scored]),
        per_label, ctx.channels,
        {lab: window_of(ctx.settings, outcome.report, lab) for lab in labs},
        search.metric, search.threshold,
        {lab: r.get("likely_count") for lab, r in outcome.report.items()},
        {lab: sum(lab in s for s in ctx.sets) for lab in labs})


def leave_out(quality, shapelets, per_label, alternatives):
    """Without the labels ``unreliable_labels="drop"`` leaves out of prediction.

    A label is left out when its weak estimate is below
    :data:`QUALITY_FLOOR` or its shapelet matches quiet windows (the timed
    estimate, which depends on event times, never decides).

    Returns
    -------
    quality, shapelets, per_label, alternatives : dict
        New dictionaries (``quality`` with ``dropped`` marks).
    reasons : dict of str to str
        The left-out labels, with the reason.
    """
    out = {lab: dict(q) for lab, q in quality.items()}
    reasons = {}
    for lab, q in out.items():
        if q["below_floor"] or "quiet shapelet" in q["causes"]:
            q["dropped"] = True
            reasons[lab] = "left out of prediction: " + q["summary"]
    return (out, {k: v for k, v in shapelets.items() if k not in reasons},
            {k: v for k, v in per_label.items() if k not in reasons},
            {k: v for k, v in alternatives.items() if k not in reasons}, reasons)


def warning_text(flagged) -> str:
    """One warning naming every flagged label with its estimate and causes."""
    parts = [f"{lab!r} ({q['summary']})" for lab, q in sorted(flagged.items())]
    return ("these labels may not work: " + "; ".join(parts)
            + f" (named: an estimate below {QUALITY_FLOOR}, from the training "
            "episodes alone, or a cause). See detector.label_report() and "
            "docs/will_it_work.md for what each cause means and what to do")


def report_rows(quality, per_label, skipped, rate) -> list:
    """The rows of the label report, one per label seen in ``y``.

    Parameters
    ----------
    quality : dict
        ``label_quality_`` (:func:`assess_labels`, with ``dropped`` marks).
    per_label : dict of str to list of Shapelet
        The kept shapelets.
    skipped : dict of str to str
        Labels not learned (or left out), with the reason.
    rate : float
        Working rate (Hz), for the shapelet length in seconds.

    Returns
    -------
    rows : list of dict
        With ``time offset [s]`` and ``offset spread [s]`` (the first
        shapelet's calibration, :mod:`skshapelet.learn._calibration`) when
        some shapelet was calibrated on given event times.
    """
    rows = []
    for lab in sorted(set(quality) | set(skipped) | set(per_label)):
        q = quality.get(lab)
        shapelets = per_label.get(lab, [])
        if q is not None and q.get("dropped"):
            status = "left out"
        elif lab in skipped or q is None:
            status = "not learned"
        else:
            status = "warning" if q["warn"] else "ok"
        nan = float("nan")
        rows.append({
            "label": lab,
            "status": status,
            "positive episodes": q["n_positive"] if q else np.nan,
            "channels": ",".join(shapelets[0].channels) if shapelets else "",
            "length [s]": (shapelets[0].length / rate if shapelets else nan),
            "est. precision": q["precision"] if q else nan,
            "est. recall": q["recall"] if q else nan,
            "timed precision": q.get("timed_precision", nan) if q else nan,
            "timed recall": q.get("timed_recall", nan) if q else nan,
            "false per event": q["false_per_event"] if q else nan,
            "likely count": q["likely_count"] if q else nan,
            "timing spread [s]": q["timing_spread"] if q else nan,
            "causes": ("; ".join(q["causes"]) if q else skipped.get(lab, "")),
        })
    if any(s.n_time_pairs for shapes in per_label.values() for s in shapes):
        # fitted with given times: where each label's event lies in its shapelet
        for row in rows:
            first = (per_label.get(row["label"]) or [None])[0]
            row["time offset [s]"] = first.time_offset if first else float("nan")
            row["offset spread [s]"] = (first.time_offset_spread if first
                                        else float("nan"))
    return rows
