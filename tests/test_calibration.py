"""Time calibration from a few timed episodes (issue 29 part 1)."""

import pickle
import warnings
from dataclasses import replace

import numpy as np
import pytest

from skshapelet import OnlineEventDetector, WeakShapeletEventDetector
from skshapelet.core._shapelet import Shapelet
from skshapelet.learn._calibration import (
    MIN_TIME_PAIRS,
    calibrate_shapelet,
    calibrated_timed_scores,
    pair_offsets,
    robust_offset,
)
from skshapelet.metrics import match_events

RATE = 25.0
#: label -> (channel, shape); the event is the shape's last sample
SHAPES = {
    "bump": (0, np.sin(np.linspace(0, np.pi, 14)) * 3.0),
    "wave": (4, np.sin(np.linspace(0, 2 * np.pi, 18)) * 2.0),
}


def timed_episodes(n_episodes, seed, n_samples=200):
    """Noise with shapes inserted; y holds the time each shape ends."""
    rng = np.random.RandomState(seed)
    X, y = [], []
    for _ in range(n_episodes):
        x = rng.normal(0.0, 0.1, (n_samples, 6))
        events = []
        for label, (channel, shape) in SHAPES.items():
            if rng.rand() < 0.5:
                at = rng.randint(5, n_samples - len(shape) - 5)
                x[at:at + len(shape), channel] += shape
                events.append((label, (at + len(shape) - 1) / RATE))
        X.append(x)
        y.append(sorted(events, key=lambda e: e[1]))
    return X, y


def weak(y):
    return [{label for label, _ in ev} for ev in y]


def some_timed(y, per_label=5):
    """Label sets, except the times of the first few episodes of each label."""
    out, count = weak(y), {}
    for i, ev in enumerate(y):
        labels = {label for label, _ in ev}
        if any(count.get(lab, 0) < per_label for lab in labels):
            out[i] = list(ev)
            for lab in labels:
                count[lab] = count.get(lab, 0) + 1
    return out


def fit(X, y, **params):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return WeakShapeletEventDetector(max_length=20, n_lengths=2, max_dims=2,
                                         random_state=0, **params).fit(X, y)


@pytest.fixture(scope="module")
def data():
    return timed_episodes(60, 0)


@pytest.fixture(scope="module")
def weak_model(data):
    X, y = data
    return fit(X[:40], weak(y[:40]))


@pytest.fixture(scope="module")
def calibrated(data):
    X, y = data
    return fit(X[:40], some_timed(y[:40]), use_event_times=True)


def _fingerprint(det):
    return [(lab, s.values.tobytes(), s.channels, s.delta, s.time_offset,
             s.source_episode, s.source_start)
            for lab, shapes in sorted(det.shapelets_per_label_.items())
            for s in shapes]


def test_without_timed_episodes_the_model_is_the_weak_one(data, weak_model):
    X, y = data
    sets_only = fit(X[:40], weak(y[:40]), use_event_times=True)
    ignored = fit(X[:40], some_timed(y[:40]), use_event_times=False)
    for det in (sets_only, ignored):
        assert _fingerprint(det) == _fingerprint(weak_model)
        assert all(s.time_offset == 0.0 and np.isnan(s.time_offset_spread)
                   and s.n_time_pairs == 0 for s in det.shapelets_.values())
        assert [list(e) for e in det.predict_events(X[40:])] == [
            list(e) for e in weak_model.predict_events(X[40:])]
    assert not any("time_offset" in r for r in weak_model.selection_report_.values())


def test_offsets_are_learned_and_remove_the_timing_bias(data, weak_model,
                                                        calibrated):
    X, y = data
    for lab, s in calibrated.shapelets_.items():
        # the event is the shape's end: after the match centre
        assert s.n_time_pairs >= MIN_TIME_PAIRS
        assert s.time_offset > 0 and s.time_offset_spread < 0.1
        report = calibrated.selection_report_[lab]
        assert report["time_offset"] == s.time_offset
        assert report["n_time_pairs"] == s.n_time_pairs
    before = match_events(y[40:], weak_model.predict_events(X[40:]))
    after = match_events(y[40:], calibrated.predict_events(X[40:]))
    assert (before["mean_dt"].abs() > 0.15).all()
    assert (after["mean_dt"].abs() < 0.08).all()
    assert (after["tp"] >= before["tp"]).all()


def test_reported_time_is_the_centre_plus_the_offset(data, calibrated):
    X, _ = data
    centre = replace(calibrated.shapelets_["bump"], time_offset=0.0)
    plain = pickle.loads(pickle.dumps(calibrated))
    plain.shapelets_["bump"] = centre
    plain.shapelets_per_label_["bump"] = [centre]
    offset = calibrated.shapelets_["bump"].time_offset
    for got, ref in zip(calibrated.predict_events(X[40:]),
                        plain.predict_events(X[40:])):
        got = [e for e in got if e[0] == "bump"]
        ref = [e for e in ref if e[0] == "bump"]
        assert [e[1] for e in got] == [e[1] + offset for e in ref]
        assert [e[2] for e in got] == [e[2] for e in ref]


@pytest.mark.parametrize("size", [1, 7, None])
def test_stream_equals_batch_with_offsets(data, calibrated, size):
    X, _ = data
    stream = np.concatenate(X[40:46])
    ref = calibrated.predict_events([stream])[0]
    assert ref and any(s.time_offset for s in calibrated.shapelets_.values())
    online = OnlineEventDetector(calibrated)
    out = []
    step = size or len(stream)
    for pos in range(0, len(stream), step):
        chunk = stream[pos] if size == 1 else stream[pos:pos + step]
        out += online.update(chunk)
    out += online.flush()
    got = sorted((e[:3] for e in out), key=lambda e: (e[1], e[0]))
    assert got == [tuple(e[:3]) for e in ref]
    # the delay is counted from the reported (calibrated) time
    assert all(e[3] >= 0 for e in out)


def test_several_shapelets_per_label_are_each_calibrated(data):
    X, y = data
    det = fit(X[:40], some_timed(y[:40]), use_event_times=True,
              max_shapelets_per_label=2)
    for shapes in det.shapelets_per_label_.values():
        assert all(s.n_time_pairs >= MIN_TIME_PAIRS for s in shapes)
    stream = np.concatenate(X[40:44])
    online = det.stream()
    out = online.update(stream) + online.flush()
    assert sorted((e[:3] for e in out), key=lambda e: (e[1], e[0])) == [
        tuple(e[:3]) for e in det.predict_events([stream])[0]]


def test_shapelets_pickled_before_the_fields_existed_load():
    s = Shapelet("a", np.zeros((4, 1)), ("fx",), (0,), 0.3, 0.5, 0.1, 0, 2, 1.0)
    state = dict(s.__dict__)
    for name in ("time_offset", "time_offset_spread", "n_time_pairs"):
        state.pop(name)
    old = object.__new__(Shapelet)
    old.__dict__.update(state)
    loaded = pickle.loads(pickle.dumps(old))
    assert loaded.time_offset == 0.0 and loaded.n_time_pairs == 0
    assert np.isnan(loaded.time_offset_spread)


def test_pairs_are_one_to_one_and_within_dt_max():
    # two given times near one detection: the first in time takes it
    assert pair_offsets([5.0], [5.3, 4.9], 1.0).tolist() == pytest.approx([-0.1])
    assert pair_offsets([5.0, 5.5], [4.9, 5.3], 1.0).tolist() == pytest.approx(
        [-0.1, -0.2])
    assert pair_offsets([5.0], [8.0], 2.0).size == 0
    assert pair_offsets([], [1.0], 2.0).size == 0


def test_robust_offset_ignores_a_minority_of_wrong_pairs():
    cal = robust_offset([-0.5] * 4 + [1.8])
    assert cal.offset == -0.5 and cal.spread == 0.0 and cal.n_pairs == 5
    few = robust_offset([0.4] * (MIN_TIME_PAIRS - 1))
    assert few.offset == 0.0 and np.isnan(few.spread)
    assert robust_offset([]).n_pairs == 0


def test_calibrate_shapelet_skips_episodes_without_given_times():
    t = [np.arange(50) / 10.0] * 3
    found = (np.array([0, 1, 2]), np.zeros(3), np.array([10, 20, 30]))
    given = [np.array([1.0]), np.array([]), np.array([3.0])]
    cal = calibrate_shapelet(found, t, given, 4, 2.0)
    assert cal.n_pairs == 2 and cal.offset == pytest.approx(-0.2)


def test_demo_timing_loop_reports_before_and_after():
    from skshapelet.cli._demo import timing_loop
    from skshapelet.datasets import make_wiping_episodes

    X, y = make_wiping_episodes(36, raw=False, random_state=0)
    table, suggested = timing_loop(X, y, n_per_label=2,
                                   params={"max_dims": 1, "n_lengths": 2})
    assert list(table.columns) == [
        "F1 2 s weak", "F1 0.5 s weak", "F1 2 s timed", "F1 0.5 s timed",
        "time_offset", "spread", "timed episodes"]
    assert table.index[-1] == "macro avg"
    assert table.loc["macro avg", "timed episodes"] == suggested["episode"].nunique()
    assert (table["F1 0.5 s weak"] <= table["F1 2 s weak"] + 1e-12).all()
    assert table["time_offset"].iloc[:-1].abs().max() > 0


@pytest.mark.parametrize("suffix", [".skshapelet", ".joblib"])
def test_calibrated_models_round_trip(data, calibrated, tmp_path, suffix):
    from skshapelet.core._persistence import load_model, save_model

    X, _ = data
    path = tmp_path / f"model{suffix}"
    save_model(calibrated, path)
    loaded = load_model(path, trust_pickle=True)
    assert _fingerprint(loaded) == _fingerprint(calibrated)
    assert [list(e) for e in loaded.predict_events(X[40:])] == [
        list(e) for e in calibrated.predict_events(X[40:])]


def test_label_report_shows_the_calibration_only_when_learned(weak_model,
                                                             calibrated):
    report = calibrated.label_report()
    for lab, s in calibrated.shapelets_.items():
        assert report.loc[lab, "time offset [s]"] == s.time_offset
        assert report.loc[lab, "offset spread [s]"] == s.time_offset_spread
    assert "time offset [s]" not in weak_model.label_report().columns


def steady_and_jittery(n_episodes, seed, n_samples=250):
    """Every other episode holds "ev" (the end of a small bump on channel 0)
    and, up to 1.2 s before or after it, a larger wave on channel 2: both
    explain the label sets alike, only the bump says when the event is."""
    rng = np.random.RandomState(seed)
    bump = np.sin(np.linspace(0, np.pi, 14))
    wave = np.sin(np.linspace(0, 2 * np.pi, 18)) * 3.0
    X, y = [], []
    for k in range(n_episodes):
        x = rng.normal(0.0, 0.1, (n_samples, 4))
        x[:, 0] += rng.normal(0.0, 0.1, n_samples)
        events = []
        if k % 2 == 0:
            at = rng.randint(60, n_samples - 80)
            x[at:at + 14, 0] += bump
            lag = int(round(rng.uniform(-1.2, 1.2) * RATE))
            x[at + 4 + lag:at + 22 + lag, 2] += wave
            events.append(("ev", (at + 13) / RATE))
        X.append(x)
        y.append(events)
    return X, y


def test_timed_choice_prefers_the_shape_that_places_the_event():
    # weakly the wave wins (it is the clearer shape); both come within 2 s of
    # every given time, so only the calibrated score at tighter tolerances
    # tells the bump (one offset places every event) from the wave
    X, y = steady_and_jittery(60, 0)
    timed = weak(y)
    for i in range(0, 10, 2):
        timed[i] = list(y[i])
    def one_channel(y, **params):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            return WeakShapeletEventDetector(
                max_length=20, n_lengths=2, max_dims=1, random_state=0,
                **params).fit(X, y).shapelets_["ev"]

    weakly = one_channel(weak(y))
    chosen = one_channel(timed, use_event_times=True)
    assert weakly.channels == ("ch2",)
    assert chosen.channels == ("ch0",)
    assert chosen.n_time_pairs == 5 and chosen.time_offset_spread < 0.1


def test_calibrated_scores_reward_a_constant_lag_not_a_varying_one():
    t = [np.arange(300) * 0.1] * 4
    given = [np.array([5.0]), np.array([10.0]), np.array([15.0]),
             np.array([20.0])]
    ep = np.arange(4)
    late = (ep, np.zeros(4), np.array([63, 113, 163, 213]))     # 1.5 s late
    varying = (ep, np.zeros(4), np.array([38, 113, 143, 208]))  # -1.0..+1.5 s
    scores, cal = calibrated_timed_scores([late, varying], t, [4, 4], given, 2.0)
    assert scores[0] == 1.0 and cal[0].offset == pytest.approx(-1.5)
    assert scores[1] < 0.8
    # the tolerances are what makes the difference: at 2 s alone both are 1
    wide, _ = calibrated_timed_scores([late, varying], t, [4, 4], given, 2.0,
                                      fractions=(1.0,))
    assert wide.tolist() == [1.0, 1.0]
    # a detection far from every given time is a false alarm
    extra = (np.arange(5) % 4, np.zeros(5), np.array([63, 113, 163, 213, 250]))
    assert calibrated_timed_scores([extra], t, [4], given, 2.0)[0][0] < 1.0
    # fewer pairs than MIN_TIME_PAIRS keep the centre; no given time scores 0
    one = (np.array([0]), np.zeros(1), np.array([63]))
    s1, c1 = calibrated_timed_scores([one], t[:1], [4], given[:1], 2.0)
    assert c1[0].offset == 0.0 and s1[0] == pytest.approx(1 / 3)
    none = [np.array([])] * 4
    assert calibrated_timed_scores([late], t, [4], none, 2.0)[0].tolist() == [0.0]
