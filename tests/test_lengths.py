"""Candidate lengths by octaves, and a short transient that needs them (issue 24)."""

import warnings

import numpy as np
import pandas as pd
import pytest

from skshapelet import WeakShapeletEventDetector
from skshapelet.learn._diagnosis import chance_corrected_recall, weak_quality
from skshapelet.learn._lengths import octave_lengths, shapelet_lengths
from skshapelet.metrics import event_precision_recall_fscore


def test_octave_lengths():
    assert octave_lengths(50, 4) == [6, 12, 25, 50]
    assert octave_lengths(40, 4) == [5, 10, 20, 40]
    assert octave_lengths(50, 1) == [50]
    assert octave_lengths(10, 6) == [5, 10]  # none below 4 samples
    assert octave_lengths(3, 3) == [3]  # unless the longest is shorter
    assert shapelet_lengths(50, None, "linear") == [16, 33, 50]
    assert shapelet_lengths(50, None, "octaves") == [6, 12, 25, 50]
    with pytest.raises(ValueError, match="length_spacing"):
        shapelet_lengths(50, 3, "log")


def test_length_spacing_parameter():
    det = WeakShapeletEventDetector(length_spacing="octaves")
    assert det.get_params()["length_spacing"] == "octaves"
    with pytest.raises(ValueError, match="length_spacing"):
        WeakShapeletEventDetector(length_spacing="log").fit(
            np.zeros((2, 60, 1)), [{"a"}, set()])


def _impacts(n, rng, amp=6.0):
    """20 Hz, two norms: a 0.15 s impact of 6 noise std on both, in a busy stream."""
    rate, n_samples = 20.0, 300
    t = np.arange(n_samples) / rate
    X, y = [], []
    for i in range(n):
        x = rng.normal(0, 1.0, (n_samples, 2))
        # slow motion-induced load changes (not events)
        for at in rng.uniform(1, 13, 3):
            x += 3.0 * np.exp(-0.5 * ((t - at) / 0.6) ** 2)[:, None]
        events = []
        if i % 2:
            at = rng.uniform(3, 12)
            inside = (t >= at) & (t <= at + 0.15)
            bump = np.where(inside, 0.5 - 0.5 * np.cos(2 * np.pi * (t - at) / 0.15),
                            0)
            x += amp * bump[:, None]
            events.append(("impact", float(at + 0.075)))
        X.append(pd.DataFrame(x, index=pd.Index(t, name="time"),
                              columns=["force_norm", "torque_norm"]))
        y.append(events)
    return X, y


def _held_out_f1(X, y, X_test, y_test, label, **params):
    """Event F1 of ``label`` on the test episodes of a one-channel detector."""
    det = WeakShapeletEventDetector(max_dims=1, random_state=0, **params)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # the label report's
        det.fit(X, [{lab for lab, _ in ev} for ev in y])
    pred = det.predict_events(X_test)
    return event_precision_recall_fscore(y_test, pred, labels=[label])[2][0]


def test_short_impact_needs_short_windows():
    # an impact of 3 samples in a window of 13 (the shortest linear length at
    # 20 Hz) dilutes below the estimated noise floor: the window becomes the
    # zero vector; the octave lengths reach down to 5 samples
    rng = np.random.RandomState(0)
    X, y = _impacts(80, rng)
    Xt, yt = _impacts(60, rng)
    f1 = {spacing: _held_out_f1(X, y, Xt, yt, "impact", length_spacing=spacing)
          for spacing in ("linear", "octaves")}
    assert f1["linear"] < 0.6
    assert f1["octaves"] > 0.85


def test_chance_corrected_recall_known_answer():
    # 200 positive episodes, true recall 0.6; false alarms at 0.5 per episode
    # (Poisson) everywhere: the detected share is 0.6 + 0.4 * (1 - e^-0.5)
    rng = np.random.RandomState(0)
    n = 4000
    positive = np.arange(n) < n // 2
    counts = rng.poisson(0.5, n) + (positive & (rng.rand(n) < 0.6))
    q = weak_quality(counts, positive, 1)
    assert q["detected_share"] == pytest.approx(0.6 + 0.4 * (1 - np.exp(-0.5)),
                                                abs=0.03)
    assert q["recall"] == pytest.approx(0.6, abs=0.03)
    assert chance_corrected_recall(1.0, 5.0) == pytest.approx(1.0)
    assert chance_corrected_recall(0.2, 5.0) == 0.0
    assert chance_corrected_recall(0.7, np.inf) == 0.0


def _stops(n, rng):
    """25 Hz, two gyroscopes: walking whose oscillation stops (label) or slows."""
    rate, n_samples = 25.0, 400
    t = np.arange(n_samples) / rate
    X, y = [], []
    for i in range(n):
        f, phase = rng.uniform(0.7, 1.3), rng.uniform(0, 6.3)
        amp = rng.uniform(0.5, 1.5)
        envelope = np.ones(n_samples)
        events = []
        if i % 2:
            stop = rng.uniform(8, 12)
            fade = rng.uniform(0.3, 1.5)
            envelope = 1 - np.clip((t - stop) / fade, 0, 1)
            events.append(("stop", float(stop + fade / 2)))
        else:  # a slow-down to half the amplitude, not a stop
            at = rng.uniform(4, 10)
            envelope = 1 - 0.5 * np.exp(-0.5 * ((t - at) / 1.0) ** 2)
        x = np.stack([np.sin(2 * np.pi * f * t + phase),
                      np.sin(2 * np.pi * f * t + phase + 1.0)], axis=1)
        x = amp * envelope[:, None] * x + rng.normal(0, 0.05, (n_samples, 2))
        X.append(pd.DataFrame(x, index=pd.Index(t, name="time"),
                              columns=["gyro_x", "gyro_y"]))
        y.append(events)
    return X, y


def test_stop_of_an_oscillation_needs_spread_extrema():
    # the end of an oscillation is no extremum of the signal or its slope:
    # the thesis's candidates are wherever a stride peaks; the extrema of the
    # change of spread put candidates at the stop
    rng = np.random.RandomState(0)
    X, y = _stops(80, rng)
    Xt, yt = _stops(60, rng)
    f1 = {spread: _held_out_f1(X, y, Xt, yt, "stop", spread_extrema=spread)
          for spread in (False, True)}
    assert f1[False] < 0.9 < f1[True]
