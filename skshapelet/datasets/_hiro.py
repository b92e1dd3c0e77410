"""Loader of the real HIRO snap assembly recordings and their crop protocol."""

from __future__ import annotations

import os
import warnings
from pathlib import Path

import numpy as np
import pandas as pd
from sklearn.utils import Bunch

from ..core._config import FT_CHANNELS, POS_CHANNELS

__all__ = ["load_hiro_snap_assembly"]

#: Environment variable naming the data folder when ``path`` is not given.
HIRO_DIR_ENV = "SKSHAPELET_HIRO_DIR"

#: Sampling rate of the recordings (Hz).
HIRO_RATE = 200.0

#: Attribution and licence of the data (keep it with any copy or derived database).
LICENCE_NOTICE = (
    "HIRO snap assembly data, AIST / HongminWu/HIRO_SA_DATA. Open Database License "
    "(ODbL 1.0); contents under the Database Contents License (DbCL 1.0). Keep this "
    "notice with any copy or derived database."
)

_TABLES = {
    "crops.csv": ("crop", "trial", "start", "end"),
    "events.csv": ("trial", "label", "time"),
    "trials.csv": ("trial", "outcome", "duration_s", "n_samples"),
}
_POSE_SOURCE = ("x", "y", "z", "roll", "pitch", "yaw")
_POSE_CHANNELS = POS_CHANNELS + ("roll", "pitch", "yaw")
# Tolerance on times read from text (s); the recordings are on a 5 ms grid.
_TIME_TOL = 1e-9


def load_hiro_snap_assembly(
    path: str | os.PathLike | None = None,
    *,
    pose: bool = False,
    return_X_y: bool = False,
) -> Bunch | tuple[list[pd.DataFrame], list[list[tuple[str, float]]]]:
    """Load the crops of the real HIRO snap assembly recordings as episodes.

    Real wrist force/torque recordings (200 Hz, end-effector frame) of a Kawada
    HIRO robot snapping a camera part into a fixed part: 61 trials (45
    successful, 16 failed) with the controller's state switches
    ``rotation_start``, ``insertion_start`` and ``mating_start`` as timed
    events. The folder's ``crops.csv`` fixes an evaluation protocol of 488
    crops (8 per trial, 6-16 s, every event at least 1.5 s inside a crop or
    outside it); this loader returns those crops as episodes with timed labels,
    so they can be used like the simulated wiping episodes (thesis §3.3.1,
    Def. 5-6). The protocol itself (resampling to 25 Hz inside the pipeline,
    5-fold ``GroupKFold`` by trial, event and bag-level scores) is described in
    the folder's README and in ``docs/datasets.md``.

    The data are not part of skshapelet. They are licensed under the Open
    Database License (ODbL 1.0), contents under the Database Contents License
    (DbCL 1.0); attribution: "HIRO snap assembly data, AIST /
    HongminWu/HIRO_SA_DATA" (see the folder's ``README.md``; keep that notice
    with any copy or derived database).

    Parameters
    ----------
    path : str or path-like, default=None
        The data folder (holding ``README.md``, ``crops.csv``, ``events.csv``,
        ``trials.csv`` and ``trials/<trial>.csv.gz``). If None, the
        ``SKSHAPELET_HIRO_DIR`` environment variable is used.
    pose : bool, default=False
        If True, add the end-effector pose columns ``px py pz`` (position, m)
        and ``roll pitch yaw`` (rad) as recorded (nearest pose sample; the
        source does not document its Euler convention). Four failed trials
        have no pose; their crops hold NaN there, with a warning.
    return_X_y : bool, default=False
        If True, return ``(X, y)`` instead of a Bunch. Use the Bunch's
        ``groups`` for grouped cross-validation.

    Returns
    -------
    data : sklearn.utils.Bunch
        With the keys

        - ``X``: list of 488 DataFrames, one per crop, columns
          ``fx fy fz tx ty tz`` (N, N m; plus the pose columns if ``pose``),
          index ``time`` in seconds from the crop's first sample (``k / 200``);
        - ``y``: list of timed labels ``[(label, time), ...]`` per crop, times
          relative to the crop's first sample, sorted by time;
        - ``groups``: ndarray of the trial of each crop;
        - ``crops``: DataFrame with one row per crop (``crop``, ``trial``,
          ``outcome``, ``start``, ``end``, ``offset`` = time of its first
          sample in the trial, ``n_samples``, ``n_events``);
        - ``trials`` and ``events``: the folder's trial and event tables;
        - ``feature_names``, ``sampling_rate`` (200.0), ``DESCR`` (the
          folder's README, also as ``description``), ``licence`` (the
          attribution and licence notice).
    (X, y) : tuple
        If ``return_X_y`` is True.

    Raises
    ------
    ValueError
        If neither ``path`` nor ``SKSHAPELET_HIRO_DIR`` is given, or a table
        lacks a column.
    FileNotFoundError
        If the folder does not exist or is incomplete.

    See Also
    --------
    make_wiping_episodes : Simulated wiping episodes with timed events.

    Notes
    -----
    A crop holds the samples with ``start <= time < end``. Its time index
    starts at 0 at its first sample, which lies less than one sample period
    (5 ms) after the crop's ``start``; event times are relative to that first
    sample as well, so ``X`` and ``y`` share one time base. Each trial file is
    read once.

    Examples
    --------
    >>> import os
    >>> from skshapelet.datasets import load_hiro_snap_assembly
    >>> folder = os.environ.get(
    ...     "SKSHAPELET_HIRO_DIR", "../shared/data/hiro_snap_assembly"
    ... )
    >>> if not os.path.isdir(folder):  # the data live outside the package
    ...     import pytest
    ...     pytest.skip("HIRO snap assembly folder not found")
    >>> data = load_hiro_snap_assembly(folder)
    >>> len(data.X), len(set(data.groups)), list(data.X[0].columns)
    (488, 61, ['fx', 'fy', 'fz', 'tx', 'ty', 'tz'])
    >>> data.y[1]
    [('rotation_start', 3.845), ('insertion_start', 12.15), ('mating_start', 13.095)]
    """
    folder = _resolve_folder(path)
    tables = {name: _read_table(folder, name) for name in _TABLES}
    crops, events, trials = (
        tables["crops.csv"],
        tables["events.csv"],
        tables["trials.csv"],
    )
    crop_trials = list(dict.fromkeys(crops["trial"]))
    _check_trial_files(folder, crop_trials)
    source = ("time",) + FT_CHANNELS + (_POSE_SOURCE if pose else ())
    channels = FT_CHANNELS + (_POSE_CHANNELS if pose else ())
    X, y, offsets, lengths = _cut_crops(folder, crops, events, crop_trials, source,
                                        channels)
    crops = crops.loc[:, list(_TABLES["crops.csv"])].copy()
    outcome = trials.set_index("trial")["outcome"]
    crops.insert(2, "outcome", crops["trial"].map(outcome))
    crops["offset"] = offsets
    crops["n_samples"] = lengths
    crops["n_events"] = [len(events_) for events_ in y]
    if return_X_y:
        return X, y
    description = (folder / "README.md").read_text(encoding="utf-8")
    return Bunch(
        X=X,
        y=y,
        groups=crops["trial"].to_numpy(dtype=object),
        crops=crops,
        trials=trials,
        events=events,
        feature_names=list(channels),
        sampling_rate=HIRO_RATE,
        DESCR=description,
        description=description,
        licence=LICENCE_NOTICE,
    )


def _check_trial_files(folder: Path, crop_trials: list) -> None:
    """Raise unless every trial that crops.csv names has its recording."""
    missing = [
        f"trials/{trial}.csv.gz"
        for trial in crop_trials
        if not (folder / "trials" / f"{trial}.csv.gz").is_file()
    ]
    if missing:
        shown = ", ".join(missing[:5]) + (" ..." if len(missing) > 5 else "")
        raise FileNotFoundError(
            f"The HIRO snap assembly folder {folder} is incomplete: {len(missing)} "
            f"trial file(s) named in crops.csv are missing ({shown})."
        )


def _cut_crops(folder, crops, events, crop_trials, source, channels):
    """Every crop as an episode with its timed labels, reading each trial once.

    Returns ``X``, ``y`` (in the order of crops.csv), the time offset and the
    sample count of every crop; warns about trials without pose columns.
    """
    events_by_trial = {
        trial: group.sort_values(["time", "label"], kind="stable")
        for trial, group in events.groupby("trial", sort=False)
    }
    X: list[pd.DataFrame | None] = [None] * len(crops)
    y: list[list[tuple[str, float]] | None] = [None] * len(crops)
    offsets = np.zeros(len(crops))
    lengths = np.zeros(len(crops), dtype=int)
    rows_by_trial = crops.groupby("trial", sort=False).indices
    without_pose: list[str] = []
    for trial in crop_trials:
        recording, complete = _read_trial(folder, trial, source)
        if not complete:
            without_pose.append(trial)
        time = recording[:, 0]
        trial_events = events_by_trial.get(trial)
        for row in rows_by_trial[trial]:
            start, end = crops.at[row, "start"], crops.at[row, "end"]
            first = int(np.searchsorted(time, start - _TIME_TOL))
            stop = int(np.searchsorted(time, end - _TIME_TOL))
            if stop <= first:
                raise ValueError(
                    f"Crop {crops.at[row, 'crop']!r} ({start} s to {end} s) holds no "
                    f"sample of trial {trial!r}."
                )
            offset = float(time[first])
            X[row] = _crop_frame(recording[first:stop], offset, channels)
            y[row] = _crop_events(trial_events, start, end, offset)
            offsets[row], lengths[row] = offset, stop - first
    if without_pose:
        warnings.warn(
            f"{len(without_pose)} trial(s) have no pose columns; their crops hold "
            f"NaN in {', '.join(_POSE_CHANNELS)}: {', '.join(without_pose)}.",
            UserWarning,
            stacklevel=3,
        )
    return X, y, offsets, lengths


def _resolve_folder(path) -> Path:
    """The data folder from ``path`` or the environment; checks it exists."""
    if path is None:
        path = os.environ.get(HIRO_DIR_ENV)
        if not path:
            raise ValueError(
                "No HIRO snap assembly folder given: pass path=<folder> or set the "
                f"{HIRO_DIR_ENV} environment variable to the folder holding "
                "README.md, crops.csv, events.csv, trials.csv and trials/."
            )
    folder = Path(path).expanduser()
    if not folder.is_dir():
        raise FileNotFoundError(
            f"The HIRO snap assembly folder {folder} does not exist."
        )
    missing = [
        name
        for name in ("README.md", *_TABLES, "trials")
        if not (folder / name).exists()
    ]
    if missing:
        raise FileNotFoundError(
            f"The HIRO snap assembly folder {folder} is incomplete: missing "
            f"{', '.join(missing)}."
        )
    return folder


def _read_table(folder: Path, name: str) -> pd.DataFrame:
    """Read one of the folder's CSV tables and check its columns."""
    table = pd.read_csv(folder / name)
    absent = [column for column in _TABLES[name] if column not in table.columns]
    if absent:
        raise ValueError(
            f"{folder / name} lacks the column(s) {', '.join(absent)}; expected "
            f"{', '.join(_TABLES[name])}."
        )
    return table


def _read_trial(
    folder: Path, trial: str, columns: tuple[str, ...]
) -> tuple[np.ndarray, bool]:
    """Read one trial file once: float array with ``columns`` in that order.

    Returns the array and whether every requested column was present; absent
    pose columns (a few failed trials have none) are filled with NaN.
    """
    file = folder / "trials" / f"{trial}.csv.gz"
    frame = pd.read_csv(file, usecols=lambda name: name in columns, dtype=np.float64)
    absent = [column for column in columns if column not in frame.columns]
    if any(column not in _POSE_SOURCE for column in absent):
        raise ValueError(f"{file} lacks the column(s) {', '.join(absent)}.")
    values = frame.reindex(columns=list(columns)).to_numpy(dtype=float)
    core = values[:, : 1 + len(FT_CHANNELS)]
    if not np.isfinite(core).all() or (np.diff(core[:, 0]) <= 0).any():
        raise ValueError(
            f"{file} has non-finite samples or a time column that is not strictly "
            "increasing."
        )
    return values, not absent


def _crop_frame(
    samples: np.ndarray, offset: float, channels: tuple[str, ...]
) -> pd.DataFrame:
    """One crop as an episode whose time index starts at 0 at its first sample."""
    relative = samples[:, 0] - offset
    grid = np.arange(len(samples)) / HIRO_RATE
    if np.allclose(relative, grid, rtol=0.0, atol=1e-6):
        relative = grid  # exact k / 200 instead of decimal round-off
    index = pd.Index(relative, name="time")
    return pd.DataFrame(samples[:, 1:], index=index, columns=list(channels))


def _crop_events(
    trial_events: pd.DataFrame | None, start: float, end: float, offset: float
) -> list[tuple[str, float]]:
    """Timed labels of the events inside ``[start, end)``, relative to ``offset``."""
    if trial_events is None:
        return []
    times = trial_events["time"].to_numpy(dtype=float)
    inside = (times >= start - _TIME_TOL) & (times < end - _TIME_TOL)
    labels = trial_events["label"].to_numpy()[inside]
    # relative times rounded to 1 us: removes decimal round-off, keeps the data
    relative = np.round(times[inside] - offset, 6)
    return [(str(label), float(time)) for label, time in zip(labels, relative)]
