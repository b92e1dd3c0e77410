"""Folders of episode files: names, the reader by suffix, reading, writing."""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path

import pandas as pd

from ._files import _episode, clean_time, read_csv, read_parquet
from ._labels import read_labels
from ._rosbag import read_rosbag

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


def episode_paths(source, *, skip=None, what="episode") -> list[Path]:
    """The files of ``source`` (a file, folder or list of them), folders expanded.

    A folder gives its episode files (:func:`find_episodes`) without ``skip``
    (a labels file lying there); a folder without any is an error naming
    ``what`` the files are.
    """
    sources = [source] if isinstance(source, (str, os.PathLike)) else list(source)
    skip = None if skip is None else Path(os.fspath(skip)).resolve()
    paths: list[Path] = []
    for item in map(Path, map(os.fspath, sources)):
        if item.is_dir() and not (item / "metadata.yaml").exists():  # not a bag
            found = [p for p in find_episodes(item) if p.resolve() != skip]
            if not found:
                raise ValueError(f"{item}: the folder holds no {what} files "
                                 f"({', '.join(EPISODE_SUFFIXES)})")
            paths.extend(found)
        else:
            paths.append(item)
    return paths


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
    paths = episode_paths(sources, skip=labels)
    names = _check_names(paths)
    X = [read_episode(p, time_column=time_column, time_unit=time_unit,
                      sampling_rate=sampling_rate, channels=channels, topic=topic,
                      time_source=time_source) for p in paths]
    y = None if labels is None else read_labels(labels, names)
    if return_X_y:
        return X, y
    return Bunch(X=X, y=y, names=names, paths=paths)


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
