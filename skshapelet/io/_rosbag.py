"""ROS1 and ROS2 bags of force/torque (``WrenchStamped``) messages.

Read through the optional ``rosbags`` package (``pip install skshapelet[ros]``).
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pandas as pd

from ..core._config import FT_CHANNELS
from ._files import _episode

#: Message types read by :func:`read_rosbag` (ROS2 and ROS1 spellings).
WRENCH_TYPES = ("geometry_msgs/msg/WrenchStamped", "geometry_msgs/WrenchStamped")


def _anyreader():
    try:
        from rosbags.highlevel import AnyReader
        from rosbags.typesys import Stores, get_typestore
    except ImportError:
        raise ImportError(
            "reading ROS bags needs the optional 'rosbags' package: "
            "pip install skshapelet[ros]  (or: pip install rosbags)") from None
    return AnyReader, get_typestore(Stores.ROS2_HUMBLE)


def _open(path):
    AnyReader, typestore = _anyreader()
    path = Path(os.fspath(path))
    if not path.exists():
        raise FileNotFoundError(f"no such file: {path}")
    try:
        reader = AnyReader([path], default_typestore=typestore)
        reader.open()
    except Exception as exc:  # rosbags raises its own error types
        raise ValueError(f"{path}: cannot be opened as a ROS1 or ROS2 bag: "
                         f"{exc}") from None
    return path, reader


def rosbag_topics(path) -> dict:
    """Topics of a ROS bag and their message types.

    Parameters
    ----------
    path : str or path-like
        A ROS1 ``.bag`` file, a ROS2 bag folder, or its ``.db3``/``.mcap`` file.

    Returns
    -------
    topics : dict of str to str
        Topic name to message type (ROS2 spelling, e.g.
        ``geometry_msgs/msg/WrenchStamped``).
    """
    path, reader = _open(path)
    try:
        return {c.topic: c.msgtype for c in reader.connections}
    finally:
        reader.close()


def _wrench_connections(path, reader, topic):
    connections = list(reader.connections)
    if topic is None:
        wrench = sorted({c.topic for c in connections if c.msgtype in WRENCH_TYPES})
        if len(wrench) != 1:
            listing = ", ".join(f"{c.topic} ({c.msgtype})" for c in connections)
            raise ValueError(
                f"{path}: " + ("no geometry_msgs/msg/WrenchStamped topic" if not
                               wrench else f"{len(wrench)} WrenchStamped topics "
                               f"{wrench}") + "; choose one with topic=. Topics: "
                + (listing or "none"))
        topic = wrench[0]
    chosen = [c for c in connections if c.topic == topic]
    if not chosen:
        raise ValueError(f"{path}: no topic {topic!r}; its topics are "
                         f"{sorted({c.topic for c in connections})}")
    bad = sorted({c.msgtype for c in chosen if c.msgtype not in WRENCH_TYPES})
    if bad:
        raise ValueError(f"{path}: topic {topic!r} has message type {bad[0]}, not "
                         "geometry_msgs/msg/WrenchStamped")
    return topic, chosen


def _wrench_records(path, topic, time_source):
    """Yield ``(stamp_ns, (fx, fy, fz, tx, ty, tz))`` of every message."""
    if time_source not in ("header", "receive"):
        raise ValueError(f"time_source must be 'header' or 'receive', got "
                         f"{time_source!r}")
    path, reader = _open(path)
    try:
        topic, connections = _wrench_connections(path, reader, topic)
        for connection, received, raw in reader.messages(connections=connections):
            msg = reader.deserialize(raw, connection.msgtype)
            if time_source == "header":
                stamp = msg.header.stamp
                ns = int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)
            else:
                ns = int(received)
            f, t = msg.wrench.force, msg.wrench.torque
            yield ns, (f.x, f.y, f.z, t.x, t.y, t.z)
    finally:
        reader.close()


def read_rosbag(path, topic: str | None = None, *, time_source: str = "header",
                ) -> pd.DataFrame:
    """Read the force/torque messages of a ROS1 or ROS2 bag as one episode.

    Parameters
    ----------
    path : str or path-like
        A ROS1 ``.bag`` file, a ROS2 bag folder (with ``metadata.yaml``), or
        a ROS2 ``.db3``/``.mcap`` file.
    topic : str, optional
        The ``geometry_msgs/msg/WrenchStamped`` topic. None: the bag's only
        such topic (a ValueError lists the candidates otherwise).
    time_source : {"header", "receive"}, default="header"
        ``"header"``: the message's ``header.stamp``, the time the sensor
        driver took the reading, unaffected by transport and recording
        latency; ``"receive"``: the time the recorder received the message,
        for drivers that leave the header stamp empty.

    Returns
    -------
    episode : DataFrame
        Columns ``fx fy fz tx ty tz`` (N, N m); index ``time``: seconds since
        the first message's time, computed from integer nanoseconds.

    Raises
    ------
    ImportError
        When ``rosbags`` is not installed (``pip install skshapelet[ros]``).
    FileNotFoundError
        When the bag does not exist.
    ValueError
        Naming the bag: not a bag, no or several WrenchStamped topics, a
        topic of another type, no messages, or non-increasing times (e.g.
        header stamps not filled in: try ``time_source="receive"``).

    Examples
    --------
    >>> df = read_rosbag("recording.bag", "/ft_sensor/wrench")  # doctest: +SKIP
    >>> list(df.columns)  # doctest: +SKIP
    ['fx', 'fy', 'fz', 'tx', 'ty', 'tz']
    """
    stamps, values = [], []
    for ns, sample in _wrench_records(path, topic, time_source):
        stamps.append(ns)
        values.append(sample)
    if not stamps:
        raise ValueError(f"{path}: the WrenchStamped topic has no messages")
    stamps = np.asarray(stamps, dtype=np.int64)
    times = (stamps - stamps[0]) / 1e9
    frame = pd.DataFrame(np.asarray(values, dtype=np.float64), columns=FT_CHANNELS,
                         index=pd.Index(times, name="time"))
    try:
        return _episode(frame, path, None)
    except ValueError as exc:
        if "strictly increasing" in str(exc) and time_source == "header":
            raise ValueError(f"{exc}; the header stamps may not be filled in or "
                             "be out of order, try time_source='receive'") from None
        raise


def iter_rosbag(path, topic: str | None = None, *, chunk_size: int = 1,
                time_source: str = "header") -> Iterator[tuple]:
    """Yield the force/torque samples of a bag in chunks, for replay.

    Parameters
    ----------
    path : str or path-like
        As :func:`read_rosbag`.
    topic : str, optional
        As :func:`read_rosbag`.
    chunk_size : int, default=1
        Samples per chunk.
    time_source : {"header", "receive"}, default="header"
        As :func:`read_rosbag`.

    Yields
    ------
    timestamp, sample : float and ndarray of shape (6,)
        With ``chunk_size=1``: seconds since the first message and
        ``(fx, fy, fz, tx, ty, tz)``.
    timestamps, samples : ndarray of shape (k,) and (k, 6)
        With ``chunk_size > 1`` (the last chunk may be shorter).

    The times are those of :func:`read_rosbag`, so streaming these chunks
    through an :class:`~skshapelet.OnlineEventDetector` finds the events
    ``predict_events`` finds on ``read_rosbag(path)``. Times are not checked
    here; the online detector rejects non-increasing ones.
    """
    if not (isinstance(chunk_size, (int, np.integer)) and chunk_size >= 1):
        raise ValueError(f"chunk_size must be a positive integer, got {chunk_size!r}")
    first = None
    stamps, values = [], []
    for ns, sample in _wrench_records(path, topic, time_source):
        if first is None:
            first = ns
        if chunk_size == 1:
            yield float((np.int64(ns) - np.int64(first)) / 1e9), np.array(
                sample, dtype=np.float64)
            continue
        stamps.append(ns)
        values.append(sample)
        if len(stamps) == chunk_size:
            yield ((np.asarray(stamps, dtype=np.int64) - first) / 1e9,
                   np.asarray(values, dtype=np.float64))
            stamps, values = [], []
    if stamps:
        yield ((np.asarray(stamps, dtype=np.int64) - first) / 1e9,
               np.asarray(values, dtype=np.float64))
