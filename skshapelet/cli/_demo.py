"""The main job: simulate, cross-validate, report (``skshapelet demo``).

The demo is a list of named :class:`Configuration` objects (an estimator
factory, the data it runs on, how its training labels are given) and a list
of :class:`Comparison` objects (side-by-side tables of some configurations'
per-label scores). Every configuration is cross-validated on all simulated
episodes and prints a per-label table like thesis Table 4.2; then every
comparison whose configurations ran prints its table. To add a table, append
a configuration to :data:`CONFIGURATIONS` and, for a side-by-side view, a
comparison to :data:`COMPARISONS`.

The quick default (``skshapelet demo``) runs :data:`QUICK_SPLITS`-fold CV of
the configurations not marked ``full_only``; ``--full`` runs the thesis
comparison, 10-fold CV of every configuration (thesis §4.1), and the origins
of the default configuration's shapelets.
"""

from __future__ import annotations

import re
import sys
import time
import warnings
from collections.abc import Callable
from dataclasses import dataclass, field, replace

import numpy as np
from sklearn.base import clone
from sklearn.model_selection import KFold

from ..core._progress import Progress, format_seconds
from ..detect._detector import WeakShapeletEventDetector
from ..learn._ambiguity import AmbiguousLabelWarning
from ..metrics._evaluation import cross_validate_events

__all__ = ["Configuration", "Comparison", "ConfigurationResult", "CONFIGURATIONS",
           "DemoOptions",
           "COMPARISONS", "DATASETS", "QUICK_SPLITS", "FULL_SPLITS",
           "add_demo_arguments", "run_configuration",
           "run_demo", "run_demo_from_args", "shapelet_origins", "side_by_side",
           "timing_loop",
           "THESIS_BEST", "DEFAULT"]

#: Thesis Table 4.2: euclidean distance with a fixed delta of 0.2.
#: The thesis's rules: Alg. 1 by information gain, the +-len/2 neighbourhood
#: of Alg. 6 as skshapelet 0.1 read it.
THESIS_RULES = {"selection": "gain", "suppression_window": "half_shapelet"}
THESIS_BEST = {"metric": "euclidean", "threshold": 0.2, **THESIS_RULES}
#: The library defaults (KDE-delta, thesis §4.3's recommended default).
DEFAULT: dict = {}
#: Training episodes per label whose event times the "timed" configuration
#: gives the detector (use_event_times=True); the others keep label sets.
TIMED_PER_LABEL = 5
#: Printed under a table with the latency columns.
LATENCY_NOTE = ("(latency [s], p95 latency: the latency a user feels, confirmation "
                "time minus labelled time of the true positives, median and 95th "
                "percentile, from the test episodes streamed through their fold's "
                "model; the stream gives exactly the events scored above)")
#: Folds of the quick default run and of ``--full`` (thesis §4.1).
QUICK_SPLITS = 3
#: How long the quick run takes (``skshapelet demo --help``): measured with
#: ``time skshapelet demo`` on the shared 2-core development machine.
QUICK_TIME_NOTE = ("3 min 41 s measured on 2 shared cores at load average 5, "
                   "9 min 25 s at load average 10")
FULL_SPLITS = 10


@dataclass(frozen=True)
class DataSet:
    """A data set of the demo: ``load(n_episodes, random_state) -> (X, y)``."""

    description: str
    load: Callable


def _task_frame(n_episodes, random_state):
    from ..datasets import make_wiping_episodes

    return make_wiping_episodes(n_episodes, raw=False, random_state=random_state)


def _raw(n_episodes, random_state):
    from ..datasets import make_wiping_episodes

    return make_wiping_episodes(n_episodes, raw=True, random_state=random_state)


#: The data sets configurations refer to by name (loaded once per run).
DATASETS = {
    "task": DataSet("wiping episodes (25 Hz, task frame)", _task_frame),
    "raw": DataSet("wiping episodes as raw 500 Hz sensor-frame recordings", _raw),
}


@dataclass(frozen=True)
class Configuration:
    """One cross-validated model of the demo and its per-label table.

    Parameters
    ----------
    name : str
        Short key (used by :class:`Comparison` and in the returned reports).
    title : str
        What it is, printed above its table.
    make_estimator : callable
        ``make_estimator(random_state)`` returns an unfitted estimator or
        Pipeline whose ``predict`` returns events.
    data : str, default="task"
        Key of :data:`DATASETS`.
    full_only : bool, default=False
        Run only with ``full=True`` (``--full``).
    fit_labels : callable or None, default=None
        ``fit_labels(y_train, train_indices)`` returns the labels the model is
        trained with (default: ``y_train`` itself; e.g. keep the event times
        of a few episodes only). The scores always use the timed labels.
    ignore_warnings : tuple of str, default=()
        Message patterns of warnings silenced during its folds (``note``
        should say what they were).
    note : str, default=""
        Printed under the table.
    latency : bool, default=False
        Also stream every test episode through its fold's model
        (``model.stream()``, the whole episode in one update) and add the
        latency a user feels to the table (confirmation time minus labelled
        time of the true positives, median and 95th percentile per label,
        :func:`skshapelet.metrics.detection_latency`). The model must stream.
    """

    name: str
    title: str
    make_estimator: Callable
    data: str = "task"
    full_only: bool = False
    fit_labels: Callable | None = None
    ignore_warnings: tuple = ()
    note: str = ""
    latency: bool = False


@dataclass(frozen=True)
class Comparison:
    """A side-by-side table of the per-label scores of some configurations.

    Printed when all its configurations ran. ``columns`` are columns of
    :func:`skshapelet.metrics.event_report`; ``difference`` adds the second
    minus the first configuration under every column (two names only).
    """

    title: str
    names: tuple
    columns: tuple = ("precision", "recall", "F1")
    difference: bool = False


def _detector(params):
    def make(random_state):
        return WeakShapeletEventDetector(random_state=random_state, **params)
    return make


def timed_labels(y_train, train, per_label=TIMED_PER_LABEL):
    """Label sets for every training episode, except event times for a few.

    The first ``per_label`` training episodes (in fold order) that hold each
    label keep their timed events; an episode may serve several labels.

    Examples
    --------
    >>> y = [[("a", 1.0)], [("a", 2.0), ("b", 3.0)], [], [("b", 1.5)]]
    >>> timed_labels(y, range(4), per_label=1)
    [[('a', 1.0)], [('a', 2.0), ('b', 3.0)], set(), {'b'}]
    """
    out = [{label for label, *_ in ev} for ev in y_train]
    need = {}
    for i, ev in enumerate(y_train):
        labels = {label for label, *_ in ev}
        if any(need.get(lab, 0) < per_label for lab in labels):
            out[i] = list(ev)
            for lab in labels:
                need[lab] = need.get(lab, 0) + 1
    return out


def _raw_pipeline(random_state):
    from sklearn.pipeline import make_pipeline

    from ..preprocessing._transformers import (
        Downsampler,
        GravityCompensator,
        TaskFrameTransformer,
    )

    return make_pipeline(GravityCompensator(), TaskFrameTransformer(),
                         Downsampler(25.0),
                         WeakShapeletEventDetector(random_state=random_state))


#: What the demo's words mean, printed once after its plan.
TERMS = """
How to read it:
  #          labelled events of the label in all episodes
  precision  share of the detections that are right (within 2 s of a labelled
             event of the same label, each labelled event matched once)
  recall     share of the labelled events that were detected
  F1         the balance of the two (their harmonic mean)
  μtd, σtd   mean and spread (s) of detection time minus labelled time;
             latency: how long after the event a stream reports it
  fixed delta 0.2 / KDE delta: the distance threshold below which a shapelet
             match counts, fixed by hand (the thesis) or chosen per label from
             a kernel density estimate of the distances (the default)
  thesis's rules: one shapelet per label chosen by how well it separates the
             episodes with the label from those without (information gain,
             thesis Alg. 1), and a detection must be the closest match within
             half a shapelet length either side (Alg. 6); skshapelet's rules
             choose among near-equal candidates by their detections and use a
             whole shapelet length either side"""

#: The configurations of the demo, in the order they run.
CONFIGURATIONS = [
    Configuration("thesis", "thesis best configuration (euclidean, fixed delta "
                  "0.2, Table 4.2)", _detector(THESIS_BEST)),
    Configuration("default", "default configuration (euclidean, KDE delta)",
                  _detector(DEFAULT), latency=True,
                  note=LATENCY_NOTE),
    Configuration("thesis_rules", "default configuration with the thesis's rules "
                  "(Alg. 1 by information gain, +-len/2 neighbourhood: skshapelet "
                  "0.1)", _detector({**DEFAULT, **THESIS_RULES}), latency=True),
    Configuration("timed", f"default configuration with event times for "
                  f"{TIMED_PER_LABEL} training episodes per label "
                  "(use_event_times=True)", _detector({"use_event_times": True}),
                  fit_labels=timed_labels,
                  ignore_warnings=(".*weak labels do not tell",)),
    Configuration("early", "low-latency mode: default configuration with the "
                  "early confirmation rule (suppression_window='early')",
                  _detector({"suppression_window": "early"}), latency=True),
    Configuration(
        "raw", "raw pipeline: GravityCompensator -> TaskFrameTransformer -> "
        "Downsampler -> default detector", _raw_pipeline, data="raw",
        full_only=True,
        # cut recordings start in contact; the calibration leaves them out
        # (and says so once per fold); the note says it once instead
        ignore_warnings=(".*left out of the calibration",),
        note="(GravityCompensator calibrates the payload from the first 0.5 s of "
        "every training episode and leaves out the recordings that start in "
        "contact, the cut halves)"),
]

#: Side-by-side tables, printed after the configurations' tables.
COMPARISONS = [
    Comparison("per label: thesis best vs default configuration",
               ("thesis", "default"), ("precision", "recall", "F1")),
    Comparison("per label: the thesis's rules vs skshapelet's (default "
               "configuration)", ("thesis_rules", "default"),
               ("precision", "recall", "F1")),
    Comparison("per label: weak labels only vs event times for "
               f"{TIMED_PER_LABEL} training episodes per label",
               ("default", "timed"), ("precision", "recall", "F1")),
    Comparison("F1 and median latency per label: +-len/2 (0.1), +-len (thesis "
               "Alg. 6, default) and the early rule", ("thesis_rules", "default",
                                                      "early"),
               ("F1", "latency [s]")),
    Comparison("F1 per label: raw pipeline vs task-frame data (default detector)",
               ("default", "raw"), ("F1",), difference=True),
]


@dataclass
class ConfigurationResult:
    """What :func:`run_configuration` returns."""

    configuration: Configuration
    report: object  # EventReport
    y_pred: list
    fit_times: list
    n_splits: int
    n_train: int  # training episodes per fold (median)
    elapsed: float
    last_estimator: object = field(default=None, repr=False)
    #: streamed events ``(label, time, distance, delay)`` of every episode
    #: (``Configuration.latency``), else None
    y_stream: list | None = field(default=None, repr=False)


#: The labels an AmbiguousLabelWarning names.
_AMBIGUOUS = re.compile(r"'([^']+)': \d+ distinct shapelet")


def _warn_once(found, n_splits) -> None:
    """Give the folds' warnings once per kind, saying in how many folds.

    ``found`` holds one list of ``(category, message)`` per fold. Ambiguous
    labels are summed up per label in one warning, in plain words and with
    the advice for the command line; any other message is given once (its
    numbers aside) with the count of folds.
    """
    ambiguous: dict[str, int] = {}
    others: dict[tuple, list] = {}
    for fold in found:
        seen = set()
        for category, message in fold:
            if issubclass(category, AmbiguousLabelWarning):
                for label in set(_AMBIGUOUS.findall(message)):
                    ambiguous[label] = ambiguous.get(label, 0) + 1
                continue
            key = (category, re.sub(r"\d+(\.\d+)?", "#", message))
            if key not in seen:
                seen.add(key)
                others.setdefault(key, [message, 0])[1] += 1
    if ambiguous:
        labels = ", ".join(f"{lab} ({n} of {n_splits} folds)"
                           for lab, n in sorted(ambiguous.items()))
        warnings.warn(
            f"weak labels do not tell which shape is the event for {labels}: "
            "another, distinct shapelet separates the episodes with the label "
            "from those without almost as well. The [timed] configuration shows "
            "what the times of a few events change; with your own data, give them "
            "in the labels file's 'time' column and fit with --param "
            "use_event_times=true", AmbiguousLabelWarning, stacklevel=2)
    for (category, _), (message, n) in others.items():
        suffix = f" (in {n} of {n_splits} folds)" if n_splits > 1 else ""
        warnings.warn(message + suffix, category, stacklevel=2)


def run_configuration(configuration, X, y, *, n_splits, random_state=0,
                      n_jobs=None, progress_out=None, show_progress=True):
    """Cross-validate one configuration and build its per-label report.

    Parameters
    ----------
    configuration : Configuration
    X, y : episodes and their timed events
    n_splits : int
    random_state : int, default=0
    n_jobs : int or None, default=None
    progress_out : file-like, default=sys.stderr
        Where the progress line of every fold goes.
    show_progress : bool, default=True

    Returns
    -------
    result : ConfigurationResult

    Examples
    --------
    >>> import io
    >>> from skshapelet.datasets import make_wiping_episodes
    >>> X, y = make_wiping_episodes(30, raw=False, random_state=0)
    >>> res = run_configuration(CONFIGURATIONS[0], X, y, n_splits=2,
    ...                         progress_out=io.StringIO())
    >>> res.n_splits, list(res.report.columns[:3])
    (2, ['label', '#', 'precision'])
    """
    from ..metrics import event_report

    t0 = time.perf_counter()
    est = configuration.make_estimator(random_state)
    progress = Progress(n_splits, f"{configuration.name}: {n_splits}-fold CV",
                        out=progress_out, enabled=show_progress, unit="folds")
    with warnings.catch_warnings():
        for pattern in configuration.ignore_warnings:
            warnings.filterwarnings("ignore", message=pattern)
        cv = cross_validate_events(
            est, X, y, cv=KFold(n_splits, shuffle=True, random_state=random_state),
            n_jobs=n_jobs, fit_labels=configuration.fit_labels, progress=progress,
            stream=configuration.latency)
        _warn_once(cv.warnings, n_splits)
    report = event_report(y, cv.y_pred, latency=cv.y_stream)
    n_train = int(round(len(X) * (n_splits - 1) / n_splits))
    return ConfigurationResult(configuration, report, cv.y_pred, cv.fit_times,
                               n_splits, n_train, time.perf_counter() - t0,
                               cv.last_estimator, cv.y_stream)


def side_by_side(reports, columns=("precision", "recall", "F1"), *,
                 difference=False):
    """Per-label columns of several event reports next to each other.

    Parameters
    ----------
    reports : dict of str to EventReport
        Name -> report (:func:`skshapelet.metrics.event_report`).
    columns : sequence of str
        Columns to take from every report.
    difference : bool, default=False
        With two reports, add the second minus the first under every column.

    Returns
    -------
    table : pandas.DataFrame
        Indexed by label (the union, in the first report's order, ``macro
        avg`` last); columns ``(column, name)`` pairs, the names side by side
        under every column (and ``difference``).

    Examples
    --------
    >>> from skshapelet.metrics import event_report
    >>> a = event_report([[("A", 1.0)]], [[("A", 1.2)]])
    >>> b = event_report([[("A", 1.0)]], [[]])
    >>> side_by_side({"a": a, "b": b}, ["F1"], difference=True)
                F1
                  a    b  difference
    label
    A           1.0  0.0        -1.0
    macro avg   1.0  0.0        -1.0
    """
    import pandas as pd

    names = list(reports)
    if difference and len(names) != 2:
        raise ValueError(f"difference needs two reports, got {len(names)}")
    frames = {n: pd.DataFrame(r).set_index("label") for n, r in reports.items()}
    labels = []
    for f in frames.values():
        labels += [lab for lab in f.index if lab not in labels and lab != "macro avg"]
    labels.append("macro avg")
    parts = {}
    for col in columns:
        for n in names:
            parts[(col, n)] = frames[n][col].reindex(labels)
        if difference and len(names) == 2:
            parts[(col, "difference")] = (parts[(col, names[1])]
                                          - parts[(col, names[0])])
    table = pd.DataFrame(parts, index=pd.Index(labels, name="label"))
    table.columns = pd.MultiIndex.from_tuples(table.columns)
    return table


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


def timing_loop(X, y, *, n_per_label=TIMED_PER_LABEL, random_state=0,
                test_share=1 / 3, params=None):
    """The few-timed-labels loop on one split: weak fit, suggestions, refit.

    Fits the default detector on the label sets of the training part, asks
    it which training episodes to time
    (:meth:`~skshapelet.WeakShapeletEventDetector.suggest_episodes_to_time`),
    gives their true times (the simulator's ground truth standing in for a
    user), refits with ``use_event_times=True`` and scores both models on the
    test part at dt_max 2 s and 0.5 s.

    Parameters
    ----------
    X, y : episodes and their timed events
    n_per_label : int, default=TIMED_PER_LABEL
    random_state : int, default=0
        Seeds the split and the fits.
    test_share : float, default=1/3
    params : dict, optional
        Detector parameters (default: the library defaults).

    Returns
    -------
    table : DataFrame
        Per label (and ``macro avg``): F1 at 2 s and 0.5 s before and after,
        the learned ``time_offset`` and its spread (s), and the number of
        timed training episodes that hold the label.
    suggestions : DataFrame
        The table of ``suggest_episodes_to_time`` (episode positions within
        the training part).

    ``tests/test_calibration.py`` runs it on a small simulation.
    """
    import pandas as pd

    from ..io import with_event_times
    from ..metrics import event_precision_recall_fscore

    rng = np.random.RandomState(random_state)
    order = rng.permutation(len(X))
    n_test = int(round(test_share * len(X)))
    test, train = np.sort(order[:n_test]), np.sort(order[n_test:])
    X_train, y_train = [X[i] for i in train], [y[i] for i in train]
    sets = [{label for label, *_ in ev} for ev in y_train]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        weak = WeakShapeletEventDetector(random_state=random_state,
                                         **(params or {})).fit(X_train, sets)
        suggestions = weak.suggest_episodes_to_time(X_train, sets,
                                                    n_per_label=n_per_label)
        picked = sorted(set(suggestions["episode"]))
        truth = pd.DataFrame([(i, lab, t) for i in picked for lab, t, *_ in
                              y_train[i]], columns=["episode", "label", "time"])
        timed = clone(weak).set_params(use_event_times=True).fit(
            X_train, with_event_times(sets, truth))
    y_test = [y[i] for i in test]
    labels = sorted(set(weak.classes_) | set(timed.classes_))
    cols = {}
    for name, model in (("weak", weak), ("timed", timed)):
        pred = list(model.predict_events([X[i] for i in test]))
        for dt in (2.0, 0.5):
            f1 = event_precision_recall_fscore(y_test, pred, dt_max=dt,
                                               labels=labels)[2]
            cols[f"F1 {dt:g} s {name}"] = list(f1) + [float(np.mean(f1))]
    shapes = timed.shapelets_
    cols["time_offset"] = [shapes[lab].time_offset if lab in shapes else np.nan
                           for lab in labels] + [np.nan]
    cols["spread"] = [shapes[lab].time_offset_spread if lab in shapes else np.nan
                      for lab in labels] + [np.nan]
    cols["timed episodes"] = [sum(lab in sets[i] for i in picked)
                              for lab in labels] + [len(picked)]
    table = pd.DataFrame(cols, index=pd.Index(labels + ["macro avg"],
                                              name="label"))
    return table, suggestions


def _print_timing_loop(X, y, out, random_state):
    t0 = time.perf_counter()
    table, suggestions = timing_loop(X, y, random_state=random_state)
    first = suggestions.drop_duplicates("episode")
    print(f"\n== a few timed labels: weak fit -> {len(first)} suggested training "
          f"episodes to time (at most {TIMED_PER_LABEL} per label) -> their "
          "true times -> refit with use_event_times=True (one split, 1/3 "
          f"held out; {time.perf_counter() - t0:.0f} s)", file=out)
    print(first.head(8)[["episode", "label", "why"]].to_string(index=False),
          file=out)
    if len(first) > 8:
        print(f"... and {len(first) - 8} more", file=out)
    print(table.to_string(float_format=lambda v: f"{v:.3f}", na_rep="-"),
          file=out)
    return table


def _print_result(result, out):
    c, times = result.configuration, result.fit_times
    print(f"\n== {result.n_splits}-fold CV, {c.title} [{c.name}]", file=out)
    print(f"fit time per fold: median {np.median(times):.2f} s "
          f"(min {np.min(times):.2f}, max {np.max(times):.2f}), "
          f"{len(times)} folds of {result.n_train} training episodes; "
          f"{format_seconds(result.elapsed)} in all", file=out)
    print(result.report, file=out)
    if c.note:
        print(c.note, file=out)
    last = result.last_estimator
    if c.name == "default" and last is not None:
        last = last.steps[-1][1] if hasattr(last, "steps") else last
        print("\n== will it work? the default configuration's label report "
              "(last fold; estimated from its training episodes alone, "
              "docs/will_it_work.md)", file=out)
        print(last.label_report().to_string(float_format=lambda v: f"{v:.2f}",
                                            na_rep="-"), file=out)


def _plan(selected, every, n_episodes, n_splits, full, origins):
    n_train = int(round(n_episodes * (n_splits - 1) / n_splits))
    lines = [f"skshapelet demo ({'full' if full else 'quick'} run): {n_splits}-fold "
             f"CV on all {n_episodes} simulated wiping episodes (every model "
             f"trained on {n_train}, scored on the episodes it did not see) of:"]
    lines += [f"  {c.name:8s} {c.title}" for c in selected]
    if origins:
        lines.append("  and where the default configuration's shapelets come from")
    if not full:
        rest = [c.name for c in every if c not in selected]
        n_full = int(round(n_episodes * (FULL_SPLITS - 1) / FULL_SPLITS))
        names = [c.name for c in every]
        listed = (", ".join(names[:-1]) + " and " + names[-1] if len(names) > 1
                  else names[0])
        lines.append(
            f"`skshapelet demo --full` runs the whole thesis comparison: "
            f"{FULL_SPLITS}-fold CV (every model trained on {n_full} episodes, "
            f"thesis §4.1) of {listed}, and where the shapelets come from"
            + (f" (this run skips {', '.join(rest)})" if rest else "") + ".")
    return "\n".join(lines)


def _full_estimate(results, n_episodes):
    """Seconds a 10-fold run of the configurations in ``results`` would take.

    Every fold of this run is scaled to a 10-fold training set, once linearly
    and once quadratically in the training episodes (fit time grows between
    the two), which gives a range.
    """
    n_full = n_episodes * (FULL_SPLITS - 1) / FULL_SPLITS
    low = high = 0.0
    for r in results.values():
        per_fold = r.elapsed / r.n_splits
        ratio = n_full / max(r.n_train, 1)
        low += per_fold * ratio * FULL_SPLITS
        high += per_fold * ratio ** 2 * FULL_SPLITS
    return low, high


@dataclass(frozen=True)
class DemoOptions:
    """The options of :func:`run_demo` (each is documented there)."""

    full: bool = False
    n_episodes: int = 520
    n_splits: int | None = None
    raw_pipeline: bool | None = None
    configurations: list | None = None
    comparisons: list | None = None
    origins: bool | None = None
    plots: str | None = None
    n_jobs: int | None = None
    random_state: int = 0
    out: object = None
    progress_out: object = None
    show_progress: bool = True


def run_demo(options: DemoOptions | None = None, /, **changes):
    """Run the main job on the embedded simulated wiping data.

    Simulates ``n_episodes`` wiping episodes and cross-validates every
    configuration (:data:`CONFIGURATIONS`: the thesis best configuration,
    euclidean with a fixed delta of 0.2, Table 4.2; the default configuration,
    KDE-delta; with ``full`` also the raw-sensor pipeline, 500 Hz sensor frame
    -> GravityCompensator -> TaskFrameTransformer -> Downsampler -> default
    detector), printing a per-label report like thesis Table 4.2 with the fit
    times after each, then the side-by-side tables of :data:`COMPARISONS`.
    Every fold prints a progress line with an ETA to ``progress_out``.

    Parameters
    ----------
    options : DemoOptions, optional
        The options below as one record (default: all defaults).
    **changes
        Options that replace those of ``options``:

    full : bool, default=False
        The whole thesis comparison: :data:`FULL_SPLITS`-fold CV of every
        configuration and the shapelets' origins. Default: the quick run,
        :data:`QUICK_SPLITS`-fold CV of the configurations not marked
        ``full_only`` (still on all episodes).
    n_episodes : int, default=520
    n_splits : int or None, default=None
        Folds (None: :data:`QUICK_SPLITS`, or :data:`FULL_SPLITS` with
        ``full``).
    raw_pipeline : bool or None, default=None
        Run (True) or skip (False) the configurations on raw data; None:
        only with ``full``.
    configurations : list of Configuration, optional
        Default :data:`CONFIGURATIONS`.
    comparisons : list of Comparison, optional
        Default :data:`COMPARISONS`.
    origins : bool or None, default=None
        Print :func:`shapelet_origins` of the default configuration fitted
        on all episodes (None: only with ``full``).
    plots : str or None, default=None
        Directory to save figures into (needs matplotlib): the shapelets and
        detections of the model fitted for the origins, or else of the last
        fold's model of the first configuration on the task-frame data; the
        report, time offsets and label confusion of the out-of-fold
        predictions of the default configuration (else of that first one).
    n_jobs : int or None, default=None
        Folds in parallel (see :mod:`skshapelet.core._parallel`).
    random_state : int, default=0
    out : file-like, default=sys.stdout
        The reports.
    progress_out : file-like, default=sys.stderr
        The progress lines.
    show_progress : bool, default=True

    Returns
    -------
    reports : dict of str to EventReport
        By configuration name; also ``"origins"`` when computed.
    """
    opts = replace(options or DemoOptions(), **changes)
    out = sys.stdout if opts.out is None else opts.out
    t_start = time.perf_counter()
    every = CONFIGURATIONS if opts.configurations is None else list(
        opts.configurations)
    selected = [c for c in every if opts.full or not c.full_only]
    if opts.raw_pipeline is not None:
        selected = [c for c in every
                    if (c.data == "raw" and opts.raw_pipeline)
                    or (c.data != "raw" and c in selected)]
    n_splits = (FULL_SPLITS if opts.full else QUICK_SPLITS) if opts.n_splits is \
        None else int(opts.n_splits)
    origins = opts.full if opts.origins is None else bool(opts.origins)
    print(_plan(selected, every, opts.n_episodes, n_splits, opts.full, origins),
          file=out, flush=True)
    print(TERMS, file=out, flush=True)
    dataset = _Datasets(opts.n_episodes, opts.random_state, out)
    results = {}
    for c in selected:
        X, y = dataset(c.data)
        results[c.name] = run_configuration(
            c, X, y, n_splits=n_splits, random_state=opts.random_state,
            n_jobs=opts.n_jobs, progress_out=opts.progress_out,
            show_progress=opts.show_progress)
        _print_result(results[c.name], out)
        out.flush()
    _print_comparisons(COMPARISONS if opts.comparisons is None
                       else opts.comparisons, results, n_splits, out)
    reports = {name: r.report for name, r in results.items()}
    model = None
    if origins:
        X, y = dataset("task")
        model = WeakShapeletEventDetector(random_state=opts.random_state,
                                          **DEFAULT).fit(X, y)
        reports["origins"] = shapelet_origins(model, X, y)
        print("\n== where the default configuration's shapelets come from (fit on "
              "all episodes): the nearest true event of the source episode",
              file=out)
        print(reports["origins"].to_string(float_format=lambda v: f"{v:.2f}"),
              file=out)
    if opts.plots:
        _save_plots(model, results, dataset, opts.plots, out)
    _print_end(time.perf_counter() - t_start, results, opts, out)
    return reports


class _Datasets:
    """The simulated data sets of a demo run, each made once when first asked for."""

    def __init__(self, n_episodes, random_state, out):
        self.n_episodes, self.random_state, self.out = n_episodes, random_state, out
        self.data = {}

    def __call__(self, key):
        if key not in self.data:
            t0 = time.perf_counter()
            self.data[key] = DATASETS[key].load(self.n_episodes, self.random_state)
            n_events = sum(len(e) for e in self.data[key][1])
            print(f"\nsimulated {len(self.data[key][0])} "
                  f"{DATASETS[key].description} with {n_events} events in "
                  f"{time.perf_counter() - t0:.1f} s", file=self.out, flush=True)
        return self.data[key]


def _print_comparisons(comparisons, results, n_splits, out):
    """The side-by-side table of every comparison whose configurations ran."""
    for comp in comparisons:
        if all(n in results for n in comp.names):
            table = side_by_side({n: results[n].report for n in comp.names},
                                 comp.columns, difference=comp.difference)
            print(f"\n== {comp.title} ({n_splits}-fold CV)", file=out)
            print(table.to_string(float_format=lambda v: f"{v:.3f}",
                                  na_rep="-"), file=out)


def _save_plots(model, results, dataset, folder, out):
    """The demo's figures (see ``plots`` of :func:`run_demo`)."""
    from ._demo_plots import save_demo_plots

    task = [r for r in results.values() if r.configuration.data == "task"]
    if model is None and task:
        model = task[0].last_estimator
    if model is None:
        print("\nno figures: no configuration ran on the task-frame data",
              file=out)
        return
    X, y = dataset("task")
    # report, offsets and confusion of out-of-fold predictions
    y_pred = next((r.y_pred for r in task if r.configuration.name ==
                   "default"), task[0].y_pred if task else None)
    paths = save_demo_plots(model, X, y, folder, y_pred=y_pred)
    print(f"\nsaved {len(paths)} figures to {folder}", file=out)


def _print_end(elapsed, results, opts, out):
    """The run's time and, for a quick run, the estimate of ``--full``."""
    print(f"\ndemo finished in {format_seconds(elapsed)}", file=out, end="")
    task_results = {n: r for n, r in results.items()
                    if r.configuration.data == "task"}
    if not opts.full and task_results:
        low, high = _full_estimate(task_results, opts.n_episodes)
        print(f"; `skshapelet demo --full` takes {format_seconds(low)} to "
              f"{format_seconds(high)} here for {', '.join(task_results)} alone "
              f"(this run's fold times scaled to {FULL_SPLITS} folds of "
              f"{FULL_SPLITS - 1}/{FULL_SPLITS} of the episodes, linearly and "
              "quadratically), plus the rest", file=out, end="")
    print(file=out, flush=True)


def _positive_int(text):
    """An argparse type: a positive integer (a usage error otherwise)."""
    import argparse

    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected a positive integer, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be positive, got {text!r}")
    return value


def add_demo_arguments(parser):
    """Add the ``skshapelet demo`` options to an argparse (sub)parser."""
    parser.add_argument(
        "--full", action="store_true",
        help=f"the whole thesis comparison: {FULL_SPLITS}-fold CV of every "
        "configuration, the raw-sensor pipeline and the shapelets' origins "
        f"(default: a quick {QUICK_SPLITS}-fold CV of the configurations on the "
        f"task-frame data, {QUICK_TIME_NOTE})")
    parser.add_argument("--n-episodes", type=_positive_int, default=520,
                        help="simulated episodes (default: 520, as the thesis)")
    parser.add_argument("--folds", type=_positive_int, default=None,
                        help=f"CV folds (default: {QUICK_SPLITS}, or "
                        f"{FULL_SPLITS} with --full)")
    raw = parser.add_mutually_exclusive_group()
    raw.add_argument("--raw", dest="raw", action="store_true", default=None,
                     help="also run the raw-sensor pipeline (on by --full)")
    raw.add_argument("--no-raw", dest="raw", action="store_false",
                     help="skip the raw-sensor pipeline")
    parser.add_argument("--plots", metavar="DIR", help="save figures into DIR")
    parser.add_argument("--n-jobs", type=int, default=-1,
                        help="CV folds in parallel, on idle cores only (default: "
                        "-1, every idle core; 1: one fold after another)")
    parser.add_argument("--random-state", type=int, default=0,
                        help="seed of the simulation, the splits and the fits")
    parser.add_argument("--no-progress", action="store_true",
                        help="no progress lines on stderr")
    parser.add_argument("--no-timing", dest="timing", action="store_false",
                        default=None,
                        help="skip the few-timed-labels loop (weak fit, "
                        "suggested episodes to time, refit)")
    return parser


def run_demo_from_args(args) -> int:
    """Run :func:`run_demo` with the options of :func:`add_demo_arguments`.

    Then, unless ``--no-timing``, the few-timed-labels loop
    (:func:`timing_loop`) on the same simulated task-frame episodes.
    """
    run_demo(full=args.full, n_episodes=args.n_episodes, n_splits=args.folds,
             raw_pipeline=args.raw, plots=args.plots, n_jobs=args.n_jobs,
             random_state=args.random_state, show_progress=not args.no_progress)
    if getattr(args, "timing", None) is not False:
        X, y = DATASETS["task"].load(args.n_episodes, args.random_state)
        _print_timing_loop(X, y, sys.stdout, args.random_state)
        sys.stdout.flush()
    return 0


def main(argv=None) -> int:
    """``python -m skshapelet.cli._demo [options]``: the demo alone."""
    import argparse

    parser = argparse.ArgumentParser(prog="python -m skshapelet.cli._demo",
                                     description=__doc__.splitlines()[0])
    return run_demo_from_args(add_demo_arguments(parser).parse_args(argv))


if __name__ == "__main__":
    sys.exit(main())
