"""Labels and event-time tables: reading, merging times into y, detections."""

from __future__ import annotations

import io
import os
import warnings
from collections.abc import Sequence

import numpy as np
import pandas as pd

from ._files import _check_file, _read_text_table, clean_time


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
