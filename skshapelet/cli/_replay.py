"""Replay a recording through a saved model, as the thesis's ROS tool (§4.6).

``skshapelet replay`` calls :func:`replay`; :func:`detect` is its offline
counterpart in Python. Both take a fitted model (a
:class:`~skshapelet.WeakShapeletEventDetector` or a Pipeline ending in one) or
the path of a model file holding one: a ``.skops`` file loads safely; a
joblib/pickle file runs any code it contains when loaded, so it is refused unless
``trust_pickle=True``.
"""

from __future__ import annotations

import os
import sys
import time as _time
from pathlib import Path

import numpy as np
import pandas as pd

from ..core._config import POS_CHANNELS, QUAT_CHANNELS

__all__ = ["load_model", "load_recording", "replay", "detect", "format_event",
           "event_json",
           "needs_plan", "recording_plan"]

_BAG_SUFFIXES = (".bag", ".db3", ".mcap")


class _Stdout:
    """Default of ``out``: the current ``sys.stdout`` when the function runs."""

    def __repr__(self):
        return "sys.stdout"


_STDOUT = _Stdout()


def load_model(model, *, trust_pickle: bool = False):
    """Return ``model``, loading it safely when it is a path.

    Parameters
    ----------
    model : estimator, str or path-like
        A fitted detector or pipeline, or a model file: ``.skops`` files load
        safely; a joblib/pickle file only with ``trust_pickle=True``, because
        loading a pickle runs any code it contains.
    trust_pickle : bool, default=False
        Accept a pickle file (see :func:`skshapelet.core._persistence.load_model`).

    Returns
    -------
    model : estimator
    """
    from ..core._persistence import check_model
    from ..core._persistence import load_model as _load

    if isinstance(model, (str, os.PathLike)):
        return _load(model, trust_pickle=trust_pickle)
    return check_model(model)


def load_recording(recording, *, topic=None, **read_params) -> pd.DataFrame:
    """Read a recording as one episode DataFrame.

    Parameters
    ----------
    recording : DataFrame, str or path-like
        A DataFrame (time index), or a file :func:`skshapelet.io.read_episode`
        reads: ``.csv`` (also compressed), ``.parquet``/``.pq``, or a ROS bag
        (``.bag``, ``.db3``, ``.mcap`` or a ROS2 bag folder).
    topic : str, optional
        The WrenchStamped topic of a bag (see :func:`skshapelet.io.read_rosbag`).
    **read_params
        Passed to :func:`skshapelet.io.read_episode` (``time_column``,
        ``time_unit``, ``sampling_rate``, ``time_source``).

    Returns
    -------
    episode : DataFrame
    """
    from .. import io

    if isinstance(recording, pd.DataFrame):
        return recording
    if not isinstance(recording, (str, os.PathLike)):
        raise TypeError("recording must be a DataFrame or the path of a CSV, "
                        f"Parquet or ROS bag file, got {type(recording).__name__}")
    path = Path(recording)
    if not path.exists():
        raise FileNotFoundError(f"no such recording: {path}")
    return io.read_episode(path, topic=topic, **read_params)


def _model_channels(model):
    names = getattr(model, "feature_names_in_", None)
    if names is None:
        raise TypeError(f"{type(model).__name__} is not a fitted skshapelet model")
    return [str(c) for c in names]


def _select(frame, channels, name):
    missing = [c for c in channels if c not in frame.columns]
    if missing:
        have = [str(c) for c in frame.columns]
        pose = [c for c in missing if c in QUAT_CHANNELS + POS_CHANNELS]
        if pose:
            what = (f"{name}: the model's raw chain needs the tool pose of every "
                    f"sample (orientation {list(QUAT_CHANNELS)}, position "
                    f"{list(POS_CHANNELS)}); the recording has no columns "
                    f"{missing} (it has {have})")
            if _is_bag(name):
                what += ("; a ROS bag gives only its WrenchStamped topic: export "
                         "the wrench with the tool pose to CSV or Parquet")
            raise ValueError(what)
        raise ValueError(f"{name}: the model needs channels {channels}, the "
                         f"recording has {have} (missing {missing})")
    return frame[channels]


def _is_bag(name) -> bool:
    path = Path(str(name))
    return path.suffix in _BAG_SUFFIXES or (path.is_dir()
                                             and (path / "metadata.yaml").exists())


def _plan_steps(model):
    """The steps of a pipeline whose ``reset_stream`` takes a plan."""
    import inspect

    out = []
    for _, step in getattr(model, "steps", [])[:-1]:
        reset = getattr(step, "reset_stream", None)
        if reset is None:
            continue
        try:
            params = inspect.signature(reset).parameters
        except (TypeError, ValueError):
            continue
        if "start" in params:
            out.append(step)
    return out


def needs_plan(model) -> bool:
    """Whether a model can stream only when told the planned start and end.

    Parameters
    ----------
    model : WeakShapeletEventDetector or Pipeline

    Returns
    -------
    bool
        True when a step refuses to start a stream without them
        (``TaskFrameTransformer(direction="auto")``).
    """
    import copy

    from ..detect._incremental import OnlineStepError

    for step in _plan_steps(model):
        try:
            copy.copy(step).reset_stream()
        except OnlineStepError:
            return True
    return False


def recording_plan(frame, name="recording"):
    """The first and last tool positions of a recording (what batch uses).

    Parameters
    ----------
    frame : DataFrame
        With columns ``px``, ``py``, ``pz``.
    name : str
        Named in the error.

    Returns
    -------
    start, end : ndarray of shape (3,)
    """
    missing = [c for c in POS_CHANNELS if c not in frame.columns]
    if missing or not len(frame):
        raise ValueError(
            f"{name}: the plan from the recording is its first and last tool "
            f"positions {list(POS_CHANNELS)}; "
            + (f"it has no columns {missing}" if missing else "it is empty"))
    pos = frame[list(POS_CHANNELS)].to_numpy(dtype=np.float64)
    return pos[0], pos[-1]


def _recording_arrays(frame, channels, name):
    """Values and times (s from the first sample) of a recording, validated."""
    from ..core._data import check_collection

    try:
        collection = check_collection([frame], channels=channels, allow_nan=True)
    except (TypeError, ValueError) as exc:
        text = str(exc).replace("episode 0: ", "").replace("episode 0 ", "")
        raise type(exc)(f"{name}: {text}") from None
    return collection.values[0], collection.times[0]


def format_event(event) -> str:
    """One printed line per event: time, label, delay and distance.

    Parameters
    ----------
    event : tuple
        ``(label, time, distance[, delay])``.

    Returns
    -------
    line : str

    Examples
    --------
    >>> format_event(("wipe_start", 3.52, 0.1234, 0.76))
    't=    3.520 s  wipe_start            delay= 0.760 s  distance=0.1234'
    """
    label, t, distance = event[:3]
    delay = f"  delay={event[3]:6.3f} s" if len(event) > 3 else ""
    return f"t={t:9.3f} s  {label:<20s}{delay}  distance={distance:.4f}"


def event_json(event) -> str:
    """One JSON line per event: label, time, distance and delay (s).

    Times are rounded to the nanosecond (:func:`skshapelet.io.clean_time`).

    Examples
    --------
    >>> event_json(("wipe_start", 0.04 * 88, 0.1234, 0.76))
    '{"label": "wipe_start", "time": 3.52, "distance": 0.1234, "delay": 0.76}'
    """
    import json

    from ..io import clean_time

    record = {"label": str(event[0]), "time": clean_time(event[1]),
              "distance": float(event[2])}
    if len(event) > 3:
        record["delay"] = clean_time(event[3])
    return json.dumps(record)


def replay(model, recording, *, topic=None, realtime=False, chunk_size=1,
           out=_STDOUT, trust_pickle=False, read_params=None,
           plan_from_recording=False, format="text", **stream_params) -> list:
    """Stream a recording through a model and print events as they are confirmed.

    Parameters
    ----------
    model : estimator, str or path-like
        A fitted detector or pipeline, or its model file (see
        :func:`load_model`).
    recording : DataFrame, str or path-like
        See :func:`load_recording`.
    topic : str, optional
        The WrenchStamped topic of a bag.
    realtime : bool, default=False
        Wait between chunks so that samples arrive at their recorded times.
    chunk_size : int, default=1
        Samples per :meth:`~skshapelet.OnlineEventDetector.update`.
    out : file-like or None, default=sys.stdout
        Where to print events (the current ``sys.stdout`` by default; None:
        do not print).
    trust_pickle : bool, default=False
        Accept a joblib/pickle model file; loading a pickle runs any code it
        contains.
    read_params : dict, optional
        Passed to :func:`load_recording` (e.g. ``{"time_unit": "ms"}``).
    plan_from_recording : bool, default=False
        For a raw chain with ``TaskFrameTransformer()`` (``direction="auto"``):
        take the planned start and end tool positions from the recording's
        first and last samples, as ``predict_events`` does, so that the
        replay gives exactly its events. Otherwise pass ``start`` and ``end``.
    format : {"text", "jsonl"}, default="text"
        How every event is printed: :func:`format_event` or one JSON object
        per line (:func:`event_json`).
    **stream_params
        Passed to :class:`~skshapelet.OnlineEventDetector` (e.g.
        ``gap_tolerance``, or ``start`` and ``end``: the planned tool
        positions of a raw chain's episode).

    Returns
    -------
    events : list of (label, time, distance, delay)
        In the order they were confirmed.

    Examples
    --------
    >>> import io, numpy as np, pandas as pd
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
    >>> rec = pd.DataFrame(X[1], columns=["ch0"], index=np.arange(100) / 25)
    >>> events = replay(det, rec)  # the delay depends on the confirmation rule
    t=    1.640 s  bump                  delay=... s  distance=0.0427
    """
    from ..detect._online import OnlineEventDetector

    if not (isinstance(chunk_size, (int, np.integer)) and chunk_size >= 1):
        raise ValueError(f"chunk_size must be a positive integer, got {chunk_size!r}")
    if format not in ("text", "jsonl"):
        raise ValueError(f"format must be 'text' or 'jsonl', got {format!r}")
    line = format_event if format == "text" else event_json
    if out is _STDOUT:
        out = sys.stdout
    model = load_model(model, trust_pickle=trust_pickle)
    name = str(recording) if not isinstance(recording, pd.DataFrame) else "recording"
    channels = _model_channels(model)
    frame = _select(load_recording(recording, topic=topic, **(read_params or {})),
                    channels, name)
    if plan_from_recording:
        if "start" in stream_params or "end" in stream_params:
            raise ValueError("give start and end, or plan_from_recording=True, "
                             "not both")
        if not needs_plan(model):
            raise ValueError("plan_from_recording: the model has no step that "
                             "takes a plan (a raw chain's "
                             "TaskFrameTransformer(direction='auto'))")
        stream_params["start"], stream_params["end"] = recording_plan(frame, name)
    online = OnlineEventDetector(model, **stream_params)
    values, times = _recording_arrays(frame, list(online.channels_), name)
    events: list = []
    start = _time.monotonic()

    def report(found):
        for event in found:
            events.append(event)
            if out is not None:
                print(line(event), file=out, flush=True)

    for pos in range(0, len(values), chunk_size):
        stop = min(pos + chunk_size, len(values))
        if realtime:
            wait = (times[stop - 1] - times[0]) - (_time.monotonic() - start)
            if wait > 0:
                _time.sleep(wait)
        if chunk_size == 1:
            report(online.update(values[pos], float(times[pos])))
        else:
            report(online.update(values[pos:stop], times[pos:stop]))
    report(online.flush())
    return events


def detect(model, paths, *, topic=None, out=None, trust_pickle=False,
           read_params=None) -> list:
    """Detect the events of recordings offline (``predict_events``).

    Parameters
    ----------
    model : estimator, str or path-like
        A fitted detector or pipeline, or its model file (see
        :func:`load_model`).
    paths : sequence of (str, path-like or DataFrame)
        Recordings, see :func:`load_recording`. All are read and checked
        before any is predicted.
    topic : str, optional
        The WrenchStamped topic of bags.
    out : file-like, optional
        Print the events of every recording there.
    trust_pickle : bool, default=False
        Accept a joblib/pickle model file; loading a pickle runs any code it
        contains.
    read_params : dict, optional
        Passed to :func:`load_recording`.

    Returns
    -------
    events : list of list of (label, time, distance)
        One list per recording, in time order.
    """
    model = load_model(model, trust_pickle=trust_pickle)
    channels = _model_channels(model)
    if isinstance(paths, (str, os.PathLike, pd.DataFrame)):
        paths = [paths]
    frames = [
        _select(load_recording(p, topic=topic, **(read_params or {})), channels,
                str(p) if not isinstance(p, pd.DataFrame) else f"recording {i}")
        for i, p in enumerate(paths)]
    result = [list(ev) for ev in model.predict(frames)]
    if out is not None:
        for p, events in zip(paths, result):
            name = str(p) if not isinstance(p, pd.DataFrame) else "recording"
            print(f"{name}: {len(events)} event(s)", file=out)
            for event in events:
                print("  " + format_event(event), file=out)
    return result
