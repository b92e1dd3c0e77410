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

import numpy as np

__all__ = ["GAP_PERIODS", "default_gap_tolerance", "gap_segments"]

#: Default gap tolerance in sample periods of the nominal rate: a step of more
#: than three periods is a gap (a dropped message or two is not).
GAP_PERIODS = 3.0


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
