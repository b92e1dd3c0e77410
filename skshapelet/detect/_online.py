"""OnlineEventDetector: Alg. 6 sample by sample, exactly as in batch (thesis §3.5).

The detector keeps, per shapelet length, the last ``length - 1`` samples and the
last ``2 * order`` window distances (``order = length // 2``, the half-width of
the relative-minimum neighbourhood of Alg. 6). Every new sample completes one
window per shapelet; its distance is computed with the batch kernel's
arithmetic (:mod:`skshapelet.detect._incremental`), so the distances, and hence the
events, are bitwise those of :meth:`WeakShapeletEventDetector.predict_events`
on the whole stream. A window is confirmed as a minimum once the ``order``
windows after it are known, i.e. ``order + length - 1`` samples after its first
sample; :meth:`OnlineEventDetector.flush` decides the last ones as batch
detection does at the end of an episode.
"""

from __future__ import annotations

import copy
import datetime
import numbers
import reprlib
import warnings

import numpy as np
import pandas as pd

from ..core._data import (
    MAX_ABS_VALUE,
    integer_index_problem,
    timedelta_seconds,
)
from ..core._params import check_gap_tolerance
from ._fitted import fitted_param
from ._gaps import GAP_PERIODS, StreamGapWarning, detector_rate
from ._incremental import (
    OnlineStepError,
    confirmed_minima,
    make_groups,
    stream_windows,
    window_distances,
)
from ._minima import event_time, minima_hold, minima_order, shapelet_window
from ._multi import StreamMerger, all_shapelets
from ._plan import allowed_events, check_schedule
from ._stream_rate import (
    check_stream_rate,
    detector_rate_steps,
    probe_rate,
    start_probe,
)

__all__ = ["OnlineEventDetector", "StreamGapWarning", "OnlineStepError"]

#: Largest number of samples processed in one block (bounds the temporary
#: window arrays of a large chunk; the result does not depend on it).
BLOCK_SIZE = 1024


# ---------------------------------------------------------------- pipeline steps


class _StreamStep:
    """One pipeline step run on a stream through its streaming protocol.

    A transformer streams if it has ``stream_transform(values, times)``
    returning the transformed chunk (an array with one row per input row) or
    a pair ``(values, times)`` when it changes the rate, and optionally
    ``reset_stream()`` (``reset_stream(start=None, end=None)`` for a step that
    uses the episode's plan). The step is shallow-copied, so two streams of
    one fitted pipeline do not share stream state.
    """

    def __init__(self, name, step):
        self.name = name
        self.step = copy.copy(step)
        self.kind = type(step).__name__
        self.channels = tuple(str(c) for c in step.feature_names_in_)
        self.channels_out = tuple(str(c) for c in step.get_feature_names_out())
        reset = getattr(self.step, "reset_stream", None)
        self.takes_plan = reset is not None and "start" in _parameters(reset)
        #: per-sample step: output row k from input rows <= k, one per row
        self.per_sample = bool(getattr(step, "stream_per_sample", False))
        #: rate-changing step that tells when its outputs are due
        self.due = getattr(self.step, "stream_outputs_due", None)
        self.countdown = getattr(self.step, "stream_countdown", None)
        #: group delay (s) of the step's filter: outputs are stamped this much
        #: before the input sample they are computed at
        self.delay = float(getattr(step, "group_delay_", 0.0) or 0.0)

    def __call__(self, values, times):
        out = self.step.stream_transform(values, times)
        if isinstance(out, tuple):
            out_values, out_times = out
            return (np.asarray(out_values, dtype=np.float64),
                    np.asarray(out_times, dtype=np.float64))
        return np.asarray(out, dtype=np.float64), times

    def reset(self, plan):
        reset = getattr(self.step, "reset_stream", None)
        if reset is None:
            return
        try:
            if self.takes_plan and plan is not None:
                reset(start=plan[0], end=plan[1])
            else:
                reset()
        except OnlineStepError as exc:
            raise OnlineStepError(f"pipeline step {self.name!r} ({self.kind}) "
                                  f"cannot run online: {exc}") from None


def _parameters(method):
    import inspect

    try:
        return inspect.signature(method).parameters
    except (TypeError, ValueError):
        return {}


def _online_step(name, step):
    """Return the streaming path of one pipeline step, or raise OnlineStepError."""
    if hasattr(step, "stream_transform"):
        return _StreamStep(name, step)
    raise OnlineStepError(
        f"pipeline step {name!r} ({type(step).__name__}) cannot run online: "
        "skshapelet does not know whether it is causal. GravityCompensator, "
        "TaskFrameTransformer and Downsampler(causal=True) stream; any other "
        "transformer must provide stream_transform(values, times) returning "
        "the transformed chunk (and optionally reset_stream())"
    )


#: ``value @ value`` of a sample at most this: finite, every |value| at most
#: MAX_ABS_VALUE (a sufficient test; other samples take the general path).
_MAX_SUMSQ = MAX_ABS_VALUE * MAX_ABS_VALUE


def _takes_skip(countdown) -> bool:
    """Whether a step's ``stream_countdown`` takes the number of outputs to skip."""
    return len(_parameters(countdown)) >= 1


def _is_number(value) -> bool:
    return value is None or isinstance(value, (numbers.Real, np.bool_)) or \
        value is pd.NA


_CLOCK_SCALARS = (datetime.datetime, datetime.timedelta, np.datetime64,
                  np.timedelta64)


def _as_clock(timestamps):
    """A DatetimeIndex or TimedeltaIndex of datetime-like timestamps, else None."""
    if isinstance(timestamps, (pd.DatetimeIndex, pd.TimedeltaIndex)):
        return timestamps
    if isinstance(timestamps, _CLOCK_SCALARS):
        timestamps = [timestamps]
    if isinstance(timestamps, (str, bytes)) or not hasattr(timestamps, "__len__"):
        return None
    kind = getattr(getattr(timestamps, "dtype", None), "kind", None)
    if kind not in ("M", "m"):
        if kind not in (None, "O") or not len(timestamps):
            return None
        items = list(timestamps)
        if not all(isinstance(t, _CLOCK_SCALARS) for t in items):
            return None
        timestamps = items
    try:
        clock = pd.Index(timestamps)
    except (TypeError, ValueError) as exc:
        raise TypeError(f"timestamps cannot be read as datetimes: {exc}") from None
    if not isinstance(clock, (pd.DatetimeIndex, pd.TimedeltaIndex)):
        raise TypeError("timestamps mix datetimes and timedeltas (or time zones): "
                        f"{reprlib.repr(list(timestamps))}")
    return clock


def _order_error(where, before, after):
    what = "duplicated" if before == after else "out of order"
    return ValueError(
        f"timestamps must be strictly increasing: sample {where} of this update "
        f"is {what} (t={after!r} s after t={before!r} s); the stream state is "
        "unchanged")


#: What a stream reads from the final estimator, all public: the fitted
#: ``shapelets_``, ``classes_``, ``normalizer_``, ``feature_names_in_``,
#: ``resampler_``, ``working_rate_``/``sampling_rate_`` and these parameters.
#: (Duck-typed, so that this module does not import the detector's: the
#: detector's ``stream()`` imports this one.)
_DETECTOR_PARAMETERS = ("metric", "suppression_window", "sampling_rate")


def _is_detector(estimator) -> bool:
    return (callable(getattr(estimator, "predict_events", None))
            and all(hasattr(estimator, a) for a in _DETECTOR_PARAMETERS))


def _unpack(detector, rate=None):
    """Split a fitted detector or Pipeline into (steps, detector).

    A detector that decimates its input to its working rate (``resampler_``)
    streams as that causal Downsampler followed by the detector, as batch
    detection runs it; a stream at another ``rate`` gets the decimation batch
    gives an episode at that rate (:mod:`skshapelet.detect._stream_rate`).
    """
    from sklearn.pipeline import Pipeline
    from sklearn.utils.validation import check_is_fitted

    steps = []
    if isinstance(detector, Pipeline):
        final = detector.steps[-1][1]
        if not _is_detector(final):
            raise TypeError(
                "the Pipeline must end in a WeakShapeletEventDetector, got "
                f"{type(final).__name__}"
            )
        for name, step in detector.steps[:-1]:
            if step is None or (isinstance(step, str) and step == "passthrough"):
                continue
            check_is_fitted(step)
            steps.append(_online_step(name, step))
        detector = final
    elif not _is_detector(detector):
        raise TypeError(
            "OnlineEventDetector needs a fitted WeakShapeletEventDetector or a "
            f"Pipeline ending in one, got {type(detector).__name__}"
        )
    check_is_fitted(detector, "shapelets_")
    # the causal decimation to the working rate, as in batch
    for name, step in detector_rate_steps(detector, rate, steps):
        steps.append(_online_step(name, step))
    return steps, detector


# ------------------------------------------------------------------ the detector


class OnlineEventDetector:
    """Detect events in a stream, sample by sample, exactly as in batch.

    Runs Alg. 6 of the thesis incrementally: per shapelet length it keeps the
    last ``len(s) - 1`` samples and the last ``2 * (len(s) // 2) + 1`` window
    distances, computes one distance per new sample and shapelet with the
    batch kernel's arithmetic, and reports a relative minimum of
    ``min(delta, distance)`` as soon as the ``len(s) // 2`` windows after it
    are known.

    Parameters
    ----------
    detector : WeakShapeletEventDetector or Pipeline
        A fitted detector, or a fitted Pipeline ending in one whose other
        steps can run causally (see Notes).
    gap_tolerance : float, optional
        Largest time step (seconds) between consecutive samples reaching the
        detector that is not a gap. None: 3 sample periods of the detector's
        rate (the rate ``predict_events`` gives numpy episodes, or the
        training data's rate ``sampling_rate_`` when the two differ by more
        than 0.1 %).
    sampling_rate : float, optional
        Rate (Hz) of samples given without timestamps. None: the detector's
        rate, or the input rate ``source_rate_`` of a pipeline's
        ``Downsampler(causal=True)``.
    start, end : array-like of shape (3,), optional
        The planned start and end tool positions of the first episode (world
        frame, m), for a pipeline whose ``TaskFrameTransformer`` has
        ``direction="auto"``: the task frame batch computes from an episode
        whose first and last positions these are. :meth:`reset` takes the
        next episode's.

    Attributes
    ----------
    detector_ : WeakShapeletEventDetector
        The detector (the final step of a pipeline).
    classes_ : ndarray of str
        The labels it detects.
    channels_ : tuple of str
        The channels ``update`` expects, in order (the pipeline's input
        channels for a pipeline).
    sampling_rate_ : float
        Rate of samples given without timestamps (Hz).
    gap_tolerance_ : float
        The gap tolerance used (seconds).
    preprocessing_delay_ : float
        Group delay (s) of the pipeline's causal filters: a sample reaching
        the detector carries the time of the raw shape it comes from, this
        much before the raw sample that completed it; reported delays include
        it.
    max_delay_samples_ : dict of str to int
        For every label, how many samples after a match's *first* sample its
        event is confirmed: ``len(s) - 1 + len(s) // 2`` (more for a label
        with several shapelets, see Notes).
    n_samples_seen_ : int
        Samples received since the start (or the last :meth:`reset`/:meth:`flush`).

    See Also
    --------
    WeakShapeletEventDetector.stream : Builds this object.
    WeakShapeletEventDetector.predict_events : The batch detection it equals.

    Notes
    -----
    **Exactness.** For any stream and any split into chunks, the events
    returned by all :meth:`update` calls and :meth:`flush`, sorted by
    ``(time, label)``, equal ``predict_events([stream])[0]``: same labels,
    times and distances, bitwise. Events are returned in the order they are
    confirmed (sorted by time within one call); a short shapelet's event can
    be confirmed before an earlier event of a longer one.

    **Latency** (thesis §4.6). A match starting at sample ``i`` is confirmed
    by sample ``i + len(s) - 1 + len(s) // 2``: the whole shapelet and the
    following half window must have been seen. The event time is the match's
    middle, so the reported delay is about one shapelet length.
    A label with several shapelets (``max_shapelets_per_label > 1``) emits
    an event only once no other of its shapelets can still report a better
    detection within the merge neighbourhood
    (:mod:`skshapelet.detect._multi`), which adds up to that neighbourhood plus the
    slowest other shapelet's confirmation delay; ``max_delay_samples_``
    includes it.

    **Gaps and bad samples.** A time step above ``gap_tolerance`` or a sample
    with NaN or infinite values ends the current segment: its pending minima
    are decided as at the end of a stream (their delay counts until the
    sample that revealed the gap), a :class:`StreamGapWarning` is issued,
    non-finite samples are dropped and the windows restart with the next
    good sample, so no window and no event spans a gap. The events then
    equal ``predict_events`` on each segment. Out-of-order or duplicated
    timestamps raise a ValueError and leave the state unchanged.

    **Pipelines.** Steps before the detector must be causal; each runs
    through its streaming protocol ``stream_transform(values, times)`` (and
    ``reset_stream()``), on a shallow copy so that streams do not share
    state. ``GravityCompensator``, ``TaskFrameTransformer`` and
    ``Downsampler(causal=True)`` stream, so a raw 500 Hz chain gives exactly
    its ``predict_events`` in any chunking. ``TaskFrameTransformer()``
    (``direction="auto"``) needs the episode's planned ``start`` and ``end``
    positions (here or on :meth:`reset`); ``Downsampler(causal=False)``
    (zero-phase filters) cannot run online. Both raise
    :class:`OnlineStepError`, a TypeError. Gaps are judged on the samples
    reaching the detector (after a Downsampler); a non-finite raw sample is
    dropped before the steps and ends the detector's segment.

    **Cost.** Work is done when a result may change: a window's distance is
    computed when the relative-minimum test needs it (a quiet stream
    computes ``order + 1`` windows per kernel call), and per-sample steps
    (``stream_per_sample``) before a Downsampler run only when the detector
    may confirm an event or needs new distances, so most raw samples cost a
    queue write; the events and the update that returns each are the same as
    when every step ran at every sample. A step that fails on queued samples
    raises a ValueError and those samples are dropped.

    Memory is ``O(max(len(s)) + BLOCK_SIZE)`` samples whatever the stream's
    length.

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
    >>> online = det.stream()
    >>> events = []
    >>> for sample in X[1]:                       # one sample at a time, 25 Hz
    ...     events += online.update(sample)
    >>> events += online.flush()
    >>> [(label, round(t, 2), round(delay, 2)) for label, t, _, delay in events]
    [('bump', 1.64, 0.68)]
    >>> [e[:3] for e in events] == det.predict_events(X[1:2])[0]
    True
    """

    def __init__(self, detector, *, gap_tolerance=None, sampling_rate=None,
                 start=None, end=None):
        check_stream_rate(sampling_rate)
        self._source, self._gap_arg = detector, gap_tolerance
        self.steps_, self.detector_ = _unpack(detector, sampling_rate)
        if (start is None) != (end is None):
            raise ValueError("give both start and end of the episode, or neither")
        if start is not None and not any(st.takes_plan for st in self.steps_):
            raise ValueError(
                "start and end are the planned tool positions for a pipeline's "
                "TaskFrameTransformer(direction='auto'); this "
                + ("pipeline has none" if self.steps_ else "detector has no "
                   "preprocessing steps"))
        self._plan = None if start is None else (start, end)
        for st in self.steps_:   # refuses steps that cannot stream, early
            st.reset(self._plan)
        det = self.detector_
        self.classes_ = det.classes_
        det_channels = tuple(str(c) for c in det.feature_names_in_)
        self.channels_ = self.steps_[0].channels if self.steps_ else det_channels
        produced = self.steps_[-1].channels_out if self.steps_ else det_channels
        if self.steps_:
            for prev, nxt in zip(self.steps_[:-1], self.steps_[1:]):
                if prev.channels_out != nxt.channels:
                    raise ValueError(
                        f"pipeline step outputs {list(prev.channels_out)} but the "
                        f"next step expects {list(nxt.channels)}")
            missing = [c for c in det_channels if c not in produced]
            if missing:
                raise ValueError(
                    f"the pipeline's last transformer outputs {list(produced)}, "
                    f"the detector needs {list(det_channels)} (missing {missing})")
        self._det_columns = np.array([produced.index(c) for c in det_channels],
                                     dtype=np.intp)

        det_rate = detector_rate(det)
        source_rates = [float(st.step.source_rate_) for st in self.steps_
                        if getattr(st.step, "source_rate_", None) is not None]
        if sampling_rate is None:
            rate = source_rates[0] if source_rates else det_rate
        else:  # checked by check_stream_rate
            rate = float(sampling_rate)
        self.sampling_rate_ = rate
        if gap_tolerance is None:
            gap_tolerance = GAP_PERIODS / det_rate
        self.gap_tolerance_ = check_gap_tolerance(gap_tolerance)

        shapelets = all_shapelets(det)
        self._labels = [s.label for s in shapelets]
        # Alg. 6's neighbourhood of every shapelet and the hold of a held rule
        # ("early": windows after a minimum in which later ones are dropped)
        rules = [(s.length, shapelet_window(det.suppression_window, s))
                 for s in shapelets]
        orders = [minima_order(*r) for r in rules]
        self._holds = [minima_hold(*r) for r in rules]
        self._groups = make_groups(
            [s.values for s in shapelets],
            [tuple(s.channel_indices) for s in shapelets],
            [s.delta for s in shapelets],
            np.asarray(det.normalizer_.sigma_min, dtype=np.float64),
            det.normalizer_.p, fitted_param(det, "metric"),
            orders=orders)
        self._max_length = max((g.length for g in self._groups), default=1)
        # samples kept across updates: a window is confirmed ``order`` windows
        # after it starts, and its event time needs its samples' times
        # (one more: the oldest window still waiting starts that early)
        self._keep = max((g.length + g.order for g in self._groups), default=0)
        self._capacity = self._keep + BLOCK_SIZE
        self.max_delay_samples_ = {
            s.label: s.length - 1 + orders[i] for i, s in enumerate(shapelets)}
        # labels with several shapelets: their detections wait in a merger
        # until no other shapelet of the label can beat them (skshapelet.detect._multi)
        ranks, multi = {}, {}
        for i, s in enumerate(shapelets):
            ranks[s.label] = ranks.get(s.label, -1) + 1
            multi[i] = (s.label, ranks[s.label], s.length, orders[i])
        multi = {i: m for i, m in multi.items() if ranks[m[0]] > 0}
        self._merger = (StreamMerger(multi, {i: shapelets[i].delta for i in multi})
                        if multi else None)
        for label in {m[0] for m in multi.values()}:
            self.max_delay_samples_[label] = max(
                self._merger.max_delay(j) for j, m in multi.items()
                if m[0] == label)
        self.preprocessing_delay_ = float(sum(st.delay for st in self.steps_))
        # Lazy chain: per-sample steps before one rate-changing step run only
        # when that step has an output due (their results do not change by
        # waiting), so a 500 Hz sample costs a buffer write most of the time.
        # A chain of per-sample steps only is lazy too (every sample is due).
        due = [i for i, st in enumerate(self.steps_) if st.due is not None]
        if len(due) == 1 and all(st.per_sample for st in self.steps_[:due[0]]):
            self._lazy, self._rate_step = True, self.steps_[due[0]]
        else:
            self._lazy = (not due and bool(self.steps_)
                          and all(st.per_sample for st in self.steps_))
            self._rate_step = None
        rate_step = self._rate_step
        self._lazy_gap = (float(rate_step.step.gap_tolerance_) if rate_step
                          else self.gap_tolerance_)
        # Deferred chain: while the detector's next tests cannot fire (see
        # _slack), the chain waits for several outputs of the rate-changing
        # step. Only while every raw step is short enough that its outputs
        # cannot hold a detector gap (``factor`` raw steps per output), so
        # that a gap still ends the detector's segment when it arrives.
        factor = (getattr(rate_step.step, "factor_", None) if rate_step else 1)
        self._defer = self._lazy and (rate_step is None or (
            isinstance(factor, numbers.Integral) and factor >= 1
            and rate_step.countdown is not None
            and _takes_skip(rate_step.countdown)))
        self._defer_step = (min(self._lazy_gap, self.gap_tolerance_ / factor)
                            if self._defer else None)
        self.reset()
        start_probe(self, sampling_rate)  # timestamps: judged on the first ones

    # ------------------------------------------------------------------ state
    def reset(self, start=None, end=None):
        """Forget the stream: empty buffers, time restarts at 0.

        Parameters
        ----------
        start, end : array-like of shape (3,), optional
            The next episode's planned start and end tool positions (world
            frame, m) for a pipeline with ``TaskFrameTransformer(
            direction="auto")``. None: keep the current plan.

        Returns
        -------
        self : OnlineEventDetector
        """
        if (start is None) != (end is None):
            raise ValueError("give both start and end of the episode, or neither")
        if start is not None:
            if not any(st.takes_plan for st in self.steps_):
                raise ValueError("start and end are the planned tool positions "
                                 "for a pipeline's TaskFrameTransformer"
                                 "(direction='auto'); this stream has none")
            self._plan = (start, end)
        n_channels = len(self._det_columns)
        self._samples = np.zeros((n_channels, self._capacity))
        self._times = np.zeros(self._capacity)
        self._end = 0          # valid columns of the buffers
        self._segment = 0      # samples in the current segment
        # per group: ring of the last 2 * order + 1 window distances (+inf
        # before the segment's first window) and the row the next one goes to
        self._rings = [np.full((2 * g.order + 1, len(g.members)), np.inf)
                       for g in self._groups]
        self._heads = [0] * len(self._groups)
        # per group: windows of the segment whose distances are in the ring
        # (the newest ones wait until a test needs them, see _push_one)
        self._done = [0] * len(self._groups)
        # per group and ring row: some member's distance is below its delta
        self._below = [[False] * (2 * g.order + 1) for g in self._groups]
        self._last_time = None  # time of the last sample (any)
        self._last_bad = False  # the last sample was non-finite
        self._origin = None     # first timestamp of a datetime-indexed stream
        self._explicit = False  # some timestamps were given
        self._det_last = None   # time of the last sample reaching the detector
        # raw samples of a lazy chain not yet run (values, times, count), and
        # the queue index at which the rate-changing step's next output is due
        self._pending = None
        self._next_due = 0
        # the queue index of the step's next output (``_next_due`` is later
        # while the detector can wait), and the time of the last raw sample
        # the chain has processed
        self._due_now = 0
        self._chain_last = None
        self.n_samples_seen_ = 0
        # per shapelet: window start (in the segment) of its last candidate
        # (kept or not), for the hold of a held rule
        self._last_kept = [None] * len(self._holds)
        # the plan's steps (set_allowed): [(since, labels or None), ...]
        self._schedule = []
        if self._merger is not None:
            self._merger.reset()
        for step in self.steps_:
            step.reset(self._plan)
        return self

    def __repr__(self) -> str:
        return (f"OnlineEventDetector(labels={list(self.classes_)}, "
                f"channels={list(self.channels_)}, "
                f"n_samples_seen={self.n_samples_seen_})")

    @property
    def nbytes(self) -> int:
        """Bytes held by the stream's buffers (bounded, see Notes)."""
        return int(self._samples.nbytes + self._times.nbytes
                   + sum(r.nbytes for r in self._rings))

    # ------------------------------------------------------------------ input
    def _parse(self, samples, timestamps):
        """Validate one update's input without touching the stream's state.

        Returns ``(values (k, n_in), times (k,), explicit, origin, steps)``:
        whether the times were given, the origin of a datetime index and the
        time steps within the update.
        """
        channels = self.channels_
        origin = self._origin
        if isinstance(samples, pd.Series):  # one sample, matched by name
            values = self._frame_values(samples.to_frame().T)
            if timestamps is None:
                times, explicit = self._implicit_times(1), False
            else:
                times, origin = self._explicit_times(timestamps, 1, origin)
                explicit = True
        elif isinstance(samples, pd.DataFrame):
            if timestamps is not None:
                raise TypeError("a DataFrame chunk carries its times in its index; "
                                "do not also pass timestamps")
            values = self._frame_values(samples)
            index = samples.index
            if isinstance(index, (pd.DatetimeIndex, pd.TimedeltaIndex)):
                times, origin = self._clock_seconds(index, origin)
            elif (isinstance(index, (pd.RangeIndex, pd.MultiIndex))
                  or not pd.api.types.is_numeric_dtype(index.dtype)):
                raise TypeError(
                    "a DataFrame chunk's index must be its time (seconds as "
                    "numbers, timedeltas or datetimes), got "
                    f"{type(index).__name__} of dtype {index.dtype}; use "
                    "df.set_index('time')")
            elif pd.api.types.is_bool_dtype(index.dtype) or \
                    pd.api.types.is_integer_dtype(index.dtype):
                raise TypeError("a DataFrame chunk's index must be its time: "
                                + integer_index_problem(index))
            else:
                times = self._seconds(index.to_numpy(dtype=np.float64), origin)
            explicit = True
        else:
            if samples is None:
                raise TypeError("samples is None: pass one sample (n_channels,), a "
                                "chunk (k, n_channels) or a DataFrame chunk")
            if isinstance(samples, np.ma.MaskedArray):  # masked: not measured
                samples = np.ma.filled(samples.astype(np.float64), np.nan)
            try:
                complex_input = np.iscomplexobj(samples)
            except ValueError:   # nested lists of unequal lengths
                raise ValueError("samples are ragged: rows of different lengths; "
                                 "pass one sample (n_channels,) or a chunk "
                                 "(k, n_channels)") from None
            if complex_input:
                raise ValueError("samples are complex; Complex data not supported, "
                                 "samples must be real numbers")
            try:
                values = np.asarray(samples, dtype=np.float64)
            except (TypeError, ValueError):
                raise TypeError("samples cannot be read as numbers: got "
                                f"{reprlib.repr(samples)}") from None
            single = values.ndim == 1
            if single:
                values = values[None, :]
            if values.ndim != 2 or values.shape[1] != len(channels):
                raise ValueError(
                    f"a sample must have {len(channels)} values, one per channel "
                    f"{list(channels)}; got "
                    + (f"{values.shape[1]} values" if single else
                       f"an array of shape {np.shape(samples)}, expected "
                       f"(n_samples, {len(channels)})")
                    + ("; its rows look like channels: pass chunk.T"
                       if values.ndim == 2 and values.shape[0] == len(channels)
                       else ""))
            k = values.shape[0]
            if timestamps is None:
                times, explicit = self._implicit_times(k), False
            else:
                times, origin = self._explicit_times(timestamps, k, origin)
                explicit = True
        if explicit and not np.all(np.isfinite(times)):
            raise ValueError("timestamps must be finite, got "
                             f"{times[~np.isfinite(times)][:3]}")
        self._check_magnitude(values)
        steps = self._check_order(times)
        return values, times, explicit, origin, steps

    def _check_magnitude(self, values):
        """Refuse finite values that batch refuses too (their squares overflow)."""
        with np.errstate(invalid="ignore"):
            big = np.abs(values) > MAX_ABS_VALUE
        big &= np.isfinite(values)
        if big.any():
            row, col = np.argwhere(big)[0]
            channels = self.channels_
            name = channels[col] if col < len(channels) else col
            raise ValueError(
                f"sample {row} of this update has a value of magnitude above "
                f"{MAX_ABS_VALUE:g} in channel {name!r} ({values[row, col]:g}); "
                "batch detection refuses it too (its square overflows), rescale "
                "the channel; the stream state is unchanged")

    def _explicit_times(self, timestamps, k, origin):
        """Seconds of given timestamps (numbers, datetimes or timedeltas)."""
        clock = _as_clock(timestamps)
        if clock is not None:
            times, origin = self._clock_seconds(clock, origin)
        else:
            if isinstance(timestamps, (bool, np.bool_)) or (
                    isinstance(timestamps, (np.ndarray, list, tuple))
                    and np.asarray(timestamps).dtype == np.bool_):
                raise TypeError(f"timestamps must be numbers (seconds), datetimes "
                                f"or timedeltas, got {timestamps!r} (bool)")
            try:
                times = np.atleast_1d(np.asarray(timestamps, dtype=np.float64))
            except (TypeError, ValueError):
                raise TypeError(
                    "timestamps must be numbers (seconds), datetimes or "
                    f"timedeltas, got {reprlib.repr(timestamps)}") from None
            times = self._seconds(times, origin)
        if times.shape != (k,):
            raise ValueError(f"{k} sample(s) need {k} timestamp(s), got shape "
                             f"{np.shape(timestamps)}")
        return times, origin

    @staticmethod
    def _seconds(times, origin, what="numbers"):
        """Numeric timestamps: refused once the stream's clock is datetimes."""
        if origin is not None:
            raise TypeError(
                "this stream's timestamps are datetimes (counted from "
                f"{origin}), these are {what}; use one kind of timestamps per "
                "stream (flush() or reset() starts a new one)")
        return times

    def _clock_seconds(self, clock, origin):
        """Seconds of a DatetimeIndex (from the stream's origin) or TimedeltaIndex.

        Returns ``(times, origin)``; the first datetime of a stream becomes its
        origin, as the first sample of a DatetimeIndex episode is t=0 in batch.
        """
        if isinstance(clock, pd.TimedeltaIndex):
            self._seconds(None, origin, "timedeltas")
            return timedelta_seconds(clock), origin
        if origin is None:
            if self._last_time is not None:
                raise TypeError(
                    "these timestamps are datetimes but the stream's earlier "
                    "samples had "
                    + ("numeric timestamps" if self._explicit else
                       "no timestamps (implicit times at sampling_rate_)")
                    + "; use one kind of timestamps per stream (flush() or "
                    "reset() starts a new one)")
            if not len(clock):
                return np.empty(0), origin
            origin = clock[0]
        if (origin.tz is None) != (clock.tz is None):
            have, got = (("tz-naive", "tz-aware") if origin.tz is None
                         else ("tz-aware", "tz-naive"))
            raise ValueError(
                f"the stream's timestamps are {have} (origin {origin}) but these "
                f"are {got} ({clock[0] if len(clock) else clock.dtype}); use one "
                "kind, e.g. index.tz_localize('UTC') or index.tz_convert(None); "
                "the stream state is unchanged")
        return timedelta_seconds(clock - origin), origin

    def _frame_values(self, frame):
        cols = [str(c) for c in frame.columns]
        if len(set(cols)) != len(cols):
            dup = sorted({c for c in cols if cols.count(c) > 1})
            raise ValueError(
                f"the {'Series sample' if len(frame) == 1 else 'DataFrame chunk'}"
                f" has duplicated channel names {dup}; batch detection refuses "
                "them too")
        missing = [c for c in self.channels_ if c not in cols]
        if missing:
            raise ValueError(
                f"the DataFrame chunk has columns {cols}; the stream expects "
                f"channels {list(self.channels_)} (missing {missing})")
        idx = [cols.index(c) for c in self.channels_]
        complex_cols = [cols[i] for i in idx
                        if pd.api.types.is_complex_dtype(frame.dtypes.iloc[i])]
        if complex_cols:
            raise ValueError(f"the DataFrame chunk has complex channels "
                             f"{complex_cols}; Complex data not supported")
        try:
            return frame.iloc[:, idx].to_numpy(dtype=np.float64, na_value=np.nan)
        except (TypeError, ValueError):
            for i in idx:
                column = frame.iloc[:, i]
                try:
                    column.to_numpy(dtype=np.float64, na_value=np.nan)
                except (TypeError, ValueError):
                    bad = next((v for v in column if not _is_number(v)), None)
                    what = "Series sample" if len(frame) == 1 else "DataFrame chunk"
                    raise TypeError(
                        f"the {what}'s channel {cols[i]!r} is not numeric: it "
                        f"holds {bad!r} ({type(bad).__name__})") from None
            raise

    def _implicit_times(self, k):
        if self._explicit and self._last_time is not None:
            return self._last_time + np.arange(1, k + 1) / self.sampling_rate_
        start = self.n_samples_seen_
        return (np.arange(k, dtype=np.float64) + start) / self.sampling_rate_

    def _check_order(self, times):
        """Raise unless times increase strictly; return their steps."""
        steps = times[1:] - times[:-1]
        if times.size == 0:
            return steps
        previous = self._last_time
        where = None
        if previous is not None and not times[0] > previous:
            where, before, after = 0, previous, float(times[0])
        elif not (steps > 0).all():
            bad = np.flatnonzero(~(steps > 0))
            if bad.size:
                j = int(bad[0])
                where, before, after = j + 1, float(times[j]), float(times[j + 1])
        if where is not None:
            raise _order_error(where, before, after)
        return steps

    # ------------------------------------------------------------------ update
    def set_allowed(self, labels=None, since=None):
        """Say which labels the current plan step allows (thesis §5).

        From now on, the events whose time is at or after ``since`` are
        returned only if their label is in ``labels``, until the next call's
        ``since`` (:mod:`skshapelet.detect._plan`). Batch detection told the
        same steps (``predict_events(X, allowed=[[(since, labels), ...]])``)
        returns the same events. :meth:`reset` and :meth:`flush` forget the
        plan with the stream.

        Parameters
        ----------
        labels : collection of str or None, default=None
            The allowed labels; None allows every label.
        since : float, optional
            Stream time (s) from which the step applies; later than the
            previous step's. None: the time of the last sample given (or
            -inf before the first), so events still pending from before it
            keep the previous step.

        Returns
        -------
        self : OnlineEventDetector

        Examples
        --------
        >>> from skshapelet.datasets import make_contact_episodes
        >>> from skshapelet import WeakShapeletEventDetector
        >>> X, y = make_contact_episodes(40, kinds=("ramp", "double"),
        ...                              random_state=0)
        >>> det = WeakShapeletEventDetector(random_state=0).fit(X, y)
        >>> online = det.stream().set_allowed({"ramp"})
        >>> events = online.update(X[0]) + online.flush()
        >>> {label for label, *_ in events} <= {"ramp"}
        True
        """
        if since is None:
            since = -np.inf if self._last_time is None else self._last_time
        step = check_schedule([(since, labels)], "set_allowed")[0]
        if self._schedule and step[0] <= self._schedule[-1][0]:
            if step[0] != self._schedule[-1][0] or since is not None and (
                    self._last_time is None or since != self._last_time):
                raise ValueError(
                    f"set_allowed: since={step[0]!r} must be later than the "
                    f"previous step's {self._schedule[-1][0]!r}")
            self._schedule.pop()   # a new plan at the same moment replaces it
        self._schedule.append(step)
        return self

    def _plan_filter(self, events):
        """Drop the events the plan does not allow; forget steps no event needs."""
        events = allowed_events(events, self._schedule)
        if len(self._schedule) > 1 and self._last_time is not None:
            # a pending event is at most the longest confirmation wait old
            horizon = self._last_time - 2.0 * (
                max(self.max_delay_samples_.values(), default=0) + 1
            ) / self.sampling_rate_ - self.preprocessing_delay_
            while len(self._schedule) > 1 and self._schedule[1][0] <= horizon:
                self._schedule.pop(0)
        return events

    def update(self, samples, timestamps=None) -> list:
        """Feed samples; return the events they confirm.

        Parameters
        ----------
        samples : array-like of shape (n_channels,) or (k, n_channels), \
DataFrame or Series
            One sample, a chunk of ``k`` samples, a DataFrame chunk whose index
            is the time in seconds (numbers, timedeltas, or datetimes counted
            from the stream's first sample) and whose columns are matched by
            name to :attr:`channels_` (extra columns are ignored), or one
            sample as a Series indexed by channel name.
        timestamps : float or array-like of shape (k,), optional
            Times (seconds) of numpy or Series samples. None: the stream
            continues at :attr:`sampling_rate_`, the first sample at t=0 (or
            one period after the last timestamp given).

        Returns
        -------
        events : list of (label, time, distance, delay)
            Events confirmed by these samples, sorted by time: the label, the
            event time (match middle, seconds), the distance of the match, and
            the delay (seconds) from the event time to the sample that
            confirmed it.

        Raises
        ------
        ValueError
            For a sample of the wrong width, a missing DataFrame column, a
            wrong number of timestamps, non-finite, duplicated or decreasing
            timestamps; the stream's state is then unchanged.
        TypeError
            For non-numeric samples or a DataFrame without a time index.

        Warns
        -----
        StreamGapWarning
            When these samples hold a time gap or non-finite values (see
            Notes of :class:`OnlineEventDetector`).
        """
        events = self._update(samples, timestamps)
        if self._schedule and events:
            return self._plan_filter(events)
        return events

    def _update(self, samples, timestamps):
        if (self._rate_probe is None and type(samples) is np.ndarray
                and samples.ndim == 1
                and (timestamps is None or type(timestamps) is float
                     or (isinstance(timestamps, numbers.Real)
                         and not isinstance(timestamps, bool)))
                and samples.shape[0] == len(self.channels_)
                and samples.dtype.kind in "fiu"):
            # one numpy sample: the fast paths
            if self._lazy:
                events = self._queue_one(samples, timestamps)
                if events is not None:
                    return events
            elif not self.steps_:
                return self._update_one(samples, timestamps)
        values, times, explicit, origin, steps = self._parse(samples, timestamps)
        k = len(times)
        if k == 0:
            return []
        if self._rate_probe is not None:  # the first samples: judge their rate
            events = probe_rate(self, samples, timestamps, times, explicit,
                                self._rebuilt)
            if events is not None:
                return events
        events: list = []
        if self.steps_:
            self._update_chain(values, times, events)
        else:
            self._detect(values, times, np.isfinite(values).all(axis=1), events,
                         steps)
        self._explicit |= explicit
        self._origin = origin
        self._last_time = float(times[-1])
        self.n_samples_seen_ += k
        events.sort(key=lambda e: (e[1], e[0]))
        return events

    def _rebuilt(self, rate):
        """A new stream of the same model for samples at ``rate``."""
        start, end = (None, None) if self._plan is None else self._plan
        return type(self)(self._source, gap_tolerance=self._gap_arg,
                          sampling_rate=rate, start=start, end=end)

    def _detect(self, values, times, finite, events, steps=None):
        """Feed samples at the detector's rate; split at gaps and bad rows."""
        previous = self._det_last
        if steps is None:
            steps = times[1:] - times[:-1]
        gap = np.empty(len(times), dtype=bool)
        gap[0] = previous is not None and times[0] - previous > self.gap_tolerance_
        np.greater(steps, self.gap_tolerance_, out=gap[1:])
        if finite.all() and not gap.any() and not self._last_bad:
            self._push(values, times, events)
        else:
            self._push_interrupted(values, times, finite, gap, previous, events)
        self._det_last = float(times[-1])

    def _one_time(self, timestamp):
        """Time of one sample given alone; raise for a bad timestamp."""
        previous = self._last_time
        if timestamp is None:
            if self._explicit and previous is not None:
                return previous + 1.0 / self.sampling_rate_
            return float(self.n_samples_seen_) / self.sampling_rate_
        time = float(timestamp)
        if not np.isfinite(time):
            raise ValueError(f"timestamps must be finite, got {time!r}")
        if previous is not None and not time > previous:
            raise _order_error(0, previous, time)
        return time

    def _queue_one(self, sample, timestamp):
        """Queue one raw sample of a lazy chain when nothing is due.

        Returns ``[]`` when it was queued, None when :meth:`update` must run
        the general path (an output is due, the first sample, a long time
        step, a bad timestamp or value, a full queue); the general path then
        validates the sample as for any update.
        """
        pending = self._pending
        if pending is None:
            return None
        buf_v, buf_t, n = pending
        if n >= self._next_due or n >= len(buf_t):
            return None
        previous = self._last_time
        if previous is None:
            return None
        if timestamp is None:
            time = (previous + 1.0 / self.sampling_rate_ if self._explicit
                    else float(self.n_samples_seen_) / self.sampling_rate_)
        else:
            time = float(timestamp)
        step = time - previous
        if not (0.0 < step <= self._lazy_gap):   # also NaN: general path
            return None
        if self._defer and step > self._defer_step:
            # outputs from here on may hold a detector gap: stop deferring
            self._next_due = self._due_now
            if n >= self._next_due:
                return None
        value = sample.astype(np.float64, copy=False)
        # finite and every |value| <= MAX_ABS_VALUE (else the general path
        # drops or refuses it)
        if not value @ value <= _MAX_SUMSQ:
            return None
        buf_v[n] = value
        buf_t[n] = time
        self._pending = (buf_v, buf_t, n + 1)
        if timestamp is not None:
            self._explicit = True
        self._last_time = time
        self.n_samples_seen_ += 1
        return []

    def _update_one(self, sample, timestamp):
        """:meth:`update` with one numpy sample, with little Python overhead."""
        value = sample.astype(np.float64, copy=False)
        # finite, every |value| <= MAX_ABS_VALUE: one test (else the exact ones)
        finite = bool(value @ value <= _MAX_SUMSQ)
        if not finite:
            self._check_magnitude(value[None])   # NaN/inf are dropped later
            finite = bool(np.isfinite(value).all())
        previous = self._last_time
        time = self._one_time(timestamp)
        if timestamp is not None:
            self._explicit = True
        events: list = []
        gap = previous is not None and time - previous > self.gap_tolerance_
        if finite and not gap and not self._last_bad:
            self._push_one(value, time, events)
        else:
            self._push_interrupted(value[None], np.array([time]),
                                   np.array([finite]), np.array([gap]),
                                   previous, events)
        self._last_time = self._det_last = time
        self.n_samples_seen_ += 1
        if len(events) > 1:
            events.sort(key=lambda e: (e[1], e[0]))
        return events

    def _push_interrupted(self, values, times, finite, gap, previous, events):
        """Split a chunk at gaps and bad samples; each ends the segment."""
        gaps, bad_rows = [], 0
        last_bad = self._last_bad
        start = 0
        for r in range(len(times)):
            if finite[r] and not gap[r] and not last_bad:
                continue
            if r > start:
                self._push(values[start:r], times[start:r], events)
            if not finite[r]:
                bad_rows += 1
                if not last_bad:
                    self._end_segment(float(times[r]), events)
                last_bad = True
                start = r + 1
            else:
                if gap[r] and not last_bad:
                    gaps.append((float(times[r - 1]) if r else previous,
                                 float(times[r])))
                    self._end_segment(float(times[r]), events)
                last_bad = False
                start = r
        if start < len(times):
            self._push(values[start:], times[start:], events)
        self._last_bad = last_bad
        self._warn(gaps, bad_rows)

    def _warn(self, gaps, bad_rows):
        if not gaps and not bad_rows:
            return
        parts = []
        if gaps:
            t0, t1 = gaps[0]
            parts.append(f"{len(gaps)} time gap(s) longer than gap_tolerance="
                         f"{self.gap_tolerance_:g} s (first from t={t0:g} to "
                         f"t={t1:g} s)")
        if bad_rows:
            parts.append(f"{bad_rows} sample(s) with NaN or infinite values "
                         "(dropped)")
        warnings.warn(
            "stream interrupted: " + " and ".join(parts) + "; pending matches "
            "were decided as at the end of a stream and the windows restart "
            "after each interruption, so no event spans it",
            StreamGapWarning, stacklevel=4)

    # ------------------------------------------------------------ pipelines
    def _update_chain(self, values, times, events):
        """Run the pipeline's steps on raw samples, then detect on their output.

        Non-finite raw samples never reach the steps; each reaches the
        detector as a non-finite row (stamped like the outputs around it,
        ``preprocessing_delay_`` early), which ends the detector's segment as
        a bad sample does without preprocessing.
        """
        finite = np.isfinite(values).all(axis=1)
        if finite.all():
            out_v, out_t = self._run_chain(values, times, defer=True)
        else:
            # first the outputs a lazy chain deferred: they come before the
            # bad sample's marker
            v, t = self._run_chain(values[:0], times[:0])
            parts_v, parts_t = [v], [t]
            bad = np.flatnonzero(~finite)
            bounds = [-1, *bad.tolist(), len(times)]
            marker = np.full((1, len(self._det_columns)), np.nan)
            for a, b in zip(bounds[:-1], bounds[1:]):
                if a >= 0:
                    parts_v.append(marker)
                    parts_t.append(times[a:a + 1] - self.preprocessing_delay_)
                if b > a + 1:
                    v, t = self._run_chain(values[a + 1:b], times[a + 1:b])
                    parts_v.append(v)
                    parts_t.append(t)
            out_v, out_t = np.concatenate(parts_v), np.concatenate(parts_t)
        if len(out_t):
            self._detect(out_v, out_t, np.isfinite(out_v).all(axis=1), events)
        if self._defer:
            self._wait_for_detector()

    def _run_chain(self, values, times, defer=False):
        """The steps' output for these raw samples (at the detector's columns).

        ``defer``: the samples may wait in the queue while the detector's
        tests cannot fire (see :meth:`_wait_for_detector`).
        """
        if self._lazy:
            values, times = self._take_due(values, times, defer)
            if not len(times):
                return np.empty((0, len(self._det_columns))), times
        v, t = np.ascontiguousarray(values), times
        for step in self.steps_:
            try:
                v, t = step(v, t)
            except ValueError as exc:
                dropped = ("; its samples were dropped" if self._lazy
                           else "; the stream state is unchanged")
                raise ValueError(
                    f"pipeline step {step.kind} failed on samples from "
                    f"t={float(times[0])!r} to t={float(times[-1])!r} s: "
                    f"{exc}{dropped}") from None
            if not len(t):
                break
        if self._lazy:
            # the queued rest (no gap, no output due) follows what the
            # rate-changing step has now seen: its next output is due at
            # this queue index (a lower bound is always safe)
            self._next_due = self._due_now = self._countdown()
        return v[:, self._det_columns], t

    def _take_due(self, values, times, defer=False):
        """Queue raw samples; return those up to the last one with an output due.

        With ``defer``, nothing while every queued sample comes before the
        one the detector may need (``_next_due``) and their time steps are
        short (see :meth:`_wait_for_detector`).
        """
        k = len(times)
        if self._pending is None:
            self._pending = (np.empty((max(64, 2 * k), values.shape[1])),
                             np.empty(max(64, 2 * k)), 0)
        buf_v, buf_t, n = self._pending
        if n + k > len(buf_t):
            size = 2 * (n + k)
            grown_v, grown_t = np.empty((size, buf_v.shape[1])), np.empty(size)
            grown_v[:n], grown_t[:n] = buf_v[:n], buf_t[:n]
            buf_v, buf_t = grown_v, grown_t
        buf_v[n:n + k], buf_t[n:n + k] = values, times
        n += k
        if defer and self._defer and k and n <= self._next_due \
                and self._last_time is not None:
            steps = np.diff(buf_t[n - k - 1:n]) if n > k else np.diff(
                np.concatenate([[self._last_time], times]))
            if steps.max() <= self._defer_step:
                self._pending = (buf_v, buf_t, n)
                return values[:0], times[:0]
        due = (self._rate_step.due(buf_t[:n]) if self._rate_step is not None
               else np.arange(n))   # per-sample steps only: every sample
        if not len(due):
            self._pending = (buf_v, buf_t, n)
            return values[:0], times[:0]
        m = int(due[-1]) + 1
        run_v, run_t = buf_v[:m].copy(), buf_t[:m].copy()
        self._chain_last = float(run_t[-1])
        rest = n - m
        buf_v[:rest], buf_t[:rest] = buf_v[m:n], buf_t[m:n]
        self._pending = (buf_v, buf_t, rest)
        self._next_due = self._due_now = 0  # until the chain has run
        return run_v, run_t

    def _wait_for_detector(self):
        """Let the queue defer the chain while the detector's tests cannot fire.

        The chain then runs at the raw sample that completes the first
        detector sample whose test may fire (:meth:`_slack`), so every event
        is returned by the same update as without deferring.
        """
        slack = self._slack()
        if not slack or self._pending is None:
            return
        buf_v, buf_t, n = self._pending
        if n:
            before = buf_t[0] - self._chain_last if self._chain_last is not None \
                else 0.0
            if before > self._defer_step or (
                    n > 1 and (buf_t[1:n] - buf_t[:n - 1]).max() > self._defer_step):
                return
        self._next_due = self._countdown(slack)

    def _countdown(self, skip=0):
        """Queue index of the lazy chain's next output, or of ``skip`` more."""
        step = self._rate_step
        if step is None:
            return skip           # per-sample steps only: every sample
        if step.countdown is None:
            return 0
        return step.countdown(skip) if skip else step.countdown()

    def _slack(self):
        """How many more detector samples may arrive before one must be tested.

        At a new sample, the relative-minimum test of a shapelet length looks
        at the candidate window ``order`` windows before the newest; it needs
        the detector's state only if that window's distance is not computed
        yet or below a threshold. Returns the number of upcoming samples (of
        one segment) at which no length needs it.
        """
        first = None
        segment = self._segment
        for gi, group in enumerate(self._groups):
            length, order = group.length, group.order
            done = self._done[gi]
            # the candidate tested at the next sample (or the first one)
            c = max(segment + 1 - length - order, 0)
            if c < done:
                below, head = self._below[gi], self._heads[gi]
                size = len(below)
                for window in range(c, done):   # rows of the known candidates
                    if below[(head + window - done) % size]:
                        break
                else:
                    window = done
                c = window
            at = c + length + order - segment   # the sample that tests window c
            first = at if first is None else min(first, at)
        return 0 if first is None else first - 1

    def flush(self) -> list:
        """End the stream: decide the pending matches and return their events.

        The last windows are decided as batch detection decides them at the
        end of an episode (a minimum needs a later window, the neighbourhood
        is clipped). The delay counts until the last sample. The detector is
        then reset for a new stream.

        Returns
        -------
        events : list of (label, time, distance, delay)
        """
        events: list = []
        if self._pending is not None and self._pending[2]:
            # outputs the chain deferred (see _wait_for_detector)
            self._next_due = self._due_now
            self._update_chain(np.empty((0, len(self.channels_))), np.empty(0),
                               events)
        if self._end:
            self._end_segment(float(self._times[self._end - 1]), events)
        if self._schedule:
            events = self._plan_filter(events)
        self.reset()
        events.sort(key=lambda e: (e[1], e[0]))
        return events

    # ---------------------------------------------------------------- kernels
    def _push(self, values, times, events):
        """Append consecutive good samples of one segment and detect."""
        if len(values) == 1:
            self._push_one(values[0], float(times[0]), events)
            return
        for start in range(0, len(values), BLOCK_SIZE):
            self._push_block(values[start:start + BLOCK_SIZE],
                             times[start:start + BLOCK_SIZE], events)

    def _ordered(self, gi):
        """The ring of group ``gi``, oldest window first."""
        ring, head = self._rings[gi], self._heads[gi]
        return ring if head == 0 else np.concatenate([ring[head:], ring[:head]])

    def _make_room(self, k):
        if self._end + k > self._capacity:
            keep = min(self._end, self._keep)
            self._samples[:, :keep] = self._samples[:, self._end - keep:self._end]
            self._times[:keep] = self._times[self._end - keep:self._end]
            self._end = keep

    def _push_one(self, value, time, events):
        """Append one good sample (the single-sample fast path).

        A window's distance is computed only when it is needed: when it is
        the candidate of the relative-minimum test (``order`` windows before
        the newest) or when a candidate below its threshold is tested. The
        windows in between wait and are computed together (the kernel gives
        every window the same bits in a batch of any size), so a quiet
        stream pays one kernel call per ``order + 1`` samples and shapelet
        length instead of one per sample.
        """
        self._make_room(1)
        end = self._end
        self._samples[:, end] = value
        self._times[end] = time
        self._end = end + 1
        self._segment = new = self._segment + 1
        heads, done, belows = self._heads, self._done, self._below
        for gi, group in enumerate(self._groups):
            # the candidate window: ``order`` windows before the newest
            order = group.order
            candidate = new - group.length - order
            if candidate < 0:
                continue
            n_windows = new - group.length + 1
            if candidate >= done[gi]:
                self._catch_up(gi, group, n_windows)
            below = belows[gi]
            row = heads[gi] + candidate - done[gi]   # its row in the ring
            if row < 0:
                row += len(below)
            if below[row]:
                if done[gi] < n_windows:
                    self._catch_up(gi, group, n_windows)
                history = self._ordered(gi)
                rows, members = confirmed_minima(history, group.deltas, order,
                                                 order, 1)
                if rows.size:
                    # row r of the ring is window candidate - order + r
                    self._emit(group, rows, members, history,
                               candidate - order, new - self._end, None, events)
        if self._merger is not None:
            self._release(events)

    def _catch_up(self, gi, group, n_windows):
        """Compute the waiting windows of group ``gi`` up to ``n_windows - 1``."""
        first = self._done[gi]
        count = n_windows - first
        if count <= 0:
            return
        length = group.length
        col = first - (self._segment - self._end)   # buffer column of window first
        rows = group.rows if group.rows is not None else group.used
        block = self._samples[rows, col:col + length + count - 1]
        windows = block[None] if count == 1 else stream_windows(block, length)
        distances = window_distances(windows, group)
        below = (distances < group.deltas).any(axis=1).tolist()
        ring, head, flags = self._rings[gi], self._heads[gi], self._below[gi]
        size = ring.shape[0]
        if count >= size:
            ring[:] = distances[-size:]
            flags[:] = below[-size:]
            head = 0
        else:
            stop = head + count
            if stop <= size:
                ring[head:stop] = distances
                flags[head:stop] = below
            else:
                ring[head:] = distances[:size - head]
                ring[:stop - size] = distances[size - head:]
                flags[head:] = below[:size - head]
                flags[:stop - size] = below[size - head:]
            head = stop % size
        self._heads[gi] = head
        self._done[gi] = n_windows

    def _push_block(self, values, times, events):
        k = len(values)
        self._make_room(k)
        end = self._end + k
        self._samples[:, self._end:end] = values.T
        self._times[self._end:end] = times
        self._end = end
        old = self._segment
        self._segment = new = old + k
        base = new - end  # segment index of buffer column 0
        for gi, group in enumerate(self._groups):
            length = group.length
            first = max(0, old - length + 1)   # first new window
            n_new = max(0, new - length + 1)   # windows after this block
            count = n_new - first
            if count <= 0:
                continue
            done = self._done[gi]              # windows computed before
            col = done - base
            n_calc = n_new - done
            if n_calc == 1:
                windows = self._samples[group.used, col:col + length][None]
            else:
                windows = stream_windows(
                    self._samples[group.used, col:col + length + n_calc - 1],
                    length)
            distances = window_distances(windows, group)
            order = group.order
            # the last 2 * order computed windows, then the others
            history = np.concatenate([self._ordered(gi)[1:], distances])
            self._rings[gi] = ring = history[-(2 * order + 1):].copy()
            self._below[gi] = (ring < group.deltas).any(axis=1).tolist()
            self._heads[gi] = 0
            self._done[gi] = n_new
            # candidates: windows first - order .. n_new - 1 - order
            rows, members = confirmed_minima(history, group.deltas, order,
                                             order + first - done, count)
            if rows.size:
                # row r of history is window done - 2 * order + r
                self._emit(group, rows, members, history, done - 2 * order,
                           base, None, events)
        if self._merger is not None:
            self._release(events)

    def _end_segment(self, reveal_time, events):
        """Decide the pending windows of the segment as at a stream's end."""
        for gi, group in enumerate(self._groups):
            n = self._segment - group.length + 1
            order = group.order
            self._catch_up(gi, group, n)
            if n >= 3:
                history = np.concatenate([
                    self._ordered(gi)[1:],
                    np.full((order, len(group.members)), np.inf)])
                rows, members = confirmed_minima(history, group.deltas, order,
                                                 order, order)
                window0 = n - 2 * order
                ok = (rows + window0 >= 1) & (rows + window0 <= n - 2)
                if ok.any():
                    self._emit(group, rows[ok], members[ok], history, window0,
                               self._segment - self._end, reveal_time, events)
            self._rings[gi][:] = np.inf
            self._below[gi] = [False] * len(self._below[gi])
            self._heads[gi] = 0
            self._done[gi] = 0
        self._last_kept = [None] * len(self._holds)
        if self._merger is not None:
            for label, t, distance, _ in self._merger.finish():
                events.append((label, t, distance,
                               reveal_time - t + self.preprocessing_delay_))
        self._segment = 0
        self._end = 0

    def _emit(self, group, rows, members, history, window0, base, reveal_time,
              events):
        length = group.length
        starts = rows + window0                      # window index in segment
        keep = starts >= 1                           # never the first window
        rows, members, starts = rows[keep], members[keep], starts[keep]
        if not rows.size:
            return
        cols = starts - base
        # seconds from the match centre to the reported event time (as batch)
        offsets = np.array([s.time_offset for s in all_shapelets(self.detector_)])
        when = np.atleast_1d(event_time(self._times, cols, length,
                                        offsets[group.members[members]]))
        if reveal_time is None:
            confirm = self._times[cols + group.order + length - 1]
        else:
            confirm = np.full(len(cols), reveal_time)
        merger = self._merger
        for r, m, t, c, start in zip(rows, members, when, confirm, starts):
            member = int(group.members[m])
            hold = self._holds[member]
            if hold:
                # the early rule's hold (detect._early.suppress_following)
                last = self._last_kept[member]
                self._last_kept[member] = int(start)
                if last is not None and start - last < hold:
                    continue
            t = float(t)
            event = (self._labels[group.members[m]], t, float(history[r, m]),
                     float(c) - t + self.preprocessing_delay_)
            if merger is not None and merger.takes(int(group.members[m])):
                merger.add(int(group.members[m]), int(start), event)
            else:
                events.append(event)

    def _release(self, events):
        """Emit the merged detections of multi-shapelet labels now decided."""
        base = self._segment - self._end   # segment index of buffer column 0
        for (label, t, distance, _), due in self._merger.release(self._segment):
            confirm = float(self._times[due - 1 - base])
            events.append((label, t, distance,
                           confirm - t + self.preprocessing_delay_))
