"""Tests of the sample-iterator adapter (issue 18): (timestamp, wrench[, pose])."""

import warnings

import numpy as np
import pytest

from skshapelet import stream_events
from tests.test_online import _raw_chain, by_time, plan, wiping_raw  # noqa: F401


@pytest.fixture(scope="module")
def raw_model(wiping_raw):  # noqa: F811
    X, y, _ = wiping_raw
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        return _raw_chain().fit(X[:16], y[:16])


def readings(episode, pose_form):
    """A driver's readings: (t, wrench, pose) in one of the accepted pose forms."""
    ft = episode[["fx", "fy", "fz", "tx", "ty", "tz"]].to_numpy()
    q = episode[["qx", "qy", "qz", "qw"]].to_numpy()
    p = episode[["px", "py", "pz"]].to_numpy()
    for k, t in enumerate(episode.index):
        if pose_form == "flat":
            yield float(t), ft[k], np.concatenate([p[k], q[k]])
        else:
            yield float(t), tuple(ft[k]), (p[k], q[k])


@pytest.mark.parametrize(("pose_form", "batch_size"), [("flat", 1), ("pair", 97)])
def test_pose_samples_through_the_raw_chain(raw_model, wiping_raw,  # noqa: F811
                                            pose_form, batch_size):
    episode = wiping_raw[2][0]
    reference = raw_model.predict_events([episode])[0]
    online = raw_model.stream(start=plan(episode)[0], end=plan(episode)[1])
    got = list(stream_events(online, readings(episode, pose_form),
                             batch_size=batch_size))
    assert by_time(got) == reference


def test_adapter_errors(raw_model, wiping_raw):  # noqa: F811
    episode = wiping_raw[2][0]
    online = raw_model.stream(start=plan(episode)[0], end=plan(episode)[1])
    with pytest.raises(ValueError, match="sample 0 has no pose.*qx"):
        list(stream_events(online, [(0.0, np.zeros(6))]))
    with pytest.raises(ValueError, match="sample 1: the wrench must be 6 numbers"):
        list(stream_events(online, [(0.0, np.zeros(6), np.r_[0, 0, 0, 0, 0, 0, 1.0]),
                                    (0.002, np.zeros(5))]))
    with pytest.raises(ValueError, match="sample 0: a pose must be 7 numbers"):
        list(stream_events(online, [(0.0, np.zeros(6), [1, 2])]))
    with pytest.raises(ValueError, match="sample 0: a pose given as a pair"):
        list(stream_events(online, [(0.0, np.zeros(6), ([0, 0], [0, 0, 0, 1]))]))
    with pytest.raises(ValueError, match="sample 0 must be"):
        list(stream_events(online, [np.zeros(7)]))
    with pytest.raises(ValueError, match="batch_size"):
        list(stream_events(online, [], batch_size=0))
