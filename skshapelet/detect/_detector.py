"""WeakShapeletEventDetector: learn event shapelets from weak labels (§3.4-3.5)."""

from __future__ import annotations

import dataclasses
import warnings
from dataclasses import replace
from numbers import Integral, Real

import numpy as np
import pandas as pd
from joblib import delayed, effective_n_jobs
from sklearn.base import BaseEstimator, TransformerMixin
from sklearn.utils import check_random_state
from sklearn.utils._param_validation import Options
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
from ..core._params import check_gap_tolerance, refuse_bools
from ..core._rate import (
    MAX_SHAPELET_SECONDS,
    RATE_TOLERANCE,
    WORKING_RATE,
    check_rates,
    check_time_unit,
    decimation_factor,
    episode_rate,
    numpy_rate_note,
)
from ..core._select import extra_channel_warning, select_channels
from ..learn._ambiguity import AmbiguousLabelWarning
from ..learn._diagnosis import (
    UnreliableLabelWarning,
    assess_fit,
    leave_out,
    warning_text,
)
from ..learn._early_choice import EARLY_ANCHORS
from ..learn._fit import FitContext, FitSettings, fit_shapelets
from ..learn._lengths import LENGTH_SPACINGS, shapelet_lengths
from ..learn._search import SearchSettings, channel_subsets
from ..preprocessing._np_normalizer import NpNormalizer
from ..preprocessing._transformers import Downsampler
from ._fitted import fitted_param, record_fitted
from ._gaps import (
    default_gap_tolerance,
    detector_rate,
    merge_segment_events,
    split_at_gaps,
)
from ._minima import (
    detect_events,
    event_time,
    merge_found,
    minima_order,
    shapelet_window,
)
from ._multi import all_shapelets
from ._plan import allowed_events, check_allowed

__all__ = ["WeakShapeletEventDetector"]

#: transform() value for an episode shorter than a shapelet: the largest
#: distance two normalised subsequences can have (Theorem 1).
NO_MATCH_DISTANCE = 2.0


def _resolve_sigma_min(spec, channels, episodes, min_length, fit_order=None):
    """One noise floor per channel and the rule that gave it.

    ``spec`` is a float, an array, a dict by channel name or prefix, "auto" or
    None. None gives the thesis's floors (§4.2.6) to the channels whose names
    say they are force or torque axes
    (:func:`~skshapelet.core._channels.force_torque_kind`) and estimates every
    other channel's floor from the data ("auto",
    :func:`~skshapelet.core._normalization.estimate_noise_floor`).

    An array is in the user's column order ``fit_order`` (that of
    ``feature_names_in_``; ``channels`` may be sorted); a Series with channel
    names in its index is read by name, as a dict.

    Returns
    -------
    sigma : ndarray of shape (n_channels,)
    rules : list of str
        Per channel ``"force"`` or ``"torque"`` (the thesis's floor),
        ``"auto"`` (estimated) or ``"given"`` (from ``spec``).
    """
    n = len(channels)
    if isinstance(spec, pd.Series):
        index = spec.index
        if pd.api.types.is_integer_dtype(index.dtype) and not any(
                str(c) in map(str, channels) for c in index):
            spec = spec.to_numpy()  # by position
        else:
            spec = {str(k): v for k, v in spec.items()}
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
        elif out.ndim > 1:
            raise ValueError(f"sigma_min has shape {out.shape}; give one value "
                             f"per channel, shape ({n},), for {list(channels)}"
                             + (" (e.g. np.ravel(sigma_min))" if out.size == n
                                else ""))
        elif out.shape != (n,):
            raise ValueError(f"sigma_min has {out.size} values but there are {n} "
                             f"channels {list(channels)}")
        elif fit_order is not None and list(fit_order) != list(channels):
            # given in the user's column order; learning runs in ``channels``
            out = out[[list(fit_order).index(c) for c in channels]]
        rules = ["given"] * n
    if not np.all(np.isfinite(out)) or np.any(out < 0):
        raise ValueError(f"sigma_min must be finite and non-negative, got {out}")
    return out, rules


def _learnable(classes, sets):
    """The labels present in some but not every episode, and why the others are not."""
    learnable, skipped = [], {}
    n = len(sets)
    for lab in classes:
        count = sum(lab in s for s in sets)
        if count == n or count == 0:
            skipped[lab] = ("present in every training episode" if count == n
                            else "present in no usable training episode")
        else:
            learnable.append(lab)
    return learnable, skipped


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
    cross-shapelet suppression of :func:`skshapelet.detect._minima.merge_found`
    (the fit-time cover search and the online detector apply the same rule).
    """
    by_label: dict = {}  # label -> [(shapelet, its distance profile, starts)]
    for s in shapelets:
        idx = list(s.channel_indices)
        profile = distance_profile(values, idx, s.values, p, sigma[idx], metric)
        starts = (detect_events(profile, s.delta, s.length,
                                shapelet_window(window, s))
                  if profile.size else np.empty(0, np.intp))
        by_label.setdefault(s.label, []).append((s, profile, starts))
    events = []
    for found in by_label.values():
        if len(found) > 1:
            _, start, rank = merge_found(
                [(np.zeros(st.size, np.int64), d[st], st) for _, d, st in found],
                [s.length for s, _, _ in found], [s.delta for s, _, _ in found],
                [minima_order(s.length, shapelet_window(window, s))
                 for s, _, _ in found])
            found = [(s, d, start[rank == r]) for r, (s, d, _) in enumerate(found)]
        for s, profile, starts in found:
            times_of = np.atleast_1d(event_time(times, starts, s.length,
                                                  s.time_offset))
            events += [(s.label, float(t), float(profile[st]))
                       for st, t in zip(starts, times_of)]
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
    n_lengths : int or None, default=None
        Number of shapelet lengths (``N_max`` of Eq. 3.14). None: 3 with
        ``length_spacing="linear"`` (the thesis), 4 with "octaves".
    length_spacing : {"linear", "octaves", "linear+octaves"}, default="linear"
        How the ``n_lengths`` lengths are spaced. "linear" is Eq. 3.14 (the
        thesis), ``floor(max_length * i / n_lengths)``; "octaves" halves the
        length from ``max_length`` down (``max_length / 2**k``, none below 4
        samples), so that short events such as impacts get a window not much
        longer than themselves; "linear+octaves" adds to the linear lengths
        the octaves below them down to ``max_length / 8`` (see
        :mod:`skshapelet.learn._lengths` and ``docs/will_it_work.md``).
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
    spread_extrema : bool, default=False
        Also centre candidates on the extrema of the derivative of each
        channel's moving standard deviation over half the longest shapelet
        (not in the thesis; :func:`skshapelet.learn._extrema.spread_extrema`):
        where an oscillation or a vibration starts or stops, which changes a
        signal's spread but has no extremum of its value or slope. False: the
        thesis's extrema only (see ``docs/will_it_work.md``).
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
        (see ``docs/multimodal.md``). 1 is the thesis's model and the default;
        ``docs/multimodal.md`` gives what 2 gains and costs per data set.
    suppression_window : {"shapelet", "half_shapelet", "early", "auto"}, \
default="shapelet"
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
        ``"early"`` is the low-latency mode (beyond the thesis): a detection
        is a strict minimum of the ``±len(s) // 8`` windows around it (at
        least 1), and a minimum that starts fewer than ``len(s)`` windows
        after the shapelet's previous one is dropped; at fit time the
        candidates also end at or shortly after an extremum, and among
        near-equal candidates the one whose detections complete earliest is
        chosen (see ``docs/online.md``).
        Batch and online detection use the same rule;
        the online confirmation delay is ``len(s) - 1`` samples plus this
        half-width. See ``docs/precision.md`` for the measured effect.
    unreliable_labels : {"keep", "drop"}, default="keep"
        What to do with a label whose estimated precision or recall (see
        ``label_quality_``) is below 0.5, or whose shapelet matches quiet
        windows: ``"keep"`` predicts it anyway (the fit's
        :class:`~skshapelet.learn._diagnosis.UnreliableLabelWarning` names
        it), ``"drop"`` leaves it out of prediction (it goes to
        ``skipped_labels_`` with the reason). See ``docs/will_it_work.md``
        for why the default keeps them.
    n_jobs : int or None, default=None
        Parallel jobs through joblib (the active backend is used, e.g. dask).
    random_state : int, RandomState instance or None, default=None
        Seeds the random seed order of the clustering (Alg. 5) and the
        samples of ``max_source_episodes`` and ``screen_size``.
    verbose : int, default=0
        Progress lines on stderr for the phases of a fit and a long
        prediction (1: at most one line every 2 s per phase; 10: one per task).
    channels : None or list of str, default=None
        The columns to learn from and detect in, by name (like the column
        selection of :class:`~sklearn.compose.ColumnTransformer`); None uses
        every column. Numpy episodes take their default names (``fx ... tz``
        for six channels, else ``ch0, ch1, ...``). A fit with ``None`` warns
        when force/torque columns come with others (a pose, a time stamp)
        that would enter the detector as channels.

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
        Labels seen in ``y`` that could not be learned (or were left out by
        ``unreliable_labels="drop"``), with the reason.
    label_quality_ : dict of str to dict
        For every learned label, an estimate of its own detection quality from
        the training data alone (not in the thesis): ``precision``,
        ``recall`` and ``false_per_event`` of Alg. 6 on the training episodes
        with weak labels (a detection in an episode without the label is a
        false alarm, a positive episode without one a miss, detections beyond
        its ``likely_count`` surplus; the recall leaves out the positive
        episodes that false alarms at the negative episodes' rate would
        explain, ``detected_share`` keeps the uncorrected share), each
        episode scored at the threshold
        the threshold method gives on the other half of the episodes and
        never on the shapelet's own source episode (on a label-stratified
        sample of about 256 training episodes); with timed ``y`` also
        ``timed_precision`` and ``timed_recall`` (Alg. 7 on the same
        episodes; times never change the model, and only the weak estimate
        decides ``unreliable_labels="drop"``); ``n_positive``,
        ``timing_spread`` (s, from timed ``y`` only) and ``causes`` (quiet
        shapelet, co-occurring label, wide timing spread, few positive
        episodes). :meth:`label_report` shows it; an
        :class:`~skshapelet.learn._diagnosis.UnreliableLabelWarning` names
        every label below 0.5 or with a cause (see
        :mod:`skshapelet.learn._diagnosis`).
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
        Channel names in the order of the training data's columns (of
        ``channels`` when given); later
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
        "n_lengths": [Interval(Integral, 1, None, closed="left"), None],
        "length_spacing": [StrOptions(set(LENGTH_SPACINGS))],
        "max_dims": [Interval(Integral, 1, None, closed="left")],
        "channel_search": [StrOptions({"auto", "forward", "exhaustive"})],
        "extrema_window": [Interval(Real, 1, None, closed="left"), None,
                           Options(Real, {np.inf})],
        "spread_extrema": ["boolean"],
        "cluster_radius": [Interval(Real, 0, None, closed="left"),
                           StrOptions({"auto"})],
        "sampling_rate": [Interval(Real, 0, None, closed="neither")],
        "working_rate": [Interval(Real, 0, None, closed="neither"), None],
        "screen_size": [Interval(Integral, 2, None, closed="left"), None],
        "screen_top_k": [Interval(Integral, 1, None, closed="left")],
        "max_source_episodes": [Interval(Integral, 1, None, closed="left"), None],
        "suppression_window": [StrOptions({"shapelet", "half_shapelet", "early",
                                             "auto"})],
        "selection": [StrOptions({"detections", "gain"})],
        "use_event_times": ["boolean"],
        "max_shapelets_per_label": [Interval(Integral, 1, None, closed="left")],
        "unreliable_labels": [StrOptions({"keep", "drop"})],
        "n_jobs": [Interval(Integral, None, -1, closed="right"),
                   Interval(Integral, 1, None, closed="left"), None],
        "random_state": ["random_state"],
        "verbose": ["verbose"],
        "channels": [None, str, list, tuple],
    }

    def __init__(
        self,
        metric="euclidean",
        *,
        normalizer=None,
        sigma_min=None,
        threshold="kde",
        max_length=None,
        n_lengths=None,
        length_spacing="linear",
        max_dims=3,
        channel_search="auto",
        extrema_window=None,
        spread_extrema=False,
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
        unreliable_labels="keep",
        n_jobs=None,
        random_state=None,
        verbose=0,
        channels=None,
    ):
        self.metric = metric
        self.normalizer = normalizer
        self.sigma_min = sigma_min
        self.threshold = threshold
        self.max_length = max_length
        self.n_lengths = n_lengths
        self.length_spacing = length_spacing
        self.max_dims = max_dims
        self.channel_search = channel_search
        self.extrema_window = extrema_window
        self.spread_extrema = spread_extrema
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
        self.unreliable_labels = unreliable_labels
        self.n_jobs = n_jobs
        self.random_state = random_state
        self.verbose = verbose
        self.channels = channels

    # ------------------------------------------------------------------ helpers
    def _norm_p(self):
        if self.normalizer is None:
            return METRIC_P[self.metric]
        return float(self.normalizer.p)

    def _check_X(self, X):
        """Validate episodes to predict, check their rate, bring them to the model's."""
        check_is_fitted(self, "shapelets_")
        X = select_channels(X, self.channels)
        collection = check_collection(X, sampling_rate=self.sampling_rate,
                                      channels=list(self.feature_names_in_))
        factors = check_rates([episode_rate(t) for t in collection.times],
                              self.sampling_rate_, self.working_rate,
                              self.working_rate_)
        if collection.kind != "frames":
            numpy_rate_note(self.sampling_rate, self.sampling_rate_,
                            self.working_rate_)
        return self._to_working_rate(collection, factors)

    def _to_working_rate(self, collection, factors=None):
        """The collection decimated to the working rate (itself without ``resampler_``).

        Episodes at the training rate go through ``resampler_``; an episode
        at another integer multiple of ``working_rate_`` gets the causal
        decimation its own rate needs (``factors``, from
        :func:`~skshapelet.core._rate.check_rates`), so that a 500 Hz
        recording reaches a model fitted on 200 Hz data at 25 Hz, and a 50 Hz
        one a model fitted at 25 Hz.
        """
        fitted = 1 if self.resampler_ is None else self.resampler_.factor_
        if factors is None:
            factors = [0] * len(collection)
        if all(f in (0, 1) for f in factors) and self.resampler_ is None:
            return collection
        rates = [episode_rate(t) for t in collection.times]
        out = []
        for v, t, rate, factor in zip(collection.values, collection.times, rates,
                                      factors):
            frame = pd.DataFrame(v, index=pd.Index(t, name="time"),
                                 columns=list(collection.channels))
            if not factor:  # too short to tell: as the training data
                factor = fitted
            if (self.resampler_ is not None and factor == fitted
                    and (np.isnan(rate) or abs(
                        rate / self.resampler_.source_rate_ - 1) <= RATE_TOLERANCE)):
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
            Training episodes, one per recording (see ``docs/data_model.md``).
        y : sequence of label sets or of timed event lists
            One entry per episode; only the set of labels is used, unless
            ``use_event_times=True``.

        Returns
        -------
        self : WeakShapeletEventDetector
        """
        refuse_bools(self)
        rng = check_random_state(self.random_state)
        collection, fit_order, labels = self._fit_input(X, y)
        max_length = (self.max_length if self.max_length is not None else
                      max(2, int(round(MAX_SHAPELET_SECONDS * self.working_rate_))))
        lengths = shapelet_lengths(max_length, self.n_lengths, self.length_spacing)
        p = self._checked_p()
        ctx = self._fit_context(collection, fit_order, labels, lengths, p)
        learnable, skipped = _learnable(labels.classes, ctx.sets)
        for lab, why in skipped.items():
            warnings.warn(f"label {lab!r} cannot be learned: {why}; it is skipped",
                          UserWarning, stacklevel=3)
        from ..learn._budget import (  # refuse an exploding search
            check_search_budget,
            resolve_channel_search,
        )
        self.channel_search_ = resolve_channel_search(
            self.channel_search, len(ctx.channels), self.max_dims, len(learnable))
        check_search_budget(len(ctx.channels), self.max_dims, len(lengths),
                            self.channel_search_, len(learnable))
        ctx = replace(ctx, settings=replace(ctx.settings, search=(
            ctx.settings.search.with_channel_search(self.channel_search_,
                                                    self.max_dims))))
        outcome = fit_shapelets(ctx, learnable, rng)
        for lab in outcome.unseparated:
            skipped[lab] = "no candidate separates its episodes"
            warnings.warn(f"label {lab!r} cannot be learned: no candidate "
                          "separates its episodes; it is skipped",
                          UserWarning, stacklevel=3)
        ambiguous = {lab: alt for lab, alt in outcome.alternatives.items() if alt}
        if ambiguous:
            warnings.warn(_ambiguity_message(ambiguous, ctx.sets),
                          AmbiguousLabelWarning, stacklevel=3)
        # the label report: every label's estimated quality and what makes it
        # unlearnable (learn/_diagnosis.py); timed y feeds its timed columns
        events = [None if labels.events is None else labels.events[i]
                  for i in ctx.keep]
        quality = assess_fit(ctx, outcome, events, rng)
        shapelets, per_label = outcome.shapelets, outcome.per_label
        alternatives = outcome.alternatives
        if self.unreliable_labels == "drop":
            quality, shapelets, per_label, alternatives, dropped = leave_out(
                quality, shapelets, per_label, alternatives)
            skipped.update(dropped)
        flagged = {lab: q for lab, q in quality.items() if q["warn"]}
        if flagged:
            warnings.warn(warning_text(flagged), UnreliableLabelWarning,
                          stacklevel=3)
        self.label_quality_ = quality
        self.selection_report_ = outcome.report
        self.alternatives_ = alternatives
        self.shapelets_ = shapelets
        self.shapelets_per_label_ = per_label
        self.classes_ = np.array(sorted(shapelets), dtype=object)
        self.skipped_labels_ = skipped
        self.n_candidates_ = outcome.n_candidates
        self.lengths_ = lengths
        channels = ctx.channels
        self.n_features_in_ = len(channels)
        # learned in sorted order; attributes follow the user's order (sklearn)
        self.sigma_min_ = ctx.settings.search.sigma_min[
            [channels.index(c) for c in fit_order]]
        # the Eq. 3.6 normaliser that detection applies to every window, in
        # the fitted column order (fit checks sigma_min_; nothing is learned)
        self.normalizer_ = NpNormalizer(p=p, sigma_min=self.sigma_min_).fit(
            np.zeros((1, min(lengths), len(channels))))
        self.feature_names_in_ = np.array(fit_order, dtype=object)
        self._skshapelet_version = __version__
        record_fitted(self)  # prediction uses these whatever set_params does
        return self

    def _fit_input(self, X, y):
        """Validated training episodes at the working rate, and their labels.

        Sets ``sampling_rate_``, ``working_rate_`` and ``resampler_``; returns
        the collection (channels in sorted order for DataFrames), the user's
        column order and the checked labels.
        """
        X = select_channels(X, self.channels)
        collection = check_collection(X, sampling_rate=self.sampling_rate)
        if self.channels is None:
            extra_channel_warning(collection.channels)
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
        check_time_unit(self.sampling_rate_, "the training episodes",
                        warn_fast=True, parameter=(
                            None if collection.kind == "frames"
                            else self.sampling_rate))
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
        return collection, fit_order, labels

    def _checked_p(self):
        """The normalisation order, with the checks of ``normalizer``."""
        if self.normalizer is not None and not isinstance(self.normalizer,
                                                           NpNormalizer):
            raise TypeError("normalizer must be an NpNormalizer or None, got "
                            f"{type(self.normalizer).__name__}")
        p = self._norm_p()
        if self.normalizer is not None and p != METRIC_P[self.metric]:
            warnings.warn(
                f"metric={self.metric!r} is paired with n{METRIC_P[self.metric]}"
                f" normalisation in the thesis; with p={p:g} distances are no "
                "longer bounded by 2 (Theorem 1)", UserWarning, stacklevel=4)
        return p

    def _fit_context(self, collection, fit_order, labels, lengths, p):
        """The :class:`~skshapelet.learn._fit.FitContext` of a fit.

        Skips (with a warning) the episodes shorter than the longest
        shapelet, resolves ``sigma_min`` and ``cluster_radius`` (setting
        ``cluster_radius_``) and collects the search settings.
        """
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
                + (" ..." if len(short) > 10 else ""), UserWarning, stacklevel=4)
        episodes = [collection.values[i] for i in keep]
        channels = collection.channels
        sigma_spec = (self.sigma_min if self.normalizer is None
                      else self.normalizer.sigma_min)
        sigma, sigma_rules = _resolve_sigma_min(sigma_spec, channels, episodes,
                                                min(lengths), fit_order)
        self.sigma_min_rule_ = {c: sigma_rules[channels.index(c)] for c in fit_order}
        self.cluster_radius_ = float(
            DEFAULT_CLUSTER_RADIUS[self.metric] if self.cluster_radius == "auto"
            else self.cluster_radius)
        window = self.extrema_window
        window = None if window is None or not np.isfinite(window) else int(window)
        search = SearchSettings(
            lengths=lengths, subsets=channel_subsets(len(channels), self.max_dims),
            p=p, sigma_min=sigma, metric=self.metric, threshold=self.threshold,
            extrema_window=window, cluster_radius=self.cluster_radius_,
            max_sources=self.max_source_episodes, screen_size=self.screen_size,
            screen_top_k=self.screen_top_k,
            shortlist=self.selection == "detections",
            anchors=EARLY_ANCHORS if self.suppression_window == "early" else (0.5,),
            spread_window=(max(2, max(lengths) // 2) if self.spread_extrema
                           else None),
            n_jobs=self.n_jobs,
            verbose=self.verbose)
        # partial supervision: the given events of the timed episodes
        given = [None] * len(keep)
        if self.use_event_times and labels.events is not None:
            given = [labels.events[i] for i in keep]
        return FitContext(
            episodes=episodes, times=[collection.times[i] for i in keep],
            sets=[labels.sets[i] for i in keep], given=given,
            settings=FitSettings(
                search=search, selection=self.selection,
                suppression_window=self.suppression_window,
                max_shapelets_per_label=self.max_shapelets_per_label),
            keep=keep, all_times=list(collection.times), channels=tuple(channels),
            fit_order=tuple(fit_order))

    # ------------------------------------------------------- which to time
    def suggest_episodes_to_time(self, X, y, *, n_per_label=5,
                                 strategy="quantiles"):
        """Name the few training episodes whose event times would help most.

        After a weak fit, timing a handful of episodes per label and refitting
        with ``use_event_times=True`` lets the detector choose among shapes
        that weak labels cannot tell apart and learn where each label's event
        lies inside its shapelet (``Shapelet.time_offset``). This method picks
        that handful (:mod:`skshapelet.learn._suggest`): per label, the
        positive episodes where an alternative shapelet (``alternatives_``)
        and the chosen one disagree, then episodes that cover the label's
        matches (a systematic sample along their match distance: good
        matches, poor ones and misses in proportion). An episode picked
        for one label counts for every label it holds: time every event in
        it. Episodes whose ``y`` is already timed count as timed.

        Parameters
        ----------
        X : list of DataFrame, list of ndarray or 3-D ndarray
            The training episodes (or any episodes with known label sets).
        y : sequence of label sets or timed event lists
            One entry per episode, as for :meth:`fit`.
        n_per_label : int, default=5
            Timed episodes wanted per label.
        strategy : {"quantiles", "medoids", "farthest"}, default="quantiles"
            How the picks after the disagreements cover the matches: evenly
            spaced ranks of the match distance (a systematic sample, which
            keeps good matches, poor ones and misses in proportion), typical
            members of their groups (greedy k-medoids), or the extremes
            (farthest points).

        Returns
        -------
        table : DataFrame
            One row per event to time, episode by episode in the order picked,
            with the columns ``episode`` (position in ``X``), ``label``,
            ``why`` (why the episode was picked, on the rows of the label it
            was picked for), ``suggested_time`` (where the model detects the
            label now, seconds: one row per detection, NaN without one) and
            ``time`` (NaN: fill in the true time, add a row for an event the
            model missed, delete the row of a detection that is no event).
            :func:`skshapelet.io.with_event_times` merges the filled table
            into ``y``.

        See Also
        --------
        skshapelet.io.with_event_times : Merge the filled table into ``y``.

        Examples
        --------
        >>> from skshapelet import WeakShapeletEventDetector
        >>> from skshapelet.datasets import make_contact_episodes
        >>> X, y = make_contact_episodes(30, kinds=("double",), random_state=0)
        >>> sets = [{label for label, _ in ev} for ev in y]
        >>> det = WeakShapeletEventDetector(max_length=25, n_lengths=1,
        ...                                 random_state=0).fit(X, sets)
        >>> table = det.suggest_episodes_to_time(X, sets, n_per_label=3)
        >>> list(table.columns)
        ['episode', 'label', 'why', 'suggested_time', 'time']
        >>> table["episode"].nunique()
        3
        """
        from ..learn._suggest import STRATEGIES, match_features, pick_episodes

        check_is_fitted(self, "shapelets_")
        if (isinstance(n_per_label, (bool, np.bool_))
                or not isinstance(n_per_label, Integral) or n_per_label < 1):
            raise ValueError(f"n_per_label must be a positive integer, got "
                             f"{n_per_label!r}")
        if strategy not in STRATEGIES:
            raise ValueError(f"strategy must be one of {sorted(STRATEGIES)}, got "
                             f"{strategy!r}")
        collection = self._check_X(X)
        labels = check_labels(y, len(collection), collection=collection,
                              partial=True)
        sets = labels.sets
        timed = ([] if labels.events is None else
                 [i for i, ev in enumerate(labels.events) if ev is not None])
        # the chosen shapelets and every alternative, on every episode
        alt_key = {}
        extra = []
        for lab in self.classes_:
            for j, alt in enumerate(getattr(self, "alternatives_", {}).get(lab, [])):
                key = f"{lab}\x00{j}"
                alt_key[key] = (lab, alt["shapelet"])
                extra.append(dataclasses.replace(alt["shapelet"], label=key))
        shapelets = all_shapelets(self) + extra
        p, sigma = self.normalizer_.p, self.normalizer_.sigma_min
        per_episode = [
            _episode_events(v, t, shapelets, p, sigma, self.metric,
                            self.suppression_window)
            for v, t in zip(collection.values, collection.times)]

        def of(name):
            return [[(e[1], e[2]) for e in ev if e[0] == name]
                    for ev in per_episode]

        chosen, alternatives, features = {}, {}, {}
        duration = [(t[0], t[-1]) if t.size else (0.0, 0.0)
                    for t in collection.times]
        for lab in self.classes_:
            pos = np.array([i for i, s in enumerate(sets) if lab in s], np.intp)
            if not pos.size:
                continue
            chosen[lab] = of(lab)
            features[lab] = (pos, match_features(
                [chosen[lab][i] for i in pos], [duration[i] for i in pos],
                self.shapelets_[lab].delta))
        for key, (lab, alt) in alt_key.items():
            if lab in chosen:
                desc = f"{'+'.join(alt.channels)}, {alt.length} samples"
                alternatives.setdefault(lab, []).append((desc, of(key)))
        picks = pick_episodes(chosen, alternatives, features, n_per_label,
                              DEFAULT_DT_MAX, timed, strategy)
        rows, seen = [], set()
        for episode, lab, why in picks:
            if episode in seen:
                continue
            seen.add(episode)
            reasons = {lab: why}
            reasons.update((lb, w) for e, lb, w in picks
                           if e == episode and lb not in reasons)
            # the label it was picked for first, then the others it holds
            for label in [lab] + sorted(sets[episode] - {lab}):
                found = sorted(chosen[label][episode]) if label in chosen else []
                text = reasons.get(label, "")
                for t in [f[0] for f in found] or [np.nan]:
                    rows.append((episode, label, text, float(t), np.nan))
        return pd.DataFrame(rows, columns=["episode", "label", "why",
                                           "suggested_time", "time"])

    # ------------------------------------------------------------------ predict
    def _map_episodes(self, func, collection, with_times=False):
        """Apply a per-episode kernel to every episode, in parallel if asked."""
        args = (all_shapelets(self), self.normalizer_.p,
                self.normalizer_.sigma_min, fitted_param(self, "metric"),
                self.suppression_window)
        items = (zip(collection.values, collection.times) if with_times
                 else ((v,) for v in collection.values))
        # effective_n_jobs follows an active joblib backend (e.g. dask)
        if effective_n_jobs(self.n_jobs) == 1 or len(collection) < 2:
            return [func(*item, *args) for item in items]
        return run_tasks((delayed(func)(*item, *args) for item in items),
                         n_jobs=self.n_jobs, verbose=self.verbose, desc="detection",
                         total=len(collection), n_episodes=len(collection),
                         min_episodes=MIN_PARALLEL_PREDICT_EPISODES)

    def predict_events(self, X, *, gap_tolerance=None, allowed=None):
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
        allowed : sequence, optional
            The application's plan (thesis §5: rejecting false alarms by the
            current plan step), one entry per episode: None (every label), a
            collection of the labels allowed in the whole episode, or steps
            ``[(since, labels), ...]`` in increasing time (seconds, the
            episode's time base), each allowing its labels (None: all) for
            the events at or after ``since`` until the next step. Other
            events are not returned; a stream told the same steps
            (:meth:`OnlineEventDetector.set_allowed`) returns the same events.

        Returns
        -------
        events : ndarray of object of shape (n_episodes,)
            For every episode a list of ``(label, time, distance)`` tuples in
            time order: the match's middle time in seconds (from the episode's
            index, or ``sample / sampling_rate``) and its distance.
        """
        if gap_tolerance is not None:  # the stream's rule
            gap_tolerance = check_gap_tolerance(gap_tolerance)
        collection = self._check_X(X)
        # split at time gaps as a stream does (StreamGapWarning), see detect/_gaps.py
        if gap_tolerance is None:
            gap_tolerance = default_gap_tolerance(detector_rate(self))
        segments = split_at_gaps(collection.values, collection.times,
                                 float(gap_tolerance))
        per_episode = merge_segment_events(
            self._map_episodes(_episode_events, segments, with_times=True), segments)
        plans = check_allowed(allowed, len(per_episode))
        out = np.empty(len(per_episode), dtype=object)
        for i, ev in enumerate(per_episode):
            out[i] = allowed_events(ev, plans[i])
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

    def label_report(self) -> pd.DataFrame:
        """Per label: will it work? Its estimated quality and what may stop it.

        One row per label seen in the training ``y``: ``status`` ("ok",
        "warning", "left out" by ``unreliable_labels="drop"``, "not
        learned"), its positive training episodes, the shapelet's channels
        and length, the estimated precision, recall and false alarms per
        event of ``label_quality_``, the timing spread (with timed ``y``) and
        the causes (or why the label was not learned). See
        ``docs/will_it_work.md``.

        Returns
        -------
        report : DataFrame
            Indexed by label.
        """
        from ..learn._diagnosis import report_rows

        check_is_fitted(self, "shapelets_")
        rows = report_rows(self.label_quality_, self.shapelets_per_label_,
                           self.skipped_labels_, self.working_rate_)
        return pd.DataFrame(rows).set_index("label") if rows else pd.DataFrame()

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
        state.setdefault("unreliable_labels", "keep")
        state.setdefault("length_spacing", "linear")
        state.setdefault("spread_extrema", False)
        state.setdefault("channels", None)
        if "shapelets_" in state:  # a fitted model of an earlier version
            state.setdefault("shapelets_per_label_", {
                lab: [s] for lab, s in state["shapelets_"].items()})
            state.setdefault("resampler_", None)
            state.setdefault("alternatives_", {})
            state.setdefault("selection_report_", {})
            state.setdefault("label_quality_", {})
            state.setdefault("sigma_min_rule_", {})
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

