import argparse
import dataclasses
import io
import re

import numpy as np
import pandas as pd
import pytest

from skshapelet import WeakShapeletEventDetector
from skshapelet.cli import _demo
from skshapelet.cli._demo import (
    CONFIGURATIONS,
    Comparison,
    Configuration,
    DataSet,
    add_demo_arguments,
    run_demo,
    run_demo_from_args,
    shapelet_origins,
    side_by_side,
)
from skshapelet.datasets import make_wiping_episodes
from skshapelet.metrics import event_report
from skshapelet.metrics._evaluation import cross_validate_events

CHEAP = dict(max_length=20, n_lengths=1, max_dims=1, threshold=0.2)


def cheap(**extra):
    def make(random_state):
        return WeakShapeletEventDetector(random_state=random_state, **CHEAP, **extra)
    return make


def test_quick_run_prints_its_plan_both_reports_and_the_comparison():
    # the quick run as `skshapelet demo` runs it, on 40 episodes; the thesis and
    # default configurations as they are (their F1 is checked below), the three
    # others with CHEAP search settings on top of their own (same tables, same
    # comparisons, same progress lines, a fraction of the fits' time)
    real = {"thesis", "default"}
    configs = [c if c.name in real or c.full_only else dataclasses.replace(
        c, make_estimator=lambda rs, make=c.make_estimator: make(rs).set_params(
            **CHEAP)) for c in CONFIGURATIONS]
    assert [c.name for c in configs if not c.full_only] == [
        "thesis", "default", "thesis_rules", "timed", "early"]
    out, progress = io.StringIO(), io.StringIO()
    reports = run_demo(n_episodes=40, n_splits=2, configurations=configs, out=out,
                       progress_out=progress)
    text = out.getvalue()
    # the plan: what this run does and what --full adds
    assert text.startswith("skshapelet demo (quick run): 2-fold CV on all 40")
    assert "`skshapelet demo --full`" in text and "(this run skips raw)" in text
    assert "2-fold CV, thesis best configuration" in text
    assert "2-fold CV, default configuration" in text
    assert "per label: thesis best vs default configuration" in text
    # quick: no raw pipeline, no origins
    assert "raw pipeline" not in text.split("== ")[-1]
    assert set(reports) == {"thesis", "default", "thesis_rules", "timed", "early"}
    assert "F1 and median latency per label" in text
    assert "latency [s]" in text
    assert "per label: the thesis's rules vs skshapelet's" in text
    assert "per label: weak labels only vs event times for 5" in text
    assert "where the default configuration's shapelets come from" not in text
    assert "will it work? the default configuration's label report" in text
    assert re.search(r"demo finished in .*--full` takes .* to .* here", text)
    for name in ("thesis", "default"):
        assert reports[name].iloc[-1]["F1"] > 0.3
    # one progress line per fold with an ETA before the last one
    lines = [line for line in progress.getvalue().splitlines()
             if "folds" in line]
    assert len(lines) == 10  # 5 configurations x 2 folds
    assert re.match(r"thesis: 2-fold CV: 1/2 folds \(50%\) elapsed .*, ETA .*fit ",
                    lines[0])
    assert "ETA" not in lines[1] and lines[1].startswith("thesis: 2-fold CV: 2/2")


def test_configurations_and_comparisons_are_a_list_to_extend(monkeypatch):
    X, y = make_wiping_episodes(30, raw=False, random_state=0)
    monkeypatch.setitem(_demo.DATASETS, "small", DataSet("small data",
                                                         lambda n, rs: (X, y)))
    seen = []

    def weak_only(y_train, train):
        seen.append(np.asarray(train))
        return [{lab for lab, _ in events} for events in y_train]

    configs = [
        Configuration("a", "cheap a", cheap(), data="small"),
        Configuration("b", "cheap b, weak labels", cheap(), data="small",
                      fit_labels=weak_only, note="a note under b"),
        Configuration("c", "only in the full run", cheap(), data="small",
                      full_only=True),
    ]
    comps = [Comparison("a vs b", ("a", "b"), ("F1",), difference=True),
             Comparison("a vs c", ("a", "c"))]
    out = io.StringIO()
    reports = run_demo(configurations=configs, comparisons=comps, n_splits=2,
                       out=out, show_progress=False)
    text = out.getvalue()
    assert set(reports) == {"a", "b"}
    assert "a note under b" in text
    assert "== a vs b (2-fold CV)" in text and "a vs c" not in text
    # the training labels of b went through fit_labels, fold by fold
    assert len(seen) == 2 and sum(len(s) for s in seen) == 30
    # the times cannot influence a fit (SPEC §2): the same tables
    pd.testing.assert_frame_equal(reports["a"], reports["b"])
    # full: every configuration, FULL_SPLITS unless told otherwise
    out = io.StringIO()
    reports = run_demo(configurations=configs, comparisons=comps, full=True,
                       n_splits=2, out=out, show_progress=False, origins=False)
    assert set(reports) == {"a", "b", "c"}
    assert "== a vs c (2-fold CV)" in out.getvalue()
    assert "full run" in out.getvalue().splitlines()[0]


def test_raw_pipeline_switch_selects_the_raw_configurations(monkeypatch):
    X, y = make_wiping_episodes(24, raw=False, random_state=0)
    monkeypatch.setitem(_demo.DATASETS, "raw",
                        DataSet("fake raw", lambda n, rs: (X, y)))
    monkeypatch.setitem(_demo.DATASETS, "task",
                        DataSet("task", lambda n, rs: (X, y)))
    configs = [Configuration("t", "task", cheap()),
               Configuration("r", "raw", cheap(), data="raw", full_only=True)]
    kw = dict(configurations=configs, comparisons=[], n_splits=2,
              show_progress=False, out=io.StringIO())
    assert set(run_demo(raw_pipeline=True, **kw)) == {"t", "r"}
    assert set(run_demo(full=True, raw_pipeline=False, origins=False, **kw)) == {"t"}
    assert set(run_demo(**kw)) == {"t"}


def test_origins_and_plots_of_the_quick_run(tmp_path, monkeypatch):
    pytest.importorskip("matplotlib")
    import matplotlib

    matplotlib.use("Agg")
    X, y = make_wiping_episodes(30, raw=False, random_state=0)
    # two labels: every kind of figure, a few files each (the plots of every
    # label are tested in tests/test_plotting.py)
    keep = {"wipe_start", "wipe_end"}
    y = [[e for e in ev if e[0] in keep] for ev in y]
    monkeypatch.setitem(_demo.DATASETS, "task", DataSet("task", lambda n, rs: (X, y)))
    monkeypatch.setattr(_demo, "DEFAULT", CHEAP)
    out = io.StringIO()
    reports = run_demo(configurations=[Configuration("t", "t", cheap())],
                       comparisons=[], n_splits=2, origins=True,
                       plots=tmp_path / "figs", out=out, show_progress=False)
    assert list(reports["origins"].columns) == [
        "channels", "length", "source_episode", "source_time", "nearest_event",
        "offset_s"]
    assert set(reports["origins"].index) <= keep
    assert "saved" in out.getvalue()
    for name in ("shapelets", "detection", "event_report", "label_confusion"):
        assert (tmp_path / "figs" / f"{name}.png").exists()
    # the quick run has no all-data model: the last fold's model is drawn,
    # the report of the out-of-fold predictions
    out = io.StringIO()
    run_demo(configurations=[Configuration("t", "t", cheap())], comparisons=[],
             n_splits=2, plots=tmp_path / "quick", out=out, show_progress=False)
    assert "shapelets come from (fit on all" not in out.getvalue()
    assert (tmp_path / "quick" / "label_confusion.png").exists()


def test_cross_validate_events_is_out_of_fold_and_reports_progress():
    from sklearn.model_selection import KFold

    from skshapelet.core._progress import Progress

    X, y = make_wiping_episodes(20, raw=False, random_state=0)
    det = WeakShapeletEventDetector(random_state=0, **CHEAP)
    buf = io.StringIO()
    res = cross_validate_events(
        det, X, y, cv=2, progress=Progress(2, "cv", out=buf, bar="plain"))
    assert len(res.y_pred) == 20 and all(p is not None for p in res.y_pred)
    assert len(res.fit_times) == 2 and hasattr(res.last_estimator, "shapelets_")
    assert len(res.warnings) == 2 and res.y_stream is None
    assert buf.getvalue().count("\n") == 2
    # out of fold: each episode's events are those of the model of its fold
    *_, (_, test) = KFold(2, shuffle=True, random_state=0).split(X)
    assert [res.y_pred[i] for i in test] == list(res.last_estimator.predict(
        [X[i] for i in test]))
    # the same with the folds on two workers
    assert cross_validate_events(det, X, y, cv=2, n_jobs=2).y_pred == res.y_pred


def test_latency_columns_come_from_streaming_the_test_folds(monkeypatch):
    """Issue 18: the latency a user feels, beside F1, from the streaming path."""
    from skshapelet.metrics import detection_latency

    X, y = make_wiping_episodes(30, raw=False, random_state=0)
    monkeypatch.setitem(_demo.DATASETS, "task", DataSet("task", lambda n, rs: (X, y)))
    configs = [Configuration("s", "streamed", cheap(), latency=True,
                             note=_demo.LATENCY_NOTE),
               Configuration("b", "batch only", cheap())]
    out = io.StringIO()
    reports = run_demo(configurations=configs, comparisons=[], n_splits=2,
                       out=out, show_progress=False)
    text = out.getvalue()
    streamed = text.split("== 2-fold CV, streamed")[1].split("== ")[0]
    header = next(line for line in streamed.splitlines()
                  if line.startswith("label"))
    # beside F1: the median and the 95th percentile, last in the table
    assert header.split()[4] == "F1"
    assert header.endswith("latency [s]  p95 latency")
    assert "the latency a user feels" in text
    assert "latency [s]" in reports["s"].columns
    assert "latency [s]" not in reports["b"].columns
    # the columns are detection_latency of the out-of-fold streams, whose
    # events are the predicted ones (with a delay each)
    result = _demo.run_configuration(configs[0], X, y, n_splits=2,
                                     show_progress=False)
    assert len(result.y_stream) == len(X)
    assert [sorted((e[:3] for e in ev), key=lambda e: (e[1], e[0]))
            for ev in result.y_stream] == result.y_pred
    assert all(e[3] > 0 for ev in result.y_stream for e in ev)
    latency = detection_latency(y, result.y_stream).set_index("label")
    report = pd.DataFrame(result.report).set_index("label")
    assert latency["n"].sum() > 10
    for label, row in latency.iterrows():
        if row["n"]:
            assert report.loc[label, "latency [s]"] == pytest.approx(row["median"])
            assert report.loc[label, "p95 latency"] == pytest.approx(row["p95"])
    pd.testing.assert_frame_equal(reports["s"], result.report)


def test_the_default_configuration_reports_latency():
    default = next(c for c in CONFIGURATIONS if c.name == "default")
    assert default.latency and not default.full_only
    assert default.make_estimator(0).stream  # it streams


def test_side_by_side_aligns_labels_and_checks_difference():
    a = event_report([[("A", 1.0), ("B", 5.0)]], [[("A", 1.1)]])
    b = event_report([[("A", 1.0), ("B", 5.0)]], [[("B", 5.0)]])
    table = side_by_side({"x": a, "y": b}, ("recall", "F1"), difference=True)
    assert list(table.index) == ["A", "B", "macro avg"]
    assert list(table.columns) == [("recall", "x"), ("recall", "y"),
                                   ("recall", "difference"), ("F1", "x"),
                                   ("F1", "y"), ("F1", "difference")]
    assert table.loc["A", ("recall", "difference")] == -1.0
    assert table.loc["B", ("recall", "difference")] == 1.0
    with pytest.raises(ValueError, match="difference needs two reports"):
        side_by_side({"x": a}, ("F1",), difference=True)


def test_cli_options(monkeypatch):
    parser = add_demo_arguments(argparse.ArgumentParser())
    args = parser.parse_args([])
    assert (args.full, args.folds, args.raw, args.n_jobs) == (False, None, None, -1)
    assert args.timing is not False
    args = parser.parse_args(["--full", "--no-raw", "--folds", "5", "--no-progress"])
    seen, timed = {}, []
    monkeypatch.setattr(_demo, "run_demo", lambda **kw: seen.update(kw))
    # the timing loop (tested in tests/test_calibration.py) runs after the demo
    # on the demo's data set; here only that it is called, and on what
    monkeypatch.setitem(_demo.DATASETS, "task", DataSet(
        "task", lambda n, rs: (["X", n, rs], ["y"])))
    monkeypatch.setattr(_demo, "_print_timing_loop",
                        lambda X, y, out, rs: timed.append((X, y, rs)))
    assert run_demo_from_args(args) == 0
    assert seen["full"] and seen["raw_pipeline"] is False and seen["n_splits"] == 5
    assert seen["show_progress"] is False
    assert timed == [(["X", args.n_episodes, args.random_state], ["y"],
                      args.random_state)]
    timed.clear()
    assert run_demo_from_args(parser.parse_args(["--no-timing"])) == 0
    assert timed == [] and seen["full"] is False
    with pytest.raises(SystemExit):
        parser.parse_args(["--raw", "--no-raw"])


def test_default_configurations_build_unfitted_estimators():
    names = [c.name for c in CONFIGURATIONS]
    assert names == ["thesis", "default", "thesis_rules", "timed", "early", "raw"]
    for c in CONFIGURATIONS:
        est = c.make_estimator(3)
        assert not hasattr(est, "shapelets_")
    thesis = CONFIGURATIONS[0].make_estimator(0)
    assert thesis.threshold == 0.2 and thesis.selection == "gain"
    assert thesis.suppression_window == "half_shapelet"
    assert CONFIGURATIONS[3].make_estimator(0).use_event_times


def test_shapelet_origins_finds_the_source_event():
    X, y = make_wiping_episodes(60, raw=False, random_state=1)
    det = WeakShapeletEventDetector(random_state=0, threshold=0.2).fit(X, y)
    origins = shapelet_origins(det, X, y)
    assert list(origins.index) == list(det.classes_)
    for lab, row in origins.iterrows():
        s = det.shapelets_[lab]
        assert row["source_episode"] == s.source_episode
        assert row["length"] == s.length
        assert np.isclose(row["source_time"], s.source_time)
        events = y[s.source_episode] + X[s.source_episode].attrs["unlabelled_events"]
        best = min(abs(t - s.source_time) for _, t in events)
        assert np.isclose(abs(row["offset_s"]), best)
    # most shapelets are cut right at an event of their own label
    own = (origins["nearest_event"] == origins.index) & (origins["offset_s"].abs() < 1)
    assert own.mean() >= 0.7
    # numpy episodes carry no unlabelled events: only the timed ones count
    arrays = [x.to_numpy() for x in X]
    det_np = WeakShapeletEventDetector(random_state=0, threshold=0.2).fit(arrays, y)
    assert isinstance(shapelet_origins(det_np, arrays, y), pd.DataFrame)
