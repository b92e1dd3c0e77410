"""Where an event lies inside its shapelet, from a few timed episodes.

Weak labels say which events occurred, not when, so detection reports the
middle of the matched window (Alg. 6). Where the event itself lies in that
window is a property of the shapelet: a shapelet cut around a contact's onset
matches half a shapelet after the onset, one cut at its release before it. A
few training episodes with given event times (``use_event_times=True``) pin
this down: every given time of a label is paired with the nearest detection of
the label's shapelet in its episode, and the median of the differences (given
minus matched centre) becomes the shapelet's ``time_offset``, which detection
adds to every event time it reports (:func:`skshapelet.detect._minima.event_time`).
The median ignores a minority of wrong pairs (a detection of another event
next to the given one); the spread is the scaled median absolute deviation.

These are pure functions on arrays; the detector calls :func:`calibrate_shapelet`
once per learned shapelet after the choice.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

__all__ = ["MIN_TIME_PAIRS", "TIMING_FRACTIONS", "TimeCalibration", "pair_offsets",
           "robust_offset", "calibrate_shapelet", "calibrated_timed_scores"]

#: A shapelet's offset is learned only from at least this many given events
#: paired with a detection; with fewer it keeps the match centre.
MIN_TIME_PAIRS = 2

#: The timed choice scores a candidate by its event F1 on the timed episodes
#: after its own calibration, averaged over the tolerances ``dt_max`` times
#: these fractions (2, 1 and 0.5 s for the default ``dt_max`` of 2 s).
TIMING_FRACTIONS = (1.0, 0.5, 0.25)

#: Scale of the median absolute deviation that estimates a normal standard
#: deviation (1 / Phi^-1(3/4)).
MAD_SCALE = 1.4826


class TimeCalibration(NamedTuple):
    """Offset (s) from the match centre to the event, its spread and pairs."""

    offset: float
    spread: float
    n_pairs: int


#: What a shapelet without timed episodes keeps: the match centre.
UNCALIBRATED = TimeCalibration(0.0, float("nan"), 0)


def pair_offsets(detected, given, dt_max: float) -> np.ndarray:
    """Given minus detected time of every given event paired with a detection.

    Each given time takes its nearest detection that no other given time took,
    if one lies within ``dt_max`` (the pairing of
    :func:`skshapelet.learn._refine.timed_detection_scores`); given times are
    taken in time order.

    Parameters
    ----------
    detected : array-like of float
        Match centres of the shapelet's detections in one episode.
    given : array-like of float
        The given times of the label in that episode.
    dt_max : float
        Largest distance of a pair, seconds.

    Returns
    -------
    offsets : ndarray of float
        One entry per paired given time, ``given - detected``.

    Examples
    --------
    >>> pair_offsets([1.0, 5.2, 9.0], [4.5, 8.0, 20.0], 2.0).tolist()
    [-0.7000000000000002, -1.0]
    >>> pair_offsets([1.0, 5.2], [5.0], 2.0).tolist()
    [-0.20000000000000018]
    """
    at = np.sort(np.asarray(detected, dtype=np.float64).ravel())
    used = np.zeros(at.size, dtype=bool)
    out = []
    for t in np.sort(np.asarray(given, dtype=np.float64).ravel()):
        free = np.flatnonzero(~used & (np.abs(at - t) <= dt_max))
        if free.size:
            j = free[np.argmin(np.abs(at[free] - t))]
            used[j] = True
            out.append(t - at[j])
    return np.array(out, dtype=np.float64)


def robust_offset(offsets, min_pairs: int = MIN_TIME_PAIRS) -> TimeCalibration:
    """Median offset and scaled median absolute deviation of paired offsets.

    Parameters
    ----------
    offsets : array-like of float
        Given minus matched time of every pair, seconds.
    min_pairs : int, default=MIN_TIME_PAIRS
        Fewer pairs give :data:`UNCALIBRATED` (offset 0.0: the match centre).

    Returns
    -------
    TimeCalibration

    Examples
    --------
    >>> robust_offset([-0.8, -0.7, -0.75, 1.9])  # one wrong pair is ignored
    TimeCalibration(offset=-0.725, spread=0.07413, n_pairs=4)
    >>> robust_offset([0.3])
    TimeCalibration(offset=0.0, spread=nan, n_pairs=1)
    """
    d = np.asarray(offsets, dtype=np.float64).ravel()
    if d.size < max(1, int(min_pairs)):
        return TimeCalibration(0.0, float("nan"), int(d.size))
    offset = float(np.median(d))
    spread = float(MAD_SCALE * np.median(np.abs(d - offset)))
    return TimeCalibration(round(offset, 6), round(spread, 6), int(d.size))


def calibrate_shapelet(found, times, given, length: int, dt_max: float,
                       min_pairs: int = MIN_TIME_PAIRS) -> TimeCalibration:
    """The time calibration of one shapelet from its detections on timed episodes.

    Parameters
    ----------
    found : tuple of (ndarray of int, ndarray of float, ndarray of int)
        The shapelet's detections on the timed episodes, as
        :func:`skshapelet.learn._refine.detections_of` returns them: episode
        (position in ``times``), distance and window start of each.
    times : sequence of ndarray
        The time index of every timed episode.
    given : sequence of ndarray
        The given times of the shapelet's label in every timed episode (empty
        where the episode holds none).
    length : int
        Shapelet length, samples.
    dt_max : float
        Largest distance of a pair, seconds.
    min_pairs : int, default=MIN_TIME_PAIRS

    Returns
    -------
    TimeCalibration

    Examples
    --------
    >>> import numpy as np
    >>> t = [np.arange(100) * 0.1, np.arange(100) * 0.1]
    >>> found = (np.array([0, 1]), np.array([0.1, 0.2]), np.array([30, 50]))
    >>> calibrate_shapelet(found, t, [np.array([3.0]), np.array([5.1])], 10, 2.0)
    TimeCalibration(offset=-0.45, spread=0.07413, n_pairs=2)
    """
    from ..detect._minima import event_time

    ep, _, start = found
    offsets = []
    for i, want in enumerate(given):
        want = np.asarray(want, dtype=np.float64)
        mine = start[ep == i]
        if not want.size or not mine.size:
            continue
        at = np.atleast_1d(event_time(times[i], mine.astype(np.intp), length))
        offsets.append(pair_offsets(at, want, dt_max))
    offsets = np.concatenate(offsets) if offsets else np.empty(0)
    return robust_offset(offsets, min_pairs)


def calibrated_timed_scores(found, times, lengths, given, dt_max: float,
                            fractions=TIMING_FRACTIONS,
                            min_pairs: int = MIN_TIME_PAIRS):
    """Event F1 of candidates on timed episodes, each after its own calibration.

    Every candidate is calibrated as :func:`calibrate_shapelet` does (pairs
    within ``dt_max``) and its detections, moved by its offset, are scored by
    :func:`skshapelet.detect._minima.timed_f1` at every tolerance ``dt_max *
    f`` for ``f`` in ``fractions``; the score is the mean of those F1 values,
    the area under the candidate's F1 against the tolerance. Scoring the
    match centres at ``dt_max`` alone cannot tell a candidate whose event
    lies at the same place in every match from one whose timing varies by a
    second: after calibration the first places every event within a small
    tolerance, the second does not, and the mean over tolerances prefers it
    (as the average precision of object detection averages over overlap
    thresholds, Lin et al. 2014).

    Parameters
    ----------
    found : list of tuples
        :func:`skshapelet.learn._refine.detections_of` of the candidates on
        the timed episodes (episode = position in ``times``).
    times : sequence of ndarray
        The timed episodes' time indexes.
    lengths : sequence of int
        Each candidate's length, samples.
    given : sequence of ndarray
        The given times of the label in every timed episode (empty where the
        episode holds none).
    dt_max : float
        Largest tolerance and largest distance of a calibration pair, seconds.
    fractions : sequence of float, default=TIMING_FRACTIONS
    min_pairs : int, default=MIN_TIME_PAIRS

    Returns
    -------
    scores : ndarray of shape (n_candidates,)
        Mean event F1 over the tolerances (0.0 for every candidate when no
        time is given).
    calibrations : list of TimeCalibration
        Each candidate's calibration.

    Examples
    --------
    >>> import numpy as np
    >>> t = [np.arange(200) * 0.1] * 3
    >>> given = [np.array([5.0]), np.array([10.0]), np.array([15.0])]
    >>> steady = (np.array([0, 1, 2]), np.zeros(3), np.array([53, 103, 153]))
    >>> jitter = (np.array([0, 1, 2]), np.zeros(3), np.array([48, 110, 145]))
    >>> scores, cal = calibrated_timed_scores([steady, jitter], t, [4, 4],
    ...                                       given, 2.0)
    >>> scores.round(3).tolist(), [c.offset for c in cal]
    ([1.0, 0.778], [-0.5, 0.0])
    """
    from ..detect._minima import event_time, timed_f1

    want = [np.asarray(g, dtype=np.float64) for g in given]
    scores, calibrations = [], []
    for (ep, dist, start), length in zip(found, lengths):
        cal = calibrate_shapelet((ep, dist, start), times, want, int(length),
                                 dt_max, min_pairs)
        at = [np.atleast_1d(event_time(times[i], start[ep == i].astype(np.intp),
                                       int(length), cal.offset))
              for i in range(len(want))]
        scores.append(float(np.mean([timed_f1(at, want, dt_max * f)
                                     for f in fractions]))
                      if sum(w.size for w in want) else 0.0)
        calibrations.append(cal)
    return np.array(scores, dtype=np.float64), calibrations
