"""Plots of learned shapelets, detections, reports and feature spaces.

Each function returns a :class:`matplotlib.figure.Figure` and draws what the
thesis shows for its method:

- :func:`plot_shapelets`: every label's shapelet on its channels (thesis
  Fig. 4.9);
- :func:`plot_detection`: an episode's signal, the distance series
  ``min(delta, distance)`` of Alg. 6 with the delta line, and the detected and
  labelled events (thesis Fig. 3.14);
- :func:`plot_event_report`: per-label precision, recall and F1 bars of a
  :func:`skshapelet.metrics.event_report` table (thesis Table 4.2);
- :func:`plot_time_offsets`: per label, a histogram of the time offsets
  (predicted minus labelled time) of the matched events;
- :func:`plot_label_confusion` (counts from
  :func:`skshapelet.metrics.label_confusion`): which
  label fires where another one is labelled;
- :func:`plot_feature_space`: the one-dimensional best-match-distance feature
  space of one shapelet with its delta, episodes with and without the label in
  two colours (thesis Fig. 3.7);
- :func:`save_demo_plots`: all of them as PNG files (the demo's figures,
  defined with the demo in ``skshapelet/cli/_demo_plots.py``).

matplotlib is an optional dependency (``pip install skshapelet[plot]``); it
is imported when a function is called, never when this module is imported.
Figures are made with :mod:`matplotlib.pyplot`, so they show with
``plt.show()`` or inline in notebooks; close them with ``plt.close(fig)`` when
making many.
"""

from __future__ import annotations

import numpy as np

# the demo's figures (they live with the demo), public here as before
from .cli._demo_plots import save_demo_plots
from .core._data import check_labels
from .core._distance import distance_profile
from .detect._minima import detect_events, event_time, shapelet_window

# a metric (skshapelet.metrics.label_confusion), importable from here as before
from .metrics._confusion import NO_EVENT, label_confusion  # noqa: F401

__all__ = [
    "plot_alternatives",
    "plot_detection",
    "plot_event_report",
    "plot_feature_space",
    "plot_label_confusion",
    "plot_shapelets",
    "plot_time_offsets",
    "save_demo_plots",
]

#: Colours of the labelled-events class and of the others (thesis Fig. 3.7:
#: red = with the label, blue = without).
WITH_LABEL_COLOR = "tab:red"
WITHOUT_LABEL_COLOR = "tab:blue"
#: Detected events (solid lines, triangles) and labelled events (dotted lines);
#: neither colour is one of the channel colours.
DETECTED_COLOR = "black"
TRUE_EVENT_COLOR = "#e6007e"
#: Shading of the windows a shapelet matched (a detection) on the signal.
MATCH_COLOR = "gold"
#: Units of the channels by name prefix (forces in N, torques in N m).
CHANNEL_UNITS = {"f": "N", "t": "N m"}
#: Quantity names of :data:`CHANNEL_UNITS`, for the axis labels.
UNIT_QUANTITIES = {"N": "force", "N m": "torque"}


def channel_unit(name):
    """The unit of a channel from its name: ``"N"`` for ``f*``, ``"N m"`` for ``t*``.

    Names of other channels (e.g. ``qx``) and numpy-input names (``"0"``)
    have no unit, ``""``.

    Examples
    --------
    >>> channel_unit("fz"), channel_unit("tx"), channel_unit("qw")
    ('N', 'N m', '')
    """
    name = str(name)
    if len(name) == 2 and name[0] in CHANNEL_UNITS and name[1] in "xyz":
        return CHANNEL_UNITS[name[0]]
    return ""


def _channel_label(name):
    unit = channel_unit(name)
    return f"{name} [{unit}]" if unit else str(name)


def _signal_ylabel(channels):
    """``force [N]``, ``torque [N m]``, both, or ``signal``."""
    units = list(dict.fromkeys(u for u in map(channel_unit, channels) if u))
    if not units:
        return "signal"
    return " / ".join(f"{UNIT_QUANTITIES[u]} [{u}]" for u in units)


def _pyplot():
    """Import :mod:`matplotlib.pyplot` or explain how to install it."""
    try:
        import matplotlib.pyplot as plt
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError(
            "skshapelet.plotting needs matplotlib, which is not installed; "
            "install it with: pip install skshapelet[plot]  "
            "(or pip install matplotlib)"
        ) from exc
    return plt


def _split_model(model):
    """Return ``(preprocessing, detector)`` of a detector or a Pipeline.

    ``preprocessing`` is None for a bare detector, else the Pipeline without
    its last step.
    """
    from sklearn.pipeline import Pipeline
    from sklearn.utils.validation import check_is_fitted

    from .detect._detector import WeakShapeletEventDetector

    pre = None
    detector = model
    if isinstance(model, Pipeline):
        detector = model.steps[-1][1]
        pre = model[:-1] if len(model.steps) > 1 else None
    if not isinstance(detector, WeakShapeletEventDetector):
        raise TypeError(
            "expected a fitted WeakShapeletEventDetector or a Pipeline ending in "
            f"one, got {type(detector).__name__}"
        )
    check_is_fitted(detector, "shapelets_")
    return pre, detector


def _check_label(detector, label):
    if label not in detector.shapelets_:
        learned = list(detector.classes_)
        skipped = getattr(detector, "skipped_labels_", {})
        why = f" (skipped at fit: {skipped[label]})" if label in skipped else ""
        raise ValueError(
            f"no shapelet was learned for label {label!r}{why}; learned labels: "
            f"{learned}"
        )
    return detector.shapelets_[label]


def _channel_colors(channels):
    """One fixed colour per channel name, the same in every panel."""
    palette = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple",
               "tab:brown", "tab:pink", "tab:gray", "tab:olive", "tab:cyan"]
    return {c: palette[i % len(palette)] for i, c in enumerate(channels)}


def _episode_for_detector(pre, detector, episode):
    """Validate one episode (after the pipeline's preprocessing) for the detector.

    Returns ``(values, times)`` in the detector's channel order.
    """
    X = [episode]
    if isinstance(episode, np.ndarray) and episode.ndim == 3:
        if episode.shape[0] != 1:
            raise ValueError(
                "plot_detection draws one episode: pass a DataFrame, a 2-D array "
                f"(n_samples, n_channels) or X[i], got an array of shape "
                f"{episode.shape}"
            )
        X = episode
    if pre is not None:
        X = pre.transform(X)
    # as predict_events sees it: validated, rate-checked, at the working rate
    return detector.detection_input(X)[0]


def _distance_series(detector, shapelet, values):
    """The distances of Alg. 6, computed exactly as ``predict_events`` does."""
    idx = list(shapelet.channel_indices)
    norm = detector.normalizer_
    return distance_profile(values, idx, shapelet.values, norm.p,
                            np.asarray(norm.sigma_min)[idx], detector.metric)


def _true_events(events, label=None):
    """``(label, time)`` pairs of one episode's labelled events."""
    if events is None:
        return []
    out = []
    for e in events:
        if isinstance(e, str):
            raise TypeError(
                "events must be the timed labels of the episode, a list of "
                f"(label, time) pairs, got the string {e!r}"
            )
        lab, t = str(e[0]), float(e[1])
        if label is None or lab == label:
            out.append((lab, t))
    return out


# ------------------------------------------------------------------ shapelets


def plot_shapelets(detector, *, labels=None, n_cols=None, figsize=None):
    """Plot every learned shapelet on its channels (thesis Fig. 4.9).

    One panel per label shows the n_p-normalised shapelet values against time
    from the shapelet's start, one line per channel; a channel keeps its colour
    in every panel. Panel titles give the label, delta, the information gain
    and the training episode the shapelet was cut from.

    Parameters
    ----------
    detector : WeakShapeletEventDetector or Pipeline
        A fitted detector, or a fitted Pipeline ending in one.
    labels : list of str, optional
        Labels to draw, in this order; default all of ``classes_``.
    n_cols : int, optional
        Panels per row; default up to 5.
    figsize : tuple of float, optional
        Figure size in inches; default scales with the number of panels.

    Returns
    -------
    fig : matplotlib.figure.Figure

    See Also
    --------
    plot_detection : A shapelet at work on one episode.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import numpy as np
    >>> from skshapelet import WeakShapeletEventDetector
    >>> from skshapelet.plotting import plot_shapelets
    >>> rng = np.random.RandomState(0)
    >>> X = [rng.normal(0, 0.05, (80, 1)) for _ in range(10)]
    >>> for x in X[::2]:
    ...     x[30:40, 0] += np.hanning(10)
    >>> y = [{"bump"} if i % 2 == 0 else set() for i in range(10)]
    >>> det = WeakShapeletEventDetector(max_length=10, n_lengths=1,
    ...                                 sigma_min=0.2, random_state=0).fit(X, y)
    >>> fig = plot_shapelets(det)
    >>> [ax.get_title().splitlines()[0] for ax in fig.axes]
    ['bump']
    """
    plt = _pyplot()
    _, det = _split_model(detector)
    labels = list(det.classes_) if labels is None else list(labels)
    shapelets = [_check_label(det, lab) for lab in labels]
    if not shapelets:
        raise ValueError("the detector learned no shapelet; nothing to plot")
    n = len(shapelets)
    n_cols = min(n, 5) if n_cols is None else max(1, int(n_cols))
    n_rows = -(-n // n_cols)
    if figsize is None:
        figsize = (3.0 * n_cols, 2.6 * n_rows + 0.6)
    fig, axes = plt.subplots(n_rows, n_cols, figsize=figsize, squeeze=False,
                             sharey=True)
    colors = _channel_colors(list(det.feature_names_in_))
    rate = float(getattr(det, "sampling_rate_", det.sampling_rate))
    used = []
    for ax, s in zip(axes.flat, shapelets):
        t = np.arange(s.length) / rate
        for j, ch in enumerate(s.channels):
            ax.plot(t, s.values[:, j], color=colors[ch], lw=1.6, label=ch)
            if ch not in used:
                used.append(ch)
        ax.axhline(0.0, color="0.8", lw=0.8, zorder=0)
        ax.set_title(
            f"{s.label}\nδ={s.delta:.3g}  IG={s.info_gain:.3g}  "
            f"ep. {s.source_episode}", fontsize=9)
        ax.set_xlabel("time from shapelet start [s]", fontsize=8)
        ax.tick_params(labelsize=8)
        ax.grid(alpha=0.3)
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    for ax in axes[:, 0]:
        ax.set_ylabel("normalised value", fontsize=8)
    order = [c for c in det.feature_names_in_ if c in used]
    handles = [plt.Line2D([], [], color=colors[c], lw=2) for c in order]
    fig.legend(handles, order, loc="lower center", ncol=len(order), fontsize=9,
               frameon=False)
    fig.suptitle(f"Learned shapelets ({det.metric} distance)", fontsize=11)
    fig.tight_layout(rect=(0, 0.07, 1, 0.96))
    return fig


# ------------------------------------------------------------------ detection


def _plot_detection_one(plt, det, s, values, times, events, figsize):
    """Three panels for one label: signal, shapelet, distance series."""
    colors = _channel_colors(list(det.feature_names_in_))
    profile = _distance_series(det, s, values)
    fig, (ax_sig, ax_shp, ax_dist) = plt.subplots(
        3, 1, figsize=figsize or (9.0, 7.0),
        gridspec_kw={"height_ratios": [3, 1.6, 2]})
    for j, ch in enumerate(s.channels):
        ax_sig.plot(times, values[:, s.channel_indices[j]], color=colors[ch],
                    lw=1.0, label=_channel_label(ch))
    ax_sig.set_ylabel(_signal_ylabel(s.channels))
    ax_sig.set_title(f"{s.label}: shapelet channels, matches shaded",
                     loc="left", fontsize=10)
    rate = float(getattr(det, "sampling_rate_", det.sampling_rate))
    ts = np.arange(s.length) / rate
    for j, ch in enumerate(s.channels):
        ax_shp.plot(ts, s.values[:, j], color=colors[ch], lw=1.6, label=ch)
    ax_shp.set_title(f"shapelet ({s.length} samples, {s.length / rate:.2g} s)",
                     loc="left", fontsize=9)
    ax_shp.set_xlabel("time from shapelet start [s]", fontsize=8)
    ax_shp.set_ylabel("normalised")
    ax_shp.legend(fontsize=8, loc="lower right", bbox_to_anchor=(1.0, 1.0),
                  ncol=len(s.channels), frameon=False)
    true = _true_events(events, s.label)
    if profile.size:
        starts = np.arange(profile.size)
        mid = np.atleast_1d(event_time(times, starts, s.length))
        clipped = np.minimum(profile, s.delta)
        ax_dist.plot(mid, profile, color="0.75", lw=0.8, label="distance")
        ax_dist.plot(mid, clipped, color="tab:blue", lw=1.2,
                     label="min(δ, distance)")
        found = detect_events(profile, s.delta, s.length,
                              shapelet_window(det.suppression_window, s))
        ax_dist.plot(mid[found], profile[found], "v", color=DETECTED_COLOR,
                     ms=8, label="detected")
        for t in mid[found]:
            ax_sig.axvline(t, color=DETECTED_COLOR, lw=1.2)
        _draw_matches(ax_sig, s, values, times, found, colors)
        ax_dist.set_xlim(times[0], times[-1])
    else:
        ax_dist.text(0.5, 0.5, "episode shorter than the shapelet",
                     ha="center", va="center", transform=ax_dist.transAxes)
    ax_dist.axhline(s.delta, color="tab:red", ls="--", lw=1.0,
                    label=f"δ = {s.delta:.3g}")
    for k, (_, t) in enumerate(true):
        for ax in (ax_sig, ax_dist):
            ax.axvline(t, color=TRUE_EVENT_COLOR, ls=":", lw=1.2,
                       label="labelled" if (k == 0 and ax is ax_dist) else None)
    ax_dist.set_ylim(0, max(1.05 * s.delta, min(2.0, float(np.max(profile))
                                                 if profile.size else 1.0)))
    ax_dist.set_xlabel("time [s] (distance drawn at the window's middle)")
    ax_dist.set_ylabel("distance")
    ax_dist.set_title("distance series (Alg. 6)", loc="left", fontsize=9)
    # inside the panel, so that it never covers the title above it
    ax_dist.legend(fontsize=7, loc="upper right", ncol=3, framealpha=0.85)
    ax_sig.legend(fontsize=8, loc="lower right", bbox_to_anchor=(1.0, 1.0),
                  ncol=len(s.channels) + 1, frameon=False)
    ax_sig.set_xlim(times[0], times[-1])
    for ax in (ax_sig, ax_dist):
        ax.grid(alpha=0.3)
    fig.tight_layout()
    return fig


def _draw_matches(ax, s, values, times, starts, colors):
    """Shade every matched window on the signal and redraw it boldly."""
    for k, start in enumerate(np.asarray(starts, dtype=int)):
        stop = min(start + s.length, len(times))
        ax.axvspan(times[start], times[stop - 1], color=MATCH_COLOR, alpha=0.3,
                   lw=0, label="matched window" if k == 0 else None)
        for j, ch in enumerate(s.channels):
            ax.plot(times[start:stop], values[start:stop, s.channel_indices[j]],
                    color=colors[ch], lw=2.4)


def _plot_detection_all(plt, det, values, times, events, figsize):
    """Signal panel plus one distance panel per label."""
    labels = list(det.classes_)
    n = len(labels)
    fig, axes = plt.subplots(
        n + 1, 1, sharex=True, figsize=figsize or (9.0, 2.2 + 0.9 * n),
        gridspec_kw={"height_ratios": [3] + [1] * n})
    colors = _channel_colors(list(det.feature_names_in_))
    ax_sig = axes[0]
    for j, ch in enumerate(det.feature_names_in_):
        ax_sig.plot(times, values[:, j], color=colors[ch], lw=0.9,
                    label=_channel_label(ch))
    ax_sig.set_ylabel(_signal_ylabel(det.feature_names_in_))
    # the title above the figure, the channel legend above the signal: apart
    fig.suptitle("detected (solid, ▼) and labelled (dotted) events; distance "
                 "per label below, δ dashed", x=0.01, ha="left", fontsize=10)
    ax_sig.legend(fontsize=7, loc="lower right", bbox_to_anchor=(1.0, 1.0),
                  ncol=len(det.feature_names_in_), frameon=False)
    ax_sig.grid(alpha=0.3)
    for ax, lab in zip(axes[1:], labels):
        s = det.shapelets_[lab]
        profile = _distance_series(det, s, values)
        if profile.size:
            mid = np.atleast_1d(event_time(times, np.arange(profile.size),
                                           s.length))
            # the whole distance series (clipped at delta it sat flat there)
            ax.plot(mid, profile, color="tab:blue", lw=1.0)
            ax.fill_between(mid, profile, s.delta, where=profile < s.delta,
                            color="tab:blue", alpha=0.2, lw=0)
            found = detect_events(profile, s.delta, s.length,
                                  shapelet_window(det.suppression_window, s))
            ax.plot(mid[found], profile[found], "v", color=DETECTED_COLOR, ms=6)
            for t in mid[found]:
                ax_sig.axvline(t, color=DETECTED_COLOR, lw=1.0, alpha=0.8)
                ax_sig.text(t, 1.0, f" {lab}", rotation=90, va="top", ha="right",
                            fontsize=6, transform=ax_sig.get_xaxis_transform())
        ax.axhline(s.delta, color="tab:red", ls="--", lw=0.8)
        for _, t in _true_events(events, lab):
            ax.axvline(t, color=TRUE_EVENT_COLOR, ls=":", lw=1.2)
            ax_sig.axvline(t, color=TRUE_EVENT_COLOR, ls=":", lw=1.0)
        top = (float(np.percentile(profile, 99)) if profile.size else s.delta)
        ax.set_ylim(0, max(1.15 * s.delta, min(2.0, 1.05 * top)))
        ax.set_yticks([0, s.delta])
        ax.set_yticklabels(["0", f"δ {s.delta:.2g}"])
        ax.tick_params(labelsize=7)
        ax.set_ylabel(lab, rotation=0, ha="right", va="center", fontsize=8)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("time [s]")
    axes[-1].set_xlim(times[0], times[-1])
    fig.tight_layout(h_pad=0.3, rect=(0, 0, 1, 0.97))
    return fig


def plot_detection(detector, episode, label=None, events=None, *, figsize=None):
    """Plot detection on one episode (thesis Fig. 3.14, Alg. 6).

    The distance of the shapelet to every window of the episode is computed
    exactly as :meth:`~skshapelet.WeakShapeletEventDetector.predict_events`
    does, and drawn at each window's middle time (start + length / 2, the time
    detection reports), so a relative minimum of ``min(delta, distance)``
    lines up with its detected event.

    Parameters
    ----------
    detector : WeakShapeletEventDetector or Pipeline
        A fitted detector, or a fitted Pipeline ending in one; a Pipeline's
        preprocessing steps are applied to ``episode`` first and the signal
        is drawn as the detector sees it.
    episode : DataFrame or ndarray of shape (n_samples, n_channels)
        One episode, e.g. ``X[i]``.
    label : str, optional
        Draw this label in three panels like Fig. 3.14: the episode's channels
        of the shapelet (in N and N m for F/T channels) with every matched
        window shaded and drawn boldly, the shapelet, and the distance series
        with delta.
        None draws all channels and one distance panel per learned label.
    events : list of (label, time), optional
        The episode's labelled events (timed form), drawn as dotted lines.

    figsize : tuple of float, optional
        Figure size in inches.

    Returns
    -------
    fig : matplotlib.figure.Figure

    See Also
    --------
    plot_shapelets : All learned shapelets.
    skshapelet.WeakShapeletEventDetector.predict_events : The detections drawn.
    """
    plt = _pyplot()
    pre, det = _split_model(detector)
    values, times = _episode_for_detector(pre, det, episode)
    if label is None:
        if not len(det.classes_):
            raise ValueError("the detector learned no shapelet; nothing to plot")
        return _plot_detection_all(plt, det, values, times, events, figsize)
    s = _check_label(det, label)
    return _plot_detection_one(plt, det, s, values, times, events, figsize)


def plot_alternatives(detector, episode, label, events=None, *, figsize=None):
    """The chosen shapelet of a label and its distinct alternatives on one episode.

    One panel with the episode's channels that the shapelet or any of its
    alternatives (``detector.alternatives_[label]``) use, and one distance
    panel per shapelet: ``min(delta, distance)`` at every window's middle
    time with its detections, so a reader sees where each candidate would
    fire (e.g. at the impact or at the push that follows it).

    Parameters
    ----------
    detector : WeakShapeletEventDetector or Pipeline
        A fitted detector, or a fitted Pipeline ending in one.
    episode : DataFrame or ndarray of shape (n_samples, n_channels)
        One episode, best one with the label.
    label : str
    events : list of (label, time), optional
        The episode's labelled events, drawn as dotted lines.
    figsize : tuple of float, optional

    Returns
    -------
    fig : matplotlib.figure.Figure

    See Also
    --------
    skshapelet.AmbiguousLabelWarning : Names the labels that have alternatives.
    """
    plt = _pyplot()
    pre, det = _split_model(detector)
    chosen = _check_label(det, label)
    alternatives = [a["shapelet"] for a in det.alternatives_.get(label, [])]
    values, times = _episode_for_detector(pre, det, episode)
    shapelets = [chosen, *alternatives]
    channels = sorted({c for s in shapelets for c in s.channel_indices})
    names = list(det.feature_names_in_)
    fig, axes = plt.subplots(1 + len(shapelets), 1, sharex=True, squeeze=False,
                             figsize=figsize or (9, 2.2 * (1 + len(shapelets))))
    axes = axes[:, 0]
    colors = _channel_colors([names[c] for c in channels])
    for c in channels:
        axes[0].plot(times, values[:, c], lw=0.9, color=colors[names[c]],
                     label=_channel_label(names[c]))
    axes[0].set_ylabel(_signal_ylabel([names[c] for c in channels]))
    axes[0].legend(loc="upper right", fontsize="small")
    axes[0].set_title(f"{label!r}: chosen shapelet and {len(alternatives)} "
                      "alternative(s)")
    for ax, s, title in zip(axes[1:], shapelets,
                            ["chosen"] + [f"alternative {i + 1}"
                                          for i in range(len(alternatives))]):
        profile = _distance_series(det, s, values)
        if profile.size:
            mid = np.atleast_1d(event_time(times, np.arange(profile.size),
                                           s.length))
            ax.plot(mid, np.minimum(profile, s.delta), lw=1.0, color="tab:blue")
            found = detect_events(profile, s.delta, s.length,
                              shapelet_window(det.suppression_window, s))
            ax.plot(mid[found], profile[found], "v", color=DETECTED_COLOR, ms=6)
            ax.axhline(s.delta, color="0.5", ls="--", lw=0.8)
        ax.set_ylabel("distance")
        ax.set_title(f"{title}: {', '.join(s.channels)}, {s.length} samples, "
                     f"IG {s.info_gain:.3f}", fontsize="small")
    for _, t in _true_events(events, label):
        for ax in axes:
            ax.axvline(t, color="0.3", ls=":", lw=1.0)
    axes[-1].set_xlabel("time [s]")
    fig.tight_layout()
    return fig


# --------------------------------------------------------------------- report


def _f1(precision, recall):
    precision, recall = np.asarray(precision, float), np.asarray(recall, float)
    den = precision + recall
    return np.divide(2 * precision * recall, den, out=np.zeros_like(den),
                     where=den > 0)


def _report_columns(report):
    """Labels, precision, recall, F1, support and macro rows of a report."""
    import pandas as pd

    if not isinstance(report, pd.DataFrame):
        raise TypeError(
            "report must be the DataFrame of skshapelet.metrics.event_report, "
            f"got {type(report).__name__}"
        )
    missing = [c for c in ("precision", "recall") if c not in report.columns]
    if missing:
        raise ValueError(
            f"report has no column(s) {missing}; pass the output of "
            "skshapelet.metrics.event_report"
        )
    if "label" in report.columns:
        labels = report["label"].astype(str).to_numpy()
    else:
        labels = report.index.astype(str).to_numpy()
    is_avg = np.array([lab.endswith(" avg") for lab in labels], dtype=bool)
    support = (report["#"].to_numpy() if "#" in report.columns
               else np.full(len(labels), -1))
    precision = report["precision"].to_numpy(float)
    recall = report["recall"].to_numpy(float)
    # a report without F1 (e.g. hand-made): the harmonic mean per row
    f1 = (report["F1"].to_numpy(float) if "F1" in report.columns
          else _f1(precision, recall))
    avg = pd.DataFrame({"precision": precision[is_avg], "recall": recall[is_avg],
                        "F1": f1[is_avg]})
    return (labels[~is_avg], precision[~is_avg], recall[~is_avg], f1[~is_avg],
            support[~is_avg], avg, labels[is_avg])


#: Bar colours of plot_event_report.
REPORT_COLORS = {"precision": "tab:blue", "recall": "tab:orange", "F1": "tab:green"}


def plot_event_report(report, *, title=None, figsize=None):
    """Bar chart of per-label event precision, recall and F1 (thesis Table 4.2).

    Parameters
    ----------
    report : DataFrame
        The output of :func:`skshapelet.metrics.event_report`: one row per
        label with the columns ``label``, ``precision``, ``recall`` and ``F1``
        (``F1`` is computed from precision and recall when absent; ``#`` is
        shown when present); rows whose label ends in `` avg`` are drawn as
        vertical lines instead of bars.
    title : str, optional
        Figure title.
    figsize : tuple of float, optional
        Figure size in inches.

    Returns
    -------
    fig : matplotlib.figure.Figure

    See Also
    --------
    skshapelet.metrics.event_report : Builds ``report``.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from skshapelet.metrics import event_report
    >>> from skshapelet.plotting import plot_event_report
    >>> report = event_report([[("a", 1.0), ("b", 5.0)]], [[("a", 1.2)]])
    >>> fig = plot_event_report(report)
    >>> [t.get_text() for t in fig.axes[0].get_yticklabels()]
    ['a (1)', 'b (1)']
    >>> [t.get_text() for t in fig.axes[0].get_legend().get_texts()][-3:]
    ['precision', 'recall', 'F1']
    """
    plt = _pyplot()
    labels, precision, recall, f1, support, avg_rows, avg_labels = \
        _report_columns(report)
    n = len(labels)
    fig, ax = plt.subplots(figsize=figsize or (7.5, 1.2 + 0.6 * max(n, 1)))
    pos = np.arange(n)
    h = 0.27
    bars = {"precision": precision, "recall": recall, "F1": f1}
    for k, (name, vals) in enumerate(bars.items()):
        off = (k - 1) * h
        ax.barh(pos + off, vals, height=h, color=REPORT_COLORS[name], label=name)
        for i, v in enumerate(vals):
            ax.text(min(v, 1.0) + 0.01, i + off, f"{v:.2f}", va="center",
                    fontsize=6)
    names = [f"{lab} ({int(k)})" if k >= 0 else lab
             for lab, k in zip(labels, support)]
    ax.set_yticks(pos)
    ax.set_yticklabels(names)
    ax.invert_yaxis()
    ax.set_xlim(0, 1.12)
    ax.set_xlabel("event precision / recall / F1")
    styles = iter(["--", ":", "-."])
    for lab, (_, row) in zip(avg_labels, avg_rows.iterrows()):
        ls = next(styles, "--")
        for name in bars:
            ax.axvline(row[name], color=REPORT_COLORS[name], ls=ls, lw=1,
                       label=f"{lab} {name} {row[name]:.3f}")
    ax.legend(fontsize=7, loc="lower left", bbox_to_anchor=(0, 1.0), ncol=3,
              frameon=False)
    ax.grid(axis="x", alpha=0.3)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig


# ------------------------------------------------------------- time offsets


def plot_time_offsets(y_true, y_pred, *, dt_max=None, matching="greedy",
                      labels=None, bins=20, n_cols=None, figsize=None):
    """Per label, a histogram of the time offsets of the matched events.

    The offset of a true positive is its predicted minus its labelled time
    (seconds), as in :func:`skshapelet.metrics.match_events`: a shapelet that
    fires consistently early or late shows a narrow peak away from zero, an
    imprecise one a wide spread.

    Parameters
    ----------
    y_true, y_pred : sequence of list of (str, float)
        Labelled and predicted events of every episode.
    dt_max : float, optional
        Matching tolerance in seconds (default 2.0, the scorer's); the x axis
        spans ``[-dt_max, dt_max]``.
    matching : {"greedy", "optimal"}, default="greedy"
    labels : list of str, optional
        Labels to draw (default: those of ``y_true``).
    bins : int, default=20
    n_cols : int, optional
        Panels per row (default: up to 4).
    figsize : tuple of float, optional

    Returns
    -------
    fig : matplotlib.figure.Figure
        One panel per label, titled with the label, the number of matched
        events and their mean and standard deviation.

    See Also
    --------
    skshapelet.metrics.match_events : The matching and the offsets.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> y_true = [[("a", 1.0), ("b", 5.0)], [("a", 2.0)]]
    >>> y_pred = [[("a", 1.2), ("b", 4.9)], [("a", 2.4)]]
    >>> fig = plot_time_offsets(y_true, y_pred)
    >>> [ax.get_title().split(":")[0] for ax in fig.axes]
    ['a', 'b']
    """
    from .core._config import DEFAULT_DT_MAX
    from .metrics import match_events

    plt = _pyplot()
    dt_max = DEFAULT_DT_MAX if dt_max is None else float(dt_max)
    table = match_events(y_true, y_pred, dt_max=dt_max, matching=matching,
                         labels=labels)
    if labels is None:  # offsets exist only for labels with labelled events
        table = table[table["n_true"] > 0].reset_index(drop=True)
    n = len(table)
    if n == 0:
        raise ValueError("y_true holds no labelled events: no offsets to draw")
    n_cols = int(n_cols or min(4, n))
    n_rows = -(-n // n_cols)
    fig, axes = plt.subplots(n_rows, n_cols, squeeze=False, sharex=True,
                             figsize=figsize or (2.6 * n_cols, 2.0 * n_rows + 0.4))
    edges = np.linspace(-dt_max, dt_max, int(bins) + 1)
    for ax, (_, row) in zip(axes.flat, table.iterrows()):
        dts = np.asarray(row["dts"], dtype=float)
        ax.hist(dts, bins=edges, color="tab:purple", alpha=0.8)
        ax.axvline(0.0, color="0.3", lw=0.8)
        stats = (f"μ {dts.mean():+.2f} s, σ {dts.std():.2f} s" if dts.size
                 else "no match")
        ax.set_title(f"{row['label']}: {dts.size} matched, {stats}", fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(alpha=0.3)
    for ax in list(axes.flat)[n:]:
        ax.set_visible(False)
    for ax in axes[-1]:
        ax.set_xlabel("predicted - labelled time [s]", fontsize=8)
    fig.tight_layout()
    return fig


# ---------------------------------------------------------- label confusion

def plot_label_confusion(y_true, y_pred, *, dt_max=None, figsize=None):
    """Heat map of label confusion counts: which label fires near which event.

    The counts are :func:`skshapelet.metrics.label_confusion`.

    Rows are the labelled events, columns the predicted labels; cell counts
    are written in the cells. A clean detector has a diagonal and an empty
    last row (:data:`skshapelet.metrics._confusion.NO_EVENT`: false alarms far
    from any labelled event).

    Parameters
    ----------
    y_true, y_pred : sequence of list of (str, float)
    dt_max : float, optional
        Tolerance in seconds (default 2.0).
    figsize : tuple of float, optional

    Returns
    -------
    fig : matplotlib.figure.Figure

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> fig = plot_label_confusion([[("a", 1.0)]], [[("a", 1.1), ("b", 1.3)]])
    >>> [t.get_text() for t in fig.axes[0].texts]
    ['1', '1', '0', '0']
    """
    plt = _pyplot()
    counts = label_confusion(y_true, y_pred, dt_max=dt_max)
    n_rows, n_cols = counts.shape
    fig, ax = plt.subplots(figsize=figsize or (1.6 + 0.55 * max(n_cols, 2),
                                               1.4 + 0.45 * n_rows))
    values = counts.to_numpy()
    image = ax.imshow(values, cmap="Blues", aspect="auto")
    vmax = values.max() if values.size else 0
    for i in range(n_rows):
        for j in range(n_cols):
            v = int(values[i, j])
            ax.text(j, i, str(v), ha="center", va="center", fontsize=7,
                    color="white" if vmax and v > vmax / 2 else "black")
    ax.set_xticks(range(n_cols))
    ax.set_xticklabels(counts.columns, rotation=45, ha="right", fontsize=8)
    ax.set_yticks(range(n_rows))
    ax.set_yticklabels(counts.index, fontsize=8)
    ax.set_xlabel("predicted label")
    ax.set_ylabel("labelled event nearby")
    ax.set_title("which label fires where another is labelled", fontsize=9)
    fig.colorbar(image, ax=ax, label="predicted events")
    fig.tight_layout()
    return fig


# -------------------------------------------------------------- feature space


def plot_feature_space(detector, X, y, label, *, random_state=0, figsize=None):
    """Plot one shapelet's 1-D best-match-distance feature space (Fig. 3.7).

    Every episode becomes a point at its best match distance (Def. 16) to the
    label's shapelet; episodes with the label are red, the others blue, on two
    rows with a little vertical jitter. The dashed line is the shapelet's
    delta: a good shapelet has the red points left of it and the blue points
    right of it.

    Parameters
    ----------
    detector : WeakShapeletEventDetector or Pipeline
        A fitted detector, or a fitted Pipeline ending in one (the Pipeline's
        preprocessing is applied to ``X``).
    X : list of DataFrame, list of ndarray or ndarray
        Episodes.
    y : sequence of label sets or of timed event lists
        One entry per episode; only the label sets are used.
    label : str
        A learned label.
    random_state : int, default=0
        Seed of the vertical jitter.
    figsize : tuple of float, optional
        Figure size in inches.

    Returns
    -------
    fig : matplotlib.figure.Figure

    See Also
    --------
    skshapelet.WeakShapeletEventDetector.transform : The distances drawn.
    """
    plt = _pyplot()
    _, det = _split_model(detector)
    s = _check_label(det, label)
    distances = np.asarray(detector.transform(X))
    sets = check_labels(y, len(distances)).sets
    return _draw_feature_space(plt, det, s, distances, sets, random_state,
                               figsize)


def _draw_feature_space(plt, det, s, distances, sets, random_state, figsize):
    """Draw the feature space of shapelet ``s`` from the transform output."""
    label = s.label
    d = distances[:, list(det.classes_).index(label)]
    has = np.array([label in st for st in sets], dtype=bool)
    rng = np.random.RandomState(random_state)
    jitter = rng.uniform(-0.18, 0.18, size=len(d))
    fig, ax = plt.subplots(figsize=figsize or (8.0, 2.8))
    ax.scatter(d[has], 1 + jitter[has], s=18, color=WITH_LABEL_COLOR, alpha=0.7,
               label=f"with {label} ({has.sum()})", edgecolors="none")
    ax.scatter(d[~has], jitter[~has], s=18, color=WITHOUT_LABEL_COLOR, alpha=0.7,
               label=f"without ({(~has).sum()})", edgecolors="none")
    ax.axvline(s.delta, color="black", ls="--", lw=1.2, label=f"δ = {s.delta:.3g}")
    below_with = int(np.sum(d[has] < s.delta))
    below_without = int(np.sum(d[~has] < s.delta))
    ax.set_yticks([0, 1])
    ax.set_yticklabels([f"without\n{below_without}/{(~has).sum()} < δ",
                        f"with\n{below_with}/{has.sum()} < δ"], fontsize=8)
    ax.set_ylim(-0.5, 1.5)
    ax.set_xlim(0, max(1.05, float(np.max(d)) * 1.02 if d.size else 1.05))
    ax.set_xlabel(f"best match distance to the {label} shapelet")
    ax.set_title(f"Feature space of {label} ({s.length} samples, "
                 f"{', '.join(s.channels)}; IG={s.info_gain:.3g})", fontsize=10)
    ax.legend(fontsize=8, loc="upper right")
    ax.grid(axis="x", alpha=0.3)
    fig.tight_layout()
    return fig
