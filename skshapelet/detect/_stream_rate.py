"""The rate of a stream, checked as batch detection checks an episode's.

Batch detection decimates an episode whose rate is an integer multiple of the
shapelets' rate with the causal filter of :class:`~skshapelet.Downsampler`
(:func:`skshapelet.core._rate.check_rates`), warns for any other rate and
refuses a time index that is off by 1e3. A stream does the same:

- with ``sampling_rate`` given (samples without timestamps), when it is built
  (:func:`detector_rate_steps`);
- with timestamps (DataFrame chunks, ``timestamps=``), once its first
  :func:`probe_size` samples have arrived (:func:`probe_rate`): their median
  step is the stream's rate, as an episode's median step is its rate. If that
  rate needs another decimation, the stream is rebuilt for it and the probed
  samples are fed again; no event can be confirmed within them (a window
  needs as many samples as its shapelet), so the events are those of batch.
"""

from __future__ import annotations

import copy
import numbers
import warnings

import numpy as np
import pandas as pd

from ..core._rate import RATE_TOLERANCE, SamplingRateWarning, check_rates

__all__ = ["check_stream_rate", "detector_rate_steps", "probe_rate",
           "probe_size", "start_probe"]

#: At most this many samples are probed for the rate of a timestamped stream.
MAX_PROBE = 16


def check_stream_rate(sampling_rate) -> None:
    """Raise ValueError unless ``sampling_rate`` is None or a positive number."""
    if sampling_rate is not None and not (
            isinstance(sampling_rate, numbers.Real)
            and not isinstance(sampling_rate, bool) and sampling_rate > 0
            and np.isfinite(sampling_rate)):
        raise ValueError(f"sampling_rate must be a positive number, got "
                         f"{sampling_rate!r}")


def start_probe(stream, sampling_rate) -> None:
    """Set a new stream up to judge the rate of its first timestamped samples.

    With ``sampling_rate`` given the rate is known: nothing to judge.
    """
    stream._probe_size = probe_size(stream)
    stream._rate_probe = [] if sampling_rate is None else None


def _has_rate_steps(steps) -> bool:
    return any(getattr(st.step, "source_rate_", None) is not None for st in steps)


def detector_rate_steps(detector, rate, pipeline_steps):
    """The ``(name, step)`` that bring samples at ``rate`` to the shapelets' rate.

    ``rate`` None: the detector's own ``resampler_`` (for data at its training
    rate), if it has one. A pipeline with its own Downsampler keeps its steps
    (its rate is checked by :func:`probe_rate`).
    """
    resampler = getattr(detector, "resampler_", None)
    if rate is None or _has_rate_steps(pipeline_steps):
        return [] if resampler is None else [("resampler_", resampler)]
    fitted = float(getattr(detector, "sampling_rate_", rate))
    model = float(getattr(detector, "working_rate_", fitted))
    factor = check_rates([rate], fitted, getattr(detector, "working_rate", None),
                         model, names=[f"the stream (sampling_rate={rate:.4g})"])[0]
    if resampler is not None and factor == resampler.factor_ and abs(
            rate / resampler.source_rate_ - 1.0) <= RATE_TOLERANCE:
        return [("resampler_", resampler)]
    if factor > 1:
        from ..preprocessing._transformers import Downsampler

        channels = [str(c) for c in detector.feature_names_in_]
        first = pd.DataFrame(np.zeros((2, len(channels))), columns=channels,
                             index=pd.Index([0.0, 1.0 / rate], name="time"))
        return [("decimation_", Downsampler(target_rate=rate / factor,
                                            source_rate=rate,
                                            causal=True).fit([first]))]
    return []


def probe_size(stream) -> int:
    """Samples a timestamped stream is probed for before its rate is judged.

    Fewer than the shortest shapelet: no event is confirmed before the rate is
    known.
    """
    shortest = min((g.length for g in stream._groups), default=2)
    return int(max(2, min(MAX_PROBE, shortest)))


def probe_rate(stream, samples, timestamps, times, explicit, make):
    """Judge a timestamped stream's rate once enough samples are in.

    Called by :meth:`OnlineEventDetector.update` before an update touches the
    stream while ``stream._rate_probe`` is a list. Returns None (go on with
    this update) or the events of this update after the stream was rebuilt
    for the measured rate (``make(rate)`` builds the new stream; its
    ValueError for a time index in milliseconds leaves the stream unchanged).
    """
    probe = stream._rate_probe
    if not explicit and not probe:  # no timestamps: the rate is sampling_rate_
        stream._rate_probe = None
        return None
    keep = (copy.deepcopy(samples) if isinstance(samples, (pd.DataFrame, pd.Series))
            else np.array(samples, copy=True))
    entry = (keep, None if timestamps is None else copy.deepcopy(timestamps), times)
    seen = np.concatenate([t for *_, t in probe] + [times])
    if seen.size < stream._probe_size:
        probe.append(entry)
        return None
    steps = np.diff(seen)
    rate = float(1.0 / np.median(steps)) if steps.size else np.nan
    expected = float(stream.sampling_rate_)
    if not np.isfinite(rate) or abs(rate / expected - 1.0) <= RATE_TOLERANCE:
        stream._rate_probe = None
        return None
    if _has_rate_steps(stream.steps_):
        stream._rate_probe = None
        warnings.warn(
            f"the stream's timestamps say {rate:.4g} Hz, but its pipeline "
            f"expects {expected:.4g} Hz: detections at another rate are "
            "unreliable; check the timestamps or refit", SamplingRateWarning,
            stacklevel=3)
        return None
    fresh = make(rate)  # raises for a time index off by 1e3: nothing changed
    stream.__dict__.update(fresh.__dict__)
    stream._rate_probe = None
    events = []
    for value, stamps, _ in probe + [entry]:
        events += stream.update(value, stamps)
    events.sort(key=lambda e: (e[1], e[0]))
    return events
