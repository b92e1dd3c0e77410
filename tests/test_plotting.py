"""Tests of skshapelet.plotting (matplotlib with the Agg backend)."""

import subprocess
import sys

import numpy as np
import pytest

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from sklearn.pipeline import make_pipeline  # noqa: E402

from skshapelet import Downsampler, WeakShapeletEventDetector  # noqa: E402
from skshapelet.datasets import make_wiping_episodes  # noqa: E402
from skshapelet.metrics import event_report, match_events  # noqa: E402
from skshapelet.plotting import (  # noqa: E402
    NO_EVENT,
    channel_unit,
    label_confusion,
    plot_detection,
    plot_event_report,
    plot_feature_space,
    plot_label_confusion,
    plot_shapelets,
    plot_time_offsets,
    save_demo_plots,
)


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


@pytest.fixture(scope="module")
def data():
    return make_wiping_episodes(40, raw=False, random_state=1)


@pytest.fixture(scope="module")
def detector(data):
    X, y = data
    det = WeakShapeletEventDetector(max_length=20, n_lengths=1, threshold=0.2,
                                    random_state=0)
    return det.fit(X, y)


@pytest.fixture(scope="module")
def few_labels(data):
    """The data and a detector of three of its labels: every kind of figure of
    the per-label files at a third of the drawing (a figure costs more than a
    fit of these settings)."""
    X, y = data
    keep = {"wipe_start", "wipe_end", "slide_left_start"}
    y = [[e for e in ev if e[0] in keep] for ev in y]
    det = WeakShapeletEventDetector(max_length=20, n_lengths=1, threshold=0.2,
                                    random_state=0).fit(X, y)
    assert set(det.classes_) == keep
    return X, y, det


def _episode_with(y, label):
    return next(i for i, ev in enumerate(y) if any(e[0] == label for e in ev))


def test_import_does_not_import_matplotlib():
    code = ("import sys, skshapelet.plotting; "
            "sys.exit('matplotlib' in sys.modules)")
    assert subprocess.run([sys.executable, "-c", code]).returncode == 0


def test_missing_matplotlib_error(monkeypatch, detector):
    monkeypatch.setitem(sys.modules, "matplotlib.pyplot", None)
    with pytest.raises(ImportError, match=r"pip install skshapelet\[plot\]"):
        plot_shapelets(detector)


def test_plot_shapelets_one_panel_per_label(detector):
    fig = plot_shapelets(detector)
    assert isinstance(fig, Figure)
    visible = [ax for ax in fig.axes if ax.get_visible()]
    assert len(visible) == len(detector.classes_)
    for ax, label in zip(visible, detector.classes_):
        s = detector.shapelets_[label]
        assert ax.get_title().splitlines()[0] == label
        lines = [ln for ln in ax.get_lines() if ln.get_label() in s.channels]
        assert [ln.get_label() for ln in lines] == list(s.channels)
        for j, ln in enumerate(lines):
            np.testing.assert_array_equal(ln.get_ydata(), s.values[:, j])


def test_plot_shapelets_subset_and_unknown_label(detector):
    label = detector.classes_[0]
    fig = plot_shapelets(detector, labels=[label])
    assert len([ax for ax in fig.axes if ax.get_visible()]) == 1
    with pytest.raises(ValueError, match="no shapelet was learned"):
        plot_shapelets(detector, labels=["no_such_label"])


@pytest.mark.parametrize("label", ["wipe_start", "wipe_end"])
def test_plot_detection_marks_the_predicted_events(data, detector, label):
    X, y = data
    i = _episode_with(y, label)
    fig = plot_detection(detector, X[i], label=label, events=y[i])
    assert isinstance(fig, Figure)
    ax_sig, ax_shp, ax_dist = fig.axes
    markers = [ln for ln in ax_dist.get_lines() if ln.get_label() == "detected"]
    assert len(markers) == 1
    expected = [(t, d) for lab, t, d in detector.predict_events([X[i]])[0]
                if lab == label]
    np.testing.assert_array_equal(markers[0].get_xdata(), [t for t, _ in expected])
    np.testing.assert_array_equal(markers[0].get_ydata(), [d for _, d in expected])
    # the delta line and the labelled events are drawn
    delta = detector.shapelets_[label].delta
    assert any(np.allclose(ln.get_ydata(), delta) for ln in ax_dist.get_lines()
               if ln.get_label().startswith("δ"))
    true_times = [t for lab, t in y[i] if lab == label]
    dotted = [ln.get_xdata()[0] for ln in ax_dist.get_lines()
              if ln.get_linestyle() == ":"]
    np.testing.assert_allclose(dotted, true_times)


def test_plot_detection_all_labels(data, detector):
    X, y = data
    fig = plot_detection(detector, X[0], events=y[0])
    assert len(fig.axes) == 1 + len(detector.classes_)
    predicted = detector.predict_events([X[0]])[0]
    for ax, label in zip(fig.axes[1:], detector.classes_):
        assert ax.get_ylabel() == label
        marks = [ln for ln in ax.get_lines() if ln.get_marker() == "v"]
        times = np.concatenate([ln.get_xdata() for ln in marks]) if marks else []
        np.testing.assert_array_equal(
            times, [t for lab, t, _ in predicted if lab == label])


def test_plot_detection_numpy_episode_and_bad_input(data, detector):
    X, y = data
    fig = plot_detection(detector, X[0].to_numpy(), label=detector.classes_[0])
    assert isinstance(fig, Figure)
    with pytest.raises(ValueError, match="one episode"):
        plot_detection(detector, np.stack([X[0].to_numpy()] * 2))
    with pytest.raises(ValueError, match="no shapelet was learned"):
        plot_detection(detector, X[0], label="no_such_label")
    with pytest.raises(TypeError, match="WeakShapeletEventDetector"):
        plot_detection(object(), X[0])


def test_plot_detection_runs_the_pipeline(few_labels, tmp_path):
    X, y, _ = few_labels
    # a pipeline whose first step changes the time base: 25 Hz -> 12.5 Hz
    model = make_pipeline(
        Downsampler(target_rate=12.5),
        WeakShapeletEventDetector(max_length=10, n_lengths=1, threshold=0.2,
                                  sampling_rate=12.5, random_state=0),
    ).fit(X, y)
    label = model[-1].classes_[0]
    i = _episode_with(y, label)
    fig = plot_detection(model, X[i], label=label, events=y[i])
    markers = [ln for ln in fig.axes[2].get_lines() if ln.get_label() == "detected"]
    expected = [t for lab, t, _ in model.predict([X[i]])[0] if lab == label]
    np.testing.assert_array_equal(markers[0].get_xdata(), expected)
    fig = plot_feature_space(model, X, y, label)
    d = model.transform(X)[:, list(model[-1].classes_).index(label)]
    offsets = np.concatenate([c.get_offsets()[:, 0] for c in fig.axes[0].collections])
    np.testing.assert_array_equal(np.sort(offsets), np.sort(d))
    plt.close("all")
    # save_demo_plots works on a plain sklearn Pipeline (no predict_events)
    paths = save_demo_plots(model, X[:4], y[:4], tmp_path)
    assert (tmp_path / "event_report.png") in paths


def test_plot_feature_space_points_are_the_transform(data, detector):
    X, y = data
    label = "wipe_start"
    fig = plot_feature_space(detector, X, y, label)
    (ax,) = fig.axes
    with_label, without = ax.collections
    d = detector.transform(X)[:, list(detector.classes_).index(label)]
    has = np.array([any(e[0] == label for e in ev) for ev in y])
    np.testing.assert_array_equal(with_label.get_offsets()[:, 0], d[has])
    np.testing.assert_array_equal(without.get_offsets()[:, 0], d[~has])
    delta = detector.shapelets_[label].delta
    assert any(np.allclose(ln.get_xdata(), delta) for ln in ax.get_lines())
    # weak labels work as well as timed ones
    weak = [{e[0] for e in ev} for ev in y]
    fig2 = plot_feature_space(detector, X, weak, label)
    np.testing.assert_array_equal(fig2.axes[0].collections[0].get_offsets(),
                                  with_label.get_offsets())


def test_plot_event_report_bars(data, detector):
    X, y = data
    report = event_report(y, detector.predict_events(X))
    fig = plot_event_report(report, title="report")
    (ax,) = fig.axes
    rows = report[report["label"] != "macro avg"]
    n = len(rows)
    bars = ax.patches
    assert len(bars) == 3 * n
    np.testing.assert_allclose([b.get_width() for b in bars[:n]], rows["precision"])
    np.testing.assert_allclose([b.get_width() for b in bars[n:2 * n]],
                               rows["recall"])
    np.testing.assert_allclose([b.get_width() for b in bars[2 * n:]], rows["F1"])
    macro = report.iloc[-1]
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert f"macro avg F1 {macro['F1']:.3f}" in legend
    names = [t.get_text() for t in ax.get_yticklabels()]
    assert names == [f"{lab} ({k})" for lab, k in zip(rows["label"], rows["#"])]
    with pytest.raises(TypeError, match="event_report"):
        plot_event_report({"precision": [1.0]})
    # a report without F1: the harmonic mean of precision and recall
    bare = report.drop(columns="F1")
    fig = plot_event_report(bare)
    np.testing.assert_allclose([b.get_width() for b in fig.axes[0].patches[2 * n:]],
                               rows["F1"], atol=1e-12)


def test_plot_detection_units_and_matched_windows(data, detector):
    X, y = data
    label = "wipe_start"
    s = detector.shapelets_[label]
    i = _episode_with(y, label)
    fig = plot_detection(detector, X[i], label=label, events=y[i])
    ax_sig = fig.axes[0]
    units = {channel_unit(c) for c in s.channels}
    for unit, text in (("N", "force [N]"), ("N m", "torque [N m]")):
        assert (text in ax_sig.get_ylabel()) == (unit in units)
    legend = [t.get_text() for t in ax_sig.get_legend().get_texts()]
    named = [f"{c} [{channel_unit(c)}]" for c in s.channels]
    assert legend[:len(s.channels)] == named
    # one shaded span per detection, as long as the shapelet, centred on it
    detected = [t for lab, t, _ in detector.predict_events([X[i]])[0]
                if lab == label]
    spans = list(ax_sig.patches)
    assert len(spans) == len(detected) > 0
    step = 1 / detector.sampling_rate_
    for span, t in zip(spans, detected):
        lo = float(span.get_x())
        hi = lo + float(span.get_width())
        assert hi - lo == pytest.approx((s.length - 1) * step)
        assert lo <= t <= hi + step
    # the bold window lines hold exactly the signal's samples
    bold = [ln for ln in ax_sig.get_lines() if ln.get_linewidth() > 2]
    assert len(bold) == len(detected) * len(s.channels)
    times = X[i].index.to_numpy()
    for ln in bold:
        assert set(np.round(ln.get_xdata(), 9)) <= set(np.round(times, 9))
        assert len(ln.get_xdata()) == s.length
    # a numpy episode takes the detector's channel names and their units
    fig = plot_detection(detector, X[i].to_numpy(), label=label)
    assert fig.axes[0].get_ylabel() in {"force [N]", "torque [N m]",
                                        "force [N] / torque [N m]"}


def test_channel_unit():
    assert [channel_unit(c) for c in ("fx", "fy", "fz", "tx", "ty", "tz")] == \
        ["N"] * 3 + ["N m"] * 3
    assert channel_unit("qx") == channel_unit("0") == channel_unit("force") == ""


def test_plot_time_offsets_histograms_are_the_matched_offsets(data, detector):
    X, y = data
    y_pred = list(detector.predict_events(X))
    fig = plot_time_offsets(y, y_pred, bins=10)
    table = match_events(y, y_pred)
    visible = [ax for ax in fig.axes if ax.get_visible()]
    assert len(visible) == len(table)
    for ax, (_, row) in zip(visible, table.iterrows()):
        assert ax.get_title().startswith(f"{row['label']}: {row['tp']} matched")
        heights = [p.get_height() for p in ax.patches]
        assert sum(heights) == row["tp"]
        assert ax.get_xlim()[0] <= -2.0 and ax.get_xlim()[1] >= 2.0
    fig = plot_time_offsets(y, y_pred, labels=["wipe_end"], dt_max=0.5)
    assert len(fig.axes) == 1
    assert sum(p.get_height() for p in fig.axes[0].patches) == \
        match_events(y, y_pred, dt_max=0.5, labels=["wipe_end"])["tp"].iloc[0]
    with pytest.raises(ValueError, match="no labelled events"):
        plot_time_offsets([[]], [[("a", 1.0)]])


def test_label_confusion_is_a_metric_still_importable_from_plotting():
    import skshapelet.metrics
    import skshapelet.plotting

    assert skshapelet.plotting.label_confusion is skshapelet.metrics.label_confusion
    assert "label_confusion" in skshapelet.metrics.__all__


def test_label_confusion_counts():
    y_true = [[("a", 1.0), ("b", 5.0)], [("b", 2.0)], []]
    y_pred = [[("a", 1.3), ("b", 4.0), ("a", 5.5)], [("a", 2.1), ("b", 9.0)],
              [("c", 1.0)]]
    counts = label_confusion(y_true, y_pred)
    assert list(counts.index) == ["a", "b", NO_EVENT]
    assert list(counts.columns) == ["a", "b", "c"]
    assert counts.loc["a", "a"] == 1 and counts.loc["b", "b"] == 1
    assert counts.loc["b", "a"] == 2  # "a" fires at both labelled "b"
    assert counts.loc[NO_EVENT, "b"] == 1 and counts.loc[NO_EVENT, "c"] == 1
    assert counts.to_numpy().sum() == sum(len(p) for p in y_pred)
    # the nearest labelled event wins; dt_max bounds the distance
    tight = label_confusion(y_true, y_pred, dt_max=0.2)
    assert tight.loc["a", "a"] == 0 and tight.loc[NO_EVENT, "a"] == 2
    with pytest.raises(ValueError, match="episodes"):
        label_confusion(y_true, y_pred[:2])


def test_plot_label_confusion(data, detector):
    X, y = data
    y_pred = list(detector.predict_events(X))
    fig = plot_label_confusion(y, y_pred)
    ax = fig.axes[0]
    counts = label_confusion(y, y_pred)
    np.testing.assert_array_equal(ax.images[0].get_array(), counts.to_numpy())
    assert [t.get_text() for t in ax.get_yticklabels()] == list(counts.index)
    assert [t.get_text() for t in ax.get_xticklabels()] == list(counts.columns)
    assert sum(int(t.get_text()) for t in ax.texts) == sum(map(len, y_pred))


def test_save_demo_plots_is_the_demos_function_under_its_public_name():
    import skshapelet.plotting
    from skshapelet.cli import _demo_plots

    assert skshapelet.plotting.save_demo_plots is _demo_plots.save_demo_plots
    assert "save_demo_plots" in skshapelet.plotting.__all__


def test_save_demo_plots_writes_pngs(tmp_path, few_labels):
    X, y, detector = few_labels
    out = tmp_path / "plots"
    paths = save_demo_plots(detector, X[:12], y[:12], out)
    names = {p.name for p in paths}
    assert {"shapelets.png", "detection.png", "event_report.png",
            "time_offsets.png", "label_confusion.png"} <= names
    for label in detector.classes_:
        assert f"feature_space_{label}.png" in names
        assert f"detection_{label}.png" in names
    for p in paths:
        assert p.parent == out
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert plt.get_fignums() == []  # every figure was closed
    # weak labels: no event report
    weak = [{e[0] for e in ev} for ev in y[:12]]
    names = {p.name for p in save_demo_plots(detector, X[:12], weak,
                                             tmp_path / "weak")}
    assert "event_report.png" not in names and "shapelets.png" in names
    assert "label_confusion.png" not in names
