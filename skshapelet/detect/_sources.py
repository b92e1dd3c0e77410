"""Feed any source of timed samples into an online detector (thesis §4.6).

A robot driver, a ROS subscriber, a file reader or a socket yields readings as
``(timestamp, wrench)`` or ``(timestamp, wrench, pose)``;
:func:`stream_events` turns them into the rows an
:class:`~skshapelet.OnlineEventDetector` expects (its ``channels_``, by name)
and yields the events as they are confirmed. Independent of
:mod:`skshapelet.io`: nothing here reads files.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator

import numpy as np

from ..core._config import FT_CHANNELS, POS_CHANNELS, QUAT_CHANNELS

__all__ = ["stream_events"]

#: Names of the values of one sample, in the order the adapter lays them out:
#: the wrench, then a pose's orientation and position.
_SAMPLE_CHANNELS = FT_CHANNELS + QUAT_CHANNELS + POS_CHANNELS


def _pose(pose, k: int) -> np.ndarray:
    """``(qx, qy, qz, qw, px, py, pz)`` from a pose given as 7 numbers or a pair."""
    if isinstance(pose, tuple) and len(pose) == 2:
        position, orientation = pose
        try:
            position = np.asarray(position, dtype=np.float64)
            orientation = np.asarray(orientation, dtype=np.float64)
        except (TypeError, ValueError):
            position = orientation = np.empty(0)
        if position.shape != (3,) or orientation.shape != (4,):
            raise ValueError(
                f"sample {k}: a pose given as a pair must be (position (3,), "
                f"orientation (qx, qy, qz, qw)), got {pose!r}")
        return np.concatenate([orientation, position])
    try:
        flat = np.asarray(pose, dtype=np.float64)
    except (TypeError, ValueError):
        flat = np.empty(0)
    if flat.shape != (7,):
        raise ValueError(
            f"sample {k}: a pose must be 7 numbers (px, py, pz, qx, qy, qz, qw), "
            "the order of a ROS geometry_msgs/Pose, or a pair (position, "
            f"orientation); got {pose!r}")
    return np.concatenate([flat[3:], flat[:3]])


def stream_events(online, samples: Iterable, *, batch_size: int = 1,
                  flush: bool = True) -> Iterator[tuple]:
    """Run an online detector over an iterator of timed samples.

    Parameters
    ----------
    online : OnlineEventDetector
        The detector (``detector.stream()`` or ``pipeline.stream(...)``); its
        ``channels_`` name the values it needs.
    samples : iterable of tuple
        ``(timestamp, wrench)`` or ``(timestamp, wrench, pose)``: the time in
        seconds, the 6 values ``(fx, fy, fz, tx, ty, tz)`` (sensor frame for a
        raw pipeline), and the pose, 7 numbers ``(px, py, pz, qx, qy, qz, qw)``
        (the tool position in the world frame, m, and the scalar-last
        orientation of the sensor) or a pair ``(position, orientation)``.
        Needed when the detector's channels include pose columns.
    batch_size : int, default=1
        Samples per :meth:`~skshapelet.OnlineEventDetector.update` call. More
        is cheaper per sample but an event is then yielded only when its
        batch is complete (up to ``batch_size - 1`` samples later); the events
        themselves do not change.
    flush : bool, default=True
        Call :meth:`~skshapelet.OnlineEventDetector.flush` when the samples
        end, yielding the events only the end confirms (and resetting the
        detector).

    Yields
    ------
    event : tuple
        ``(label, time, distance, delay)`` as ``update`` returns them, in the
        order they are confirmed.

    Raises
    ------
    ValueError
        For a sample that is not ``(timestamp, wrench[, pose])``, a wrench of
        the wrong size, or a missing pose the detector needs; the message
        names the sample's position in the iterator.

    Examples
    --------
    >>> import numpy as np
    >>> from skshapelet import WeakShapeletEventDetector
    >>> rng = np.random.RandomState(0)
    >>> bump = np.sin(np.linspace(0, np.pi, 12)) * 3
    >>> X, y = [], []
    >>> for i in range(20):
    ...     x = rng.normal(0, 0.05, (100, 6))
    ...     if i % 2:
    ...         x[40:52, 2] += bump
    ...     X.append(x)
    ...     y.append({"bump"} if i % 2 else set())
    >>> det = WeakShapeletEventDetector(max_length=12, n_lengths=1, max_dims=1,
    ...                                 sigma_min=0.2, random_state=0).fit(X, y)
    >>> readings = ((k / 25.0, X[1][k]) for k in range(100))   # (t, wrench)
    >>> events = list(stream_events(det.stream(), readings))
    >>> [(label, round(t, 2)) for label, t, *_ in events]
    [('bump', 1.84)]
    >>> [e[:3] for e in events] == det.predict_events(X[1:2])[0]
    True
    """
    if not (isinstance(batch_size, (int, np.integer)) and batch_size >= 1):
        raise ValueError(f"batch_size must be a positive integer, got {batch_size!r}")
    channels = list(online.channels_)
    unknown = [c for c in channels if c not in _SAMPLE_CHANNELS]
    if unknown:
        raise ValueError(
            f"the detector expects channels {channels}; a (timestamp, wrench, "
            f"pose) sample has no {unknown}; call update() with your own rows")
    columns = [_SAMPLE_CHANNELS.index(c) for c in channels]
    needs_pose = max(columns) >= len(FT_CHANNELS)
    rows, times = [], []
    for k, sample in enumerate(samples):
        if not isinstance(sample, (tuple, list)) or len(sample) not in (2, 3):
            raise ValueError(f"sample {k} must be (timestamp, wrench) or "
                             f"(timestamp, wrench, pose), got {sample!r}")
        try:
            wrench = np.asarray(sample[1], dtype=np.float64)
        except (TypeError, ValueError):
            wrench = np.empty(0)
        if wrench.shape != (6,):
            raise ValueError(f"sample {k}: the wrench must be 6 numbers (fx, fy, "
                             f"fz, tx, ty, tz), got {sample[1]!r}")
        if len(sample) == 3:
            row = np.concatenate([wrench, _pose(sample[2], k)])
        elif needs_pose:
            raise ValueError(
                f"sample {k} has no pose, but the detector needs "
                f"{[c for c in channels if c not in FT_CHANNELS]} (a pipeline "
                "with GravityCompensator/TaskFrameTransformer): yield "
                "(timestamp, wrench, pose)")
        else:
            row = wrench
        rows.append(row[columns])
        times.append(sample[0])
        if len(rows) == batch_size:
            yield from _update(online, rows, times)
            rows, times = [], []
    if rows:
        yield from _update(online, rows, times)
    if flush:
        yield from online.flush()


def _update(online, rows, times):
    if len(rows) == 1:
        return online.update(rows[0], float(times[0]))
    return online.update(np.vstack(rows), np.asarray(times, dtype=np.float64))
