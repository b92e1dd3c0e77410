"""Where an episode's time base breaks: the segments between time gaps.

One rule for batch and stream (thesis §3.5 runs Alg. 6 on contiguous data): a
step between consecutive timestamps longer than the gap tolerance ends a
segment, and no window of the detector, and no filter of a causal
:class:`~skshapelet.Downsampler`, spans it. The default tolerance is
:data:`GAP_PERIODS` sample periods of the nominal rate. Pure functions on
numpy arrays; :class:`~skshapelet.OnlineEventDetector` applies the same rule
sample by sample.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

__all__ = [
    "GAP_PERIODS",
    "StreamGapWarning",
    "default_gap_tolerance",
    "detector_rate",
    "gap_segments",
    "merge_segment_events",
    "split_at_gaps",
]

#: Default gap tolerance in sample periods of the nominal rate: a step of more
#: than three periods is a gap (a dropped message or two is not).
GAP_PERIODS = 3.0


class StreamGapWarning(UserWarning):
    """A stream or episode had a time gap or non-finite samples; windows restarted."""


def detector_rate(detector) -> float:
    """The nominal rate (Hz) at which a fitted detector judges gaps.

    The detector's ``sampling_rate`` (the rate of numpy episodes), or the
    training data's rate ``sampling_rate_`` when the two differ by more than
    0.1 %; for a detector that decimates its input (``resampler_``), its
    ``working_rate_``. Batch detection and the stream use the same one.
    """
    if getattr(detector, "resampler_", None) is not None:
        # detection runs on the decimated data: gaps are judged there
        return float(detector.working_rate_)
    rate = float(detector.sampling_rate)
    fitted = float(getattr(detector, "sampling_rate_", rate))
    if abs(fitted - rate) > 1e-3 * rate:
        rate = fitted
    return rate


def default_gap_tolerance(rate: float) -> float:
    """Return the default gap tolerance (s) at a nominal rate (Hz).

    Examples
    --------
    >>> round(default_gap_tolerance(25.0), 12)
    0.12
    """
    return GAP_PERIODS / float(rate)


def gap_segments(times: np.ndarray, gap_tolerance: float) -> list[slice]:
    """Split an episode at its time gaps.

    Parameters
    ----------
    times : ndarray of shape (n_samples,)
        Strictly increasing times (s).
    gap_tolerance : float
        Largest step (s) between consecutive samples that is not a gap.

    Returns
    -------
    segments : list of slice
        The contiguous segments in time order, covering every sample; one
        slice ``slice(0, n_samples)`` without gaps (and for an empty episode).

    Examples
    --------
    >>> gap_segments(np.array([0.0, 0.04, 0.08, 1.0, 1.04]), 0.12)
    [slice(0, 3, None), slice(3, 5, None)]
    >>> gap_segments(np.arange(4) * 0.04, 0.12)
    [slice(0, 4, None)]
    """
    times = np.asarray(times, dtype=np.float64)
    starts = np.flatnonzero(np.diff(times) > gap_tolerance) + 1
    bounds = [0, *starts.tolist(), len(times)]
    return [slice(a, b) for a, b in zip(bounds[:-1], bounds[1:])]


@dataclass(frozen=True)
class Segments:
    """The contiguous segments of a collection's episodes.

    Attributes
    ----------
    values, times : tuple of ndarray
        One entry per segment, in episode order (views of the episodes).
    owner : ndarray of int
        The episode of every segment.
    n_episodes : int
    """

    values: tuple
    times: tuple
    owner: np.ndarray
    n_episodes: int

    def __len__(self) -> int:
        return len(self.values)


def split_at_gaps(values, times, gap_tolerance: float, *,
                  warn: bool = True) -> Segments:
    """Split every episode at its time gaps (:func:`gap_segments`).

    Parameters
    ----------
    values, times : sequence of ndarray
        Per episode, ``(n_samples, n_channels)`` values and their times.
    gap_tolerance : float
        Largest step (s) that is not a gap.
    warn : bool, default=True
        Issue one :class:`StreamGapWarning` naming the episodes with gaps.

    Returns
    -------
    segments : Segments

    Examples
    --------
    >>> t = np.array([0.0, 0.04, 0.08, 1.0, 1.04])
    >>> seg = split_at_gaps([np.zeros((5, 1))], [t], 0.12, warn=False)
    >>> [len(s) for s in seg.times], seg.owner.tolist()
    ([3, 2], [0, 0])
    """
    out_v, out_t, owner, gapped = [], [], [], []
    for i, (v, t) in enumerate(zip(values, times, strict=True)):
        parts = gap_segments(t, gap_tolerance)
        if len(parts) > 1:
            first = parts[1].start
            gapped.append((i, len(parts) - 1, float(t[first - 1]), float(t[first])))
        for sl in parts:
            out_v.append(v[sl])
            out_t.append(t[sl])
            owner.append(i)
    if warn and gapped:
        i, n, t0, t1 = gapped[0]
        more = (f" and {len(gapped) - 1} more episode(s)" if len(gapped) > 1
                else "")
        warnings.warn(
            f"episode {i} has {n} time gap(s) longer than gap_tolerance="
            f"{gap_tolerance:g} s (first from t={t0:g} to t={t1:g} s){more}: "
            "detection runs on each contiguous segment, no window spans a gap, "
            "exactly as a stream does", StreamGapWarning, stacklevel=3)
    return Segments(tuple(out_v), tuple(out_t), np.asarray(owner, dtype=np.intp),
                    len(values))


def merge_segment_events(per_segment, segments: Segments) -> list[list]:
    """Events of the segments gathered per episode, in time order.

    Examples
    --------
    >>> seg = Segments((None, None), (None, None), np.array([0, 0]), 2)
    >>> merge_segment_events([[("a", 1.0)], [("b", 2.0)]], seg)
    [[('a', 1.0), ('b', 2.0)], []]
    """
    out: list[list] = [[] for _ in range(segments.n_episodes)]
    for events, i in zip(per_segment, segments.owner, strict=True):
        out[i].extend(events)
    return out
