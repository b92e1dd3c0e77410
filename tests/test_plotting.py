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
from skshapelet.metrics import event_report  # noqa: E402
from skshapelet.plotting import (  # noqa: E402
    plot_detection,
    plot_event_report,
    plot_feature_space,
    plot_shapelets,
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


def test_plot_detection_runs_the_pipeline(data, tmp_path):
    X, y = data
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
    assert len(bars) == 2 * n
    np.testing.assert_allclose([b.get_width() for b in bars[:n]], rows["precision"])
    np.testing.assert_allclose([b.get_width() for b in bars[n:]], rows["recall"])
    names = [t.get_text() for t in ax.get_yticklabels()]
    assert names == [f"{lab} ({k})" for lab, k in zip(rows["label"], rows["#"])]
    with pytest.raises(TypeError, match="event_report"):
        plot_event_report({"precision": [1.0]})


def test_save_demo_plots_writes_pngs(tmp_path, data, detector):
    X, y = data
    out = tmp_path / "plots"
    paths = save_demo_plots(detector, X[:12], y[:12], out)
    names = {p.name for p in paths}
    assert {"shapelets.png", "detection.png", "event_report.png"} <= names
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
