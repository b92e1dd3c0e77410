"""The pipeline steps before a stream's detector, run causally on raw samples.

:class:`StreamChain` turns the raw samples of an update into the samples that
reach the detector: every step runs through its streaming protocol
``stream_transform(values, times)`` (:class:`_StreamStep`), non-finite raw
samples are dropped before the steps and reach the detector as a NaN row, which
ends its segment. A chain of per-sample steps (``stream_per_sample``) before
one rate-changing step (a ``Downsampler``) queues the raw samples and runs the
steps only at the raw sample that completes an output of that step
(:class:`_RawQueue`), or, while the detector's next tests cannot fire, at the
one that completes the output its next test needs (:meth:`_RawQueue.wait`):
the per-sample steps give the same rows whenever they run, so the outputs, and
the update that returns each event, are those of running every step at every
sample, and most raw samples cost a copy.
"""

from __future__ import annotations

import copy
import inspect
import numbers

import numpy as np

from ._incremental import OnlineStepError
from ._stream_rate import detector_rate_steps

__all__ = ["StreamChain", "unpack"]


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


#: What a stream reads from the final estimator, all public: the fitted
#: ``shapelets_``, ``classes_``, ``normalizer_``, ``feature_names_in_``,
#: ``resampler_``, ``working_rate_``/``sampling_rate_`` and these parameters.
#: (Duck-typed, so that this module does not import the detector's: the
#: detector's ``stream()`` imports the online detector.)
_DETECTOR_PARAMETERS = ("metric", "suppression_window", "sampling_rate")


def _is_detector(estimator) -> bool:
    return (callable(getattr(estimator, "predict_events", None))
            and all(hasattr(estimator, a) for a in _DETECTOR_PARAMETERS))


def unpack(detector, rate=None):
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


class _RawQueue:
    """Raw samples waiting until the rate-changing step has an output due.

    ``due`` is the queue position of that step's next output as long as no raw
    time step exceeds its gap tolerance (a gap restarts it, and its first
    sample after the gap is an output): samples before it are only copied.
    """

    def __init__(self, step, n_channels):
        self.step = step
        self.gap = self.quiet_gap = float(step.step.gap_tolerance_)
        factor = getattr(step.step, "factor_", None)
        #: raw samples per output while no gap restarts the step (None: unknown)
        self.factor = (int(factor) if isinstance(factor, numbers.Integral)
                       and factor >= 1 and step.countdown is not None else None)
        self.values = np.empty((64, n_channels))
        self.times = np.empty(64)
        self.reset()

    def reset(self):
        self.n = 0          # queued samples
        self.due = 0        # queue position of the next output (0: ask)
        self.last = None    # time of the last queued sample
        self.seen = None    # time of the last sample the step has seen
        self.fresh = False  # the step has just run: ``due`` may be moved on

    def take_due(self, values, times):
        """Queue these samples; return the queued ones up to the last one due."""
        k, n = len(times), self.n
        if n + k > len(self.times):
            size = 2 * (n + k)
            grown_v, grown_t = np.empty((size, self.values.shape[1])), np.empty(size)
            grown_v[:n], grown_t[:n] = self.values[:n], self.times[:n]
            self.values, self.times = grown_v, grown_t
        self.values[n:n + k], self.times[n:n + k] = values, times
        gap = self.quiet_gap
        quiet = k and self.last is not None and times[0] - self.last <= gap and (
            k == 1 or (times[1:] - times[:-1]).max() <= gap)
        if k:
            self.last = float(times[-1])
        self.n = n = n + k
        if quiet and n <= self.due:
            return values[:0], times[:0]
        self.due = 0        # a wait (see :meth:`wait`) ends at a longer step
        due = self.step.due(self.times[:n])
        if not len(due):
            return values[:0], times[:0]
        m = int(due[-1]) + 1
        run_v, run_t = self.values[:m].copy(), self.times[:m].copy()
        self.values[:n - m], self.times[:n - m] = self.values[m:n], self.times[m:n]
        self.n, self.due = n - m, 0
        self.seen = float(run_t[-1])
        return run_v, run_t

    def ran(self):
        """The step has seen the samples taken: its next output's position."""
        self.due = self.step.countdown() if self.step.countdown is not None else 0
        self.fresh = True

    def wait(self, outputs, detector_gap):
        """Let the next ``outputs`` outputs wait in the queue (after a run).

        The detector tests none of its next ``outputs`` samples (see
        ``OnlineEventDetector._slack``), so the step runs at the raw sample
        that completes the one after them, as the outputs would reach the
        detector one by one, and returns every event in the same update.
        Only while every raw time step is short enough that neither the step
        restarts nor its outputs hold a detector gap: a longer step ends the
        wait (``take_due`` then asks the step), so a gap is seen when it comes.
        """
        self.fresh = False
        if not outputs or self.factor is None or self.seen is None:
            return
        self.quiet_gap = gap = min(self.gap, detector_gap / self.factor)
        n = self.n
        if n:
            t = self.times[:n]
            if t[0] - self.seen > gap or (n > 1 and (t[1:] - t[:-1]).max() > gap):
                return
        self.due += outputs * self.factor


class StreamChain:
    """The causal steps before the detector, run on raw samples.

    Parameters
    ----------
    steps : list of _StreamStep
        The steps, in order (empty for a detector alone).
    channels : sequence of str
        The channels the detector expects.
    plan : tuple or None
        The episode's planned ``(start, end)`` tool positions, for the steps
        that take it.

    Attributes
    ----------
    channels : tuple of str
        The raw channels an update gives, in order.
    columns : ndarray of int
        The detector's channels among the last step's outputs.
    delay : float
        The steps' total group delay (s).
    """

    def __init__(self, steps, channels, plan=None):
        self.steps = steps
        for step in steps:   # refuses steps that cannot stream, early
            step.reset(plan)
        channels = tuple(channels)
        self.channels = steps[0].channels if steps else channels
        produced = steps[-1].channels_out if steps else channels
        for prev, nxt in zip(steps[:-1], steps[1:]):
            if prev.channels_out != nxt.channels:
                raise ValueError(
                    f"pipeline step outputs {list(prev.channels_out)} but the "
                    f"next step expects {list(nxt.channels)}")
        missing = [c for c in channels if c not in produced]
        if missing:
            raise ValueError(
                f"the pipeline's last transformer outputs {list(produced)}, "
                f"the detector needs {list(channels)} (missing {missing})")
        self.columns = np.array([produced.index(c) for c in channels],
                                dtype=np.intp)
        self.delay = float(sum(st.delay for st in steps))
        due = [i for i, st in enumerate(steps) if st.due is not None]
        lazy = len(due) == 1 and all(st.per_sample for st in steps[:due[0]])
        self.queue = (_RawQueue(steps[due[0]], len(self.channels)) if lazy
                      else None)
        #: per-sample steps only: the detector runs them on its buffered raw
        #: samples when it needs their values (their output does not change by
        #: waiting), see :meth:`OnlineEventDetector._convert`
        self.late = bool(steps) and not due and all(st.per_sample for st in steps)

    def reset(self, plan):
        for step in self.steps:
            step.reset(plan)
        if self.queue is not None:
            self.queue.reset()

    def run(self, values, times, bad=None):
        """The samples these raw samples send to the detector.

        ``bad``: the rows with NaN or infinite values (None: none). They never
        reach the steps; each reaches the detector as a non-finite row
        (stamped like the outputs around it, ``delay`` early), which ends the
        detector's segment as a bad sample does without preprocessing.
        """
        if bad is None:
            return self._run(values, times)
        # the outputs waiting in the queue come before the first marker
        parts_v, parts_t = self.drain()
        parts_v, parts_t = [parts_v], [parts_t]
        bounds = [-1, *bad.tolist(), len(times)]
        marker = np.full((1, len(self.columns)), np.nan)
        for a, b in zip(bounds[:-1], bounds[1:]):
            if a >= 0:
                parts_v.append(marker)
                parts_t.append(times[a:a + 1] - self.delay)
            if b > a + 1:
                v, t = self._run(values[a + 1:b], times[a + 1:b])
                parts_v.append(v)
                parts_t.append(t)
        return np.concatenate(parts_v), np.concatenate(parts_t)

    @property
    def fresh(self) -> bool:
        """Whether the queued steps have just run (a wait may start)."""
        return self.queue is not None and self.queue.fresh

    def wait(self, outputs, detector_gap):
        """Hold the queue for ``outputs`` outputs no test needs (:class:`_RawQueue`)."""
        self.queue.wait(outputs, detector_gap)

    def drain(self):
        """The outputs due among the queued samples (those a wait held)."""
        if self.queue is not None:
            self.queue.due = 0
        if self.queue is None or not self.queue.n:
            return np.empty((0, len(self.columns))), np.empty(0)
        return self._run(np.empty((0, len(self.channels))), np.empty(0))

    def _run(self, values, times):
        queue = self.queue
        if queue is not None:
            values, times = queue.take_due(values, times)
            if not len(times):
                return np.empty((0, len(self.columns))), times
        v, t = np.ascontiguousarray(values), times
        for step in self.steps:
            try:
                v, t = step(v, t)
            except ValueError as exc:
                dropped = ("; its samples were dropped"
                           if queue is not None or self.late
                           else "; the stream state is unchanged")
                raise ValueError(
                    f"pipeline step {step.kind} failed on samples from "
                    f"t={float(times[0])!r} to t={float(times[-1])!r} s: "
                    f"{exc}{dropped}") from None
            if not len(t):
                break
        if queue is not None:
            queue.ran()
        return v[:, self.columns], t
