"""Episode files: CSV and Parquet readers and their shared checks.

Every reader validates its frame with the estimators' checks
(:func:`skshapelet.core._data.check_collection`) and names the file in its errors.
"""

from __future__ import annotations

import io
import os
import warnings
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pandas as pd

from ..core._data import check_collection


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
