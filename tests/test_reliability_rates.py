"""Rates and time units through every entry point (issue 26): the right answer,
a warning or a clear error, never silently wrong times or missed events."""

import pickle
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from skshapelet import WeakShapeletEventDetector
from skshapelet.core._rate import SamplingRateWarning, rate_factor

from ._synthetic import make_toy_events

CHEAP = dict(max_length=20, n_lengths=2, max_dims=2, random_state=0)
ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def model():
    X, y = make_toy_events(30, seed=0)
    return WeakShapeletEventDetector(**CHEAP).fit(X, y)


@pytest.fixture(scope="module")
def episodes():
    X, _ = make_toy_events(6, seed=5)
    return X


def _faster(x, k):
    """The same signal sampled k times faster (linear interpolation)."""
    rate = round(1.0 / np.median(np.diff(x.index.to_numpy())), 6)
    t = np.arange(len(x) * k) / (rate * k)
    v = np.column_stack([np.interp(t, x.index.to_numpy(), x[c].to_numpy())
                         for c in x.columns])
    return pd.DataFrame(v, index=pd.Index(t, name="time"), columns=x.columns)


def _labels_and_times(events):
    return [(lab, round(t, 1)) for lab, t, *_ in events]


def _streamed(online, chunks):
    out = []
    for chunk in chunks:
        out += online.update(*chunk) if isinstance(chunk, tuple) else online.update(
            chunk)
    out += online.flush()
    return [e[:3] for e in sorted(out, key=lambda e: (e[1], e[0]))]


@pytest.mark.parametrize("k", [2, 3, 4])
def test_integer_multiples_of_the_model_rate_are_decimated(model, episodes, k):
    with warnings.catch_warnings():
        warnings.simplefilter("error", SamplingRateWarning)
        fast = model.predict_events([_faster(x, k) for x in episodes])
    slow = model.predict_events(episodes)
    assert sum(map(len, slow)) >= 4
    for a, b in zip(slow, fast):
        assert [e[0] for e in a] == [e[0] for e in b]
        assert np.allclose([e[1] for e in a], [e[1] for e in b], atol=0.2)


@pytest.mark.parametrize("k", [2, 4])
@pytest.mark.parametrize("how", ["frame", "rows", "timestamps", "sampling_rate",
                                 "pickled"])
def test_streams_at_a_multiple_rate_equal_batch(model, episodes, k, how):
    x = _faster(episodes[2], k)
    ref = model.predict_events([x])[0]
    assert len(ref) >= 1
    if how == "frame":
        got = _streamed(model.stream(), [x])
    elif how == "rows":
        got = _streamed(model.stream(), [x.iloc[i:i + 1] for i in range(len(x))])
    elif how == "timestamps":
        v, t = x.to_numpy(), x.index.to_numpy()
        got = _streamed(model.stream(), [(v[i], float(t[i])) for i in range(len(x))])
    elif how == "sampling_rate":
        got = _streamed(model.stream(sampling_rate=25.0 * k), list(x.to_numpy()))
    else:  # pickled mid-stream, after the rate was judged
        online = model.stream()
        half = len(x) // 2
        first = _streamed(online, [x.iloc[i:i + 1] for i in range(half)][:-1])
        online = model.stream()
        events = []
        for i in range(half):
            events += online.update(x.iloc[i:i + 1])
        resumed = pickle.loads(pickle.dumps(online))
        for i in range(half, len(x)):
            events += resumed.update(x.iloc[i:i + 1])
        events += resumed.flush()
        got = [e[:3] for e in sorted(events, key=lambda e: (e[1], e[0]))]
        assert len(first) <= len(got)
    assert got == ref


@pytest.mark.parametrize("rate", [37.5, 60.0, 12.5])
def test_other_rates_warn_in_batch_and_stream(model, episodes, rate):
    x = episodes[2]
    t = np.arange(len(x)) / rate
    other = x.set_axis(pd.Index(t, name="time"))
    with pytest.warns(SamplingRateWarning, match="learned at 25 Hz"):
        model.predict_events([other])
    with pytest.warns(SamplingRateWarning, match="learned at 25 Hz"):
        _streamed(model.stream(), [other])
    with pytest.warns(SamplingRateWarning, match="learned at 25 Hz"):
        model.stream(sampling_rate=rate)


@pytest.mark.parametrize("scale,unit", [(1e-3, "milliseconds"), (1e3, "milli"),
                                        (1e-6, "microseconds"), (1e9, "nano")])
def test_a_time_index_off_by_a_unit_is_an_error(model, episodes, scale, unit):
    x = episodes[2]
    bad = x.set_axis(pd.Index(x.index.to_numpy() * scale, name="time"))
    with pytest.raises(ValueError, match=unit):
        model.predict_events([bad])
    online = model.stream()
    with pytest.raises(ValueError, match=unit):
        online.update(bad)
    assert online.n_samples_seen_ == 0  # the stream state is unchanged


def test_an_index_in_milliseconds_at_fit_warns():
    X, y = make_toy_events(12, seed=0)
    ms = [x.set_axis(pd.Index(x.index.to_numpy() / 1e3, name="time")) for x in X]
    y_ms = [[(lab, t / 1e3) for lab, t in ev] for ev in y]
    # read as 25 kHz, decimated 1000x to 25 Hz: far too short to learn from,
    # and the warning says why
    with pytest.warns(SamplingRateWarning, match="milliseconds"), \
            pytest.raises(ValueError, match="shorter than the longest shapelet"):
        WeakShapeletEventDetector(**CHEAP).fit(ms, y_ms)
    with pytest.warns(SamplingRateWarning, match="1000x too small"):
        WeakShapeletEventDetector(**CHEAP, working_rate=None).fit(ms, y_ms)


def test_sampling_rate_changed_after_a_numpy_fit_is_named():
    X, y = make_toy_events(30, seed=0, frames=False)
    det = WeakShapeletEventDetector(**CHEAP).fit(X, y)
    ref = det.predict_events(X[:3])
    det.set_params(sampling_rate=50.0)
    with pytest.warns(SamplingRateWarning, match="sampling_rate=50 Hz"):
        got = det.predict_events(X[:3])
    # read as 50 Hz: decimated to the model's rate, times follow sampling_rate
    assert sum(map(len, ref)) >= 2
    det.set_params(sampling_rate=25.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error", SamplingRateWarning)
        assert [list(e) for e in det.predict_events(X[:3])] == [list(e) for e in ref]
    assert len(got) == 3


def test_numpy_sampling_rate_out_of_range_names_the_parameter():
    X, y = make_toy_events(12, seed=0, frames=False)
    with pytest.raises(ValueError, match=r"sampling_rate=0\.001 .*numpy"):
        WeakShapeletEventDetector(**CHEAP, sampling_rate=1e-3).fit(X, y)


def test_working_rate_none_model_decimates_multiples_and_warns_otherwise():
    X, y = make_toy_events(30, seed=0, rate=30.0)
    det = WeakShapeletEventDetector(**CHEAP, working_rate=None).fit(X, y)
    assert det.working_rate_ == pytest.approx(30.0)
    x = X[3]
    with warnings.catch_warnings():
        warnings.simplefilter("error", SamplingRateWarning)
        fast = det.predict_events([_faster(x, 2)])[0]
    slow = det.predict_events([x])[0]
    assert [e[0] for e in fast] == [e[0] for e in slow]
    with pytest.warns(SamplingRateWarning):
        det.predict_events([_faster(x, 2).iloc[::3]])  # 20 Hz


def test_a_200_hz_model_streams_500_hz_as_batch():
    from skshapelet.datasets import make_contact_episodes

    X, y = make_contact_episodes(16, kinds=("double",), p_event=0.5,
                                 sampling_rate=100.0, random_state=1)
    weak = [{lab for lab, _ in ev} for ev in y]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        det = WeakShapeletEventDetector(max_dims=1, n_lengths=1,
                                        random_state=0).fit(X, weak)
    assert det.resampler_ is not None and det.resampler_.factor_ == 4
    fast = _faster(X[1], 2)  # 200 Hz: decimated by 8
    ref = det.predict_events([fast])[0]
    assert _streamed(det.stream(), [fast]) == ref
    assert _streamed(det.stream(), [fast.iloc[a:a + 37]
                                    for a in range(0, len(fast), 37)]) == ref


def test_rate_factor():
    assert [rate_factor(r, 25.0) for r in (25.0, 50.0, 75.2, 37.5, 10.0)] == [
        1, 2, 3, 0, 0]


def test_cli_detect_with_the_wrong_time_unit_is_an_error(tmp_path, model,
                                                         episodes):
    from skshapelet.core._persistence import save_model

    path = tmp_path / "m.joblib"
    save_model(model, path)
    csv = tmp_path / "run.csv"
    episodes[2].to_csv(csv)
    out = subprocess.run(
        [sys.executable, "-m", "skshapelet", "detect", str(path), str(csv),
         "--trust-pickle", "--time-unit", "ms"],
        capture_output=True, text=True, cwd=ROOT)
    assert out.returncode == 1, out.stdout
    assert "milliseconds" in out.stderr and "Traceback" not in out.stderr
