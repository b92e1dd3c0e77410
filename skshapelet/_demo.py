"""The main job: simulate, cross-validate, report (``skshapelet demo``)."""

from __future__ import annotations

import sys
import time
import warnings

import numpy as np
from joblib import Parallel, delayed
from sklearn.base import clone
from sklearn.model_selection import KFold

from ._detector import WeakShapeletEventDetector

__all__ = ["cross_validate_events", "run_demo", "shapelet_origins",
           "THESIS_BEST", "DEFAULT"]

#: Thesis Table 4.2: euclidean distance with a fixed delta of 0.2.
THESIS_BEST = {"metric": "euclidean", "threshold": 0.2}
#: The library defaults (KDE-delta, thesis §4.3's recommended default).
DEFAULT: dict = {}


def _fold(estimator, X, y, train, test):
    est = clone(estimator)
    t0 = time.perf_counter()
    est.fit([X[i] for i in train], [y[i] for i in train])
    fit_time = time.perf_counter() - t0
    pred = est.predict([X[i] for i in test])  # events; works for Pipelines too
    return test, list(pred), fit_time


def cross_validate_events(estimator, X, y, *, n_splits=10, random_state=0,
                          n_jobs=None):
    """K-fold predictions of every episode and the fit time of every fold.

    Parameters
    ----------
    estimator : estimator or Pipeline whose ``predict`` returns events
    X : list of episodes
    y : list of timed events
    n_splits : int, default=10
    random_state : int, default=0
        Seeds the shuffled split (thesis §4.1: random 10-fold CV).
    n_jobs : int or None, default=None
        Folds run in parallel through joblib.

    Returns
    -------
    y_pred : list of list of tuple
        Out-of-fold predicted events of every episode.
    fit_times : list of float
        Seconds per fold.
    """
    folds = KFold(n_splits, shuffle=True, random_state=random_state).split(X)
    results = Parallel(n_jobs=n_jobs)(
        delayed(_fold)(estimator, X, y, train, test) for train, test in folds)
    y_pred = [None] * len(X)
    fit_times = []
    for test, pred, fit_time in results:
        for i, p in zip(test, pred):
            y_pred[i] = p
        fit_times.append(fit_time)
    return y_pred, fit_times


def _report(title, y, y_pred, fit_times, out):
    from .metrics import event_report

    report = event_report(y, y_pred)
    print(f"\n== {title}", file=out)
    print(f"fit time per fold: median {np.median(fit_times):.2f} s "
          f"(min {np.min(fit_times):.2f}, max {np.max(fit_times):.2f}), "
          f"{len(fit_times)} folds", file=out)
    print(report, file=out)
    return report


def shapelet_origins(detector, X, y):
    """Where each learned shapelet was cut, against the true events (issue 4).

    For every shapelet: its channels and length, the source episode and time
    (centre of the source window), and the nearest event of that episode, timed
    (``y``) or unlabelled (``X[i].attrs["unlabelled_events"]`` of the
    simulator, e.g. push_end), with the time difference.

    Parameters
    ----------
    detector : fitted WeakShapeletEventDetector
    X : list of DataFrame
        The training episodes the detector was fitted on.
    y : list of list of (str, float)
        Their timed events.

    Returns
    -------
    origins : pandas.DataFrame
        One row per label, indexed by label.

    Examples
    --------
    >>> from skshapelet import WeakShapeletEventDetector
    >>> from skshapelet.datasets import make_wiping_episodes
    >>> X, y = make_wiping_episodes(60, raw=False, random_state=0)
    >>> det = WeakShapeletEventDetector(random_state=0).fit(X, y)
    >>> origins = shapelet_origins(det, X, y)
    >>> origins.loc["wipe_start", "nearest_event"]
    'wipe_start'
    """
    import pandas as pd

    rows = {}
    for lab, s in detector.shapelets_.items():
        i = s.source_episode
        attrs = getattr(X[i], "attrs", {}) or {}
        events = [(str(e[0]), float(e[1])) for e in y[i]]
        events += [(str(e[0]), float(e[1]))
                   for e in attrs.get("unlabelled_events", [])]
        near = min(events, key=lambda e: abs(e[1] - s.source_time),
                   default=(None, float("nan")))
        rows[lab] = {"channels": " ".join(s.channels), "length": s.length,
                     "source_episode": i, "source_time": s.source_time,
                     "nearest_event": near[0],
                     "offset_s": s.source_time - near[1]}
    return pd.DataFrame.from_dict(rows, orient="index").rename_axis("label")


def run_demo(*, n_episodes=520, n_splits=10, raw_pipeline=True, plots=None,
             n_jobs=None, random_state=0, out=None):
    """Run the main job on the embedded simulated wiping data.

    Simulates ``n_episodes`` wiping episodes, runs ``n_splits``-fold
    cross-validation of the thesis best configuration (euclidean, fixed delta
    0.2, Table 4.2) and of the default configuration (KDE-delta), and prints a
    per-label report like thesis Table 4.2 with the fit times. With
    ``raw_pipeline`` it also cross-validates the full raw-sensor pipeline
    (500 Hz sensor frame -> GravityCompensator -> TaskFrameTransformer ->
    Downsampler -> detector) with the default detector.

    Parameters
    ----------
    n_episodes : int, default=520
    n_splits : int, default=10
    raw_pipeline : bool, default=True
    plots : str or None, default=None
        Directory to save figures into (needs matplotlib).
    n_jobs : int or None, default=None
    random_state : int, default=0
    out : file-like, default=sys.stdout

    Returns
    -------
    reports : dict of str to EventReport
        Also ``"origins"``: :func:`shapelet_origins` of the default
        configuration fitted on all episodes.
    """
    from .datasets import make_wiping_episodes

    out = sys.stdout if out is None else out
    t0 = time.perf_counter()
    X, y = make_wiping_episodes(n_episodes, raw=False, random_state=random_state)
    n_events = sum(len(e) for e in y)
    print(f"simulated {len(X)} wiping episodes (25 Hz, task frame) with "
          f"{n_events} events in {time.perf_counter() - t0:.1f} s", file=out)
    reports = {}
    configs = [("thesis best configuration (euclidean, fixed delta 0.2)",
                THESIS_BEST), ("default configuration (euclidean, KDE delta)",
                               DEFAULT)]
    for title, params in configs:
        det = WeakShapeletEventDetector(random_state=random_state, **params)
        y_pred, times = cross_validate_events(det, X, y, n_splits=n_splits,
                                              random_state=random_state,
                                              n_jobs=n_jobs)
        reports[title] = _report(f"{n_splits}-fold CV, {title}", y, y_pred,
                                 times, out)
    det = WeakShapeletEventDetector(random_state=random_state).fit(X, y)
    origins = shapelet_origins(det, X, y)
    print("\n== where the default configuration's shapelets come from (fit on "
          "all episodes): the nearest true event of the source episode", file=out)
    print(origins.to_string(float_format=lambda v: f"{v:.2f}"), file=out)
    if raw_pipeline:
        from sklearn.pipeline import make_pipeline

        from ._preprocessing import (
            Downsampler,
            GravityCompensator,
            TaskFrameTransformer,
        )

        t0 = time.perf_counter()
        X_raw, y_raw = make_wiping_episodes(n_episodes, raw=True,
                                            random_state=random_state)
        print(f"\nsimulated the same episodes as raw 500 Hz sensor-frame "
              f"recordings in {time.perf_counter() - t0:.1f} s", file=out)
        pipe = make_pipeline(
            GravityCompensator(), TaskFrameTransformer(), Downsampler(25.0),
            WeakShapeletEventDetector(random_state=random_state))
        with warnings.catch_warnings():
            # cut recordings start in contact; the calibration leaves them out
            # (and says so once per fold); one line below says it instead
            warnings.filterwarnings("ignore", message=".*left out of the calibration")
            y_pred, times = cross_validate_events(pipe, X_raw, y_raw,
                                                  n_splits=n_splits,
                                                  random_state=random_state,
                                                  n_jobs=n_jobs)
        n_cut = sum(bool(x.attrs.get("cut")) for x in X_raw)
        print(f"(GravityCompensator calibrates the payload from the first 0.5 s "
              f"of every training episode and leaves out those that start in "
              f"contact; {n_cut} recordings are cut halves)", file=out)
        title = ("raw pipeline: GravityCompensator -> TaskFrameTransformer -> "
                 "Downsampler -> default detector")
        reports[title] = _report(f"{n_splits}-fold CV, {title}", y_raw, y_pred,
                                 times, out)
        f1_task = reports[configs[1][0]].iloc[-1]["F1"]
        f1_raw = reports[title].iloc[-1]["F1"]
        print(f"\nmacro F1: raw pipeline {f1_raw:.3f} vs task-frame data "
              f"{f1_task:.3f} (difference {f1_raw - f1_task:+.3f})", file=out)
    reports["origins"] = origins
    if plots:
        from .plotting import save_demo_plots

        paths = save_demo_plots(det, X, y, plots)
        print(f"\nsaved {len(paths)} figures to {plots}", file=out)
    return reports
