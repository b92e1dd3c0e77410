"""Read recorded episodes: CSV, Parquet and ROS bags of force/torque messages.

Every reader returns an *episode* (see ``docs/data_model.md``): a
:class:`pandas.DataFrame` whose
index is the time in seconds (float, strictly increasing, named ``time``) and
whose columns are channels, validated by the same checks as every estimator
input; errors name the file.

- :func:`read_csv`, :func:`read_parquet`: episode files with a time column;
- :func:`read_rosbag`: ``geometry_msgs/msg/WrenchStamped`` messages of a ROS1
  (``.bag``) or ROS2 (bag folder, ``.db3`` or ``.mcap``) bag, through the
  optional `rosbags <https://pypi.org/project/rosbags/>`_ package
  (``pip install skshapelet[ros]``); :func:`iter_rosbag` yields the same
  samples in chunks, for replay;
- :func:`read_episode`: any of these by the file's suffix; :func:`read_episodes`:
  a folder (or list) of episode files and a labels CSV (:func:`read_labels`);
- :func:`write_detections`: detected events as CSV or JSON (times rounded by
  :func:`clean_time`);
- :func:`cut_episodes`: cut long recordings into episodes from a windows table
  and carry their labels;
- :func:`from_aeon`, :func:`to_aeon`, :func:`from_sktime`, :func:`to_sktime`:
  converters from and to aeon/sktime collections (channels-first 3-D arrays,
  lists of 2-D arrays, MultiIndex DataFrames);
- :func:`save_model`, :func:`load_model`: model files, ``.skshapelet`` (safe
  to load, skshapelet's own format), ``.skops`` (safe, needs skops)
  or joblib (a pickle: loading it runs any code it contains, so
  :func:`load_model` needs ``trust_pickle=True`` for it).
"""

from __future__ import annotations

import io
import os
import warnings
from collections.abc import Iterator, Sequence
from pathlib import Path

import numpy as np
import pandas as pd

from .core._config import FT_CHANNELS
from .core._data import check_collection, default_channel_names, event_timestamps
from .core._persistence import load_model, save_model

__all__ = ["read_csv", "read_parquet", "read_rosbag", "iter_rosbag",
           "rosbag_topics", "read_episode", "read_episodes", "find_episodes",
           "episode_name", "read_labels", "read_event_times", "with_event_times",
           "write_detections", "from_aeon",
           "to_aeon", "from_sktime", "to_sktime", "save_model", "load_model",
           "event_timestamps", "clean_time", "cut_episodes", "write_episodes",
           "WRENCH_TYPES", "TIME_DECIMALS",
           "EPISODE_SUFFIXES", "DETECTION_COLUMNS", "TIME_UNITS"]

#: Message types read by :func:`read_rosbag` (ROS2 and ROS1 spellings).
WRENCH_TYPES = ("geometry_msgs/msg/WrenchStamped", "geometry_msgs/WrenchStamped")


# ---------------------------------------------------------------- episode files


def _episode(frame: pd.DataFrame, path, channels) -> pd.DataFrame:
    """Validate a frame read from ``path`` and give it a float time index."""
    if channels is not None:
        if isinstance(channels, (str, bytes)):
            raise TypeError(f"channels must be a list of column names, got the "
                            f"string {channels!r}; use [{channels!r}]")
        channels = [str(c) for c in channels]
        missing = [c for c in channels if c not in frame.columns]
        if missing:
            raise ValueError(f"{path}: no column(s) {missing}; its columns are "
                             f"{[str(c) for c in frame.columns]}")
        frame = frame[channels]
    try:
        collection = check_collection([frame])
    except (TypeError, ValueError) as exc:
        raise type(exc)(str(exc).replace("episode 0", str(path), 1)) from None
    return pd.DataFrame(collection.values[0],
                        index=pd.Index(collection.times[0], name="time"),
                        columns=list(collection.channels))


#: Units of a numeric time column and their length in seconds.
TIME_UNITS = {"s": 1.0, "ms": 1e-3, "us": 1e-6, "ns": 1e-9}

_COMPRESSED = {".gz": "gzip", ".bz2": "bz2", ".xz": "lzma"}


def _check_rate(sampling_rate):
    if isinstance(sampling_rate, bool) or not isinstance(
            sampling_rate, (int, float, np.number)) or not (
            np.isfinite(sampling_rate) and sampling_rate > 0):
        raise ValueError(f"sampling_rate must be a positive number (Hz), got "
                         f"{sampling_rate!r}")
    return float(sampling_rate)


def _check_unit(time_unit):
    if not isinstance(time_unit, str) or time_unit not in TIME_UNITS:
        raise ValueError(f"time_unit must be one of {list(TIME_UNITS)}, got "
                         f"{time_unit!r}")
    return TIME_UNITS[time_unit]


def _set_time(frame, path, time_column, sampling_rate, time_unit="s"):
    scale = _check_unit(time_unit)
    if time_column is None:
        if sampling_rate is None:
            raise ValueError(f"{path}: without a time column give sampling_rate "
                             "(Hz) to build the time index")
        rate = _check_rate(sampling_rate)
        if "time" in frame.columns:
            warnings.warn(f"{path} has a 'time' column, but without time_column "
                          "the time is row / sampling_rate and 'time' is read as "
                          "a channel", UserWarning, stacklevel=4)
        frame = frame.copy()
        frame.index = pd.Index(np.arange(len(frame)) / rate, name="time")
        return frame
    if time_column in frame.columns:
        frame = frame.set_index(time_column)
    elif frame.index.name != time_column:
        raise ValueError(f"{path}: no time column {time_column!r}; its columns are "
                         f"{[str(c) for c in frame.columns]} (pass time_column=, "
                         "or time_column=None with sampling_rate=)")
    if scale != 1.0 and pd.api.types.is_numeric_dtype(frame.index.dtype) and \
            not pd.api.types.is_bool_dtype(frame.index.dtype):
        frame.index = pd.Index(frame.index.to_numpy(dtype=np.float64) * scale,
                               name=frame.index.name)
    return frame


def _check_file(path, what="file") -> Path:
    path = Path(os.fspath(path))
    if not path.exists():
        raise FileNotFoundError(f"no such {what}: {path}")
    if path.is_dir():
        raise IsADirectoryError(
            f"{path} is a directory, not a {what}; read_episodes(folder) reads "
            "every episode file of a folder")
    return path


def _read_text_table(path, what: str) -> pd.DataFrame:
    """A CSV read as text (no NaN guessing), column names stripped.

    ``what`` names the file in the error (``"a labels CSV"``).
    """
    try:
        table = pd.read_csv(path, dtype=str, keep_default_na=False,
                            skipinitialspace=True)
    except (pd.errors.ParserError, UnicodeDecodeError,
            pd.errors.EmptyDataError) as exc:
        raise ValueError(f"{path}: cannot be read as {what}: {exc}") from None
    table.columns = [str(c).strip() for c in table.columns]
    return table


def _to_datetime(column, path, name):
    """Parse a time column of strings.

    ISO 8601 first (rows may differ in their fractional seconds), then pandas'
    inference, then element by element.
    """
    for kwargs in ({"format": "ISO8601"}, {}, {"format": "mixed"}):
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", UserWarning)
                return pd.to_datetime(column, **kwargs)
        except (TypeError, ValueError, OverflowError):
            continue
    for value in column:  # name the first value that is not a time
        try:
            pd.to_datetime(pd.Series([value]), format="mixed")
        except (TypeError, ValueError, OverflowError):
            break
    else:  # pragma: no cover - every value parses alone but not together
        value = column.iloc[0]
    raise TypeError(f"{path}: time column {name!r} holds neither numbers nor "
                    f"datetimes (cannot read {value!r} as a time)")


def _csv_bytes(path):
    """Return the CSV's text as bytes when it is compressed, else None.

    Decompressed here so that a truncated archive is reported with the file's
    name.
    """
    suffix = path.suffix.lower()
    if suffix not in _COMPRESSED:
        return None
    import importlib

    module = importlib.import_module(_COMPRESSED[suffix])
    try:
        with module.open(path, "rb") as f:
            return f.read()
    except EOFError:
        raise ValueError(f"{path}: the {_COMPRESSED[suffix]} file is truncated (it "
                         "ends before its end-of-stream marker)") from None
    except (OSError, ValueError) as exc:  # BadGzipFile, zlib, lzma and bz2 errors
        raise ValueError(f"{path}: not a valid {_COMPRESSED[suffix]} file: "
                         f"{exc}") from None


def _tail_lines(path, data):
    """Return the header line, the last non-empty line and the final newline.

    All bytes; the third item says whether the text ends with a newline.
    """
    if data is not None:
        head = data[:65536]
        tail = data[-65536:]
    else:
        with open(path, "rb") as f:
            head = f.read(65536)
            f.seek(0, os.SEEK_END)
            size = f.tell()
            f.seek(max(0, size - 65536))
            tail = f.read()
    header = head.split(b"\n", 1)[0].rstrip(b"\r")
    ends = tail.endswith(b"\n")
    lines = tail.rstrip(b"\r\n").rsplit(b"\n", 1)
    return header, lines[-1].rstrip(b"\r"), ends


def _check_complete(path, data, kwargs):
    """Detect a CSV cut inside its last row (no final newline)."""
    sep = kwargs.get("sep", kwargs.get("delimiter", ","))
    header, last, ends = _tail_lines(path, data)
    if ends or not last or last == header:
        return
    if isinstance(sep, str) and len(sep) == 1 and b'"' not in header + last \
            and "header" not in kwargs and "names" not in kwargs:
        n_header = header.count(sep.encode()) + 1
        n_last = last.count(sep.encode()) + 1
        if n_last < n_header:
            raise ValueError(f"{path}: the file is truncated: its last row has "
                             f"{n_last} of the header's {n_header} fields and no "
                             "final newline")
        if last.rstrip().endswith((b".", b"e", b"E", b"-", b"+")):
            raise ValueError(f"{path}: the file is truncated: its last value "
                             f"{last.split(sep.encode())[-1].decode(errors='replace')!r}"
                             " is cut short and there is no final newline")
    warnings.warn(f"{path} does not end with a newline: if the file was cut short, "
                  "the last value of its last row may be incomplete (the row is "
                  "kept)", UserWarning, stacklevel=3)


def read_csv(path, *, time_column: str | None = "time",
             channels: Sequence[str] | None = None,
             sampling_rate: float | None = None, time_unit: str = "s",
             **kwargs) -> pd.DataFrame:
    r"""Read one episode from a CSV file.

    Parameters
    ----------
    path : str or path-like
        The CSV file; ``.gz``, ``.bz2`` and ``.xz`` files are decompressed.
    time_column : str or None, default="time"
        Column with the time (numbers in ``time_unit``, or datetimes, made
        relative to the first sample). None: the file has no time column and
        the time is ``row / sampling_rate``.
    channels : sequence of str, optional
        Columns to keep, in this order; all other columns by default.
    sampling_rate : float, optional
        Sampling rate (Hz) when ``time_column`` is None.
    time_unit : {"s", "ms", "us", "ns"}, default="s"
        Unit of a numeric time column.
    **kwargs
        Passed to :func:`pandas.read_csv`.

    Returns
    -------
    episode : DataFrame
        Float time index named ``time`` (seconds), one float column per channel.

    Raises
    ------
    FileNotFoundError
        When the file does not exist.
    IsADirectoryError
        When ``path`` is a folder (:func:`read_episodes` reads folders).
    ValueError, TypeError
        Naming the file and the problem (missing time column, non-numeric
        channel, non-increasing time, NaN values, a truncated file, ...).

    Warns
    -----
    UserWarning
        When the file does not end with a newline: its last value may have
        been cut short (a last row with missing fields or a value such as
        ``3.`` is an error).

    Examples
    --------
    >>> import tempfile, os
    >>> path = os.path.join(tempfile.mkdtemp(), "episode.csv")
    >>> with open(path, "w") as f:
    ...     _ = f.write("time,fx,fz\n0.0,1.0,2.0\n0.04,1.5,2.5\n")
    >>> read_csv(path)
           fx   fz
    time
    0.00  1.0  2.0
    0.04  1.5  2.5
    """
    path = _check_file(path)
    _check_unit(time_unit)
    data = None
    if "compression" not in kwargs:
        data = _csv_bytes(path)
        if data is not None or path.suffix.lower() not in (".zip", ".zst", ".tar"):
            _check_complete(path, data, kwargs)
    try:
        frame = pd.read_csv(path if data is None else io.BytesIO(data), **kwargs)
    except (pd.errors.ParserError, UnicodeDecodeError, pd.errors.EmptyDataError) \
            as exc:
        raise ValueError(f"{path}: cannot be read as CSV: {exc}") from None
    if time_column is not None and time_column in frame.columns and not \
            pd.api.types.is_numeric_dtype(frame[time_column]):
        frame[time_column] = _to_datetime(frame[time_column], path, time_column)
    frame = _set_time(frame, path, time_column, sampling_rate, time_unit)
    return _episode(frame, path, channels)


def read_parquet(path, *, time_column: str | None = "time",
                 channels: Sequence[str] | None = None,
                 sampling_rate: float | None = None, time_unit: str = "s",
                 **kwargs) -> pd.DataFrame:
    """Read one episode from a Parquet file.

    Parameters
    ----------
    path : str or path-like
        The Parquet file (needs ``pyarrow`` or ``fastparquet``).
    time_column : str or None, default="time"
        Column, or index name, with the time (numbers in ``time_unit``,
        timedeltas or datetimes). None: the time is ``row / sampling_rate``.
    channels : sequence of str, optional
        Columns to keep, in this order.
    sampling_rate : float, optional
        Sampling rate (Hz) when ``time_column`` is None.
    time_unit : {"s", "ms", "us", "ns"}, default="s"
        Unit of a numeric time column.
    **kwargs
        Passed to :func:`pandas.read_parquet`.

    Returns
    -------
    episode : DataFrame

    Raises
    ------
    FileNotFoundError, IsADirectoryError, ValueError, TypeError
        As :func:`read_csv`.

    Examples
    --------
    >>> import tempfile, os
    >>> import pandas as pd
    >>> path = os.path.join(tempfile.mkdtemp(), "episode.parquet")
    >>> pd.DataFrame({"time": [0.0, 0.04], "fz": [2.0, 2.5]}).to_parquet(path)
    >>> read_parquet(path)["fz"].tolist()
    [2.0, 2.5]
    """
    path = _check_file(path)
    _check_unit(time_unit)
    try:
        frame = pd.read_parquet(path, **kwargs)
    except ImportError:
        raise
    except Exception as exc:  # pyarrow raises its own error types
        raise ValueError(f"{path}: cannot be read as Parquet: {exc}") from None
    frame = _set_time(frame, path, time_column, sampling_rate, time_unit)
    return _episode(frame, path, channels)


# ------------------------------------------------------------------- ROS bags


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


# ------------------------------------------------------- folders and labels

#: Suffixes of the episode files :func:`read_episode` and :func:`read_episodes`
#: read (CSV files may be compressed).
EPISODE_SUFFIXES = (".csv", ".csv.gz", ".csv.bz2", ".csv.xz", ".parquet", ".pq",
                    ".bag", ".db3", ".mcap")


def _suffix(path: Path) -> str | None:
    name = path.name.lower()
    for suffix in sorted(EPISODE_SUFFIXES, key=len, reverse=True):
        if name.endswith(suffix):
            return suffix
    if path.is_dir() and (path / "metadata.yaml").exists():
        return "/"
    return None


def episode_name(path) -> str:
    """The episode name of a file: its name without the episode suffix.

    Labels files (:func:`read_labels`) and detections
    (:func:`write_detections`) refer to episodes by this name.

    Parameters
    ----------
    path : str or path-like

    Returns
    -------
    name : str

    Examples
    --------
    >>> episode_name("runs/ep_07.csv.gz"), episode_name("run_03.bag")
    ('ep_07', 'run_03')
    """
    path = Path(os.fspath(path))
    suffix = _suffix(path)
    name = path.name.rstrip("/")
    if suffix and suffix != "/":
        return name[: -len(suffix)]
    return name


def read_episode(path, *, time_column: str | None = "time", time_unit: str = "s",
                 sampling_rate: float | None = None,
                 channels: Sequence[str] | None = None, topic: str | None = None,
                 time_source: str = "header") -> pd.DataFrame:
    """Read one episode file of any supported kind, chosen by its suffix.

    Parameters
    ----------
    path : str or path-like
        ``.csv`` (also ``.csv.gz``, ``.csv.bz2``, ``.csv.xz``), ``.parquet``
        or ``.pq``, or a ROS bag (``.bag``, ``.db3``, ``.mcap`` or a ROS2 bag
        folder with its ``metadata.yaml``).
    time_column, time_unit, sampling_rate, channels
        For CSV and Parquet files, see :func:`read_csv`.
    topic, time_source
        For ROS bags, see :func:`read_rosbag`.

    Returns
    -------
    episode : DataFrame

    Raises
    ------
    FileNotFoundError, ValueError, TypeError
        Naming the file, also for an unsupported suffix.
    """
    path = Path(os.fspath(path))
    if not path.exists():
        raise FileNotFoundError(f"no such file: {path}")
    suffix = _suffix(path)
    if suffix in (".parquet", ".pq"):
        return read_parquet(path, time_column=time_column, time_unit=time_unit,
                            sampling_rate=sampling_rate, channels=channels)
    if suffix is not None and suffix.startswith(".csv"):
        return read_csv(path, time_column=time_column, time_unit=time_unit,
                        sampling_rate=sampling_rate, channels=channels)
    if suffix in (".bag", ".db3", ".mcap", "/"):
        frame = read_rosbag(path, topic, time_source=time_source)
        return _episode(frame, path, channels) if channels is not None else frame
    if path.is_dir():
        raise IsADirectoryError(f"{path} is a directory without a ROS2 bag's "
                                "metadata.yaml; read_episodes(folder) reads every "
                                "episode file of a folder")
    raise ValueError(f"{path}: unsupported episode file; use "
                     f"{', '.join(EPISODE_SUFFIXES)} or a ROS2 bag folder")


def _natural_key(path: Path):
    import re

    return [int(p) if p.isdigit() else p for p in re.split(r"(\d+)", path.name)]


def find_episodes(folder) -> list[Path]:
    """The episode files of a folder (not its subfolders), in natural order.

    Parameters
    ----------
    folder : str or path-like

    Returns
    -------
    paths : list of Path
        Files with a suffix of :data:`EPISODE_SUFFIXES` and ROS2 bag folders,
        sorted so that ``ep2`` comes before ``ep10``. CSV files whose header has
        the columns ``episode`` and ``label`` (labels and detections files) are
        left out.
    """
    folder = Path(os.fspath(folder))
    if not folder.is_dir():
        raise NotADirectoryError(f"{folder} is not a folder")
    found = [p for p in folder.iterdir()
             if not p.name.startswith(".") and _suffix(p) is not None
             and not _is_labels_file(p)]
    return sorted(found, key=_natural_key)


def _is_labels_file(path: Path) -> bool:
    """True for a plain CSV whose header has the columns episode and label."""
    if _suffix(path) != ".csv":
        return False
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            header = f.readline()
    except OSError:
        return False
    columns = {c.strip().strip('"') for c in header.strip().split(",")}
    return {"episode", "label"} <= columns


def _check_names(paths) -> list[str]:
    names = [episode_name(p) for p in paths]
    seen: dict = {}
    for name, path in zip(names, paths):
        if name in seen:
            raise ValueError(f"two files give the episode name {name!r}: "
                             f"{seen[name]} and {path}; rename one (labels and "
                             "detections refer to episodes by file name)")
        seen[name] = path
    return names


def read_labels(path, episodes: Sequence[str]) -> list:
    r"""Read the labels of some episodes from a labels CSV.

    The file has the columns ``episode`` and ``label``, and optionally
    ``time`` (seconds); one row per event. It may list more episodes than
    asked for (those rows are ignored); an episode it does not list has no
    events. A detections file of :func:`write_detections` is a labels file too
    (its ``distance`` column is ignored).

    Parameters
    ----------
    path : str or path-like
        The labels CSV.
    episodes : sequence of str
        Episode names (see :func:`episode_name`), in the order wanted.

    Returns
    -------
    y : list
        One entry per episode: a list of ``(label, time)`` events sorted by
        time when the file has a ``time`` column, else a set of labels.

    Raises
    ------
    FileNotFoundError
        When the file does not exist.
    ValueError
        Naming the file and the row: missing columns, an empty label, a time
        that is not a finite number.

    Warns
    -----
    UserWarning
        When none of ``episodes`` is in the file (a misnamed file?).

    Examples
    --------
    >>> import os, tempfile
    >>> path = os.path.join(tempfile.mkdtemp(), "labels.csv")
    >>> with open(path, "w") as f:
    ...     _ = f.write("episode,label,time\nep1,bump,2.5\nep1,step,1.0\n"
    ...                 "ep9,bump,3.0\n")
    >>> read_labels(path, ["ep0", "ep1"])
    [[], [('step', 1.0), ('bump', 2.5)]]
    """
    if isinstance(episodes, (str, bytes)):
        raise TypeError(f"episodes must be a list of episode names, got the string "
                        f"{episodes!r}; use [{episodes!r}]")
    episodes = [str(e) for e in episodes]
    path = _check_file(path, "labels file")
    table = _read_text_table(path, "a labels CSV")
    missing = {"episode", "label"} - set(table.columns)
    if missing:
        raise ValueError(f"{path}: the labels file needs columns 'episode' and "
                         f"'label' (and optionally 'time'); missing "
                         f"{sorted(missing)}, it has {list(table.columns)}")
    table["episode"] = table["episode"].str.strip()
    table["label"] = table["label"].str.strip()
    empty = np.flatnonzero((table["label"] == "").to_numpy())
    if empty.size:
        row = int(empty[0])
        raise ValueError(f"{path}: row {row + 2} (episode "
                         f"{table['episode'].iloc[row]!r}) has an empty label; "
                         "labels must be non-empty strings (leave an episode "
                         "without events out of the file)")
    timed = "time" in table.columns
    if timed:
        times = pd.to_numeric(table["time"].str.strip(), errors="coerce")
        bad = np.flatnonzero(~np.isfinite(times.to_numpy(dtype=float,
                                                          na_value=np.nan)))
        if bad.size:
            row = int(bad[0])
            raise ValueError(f"{path}: row {row + 2} has a time that is not a "
                             f"finite number: {table['time'].iloc[row]!r}")
        table = table.assign(time=times.astype(float))
    known = set(table["episode"])
    if episodes and table.shape[0] and not known & set(episodes):
        listed = sorted(known)
        warnings.warn(
            f"{path}: none of the {len(episodes)} episodes "
            f"({', '.join(episodes[:3])}{', ...' if len(episodes) > 3 else ''}) is "
            f"in the labels file, which lists {', '.join(listed[:3])}"
            f"{', ...' if len(listed) > 3 else ''}: all are taken as episodes "
            "without events (episodes are named by their file name without "
            "suffix)", UserWarning, stacklevel=2)
    groups = {name: rows for name, rows in table.groupby("episode", sort=False)}
    y = []
    for name in episodes:
        rows = groups.get(name)
        if rows is None:
            y.append([] if timed else set())
        elif timed:
            y.append(sorted(zip(rows["label"], rows["time"].astype(float)),
                            key=lambda e: (e[1], e[0])))
        else:
            y.append(set(rows["label"]))
    return y


def read_event_times(path) -> pd.DataFrame:
    r"""Read a filled-in table of event times (the ``--suggest-times`` CSV).

    The file has the columns ``episode``, ``label`` and ``time`` (seconds),
    one row per event, as written by ``skshapelet fit --suggest-times`` (its
    other columns, ``suggested_time`` and ``why``, are ignored). A blank time
    stays NaN here; :func:`with_event_times` refuses it.

    Parameters
    ----------
    path : str or path-like

    Returns
    -------
    table : DataFrame
        Columns ``episode`` (str), ``label`` (str) and ``time`` (float).

    Raises
    ------
    ValueError
        Naming the file and the row: missing columns, an empty label, a time
        that is not a number.

    Examples
    --------
    >>> import os, tempfile
    >>> path = os.path.join(tempfile.mkdtemp(), "times.csv")
    >>> with open(path, "w") as f:
    ...     _ = f.write("episode,label,time,why\nep1,bump,2.5,typical match\n")
    >>> read_event_times(path).to_dict("records")
    [{'episode': 'ep1', 'label': 'bump', 'time': 2.5}]
    """
    path = _check_file(path, "event times file")
    table = _read_text_table(path, "an event times CSV")
    missing = {"episode", "label", "time"} - set(table.columns)
    if missing:
        raise ValueError(f"{path}: the event times file needs columns 'episode', "
                         f"'label' and 'time'; missing {sorted(missing)}, it has "
                         f"{list(table.columns)}")
    out = pd.DataFrame({"episode": table["episode"].str.strip(),
                        "label": table["label"].str.strip()})
    empty = np.flatnonzero((out["label"] == "").to_numpy())
    if empty.size:
        row = int(empty[0])
        raise ValueError(f"{path}: row {row + 2} (episode "
                         f"{out['episode'].iloc[row]!r}) has an empty label")
    text = table["time"].str.strip()
    times = pd.to_numeric(text, errors="coerce").astype(float)
    bad = np.flatnonzero(((text != "") & times.isna()).to_numpy()
                         | np.isinf(times.to_numpy()))
    if bad.size:
        row = int(bad[0])
        raise ValueError(f"{path}: row {row + 2} has a time that is not a "
                         f"finite number: {table['time'].iloc[row]!r}")
    out["time"] = times
    return out


def with_event_times(y, table, episodes: Sequence[str] | None = None) -> list:
    """Labels ``y`` with the events of some episodes timed from ``table``.

    The episodes listed in ``table`` get the timed form ``[(label, time),
    ...]``; every other entry of ``y`` stays as it is. Fit the result with
    ``use_event_times=True``. A timed episode's labels are the labels it has
    times for, so every event of a listed episode needs its time, and the
    labels must be the episode's labels in ``y``.

    Parameters
    ----------
    y : sequence of label sets or timed event lists
        One entry per episode.
    table : DataFrame
        Columns ``episode``, ``label`` and ``time`` (e.g. the table of
        :meth:`~skshapelet.WeakShapeletEventDetector.suggest_episodes_to_time`
        with its ``time`` column filled in, or :func:`read_event_times`);
        other columns are ignored.
    episodes : sequence of str, optional
        The names of ``y``'s episodes that ``table["episode"]`` refers to;
        None: ``table["episode"]`` holds positions in ``y``.

    Returns
    -------
    y : list

    Raises
    ------
    ValueError
        Naming the episode: an unknown episode, a missing time, labels that
        differ from the episode's labels in ``y``.

    Examples
    --------
    >>> import pandas as pd
    >>> y = [{"bump"}, {"bump", "step"}, set()]
    >>> table = pd.DataFrame({"episode": [1, 1], "label": ["step", "bump"],
    ...                       "time": [3.0, 1.5]})
    >>> with_event_times(y, table)
    [{'bump'}, [('bump', 1.5), ('step', 3.0)], set()]
    """
    missing = {"episode", "label", "time"} - set(table.columns)
    if missing:
        raise ValueError(f"the event times table needs columns 'episode', 'label' "
                         f"and 'time'; missing {sorted(missing)}")
    out = list(y)
    if episodes is None:
        position = {i: i for i in range(len(out))}
    else:
        position = {str(name): i for i, name in enumerate(episodes)}
    for key, rows in table.groupby("episode", sort=False):
        name = key if episodes is None else str(key)
        try:
            i = position[int(name) if episodes is None else name]
        except (KeyError, ValueError, TypeError):
            raise ValueError(f"event times: episode {key!r} is not one of the "
                             f"{len(out)} episodes") from None
        times = pd.to_numeric(rows["time"], errors="coerce").astype(float)
        blank = rows["label"][~np.isfinite(times.to_numpy())]
        if len(blank):
            raise ValueError(
                f"event times: episode {key!r} has no time for {blank.iloc[0]!r}; "
                "fill in the time of every event of a timed episode, or delete "
                "the row of a detection that is no event")
        events = sorted(zip(rows["label"].astype(str), times.tolist()),
                        key=lambda e: (e[1], e[0]))
        before = {e[0] if isinstance(e, tuple) else e for e in out[i]}
        after = {label for label, _ in events}
        if before != after:
            parts = []
            if before - after:
                parts.append(f"no time for {sorted(before - after)}")
            if after - before:
                parts.append(f"times for {sorted(after - before)}, which its "
                             "labels do not hold")
            raise ValueError(
                f"event times: episode {key!r} has " + " and ".join(parts)
                + "; a timed episode needs a time for every one of its labels "
                "(and only those)")
        out[i] = events
    return out


def read_episodes(source, labels=None, *, time_column: str | None = "time",
                  time_unit: str = "s", sampling_rate: float | None = None,
                  channels: Sequence[str] | None = None, topic: str | None = None,
                  time_source: str = "header", return_X_y: bool = False):
    r"""Read a folder (or list) of episode files and, optionally, their labels.

    Parameters
    ----------
    source : str, path-like or sequence of them
        A folder (its episode files, see :func:`find_episodes`; the labels
        file is left out when it lies there) or a list of files and folders.
    labels : str or path-like, optional
        A labels CSV (see :func:`read_labels`); it may cover more episodes.
    time_column, time_unit, sampling_rate, channels, topic, time_source
        See :func:`read_episode`.
    return_X_y : bool, default=False
        Return ``(X, y)`` instead of the Bunch.

    Returns
    -------
    data : :class:`~sklearn.utils.Bunch`
        ``X`` (list of episode DataFrames), ``y`` (labels per episode, None
        without ``labels``), ``names`` (episode names) and ``paths``.
    (X, y) : tuple
        With ``return_X_y=True``.

    Raises
    ------
    FileNotFoundError, ValueError, TypeError
        Naming the file at fault; a ValueError for a folder without episode
        files and for two files with the same episode name.

    Examples
    --------
    >>> import os, tempfile
    >>> folder = tempfile.mkdtemp()
    >>> for i in range(3):
    ...     with open(os.path.join(folder, f"ep{i}.csv"), "w") as f:
    ...         _ = f.write("time,fz\n0.0,1.0\n0.04,2.0\n")
    >>> with open(os.path.join(folder, "labels.txt"), "w") as f:
    ...     _ = f.write("episode,label\nep1,touch\n")
    >>> data = read_episodes(folder, os.path.join(folder, "labels.txt"))
    >>> data.names, data.y
    (['ep0', 'ep1', 'ep2'], [set(), {'touch'}, set()])
    """
    from sklearn.utils import Bunch

    sources = [source] if isinstance(source, (str, os.PathLike)) else list(source)
    if not sources:
        raise ValueError("source is empty: give a folder or a list of files")
    paths: list[Path] = []
    skip = None if labels is None else Path(os.fspath(labels)).resolve()
    for item in sources:
        item = Path(os.fspath(item))
        if item.is_dir() and _suffix(item) != "/":
            found = [p for p in find_episodes(item) if p.resolve() != skip]
            if not found:
                raise ValueError(f"{item}: the folder holds no episode files "
                                 f"({', '.join(EPISODE_SUFFIXES)})")
            paths.extend(found)
        else:
            paths.append(item)
    names = _check_names(paths)
    X = [read_episode(p, time_column=time_column, time_unit=time_unit,
                      sampling_rate=sampling_rate, channels=channels, topic=topic,
                      time_source=time_source) for p in paths]
    y = None if labels is None else read_labels(labels, names)
    if return_X_y:
        return X, y
    return Bunch(X=X, y=y, names=names, paths=paths)


DETECTION_COLUMNS = ("episode", "label", "time", "distance")


def write_detections(events, file=None, *, episodes: Sequence[str] | None = None,
                     format: str = "csv") -> str | None:
    r"""Write detected events as CSV or JSON, one record per event.

    Parameters
    ----------
    events : sequence of list of tuple
        Per episode, ``(label, time[, distance, ...])`` events, e.g. the output
        of ``predict_events``.
    file : str, path-like or text file, optional
        Where to write; None returns the text.
    episodes : sequence of str, optional
        Episode names; ``"0", "1", ...`` by default.
    format : {"csv", "json"}, default="csv"
        ``"csv"``: the header ``episode,label,time,distance`` and one row per
        event (a labels file for :func:`read_labels`); ``"json"``: a list of
        objects with these keys. A missing distance is empty (CSV) or null
        (JSON). Times are rounded to the nanosecond (:func:`clean_time`),
        distances keep every digit.

    Returns
    -------
    text : str or None
        The text when ``file`` is None.

    Examples
    --------
    >>> print(write_detections([[("bump", 1.64, 0.0427)], []],
    ...                        episodes=["ep1", "ep2"]), end="")
    episode,label,time,distance
    ep1,bump,1.64,0.0427
    >>> write_detections([[("bump", 1.64, 0.0427)]], format="json")
    '[{"episode": "0", "label": "bump", "time": 1.64, "distance": 0.0427}]\n'
    """
    import csv
    import json

    if format not in ("csv", "json"):
        raise ValueError(f"format must be 'csv' or 'json', got {format!r}")
    events = list(events)
    names = [str(i) for i in range(len(events))] if episodes is None else \
        [str(e) for e in episodes]
    if len(names) != len(events):
        raise ValueError(f"events has {len(events)} episodes but episodes names "
                         f"{len(names)}")
    records = []
    for name, found in zip(names, events):
        for event in found:
            label, t = str(event[0]), clean_time(event[1])
            distance = float(event[2]) if len(event) > 2 else None
            if distance is not None and not np.isfinite(distance):
                distance = None
            records.append((name, label, t, distance))
    buffer = io.StringIO()
    if format == "csv":
        writer = csv.writer(buffer, lineterminator="\n")
        writer.writerow(DETECTION_COLUMNS)
        for name, label, t, distance in records:
            writer.writerow([name, label, repr(t),
                             "" if distance is None else repr(distance)])
    else:
        json.dump([dict(zip(DETECTION_COLUMNS, r)) for r in records], buffer)
        buffer.write("\n")
    text = buffer.getvalue()
    if file is None:
        return text
    if isinstance(file, (str, os.PathLike)):
        with open(file, "w", encoding="utf-8", newline="") as f:
            f.write(text)
    else:
        file.write(text)
    return None


# --------------------------------------------------------- aeon and sktime


def _check_channel_names(channels, n_channels, where):
    if channels is None:
        return list(default_channel_names(n_channels))
    if isinstance(channels, (str, bytes)):
        raise TypeError(f"channels must be a list of names, got the string "
                        f"{channels!r}")
    channels = [str(c) for c in channels]
    if len(channels) != n_channels:
        raise ValueError(f"channels names {len(channels)} channels but {where} "
                         f"has {n_channels}")
    if len(set(channels)) != len(channels):
        raise ValueError(f"channels has duplicated names: {channels}")
    return channels


_AEON_LAYOUT = ("a 3-D array (n_episodes, n_channels, n_timepoints) or a list of "
                "2-D arrays (n_channels, n_timepoints)")


def _aeon_arrays(X) -> list[np.ndarray]:
    """The (n_channels, n_timepoints) arrays of an aeon collection."""
    if isinstance(X, pd.DataFrame):
        raise TypeError(f"from_aeon expects {_AEON_LAYOUT}, got a DataFrame; use "
                        "from_sktime for sktime's MultiIndex (instance, time) frames")
    if isinstance(X, np.ndarray):
        if X.ndim == 3:
            return list(X)
        if X.ndim == 2:
            raise ValueError(
                f"from_aeon expects {_AEON_LAYOUT}, got a 2-D array of shape "
                f"{X.shape}; for aeon's univariate layout (n_episodes, "
                "n_timepoints) pass X[:, np.newaxis, :]")
        raise ValueError(f"from_aeon expects {_AEON_LAYOUT}, got a {X.ndim}-D array "
                         f"of shape {X.shape}")
    if isinstance(X, (str, bytes)) or not hasattr(X, "__iter__"):
        raise TypeError(f"from_aeon expects {_AEON_LAYOUT}, got "
                        f"{type(X).__name__}")
    arrays = []
    for i, item in enumerate(X):
        if isinstance(item, pd.DataFrame):
            raise TypeError(f"from_aeon expects {_AEON_LAYOUT}, but item {i} is a "
                            "DataFrame: a list of DataFrames already is a "
                            "skshapelet collection")
        arr = np.asarray(item)
        if arr.ndim != 2:
            raise ValueError(f"from_aeon expects {_AEON_LAYOUT}, but item {i} has "
                             f"shape {arr.shape}")
        arrays.append(arr)
    if not arrays:
        raise ValueError("from_aeon got an empty collection")
    return arrays


def from_aeon(X, *, sampling_rate: float, channels: Sequence[str] | None = None,
              ) -> list[pd.DataFrame]:
    """Convert an aeon (or sktime ``numpy3D``) collection to episode DataFrames.

    aeon stores a collection as ``(n_episodes, n_channels, n_timepoints)``
    (channels first, no time stamps); skshapelet's episodes are
    ``(n_samples, n_channels)`` with a time index.

    Parameters
    ----------
    X : ndarray of shape (n_episodes, n_channels, n_timepoints) or list of \
ndarray of shape (n_channels, n_timepoints_i)
        Equal-length (3-D array) or unequal-length (list) collection.
    sampling_rate : float
        Sampling rate in Hz: sample ``k`` is at ``k / sampling_rate`` seconds.
    channels : sequence of str, optional
        Channel names; ``fx fy fz tx ty tz`` for six channels, else
        ``ch0, ch1, ...``.

    Returns
    -------
    X : list of DataFrame
        One episode per item, time index ``time`` in seconds.

    Raises
    ------
    TypeError, ValueError
        Naming the layout expected and the one given.

    Warns
    -----
    UserWarning
        When the arrays have more channels than time points: probably the
        skshapelet layout ``(n_episodes, n_samples, n_channels)``.

    See Also
    --------
    to_aeon : The inverse.

    Examples
    --------
    >>> import numpy as np
    >>> X = np.zeros((4, 6, 50))              # 4 episodes, 6 channels, 50 steps
    >>> episodes = from_aeon(X, sampling_rate=25.0)
    >>> len(episodes), episodes[0].shape, list(episodes[0].columns)[:3]
    (4, (50, 6), ['fx', 'fy', 'fz'])
    >>> to_aeon(episodes).shape
    (4, 6, 50)
    """
    rate = _check_rate(sampling_rate)
    arrays = _aeon_arrays(X)
    n_channels = {a.shape[0] for a in arrays}
    if len(n_channels) > 1:
        raise ValueError(f"from_aeon: the items have different numbers of channels "
                         f"{sorted(n_channels)} (first axis of each "
                         "(n_channels, n_timepoints) item)")
    (c,) = n_channels
    if any(a.shape[0] > a.shape[1] for a in arrays):
        warnings.warn(
            f"from_aeon: X has more channels ({c}) than time points "
            f"({min(a.shape[1] for a in arrays)}); aeon's layout is (n_episodes, "
            "n_channels, n_timepoints), skshapelet's 3-D layout is (n_episodes, "
            "n_samples, n_channels): is X transposed?", UserWarning, stacklevel=2)
    names = _check_channel_names(channels, c, "X")
    out = []
    for i, a in enumerate(arrays):
        if not (np.issubdtype(a.dtype, np.number) or a.dtype == bool) or \
                np.iscomplexobj(a):
            raise TypeError(f"from_aeon: item {i} has dtype {a.dtype}, not real "
                            "numbers")
        out.append(pd.DataFrame(np.asarray(a, dtype=np.float64).T, columns=names,
                                index=pd.Index(np.arange(a.shape[1]) / rate,
                                               name="time")))
    return out


def _irregular(collection) -> bool:
    steps = [np.diff(t) for t in collection.times if t.size > 2]
    if not steps:
        return False
    medians = np.array([np.median(s) for s in steps])
    spread = max(float(np.max(np.abs(s - m)) / m) for s, m in zip(steps, medians))
    return spread > 0.01 or float(np.ptp(medians) / np.median(medians)) > 0.01


def to_aeon(X):
    """Convert episodes to an aeon collection (channels first, no time).

    Parameters
    ----------
    X : list of DataFrame, list of ndarray or ndarray of shape (n_episodes, \
n_samples, n_channels)
        A skshapelet collection.

    Returns
    -------
    X_aeon : ndarray of shape (n_episodes, n_channels, n_timepoints) or list \
of ndarray of shape (n_channels, n_timepoints_i)
        A 3-D array when all episodes have the same length, else a list.

    Warns
    -----
    UserWarning
        When the episodes are not sampled regularly at one rate: aeon
        collections carry no time stamps.

    See Also
    --------
    from_aeon : The inverse.

    Examples
    --------
    >>> import numpy as np
    >>> [a.shape for a in to_aeon([np.zeros((30, 2)), np.zeros((40, 2))])]
    [(2, 30), (2, 40)]
    """
    collection = check_collection(X)
    if _irregular(collection):
        warnings.warn("to_aeon: the episodes are not sampled regularly at one rate; "
                      "aeon collections have no time stamps, so the times are lost "
                      "(resample first, e.g. with Downsampler)", UserWarning,
                      stacklevel=2)
    arrays = [np.ascontiguousarray(v.T) for v in collection.values]
    if len({a.shape[1] for a in arrays}) == 1:
        return np.stack(arrays)
    return arrays


_SKTIME_LAYOUT = ("sktime's pd-multiindex DataFrame (rows indexed by (instance, "
                  "time), one column per channel)")


def _sktime_times(index: pd.Index, sampling_rate, instance):
    if isinstance(index, pd.DatetimeIndex):
        return index
    if isinstance(index, pd.TimedeltaIndex):
        return pd.Index(index.total_seconds().to_numpy(), name="time")
    if pd.api.types.is_integer_dtype(index.dtype):
        if sampling_rate is None:
            raise ValueError(f"from_sktime: instance {instance!r} has integer time "
                             "points (sample numbers); give sampling_rate (Hz)")
        return pd.Index(index.to_numpy(dtype=np.float64) / _check_rate(sampling_rate),
                        name="time")
    if pd.api.types.is_float_dtype(index.dtype):
        if sampling_rate is not None:
            raise ValueError("from_sktime: the time points are floats (seconds); "
                             "sampling_rate applies to integer time points only")
        return pd.Index(index.to_numpy(dtype=np.float64), name="time")
    raise TypeError(f"from_sktime: instance {instance!r} has time points of dtype "
                    f"{index.dtype}; use numbers, timedeltas or datetimes")


def from_sktime(X, *, sampling_rate: float | None = None,
                channels: Sequence[str] | None = None) -> list[pd.DataFrame]:
    """Convert an sktime collection to episode DataFrames.

    Parameters
    ----------
    X : DataFrame or ndarray
        sktime's ``pd-multiindex`` frame: a two-level row MultiIndex
        ``(instance, time)`` and one column per channel; its ``nested_univ``
        frame (one row per instance, a Series per cell); or a ``numpy3D``
        array ``(n_episodes, n_channels, n_timepoints)`` (as
        :func:`from_aeon`).
    sampling_rate : float, optional
        Hz, for integer time points (sample numbers) and numpy input; float
        time points are seconds, datetimes and timedeltas are converted.
    channels : sequence of str, optional
        New channel names (default: the frame's columns).

    Returns
    -------
    X : list of DataFrame
        One episode per instance, in the order of the instances.

    Raises
    ------
    TypeError, ValueError
        Naming the layout expected and the one given.

    See Also
    --------
    to_sktime : The inverse.

    Examples
    --------
    >>> import numpy as np, pandas as pd
    >>> index = pd.MultiIndex.from_product([[0, 1], range(3)],
    ...                                    names=["instance", "time"])
    >>> df = pd.DataFrame({"fz": np.arange(6.0)}, index=index)
    >>> [ep.index.tolist() for ep in from_sktime(df, sampling_rate=2.0)]
    [[0.0, 0.5, 1.0], [0.0, 0.5, 1.0]]
    """
    if isinstance(X, np.ndarray):
        if sampling_rate is None:
            raise ValueError("from_sktime: a numpy3D array has no time points; "
                             "give sampling_rate (Hz)")
        return from_aeon(X, sampling_rate=sampling_rate, channels=channels)
    if not isinstance(X, pd.DataFrame):
        raise TypeError(f"from_sktime expects {_SKTIME_LAYOUT}, got "
                        f"{type(X).__name__}")
    if len(X) == 0:
        raise ValueError("from_sktime got an empty DataFrame")
    if not isinstance(X.index, pd.MultiIndex):
        cells = X.iloc[0]
        if all(isinstance(v, pd.Series) for v in cells):  # nested_univ
            out = []
            for instance, row in X.iterrows():
                frame = pd.concat([row[c].rename(c) for c in X.columns], axis=1)
                frame.index = _sktime_times(frame.index, sampling_rate, instance)
                out.append(frame)
        else:
            raise ValueError(
                f"from_sktime expects {_SKTIME_LAYOUT}, got a DataFrame with a "
                f"single-level {type(X.index).__name__}; a single episode needs "
                "no conversion (set its time in seconds as the index)")
    else:
        if X.index.nlevels != 2:
            raise ValueError(
                f"from_sktime expects {_SKTIME_LAYOUT}, got a row MultiIndex with "
                f"{X.index.nlevels} levels {list(X.index.names)}; flatten the "
                "outer levels into one instance level first")
        out = []
        instances = X.index.get_level_values(0)
        for instance in pd.unique(instances):
            part = X[instances == instance].droplevel(0)
            part.index = _sktime_times(part.index, sampling_rate, instance)
            out.append(part)
    names = _check_channel_names(channels, X.shape[1], "X") if channels is not \
        None else None
    result = []
    for frame in out:
        frame = frame.copy()
        frame.index.name = "time"
        if names is not None:
            frame.columns = names
        else:
            frame.columns = [str(c) for c in frame.columns]
        result.append(frame)
    return result


def to_sktime(X) -> pd.DataFrame:
    """Convert episodes to sktime's ``pd-multiindex`` DataFrame.

    Parameters
    ----------
    X : list of DataFrame, list of ndarray or ndarray of shape (n_episodes, \
n_samples, n_channels)
        A skshapelet collection.

    Returns
    -------
    X_sktime : DataFrame
        Row MultiIndex ``(episode, time)`` (episode number, time in seconds),
        one column per channel.

    See Also
    --------
    from_sktime : The inverse.

    Examples
    --------
    >>> import numpy as np
    >>> df = to_sktime(np.zeros((2, 3, 1)))
    >>> df.index.names, df.shape
    (FrozenList(['episode', 'time']), (6, 1))
    >>> [ep.shape for ep in from_sktime(df)]
    [(3, 1), (3, 1)]
    """
    collection = check_collection(X)
    index = pd.MultiIndex.from_arrays(
        [np.repeat(np.arange(len(collection)), collection.lengths),
         np.concatenate(collection.times)], names=["episode", "time"])
    return pd.DataFrame(np.concatenate(collection.values), index=index,
                        columns=list(collection.channels))


# ------------------------------------------------------------ event times

#: Decimals of the seconds that :func:`clean_time` keeps: one nanosecond, the
#: resolution of pandas' time stamps and of ROS time. A time computed on a
#: resampled grid (``t0 + k / rate``) differs from its decimal value by float
#: rounding far below that (``7.040000000000003``); times read from files,
#: datetimes or bags carry no finer information.
TIME_DECIMALS = 9


def clean_time(t) -> float:
    """A time in seconds rounded to the nanosecond, without float noise.

    Parameters
    ----------
    t : float

    Returns
    -------
    t : float

    Examples
    --------
    >>> 0.04 * 176, clean_time(0.04 * 176)
    (7.04, 7.04)
    >>> 7.0 + 0.04, clean_time(7.0 + 0.04)
    (7.04, 7.04)
    >>> 1.76 * 4, clean_time(1.76 * 4)
    (7.04, 7.04)
    >>> 0.1 + 0.2, clean_time(0.1 + 0.2)
    (0.30000000000000004, 0.3)
    """
    t = float(t)
    return round(t, TIME_DECIMALS) if np.isfinite(t) else t


# ------------------------------------------------------ cutting recordings

_WINDOW_ALIASES = {"recording": ("recording", "trial", "file"),
                   "episode": ("episode", "crop", "name")}


def _window_table(windows, recording_column, episode_column, windowed=True):
    if isinstance(windows, pd.DataFrame):
        table, where = windows.copy(), "windows"
    else:
        path = _check_file(windows, "windows file")
        where = str(path)
        table = _read_text_table(path, "a windows CSV")
    table.columns = [str(c).strip() for c in table.columns]

    def column(given, role, required):
        if given is not None:
            if given not in table.columns:
                raise ValueError(f"{where}: no column {given!r} (it has "
                                 f"{list(table.columns)})")
            return given
        for name in _WINDOW_ALIASES[role]:
            if name in table.columns:
                return name
        if required:
            raise ValueError(
                f"{where}: the windows file needs a column naming the recording "
                f"({' or '.join(map(repr, _WINDOW_ALIASES[role]))}, or say which "
                f"with recording_column / --recording-column), 'start' and 'end' "
                f"(s); it has {list(table.columns)}")
        return None

    rec = column(recording_column, "recording", True)
    ep = column(episode_column, "episode", False)
    missing = [c for c in ("start", "end") if c not in table.columns]
    if missing:
        raise ValueError(f"{where}: the windows file needs the columns 'start' and "
                         f"'end' (seconds on the recording's time axis); missing "
                         f"{missing}, it has {list(table.columns)}")
    for name in ("start", "end"):
        values = pd.to_numeric(table[name].astype(str).str.strip(),
                               errors="coerce")
        bad = np.flatnonzero(~np.isfinite(values.to_numpy(dtype=float,
                                                          na_value=np.nan)))
        if bad.size:
            raise ValueError(f"{where}: row {int(bad[0]) + 2}: {name} is not a "
                             f"finite number: {table[name].iloc[int(bad[0])]!r}")
        table[name] = values.astype(float)
    short = np.flatnonzero((table["end"] <= table["start"]).to_numpy()
                           & windowed)
    if short.size:
        row = int(short[0])
        raise ValueError(f"{where}: row {row + 2}: end {table['end'].iloc[row]:g} "
                         f"is not after start {table['start'].iloc[row]:g}")
    table[rec] = table[rec].astype(str).str.strip()
    return table, where, rec, ep


def _recording_key(name: str) -> str:
    """A recording named in a windows file, without a file suffix."""
    path = Path(name)
    return episode_name(path) if _suffix(path) not in (None, "/") else name


def cut_episodes(recordings, windows, *, events=None, recording_column=None,
                 episode_column=None, **read_params):
    r"""Cut long recordings into episodes and carry their labels with them.

    Every row of ``windows`` names a recording and a ``start`` and ``end``
    (seconds on the recording's time axis as read); the episode is the samples
    with ``start <= t < end``, its time made relative to its first sample (so
    it starts at 0). Labels come from ``events`` (one row per event of a
    recording: recording, label, time), each event with ``start <= time <
    end`` becoming a timed label of its episode (on the episode's time axis),
    and/or from a ``labels`` column of
    ``windows`` (label names separated by ``;``, a label set).

    Parameters
    ----------
    recordings : str, path-like, sequence of them, or dict of str to DataFrame
        Recording files or folders of them (see :func:`find_episodes`),
        named by file name without suffix; or recordings already read, by
        name.
    windows : str, path-like or DataFrame
        A CSV (or table) with a recording column (``recording``, ``trial``
        or ``file``, or ``recording_column``), ``start`` and ``end``, and
        optionally an episode name column (``episode``, ``crop`` or
        ``name``, or ``episode_column``; default ``<recording>_<k>`` for the
        k-th window of a recording) and ``labels``.
    events : str, path-like or DataFrame, optional
        A CSV (or table) of events on the recordings' time axes, with a
        recording column (as in ``windows``), ``label`` and ``time``.
    recording_column, episode_column : str, optional
        The column names, when not one of the usual ones.
    **read_params
        Passed to :func:`read_episode` (``time_column``, ``time_unit``,
        ``sampling_rate``, ``topic``, ``time_source``).

    Returns
    -------
    data : :class:`~sklearn.utils.Bunch`
        ``X`` (episode DataFrames), ``y`` (per episode a list of ``(label,
        time)`` with times from the window start when ``events`` is given,
        else a set of labels; None without any labels), ``names`` and
        ``windows`` (the table, one row per episode).

    Raises
    ------
    ValueError
        Naming the file and the row: a recording no file holds, a window
        outside its recording or with fewer than two samples, missing columns.

    Examples
    --------
    >>> import numpy as np, pandas as pd
    >>> rec = pd.DataFrame({"fz": np.arange(10.0)},
    ...                    index=pd.Index(np.arange(10) * 0.5, name="time"))
    >>> windows = pd.DataFrame({"recording": ["run1", "run1"],
    ...                         "start": [0.5, 2.0], "end": [2.0, 4.0]})
    >>> events = pd.DataFrame({"recording": ["run1"], "label": ["touch"],
    ...                        "time": [3.0]})
    >>> data = cut_episodes({"run1": rec}, windows, events=events)
    >>> data.names, data.y
    (['run1_0', 'run1_1'], [[], [('touch', 1.0)]])
    >>> data.X[1].index.tolist()
    [0.0, 0.5, 1.0, 1.5]
    """
    from sklearn.utils import Bunch

    table, where, rec_col, ep_col = _window_table(windows, recording_column,
                                                  episode_column)
    if isinstance(recordings, dict):
        frames = {str(k): v for k, v in recordings.items()}
        read = frames.__getitem__
        known = list(frames)
    else:
        sources = ([recordings] if isinstance(recordings, (str, os.PathLike))
                   else list(recordings))
        paths = []
        for item in map(Path, map(os.fspath, sources)):
            if item.is_dir() and _suffix(item) != "/":
                found = find_episodes(item)
                if not found:
                    raise ValueError(f"{item}: the folder holds no recording "
                                     f"files ({', '.join(EPISODE_SUFFIXES)})")
                paths.extend(found)
            else:
                paths.append(item)
        by_name = dict(zip(_check_names(paths), paths))
        known = list(by_name)
        cache: dict[str, pd.DataFrame] = {}

        def read(name):
            if name not in cache:
                cache.clear()  # one recording in memory at a time
                cache[name] = read_episode(by_name[name], **read_params)
            return cache[name]
    keys = [_recording_key(r) for r in table[rec_col]]
    unknown = sorted(set(keys) - set(known))
    if unknown:
        raise ValueError(
            f"{where}: the windows name recording(s) {unknown[:5]}"
            f"{' ...' if len(unknown) > 5 else ''} that none of the given "
            f"recordings is (they are {known[:3]}{' ...' if len(known) > 3 else ''}"
            "; recordings are named by file name without suffix)")
    timed = None
    if events is not None:
        ev_table, ev_where, ev_rec, _ = _window_table(
            _events_as_windows(events), recording_column, None, windowed=False)
        timed = {}
        for key, rows in ev_table.groupby(ev_table[ev_rec].map(_recording_key),
                                          sort=False):
            timed[key] = list(zip(rows["label"].astype(str).str.strip(),
                                  rows["start"].astype(float)))
    has_sets = "labels" in table.columns
    names, X, y = [], [], []
    counter: dict[str, int] = {}
    order = sorted(range(len(table)), key=lambda i: keys[i])  # read each once
    cut: dict[int, tuple] = {}
    for i in order:
        key = keys[i]
        start, end = float(table["start"].iloc[i]), float(table["end"].iloc[i])
        frame = read(key)
        t = frame.index.to_numpy(dtype=float)
        if start < t[0] - 1e-9 or start > t[-1] + 1e-9:
            raise ValueError(f"{where}: row {i + 2}: the window {start:g}-{end:g} s "
                             f"lies outside the recording {key} "
                             f"({t[0]:g}-{t[-1]:g} s)")
        inside = (t >= start - 1e-9) & (t < end - 1e-9)
        if inside.sum() < 2:
            raise ValueError(f"{where}: row {i + 2}: the window {start:g}-{end:g} s "
                             f"holds fewer than two samples of {key}")
        episode = frame.iloc[np.flatnonzero(inside)].copy()
        offset = float(t[inside][0])
        episode.index = pd.Index(
            [clean_time(v) for v in episode.index.to_numpy(dtype=float) - offset],
            name="time")
        cut[i] = (episode, start, end, offset)
    for i in range(len(table)):
        key = keys[i]
        k = counter.get(key, 0)
        counter[key] = k + 1
        name = (str(table[ep_col].iloc[i]).strip() if ep_col is not None
                else f"{key}_{k}")
        episode, start, end, offset = cut[i]
        labels = None
        if timed is not None:
            labels = sorted(((lab, clean_time(tt - offset))
                             for lab, tt in timed.get(key, [])
                             if start - 1e-9 <= tt < end - 1e-9),
                            key=lambda e: (e[1], e[0]))
        if has_sets:
            given = {p.strip() for p in str(table["labels"].iloc[i]).split(";")
                     if p.strip()}
            if labels is None:
                labels = given
            else:
                missing = given - {lab for lab, _ in labels}
                if missing:
                    raise ValueError(
                        f"{where}: row {i + 2} lists labels {sorted(missing)} "
                        f"that no event of {key} inside the window has")
        names.append(name)
        X.append(episode)
        y.append(labels)
    duplicates = sorted({n for n in names if names.count(n) > 1})
    if duplicates:
        raise ValueError(f"{where}: episode names {duplicates[:5]} occur more than "
                         "once")
    labelled = timed is not None or has_sets
    return Bunch(X=X, y=y if labelled else None, names=names, recordings=keys,
                 windows=table.reset_index(drop=True))


def _events_as_windows(events):
    """An events table read like a windows table (time as start and end)."""
    if isinstance(events, pd.DataFrame):
        table = events.copy()
    else:
        path = _check_file(events, "events file")
        table = _read_text_table(path, "an events CSV")
    table.columns = [str(c).strip() for c in table.columns]
    missing = [c for c in ("label", "time") if c not in table.columns]
    if missing:
        raise ValueError(f"the events file needs the columns 'label' and 'time' "
                         f"and one naming the recording; missing {missing}, it has "
                         f"{list(table.columns)}")
    return table.assign(start=table["time"], end=table["time"])


def write_episodes(X, folder, names, y=None, *, labels_name="labels.csv",
                   float_format="%.9g") -> list[Path]:
    r"""Write episodes as CSV files ``<folder>/<name>.csv`` and their labels.

    Parameters
    ----------
    X : list of DataFrame
        Episodes (time index in seconds).
    folder : str or path-like
        Created when missing.
    names : sequence of str
        File names without suffix (the episode names).
    y : list, optional
        Per episode a set of labels or a list of ``(label, time)``; written to
        ``<folder>/<labels_name>`` as ``episode,label[,time]``.
    labels_name : str, default="labels.csv"
    float_format : str, default="%.9g"
        Of the samples; times are written rounded by :func:`clean_time`.

    Returns
    -------
    paths : list of Path
        The episode files (and last, the labels file when ``y`` is given).
    """
    import csv

    folder = Path(os.fspath(folder))
    folder.mkdir(parents=True, exist_ok=True)
    if len(names) != len(X):
        raise ValueError(f"{len(X)} episodes but {len(names)} names")
    for name in names:
        if not name or "/" in name or "\\" in name or name in (".", ".."):
            raise ValueError(f"episode name {name!r} cannot be a file name")
    paths = []
    for name, frame in zip(names, X):
        path = folder / f"{name}.csv"
        out = frame.copy()
        out.index = pd.Index([repr(clean_time(t)) for t in out.index], name="time")
        out.to_csv(path, float_format=float_format, lineterminator="\n")
        paths.append(path)
    if y is not None:
        path = folder / labels_name
        timed = any(isinstance(e, list) for e in y)
        with open(path, "w", encoding="utf-8", newline="") as f:
            writer = csv.writer(f, lineterminator="\n")
            writer.writerow(("episode", "label", "time") if timed
                            else ("episode", "label"))
            for name, entry in zip(names, y):
                if isinstance(entry, (set, frozenset)):
                    if timed:
                        raise ValueError(f"episode {name}: label sets and timed "
                                         "labels cannot share one labels file")
                    for label in sorted(entry):
                        writer.writerow((name, label))
                else:
                    for label, t in entry or []:
                        writer.writerow((name, label, repr(clean_time(t))))
        paths.append(path)
    return paths
