"""The demo's figures: every plot of a fitted model on a data set, as PNG files.

``skshapelet demo --plots DIR`` calls :func:`save_demo_plots`, public as
:func:`skshapelet.plotting.save_demo_plots`. It predicts, picks the episodes to
show and draws them with the functions of :mod:`skshapelet.plotting`, which it
imports when called (matplotlib is optional).
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from ..core._data import check_labels

__all__ = ["save_demo_plots"]


def _file_label(label):
    return "".join(c if c.isalnum() or c in "-_" else "_" for c in str(label))


def save_demo_plots(detector, X, y, directory, *, y_pred=None, dpi=110):
    """Write the plots of a fitted model on a data set as PNG files.

    Writes ``shapelets.png``; ``detection.png`` (all labels on the episode
    with the most distinct labelled events); ``detection_<label>.png`` (each
    label on the first episode holding it, or an episode where it was
    detected); ``feature_space_<label>.png`` for every label; and, when ``y``
    has the timed form, ``event_report.png``, ``time_offsets.png`` and
    ``label_confusion.png`` (of ``y_pred``). ``skshapelet demo --plots DIR``
    calls this function; it lives with the demo (``skshapelet/cli/_demo_plots.py``)
    and is public as :func:`skshapelet.plotting.save_demo_plots`.

    Parameters
    ----------
    detector : WeakShapeletEventDetector or Pipeline
        A fitted detector or Pipeline ending in one.
    X : list of DataFrame, list of ndarray or ndarray
        Episodes to draw, e.g. a test set.
    y : sequence of label sets or of timed event lists
        Their labels. Timed labels are drawn in the detection plots and give
        the event report.
    directory : str or path-like
        Output folder; created if needed. Existing files are overwritten.
    y_pred : sequence of event lists, optional
        The events the report, time offsets and label confusion are made of,
        and that pick the episode of a label never labelled in ``y``:
        ``detector.predict_events(X)`` by default, or e.g. out-of-fold
        predictions of a cross-validation. The detection plots always draw
        ``detector``'s own detections.
    dpi : int, default=110
        Resolution of the PNG files.

    Returns
    -------
    paths : list of pathlib.Path
        The files written, in the order above.
    """
    from ..plotting import (
        _draw_feature_space,
        _pyplot,
        _split_model,
        plot_detection,
        plot_event_report,
        plot_label_confusion,
        plot_shapelets,
        plot_time_offsets,
    )

    plt = _pyplot()
    _, det = _split_model(detector)
    out = Path(os.fspath(directory))
    out.mkdir(parents=True, exist_ok=True)
    labels = check_labels(y, len(X))
    timed = labels.events
    if y_pred is None and (timed is not None or len(det.classes_)):
        y_pred = detector.predict(X)  # the events, for a Pipeline too
    paths = []

    def save(fig, name):
        path = out / name
        fig.savefig(path, dpi=dpi)
        plt.close(fig)
        paths.append(path)

    save(plot_shapelets(detector), "shapelets.png")
    if len(X):
        richest = int(np.argmax([len(st) for st in labels.sets]))
        save(plot_detection(detector, X[richest],
                            events=None if timed is None else timed[richest]),
             "detection.png")
        for lab in det.classes_:
            with_label = [i for i, st in enumerate(labels.sets) if lab in st]
            detected = [i for i, ev in enumerate(y_pred)
                        if any(e[0] == lab for e in ev)]
            pick = (with_label or detected or [richest])[0]
            save(plot_detection(detector, X[pick], label=lab,
                                events=None if timed is None else timed[pick]),
                 f"detection_{_file_label(lab)}.png")
    if len(det.classes_):
        distances = np.asarray(detector.transform(X))
        for lab in det.classes_:
            save(_draw_feature_space(plt, det, det.shapelets_[lab], distances,
                                     labels.sets, 0, None),
                 f"feature_space_{_file_label(lab)}.png")
    if timed is not None:
        from ..metrics import event_report

        report = event_report(list(timed), list(y_pred))
        save(plot_event_report(report, title="Event detection report "
                               "(Δt_max = 2 s)"), "event_report.png")
        if any(len(ev) for ev in timed):
            save(plot_time_offsets(list(timed), list(y_pred)), "time_offsets.png")
        save(plot_label_confusion(list(timed), list(y_pred)),
             "label_confusion.png")
    return paths
