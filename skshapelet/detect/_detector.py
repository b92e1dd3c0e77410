"""WeakShapeletEventDetector: learn event shapelets from weak labels (§3.4-3.5)."""

from __future__ import annotations

import copy
import warnings
from numbers import Integral, Real

import numpy as np
import pandas as pd
from joblib import delayed, effective_n_jobs
from sklearn.base import BaseEstimator, TransformerMixin
from sklearn.utils import check_random_state
from sklearn.utils.validation import check_is_fitted

from .. import __version__
from ..core._channels import THESIS_SIGMA_MIN, force_torque_kind
from ..core._compat import HasMethods, Interval, StrOptions
from ..core._compat import fit_context as _fit_context
from ..core._config import DEFAULT_CLUSTER_RADIUS, DEFAULT_DT_MAX
from ..core._data import check_collection, check_labels
from ..core._distance import METRIC_P, distance_profile
from ..core._normalization import estimate_noise_floor
from ..core._parallel import (
    MIN_PARALLEL_PREDICT_EPISODES,
    run_tasks,
    with_one_blas_thread,
)
from ..core._rate import (
    MAX_SHAPELET_SECONDS,
    RATE_TOLERANCE,
    WORKING_RATE,
    check_rates,
    check_time_unit,
    decimation_factor,
    episode_rate,
)
from ..core._shapelet import Shapelet
from ..learn._ambiguity import (
    MAX_CHECKED,
    AmbiguousLabelWarning,
    alternatives,
    match_times,
)
from ..learn._refine import (
    SampleWindows,
    best_match_of,
    choose_by_detections,
    choose_rule_and_candidate,
    detections_by_rule,
    detections_of,
    timed_detection_scores,
    weak_detection_scores,
)
from ..learn._search import (
    SHORTLIST_SIZE,
    Choice,
    SearchSettings,
    candidate_lengths,
    channel_subsets,
    learn_shapelets,
    stratified_sample,
)
from ..learn._thresholds import kde_threshold, label_scores
from ..preprocessing._np_normalizer import NpNormalizer
from ..preprocessing._transformers import Downsampler
from ._gaps import (
    default_gap_tolerance,
    detector_rate,
    merge_segment_events,
    split_at_gaps,
)
from ._minima import (
    AUTO_WINDOWS,
    detect_events,
    event_time,
    minima_order,
    shapelet_window,
)
from ._multi import all_shapelets, cross_suppress, merge_found, timed_f1

__all__ = ["WeakShapeletEventDetector"]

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

#: transform() value for an episode shorter than a shapelet: the largest
#: distance two normalised subsequences can have (Theorem 1).
NO_MATCH_DISTANCE = 2.0


def _resolve_sigma_min(spec, channels, episodes, min_length):
    """One noise floor per channel and the rule that gave it.

    ``spec`` is a float, an array, a dict by channel name or prefix, "auto" or
    None. None gives the thesis's floors (§4.2.6) to the channels whose names
    say they are force or torque axes
    (:func:`~skshapelet.core._channels.force_torque_kind`) and estimates every
    other channel's floor from the data ("auto",
    :func:`~skshapelet.core._normalization.estimate_noise_floor`).

    Returns
    -------
    sigma : ndarray of shape (n_channels,)
    rules : list of str
        Per channel ``"force"`` or ``"torque"`` (the thesis's floor),
        ``"auto"`` (estimated) or ``"given"`` (from ``spec``).
    """
    n = len(channels)
    if isinstance(spec, str):
        if spec != "auto":
            raise ValueError(f"sigma_min must be a number, an array, a dict or "
                             f"'auto', got {spec!r}")
        return (np.array([estimate_noise_floor(episodes, i, min_length)
                          for i in range(n)]), ["auto"] * n)
    if spec is None:
        out, rules = np.empty(n), []
        for i, name in enumerate(channels):
            kind = force_torque_kind(name)
            if kind is None:
                out[i] = estimate_noise_floor(episodes, i, min_length)
                rules.append("auto")
            else:
                out[i] = THESIS_SIGMA_MIN[kind]
                rules.append(kind)
    elif isinstance(spec, dict):
        bad = {k: v for k, v in spec.items()
               if isinstance(v, (bool, np.bool_))
               or not isinstance(v, (Real, np.number))}
        if bad:
            raise TypeError(f"sigma_min values must be numbers, got {bad}")
        out = np.empty(n)
        missing = []
        for i, name in enumerate(channels):
            if name in spec:
                out[i] = spec[name]
                continue
            prefixes = [k for k in spec if isinstance(k, str) and name.startswith(k)]
            if prefixes:
                out[i] = spec[max(prefixes, key=len)]
            else:
                missing.append(name)
        if missing:
            raise ValueError(
                f"sigma_min has no entry for channel(s) {missing}; give a value "
                "for every channel name or prefix, a number, or 'auto'"
            )
        rules = ["given"] * n
    else:
        try:
            out = np.asarray(spec, dtype=np.float64)
        except (TypeError, ValueError):
            raise TypeError(f"sigma_min must be a number, an array of numbers, a "
                            f"dict or 'auto', got {spec!r}") from None
        if out.ndim == 0:
            out = np.full(n, float(out))
        elif out.ndim > 1 or out.shape != (n,):
            raise ValueError(f"sigma_min has {out.size} values but there are {n} "
                             f"channels {list(channels)}")
        rules = ["given"] * n
    if not np.all(np.isfinite(out)) or np.any(out < 0):
        raise ValueError(f"sigma_min must be finite and non-negative, got {out}")
    return out, rules


def _shapelet(label, chosen, groups, keep, channels, times, fit_order,
              window=None):
    """The :class:`Shapelet` of a candidate ``(group, index, delta, ig, q)``.

    ``channels`` is the (sorted) order the model learns in, ``fit_order`` the
    user's column order, which ``channel_indices`` refer to; ``window`` the
    Alg. 6 rule chosen by ``suppression_window="auto"`` (None otherwise).
    """
    g, k, delta, ig, q = chosen
    group = groups[g]
    ep = int(keep[group.episodes[k]])
    start = int(group.starts[k])
    return Shapelet(
        label=label,
        values=np.array(group.values[k]),
        channels=tuple(channels[c] for c in group.channels),
        channel_indices=tuple(fit_order.index(channels[c]) for c in group.channels),
        delta=float(delta),
        info_gain=float(ig),
        quality=float(q),
        source_episode=ep,
        source_start=start,
        source_time=float(event_time(times[ep], start, group.length)),
        window=window,
    )


def _ambiguity_message(ambiguous, sets):
    """One warning text naming every ambiguous label."""
    parts = []
    for lab, alts in sorted(ambiguous.items()):
        a = alts[0]
        where = f"{abs(a['offset']):.1f} s {'after' if a['offset'] > 0 else 'before'}"
        parts.append(
            f"{lab!r}: {len(alts)} distinct shapelet(s) explain it almost as well "
            f"(information gain {a['info_gain']:.3f}), matching {where} in "
            f"{a['n_episodes']} of {a['n_positive']} sampled episodes with the label")
    return ("weak labels do not tell which shape is the event for "
            + "; ".join(parts) + ". Check detector.alternatives_ (and "
            "skshapelet.plotting.plot_alternatives), or give the times of a few "
            "events and fit with use_event_times=True")


def _episode_events(values, times, shapelets, p, sigma, metric, window):
    """Alg. 6 for every shapelet on one episode, events sorted by time.

    The detections of a label with several shapelets are merged by the
    cross-shapelet suppression of :func:`skshapelet.detect._multi.cross_suppress`
    (the online detector applies the same rule).
    """
    events = []
    n_of: dict = {}
    for s in shapelets:
        n_of[s.label] = n_of.get(s.label, 0) + 1
    multi: dict = {}  # label -> detections (c2, score, rank, order, event)
    rank_of: dict = {}
    for s in shapelets:
        rank = rank_of[s.label] = rank_of.get(s.label, -1) + 1
        idx = list(s.channel_indices)
        profile = distance_profile(values, idx, s.values, p, sigma[idx], metric)
        if profile.size == 0:
            continue
        starts = detect_events(profile, s.delta, s.length,
                               shapelet_window(window, s))
        for start, t in zip(starts, np.atleast_1d(event_time(times, starts,
                                                             s.length))):
            event = (s.label, float(t), float(profile[start]))
            if n_of[s.label] == 1:
                events.append(event)
            else:
                multi.setdefault(s.label, []).append(
                    (2 * int(start) + s.length, event[2] / s.delta, rank,
                     minima_order(s.length, shapelet_window(window, s)), event))
    for found in multi.values():
        keep = cross_suppress(*zip(*[f[:4] for f in found]))
        events += [f[4] for f, k in zip(found, keep) if k]
    events.sort(key=lambda e: (e[1], e[0]))
    return events


def _episode_bmd(values, shapelets, p, sigma, metric, window):
    out = np.full(len(shapelets), NO_MATCH_DISTANCE)
    for j, s in enumerate(shapelets):
        idx = list(s.channel_indices)
        profile = distance_profile(values, idx, s.values, p, sigma[idx], metric)
        if profile.size:
            out[j] = profile.min()
    return out


class WeakShapeletEventDetector(TransformerMixin, BaseEstimator):
    """Learn one shapelet per event from weakly labelled episodes and detect events.

    Each training episode is labelled only with the *set* of events that
    occurred in it. For every label the detector learns a multidimensional
    shapelet (a short n_p-normalised force/torque profile on a few channels)
    and a distance threshold delta, so that episodes with the label contain a
    window closer than delta and episodes without it do not (thesis §3.4,
    Alg. 1). Detection reports every relative minimum of ``min(delta, BMD)``
    over a stream (thesis §3.5, Alg. 6).

    Parameters
    ----------
    metric : {"euclidean", "manhattan", "angular"}, default="euclidean"
        Distance between normalised subsequences (thesis §3.4.2.2): euclidean
        with n2, manhattan with n1 or angular (Eq. 3.7/3.26) with n2
        normalisation.
    normalizer : NpNormalizer or None, default=None
        The normalisation inside the best match distance. None builds
        ``NpNormalizer(p, sigma_min)`` with ``p`` matching ``metric``; a given
        normaliser's ``sigma_min`` is used instead of this estimator's.
    sigma_min : float, array-like, dict, "auto" or None, default=None
        Noise floor per channel below which a window's channel becomes the zero
        vector (thesis §3.4.2). A dict maps channel names or name prefixes to
        values. None gives the thesis's floors (§4.2.6), 0.4 N and 0.08 N m, to
        the channels whose names say they are force or torque axes (``fx`` ...
        ``tz`` and the aliases of :mod:`skshapelet.core._channels`, such as
        ``force_x``, ``Fx``, ``left_tz`` or ``wrench.torque.z``; not every name
        that starts with f or t) and ``"auto"`` to every other channel.
        ``"auto"`` estimates each channel's floor from the data, see
        :func:`skshapelet.core._normalization.estimate_noise_floor`. The rule
        used per channel is in ``sigma_min_rule_``.
    threshold : "kde", "max_ig" or float, default="kde"
        How delta is chosen (thesis §3.4.3): KDE-delta (Alg. 3), max-IG-delta
        (Alg. 2) or a fixed delta for every shapelet (§3.4.3.3).
    max_length : int or None, default=None
        Longest shapelet, in samples at the working rate (``sl_max`` of Eq.
        3.14). None: 2 s worth (50 samples at the thesis's 25 Hz), at any
        sampling rate.
    n_lengths : int, default=3
        Number of shapelet lengths (``N_max`` of Eq. 3.14): lengths
        ``floor(max_length * i / n_lengths)``.
    max_dims : int, default=3
        Largest channel subset of a shapelet (``dim_max``).
    channel_search : {"auto", "forward", "exhaustive"}, default="auto"
        Which channel subsets are searched. "exhaustive" scores every subset
        of at most ``max_dims`` channels (thesis Alg. 1), a number that grows
        like ``n_channels ** max_dims``. "forward" scores every single
        channel, then per label extends its best few subsets one channel at
        a time with its best single channels, keeping a larger subset only
        when it raises the information gain; its cost grows about linearly
        with the number of channels (see ``docs/scaling.md``). "auto" runs
        the forward search where it scores fewer subsets than the exhaustive
        one could (with ``max_dims=3`` and ten labels: above 9 channels);
        ``channel_search_`` records the search run.
    extrema_window : int, float or None, default=None
        Candidates are centred on extrema within ``±extrema_window`` samples of
        each channel and its derivative (``w_ext``, thesis §3.4.4.1). None or
        ``inf`` uses global extrema only (thesis §4.2.6).
    cluster_radius : float or "auto", default="auto"
        ``d_max`` of the candidate clustering (Alg. 5); "auto" is 0.5 for the
        euclidean and manhattan metrics and 0.15 for the angular one. 0 turns
        clustering off.
    sampling_rate : float, default=25.0
        Sampling rate in Hz of numpy input (DataFrames carry their time index).
    working_rate : float or None, default=25.0
        Rate (Hz) at which shapelets are learned and matched. Data faster than
        twice this rate are first decimated by the largest integer factor that
        keeps them at or above it, with the causal anti-aliasing filter of
        ``Downsampler(causal=True)`` (the same in fit, predict and
        :meth:`stream`; event times stay aligned with the raw data). None
        works at the data's own rate. Predicting data whose rate does not
        come down to the fitted rate warns (:class:`SamplingRateWarning`); a
        time index in ms or ns is an error. See ``docs/precision.md``.
    screen_size : int or None, default=128
        Screening of the cluster centres (not in the thesis; see
        ``docs/scaling.md``): with more training episodes than this, every
        centre is first scored on a label-stratified random sample of about
        ``screen_size`` episodes, and only the ``screen_top_k`` best centres per
        label (by the gain and quality of the threshold method; Alg. 2 gains
        for KDE-delta) are scored on all episodes, where Alg. 1 then chooses
        among them exactly as the thesis does. The screening itself runs in
        two rounds: every centre on a stratified half of the sample, the
        ``4 * screen_top_k`` best per label on the whole sample. ``None``
        scores every centre on every episode (thesis Alg. 1).
    screen_top_k : int, default=256
        Centres per label kept by the screening.
    max_source_episodes : int or None, default=1000
        Candidates are cut from a label-stratified random sample of at most
        about this many training episodes (every label keeps at least 16 of
        its positive and negative episodes or all of them); the gains are still
        computed on every episode. ``None`` cuts candidates from every episode
        (thesis Alg. 4). Bounds the number of cluster centres, so that the fit
        time grows about linearly with the number of episodes beyond it.
    selection : {"detections", "gain"}, default="detections"
        How Alg. 1 chooses among the candidates of a label. ``"gain"`` is the
        thesis: the largest information gain of the best match distances (then
        the largest quality). ``"detections"`` (not in the thesis) runs Alg. 6
        on the training episodes for the candidates whose gain is within 5 %
        of the best and keeps the one with the best weak detection F1: a
        detection in an episode without the label is a false positive, and
        detections beyond an episode's likely number of events are surplus
        (see ``docs/precision.md``); ties keep the thesis's order.
    use_event_times : bool, default=False
        Partial supervision (not in the thesis). False: ``fit`` uses only the
        label set of every episode, whatever form ``y`` has. True: the times of
        the episodes whose ``y`` entry is a list of ``(label, time)`` events
        steer the choice (``y`` may mix such lists with label sets): candidates
        are also cut at the given events, and among the candidates of near-best
        gain those whose detections fall near the given times of their label
        win (see ``docs/precision.md``). Episodes given as label sets stay
        weakly supervised.
    max_shapelets_per_label : int, default=1
        Up to this many shapelets per label (not in the thesis, whose Def. 18
        gives one): for an event whose positive episodes fall into families
        that no single shapelet covers. After a label's first shapelet is
        chosen, the search runs again on the positive episodes where none of
        its shapelets fires against the episodes without the label; the
        shapelet it finds is kept only if it raises the label's weak
        detection F1 on the training episodes by at least 0.02 (and, with
        ``use_event_times``, does not lower the event F1 on the timed
        episodes), so a label may keep fewer. The detections of a label's
        shapelets are merged: two within the suppression neighbourhood of
        either are one event, the one deeper below its own threshold is kept
        (see ``docs/multimodal.md``). 1 is the thesis's model and the default:
        measured on the simulator, HIRO and the synthetic contact shapes, 2
        never lowered a label's F1 and covered a two-shape event fully (recall
        0.48 to 1.00), but gained little on the simulator and nothing on HIRO
        while fitting up to 1.44x slower.
    suppression_window : {"shapelet", "half_shapelet", "auto"}, default="shapelet"
        Neighbourhood in which a detection must be the smallest value of
        ``min(delta, BMD)`` (thesis Alg. 6, "a relative minimum in an area the
        length of the shapelet"): ``"shapelet"`` is ``±len(s)`` windows, Alg.
        6's ``relative_minima(d, len(s))`` read literally, so an event longer
        than its shapelet, or with inner structure, gives one detection;
        ``"half_shapelet"`` is ``±len(s) // 2`` (skshapelet 0.1, the window of
        total width ``len(s)``). ``"auto"`` chooses one of the two per label at
        fit time, with the shapelet (``selection="detections"``): the pair
        with the best weak detection F1, where the likely number of events of
        a positive episode is counted under ``"half_shapelet"``, so events that
        repeat within a shapelet length (several screws in a second) keep
        ``"half_shapelet"`` and events that give two minima keep
        ``"shapelet"``; the rule is stored in each shapelet's ``window``.
        Batch and online detection use the same rule;
        the online confirmation delay is ``len(s) - 1`` samples plus this
        half-width. See ``docs/precision.md`` for the measured effect.
    n_jobs : int or None, default=None
        Parallel jobs through joblib (the active backend is used, e.g. dask).
    random_state : int, RandomState instance or None, default=None
        Seeds the random seed order of the clustering (Alg. 5) and the
        samples of ``max_source_episodes`` and ``screen_size``.
    verbose : int, default=0
        joblib progress output.

    Attributes
    ----------
    classes_ : ndarray of str
        The labels a shapelet was learned for, sorted.
    shapelets_ : dict of str to Shapelet
        The learned shapelet of every label in ``classes_`` (its first one
        when it has several).
    shapelets_per_label_ : dict of str to list of Shapelet
        Every shapelet of every label, the first being ``shapelets_[label]``;
        one each with ``max_shapelets_per_label=1``.
    alternatives_ : dict of str to list of dict
        For every label in ``classes_``, the distinct alternatives to its
        shapelet (not in the thesis): candidates whose gain is within 20 % of
        the best and whose matches in the same positive episodes lie more than
        2 s away, so that weak labels cannot tell
        which shape is the event. Each is a dict with ``shapelet``
        (:class:`Shapelet`; its ``delta`` is the max-IG threshold),
        ``info_gain``, ``offset`` (median time of its match minus the chosen
        shapelet's, s), ``n_episodes`` (sampled positive episodes where both
        fire) and ``n_positive``. Empty lists when none; an
        :class:`AmbiguousLabelWarning` names every label that has some.
    skipped_labels_ : dict of str to str
        Labels seen in ``y`` that could not be learned, with the reason.
    n_candidates_ : dict of str to int
        Candidate counts after each stage (thesis Table H.2): all windows of
        the candidate lengths and channel subsets (``"windows"``), centred on
        extrema (``"extrema"``), without zero vectors (``"nonzero"``), cluster
        centres (``"clusters"``), centres scored on all episodes after the
        screening (``"screened"``, equal to ``"clusters"`` without screening).
    sigma_min_ : ndarray of shape ``(n_features_in_,)``
        The noise floor used for every channel.
    sigma_min_rule_ : dict of str to str
        For every channel, the rule its floor came from: ``"force"`` or
        ``"torque"`` (the thesis's floor for a channel named as a force or
        torque axis), ``"auto"`` (estimated from the data) or ``"given"``
        (from ``sigma_min`` or ``normalizer``).
    normalizer_ : NpNormalizer
        The n_p normalisation (Eq. 3.6) that detection applies to every window:
        ``p`` of the metric (or of ``normalizer``) and ``sigma_min_``.
    cluster_radius_ : float
        The cluster radius used.
    lengths_ : list of int
        The candidate shapelet lengths.
    sampling_rate_ : float
        Sampling rate of the training data (Hz), used by :meth:`stream` when a
        stream has no timestamps.
    working_rate_ : float
        The rate the shapelets were learned at: ``sampling_rate_`` divided by
        the decimation factor.
    resampler_ : Downsampler or None
        The causal decimation applied to the data before learning and
        detection (None when the data are used at their own rate).
    n_features_in_ : int
        Number of channels.
    feature_names_in_ : ndarray of str
        Channel names in the order of the training data's columns; later
        DataFrames are matched by name (any column order), numpy input must
        have its columns in this order. The model itself is learned in
        sorted-name order, so it does not depend on the column order.

    See Also
    --------
    OnlineEventDetector : Sample-by-sample detection with a fitted detector.
    skshapelet.metrics.make_event_scorer : The event-aware scorer.

    Notes
    -----
    ``fit`` uses only the label set of every episode: timed labels are
    accepted and their times ignored. A label present in every training
    episode, or in none, cannot be learned and is skipped with a warning.

    References
    ----------
    .. [1] Weakly supervised multidimensional shapelets for contact event
       detection in robotic wiping (thesis in ``shared/seed``), §3.4-3.5.

    Examples
    --------
    >>> import numpy as np
    >>> from skshapelet import WeakShapeletEventDetector
    >>> rng = np.random.RandomState(0)
    >>> bump = np.sin(np.linspace(0, np.pi, 12)) * 3
    >>> X, y = [], []
    >>> for i in range(20):
    ...     x = rng.normal(0, 0.05, (100, 1))
    ...     if i % 2:
    ...         x[40:52, 0] += bump
    ...     X.append(x)
    ...     y.append({"bump"} if i % 2 else set())
    >>> det = WeakShapeletEventDetector(max_length=12, n_lengths=1,
    ...                                 sigma_min=0.2, random_state=0).fit(X, y)
    >>> det.classes_
    array(['bump'], dtype=object)
    >>> [(label, round(t, 2)) for label, t, _ in det.predict_events(X[1:2])[0]]
    [('bump', 1.64)]
    """

    _parameter_constraints: dict = {
        "metric": [StrOptions({"euclidean", "manhattan", "angular"})],
        "normalizer": [HasMethods(["transform"]), None],
        "sigma_min": [Interval(Real, 0, None, closed="left"), "array-like", dict,
                      StrOptions({"auto"}), None],
        "threshold": [StrOptions({"kde", "max_ig"}),
                      Interval(Real, 0, None, closed="neither")],
        "max_length": [Interval(Integral, 2, None, closed="left"), None],
        "n_lengths": [Interval(Integral, 1, None, closed="left")],
        "max_dims": [Interval(Integral, 1, None, closed="left")],
        "channel_search": [StrOptions({"auto", "forward", "exhaustive"})],
        "extrema_window": [Interval(Real, 1, None, closed="left"), None],
        "cluster_radius": [Interval(Real, 0, None, closed="left"),
                           StrOptions({"auto"})],
        "sampling_rate": [Interval(Real, 0, None, closed="neither")],
        "working_rate": [Interval(Real, 0, None, closed="neither"), None],
        "screen_size": [Interval(Integral, 2, None, closed="left"), None],
        "screen_top_k": [Interval(Integral, 1, None, closed="left")],
        "max_source_episodes": [Interval(Integral, 1, None, closed="left"), None],
        "suppression_window": [StrOptions({"shapelet", "half_shapelet", "auto"})],
        "selection": [StrOptions({"detections", "gain"})],
        "use_event_times": ["boolean"],
        "max_shapelets_per_label": [Interval(Integral, 1, None, closed="left")],
        "n_jobs": [Interval(Integral, None, -1, closed="right"),
                   Interval(Integral, 1, None, closed="left"), None],
        "random_state": ["random_state"],
        "verbose": ["verbose"],
    }

    def __init__(
        self,
        metric="euclidean",
        *,
        normalizer=None,
        sigma_min=None,
        threshold="kde",
        max_length=None,
        n_lengths=3,
        max_dims=3,
        channel_search="auto",
        extrema_window=None,
        cluster_radius="auto",
        sampling_rate=25.0,
        working_rate=WORKING_RATE,
        screen_size=128,
        screen_top_k=256,
        max_source_episodes=1000,
        suppression_window="shapelet",
        selection="detections",
        use_event_times=False,
        max_shapelets_per_label=1,
        n_jobs=None,
        random_state=None,
        verbose=0,
    ):
        self.metric = metric
        self.normalizer = normalizer
        self.sigma_min = sigma_min
        self.threshold = threshold
        self.max_length = max_length
        self.n_lengths = n_lengths
        self.max_dims = max_dims
        self.channel_search = channel_search
        self.extrema_window = extrema_window
        self.cluster_radius = cluster_radius
        self.sampling_rate = sampling_rate
        self.working_rate = working_rate
        self.screen_size = screen_size
        self.screen_top_k = screen_top_k
        self.max_source_episodes = max_source_episodes
        self.suppression_window = suppression_window
        self.selection = selection
        self.use_event_times = use_event_times
        self.max_shapelets_per_label = max_shapelets_per_label
        self.n_jobs = n_jobs
        self.random_state = random_state
        self.verbose = verbose

    # ------------------------------------------------------------------ helpers
    def _norm_p(self):
        if self.normalizer is None:
            return METRIC_P[self.metric]
        return float(self.normalizer.p)

    def _check_X(self, X):
        """Validate episodes to predict, check their rate, bring them to the model's."""
        check_is_fitted(self, "shapelets_")
        collection = check_collection(X, sampling_rate=self.sampling_rate,
                                      channels=list(self.feature_names_in_))
        check_rates([episode_rate(t) for t in collection.times],
                    self.sampling_rate_, self.working_rate, self.working_rate_)
        return self._to_working_rate(collection)

    def _at_working_rate(self):
        """A view of the model without ``resampler_``, for data at ``working_rate_``.

        :class:`OnlineEventDetector` streams a resampling model as the
        resampler followed by this view of it.
        """
        core = copy.copy(self)
        core.resampler_ = None
        core.sampling_rate = core.sampling_rate_ = self.working_rate_
        return core

    def _to_working_rate(self, collection):
        """The collection decimated to the working rate (itself without ``resampler_``).

        Episodes at the training rate go through ``resampler_``; an episode
        at another rate gets the causal decimation its own rate needs
        (:func:`~skshapelet.core._rate.decimation_factor`), so that a 500 Hz
        recording reaches a model fitted on 200 Hz data at 25 Hz as well.
        """
        if self.resampler_ is None:
            return collection
        rates = [episode_rate(t) for t in collection.times]
        fitted = self.resampler_.factor_
        out = []
        for v, t, rate in zip(collection.values, collection.times, rates):
            frame = pd.DataFrame(v, index=pd.Index(t, name="time"),
                                 columns=list(collection.channels))
            factor = (fitted if np.isnan(rate)
                      else decimation_factor(rate, self.working_rate))
            if factor == fitted and (np.isnan(rate) or abs(
                    rate / self.resampler_.source_rate_ - 1) <= RATE_TOLERANCE):
                out.append(self.resampler_.transform([frame])[0])
            elif factor > 1:
                resampler = Downsampler(target_rate=rate / factor, source_rate=rate,
                                        causal=True).fit([frame.iloc[:2]])
                out.append(resampler.transform([frame])[0])
            else:
                out.append(frame)
        return check_collection(out, channels=list(collection.channels))

    # ---------------------------------------------------------------------- fit
    @_fit_context(prefer_skip_nested_validation=True)
    @with_one_blas_thread  # the same model whatever the BLAS thread count
    def fit(self, X, y):
        """Learn a shapelet and a threshold for every label.

        Parameters
        ----------
        X : list of DataFrame, list of ndarray or ndarray of shape \
(n_episodes, n_samples, n_channels)
            Training episodes (SPEC §2).
        y : sequence of label sets or of timed event lists
            One entry per episode; only the set of labels is used.

        Returns
        -------
        self : WeakShapeletEventDetector
        """
        rng = check_random_state(self.random_state)
        collection = check_collection(X, sampling_rate=self.sampling_rate)
        fit_order = collection.channels  # the user's order: feature_names_in_
        if collection.kind == "frames":
            # DataFrame channels are matched by name: learn in a canonical order
            # so that the model does not depend on the column order
            collection = collection.select(sorted(collection.channels))
        # timed entries may be mixed with label sets; their times are only
        # used with use_event_times=True
        labels = check_labels(y, len(collection), collection=collection,
                              partial=True)
        steps = np.concatenate([np.diff(t) for t in collection.times if t.size > 1]
                               or [np.array([1.0 / self.sampling_rate])])
        self.sampling_rate_ = float(1.0 / np.median(steps))
        check_time_unit(self.sampling_rate_, "the training episodes")
        factor = decimation_factor(self.sampling_rate_, self.working_rate)
        self.working_rate_ = self.sampling_rate_ / factor
        self.resampler_ = None
        if factor > 1:
            self.resampler_ = Downsampler(
                target_rate=self.working_rate_, source_rate=self.sampling_rate_,
                causal=True).fit([pd.DataFrame(
                    collection.values[0][:2], columns=list(collection.channels),
                    index=pd.Index(collection.times[0][:2], name="time"))])
            collection = self._to_working_rate(collection)
        max_length = (self.max_length if self.max_length is not None else
                      max(2, int(round(MAX_SHAPELET_SECONDS * self.working_rate_))))
        lengths = candidate_lengths(max_length, self.n_lengths)
        channels = collection.channels
        if self.normalizer is not None and not isinstance(self.normalizer,
                                                           NpNormalizer):
            raise TypeError("normalizer must be an NpNormalizer or None, got "
                            f"{type(self.normalizer).__name__}")
        p = self._norm_p()
        if self.normalizer is not None:
            if p != METRIC_P[self.metric]:
                warnings.warn(
                    f"metric={self.metric!r} is paired with n{METRIC_P[self.metric]}"
                    f" normalisation in the thesis; with p={p:g} distances are no "
                    "longer bounded by 2 (Theorem 1)", UserWarning, stacklevel=3)

        n_samples = collection.lengths
        keep = np.flatnonzero(n_samples >= max(lengths))
        if keep.size == 0:
            raise ValueError(
                f"every episode is shorter than the longest shapelet "
                f"({max(lengths)} samples); lower max_length"
            )
        if keep.size < len(collection):
            short = np.flatnonzero(n_samples < max(lengths)).tolist()
            warnings.warn(
                f"{len(short)} episode(s) shorter than the longest shapelet "
                f"({max(lengths)} samples) are skipped: episode "
                + ", episode ".join(map(str, short[:10]))
                + (" ..." if len(short) > 10 else ""), UserWarning, stacklevel=3)
        episodes = [collection.values[i] for i in keep]
        episode_times = [collection.times[i] for i in keep]
        sets = [labels.sets[i] for i in keep]
        # partial supervision: the given events of the timed episodes
        given = [None] * len(keep)
        if self.use_event_times and labels.events is not None:
            given = [labels.events[i] for i in keep]

        sigma_spec = (self.sigma_min if self.normalizer is None
                      else self.normalizer.sigma_min)
        self.sigma_min_, sigma_rules = _resolve_sigma_min(
            sigma_spec, channels, episodes, min(lengths))
        self.cluster_radius_ = float(
            DEFAULT_CLUSTER_RADIUS[self.metric] if self.cluster_radius == "auto"
            else self.cluster_radius)
        window = self.extrema_window
        window = None if window is None or not np.isfinite(window) else int(window)

        learnable, skipped = [], {}
        n = len(episodes)
        for lab in labels.classes:
            count = sum(lab in s for s in sets)
            if count == n or count == 0:
                skipped[lab] = ("present in every training episode" if count == n
                                else "present in no usable training episode")
            else:
                learnable.append(lab)
        for lab, why in skipped.items():
            warnings.warn(f"label {lab!r} cannot be learned: {why}; it is skipped",
                          UserWarning, stacklevel=3)

        from ..learn._budget import (  # refuse an exploding search
            check_search_budget,
            resolve_channel_search,
        )
        self.channel_search_ = resolve_channel_search(
            self.channel_search, len(channels), self.max_dims, len(learnable))
        check_search_budget(len(channels), self.max_dims, len(lengths),
                            self.channel_search_, len(learnable))
        search = dict(lengths=lengths, n_channels=len(channels), p=p, window=window)
        result = self._search(episodes, sets, learnable, rng, search,
                              self._event_positions(given, episode_times),
                              self.max_source_episodes)
        self.selection_report_ = {}
        learned = [lab for lab in learnable if lab in result.best]
        membership = np.array([[lab in s for s in sets] for lab in learned],
                              dtype=bool).reshape(len(learned), len(episodes))
        sample = stratified_sample(membership, REFINE_EPISODES, rng,
                                   REFINE_MIN_PER_CLASS)
        # the sample's windows, prepared once for every detection-aware step
        prepared = SampleWindows([episodes[i] for i in sample], p, self.sigma_min_,
                                 self.metric)
        if self.selection == "detections":
            self.selection_report_ = self._choose_by_detections(
                result, sets, sample, prepared, given)
        if any(g is not None for g in given):
            self._choose_with_times(result, episodes, episode_times, sets, given,
                                    p, sample, learned, prepared)
        shapelets = {}
        for lab in learnable:
            if lab not in result.best:
                skipped[lab] = "no candidate separates its episodes"
                warnings.warn(f"label {lab!r} cannot be learned: no candidate "
                              "separates its episodes; it is skipped",
                              UserWarning, stacklevel=3)
                continue
            shapelets[lab] = _shapelet(lab, result.best[lab], result.groups,
                                       keep, channels, collection.times, fit_order,
                                       self._learned_window(lab))
        self.alternatives_ = self._find_alternatives(
            result, episodes, [collection.times[i] for i in keep], sets, p,
            sample, keep, channels, collection.times, fit_order, prepared)
        ambiguous = {lab: alt for lab, alt in self.alternatives_.items() if alt}
        if ambiguous:
            warnings.warn(_ambiguity_message(ambiguous, sets),
                          AmbiguousLabelWarning, stacklevel=3)
        per_label = {lab: [s] for lab, s in shapelets.items()}
        if self.max_shapelets_per_label > 1:
            labs = sorted(shapelets)
            groups = result.groups
            firsts = [(groups[g].values[k], groups[g].channels, float(d))
                      for g, k, d, *_ in (result.best[lab] for lab in labs)]
            # every label's first shapelet on every episode, in one pass
            rules = sorted({self._window_of(lab) for lab in labs})
            by_rule = detections_by_rule(
                SampleWindows(episodes, p, self.sigma_min_, self.metric), firsts,
                rules)
            found = [by_rule[self._window_of(lab)][j] for j, lab in enumerate(labs)]
            for lab, spec, f in zip(labs, firsts, found):
                per_label[lab] += self._cover(
                    lab, spec, f, episodes, episode_times, sets, given, p, rng,
                    search, keep, channels, collection.times, fit_order)
        self.shapelets_ = shapelets
        self.shapelets_per_label_ = per_label
        self.classes_ = np.array(sorted(shapelets), dtype=object)
        self.skipped_labels_ = skipped
        self.n_candidates_ = result.n_candidates
        self.lengths_ = lengths
        self.n_features_in_ = len(channels)
        # learned in sorted order; attributes follow the user's order (sklearn)
        self.sigma_min_ = self.sigma_min_[[channels.index(c) for c in fit_order]]
        self.sigma_min_rule_ = {c: sigma_rules[channels.index(c)] for c in fit_order}
        # the Eq. 3.6 normaliser that detection applies to every window, in
        # the fitted column order (fit checks sigma_min_; nothing is learned)
        self.normalizer_ = NpNormalizer(p=p, sigma_min=self.sigma_min_).fit(
            np.zeros((1, min(lengths), len(channels))))
        self.feature_names_in_ = np.array(fit_order, dtype=object)
        self._skshapelet_version = __version__
        return self

    def _window_of(self, label):
        """Alg. 6's rule for a label during fit (the "auto" choice, if any)."""
        if self.suppression_window != "auto":
            return self.suppression_window
        return self.selection_report_.get(label, {}).get("window", AUTO_WINDOWS[0])

    def _learned_window(self, label):
        """The rule a shapelet of ``label`` keeps: the "auto" choice, else None."""
        return self._window_of(label) if self.suppression_window == "auto" else None

    def _cover(self, lab, first, first_found, episodes, times, sets, given, p,
               rng, search, keep, channels, all_times, fit_order):
        """Further shapelets of ``lab`` for the positive episodes it misses.

        ``first`` is the label's chosen candidate ``(values, channels,
        delta)``, ``first_found`` its detections on ``episodes``.

        While the label has fewer than ``max_shapelets_per_label`` shapelets
        and at least :data:`MIN_UNCOVERED` (and :data:`MIN_UNCOVERED_SHARE`)
        of its positive training episodes hold no detection of them, Alg. 1
        runs again on those episodes against every episode without the
        label, cutting candidates
        from them (and from about :data:`COVER_SOURCES` others). Among its
        shortlist (and, with given times, the candidate that matches them
        best) the one whose addition gives the label's merged detections
        (:func:`~skshapelet.detect._multi.merge_found`) the best weak detection F1
        on every training episode, without lowering the event F1 on the timed
        episodes, is kept when that F1 rises by at least
        :data:`MIN_COVER_GAIN`. Records what each step
        bought in ``selection_report_[lab]["cover"]``.
        """
        positive = np.array([lab in s for s in sets])
        window = self._window_of(lab)

        def spec_of(cand, grp):
            g, k, delta = cand[:3]
            return (grp[g].values[k], grp[g].channels, float(delta))

        specs, found = [first], [first_found]
        # with given times of the label: every timed episode is checked
        timed = [i for i, g in enumerate(given) if g is not None]
        if not any(label == lab for i in timed for label, _ in given[i]):
            timed = []
        want = [np.array([t for label, t in given[i] if label == lab])
                for i in timed]

        def scores(found_, specs_):
            lengths = [v.shape[0] for v, _, _ in specs_]
            ep, start, rank = merge_found(
                found_, lengths, [d for _, _, d in specs_],
                [minima_order(n, window) for n in lengths])
            counts = np.bincount(ep, minlength=len(episodes))
            at = [np.array([float(event_time(times[i], int(st), lengths[r]))
                            for st, r in zip(start[ep == i], rank[ep == i])])
                  for i in timed]
            return counts, timed_f1(at, want, DEFAULT_DT_MAX)

        counts, t_f1 = scores(found, specs)
        report, extra = [], []
        while len(specs) < self.max_shapelets_per_label:
            uncovered = np.flatnonzero(positive & (counts == 0))
            step = {"n_positive": int(positive.sum()),
                    "n_uncovered": int(uncovered.size)}
            report.append(step)
            if uncovered.size < max(MIN_UNCOVERED,
                                    MIN_UNCOVERED_SHARE * positive.sum()):
                step["kept"] = False
                break
            subset = np.union1d(uncovered, np.flatnonzero(~positive))
            sub_eps = [episodes[i] for i in subset]
            sub_sets = [sets[i] for i in subset]
            sub_given = [given[i] for i in subset]
            sub_times = [times[i] for i in subset]
            # the uncovered episodes are always candidate sources (and the
            # timed ones are also cut at their given events)
            forced = {int(j): np.empty(0, np.intp)
                      for j in np.searchsorted(subset, uncovered)}
            forced.update(self._event_positions(sub_given, sub_times) or {})
            sub = self._search(sub_eps, sub_sets, [lab], rng, search, forced,
                               COVER_SOURCES)
            if lab not in sub.best:
                step["kept"] = False
                break
            # the shortlist (Alg. 1's choice first) and, with given times, the
            # candidate that matches them best; each is judged by the label's
            # merged detections on every training episode
            cands = list(sub.shortlists.get(lab) or [sub.best[lab]])
            if any(g is not None for g in sub_given):
                member = np.array([[lab in x for x in sub_sets]])
                sub_sample = stratified_sample(member, REFINE_EPISODES, rng,
                                               REFINE_MIN_PER_CLASS)
                saved = copy.deepcopy(self.selection_report_)
                self._choose_with_times(
                    sub, sub_eps, sub_times, sub_sets, sub_given, p, sub_sample,
                    [lab], SampleWindows([sub_eps[i] for i in sub_sample], p,
                                         self.sigma_min_, self.metric))
                self.selection_report_ = saved
                if sub.best[lab][:2] not in [c[:2] for c in cands]:
                    cands.append(sub.best[lab])
            cand_specs = [spec_of(c, sub.groups) for c in cands]
            new_found = detections_of(episodes, cand_specs, p, self.sigma_min_,
                                      self.metric, window)
            rows, t_with = [counts], []
            for spec, f in zip(cand_specs, new_found):
                c, t = scores(found + [f], specs + [spec])
                rows.append(c)
                t_with.append(t)
            f1 = weak_detection_scores(np.stack(rows), positive)[0]
            ok = np.array(t_with) >= t_f1
            choice = int(np.argmax(np.where(ok, f1[1:], -1.0)))
            cand, spec, new = cands[choice], cand_specs[choice], [new_found[choice]]
            new_counts, new_t_f1 = rows[choice + 1], t_with[choice]
            f1 = f1[[0, choice + 1]]
            step.update(weak_f1=float(f1[0]), weak_f1_with=float(f1[1]),
                        candidates=len(cands))
            if timed:
                step.update(timed_f1=float(t_f1), timed_f1_with=float(new_t_f1))
            step["kept"] = bool(f1[1] >= f1[0] + MIN_COVER_GAIN
                                and new_t_f1 >= t_f1)
            if not step["kept"]:
                break
            specs.append(spec)
            found = found + new
            counts, t_f1 = new_counts, new_t_f1
            extra.append(_shapelet(lab, cand, sub.groups, keep[subset],
                                   channels, all_times, fit_order,
                                   self._learned_window(lab)))
        self.selection_report_.setdefault(lab, {})["cover"] = report
        return extra

    def _search(self, episodes, sets, labels, rng, search, extra_positions,
                max_sources):
        """Alg. 1 on some episodes: the one call of :func:`learn_shapelets`.

        ``search`` holds the resolved ``lengths``, ``n_channels``, ``p`` and
        extrema ``window``; the first search runs on every training episode,
        the cover search of ``max_shapelets_per_label`` on a subset.
        """
        settings = SearchSettings(
            lengths=search["lengths"],
            subsets=channel_subsets(search["n_channels"], self.max_dims
                                    if self.channel_search_ == "exhaustive" else 1),
            channel_search=self.channel_search_,
            max_dims=self.max_dims,
            p=search["p"],
            sigma_min=self.sigma_min_,
            metric=self.metric,
            threshold=self.threshold,
            extrema_window=search["window"],
            cluster_radius=self.cluster_radius_,
            max_sources=max_sources,
            screen_size=self.screen_size,
            screen_top_k=self.screen_top_k,
            shortlist=self.selection == "detections",
            n_jobs=self.n_jobs,
            verbose=self.verbose,
        )
        return learn_shapelets(episodes, sets, labels, settings, random_state=rng,
                               extra_positions=extra_positions)

    @staticmethod
    def _event_positions(given, times):
        """Sample positions of the given event times, per timed episode."""
        out = {}
        for i, (ev, t) in enumerate(zip(given, times)):
            if ev:
                at = np.searchsorted(t, [time for _, time in ev])
                out[i] = np.clip(at, 0, len(t) - 1).astype(np.intp)
        return out or None

    def _choose_with_times(self, result, episodes, times, sets, given, p, sample,
                           learned, prepared):
        """Partial supervision: prefer the candidates that match the given times.

        For every label with given times, the candidates of the wider pool
        (gain within 20 % of the best) and the shortlist are scored on the
        timed episodes (:func:`timed_detection_scores`: a detection far from
        every given time of its label is a false alarm); among those within
        ``TIMED_F1_TOLERANCE`` of the best, at most ``SHORTLIST_SIZE`` by gain
        go on to the weak detection F1 on ``sample`` (as for
        ``selection="detections"``). The chosen candidate's threshold comes
        from the threshold method on its best match distances to all
        training episodes. Episodes without times stay weakly supervised.
        """
        groups = result.groups
        timed = np.array([i for i, g in enumerate(given) if g is not None])
        # the timed episodes' windows, prepared once for every label
        timed_windows = SampleWindows([episodes[i] for i in timed], p,
                                      self.sigma_min_, self.metric)
        for lab in learned:
            want = [np.array([t for label, t in given[i] if label == lab])
                    for i in timed]
            if not any(w.size for w in want):
                continue
            seen, cands = set(), []
            for c in (result.shortlists.get(lab, [])
                      + [result.best[lab]] + result.pools.get(lab, [])):
                if c[:2] not in seen:
                    seen.add(c[:2])
                    cands.append(c)
            specs = [(groups[g].values[k], groups[g].channels, d)
                     for g, k, d, *_ in cands]
            rule = self._window_of(lab)
            found = detections_by_rule(timed_windows, specs, (rule,))[rule]
            f1 = timed_detection_scores(found, [times[i] for i in timed],
                                        [groups[g].length for g, *_ in cands],
                                        want, DEFAULT_DT_MAX)
            good = np.flatnonzero(f1 >= f1.max() - TIMED_F1_TOLERANCE)
            good = good[np.argsort(-np.array([cands[i][3] for i in good]),
                                   kind="stable")][:SHORTLIST_SIZE]
            found = detections_by_rule(prepared, [specs[i] for i in good],
                                       (rule,))[rule]
            positive = np.array([lab in sets[i] for i in sample])
            choice = good[choose_by_detections(
                found, positive, len(sample),
                self._known_counts(lab, given, sample))[0]]
            g, k, delta, ig, q = cands[choice]
            y_lab = np.array([lab in s for s in sets])
            bmd = best_match_of(episodes, specs[choice], p, self.sigma_min_,
                                self.metric)
            if self.threshold == "kde":
                delta, ig, q = kde_threshold(bmd, y_lab)
            elif self.threshold == "max_ig":
                delta, ig, q = (float(a[0][0]) for a in label_scores(
                    bmd[None], y_lab[None], "max_ig"))
            if np.isfinite(delta):
                result.best[lab] = Choice(g, k, float(delta), float(ig), float(q))
            self.selection_report_.setdefault(lab, {})["timed_f1"] = float(
                f1[choice])

    def _find_alternatives(self, result, episodes, times, sets, p, sample, keep,
                           channels, all_times, fit_order, prepared):
        """Distinct near-equal alternatives of every label's shapelet.

        Pool candidates cut within ``DEFAULT_DT_MAX`` of the chosen
        shapelet's match in their own source episode see the same moment;
        the best :data:`~skshapelet.learn._ambiguity.MAX_CHECKED` others are
        compared with it on ``sample`` by
        :func:`~skshapelet.learn._ambiguity.alternatives`.
        """
        out = {}
        groups = result.groups
        todo = []  # (label, chosen group, its spec, distinct pool candidates)
        for lab, best in result.best.items():
            out[lab] = []
            g0, k0 = best[:2]
            chosen = groups[g0]
            spec = (chosen.values[k0], chosen.channels, best[2])
            pool = [c for c in result.pools.get(lab, []) if c[:2] != (g0, k0)]
            if not pool:
                continue
            # the chosen shapelet's match in each pool candidate's source episode
            src = np.array([groups[g].episodes[k] for g, k, *_ in pool])
            uniq = np.unique(src)
            found = detections_of([episodes[i] for i in uniq], [spec], p,
                                  self.sigma_min_, self.metric,
                                  self._window_of(lab))[0]
            at = match_times(found, [times[i] for i in uniq], chosen.length,
                             len(uniq))
            where = dict(zip(uniq.tolist(), at))
            distinct = []
            for c, e in zip(pool, src):
                g, k = c[:2]
                t_src = float(event_time(times[e], int(groups[g].starts[k]),
                                         groups[g].length))
                if abs(t_src - where[int(e)]) <= DEFAULT_DT_MAX:
                    continue  # cut at the chosen shapelet's own match
                distinct.append(c)
                if len(distinct) == MAX_CHECKED:
                    break
            if distinct:
                todo.append((lab, chosen, spec, distinct))
        # one pass over the sample for every label's candidates (the windows
        # of each length and channel are normalised once)
        specs, owner = [], []
        for j, (_, _, spec, distinct) in enumerate(todo):
            specs += [spec] + [(groups[g].values[k], groups[g].channels, d)
                               for g, k, d, *_ in distinct]
            owner += [j] * (1 + len(distinct))
        rules = sorted({self._window_of(lab) for lab, *_ in todo})
        found_all = detections_by_rule(prepared, specs, rules) if specs else {}
        owner = np.array(owner, dtype=np.intp)
        sample_times = [times[i] for i in sample]
        for j, (lab, chosen, _, distinct) in enumerate(todo):
            found = [found_all[self._window_of(lab)][i]
                     for i in np.flatnonzero(owner == j)]
            positive = np.array([lab in sets[i] for i in sample])
            described = [{"channels": tuple(groups[c[0]].channels),
                          "length": groups[c[0]].length, "found": f}
                         for c, f in zip(distinct, found[1:])]
            picked = alternatives(
                {"channels": tuple(chosen.channels), "length": chosen.length,
                 "found": found[0]},
                described, positive, sample_times, DEFAULT_DT_MAX)
            for pos, offset, n_shared in picked:
                c = distinct[pos]
                out[lab].append({
                    "shapelet": _shapelet(lab, c, groups, keep, channels, all_times,
                                          fit_order),
                    "info_gain": float(c[3]),
                    "offset": offset,
                    "n_episodes": n_shared,
                    "n_positive": int(positive.sum()),
                })
        return out

    @staticmethod
    def _known_counts(label, given, sample):
        """Events of ``label`` in every sampled episode with given times, else -1."""
        return np.array([-1 if given[i] is None else
                         sum(lab == label for lab, _ in given[i]) for i in sample])

    def _choose_by_detections(self, result, sets, sample, prepared, given):
        """Replace Alg. 1's choice by the shortlisted candidate that detects best.

        The detections are counted on ``sample``, a label-stratified sample of
        at most about ``REFINE_EPISODES`` training episodes (every label keeps
        at least ``REFINE_MIN_PER_CLASS`` of its positive and negative episodes
        or all of them). Modifies ``result.best`` in place; returns, per
        label, the size of the shortlist, the rank of the chosen candidate in
        it and the weak detection F1 of Alg. 1's choice and of the chosen one.
        In episodes with given times (``use_event_times=True``), the number of
        given events replaces the likely count.
        """
        auto = self.suppression_window == "auto"
        # one candidate leaves nothing to choose, except the rule under "auto"
        labels = [lab for lab, short in result.shortlists.items()
                  if len(short) > 1 or (auto and short)]
        if not labels:
            return {}
        membership = np.array([[lab in s for s in sets] for lab in labels])
        cands, owner = [], []
        for j, lab in enumerate(labels):
            for g, k, delta, _, _ in result.shortlists[lab]:
                group = result.groups[g]
                cands.append((group.values[k], group.channels, delta))
                owner.append(j)
        rules = AUTO_WINDOWS if auto else (self.suppression_window,)
        found = detections_by_rule(prepared, cands, rules)
        owner = np.array(owner)
        report = {}
        for j, lab in enumerate(labels):
            short = result.shortlists[lab]
            mine = {w: [found[w][i] for i in np.flatnonzero(owner == j)]
                    for w in rules}
            known = self._known_counts(lab, given, sample)
            if auto:
                rule, choice, f1 = choose_rule_and_candidate(
                    mine, membership[j, sample], len(sample), known)
                f1 = f1[rule]
            else:
                choice, f1 = choose_by_detections(
                    mine[rules[0]], membership[j, sample], len(sample), known)
            result.best[lab] = short[choice]
            report[lab] = {"shortlisted": len(short), "chosen_rank": choice,
                           "weak_f1_gain_choice": float(f1[0]),
                           "weak_f1": float(f1[choice])}
            if auto:
                report[lab]["window"] = rule
        return report

    # ------------------------------------------------------------------ predict
    def _map_episodes(self, func, collection, with_times=False):
        """Apply a per-episode kernel to every episode, in parallel if asked."""
        args = (all_shapelets(self), self.normalizer_.p,
                self.normalizer_.sigma_min, self.metric, self.suppression_window)
        items = (zip(collection.values, collection.times) if with_times
                 else ((v,) for v in collection.values))
        # effective_n_jobs follows an active joblib backend (e.g. dask)
        if effective_n_jobs(self.n_jobs) == 1 or len(collection) < 2:
            return [func(*item, *args) for item in items]
        return run_tasks((delayed(func)(*item, *args) for item in items),
                         n_jobs=self.n_jobs, verbose=self.verbose, desc="detection",
                         total=len(collection), n_episodes=len(collection),
                         min_episodes=MIN_PARALLEL_PREDICT_EPISODES)

    def predict_events(self, X, *, gap_tolerance=None):
        """Detect and classify the events of every episode (Alg. 6).

        An episode with time gaps is split at them (with a
        ``StreamGapWarning``), exactly as :meth:`stream` does: no window, and
        so no event, spans a gap.

        Parameters
        ----------
        X : list of DataFrame, list of ndarray or ndarray of shape \
(n_episodes, n_samples, n_channels)
        gap_tolerance : float, optional
            Largest time step (s) that is not a gap. None: 3 periods of the
            sampling rate, the stream's default.

        Returns
        -------
        events : ndarray of object of shape (n_episodes,)
            For every episode a list of ``(label, time, distance)`` tuples in
            time order: the match's middle time in seconds (from the episode's
            index, or ``sample / sampling_rate``) and its distance.
        """
        collection = self._check_X(X)
        # split at time gaps as a stream does (StreamGapWarning), see detect/_gaps.py
        if gap_tolerance is None:
            gap_tolerance = default_gap_tolerance(detector_rate(self))
        segments = split_at_gaps(collection.values, collection.times,
                                 float(gap_tolerance))
        per_episode = merge_segment_events(
            self._map_episodes(_episode_events, segments, with_times=True), segments)
        out = np.empty(len(per_episode), dtype=object)
        for i, ev in enumerate(per_episode):
            out[i] = ev
        return out

    def predict(self, X):
        """Same as :meth:`predict_events`, so Pipelines and scorers work unchanged.

        Parameters
        ----------
        X : list of DataFrame, list of ndarray or 3-D ndarray

        Returns
        -------
        events : ndarray of object of shape (n_episodes,)
        """
        return self.predict_events(X)

    def predict_labels(self, X):
        """The set of labels detected anywhere in every episode (bag level).

        Parameters
        ----------
        X : list of DataFrame, list of ndarray or 3-D ndarray

        Returns
        -------
        label_sets : ndarray of object of shape (n_episodes,)
            A frozenset of labels per episode.
        """
        events = self.predict_events(X)
        out = np.empty(len(events), dtype=object)
        for i, ev in enumerate(events):
            out[i] = frozenset(e[0] for e in ev)
        return out

    def transform(self, X):
        """Shapelet transform: best match distance of every learned shapelet.

        Parameters
        ----------
        X : list of DataFrame, list of ndarray or 3-D ndarray

        Returns
        -------
        distances : ndarray of shape (n_episodes, n_shapelets)
            One column per shapelet, label by label in ``classes_`` order
            (``n_classes`` columns with one shapelet per label; a label with
            several shapelets has one column for each, see
            :meth:`get_feature_names_out`): the best match distance (Def. 16);
            2.0 (the largest possible distance) for an episode shorter than
            the shapelet.
        """
        collection = self._check_X(X)
        rows = self._map_episodes(_episode_bmd, collection)
        return np.asarray(rows, dtype=np.float64).reshape(
            len(collection), len(all_shapelets(self)))

    def get_feature_names_out(self, input_features=None):
        """Names of the :meth:`transform` columns: ``bmd_<label>``.

        A label's further shapelets (``max_shapelets_per_label > 1``) are
        ``bmd_<label>_2``, ``bmd_<label>_3``, ... after its first.

        Parameters
        ----------
        input_features : None
            Ignored.

        Returns
        -------
        names : ndarray of str
        """
        check_is_fitted(self, "shapelets_")
        names, rank = [], {}
        for s in all_shapelets(self):
            rank[s.label] = rank.get(s.label, 0) + 1
            names.append(f"bmd_{s.label}" if rank[s.label] == 1
                         else f"bmd_{s.label}_{rank[s.label]}")
        return np.array(names, dtype=object)

    def score(self, X, y):
        """Macro event F1 with a 2 s tolerance (thesis §4.1, Alg. 7).

        The macro average runs over the labels of ``y``, of the predictions
        and ``classes_``, as the event scorers do.

        Parameters
        ----------
        X : list of DataFrame, list of ndarray or 3-D ndarray
        y : sequence of lists of (label, time) events
            Timed labels (thesis Def. 6).

        Returns
        -------
        score : float
        """
        from ..metrics import event_precision_recall_fscore
        from ..metrics._classification import default_labels

        collection = self._check_X(X)
        labels = check_labels(y, len(collection), require_times=True,
                              collection=collection)
        y_pred = self.predict_events(X)
        names = default_labels(labels.events, y_pred, self.classes_)
        return float(event_precision_recall_fscore(
            list(labels.events), y_pred, dt_max=DEFAULT_DT_MAX, labels=names,
            average="macro")[2])

    def detection_input(self, X) -> list:
        """The episodes as detection sees them: validated, at ``working_rate_``.

        Parameters
        ----------
        X : list of DataFrame or ndarray
            Episodes, as for :meth:`predict_events`.

        Returns
        -------
        episodes : list of (values, times)
            Per episode the samples ``(n_samples, n_features_in_)`` in the
            order of ``feature_names_in_`` and their times (s), after
            ``resampler_``.
        """
        collection = self._check_X(X)
        return list(zip(collection.values, collection.times))

    def stream(self, **kwargs):
        """An :class:`OnlineEventDetector` that runs this detector sample by sample.

        Parameters
        ----------
        **kwargs
            Passed to :class:`OnlineEventDetector`.

        Returns
        -------
        online : OnlineEventDetector
        """
        from ._online import OnlineEventDetector

        check_is_fitted(self, "shapelets_")
        return OnlineEventDetector(self, **kwargs)

    # ------------------------------------------------------------- persistence
    def __setstate__(self, state):
        # parameters added after 0.1 take the behaviour the model was made with
        state.setdefault("suppression_window", "half_shapelet")
        state.setdefault("selection", "gain")
        state.setdefault("use_event_times", False)
        state.setdefault("working_rate", None)
        state.setdefault("max_shapelets_per_label", 1)
        if "shapelets_" in state:  # a fitted model of an earlier version
            state.setdefault("shapelets_per_label_", {
                lab: [s] for lab, s in state["shapelets_"].items()})
            state.setdefault("resampler_", None)
            state.setdefault("alternatives_", {})
            state.setdefault("selection_report_", {})
            if "sampling_rate_" in state:
                state.setdefault("working_rate_", state["sampling_rate_"])
        version = state.get("_skshapelet_version")
        if version is not None and version != __version__:
            warnings.warn(
                f"this model was saved with skshapelet {version} and is loaded "
                f"with {__version__}; it may predict differently",
                UserWarning, stacklevel=3)
        super().__setstate__(state)
        if "sigma_min_" in state and "normalizer_" not in state:  # before 0.2
            self.normalizer_ = NpNormalizer(p=self._norm_p(),
                                            sigma_min=self.sigma_min_)

    def __sklearn_tags__(self):
        tags = super().__sklearn_tags__()
        tags.input_tags.two_d_array = False
        tags.input_tags.three_d_array = True
        tags.target_tags.required = True
        tags.non_deterministic = False
        return tags

