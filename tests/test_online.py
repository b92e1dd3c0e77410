"""Tests of the online detector (issue 7, thesis §3.5, SPEC §3.4).

The reference for everything is batch detection: for any stream and any
chunking, the events of ``update`` + ``flush`` must equal
``predict_events([stream])[0]`` bitwise (compared with ``==``).
"""

import copy
import warnings

import numpy as np
import pandas as pd
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from sklearn.pipeline import make_pipeline

from skshapelet import WeakShapeletEventDetector
from skshapelet.core._distance import distance_profile
from skshapelet.core._normalization import np_normalize
from skshapelet.detect._incremental import make_groups, stream_windows, window_distances
from skshapelet.detect._minima import minima_order
from skshapelet.detect._online import (
    OnlineEventDetector,
    OnlineStepError,
    StreamGapWarning,
)

RATE = 25.0
SHAPES = {
    "bump": (0, np.sin(np.linspace(0, np.pi, 14)) * 3.0),
    "step": (2, np.linspace(0.0, 4.0, 10)),
    "wave": (4, np.sin(np.linspace(0, 2 * np.pi, 18)) * 2.0),
}


def make_episodes(n_episodes, seed, n_samples=200, p_event=0.5):
    """6-channel noise at 25 Hz with event shapes inserted on their channels."""
    rng = np.random.RandomState(seed)
    X, y = [], []
    for _ in range(n_episodes):
        x = rng.normal(0.0, 0.1, (n_samples, 6))
        labels = set()
        for label, (channel, shape) in SHAPES.items():
            if rng.rand() < p_event:
                at = rng.randint(5, n_samples - len(shape) - 5)
                x[at:at + len(shape), channel] += shape
                if label == "step":
                    x[at + len(shape):, channel] += shape[-1]
                labels.add(label)
        X.append(x)
        y.append(labels)
    return X, y


def make_stream(seed, n_episodes=4, n_samples=150):
    X, _ = make_episodes(n_episodes, seed, n_samples, p_event=0.8)
    return np.concatenate(X)


@pytest.fixture(scope="module")
def training():
    return make_episodes(40, 0)


def _fit(training, metric, max_dims=2):
    X, y = training
    return WeakShapeletEventDetector(metric, max_length=20, n_lengths=2,
                                     max_dims=max_dims, random_state=0).fit(X, y)


@pytest.fixture(scope="module")
def detector(training):
    return _fit(training, "euclidean")


@pytest.fixture(scope="module", params=["euclidean", "manhattan", "angular"])
def any_detector(request, training, detector):
    if request.param == "euclidean":
        return detector
    # one-channel shapelets keep these fits fast; the multi-channel (strided)
    # angular kernel is covered by the kernel twin test
    return _fit(training, request.param, max_dims=1)


@pytest.fixture(scope="module")
def stream():
    return make_stream(1)


def batch(det, stream, times=None, **kwargs):
    if times is None:
        return det.predict_events([stream], **kwargs)[0]
    frame = pd.DataFrame(stream, index=pd.Index(times, name="time"),
                         columns=list(det.feature_names_in_))
    return det.predict_events([frame], **kwargs)[0]


def by_time(events):
    return sorted((e[:3] for e in events), key=lambda e: (e[1], e[0]))


def run(online, stream, sizes, times=None):
    """Feed ``stream`` in chunks of the given sizes (1 = a 1-D sample)."""
    out, pos = [], 0
    for size in sizes:
        if size == 1:
            t = None if times is None else float(times[pos])
            out += online.update(stream[pos], t)
        else:
            t = None if times is None else times[pos:pos + size]
            out += online.update(stream[pos:pos + size], t)
        pos += size
    assert pos == len(stream)
    return out + online.flush()


def random_sizes(n, seed, high=60):
    rng = np.random.RandomState(seed)
    sizes = []
    while sum(sizes) < n:
        sizes.append(int(min(rng.randint(1, high), n - sum(sizes))))
    return sizes


# ------------------------------------------------------------------ kernel twin


def test_window_distances_equal_distance_profile_bitwise():
    rng = np.random.RandomState(0)
    for _ in range(300):
        n_channels = rng.randint(1, 7)
        length = rng.randint(2, 40)
        n = length + rng.randint(0, 30)
        x = rng.normal(size=(n, n_channels)) * rng.choice([0.01, 1.0, 50.0],
                                                          n_channels)
        if rng.rand() < 0.3:
            x[:, 0] = 1.5  # constant channel: zero vectors
        metric = str(rng.choice(["euclidean", "manhattan", "angular"]))
        p = {"euclidean": 2, "manhattan": 1, "angular": 2}[metric]
        sigma = rng.uniform(0, 0.3, n_channels)
        sigma[rng.rand(n_channels) < 0.3] = 0.0
        shapelets, channels = [], []
        for _ in range(rng.randint(1, 5)):
            n_dims = rng.randint(1, min(3, n_channels) + 1)
            raw = rng.normal(size=(1, length, n_dims))
            if rng.rand() < 0.2:
                raw[..., 0] = 0.0  # a zero-vector shapelet channel
            shapelets.append(np_normalize(raw, p, 0.0)[0])
            channels.append(tuple(rng.choice(n_channels, n_dims, replace=False)))
        group = make_groups(shapelets, channels, [0.5] * len(shapelets), sigma, p,
                            metric)[0]
        got = window_distances(stream_windows(x.T[group.used], length), group)
        for j, (s, ch) in enumerate(zip(shapelets, channels)):
            ref = distance_profile(x, list(ch), s, p, sigma[list(ch)], metric)
            assert np.array_equal(got[:, j], ref)


# -------------------------------------------------------------------- exactness


def test_single_samples_equal_batch(any_detector, stream):
    ref = batch(any_detector, stream)
    assert len(ref) >= 5
    got = run(any_detector.stream(), stream, [1] * len(stream))
    assert by_time(got) == ref


def test_random_chunks_equal_batch(any_detector, stream):
    ref = batch(any_detector, stream)
    for seed in range(3):
        got = run(any_detector.stream(), stream, random_sizes(len(stream), seed))
        assert by_time(got) == ref


def test_whole_stream_equals_batch(any_detector, stream):
    got = run(OnlineEventDetector(any_detector), stream, [len(stream)])
    assert by_time(got) == batch(any_detector, stream)


def test_long_chunk_beyond_block_size(detector):
    long = make_stream(7, n_episodes=20)  # 3000 samples, several blocks
    ref = batch(detector, long)
    assert by_time(run(detector.stream(), long, [len(long)])) == ref
    assert by_time(run(detector.stream(), long, [1500, 1, 1499])) == ref


def test_explicit_timestamps_equal_batch(detector, stream):
    rng = np.random.RandomState(3)
    times = 100.0 + np.cumsum(rng.uniform(0.03, 0.05, len(stream)))
    ref = batch(detector, stream, times)
    assert by_time(run(detector.stream(), stream, [1] * len(stream), times)) == ref
    sizes = random_sizes(len(stream), 4)
    assert by_time(run(detector.stream(), stream, sizes, times)) == ref


def test_dataframe_chunks_equal_batch(detector, stream):
    times = np.arange(len(stream)) / RATE + 3.0
    frame = pd.DataFrame(stream, index=pd.Index(times, name="time"),
                         columns=list(detector.feature_names_in_))
    ref = detector.predict_events([frame])[0]
    online = detector.stream()
    out, pos = [], 0
    for size in random_sizes(len(stream), 5):
        # columns in another order, plus an extra column that is ignored
        chunk = frame.iloc[pos:pos + size, ::-1].assign(extra=1.0)
        out += online.update(chunk)
        pos += size
    assert by_time(out + online.flush()) == ref


def test_datetime_index_is_relative_to_first_sample(detector, stream):
    index = pd.Timestamp("2024-05-01 12:00") + pd.to_timedelta(
        np.arange(len(stream)) * 40, unit="ms")
    frame = pd.DataFrame(stream, index=index, columns=list(detector.feature_names_in_))
    ref = detector.predict_events([frame])[0]
    online = detector.stream()
    out = online.update(frame.iloc[:100]) + online.update(frame.iloc[100:])
    assert by_time(out + online.flush()) == ref


def test_numpy_without_timestamps_uses_detector_rate(detector, stream):
    online = detector.stream()
    assert online.sampling_rate_ == detector.sampling_rate
    got = run(online, stream, random_sizes(len(stream), 6, high=9))
    assert by_time(got) == detector.predict_events([stream])[0]


@settings(max_examples=25, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(seed=st.integers(0, 10_000), n=st.integers(0, 400),
       sizes=st.lists(st.integers(1, 80), min_size=1, max_size=30))
def test_property_any_stream_any_chunking(detector, seed, n, sizes):
    stream = make_stream(seed, n_episodes=3, n_samples=150)[:n]
    chunks = []
    while sum(chunks) < n:
        chunks.append(min(sizes[len(chunks) % len(sizes)], n - sum(chunks)))
    online = detector.stream()
    got = run(online, stream, chunks)
    ref = detector.predict_events([stream])[0] if n else []
    assert by_time(got) == ref


@settings(max_examples=25, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(seed=st.integers(0, 10_000), n=st.integers(1, 400),
       cuts=st.lists(st.tuples(st.integers(0, 399), st.booleans()), max_size=5),
       sizes=st.lists(st.integers(1, 80), min_size=1, max_size=30))
def test_property_gaps_and_bad_samples(detector, seed, n, cuts, sizes):
    """With gaps and NaN rows the events are those of every segment in batch."""
    stream = make_stream(seed, n_episodes=3, n_samples=150)[:n].copy()
    times = np.arange(n) / RATE
    bad = np.zeros(n, dtype=bool)
    for at, is_nan in cuts:
        if at >= n:
            continue
        if is_nan:
            stream[at, at % 6] = np.nan
            bad[at] = True
        else:
            times[at:] += 1.0  # a gap before sample ``at``
    starts = np.flatnonzero(np.diff(times, prepend=-np.inf) > 3 / RATE)
    breaks = set(starts.tolist()) | set(np.flatnonzero(bad).tolist()) | set(
        (np.flatnonzero(bad) + 1).tolist()) | {0, n}
    edges = sorted(b for b in breaks if 0 <= b <= n)
    expected = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        if hi > lo and not bad[lo:hi].any():
            expected += batch(detector, stream[lo:hi], times[lo:hi])
    chunks = []
    while sum(chunks) < n:
        chunks.append(min(sizes[len(chunks) % len(sizes)], n - sum(chunks)))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StreamGapWarning)
        got = run(detector.stream(), stream, chunks, times)
    assert by_time(got) == by_time(expected)
    assert all(e[3] >= 0 for e in got)


def test_event_pipeline_stream(detector, stream):
    from skshapelet.pipeline import make_event_pipeline

    online = make_event_pipeline(detector).stream()
    assert by_time(run(online, stream, [40] * 15)) == batch(detector, stream)


def test_events_sorted_within_an_update(detector, stream):
    events = detector.stream().update(stream)
    assert events == sorted(events, key=lambda e: (e[1], e[0]))


# ------------------------------------------------------------------- delays


def test_delay_is_confirm_time_minus_event_time(detector, stream):
    times = np.arange(len(stream)) / RATE
    online = detector.stream()
    seen = []
    for k, sample in enumerate(stream):
        for event in online.update(sample, times[k]):
            seen.append((event, times[k]))
    for event, t_confirm in seen:
        assert event[3] == t_confirm - event[1]
        assert event[3] >= 0
        # confirmed len - 1 + order samples after the match start, the event
        # time is the match's middle (start + len / 2)
        length = detector.shapelets_[event[0]].length
        order = minima_order(length, detector.suppression_window)
        expected = (length - 1 + order - length / 2) / RATE
        assert event[3] == pytest.approx(expected)
    tail = online.flush()
    for event in tail:
        assert event[3] == pytest.approx(times[-1] - event[1])
        assert event[3] >= 0
    assert online.max_delay_samples_ == {
        s.label: s.length - 1 + minima_order(s.length, detector.suppression_window)
        for s in detector.shapelets_.values()}


@pytest.mark.parametrize("window", ["shapelet", "half_shapelet"])
def test_stream_equals_batch_for_each_suppression_window(detector, stream, window):
    # the rule acts on detection only: the same model with the other rule
    det = copy.deepcopy(detector).set_params(suppression_window=window)
    ref = batch(det, stream)
    for sizes in ([1] * len(stream), random_sizes(len(stream), 5), [len(stream)]):
        assert by_time(run(det.stream(), stream, sizes)) == ref


def test_delays_do_not_depend_on_chunking(detector, stream):
    a = run(detector.stream(), stream, [1] * len(stream))
    b = run(detector.stream(), stream, random_sizes(len(stream), 8))
    assert sorted(a) == sorted(b)


# ------------------------------------------------------------ gaps, bad input


def test_gap_warns_and_no_event_spans_it(detector, stream):
    times = np.arange(len(stream)) / RATE
    cut = 260
    times[cut:] += 5.0
    expected = (batch(detector, stream[:cut], times[:cut])
                + batch(detector, stream[cut:], times[cut:]))
    online = detector.stream()
    assert online.gap_tolerance_ == pytest.approx(3 / RATE)
    with pytest.warns(StreamGapWarning, match="gap"):
        got = run(online, stream, random_sizes(len(stream), 9), times)
    assert by_time(got) == by_time(expected)
    # the same with single samples
    with pytest.warns(StreamGapWarning):
        got = run(detector.stream(), stream, [1] * len(stream), times)
    assert by_time(got) == by_time(expected)


def test_no_window_spans_a_gap(detector):
    # a shape split by a gap is not detected, while it is without the gap
    shape_label = "bump"
    channel, shape = SHAPES[shape_label]
    x = np.random.RandomState(0).normal(0, 0.1, (120, 6))
    x[50:64, channel] += shape
    times = np.arange(120) / RATE
    assert shape_label in {e[0] for e in batch(detector, x, times)}
    times[57:] += 1.0
    with pytest.warns(StreamGapWarning):
        got = run(detector.stream(), x, [1] * 120, times)
    assert shape_label not in {e[0] for e in got}


def test_gap_tolerance_parameter(detector, stream):
    times = np.arange(len(stream)) / RATE
    times[200:] += 0.5
    online = detector.stream(gap_tolerance=1.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error", StreamGapWarning)
        got = run(online, stream, [len(stream)], times)
        assert by_time(got) == batch(detector, stream, times, gap_tolerance=1.0)
    with pytest.raises(ValueError, match="gap_tolerance"):
        detector.stream(gap_tolerance=-1.0)


def test_nan_sample_restarts_windows(detector, stream):
    bad = stream.copy()
    bad[300] = np.nan
    bad[301, 2] = np.inf
    times = np.arange(len(stream)) / RATE
    expected = (batch(detector, stream[:300], times[:300])
                + batch(detector, stream[302:], times[302:]))
    with pytest.warns(StreamGapWarning, match="NaN or infinite"):
        got = run(detector.stream(), bad, [1] * len(bad))
    assert by_time(got) == by_time(expected)
    with pytest.warns(StreamGapWarning):
        got = run(detector.stream(), bad, random_sizes(len(bad), 10))
    assert by_time(got) == by_time(expected)


def test_out_of_order_timestamps_raise_and_keep_state(detector, stream):
    times = np.arange(len(stream)) / RATE
    online = detector.stream()
    out = online.update(stream[:100], times[:100])
    with pytest.raises(ValueError, match="update at stream sample 100: the time "
                                         "index .* decreasing at sample 0"):
        online.update(stream[100], times[50])
    with pytest.raises(ValueError, match="duplicated"):
        online.update(stream[100:110], np.r_[times[100:105], times[104:109]])
    with pytest.raises(ValueError, match="duplicated"):
        online.update(stream[100], times[99])
    out += online.update(stream[100:], times[100:]) + online.flush()
    assert by_time(out) == batch(detector, stream, times)
    with pytest.raises(ValueError, match="finite"):
        detector.stream().update(stream[0], float("nan"))


def test_wrong_width_names_channels(detector):
    online = detector.stream()
    with pytest.raises(ValueError, match=r"6 values.*'fx', 'fy'"):
        online.update(np.zeros(5))
    with pytest.raises(ValueError, match=r"\(n_samples, 6\)"):
        online.update(np.zeros((4, 7)))
    frame = pd.DataFrame(np.zeros((2, 5)), columns=["fx", "fy", "fz", "tx", "ty"],
                         index=[0.0, 0.04])
    with pytest.raises(ValueError, match=r"missing \['tz'\]"):
        online.update(frame)
    with pytest.raises(ValueError, match="timestamp"):
        online.update(np.zeros((3, 6)), [0.0, 0.1])
    with pytest.raises(TypeError, match="default RangeIndex, not a time index"):
        online.update(pd.DataFrame(np.zeros((2, 6)),
                                   columns=list(detector.feature_names_in_)))
    assert online.n_samples_seen_ == 0


def test_rejects_unfitted_and_wrong_objects(detector):
    from sklearn.exceptions import NotFittedError
    from sklearn.preprocessing import StandardScaler

    with pytest.raises(NotFittedError):
        OnlineEventDetector(WeakShapeletEventDetector())
    with pytest.raises(TypeError, match="WeakShapeletEventDetector"):
        OnlineEventDetector(StandardScaler())


# ------------------------------------------------------------- state, memory


def test_memory_is_bounded(detector):
    online = detector.stream()
    rng = np.random.RandomState(0)
    online.update(rng.normal(0, 0.1, (500, 6)))
    size = online.nbytes
    for _ in range(100):
        online.update(rng.normal(0, 0.1, (1000, 6)))
    for sample in rng.normal(0, 0.1, (200, 6)):
        online.update(sample)
    assert online.n_samples_seen_ == 100_700
    assert online.nbytes == size
    assert size < 200_000


def test_reset_forgets_the_stream(detector, stream):
    online = detector.stream()
    online.update(stream[:333] * 3.0, np.arange(333) / RATE + 1000.0)
    online.reset()
    assert online.n_samples_seen_ == 0
    got = run(online, stream, random_sizes(len(stream), 11))
    assert by_time(got) == batch(detector, stream)
    # flush also resets: the same object serves the next stream
    got = run(online, stream, [len(stream)])
    assert by_time(got) == batch(detector, stream)


def test_flush_on_empty_stream(detector):
    online = detector.stream()
    assert online.flush() == []
    assert online.update(np.zeros((0, 6))) == []


# ----------------------------------------------------------------- pipelines

RAW = ["fx", "fy", "fz", "tx", "ty", "tz", "qx", "qy", "qz", "qw"]


@pytest.fixture(scope="module")
def raw_training():
    """Sensor-frame episodes with a slowly tilting sensor and a 1 kg payload."""
    from scipy.spatial.transform import Rotation

    from skshapelet.preprocessing._kinematics import (
        gravity_in_sensor_frame,
        gravity_wrench,
    )

    X, y = make_episodes(30, 2)
    frames = []
    for k, x in enumerate(X):
        n = len(x)
        angles = np.c_[np.linspace(0, 0.3, n), np.full(n, 0.1 * k % 0.5),
                       np.zeros(n)]
        q = Rotation.from_euler("xyz", angles).as_quat()
        g = gravity_in_sensor_frame(q, np.array([0.0, 0.0, -9.81]))
        ft = x + gravity_wrench(g, 1.0, np.array([0.0, 0.0, 0.05]))
        frames.append(pd.DataFrame(np.hstack([ft, q]), columns=RAW,
                                   index=pd.Index(np.arange(n) / RATE, name="time")))
    return frames, y


def test_pipeline_with_per_sample_transformers(raw_training):
    from skshapelet.preprocessing._transformers import (
        GravityCompensator,
        TaskFrameTransformer,
    )

    frames, y = raw_training
    model = make_pipeline(
        GravityCompensator(1.0, (0.0, 0.0, 0.05)),
        TaskFrameTransformer(direction=(1.0, 0.0)),
        WeakShapeletEventDetector(max_length=20, n_lengths=2, max_dims=2,
                                  random_state=0),
    ).fit(frames, y)
    online = OnlineEventDetector(model)
    assert online.channels_ == tuple(RAW)
    test = pd.concat([f.set_axis(f.index + 8.0 * i) for i, f in
                      enumerate(frames[:3])])
    ref = model.predict([test])[0]
    assert len(ref) >= 2
    out = []
    for start in range(0, len(test), 7):
        out += online.update(test.iloc[start:start + 7])
    assert by_time(out + online.flush()) == ref
    out = []
    for k in range(len(test)):
        out += online.update(test.to_numpy()[k], float(test.index[k]))
    assert by_time(out + online.flush()) == ref


def test_per_sample_chain_events_come_with_the_sample_that_confirms_them(
        raw_training):
    """A chain without a rate change defers its steps too, never past an event."""
    from skshapelet.preprocessing._transformers import (
        GravityCompensator,
        TaskFrameTransformer,
    )

    frames, y = raw_training
    model = make_pipeline(
        GravityCompensator(1.0, (0.0, 0.0, 0.05)),
        TaskFrameTransformer(direction=(1.0, 0.0)),
        WeakShapeletEventDetector(max_length=20, n_lengths=2, max_dims=2,
                                  random_state=0),
    ).fit(frames, y)
    test = pd.concat([f.set_axis(f.index + 8.0 * i) for i, f in
                      enumerate(frames[:6])])
    values, times = test.to_numpy().copy(), test.index.to_numpy().copy()
    n = len(values)
    values[[n // 5, n // 5 + 31, 3 * n // 5]] = np.nan
    times[n // 2:] += 1.0
    with pytest.warns(StreamGapWarning):
        whole = OnlineEventDetector(model)
        reference = whole.update(values, times) + whole.flush()
    online = OnlineEventDetector(model)
    got = []
    with pytest.warns(StreamGapWarning):
        for k in range(n):
            for event in online.update(values[k], float(times[k])):
                assert event[3] == pytest.approx(times[k] - event[1], abs=1e-9)
                got.append(event)
    got += online.flush()
    assert len(reference) >= 2
    assert by_time(got) == by_time(reference)


def test_pipeline_with_downsampler_is_refused(raw_training):
    from skshapelet.preprocessing._transformers import Downsampler

    frames, y = raw_training
    model = make_pipeline(Downsampler(target_rate=12.5),
                          WeakShapeletEventDetector(max_length=10, n_lengths=1,
                                                    max_dims=1, random_state=0))
    model.fit([f.iloc[:, :6] for f in frames], y)
    with pytest.raises(OnlineStepError, match="downsampler.*future samples"):
        OnlineEventDetector(model)
    with pytest.raises(TypeError):  # OnlineStepError is a TypeError
        OnlineEventDetector(model)


def test_pipeline_with_auto_task_frame_is_refused(detector):
    from sklearn.pipeline import Pipeline

    from skshapelet.preprocessing._transformers import TaskFrameTransformer

    columns = RAW + ["px", "py", "pz"]
    x = np.zeros((20, len(columns)))
    x[:, 9] = 1.0                      # identity orientation
    x[:, 10] = np.linspace(0, 0.2, 20)  # the tool moves along world x
    frame = pd.DataFrame(x, columns=columns, index=np.arange(20) / RATE)
    step = TaskFrameTransformer().fit([frame])
    with pytest.raises(OnlineStepError, match="'task'.*LAST tool positions"):
        OnlineEventDetector(Pipeline([("task", step), ("det", detector)]))


def test_pipeline_of_the_detector_alone(detector, stream):
    got = run(OnlineEventDetector(make_pipeline(detector)), stream, [30] * 20)
    assert by_time(got) == batch(detector, stream)


def test_series_sample(detector, stream):
    online = detector.stream()
    names = list(detector.feature_names_in_)
    out = []
    part = stream[:240]
    for k, row in enumerate(part):
        out += online.update(pd.Series(row[::-1], index=names[::-1]), k / RATE)
    assert by_time(out + online.flush()) == batch(detector, part)
    out = []  # without timestamps: the detector's rate, like numpy samples
    for row in part:
        out += online.update(pd.Series(row, index=names))
    assert by_time(out + online.flush()) == detector.predict_events([part])[0]


def test_pipeline_step_failure_keeps_state(raw_training):
    from skshapelet.preprocessing._transformers import GravityCompensator

    frames, y = raw_training
    model = make_pipeline(
        GravityCompensator(1.0, (0.0, 0.0, 0.05)),
        WeakShapeletEventDetector(max_length=10, n_lengths=1, max_dims=1,
                                  random_state=0),
    ).fit(frames[:10], y[:10])
    online = OnlineEventDetector(model)
    chunk = frames[0].iloc[:5].copy()
    chunk.iloc[2, 6:10] = 0.0  # a zero quaternion
    with pytest.raises(ValueError, match="GravityCompensator failed.*zero norm"):
        online.update(chunk)
    assert online.n_samples_seen_ == 0
    # the failed samples are dropped: the stream goes on
    online.flush()
    assert by_time(online.update(frames[1]) + online.flush()) == \
        model.predict([frames[1]])[0]


def test_custom_stream_transform_protocol(detector, stream):
    from sklearn.base import BaseEstimator, TransformerMixin

    class Scale(TransformerMixin, BaseEstimator):
        def fit(self, X, y=None):
            self.feature_names_in_ = np.array(detector.feature_names_in_)
            return self

        def transform(self, X):
            return [x * 1.0 for x in X]

        def get_feature_names_out(self, input_features=None):
            return self.feature_names_in_

        def stream_transform(self, values, times):
            return values * 1.0

    model = make_pipeline(Scale().fit(None), detector)
    assert by_time(run(OnlineEventDetector(model), stream, [50] * 12)) == \
        batch(detector, stream)


# ------------------------------------------- the raw chain (issue 18)


@pytest.fixture(scope="module")
def wiping_raw():
    """Raw 500 Hz simulator episodes (sensor frame, poses) for train and test."""
    from skshapelet.datasets import make_wiping_episodes

    X, y = make_wiping_episodes(30, raw=True, random_state=0)
    X_test, _ = make_wiping_episodes(4, raw=True, random_state=5)
    return X, y, X_test


def _raw_chain(direction="auto"):
    from skshapelet import Downsampler, GravityCompensator, TaskFrameTransformer
    from skshapelet.pipeline import make_event_pipeline

    return make_event_pipeline(
        GravityCompensator(), TaskFrameTransformer(direction=direction),
        Downsampler(25.0, causal=True),
        WeakShapeletEventDetector(threshold=0.2, max_length=40, n_lengths=2,
                                  max_dims=2, random_state=0))


@pytest.fixture(scope="module")
def raw_chain(wiping_raw):
    X, y, _ = wiping_raw
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # calibration outliers
        return _raw_chain().fit(X, y)


def plan(episode):
    pos = episode[["px", "py", "pz"]].to_numpy()
    return pos[0], pos[-1]


def run_raw(online, episode, sizes):
    values, times = episode.to_numpy(), episode.index.to_numpy()
    out, pos = [], 0
    for k in sizes:
        if k == 1:
            out += online.update(values[pos], float(times[pos]))
        else:
            out += online.update(values[pos:pos + k], times[pos:pos + k])
        pos += k
    assert pos == len(values)
    return out + online.flush()


def test_raw_chain_streams_exactly_its_predict_events(raw_chain, wiping_raw):
    """500 Hz sensor-frame samples with poses in, the batch events out."""
    X_test = wiping_raw[2]
    reference = raw_chain.predict_events(X_test)
    assert sum(len(r) for r in reference) >= 4
    for i, episode in enumerate(X_test):
        n = len(episode)
        chunkings = [[n], random_sizes(n, i, high=700)]
        if i == 0:
            chunkings.append([1] * n)
        for sizes in chunkings:
            start, end = plan(episode)
            got = run_raw(raw_chain.stream(start=start, end=end), episode, sizes)
            assert by_time(got) == reference[i]


def test_raw_chain_next_episode_plan_on_reset(raw_chain, wiping_raw):
    X_test = wiping_raw[2]
    reference = raw_chain.predict_events(X_test[:2])
    online = raw_chain.stream(start=plan(X_test[0])[0], end=plan(X_test[0])[1])
    first = run_raw(online, X_test[0], [333] * (len(X_test[0]) // 333)
                    + [len(X_test[0]) % 333])
    online.reset(*plan(X_test[1]))
    second = run_raw(online, X_test[1], [len(X_test[1])])
    assert (by_time(first), by_time(second)) == (reference[0], reference[1])


def test_raw_chain_without_plan_is_refused(raw_chain):
    with pytest.raises(OnlineStepError, match="'taskframetransformer'.*LAST.*"
                                              r"stream\(start=p0, end=p1\)"):
        raw_chain.stream()
    with pytest.raises(ValueError, match="both start and end"):
        raw_chain.stream(start=(0.0, 0.0, 0.0))
    with pytest.raises(ValueError, match="table plane"):
        raw_chain.stream(start=(0.0, 0.0, 0.0), end=(0.0, 0.0, 0.3))


def test_plan_refused_where_no_step_uses_it(detector, stream):
    with pytest.raises(ValueError, match="no preprocessing steps"):
        detector.stream(start=(0, 0, 0), end=(1, 0, 0))
    with pytest.raises(ValueError, match="this stream has none"):
        detector.stream().reset(start=(0, 0, 0), end=(1, 0, 0))


def test_raw_chain_gap_is_split_the_same_in_batch_and_stream(raw_chain, wiping_raw):
    episode = wiping_raw[2][1].copy()
    n = len(episode)
    times = episode.index.to_numpy().copy()
    times[n // 2:] += 0.5                       # the sensor stalled for 0.5 s
    episode.index = pd.Index(times, name="time")
    with pytest.warns(StreamGapWarning, match="episode 0 has 1 time gap"):
        reference = raw_chain.predict_events([episode])[0]
    for sizes in ([n], random_sizes(n, 1, high=400)):
        with pytest.warns(StreamGapWarning, match="time gap"):
            got = run_raw(raw_chain.stream(start=plan(episode)[0],
                                           end=plan(episode)[1]), episode, sizes)
        assert by_time(got) == reference


def test_raw_chain_delays_include_the_filter(raw_chain, wiping_raw):
    """One sample at a time: an event's delay is the raw time that confirmed it."""
    episode = wiping_raw[2][0]
    online = raw_chain.stream(start=plan(episode)[0], end=plan(episode)[1])
    down = raw_chain.named_steps["downsampler"]
    assert online.preprocessing_delay_ == down.group_delay_ == pytest.approx(0.12)
    assert online.sampling_rate_ == 500.0
    values, times = episode.to_numpy(), episode.index.to_numpy()
    seen = 0
    for k in range(len(values)):
        for _label, t, _, delay in online.update(values[k], float(times[k])):
            assert delay == pytest.approx(times[k] - t, abs=1e-9)
            assert delay > online.preprocessing_delay_
            seen += 1
    assert seen >= 1


def test_raw_chain_events_come_with_the_sample_that_confirms_them(raw_chain,
                                                                  wiping_raw):
    """The chain may wait while no test can fire, never past a confirmation.

    One raw sample at a time through a gap and a NaN sample: every event is
    returned by the update of the raw sample that confirms (or, at the gap
    and the NaN, reveals) it, and the events are those of one whole-episode
    update.
    """
    episode = wiping_raw[2][2]
    values = episode.to_numpy().copy()
    times = episode.index.to_numpy().copy()
    n = len(values)
    times[n // 2:] += 0.5
    values[[n // 4, n // 4 + 333, 3 * n // 4, 3 * n // 4 + 77]] = np.nan
    start, end = plan(episode)
    with pytest.warns(StreamGapWarning):
        whole = raw_chain.stream(start=start, end=end)
        reference = whole.update(values, times) + whole.flush()
    online = raw_chain.stream(start=start, end=end)
    got = []
    with pytest.warns(StreamGapWarning):
        for k in range(n):
            for event in online.update(values[k], float(times[k])):
                assert event[3] == pytest.approx(times[k] - event[1], abs=1e-9)
                got.append(event)
    got += online.flush()
    assert len(reference) >= 1
    assert by_time(got) == by_time(reference)
    # in chunks: the update holding the confirming sample returns the event
    online = raw_chain.stream(start=start, end=end)
    got = []
    with pytest.warns(StreamGapWarning):
        for pos in range(0, n, 7):
            chunk_times = times[pos:pos + 7]
            for event in online.update(values[pos:pos + 7], chunk_times):
                confirmed = event[1] + event[3]
                assert chunk_times[0] - 1e-9 <= confirmed <= chunk_times[-1] + 1e-9
                got.append(event)
    got += online.flush()
    assert by_time(got) == by_time(reference)


def test_raw_chain_wait_ends_at_stalls_the_downsampler_bridges(raw_chain,
                                                               wiping_raw):
    """Raw steps too short for the Downsampler to restart, long for a wait.

    Stalls below the Downsampler's gap tolerance but whose outputs may be
    further apart than the detector's: one raw sample at a time and in
    chunks of 10, every event comes with the update holding its confirming
    sample, and the events are those of one whole-episode update.
    """
    episode = wiping_raw[2][3]
    values = episode.to_numpy().copy()
    times = episode.index.to_numpy().copy()
    n = len(values)
    down = raw_chain.named_steps["downsampler"]
    start, end = plan(episode)
    first = raw_chain.stream(start=start, end=end)
    confirms = [t + delay for _, t, _, delay in first.update(values, times)]
    # a stall between each match and its confirmation: the gap reveals it
    for i, at in enumerate(np.searchsorted(times, confirms) - 45):
        times[at:] += (0.55, 0.95)[i % 2] * down.gap_tolerance_
    values[n // 3] = np.nan
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StreamGapWarning)
        whole = raw_chain.stream(start=start, end=end)
        reference = whole.update(values, times) + whole.flush()
        assert len(reference) >= 1
        for size in (1, 10):
            online, got = raw_chain.stream(start=start, end=end), []
            for pos in range(0, n, size):
                chunk_times = times[pos:pos + size]
                out = (online.update(values[pos], float(times[pos])) if size == 1
                       else online.update(values[pos:pos + size], chunk_times))
                for event in out:
                    confirmed = event[1] + event[3]
                    assert (chunk_times[0] - 1e-9 <= confirmed
                            <= chunk_times[-1] + 1e-9)
                    got.append(event)
            got += online.flush()
            assert by_time(got) == by_time(reference)


def test_two_streams_of_one_pipeline_do_not_share_state(raw_chain, wiping_raw):
    a, b = wiping_raw[2][0], wiping_raw[2][2]
    reference = raw_chain.predict_events([a, b])
    sa = raw_chain.stream(start=plan(a)[0], end=plan(a)[1])
    sb = raw_chain.stream(start=plan(b)[0], end=plan(b)[1])
    got_a, got_b = [], []
    n = min(len(a), len(b))
    for pos in range(0, n, 250):
        got_a += sa.update(a.iloc[pos:min(pos + 250, n)])
        got_b += sb.update(b.iloc[pos:min(pos + 250, n)])
    got_a += sa.update(a.iloc[n:]) + sa.flush()
    got_b += sb.update(b.iloc[n:]) + sb.flush()
    assert (by_time(got_a), by_time(got_b)) == (reference[0], reference[1])


def test_running_direction_streams_without_a_plan(wiping_raw):
    X, y, X_test = wiping_raw
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        model = _raw_chain("running").fit(X[:20], y[:20])
    reference = model.predict_events(X_test[:2])
    for i, episode in enumerate(X_test[:2]):
        got = run_raw(model.stream(), episode,
                      random_sizes(len(episode), i, high=300))
        assert by_time(got) == reference[i]
    with pytest.raises(ValueError, match="direction='running' and needs no plan"):
        model.stream(start=(0, 0, 0), end=(1, 0, 0))


def test_raw_chain_nan_sample_warns_and_restarts(raw_chain, wiping_raw):
    episode = wiping_raw[2][0]
    values = episode.to_numpy().copy()
    values[1000] = np.nan
    online = raw_chain.stream(start=plan(episode)[0], end=plan(episode)[1])
    with pytest.warns(StreamGapWarning, match="NaN or infinite"):
        online.update(values[:2000], episode.index.to_numpy()[:2000])
    online.update(values[2000:], episode.index.to_numpy()[2000:])
    assert online.n_samples_seen_ == len(values)


def test_per_sample_steps_are_bitwise_in_any_chunking(wiping_raw):
    """Issue 20: payload removal and task frame give batch's rows exactly."""
    from skshapelet import GravityCompensator, TaskFrameTransformer

    X, _, X_test = wiping_raw
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        comp = GravityCompensator().fit(X)
    task = TaskFrameTransformer(direction=(0.6, 0.8)).fit(comp.transform(X[:2]))
    episode = X_test[0]
    batch_rows = task.transform(comp.transform([episode]))[0].to_numpy()
    values, times = episode.to_numpy(), episode.index.to_numpy()
    for size in (1, 13):
        rows = [task.stream_transform(comp.stream_transform(values[p:p + size],
                                                            times[p:p + size]),
                                      times[p:p + size])
                for p in range(0, 1300, size)]
        np.testing.assert_array_equal(np.concatenate(rows), batch_rows[:1300])
