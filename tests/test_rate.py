"""Sampling rates (issue 15 part 3, issue 20): rate-independent defaults and checks."""

import warnings

import numpy as np
import pandas as pd
import pytest

from skshapelet import WeakShapeletEventDetector
from skshapelet.core._rate import (
    SamplingRateWarning,
    check_rates,
    check_time_unit,
    decimation_factor,
    episode_rate,
)
from skshapelet.datasets import make_contact_episodes


def weak(y):
    return [{label for label, _ in ev} for ev in y]


@pytest.fixture(scope="module")
def fast_data():
    return make_contact_episodes(36, kinds=("double",), p_event=0.5,
                                 sampling_rate=200.0, random_state=1)


@pytest.fixture(scope="module")
def fast_model(fast_data):
    X, y = fast_data
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return WeakShapeletEventDetector(max_dims=1, random_state=0).fit(
            X[:30], weak(y[:30]))


def test_decimation_factor_and_rates():
    assert decimation_factor(500.0, 25.0) == 20
    assert decimation_factor(49.0, 25.0) == 1
    assert decimation_factor(1000.0, None) == 1
    assert episode_rate(np.arange(5) / 200.0) == pytest.approx(200.0)
    assert np.isnan(episode_rate(np.zeros(1)))


def test_a_200_hz_model_works_at_25_hz_with_2_s_shapelets(fast_model):
    assert fast_model.sampling_rate_ == pytest.approx(200.0)
    assert fast_model.working_rate_ == pytest.approx(25.0)
    assert fast_model.lengths_ == [16, 33, 50]  # 2 s at 25 Hz, as the thesis
    assert fast_model.resampler_ is not None
    assert fast_model.resampler_.factor_ == 8


def test_working_rate_none_uses_the_data_rate():
    X, y = make_contact_episodes(12, kinds=("double",), p_event=0.5,
                                 sampling_rate=50.0, random_state=0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        det = WeakShapeletEventDetector(working_rate=None, max_dims=1, n_lengths=1,
                                        random_state=0).fit(X, weak(y))
    assert det.resampler_ is None and det.working_rate_ == pytest.approx(50.0)
    assert det.lengths_ == [100]  # 2 s at 50 Hz


def test_stream_equals_batch_through_the_internal_decimation(fast_model, fast_data):
    X, _ = fast_data
    for episode in X[30:33]:
        ref = fast_model.predict_events([episode])[0]
        values, times = episode.to_numpy(), episode.index.to_numpy()
        for size in (1, 13, len(values)):
            online = fast_model.stream()
            got = []
            for a in range(0, len(values), size):
                got += online.update(values[a:a + size], times[a:a + size])
            got += online.flush()
            assert sorted((e[:3] for e in got), key=lambda e: (e[1], e[0])) == ref


def test_another_rate_warns(fast_model, fast_data):
    X, _ = fast_data
    slow = X[30].iloc[::3]  # 66.7 Hz: comes down to 33 Hz, not 25 Hz
    with pytest.warns(SamplingRateWarning, match="learned at 25 Hz"):
        fast_model.predict_events([slow])


def test_a_time_index_in_nanoseconds_is_an_error(fast_model, fast_data):
    X, y = fast_data
    ns = X[30].copy()
    ns.index = ns.index * 1e9
    with pytest.raises(ValueError, match="nanoseconds"):
        fast_model.predict_events([ns])
    bad = [x.set_axis(x.index * 1e9) for x in X[:4]]
    with pytest.raises(ValueError, match="training episodes.*nanoseconds"):
        WeakShapeletEventDetector().fit(bad, weak(y[:4]))


def test_check_rates_names_the_episode_and_units():
    check_rates([25.0, 25.1, np.nan], 25.0, 25.0, 25.0)  # fine, and too short
    with pytest.raises(ValueError, match="episode 1: .*milliseconds"):
        check_rates([25.0, 0.025], 25.0, None, 25.0)
    with pytest.warns(SamplingRateWarning, match="episode 0 .*12.5 Hz"):
        check_rates([12.5], 25.0, 25.0, 25.0)
    check_time_unit(500.0, "x")
    with pytest.raises(ValueError, match="median time step"):
        check_time_unit(1e7, "episode 2")


def test_numpy_input_at_another_sampling_rate_warns():
    rng = np.random.RandomState(0)
    X = [rng.normal(0, 0.05, (120, 1)) for _ in range(10)]
    for i in range(0, 10, 2):
        X[i][40:52, 0] += 3 * np.sin(np.linspace(0, np.pi, 12))
    y = [{"bump"} if i % 2 == 0 else set() for i in range(10)]
    det = WeakShapeletEventDetector(max_length=12, n_lengths=1, sigma_min=0.2,
                                    random_state=0).fit(X, y)
    det.predict_events(X[:1])  # same rate: silent
    det.set_params(sampling_rate=12.5)
    with pytest.warns(SamplingRateWarning):
        det.predict_events(X[:1])


def test_dataframe_rate_is_read_from_the_index(fast_model, fast_data):
    X, _ = fast_data
    frame = pd.DataFrame(X[30].to_numpy(), columns=X[30].columns,
                         index=pd.Index(np.arange(len(X[30])) / 200.0, name="time"))
    with warnings.catch_warnings():
        warnings.simplefilter("error", SamplingRateWarning)
        events = fast_model.predict_events([frame])
    # in seconds of the index (a rate taken as 25 Hz would put them past its
    # end), the events of the generator's own frame
    assert len(events[0]) and all(t <= frame.index[-1] for _, t, _ in events[0])
    assert list(events) == list(fast_model.predict_events([X[30]]))
