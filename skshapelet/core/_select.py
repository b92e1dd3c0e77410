"""Choose the channels a detector learns from, by name (``channels=``).

:class:`~skshapelet.WeakShapeletEventDetector` takes every column of its input
as a channel. Recordings often carry more than the wrench: the tool pose, a
time stamp, a gripper state. ``channels`` (a parameter of the detector, and
``--channels`` on the command line) names the columns to use, like the column
selection of :class:`sklearn.compose.ColumnTransformer`; :func:`extra_channels`
finds the columns that would enter the detector beside force/torque channels,
for the warning a fit gives when no selection was made.
"""

from __future__ import annotations

import numbers
from collections.abc import Sequence

import numpy as np
import pandas as pd

from ._channels import force_torque_kind
from ._data import default_channel_names

__all__ = ["check_channels", "extra_channel_warning", "extra_channels",
           "select_channels"]


def check_channels(channels) -> list[str] | None:
    """Validate a ``channels`` parameter: None or a non-empty list of names.

    Parameters
    ----------
    channels : None, str or sequence of str
        A single string is one channel name.

    Returns
    -------
    names : list of str or None

    Examples
    --------
    >>> check_channels(("fx", "fz")), check_channels(None)
    (['fx', 'fz'], None)
    """
    if channels is None:
        return None
    if isinstance(channels, str):
        channels = [channels]
    if not isinstance(channels, Sequence) and not isinstance(channels, np.ndarray):
        raise TypeError(f"channels must be None or a list of column names, got "
                        f"{type(channels).__name__}")
    names = list(channels)
    bad = [c for c in names if not isinstance(c, str) or not c]
    if bad or not names:
        raise ValueError(f"channels must be a non-empty list of column names "
                         f"(strings), got {names!r}")
    duplicates = sorted({c for c in names if names.count(c) > 1})
    if duplicates:
        raise ValueError(f"channels names {duplicates} more than once")
    return names


def _array_names(n_channels: int) -> tuple[str, ...]:
    return default_channel_names(n_channels)


def select_channels(X, channels):
    """The episodes of ``X`` restricted to ``channels`` (in that order).

    Parameters
    ----------
    X : list of DataFrame, list of ndarray or ndarray of shape \
(n_episodes, n_samples, n_channels)
        DataFrame columns are selected by name; numpy episodes by their
        default names (``fx fy fz tx ty tz`` for six channels, else ``ch0,
        ch1, ...``).
    channels : None or sequence of str
        None returns ``X`` unchanged.

    Returns
    -------
    X : same kind as the input (a list for lists, a 3-D array for one)

    Raises
    ------
    ValueError
        Naming the episode and the channels it lacks.

    Examples
    --------
    >>> import pandas as pd
    >>> df = pd.DataFrame({"fx": [0.0, 1.0], "x": [0.3, 0.3], "fz": [2.0, 2.0]})
    >>> list(select_channels([df], ["fz", "fx"])[0].columns)
    ['fz', 'fx']
    """
    names = check_channels(channels)
    if names is None:
        return X
    if isinstance(X, np.ndarray) and X.dtype != object and X.ndim == 3:
        available = _array_names(X.shape[2])
        return X[:, :, _positions(names, available, "X")]
    if X is None or isinstance(X, (str, bytes, numbers.Number, pd.DataFrame)):
        return X  # check_collection gives the error
    out = []
    for i, episode in enumerate(X):
        if isinstance(episode, pd.Series):
            episode = episode.to_frame()
        if isinstance(episode, pd.DataFrame):
            columns = [str(c) for c in episode.columns]
            _positions(names, columns, f"episode {i}")
            out.append(episode.loc[:, [episode.columns[columns.index(c)]
                                       for c in names]])
        elif isinstance(episode, np.ndarray) and episode.ndim == 2:
            available = _array_names(episode.shape[1])
            out.append(episode[:, _positions(names, available, f"episode {i}")])
        else:
            out.append(episode)  # check_collection names the problem
    return out


def _positions(names, available, where) -> list[int]:
    missing = [c for c in names if c not in available]
    if missing:
        raise ValueError(f"{where} has no channel(s) {missing} (channels= names "
                         f"columns; it has {list(available)})")
    return [list(available).index(c) for c in names]


def extra_channels(channels: Sequence[str]) -> list[str]:
    """The channels that are not force/torque, when force/torque ones are there.

    A column is force/torque when its name says it is one axis of a force or
    torque (:func:`skshapelet.core._channels.force_torque_kind`: ``fx``,
    ``force_x``, ``left_tz``, ...). Without any such column nothing is extra:
    the data are not a wrench.

    Parameters
    ----------
    channels : sequence of str

    Returns
    -------
    extra : list of str

    Examples
    --------
    >>> extra_channels(["fx", "fy", "fz", "x", "roll", "stamp"])
    ['x', 'roll', 'stamp']
    >>> extra_channels(["ch0", "ch1"])
    []
    """
    def is_wrench(name):
        return force_torque_kind(name) is not None

    names = [str(c) for c in channels]
    if not any(is_wrench(c) for c in names):
        return []
    return [c for c in names if not is_wrench(c)]


def extra_channel_warning(channels: Sequence[str], stacklevel: int = 4) -> None:
    """Warn when columns other than force/torque would enter a detector.

    Parameters
    ----------
    channels : sequence of str
        The columns a fit is about to use.
    stacklevel : int, default=4
        Of the warning.

    Examples
    --------
    >>> import warnings
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     extra_channel_warning(["fx", "fz", "x", "roll"])
    >>> print(caught[0].message)  # doctest: +ELLIPSIS
    besides the force/torque channels ['fx', 'fz'] the episodes have the columns
    ['x', 'roll'], which enter the detector as channels ... --channels fx,fz
    (command line) or channels=['fx', 'fz'] (Python)
    """
    extra = extra_channels(channels)
    if not extra:
        return
    wrench = [c for c in map(str, channels) if c not in extra]
    import warnings

    warnings.warn(
        f"besides the force/torque channels {wrench} the episodes have the "
        f"columns {extra}, which enter the detector as channels (a pose or a "
        f"time stamp learns nothing about contacts); to use only the wrench "
        f"give --channels {','.join(wrench)} (command line) or "
        f"channels={wrench} (Python)", UserWarning, stacklevel=stacklevel)
