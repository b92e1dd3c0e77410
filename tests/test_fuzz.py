"""Random collections through fit, predict and stream (issue 10, SPEC §5).

A hypothesis test draws collections of 0-6 episodes of 0-500 samples, 1-8
channels at scales from 1e-9 to 1e6 (constant channels included), as lists of
arrays, 3-D arrays or DataFrames with shuffled named columns and a random time
base, with weak or timed labels drawn from a small pool (sometimes integers),
and tiny detector configurations. Only the documented outcomes are allowed:

- errors: a ValueError for an empty collection, an empty episode or a
  collection with no episode as long as the longest shapelet;
- warnings: UserWarnings for skipped episodes, unlearnable labels and
  converted labels; never a RuntimeWarning or any other warning.

When fitting works, the results must be well formed (events of learned labels
inside their episode, in time order, below the shapelet's threshold; finite
transform features; bag labels equal to the event labels), must not depend
on the DataFrame column order, and the online detector fed the episode in
random chunks (DataFrame chunks, or numpy chunks with the index values as
timestamps, float seconds or datetimes) must return exactly the batch events.
A quarter of the DataFrame collections have a tz-naive or tz-aware
DatetimeIndex.

The seed is fixed (``derandomize=True``) so CI runs the same examples.
"""

import re
import warnings

import numpy as np
import pandas as pd
import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from skshapelet import WeakShapeletEventDetector
from skshapelet.core._data import timedelta_seconds

LABELS = ("a", "b", "c")
NAMES = ("fx", "fy", "fz", "tx", "ty", "tz", "qx", "px", "force", "ch1")
BUMP = np.sin(np.linspace(0.0, np.pi, 8))

ALLOWED_ERRORS = re.compile(
    r"^X is empty|^episode \d+ has no samples|"
    r"^every episode is shorter than the longest shapelet"
)
ALLOWED_WARNINGS = re.compile(
    r"shorter than the longest shapelet .* are skipped: episode \d+|"
    r"label .* cannot be learned|"
    r"non-string label\(s\) .* converted with str\(\)|"
    r"weak labels do not tell which shape is the event|"
    r"these labels may not work: |"
    r"besides the force/torque channels .* the episodes have the columns"
)


@st.composite
def collections(draw):
    """``(X, y, lengths, kind)`` of a random collection."""
    kind = draw(st.sampled_from(["arrays", "array3d", "frames"]))
    n_episodes = draw(st.integers(0, 6))
    n_channels = draw(st.integers(1, 8))
    if kind == "array3d":
        lengths = [draw(st.integers(0, 500))] * n_episodes
    else:
        lengths = draw(st.lists(st.integers(0, 500), min_size=n_episodes,
                                max_size=n_episodes))
    log_scale = draw(st.lists(st.floats(-9.0, 6.0), min_size=n_channels,
                              max_size=n_channels))
    constant = draw(st.lists(st.booleans(), min_size=n_channels,
                             max_size=n_channels))
    seed = draw(st.integers(0, 2**32 - 1))
    timed = draw(st.booleans())
    int_labels = draw(st.integers(0, 9)) == 0
    rng = np.random.default_rng(seed)
    scale = 10.0 ** np.asarray(log_scale)
    X, y = [], []
    for n in lengths:
        x = rng.standard_normal((n, n_channels)) * scale
        x += rng.uniform(-5, 5, n_channels) * scale  # offsets
        x[:, np.asarray(constant)] = (3.0 * scale)[np.asarray(constant)]
        events = []
        for k, label in enumerate(LABELS):
            if rng.random() < 0.5 and n > len(BUMP) + 2:
                at = int(rng.integers(1, n - len(BUMP)))
                x[at:at + len(BUMP), k % n_channels] += 6 * scale[k % n_channels] \
                    * BUMP
                events.append((k + 1 if int_labels else label, at + len(BUMP) / 2))
        X.append(x)
        y.append(events)
    if kind == "frames":
        names = list(draw(st.permutations(NAMES)))[:n_channels]
        rate = draw(st.sampled_from([25.0, 100.0, 500.0]))
        t0 = draw(st.sampled_from([0.0, -3.5, 1000.0]))
        clock = draw(st.sampled_from([None, None, "naive", "UTC"]))
        if clock is None:
            X = [pd.DataFrame(x, columns=names, index=pd.Index(
                t0 + np.arange(len(x)) / rate, name="time")) for x in X]
        else:  # a DatetimeIndex: times count from each episode's first stamp
            start = pd.Timestamp("2026-01-01 12:00", tz=None if clock == "naive"
                                 else clock) + pd.to_timedelta(t0, unit="s")
            X = [pd.DataFrame(x, columns=names, index=start + pd.to_timedelta(
                np.arange(len(x)) * int(1e9 / rate), unit="ns")) for x in X]
        times = [episode_times(X, i, rate) for i in range(len(X))]
    else:
        times = [np.arange(n) / 25.0 for n in lengths]
        if kind == "array3d" and n_episodes:
            X = np.stack(X) if lengths[0] else np.zeros((n_episodes, 0, n_channels))
    # event "times" so far are sample positions: turn them into seconds
    y = [[(lab, float(t[int(pos)])) for lab, pos in ev] for ev, t in zip(y, times)]
    if not timed:
        forms = [set, list, frozenset, tuple]
        y = [forms[i % 4](lab for lab, _ in ev) for i, ev in enumerate(y)]
    return X, y, lengths, kind


@st.composite
def detectors(draw):
    return WeakShapeletEventDetector(
        metric=draw(st.sampled_from(["euclidean", "manhattan", "angular"])),
        threshold=draw(st.sampled_from([0.2, 0.5, "kde", "max_ig"])),
        max_length=draw(st.sampled_from([4, 10, 16])),
        n_lengths=draw(st.integers(1, 2)),
        max_dims=draw(st.integers(1, 2)),
        sigma_min=draw(st.sampled_from([None, "auto", 0.0])),
        extrema_window=draw(st.sampled_from([None, 5])),
        # the collections are drawn at any rate up to 100 Hz: detect at the
        # data's own rate (the decimation to 25 Hz has tests of its own, in
        # tests/test_rate.py)
        working_rate=None,
        random_state=0,
    )


def check_warnings(caught):
    for w in caught:
        assert issubclass(w.category, UserWarning), (w.category, str(w.message))
        assert ALLOWED_WARNINGS.search(str(w.message)), str(w.message)


def episode_times(X, i, sampling_rate):
    if isinstance(X, list) and isinstance(X[i], pd.DataFrame):
        index = X[i].index
        if isinstance(index, pd.DatetimeIndex):
            return timedelta_seconds(index - index[0]) if len(index) else \
                np.empty(0)
        return index.to_numpy()
    return np.arange(len(X[i])) / sampling_rate


def chunks(n, rng):
    sizes = []
    while sum(sizes) < n:
        sizes.append(int(min(rng.integers(1, 60), n - sum(sizes))))
    return sizes


@settings(max_examples=250, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(data=collections(), det=detectors(), stream_seed=st.integers(0, 1000))
def test_random_collections_fit_predict_stream(data, det, stream_seed):
    X, y, lengths, kind = data
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            det.fit(X, y)
        except ValueError as exc:
            assert ALLOWED_ERRORS.search(str(exc)), str(exc)
            event("fit refused: " + re.sub(r"\d+", "<i>",
                                           ALLOWED_ERRORS.search(str(exc)).group()))
            if re.search("has no samples", str(exc)):
                assert 0 in lengths
            elif re.search("X is empty", str(exc)):
                assert not lengths
            else:
                assert max(lengths) < det.max_length
            return
    check_warnings(caught)
    event(f"fitted, {len(det.classes_)} label(s) learned")
    assert set(det.classes_) <= {str(lab) for lab in LABELS} | {"1", "2", "3"}

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        events = det.predict_events(X)
        features = det.transform(X)
        bags = det.predict_labels(X)
    assert not caught, [str(w.message) for w in caught]

    n = len(lengths)
    assert events.shape == (n,) and features.shape == (n, len(det.classes_))
    assert np.all(np.isfinite(features)) and np.all(features >= 0)
    if det.metric != "angular":
        assert np.all(features <= 2.0 + 1e-9)  # Theorem 1
    for i, ev in enumerate(events):
        t = episode_times(X, i, det.sampling_rate)
        assert bags[i] == {e[0] for e in ev}
        assert [e[1] for e in ev] == sorted(e[1] for e in ev)
        for label, time, distance in ev:
            assert label in det.shapelets_
            assert t[0] <= time <= t[-1]
            assert 0 <= distance < det.shapelets_[label].delta

    if kind == "frames":
        # matched by name: another column order gives the same events
        shuffled = [x[list(x.columns[::-1])] for x in X]
        assert [list(e) for e in det.predict_events(shuffled)] == \
            [list(e) for e in events]

    # streaming equals batch, in any chunking
    rng = np.random.default_rng(stream_seed)
    i = int(rng.integers(n))
    episode = X[i]
    online = det.stream()
    got = []
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        start = 0
        as_numpy = bool(rng.integers(2))  # frames: numpy chunks with timestamps
        for size in chunks(lengths[i], rng):
            if isinstance(episode, pd.DataFrame) and as_numpy:
                names = list(det.feature_names_in_)
                got += online.update(episode[names].iloc[start:start + size]
                                     .to_numpy(), episode.index[start:start + size])
            elif isinstance(episode, pd.DataFrame):
                got += online.update(episode.iloc[start:start + size])
            else:
                got += online.update(np.asarray(episode)[start:start + size])
            start += size
        got += online.flush()
    assert not caught, [str(w.message) for w in caught]
    assert sorted(e[:3] for e in got) == sorted(events[i])
    event("stream emitted events" if got else "stream emitted nothing")


@pytest.mark.parametrize("seed", range(40))
def test_stream_equals_batch_bitwise_angular_multichannel(seed):
    """Regression: the angular dot product once differed in the last bit."""
    rng = np.random.default_rng(seed)
    X, y = [], []
    for e in range(6):
        x = rng.standard_normal((120, 4))
        labels = set()
        if e % 2:
            at = rng.integers(5, 100)
            x[at:at + 8, 1] += 6 * BUMP
            labels = {"a"}
        X.append(x)
        y.append(labels)
    det = WeakShapeletEventDetector(metric="angular", max_length=4, n_lengths=1,
                                    max_dims=2, threshold=0.2, random_state=0)
    det.fit(X, y)
    for x in X:
        online = det.stream()
        streamed = online.update(x) + online.flush()
        assert sorted(e[:3] for e in streamed) == det.predict_events([x])[0]
