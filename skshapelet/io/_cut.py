"""Cut long recordings into episodes from a windows table, with their labels."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from ._files import _check_file, _read_text_table, clean_time
from ._folders import (
    _check_names,
    _suffix,
    episode_name,
    episode_paths,
    read_episode,
)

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
    read, known = _recording_reader(recordings, read_params)
    keys = [_recording_key(r) for r in table[rec_col]]
    unknown = sorted(set(keys) - set(known))
    if unknown:
        raise ValueError(
            f"{where}: the windows name recording(s) {unknown[:5]}"
            f"{' ...' if len(unknown) > 5 else ''} that none of the given "
            f"recordings is (they are {known[:3]}{' ...' if len(known) > 3 else ''}"
            "; recordings are named by file name without suffix)")
    timed = None if events is None else _recording_events(events, recording_column)
    has_sets = "labels" in table.columns
    starts = table["start"].to_numpy(dtype=float)
    ends = table["end"].to_numpy(dtype=float)
    cut = {}
    for i in sorted(range(len(table)), key=lambda i: keys[i]):  # read each once
        cut[i] = _cut_window(read(keys[i]), keys[i], starts[i], ends[i],
                             f"{where}: row {i + 2}")
    names, X, y = [], [], []
    counter: dict[str, int] = {}
    for i, key in enumerate(keys):
        k = counter.get(key, 0)
        counter[key] = k + 1
        names.append(str(table[ep_col].iloc[i]).strip() if ep_col is not None
                     else f"{key}_{k}")
        episode, offset = cut[i]
        labels = None
        if timed is not None:
            labels = sorted(((lab, clean_time(tt - offset))
                             for lab, tt in timed.get(key, [])
                             if starts[i] - 1e-9 <= tt < ends[i] - 1e-9),
                            key=lambda e: (e[1], e[0]))
        if has_sets:
            labels = _with_label_set(labels, table["labels"].iloc[i],
                                     f"{where}: row {i + 2}", key)
        X.append(episode)
        y.append(labels)
    duplicates = sorted({n for n in names if names.count(n) > 1})
    if duplicates:
        raise ValueError(f"{where}: episode names {duplicates[:5]} occur more than "
                         "once")
    labelled = timed is not None or has_sets
    return Bunch(X=X, y=y if labelled else None, names=names, recordings=keys,
                 windows=table.reset_index(drop=True))


def _recording_reader(recordings, read_params):
    """``(read, names)``: a function reading a recording by name, and the names."""
    if isinstance(recordings, dict):
        frames = {str(k): v for k, v in recordings.items()}
        return frames.__getitem__, list(frames)
    paths = episode_paths(recordings, what="recording")
    by_name = dict(zip(_check_names(paths), paths))
    cache: dict[str, pd.DataFrame] = {}

    def read(name):
        if name not in cache:
            cache.clear()  # one recording in memory at a time
            cache[name] = read_episode(by_name[name], **read_params)
        return cache[name]
    return read, list(by_name)


def _recording_events(events, recording_column) -> dict:
    """Per recording, its ``(label, time)`` events from an events table."""
    ev_table, _, ev_rec, _ = _window_table(
        _events_as_windows(events), recording_column, None, windowed=False)
    timed = {}
    for key, rows in ev_table.groupby(ev_table[ev_rec].map(_recording_key),
                                      sort=False):
        timed[key] = list(zip(rows["label"].astype(str).str.strip(),
                              rows["start"].astype(float)))
    return timed


def _cut_window(frame, key, start, end, where):
    """The samples ``start <= t < end`` of a recording, time from 0, and the offset."""
    t = frame.index.to_numpy(dtype=float)
    if start < t[0] - 1e-9 or start > t[-1] + 1e-9:
        raise ValueError(f"{where}: the window {start:g}-{end:g} s lies outside "
                         f"the recording {key} ({t[0]:g}-{t[-1]:g} s)")
    inside = (t >= start - 1e-9) & (t < end - 1e-9)
    if inside.sum() < 2:
        raise ValueError(f"{where}: the window {start:g}-{end:g} s holds fewer "
                         f"than two samples of {key}")
    episode = frame.iloc[np.flatnonzero(inside)].copy()
    offset = float(t[inside][0])
    episode.index = pd.Index(
        [clean_time(v) for v in episode.index.to_numpy(dtype=float) - offset],
        name="time")
    return episode, offset


def _with_label_set(labels, cell, where, key):
    """A window's ``labels`` cell (``a;b``) beside the events found in it."""
    given = {p.strip() for p in str(cell).split(";") if p.strip()}
    if labels is None:
        return given
    missing = given - {lab for lab, _ in labels}
    if missing:
        raise ValueError(f"{where} lists labels {sorted(missing)} that no event "
                         f"of {key} inside the window has")
    return labels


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
