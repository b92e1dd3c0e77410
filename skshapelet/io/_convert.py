"""Converters from and to aeon and sktime collections."""

from __future__ import annotations

import warnings
from collections.abc import Sequence

import numpy as np
import pandas as pd

from ..core._data import check_collection, default_channel_names
from ._files import _check_rate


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
