"""Tests of the detection latency (issue 18): confirmation minus labelled time."""

import numpy as np
import pytest

from skshapelet.metrics import detection_latency, event_report, match_events


def test_latency_of_hand_made_stream():
    y_true = [[("a", 1.0), ("a", 10.0), ("b", 3.0)], [("a", 2.0)]]
    y_stream = [[("a", 1.5, 0.1, 1.0), ("b", 2.5, 0.1, 2.0), ("a", 30.0, 0.1, 1.0)],
                [("a", 2.2, 0.3, 0.4)]]
    lat = detection_latency(y_true, y_stream)
    assert lat["label"].tolist() == ["a", "b"]
    assert lat["n"].tolist() == [2, 1]          # a at 10 s is missed, 30 s is a FP
    np.testing.assert_allclose(lat.loc[0, "latencies"], [1.5, 0.6])
    assert lat.loc[0, "median"] == pytest.approx(1.05)
    assert lat.loc[0, "p95"] == pytest.approx(0.6 + 0.95 * 0.9)
    assert lat.loc[1, "median"] == pytest.approx(1.5)


def test_latency_counts_the_same_true_positives_as_the_scores():
    rng = np.random.RandomState(0)
    y_true, y_stream = [], []
    for _ in range(20):
        times = np.sort(rng.uniform(0, 60, 6))
        y_true.append([(str(rng.choice(["x", "y"])), float(t)) for t in times])
        y_stream.append([(lab, t + rng.normal(0, 1.0), 0.0, float(rng.uniform(0, 2)))
                         for lab, t in y_true[-1] if rng.rand() < 0.8])
    for matching in ("greedy", "optimal"):
        lat = detection_latency(y_true, y_stream, matching=matching)
        counts = match_events(y_true, y_stream, matching=matching)
        assert lat["n"].tolist() == counts["tp"].tolist()


def test_event_report_latency_columns():
    y_true = [[("a", 1.0), ("b", 3.0)]]
    stream = [[("a", 1.5, 0.1, 1.0), ("b", 2.5, 0.1, 2.0)]]
    report = event_report(y_true, stream, latency=stream)
    assert report["latency [s]"].tolist()[:2] == pytest.approx([1.5, 1.5])
    assert report["p95 latency"].iloc[-1] == pytest.approx(1.5)
    assert "latency [s]" in str(report)
    assert "latency [s]" not in event_report(y_true, stream).columns
    label_b = report.set_index("label").loc["b"]
    assert label_b["latency [s]"] == pytest.approx(2.5 + 2.0 - 3.0)


def test_latency_errors():
    with pytest.raises(ValueError, match="event 0 of episode 0 must be a .*delay"):
        detection_latency([[("a", 1.0)]], [[("a", 1.0)]])
    with pytest.raises(ValueError, match="delay >= 0"):
        detection_latency([[("a", 1.0)]], [[("a", 1.0, 0.0, -1.0)]])
    with pytest.raises(ValueError, match="1 episodes but the stream's events 2"):
        detection_latency([[("a", 1.0)]], [[], []])
    with pytest.raises(ValueError, match="matching"):
        detection_latency([[]], [[]], matching="best")
    with pytest.raises(TypeError, match="sequence"):
        detection_latency([[]], None)
    lat = detection_latency([[("a", 1.0)]], [[]])
    assert lat.loc[0, "n"] == 0 and np.isnan(lat.loc[0, "median"])
