"""One place that turns user input into one clean internal representation.

Every estimator, transformer, metric and loader of skshapelet calls the functions
of this module first and trusts their output afterwards:

- :func:`check_collection` turns a list of DataFrames, a list of 2-D arrays or a
  3-D array into a :class:`Collection` of float64 sample arrays, time arrays in
  seconds and channel names;
- :func:`check_labels` turns weak label sets or timed events into a
  :class:`Labels` object;
- :func:`check_events` validates timed events alone (metrics);
- :meth:`Collection.wrap` gives transformer output the kind of the input.

Error messages name the episode as ``episode <i>`` (0-based position in ``X``).
"""

from __future__ import annotations

import math
import numbers
import operator
import re
import warnings
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from ._config import FT_CHANNELS

__all__ = [
    "Collection",
    "Labels",
    "check_collection",
    "check_labels",
    "check_events",
    "check_label_names",
    "default_channel_names",
    "event_timestamps",
    "timedelta_seconds",
]

#: Largest accepted sample magnitude: sums of squares of windows stay finite.
MAX_ABS_VALUE = 1e150

# Kinds of collection input; output keeps the kind of the input.
FRAMES = "frames"
ARRAYS = "arrays"
ARRAY3D = "array3d"


def default_channel_names(n_channels: int) -> tuple[str, ...]:
    """Channel names given to numpy input: F/T names for six channels.

    Parameters
    ----------
    n_channels : int
        Number of channels of the episodes.

    Returns
    -------
    names : tuple of str
        ``fx fy fz tx ty tz`` for six channels, else ``ch0, ch1, ...``.

    Examples
    --------
    >>> default_channel_names(6)
    ('fx', 'fy', 'fz', 'tx', 'ty', 'tz')
    >>> default_channel_names(2)
    ('ch0', 'ch1')
    """
    if n_channels == len(FT_CHANNELS):
        return FT_CHANNELS
    return tuple(f"ch{i}" for i in range(n_channels))


@dataclass(frozen=True)
class Collection:
    """A validated collection of episodes.

    Attributes
    ----------
    values : tuple of ndarray
        One C-contiguous float64 array ``(n_samples_i, n_channels)`` per episode,
        columns in the order of ``channels``.
    times : tuple of ndarray
        One float64 array ``(n_samples_i,)`` of strictly increasing times in
        seconds per episode.
    channels : tuple of str
        Channel names.
    kind : {"frames", "arrays", "array3d"}
        The kind of the input, used to give output the same kind.
    sampling_rate : float
        The rate used to build times for numpy input (Hz).
    origins : tuple or None
        Per episode, the first timestamp (a ``pandas.Timestamp``) of an episode
        with a ``DatetimeIndex``, whose ``times`` count from it, else None;
        None when no episode has one. :func:`event_timestamps` maps event
        times back to absolute timestamps with it.
    """

    values: tuple
    times: tuple
    channels: tuple
    kind: str
    sampling_rate: float
    origins: tuple | None = None

    def __len__(self) -> int:
        return len(self.values)

    @property
    def n_channels(self) -> int:
        """Number of channels."""
        return len(self.channels)

    @property
    def lengths(self) -> np.ndarray:
        """Number of samples of each episode."""
        return np.array([len(v) for v in self.values], dtype=np.intp)

    def select(self, channels: Sequence[str]) -> Collection:
        """Return the collection restricted to ``channels`` (in that order)."""
        idx = [self.channels.index(c) for c in channels]
        values = tuple(np.ascontiguousarray(v[:, idx]) for v in self.values)
        return Collection(values, self.times, tuple(channels), self.kind,
                          self.sampling_rate, self.origins)

    def subset(self, indices: Sequence[int]) -> Collection:
        """Return the episodes at ``indices``."""
        return Collection(
            tuple(self.values[i] for i in indices),
            tuple(self.times[i] for i in indices),
            self.channels,
            self.kind,
            self.sampling_rate,
            None if self.origins is None else tuple(self.origins[i]
                                                    for i in indices),
        )

    def wrap(self, values, times=None, channels=None, kind=None):
        """Give new per-episode arrays the kind of this collection's input.

        Parameters
        ----------
        values : sequence of ndarray
            One ``(n_samples_i, n_out_channels)`` array per episode.
        times : sequence of ndarray, optional
            New time arrays; the collection's own when None.
        channels : sequence of str, optional
            Output channel names; the collection's own when None.
        kind : str, optional
            Output kind; the collection's own when None.

        Returns
        -------
        X_out : list of DataFrame, list of ndarray or ndarray
            DataFrames (time index named ``time``) for DataFrame input, a 3-D
            array for 3-D input when all lengths agree, else a list of arrays.
        """
        times = self.times if times is None else times
        channels = self.channels if channels is None else tuple(channels)
        kind = self.kind if kind is None else kind
        if kind == FRAMES:
            return [
                pd.DataFrame(v, index=pd.Index(t, name="time"), columns=list(channels))
                for v, t in zip(values, times)
            ]
        if kind == ARRAY3D and len({len(v) for v in values}) == 1:
            return np.stack([np.asarray(v) for v in values])
        return [np.asarray(v) for v in values]


def timedelta_seconds(delta) -> np.ndarray:
    """Float seconds of timedeltas, correctly rounded from whole nanoseconds.

    ``TimedeltaIndex.total_seconds`` adds seconds and fractions separately
    (``2 + 0.28`` gives ``2.2800000000000002``); dividing the nanosecond count
    once gives the float nearest to the exact time, so a 25 Hz
    ``DatetimeIndex`` has the same times as ``np.arange(n) / 25``. NaT becomes
    NaN.

    Parameters
    ----------
    delta : TimedeltaIndex or array-like of timedelta64

    Returns
    -------
    seconds : ndarray of float64

    Examples
    --------
    >>> import pandas as pd
    >>> timedelta_seconds(pd.to_timedelta([0, 2280], unit="ms"))
    array([0.  , 2.28])
    """
    ns = np.asarray(delta, dtype="timedelta64[ns]")
    out = ns.view(np.int64) / 1e9
    out[np.isnat(ns)] = np.nan
    return out


def time_seconds(index: pd.Index, where: str, origin=None) -> np.ndarray:
    """Convert a DataFrame index to float seconds (datetimes from ``origin``).

    ``where`` names the input in messages (``"episode 3"``); ``origin``: the
    datetime counted as t=0 (by default the first one).
    """
    if isinstance(index, pd.DatetimeIndex):
        return timedelta_seconds(index - (index[0] if origin is None else origin))
    if isinstance(index, pd.TimedeltaIndex):
        return timedelta_seconds(index)
    if isinstance(index, pd.MultiIndex) or not pd.api.types.is_numeric_dtype(
        index.dtype
    ):
        raise TypeError(
            f"{where}: the index must hold the time in seconds (numbers, "
            f"timedeltas or datetimes), got dtype {index.dtype}"
        )
    if isinstance(index, pd.RangeIndex):
        raise TypeError(
            f"{where}: the DataFrame has a default RangeIndex, not a time "
            "index; set the time in seconds as index (df.set_index('time')) or "
            "pass numpy arrays with sampling_rate"
        )
    if pd.api.types.is_bool_dtype(index.dtype) or pd.api.types.is_integer_dtype(
            index.dtype):
        raise TypeError(f"{where}: {integer_index_problem(index)}")
    return index.to_numpy(dtype=np.float64)


def integer_index_problem(index) -> str:
    """Why an integer time index is refused, and what to do instead.

    An integer index is ambiguous: sample numbers (what remains of a
    ``RangeIndex`` after rows were dropped), whole seconds, or integer
    nanoseconds (ROS stamps) all look alike, and reading sample numbers as
    seconds scales every event time by the sampling rate. The caller names
    the episode or the stream.

    Parameters
    ----------
    index : pandas.Index
        An index of integer (or boolean) dtype.

    Returns
    -------
    message : str

    Examples
    --------
    >>> import pandas as pd
    >>> integer_index_problem(pd.Index([0, 1, 2, 4]))[:53]
    'the index holds integers (dtype int64) that look like'
    """
    values = pd.Index(index).to_numpy(dtype=np.float64, na_value=np.nan)
    steps = np.diff(values)
    looks = ("that look like sample numbers (steps of 1)"
             if steps.size and np.nanmedian(steps) == 1 else
             "(sample numbers, seconds or nanoseconds?)")
    return (
        f"the index holds integers (dtype {index.dtype}) {looks}, not a time in "
        "seconds; for sample numbers use df.set_axis(df.index / sampling_rate), "
        "for whole seconds df.set_axis(df.index.astype(float)), for "
        "nanoseconds df.set_axis(pd.to_datetime(df.index, unit='ns'))"
    )


def check_times(t: np.ndarray, where: str, previous=None) -> None:
    """Refuse non-finite or not strictly increasing times (after ``previous``)."""
    if not np.all(np.isfinite(t)):
        raise ValueError(f"{where}: the time index has NaN or infinite values")
    if previous is not None:
        t = np.concatenate([[previous], t])
    if t.size > 1:
        steps = np.diff(t)
        bad = np.flatnonzero(steps <= 0)
        if bad.size:
            j = int(bad[0]) + 1
            what = "duplicated" if steps[bad[0]] == 0 else "decreasing"
            raise ValueError(
                f"{where}: the time index must be strictly increasing, but it is "
                f"{what} at sample {j - (previous is not None)} "
                f"(t={float(t[j - 1])!r} then t={float(t[j])!r})"
            )


def _check_finite(values: np.ndarray, where: str, channels) -> None:
    finite = np.isfinite(values)
    if not finite.all():
        row, col = np.argwhere(~finite)[0]
        raise ValueError(
            f"{where} has NaN or infinite values in channel "
            f"{channels[col]!r} (first at sample {row}); drop or interpolate "
            "them before fitting or predicting"
        )


def check_magnitude(values: np.ndarray, where: str, channels) -> None:
    """Refuse values whose squares overflow float64 (distances would be wrong)."""
    with np.errstate(invalid="ignore"):
        big = np.abs(values) > MAX_ABS_VALUE
    big &= np.isfinite(values)
    if big.any():
        row, col = np.argwhere(big)[0]
        raise ValueError(
            f"{where} has values of magnitude above {MAX_ABS_VALUE:g} in channel "
            f"{channels[col]!r} (first at sample {row}: {values[row, col]:g}); "
            "their squares overflow, rescale the channel"
        )


def check_unique_columns(columns, where: str) -> None:
    if len(set(columns)) != len(columns):
        dup = sorted({c for c in columns if columns.count(c) > 1})
        raise ValueError(f"{where} has duplicated channel names {dup}")


def frame_values(df: pd.DataFrame,
                 where: str) -> tuple[np.ndarray, tuple[str, ...]]:
    columns = tuple(str(c) for c in df.columns)
    check_unique_columns(columns, where)
    if len(df) == 0:
        raise ValueError(f"{where} has no samples")
    for c, dtype in zip(columns, df.dtypes):
        if pd.api.types.is_complex_dtype(dtype):
            raise ValueError(
                f"{where}: channel {c!r} is complex (dtype {dtype}); Complex "
                "data not supported, channels must be real numbers"
            )
        if dtype == np.dtype(object):
            bad = next((x for x in df[c] if not (
                x is None or x is pd.NA or isinstance(x, (numbers.Real, np.bool_)))),
                None) if df.columns.is_unique else None
            if bad is None:
                continue  # Python numbers (e.g. after a concat): read as floats
            raise TypeError(
                f"{where}: channel {c!r} is not numeric: it holds {bad!r} "
                f"({type(bad).__name__})"
            )
        if not (pd.api.types.is_numeric_dtype(dtype) or pd.api.types.is_bool_dtype(
            dtype
        )):
            raise TypeError(
                f"{where}: channel {c!r} is not numeric (dtype {dtype})"
            )
    try:
        return df.to_numpy(dtype=np.float64, na_value=np.nan), columns
    except (TypeError, ValueError) as exc:
        raise TypeError(f"{where} cannot be read as numbers: {exc}") from None


def array_values(ep, where: str) -> np.ndarray:
    """Read one numpy-like episode as a float64 array, refusing non-numbers."""
    if isinstance(ep, np.ma.MaskedArray) and ep.dtype.kind in "fiub":
        # masked entries were not measured: NaN, refused (or dropped) like NaN
        return np.ma.filled(ep.astype(np.float64), np.nan)
    try:
        raw = np.asarray(ep)
    except ValueError:  # nested lists of unequal lengths
        raise ValueError(
            f"{where} is ragged: its rows have different numbers of values; "
            "each episode must be a 2-D array (n_samples, n_channels)"
        ) from None
    kind = raw.dtype.kind
    if kind in "fiub":
        return raw.astype(np.float64, copy=False)
    if kind == "c":
        raise ValueError(f"{where} is complex (dtype {raw.dtype}); Complex data "
                         "not supported, samples must be real numbers")
    if kind == "O":
        bad = [x for x in raw.ravel() if not isinstance(x, (numbers.Real,
                                                            np.bool_))][:1]
        if not bad:
            return raw.astype(np.float64)
        bad = bad[0]
        raise TypeError(f"{where} cannot be read as a numeric array: it holds "
                        f"{bad!r} ({type(bad).__name__})")
    raise TypeError(f"{where} cannot be read as a numeric array: its values "
                    f"have dtype {raw.dtype}")


def channel_message(where: str, columns, names, extra_ok=False) -> str:
    """Why ``columns`` are not the channels ``names``."""
    missing = [c for c in names if c not in columns]
    extra = [] if extra_ok else [c for c in columns if c not in names]
    return (f"{where} has channels {list(columns)}, expected {list(names)}"
            + (f" (missing {missing})" if missing else "")
            + (f" (unexpected {extra})" if extra else ""))


#: More "channels" than this, and than samples, is taken for a transposed layout.
LAYOUT_MIN_CHANNELS = 16
_LAYOUT_FIX = (
    "skshapelet expects (n_samples, n_channels) per episode, i.e. 3-D arrays "
    "(n_episodes, n_samples, n_channels); convert with "
    "skshapelet.io.from_aeon(X, sampling_rate=...) or X.transpose(0, 2, 1) "
    "(one episode: x.T)"
)


def _check_layout(shape, channels, what, full_shape) -> None:
    """Refuse the aeon/sktime ``(n_episodes, n_channels, n_timepoints)`` layout.

    ``shape`` is one episode's ``(rows, columns)``. Without known channels,
    far more columns than rows (and more than :data:`LAYOUT_MIN_CHANNELS`)
    means channels and time are swapped; with known channels, rows equal to
    their count and columns that are not do.
    """
    rows, cols = shape
    if channels is None:
        transposed = cols > rows and cols > LAYOUT_MIN_CHANNELS
    else:
        transposed = cols != len(channels) and rows == len(channels) and cols > 1
    if transposed:
        raise ValueError(
            f"{what} has shape {tuple(full_shape)}: {rows} samples of {cols} "
            "channels"
            + ("" if channels is None else f" where {len(channels)} are expected")
            + "; this looks like the aeon/sktime layout (n_episodes, n_channels, "
            f"n_timepoints) with {rows} channels and {cols} time points. "
            + _LAYOUT_FIX
        )


def check_collection(
    X,
    *,
    sampling_rate: float = 25.0,
    channels: Sequence[str] | None = None,
    allow_nan: bool = False,
    reorder: bool = True,
) -> Collection:
    """Validate a collection of episodes and convert it to a :class:`Collection`.

    Parameters
    ----------
    X : list of DataFrame, list of ndarray or ndarray of shape (n_episodes, \
n_samples, n_channels)
        The episodes. A DataFrame's index is its time in seconds (numbers,
        timedeltas or datetimes, strictly increasing); numpy episodes get
        ``index / sampling_rate``.
    sampling_rate : float, default=25.0
        Sampling rate in Hz of numpy input.
    channels : sequence of str, optional
        Expected channel names (e.g. those seen in ``fit``). DataFrame columns
        are matched by name and reordered; numpy input must have this many
        channels and takes these names.
    allow_nan : bool, default=False
        Accept NaN and inf samples (only streams and some transformers do).
    reorder : bool, default=True
        Reorder DataFrame columns to ``channels``; when False the names must
        match in order.

    Returns
    -------
    collection : Collection

    Raises
    ------
    TypeError, ValueError
        With a message that names the episode and the problem.

    Examples
    --------
    >>> import numpy as np
    >>> c = check_collection([np.zeros((4, 6)), np.ones((3, 6))], sampling_rate=2.0)
    >>> len(c), c.channels[:3], c.times[1]
    (2, ('fx', 'fy', 'fz'), array([0. , 0.5, 1. ]))
    """
    if not (isinstance(sampling_rate, numbers.Real) and np.isfinite(sampling_rate)
            and sampling_rate > 0):
        raise ValueError(f"sampling_rate must be a positive number, got "
                         f"{sampling_rate!r}")
    episodes, kind = _episode_list(X, channels)
    if len(episodes) == 0:
        raise ValueError("X is empty: at least one episode is required")

    values, times, origins = [], [], []
    names = None if channels is None else tuple(str(c) for c in channels)
    for i, ep in enumerate(episodes):
        if isinstance(ep, pd.Series):
            ep = ep.to_frame()
        if isinstance(ep, pd.DataFrame):
            ep_kind = FRAMES
            v, t, names = _frame_episode(ep, i, names, reorder)
            origins.append(ep.index[0] if isinstance(ep.index, pd.DatetimeIndex)
                           and len(ep.index) else None)
        else:
            ep_kind = ARRAYS
            v, names = _array_episode(ep, i, names, kind == ARRAY3D)
            t = np.arange(v.shape[0], dtype=np.float64) / float(sampling_rate)
            origins.append(None)
        if kind is None:
            kind = ep_kind
        elif kind != ep_kind and not (kind == ARRAY3D and ep_kind == ARRAYS):
            raise TypeError(
                f"episode {i} is a {'DataFrame' if ep_kind == FRAMES else 'array'}"
                " but earlier episodes are not; do not mix DataFrames and arrays"
            )
        if v.shape[1] == 0:
            raise ValueError(f"episode {i} has no channels")
        if v.shape[0] == 0:
            raise ValueError(f"episode {i} has no samples")
        where = f"episode {i}"
        check_times(t, where)
        if not allow_nan:
            _check_finite(v, where, names)
        check_magnitude(v, where, names)
        values.append(np.ascontiguousarray(v))
        times.append(t)
    return Collection(tuple(values), tuple(times), tuple(names), kind,
                      float(sampling_rate),
                      tuple(origins) if any(o is not None for o in origins)
                      else None)


def _episode_list(X, channels):
    """``(episodes, kind)`` of a collection: its items, ARRAY3D or None (a list)."""
    if X is None:
        raise TypeError("X is None: pass a list of episodes (DataFrames or 2-D "
                        "arrays) or a 3-D array")
    if isinstance(X, pd.DataFrame):
        if isinstance(X.index, pd.MultiIndex) and X.index.nlevels >= 2:
            raise TypeError(
                "X is a DataFrame with a MultiIndex "
                f"{[str(n) for n in X.index.names]}: this looks like the sktime "
                "'pd-multiindex' layout (one row per (episode, time)); convert it "
                "with skshapelet.io.from_sktime(X), or pass "
                "[g.droplevel(0) for _, g in X.groupby(level=0)]"
            )
        raise TypeError(
            "X is a single DataFrame: pass a list of episodes, e.g. [df]"
        )
    if isinstance(X, (str, bytes)) or isinstance(X, numbers.Number):
        raise TypeError(f"X must be a collection of episodes, got {type(X).__name__}")
    if isinstance(X, Mapping):
        raise TypeError(
            f"X is a {type(X).__name__}: pass a list of episodes (e.g. "
            "list(d.values())), not a mapping"
        )
    if isinstance(X, np.ndarray) and X.dtype != object:
        if X.dtype.kind == "c":
            raise ValueError(f"X is complex (dtype {X.dtype}); Complex data not "
                             "supported, samples must be real numbers")
        if X.dtype.kind not in "fiub":
            raise TypeError(
                f"X is an array of dtype {X.dtype}; the samples must be real "
                "numbers"
            )
        if X.ndim == 3:
            kind = ARRAY3D
            _check_layout(X.shape[1:], channels, "X", X.shape)
            episodes = list(X)
        elif X.ndim == 2:
            raise ValueError(
                f"X is a 2-D array of shape {X.shape}: pass a list of 2-D episodes "
                "(n_samples, n_channels) or a 3-D array (n_episodes, n_samples, "
                "n_channels); for one episode use [X]"
            )
        else:
            raise ValueError(
                f"X is a {X.ndim}-D array of shape {X.shape}; expected a 3-D array "
                "(n_episodes, n_samples, n_channels) or a list of 2-D episodes"
            )
    else:
        if not isinstance(X, Iterable):
            raise TypeError(
                f"X must be a list of episodes or a 3-D array, got {type(X).__name__}"
            )
        episodes = list(X)
        kind = None
    return episodes, kind


def _frame_episode(ep, i, names, reorder):
    """Values, times and channel names of DataFrame episode ``i``."""
    where = f"episode {i}"
    v, cols = frame_values(ep, where)
    t = time_seconds(ep.index, where)
    if names is None:
        names = cols
    if cols != names:
        if set(cols) != set(names) or not reorder:
            raise ValueError(channel_message(where, cols, names))
        v = v[:, [cols.index(c) for c in names]]
    return v, t, names


def _array_episode(ep, i, names, of_3d):
    """Values and channel names of array episode ``i`` (an item of a 3-D array)."""
    if isinstance(ep, (str, bytes, numbers.Number)) or ep is None:
        raise TypeError(
            f"episode {i} must be a DataFrame or a 2-D array, got "
            f"{type(ep).__name__}"
        )
    v = array_values(ep, f"episode {i}")
    if v.ndim != 2:
        raise ValueError(
            f"episode {i} is a {v.ndim}-D array of shape {v.shape}; each "
            "episode must be 2-D (n_samples, n_channels)"
            + ("; use x.reshape(-1, 1) for one channel" if v.ndim == 1
               else "")
        )
    if not of_3d:
        _check_layout(v.shape, names, f"episode {i}", v.shape)
    if names is None:
        names = default_channel_names(v.shape[1])
    if v.shape[1] != len(names):
        raise ValueError(
            f"episode {i} has {v.shape[1]} channels, expected {len(names)}"
            f" ({list(names)})"
        )
    return v, names


def event_timestamps(events, X) -> list[list[tuple]]:
    """Map predicted event times back onto the episodes' own time axes.

    ``predict_events`` reports times in float seconds: for an
    episode with a ``DatetimeIndex`` they count from its first timestamp. This
    function gives such events their absolute time again, as a
    ``pandas.Timestamp`` (with the index's time zone); times of episodes with
    a ``TimedeltaIndex`` become ``pandas.Timedelta``; times of episodes with a
    numeric index or of numpy episodes are already on their own axis and are
    kept as they are.

    Parameters
    ----------
    events : sequence of lists of tuples
        Per episode, events whose first two fields are ``(label, seconds)``,
        e.g. the output of ``predict_events(X)``; further fields are kept.
        For a stream, pass ``[events]`` of one stream.
    X : list of DataFrame, list of ndarray or ndarray
        The episodes the events were predicted on (for a stream, a list
        holding its first chunk: the stream's times count from its first
        timestamp).

    Returns
    -------
    events : list of list of tuple
        The same events, with the time replaced.

    Raises
    ------
    ValueError
        When ``events`` and ``X`` have different lengths.

    Examples
    --------
    >>> import numpy as np
    >>> import pandas as pd
    >>> index = pd.date_range("2026-01-01 12:00", periods=100, freq="40ms")
    >>> episode = pd.DataFrame({"fz": np.zeros(100)}, index=index)
    >>> event_timestamps([[("touch", 1.64, 0.05)]], [episode])
    [[('touch', Timestamp('2026-01-01 12:00:01.640000'), 0.05)]]
    """
    collection = check_collection(X, allow_nan=True)
    entries = list(events)
    if len(entries) != len(collection):
        raise ValueError(f"events hold {len(entries)} episode(s) but X has "
                         f"{len(collection)}")
    out = []
    for i, ev in enumerate(entries):
        ep = X[i] if not isinstance(X, np.ndarray) else None
        if isinstance(ep, pd.Series):
            ep = ep.to_frame()
        origin = None if collection.origins is None else collection.origins[i]
        timedelta = isinstance(ep, pd.DataFrame) and isinstance(
            ep.index, pd.TimedeltaIndex)
        mapped = []
        for e in ev:
            if not (isinstance(e, (tuple, list)) and len(e) >= 2):
                raise TypeError(f"events[{i}] holds {e!r}; expected (label, time, "
                                "...) tuples")
            t = e[1]
            if origin is not None:
                t = origin + pd.to_timedelta(float(t), unit="s")
            elif timedelta:
                t = pd.to_timedelta(float(t), unit="s")
            mapped.append((e[0], t, *e[2:]))
        out.append(mapped)
    return out


# --------------------------------------------------------------------------- labels


@dataclass(frozen=True)
class Labels:
    """Validated labels of a collection.

    Attributes
    ----------
    sets : tuple of frozenset of str
        The weak label set of every episode.
    events : tuple of list of (str, float), or None
        The timed events of every episode, sorted by time, when ``y`` was given
        in the timed form; None for weak labels. With ``partial=True`` the
        entries of episodes given as label sets are None.
    """

    sets: tuple
    events: tuple | None

    @property
    def classes(self) -> list[str]:
        """Sorted union of all labels."""
        return sorted(set().union(*self.sets)) if self.sets else []


class _Converted(list):
    """Labels converted with ``str()``, and the labels that were strings."""

    def __init__(self):
        super().__init__()
        self.strings = set()


def _as_label(item, where: str, converted: list) -> str:
    if type(item) is str:
        strings = getattr(converted, "strings", None)
        if strings is not None:
            strings.add(item)
        return item
    if isinstance(item, str):  # np.str_, a str Enum: its plain string value
        item = str.__str__(item)
        strings = getattr(converted, "strings", None)
        if strings is not None:
            strings.add(item)
        return item
    if item is None or isinstance(item, (bytes, float, np.floating, bool,
                                         np.bool_)) or not (
        isinstance(item, (numbers.Integral, np.integer))
    ):
        raise TypeError(
            f"{where}: labels must be strings, got {item!r} "
            f"({type(item).__name__})"
        )
    converted.append(item)
    return str(item)


def _check_collisions(converted, where: str) -> None:
    """Refuse a non-string label whose ``str()`` is also a string label."""
    for item in converted:
        if str(item) in converted.strings:
            raise ValueError(
                f"{where} holds the label {item!r} ({type(item).__name__}) and the "
                f"string label {str(item)!r}: labels are strings, so the two would "
                "merge into one label; use one form for both")


def _is_event(item) -> bool:
    if isinstance(item, np.ndarray):  # a row of np.array(events, dtype=object)
        return item.ndim == 1 and len(item) >= 2 and isinstance(
            item[0], (str, np.str_, numbers.Integral))
    return (
        isinstance(item, (tuple, list))
        and len(item) >= 2
        and not isinstance(item[0], (tuple, list))
    )


_FAST_TIME_TYPES = (float, int, np.float64)
_TIME_LABEL = operator.itemgetter(1, 0)


def _parse_entry(entry, i: int, converted: list):
    """Return (label set, events or None) of one episode's y entry."""
    where = f"y[{i}] (episode {i})"
    if entry is None or isinstance(entry, (numbers.Number, np.number)):
        raise TypeError(
            f"{where} must be a set of labels or a list of (label, time) "
            f"events, got {entry!r}"
        )
    if isinstance(entry, str) and "," in entry:
        parts = {p.strip() for p in entry.split(",") if p.strip()}
        raise TypeError(
            f"{where} is the string {entry!r}, which looks like several labels "
            f"joined by commas; split it into a set of labels: "
            f"{{l.strip() for l in {entry!r}.split(',')}} gives {sorted(parts)!r}"
        )
    if isinstance(entry, (str, bytes)):
        raise TypeError(
            f"{where} is a bare string {entry!r}; wrap it in a set: {{{entry!r}}}"
        )
    if isinstance(entry, Mapping):
        raise TypeError(f"{where} is a {type(entry).__name__}; use a set of labels "
                        "or a list of (label, time) events")
    if (isinstance(entry, tuple) and len(entry) == 2 and isinstance(
            entry[0], (str, np.str_)) and isinstance(entry[1], (numbers.Real,
                                                                np.number))
            and not isinstance(entry[1], (bool, np.bool_))):
        raise TypeError(
            f"{where} is a single (label, time) event {entry!r}; wrap the "
            f"episode's events in a list: [{entry!r}]"
        )
    if not isinstance(entry, Iterable):
        raise TypeError(f"{where} must be iterable, got {type(entry).__name__}")
    items = list(entry)
    # fast path for the common form: tuples of a str label and a number time
    if items and all(type(it) is tuple and len(it) >= 2 and type(it[0]) is str
                     and type(it[1]) in _FAST_TIME_TYPES for it in items):
        events = [(it[0], float(it[1])) for it in items]
        if all(math.isfinite(t) for _, t in events):
            events.sort(key=_TIME_LABEL)
            labels = frozenset(label for label, _ in events)
            strings = getattr(converted, "strings", None)
            if strings is not None:
                strings.update(labels)
            return labels, events
    timed = [_is_event(it) for it in items]
    if items and all(timed):
        events = []
        for it in items:
            label = _as_label(it[0], where, converted)
            t = it[1]
            if isinstance(t, bool) or not isinstance(t, (numbers.Real, np.number)):
                raise TypeError(f"{where}: event {tuple(it)!r} has a non-numeric "
                                "time")
            t = float(t)
            if not np.isfinite(t):
                raise ValueError(f"{where}: event {label!r} has a non-finite time")
            events.append((label, t))
        events.sort(key=lambda e: (e[1], e[0]))
        return frozenset(e[0] for e in events), events
    if any(timed):
        raise TypeError(
            f"{where} mixes (label, time) events and bare labels; use one form"
        )
    return frozenset(_as_label(it, where, converted) for it in items), None


def _check_label_text(sets) -> None:
    """Refuse empty labels; warn about labels that look like a mistake."""
    names = set().union(*sets) if sets else set()
    empty = [lab for lab in names if not lab.strip()]
    if empty:
        i = next(i for i, s in enumerate(sets) if empty[0] in s)
        raise ValueError(
            f"y[{i}] (episode {i}) has the empty label {empty[0]!r}; labels must "
            "be non-empty names (drop empty entries, e.g. from a trailing comma "
            "or an empty CSV cell)")
    odd = sorted(lab for lab in names if "," in lab or lab != lab.strip())
    if odd:
        i = next(i for i, s in enumerate(sets) if odd[0] in s)
        why = ("contains a comma: if it holds several labels, split it, e.g. "
               f"{{l.strip() for l in {odd[0]!r}.split(',')}}" if "," in odd[0]
               else "has leading or trailing spaces, so it differs from "
               f"{odd[0].strip()!r}; strip it")
        warnings.warn(
            f"label {odd[0]!r} of y[{i}] (episode {i}) {why}"
            + (f" ({len(odd) - 1} more such label(s))" if len(odd) > 1 else ""),
            UserWarning, stacklevel=4)


def check_labels(
    y,
    n_episodes: int,
    *,
    require_times: bool = False,
    partial: bool = False,
    collection: Collection | None = None,
) -> Labels:
    """Validate ``y``: weak label sets or timed ``(label, time)`` events.

    Parameters
    ----------
    y : sequence
        One entry per episode: an iterable of labels (weak form) or a list of
        ``(label, time_seconds)`` pairs (timed form).
    n_episodes : int
        Number of episodes of ``X``.
    require_times : bool, default=False
        Raise unless ``y`` has the timed form (scorers need it).
    partial : bool, default=False
        Allow ``y`` to mix timed event lists with bare label sets (partial
        supervision, ``use_event_times=True``); ``events`` then holds None for
        every episode given as a label set.
    collection : Collection, optional
        When given, timed events must lie inside their episode's time range.

    Returns
    -------
    labels : Labels

    Examples
    --------
    >>> labels = check_labels([{"a"}, ["a", "b"]], 2)
    >>> labels.sets[1] == {"a", "b"}, labels.events
    (True, None)
    >>> check_labels([[("b", 1.0), ("a", 0.5)], []], 2).events
    ([('a', 0.5), ('b', 1.0)], [])
    >>> check_labels([{"a"}, [("a", 1.0)]], 2)
    Traceback (most recent call last):
    ...
    TypeError: y mixes forms: some entries are (label, time) events but y[0] \
(episode 0) is a bare label set
    """
    if y is None:
        raise ValueError("y is None: this estimator requires y to be passed, but "
                         "the target y is None; pass one label set or event "
                         "list per episode")
    if isinstance(y, (str, bytes)) or isinstance(y, numbers.Number):
        raise TypeError(f"y must be a sequence with one entry per episode, got "
                        f"{type(y).__name__}")
    if isinstance(y, (Mapping, pd.DataFrame)):
        raise TypeError(
            f"y is a {type(y).__name__}; pass a sequence with one label set (or "
            "list of (label, time) events) per episode"
        )
    if isinstance(y, np.ndarray) and y.dtype != object:
        raise TypeError(
            f"y is a numeric/string array of dtype {y.dtype}; pass one set of labels"
            " (or list of (label, time) events) per episode"
        )
    entries = list(y)
    if len(entries) != n_episodes:
        raise ValueError(f"y has {len(entries)} entries but X has {n_episodes} "
                         "episodes")
    converted = _Converted()
    parsed = [_parse_entry(e, i, converted) for i, e in enumerate(entries)]
    _check_collisions(converted, "y")
    if converted:
        warnings.warn(
            f"labels must be strings; {len(converted)} non-string label(s) such as "
            f"{converted[0]!r} were converted with str()",
            UserWarning,
            stacklevel=3,
        )
    sets = tuple(p[0] for p in parsed)
    _check_label_text(sets)
    n_timed = sum(p[1] is not None for p in parsed)
    n_nonempty = sum(bool(p[0]) for p in parsed)
    if partial and n_timed:
        events = tuple(p[1] for p in parsed)
        _check_event_ranges(events, collection)
        return Labels(sets, events)
    if n_timed and n_timed < n_nonempty:
        first = next(i for i, p in enumerate(parsed) if p[0] and p[1] is None)
        raise TypeError(
            f"y mixes forms: some entries are (label, time) events but y[{first}] "
            f"(episode {first}) is a bare label set"
        )
    timed = n_timed > 0 or n_nonempty == 0
    events = tuple(p[1] if p[1] is not None else [] for p in parsed) if timed else None
    if require_times and events is None:
        raise ValueError(
            "y holds label sets only; event-aware scoring needs the timed form, "
            "a list of (label, time_seconds) pairs per episode"
        )
    _check_event_ranges(events, collection)
    return Labels(sets, events)


def _check_event_ranges(events, collection) -> None:
    """Every timed event must lie inside its episode's time range."""
    if events is None or collection is None:
        return
    for i, (ev, t) in enumerate(zip(events, collection.times)):
        for label, time in ev or ():
            if time < t[0] or time > t[-1]:
                raise ValueError(
                    f"episode {i}: event {label!r} at t={time:g} s lies outside "
                    f"the episode ({t[0]:g} s to {t[-1]:g} s)"
                )


def check_label_names(labels, name: str = "labels") -> list[str]:
    """Validate a list of label names with the same rules as :func:`check_labels`.

    Strings are kept; integers are converted with ``str()`` and a UserWarning
    (so ``labels=[1]`` selects the events that :func:`check_labels` turned into
    ``"1"``); anything else (floats, None, bytes, booleans) is a TypeError.

    Parameters
    ----------
    labels : iterable of str
        The label names, e.g. the ``labels`` argument of a metric.
    name : str, default="labels"
        The argument name used in error messages.

    Returns
    -------
    labels : list of str

    Examples
    --------
    >>> check_label_names(["a", "b"])
    ['a', 'b']
    """
    if isinstance(labels, (str, bytes)) or not isinstance(labels, Iterable):
        raise TypeError(
            f"{name} must be a list of label strings, got {labels!r}"
            + (f"; use [{labels!r}]" if isinstance(labels, str) else "")
        )
    converted = _Converted()
    out = [_as_label(label, name, converted) for label in labels]
    _check_collisions(converted, name)
    if any(not label.strip() for label in out):
        raise ValueError(f"{name} holds an empty label ''; labels must be "
                         "non-empty names")
    if converted:
        warnings.warn(
            f"labels must be strings; {len(converted)} non-string label(s) such as "
            f"{converted[0]!r} in {name} were converted with str()",
            UserWarning,
            stacklevel=3,
        )
    return out


_WORD_Y = re.compile(r"(?<![\w'])y(?=[ \[])")


def check_events(y, name: str = "y") -> list[list[tuple[str, float]]]:
    """Validate timed events alone (no episodes), e.g. ``y_true`` of a metric.

    Parameters
    ----------
    y : sequence
        One list of ``(label, time)`` tuples per episode; extra tuple fields
        (e.g. a distance) are ignored.
    name : str, default="y"
        The argument name used in error messages.

    Returns
    -------
    events : list of list of (str, float)
        Events of every episode sorted by time.

    Examples
    --------
    >>> check_events([[("b", 2.0, 0.1), ("a", 1.0)]])
    [[('a', 1.0), ('b', 2.0)]]
    """
    if y is None or isinstance(y, (str, bytes, numbers.Number)):
        raise TypeError(f"{name} must be a sequence of per-episode event lists, got "
                        f"{y!r}")
    if isinstance(y, (Mapping, pd.DataFrame)) or (
            isinstance(y, np.ndarray) and y.dtype != object):
        what = (f"an array of dtype {y.dtype}" if isinstance(y, np.ndarray)
                else f"a {type(y).__name__}")
        raise TypeError(f"{name} is {what}; pass a sequence with one list of "
                        "(label, time) events per episode")
    entries = list(y)
    try:
        labels = check_labels(entries, len(entries), require_times=True)
    except (TypeError, ValueError) as exc:
        # name the argument: "y" and "y[i]" become e.g. "y_true" and "y_true[i]"
        raise type(exc)(_WORD_Y.sub(name, str(exc))) from None
    return [list(ev) for ev in labels.events]
