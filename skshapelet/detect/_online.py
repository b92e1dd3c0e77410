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

import datetime
import math
import numbers
import reprlib
import warnings

import numpy as np
import pandas as pd

from ..core._data import (
    MAX_ABS_VALUE,
    array_values,
    channel_message,
    check_magnitude,
    check_times,
    check_unique_columns,
    frame_values,
    time_seconds,
)
from ..core._params import check_gap_tolerance
from ._chain import StreamChain, unpack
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
from ._stream_rate import check_stream_rate, probe_rate, start_probe

__all__ = ["OnlineEventDetector", "StreamGapWarning", "OnlineStepError"]

#: Largest number of samples processed in one block (bounds the temporary
#: window arrays of a large chunk; the result does not depend on it).
BLOCK_SIZE = 1024


#: ``value @ value`` of a sample at most this: finite, every |value| at most
#: MAX_ABS_VALUE (a sufficient test; other samples take the general path).
_MAX_SUMSQ = MAX_ABS_VALUE * MAX_ABS_VALUE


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


def _bad_rows(values):
    """Rows of ``values`` with NaN or infinite values; None when there are none."""
    finite = np.isfinite(values).all(axis=1)
    return None if finite.all() else np.flatnonzero(~finite)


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
    (``stream_per_sample``) before a Downsampler run only when it has an
    output due (:mod:`skshapelet.detect._chain`), so most raw samples cost a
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
        self.steps_, self.detector_ = unpack(detector, sampling_rate)
        self._plan = self._checked_plan(start, end)
        det = self.detector_
        self.classes_ = det.classes_
        self._chain = StreamChain(self.steps_,
                                  [str(c) for c in det.feature_names_in_],
                                  self._plan)
        self.channels_ = self._chain.channels
        self._one_shape = (len(self.channels_),)   # of one numpy sample
        # samples reach the detector as given (no steps, or per-sample steps
        # that the detector runs on its buffer, see _convert)
        self._direct = not self.steps_ or self._chain.late
        self.preprocessing_delay_ = self._chain.delay
        det_rate = detector_rate(det)
        source_rates = [float(st.step.source_rate_) for st in self.steps_
                        if getattr(st.step, "source_rate_", None) is not None]
        if sampling_rate is not None:  # checked by check_stream_rate
            self.sampling_rate_ = float(sampling_rate)
        else:
            self.sampling_rate_ = source_rates[0] if source_rates else det_rate
        if gap_tolerance is None:
            gap_tolerance = GAP_PERIODS / det_rate
        self.gap_tolerance_ = check_gap_tolerance(gap_tolerance)
        self._set_rule(all_shapelets(det))
        self.reset()
        start_probe(self, sampling_rate)  # timestamps: judged on the first ones

    def _set_rule(self, shapelets):
        """Alg. 6 per shapelet: groups by length, holds, the multi-shapelet merge."""
        det = self.detector_
        self._labels = [s.label for s in shapelets]
        self._offsets = np.array([s.time_offset for s in shapelets])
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
        # samples kept across updates: a window is confirmed ``order`` windows
        # after it starts, and its event time needs its samples' times
        self._keep = max((g.length + g.order for g in self._groups), default=0)
        self._capacity = self._keep + BLOCK_SIZE
        self.max_delay_samples_ = {
            s.label: s.length - 1 + orders[i] for i, s in enumerate(shapelets)}
        # labels with several shapelets: their detections wait in a merger
        # until no other shapelet of the label can beat them (detect._multi)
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

    def _checked_plan(self, start, end, default=None):
        """The episode's planned ``(start, end)``, or ``default`` without one."""
        if (start is None) != (end is None):
            raise ValueError("give both start and end of the episode, or neither")
        if start is None:
            return default
        if not any(st.takes_plan for st in self.steps_):
            raise ValueError(
                "start and end are the planned tool positions for a pipeline's "
                "TaskFrameTransformer(direction='auto'); this stream has none ("
                + ("its pipeline has no such step)" if self.steps_ else
                   "its detector has no preprocessing steps)"))
        return (start, end)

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
        self._plan = self._checked_plan(start, end, self._plan)
        self._samples = np.zeros((len(self._chain.columns), self._capacity))
        # per-sample steps run late: the raw samples, converted up to column
        # ``_converted`` of the buffers
        self._raw = (np.zeros((len(self.channels_), self._capacity))
                     if self._chain.late else self._samples)
        self._converted = 0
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
        self.n_samples_seen_ = 0
        # per shapelet: window start (in the segment) of its last candidate
        # (kept or not), for the hold of a held rule
        self._last_kept = [None] * len(self._holds)
        # the plan's steps (set_allowed): [(since, labels or None), ...]
        self._schedule = []
        if self._merger is not None:
            self._merger.reset()
        self._chain.reset(self._plan)
        return self

    def __repr__(self) -> str:
        return (f"OnlineEventDetector(labels={list(self.classes_)}, "
                f"channels={list(self.channels_)}, "
                f"n_samples_seen={self.n_samples_seen_})")

    @property
    def nbytes(self) -> int:
        """Bytes held by the stream's buffers (bounded, see Notes)."""
        return int(self._samples.nbytes + self._times.nbytes
                   + (self._raw.nbytes if self._chain.late else 0)
                   + sum(r.nbytes for r in self._rings))

    # ------------------------------------------------------------------ input
    def _where(self):
        return f"the update at stream sample {self.n_samples_seen_}"

    def _parse(self, samples, timestamps):
        """Validate one update's input without touching the stream's state.

        The samples go through the batch validator's checks
        (:mod:`skshapelet.core._data`), named by their stream position.
        Returns ``(values (k, n_in), times (k,), explicit, origin)``: whether
        the times were given and the origin of a datetime index.
        """
        where, channels, origin = self._where(), self.channels_, self._origin
        if isinstance(samples, pd.DataFrame):
            if timestamps is not None:
                raise TypeError("a DataFrame chunk carries its times in its index; "
                                "do not also pass timestamps")
            values = self._chunk_values(samples, where)
            times, origin = self._index_seconds(samples.index, where, origin)
        elif isinstance(samples, pd.Series):  # one sample, matched by name
            values = self._chunk_values(samples.to_frame().T, where)
        else:
            if samples is None:
                raise TypeError("samples is None: pass one sample (n_channels,), a "
                                "chunk (k, n_channels) or a DataFrame chunk")
            values = array_values(samples, where)
            if values.ndim == 1:
                values = values[None, :]
            if values.ndim != 2 or values.shape[1] != len(channels):
                raise ValueError(
                    f"{where}: a sample must have {len(channels)} values, one per "
                    f"channel {list(channels)}; got an array of shape "
                    f"{np.shape(samples)}, expected (n_samples, {len(channels)})"
                    + ("; its rows look like channels: pass chunk.T"
                       if values.ndim == 2 and values.shape[0] == len(channels)
                       else ""))
        explicit = timestamps is not None or isinstance(samples, pd.DataFrame)
        if timestamps is not None:
            times, origin = self._given_times(timestamps, len(values), where, origin)
        elif not explicit:
            times = self._implicit_times(len(values))
        if explicit:
            check_times(times, where, self._last_time)
        check_magnitude(values, where, channels)
        return values, times, explicit, origin

    def _chunk_values(self, frame, where):
        """A DataFrame chunk's channels (matched by name, others ignored)."""
        cols = tuple(str(c) for c in frame.columns)
        check_unique_columns(cols, where)
        if any(c not in cols for c in self.channels_):
            raise ValueError(channel_message(where, cols, self.channels_,
                                              extra_ok=True))
        if not len(frame):
            return np.empty((0, len(self.channels_)))
        frame = frame.iloc[:, [cols.index(c) for c in self.channels_]]
        return frame_values(frame, where)[0]

    def _given_times(self, timestamps, k, where, origin):
        """Seconds of given timestamps (numbers, datetimes or timedeltas)."""
        clock = _as_clock(timestamps)
        if clock is not None:
            times, origin = self._index_seconds(clock, where, origin)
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
            self._same_clock(origin, "numbers")
        if times.shape != (k,):
            raise ValueError(f"{k} sample(s) need {k} timestamp(s), got shape "
                             f"{np.shape(timestamps)}")
        return times, origin

    def _index_seconds(self, index, where, origin):
        """Seconds of a chunk's time index; datetimes count from the stream's origin.

        Returns ``(times, origin)``; the first datetime of a stream becomes its
        origin, as the first sample of a DatetimeIndex episode is t=0 in batch.
        """
        if not isinstance(index, pd.DatetimeIndex):
            self._same_clock(origin, "timedeltas" if isinstance(
                index, pd.TimedeltaIndex) else "numbers")
            return time_seconds(index, where), origin
        if origin is None:
            if self._last_time is not None:
                raise TypeError(
                    "these timestamps are datetimes but the stream's earlier "
                    "samples had "
                    + ("numeric timestamps" if self._explicit else
                       "no timestamps (implicit times at sampling_rate_)")
                    + "; use one kind of timestamps per stream (flush() or "
                    "reset() starts a new one)")
            if not len(index):
                return np.empty(0), origin
            origin = index[0]
        if (origin.tz is None) != (index.tz is None):
            have, got = (("tz-naive", "tz-aware") if origin.tz is None
                         else ("tz-aware", "tz-naive"))
            raise ValueError(
                f"the stream's timestamps are {have} (origin {origin}) but these "
                f"are {got} ({index[0] if len(index) else index.dtype}); use one "
                "kind, e.g. index.tz_localize('UTC') or index.tz_convert(None); "
                "the stream state is unchanged")
        return time_seconds(index, where, origin), origin

    @staticmethod
    def _same_clock(origin, what):
        """Refuse numbers or timedeltas once the stream's clock is datetimes."""
        if origin is not None:
            raise TypeError(
                "this stream's timestamps are datetimes (counted from "
                f"{origin}), these are {what}; use one kind of timestamps per "
                "stream (flush() or reset() starts a new one)")

    def _implicit_times(self, k):
        if self._explicit and self._last_time is not None:
            return self._last_time + np.arange(1, k + 1) / self.sampling_rate_
        start = self.n_samples_seen_
        return (np.arange(k, dtype=np.float64) + start) / self.sampling_rate_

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
            timestamps (the batch validator's checks, naming the update's
            position in the stream); the stream's state is then unchanged.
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
        one = self._one_sample(samples, timestamps)
        if one is not None and self._direct and self._rate_probe is None:
            # one clean sample straight to the detector: scalar tests only
            value, time = one
            previous = self._det_last
            if not self._last_bad and (
                    previous is None or time - previous <= self.gap_tolerance_):
                events: list = []
                self._push_one(value, time, events)
                self._det_last = time
                self._commit(time, 1, timestamps is not None, self._origin)
                if len(events) > 1:
                    events.sort(key=lambda e: (e[1], e[0]))
                return events
        if one is not None:
            values, times, bad = one[0][None], np.array([one[1]]), None
            explicit, origin = timestamps is not None, self._origin
        else:
            values, times, explicit, origin = self._parse(samples, timestamps)
            bad = _bad_rows(values)
        k = len(times)
        if k == 0:
            return []
        if self._rate_probe is not None:  # the first samples: judge their rate
            events = probe_rate(self, samples, timestamps, times, explicit,
                                self._rebuilt)
            if events is not None:
                return events
        events = []
        last = float(times[-1])
        if self._direct:
            self._detect(values, times, bad, events)
        else:
            values, times = self._chain.run(values, times, bad)
            if len(times):
                self._detect(values, times, _bad_rows(values), events)
            if self._chain.fresh:
                self._chain.wait(self._slack(), self.gap_tolerance_)
        self._commit(last, k, explicit, origin)
        if events:
            events.sort(key=lambda e: (e[1], e[0]))
        return events

    def _commit(self, last, k, explicit, origin):
        """The stream's clock after an update of ``k`` samples ending at ``last``."""
        self._explicit |= explicit
        self._origin = origin
        self._last_time = last
        self.n_samples_seen_ += k

    def _one_sample(self, samples, timestamps):
        """``(value, time)`` of one clean numpy sample, else None.

        Clean: finite values of at most ``MAX_ABS_VALUE`` and a number or no
        timestamp (the common case); any other input goes through
        :meth:`_parse`, the batch validator's checks.
        """
        if (type(samples) is np.ndarray and samples.shape == self._one_shape
                and samples.dtype.kind in "fiu"
                and (timestamps is None or type(timestamps) is float
                     or (isinstance(timestamps, numbers.Real)
                         and not isinstance(timestamps, bool)))):
            value = samples.astype(np.float64, copy=False)
            # finite and every |value| <= MAX_ABS_VALUE: one test
            if value @ value <= _MAX_SUMSQ:
                return value, self._one_time(timestamps)
        return None

    def _rebuilt(self, rate):
        """A new stream of the same model for samples at ``rate``."""
        start, end = (None, None) if self._plan is None else self._plan
        return type(self)(self._source, gap_tolerance=self._gap_arg,
                          sampling_rate=rate, start=start, end=end)

    def _detect(self, values, times, bad, events):
        """Feed samples at the detector's rate; split at gaps and bad rows."""
        previous, k = self._det_last, len(times)
        last = float(times[-1])
        if k == 1:   # one sample: scalar tests
            gap = previous is not None and last - previous > self.gap_tolerance_
            if bad is None and not gap and not self._last_bad:
                self._push_one(values[0], last, events)
                self._det_last = last
                return
            gap = np.array([gap])
        else:
            gap = np.empty(k, dtype=bool)
            gap[0] = previous is not None and times[0] - previous > \
                self.gap_tolerance_
            np.greater(times[1:] - times[:-1], self.gap_tolerance_, out=gap[1:])
        if bad is None and not self._last_bad and not gap.any():
            self._push(values, times, events)
        else:
            finite = np.ones(k, dtype=bool)
            finite[[] if bad is None else bad] = False
            self._push_interrupted(values, times, finite, gap, previous, events)
        self._det_last = last

    def _one_time(self, timestamp):
        """Time of one sample given alone; raise for a bad timestamp."""
        previous = self._last_time
        if timestamp is None:
            if self._explicit and previous is not None:
                return previous + 1.0 / self.sampling_rate_
            return float(self.n_samples_seen_) / self.sampling_rate_
        time = float(timestamp)
        if not (math.isfinite(time) and (previous is None or time > previous)):
            check_times(np.array([time]), self._where(), previous)  # raises
        self._same_clock(self._origin, "numbers")
        return time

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
            StreamGapWarning, stacklevel=6)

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
        values, times = self._chain.drain()   # outputs a wait held
        if len(times):
            self._detect(values, times, _bad_rows(values), events)
        if self._end:
            self._end_segment(float(self._times[self._end - 1]), events)
        if self._schedule:
            events = self._plan_filter(events)
        self.reset()
        events.sort(key=lambda e: (e[1], e[0]))
        return events

    def _slack(self):
        """How many more detector samples may arrive before one must be tested.

        At a new sample, the relative-minimum test of a shapelet length looks
        at the candidate window ``order`` windows before the newest; it needs
        the detector's state only if that window's distance is not computed
        yet or below its threshold (:meth:`_push_one`). Returns the number of
        upcoming samples of this segment at which no length needs it (0 with
        multi-shapelet labels, whose merged detections are released by count).
        """
        if self._merger is not None:
            return 0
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
            self._convert()
            keep = min(self._end, self._keep)
            self._samples[:, :keep] = self._samples[:, self._end - keep:self._end]
            self._times[:keep] = self._times[self._end - keep:self._end]
            self._end = self._converted = keep

    def _convert(self):
        """Run per-sample pipeline steps on the raw samples buffered since last.

        Their output row of a sample depends on it and earlier samples only, so
        running them when the detector needs the values (a window's distance)
        gives the rows of running them at every sample.
        """
        first, end = self._converted, self._end
        if first < end and self._chain.late:
            try:
                values, _ = self._chain.run(self._raw[:, first:end].T,
                                            self._times[first:end])
            except ValueError:   # the samples are dropped (the message says so)
                self._segment -= end - first
                self._end = first
                raise
            self._samples[:, first:end] = values.T
        self._converted = end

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
        self._raw[:, end] = value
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
        self._convert()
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
        self._raw[:, self._end:end] = values.T
        self._times[self._end:end] = times
        self._end = end
        self._convert()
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
        self._convert()   # the steps see every sample, in order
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
        self._end = self._converted = 0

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
        when = np.atleast_1d(event_time(self._times, cols, length,
                                        self._offsets[group.members[members]]))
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
