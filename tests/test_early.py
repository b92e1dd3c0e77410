"""The early confirmation rule (issue 25): batch == stream, and how early it is."""

import copy

import numpy as np
import pytest

from skshapelet import WeakShapeletEventDetector
from skshapelet.detect._early import (
    early_hold,
    early_look_ahead,
    suppress_following,
)
from skshapelet.detect._minima import detect_events, relative_minima
from tests.test_online import (
    RATE,
    SHAPES,
    batch,
    by_time,
    make_episodes,
    make_stream,
    run,
)


@pytest.fixture(scope="module")
def early_detector():
    X, y = make_episodes(40, 0)
    return WeakShapeletEventDetector(sampling_rate=RATE, max_dims=2,
                                     suppression_window="early",
                                     random_state=0).fit(X, y)


@pytest.fixture(scope="module")
def early_stream():
    """Random events, then the bump twice within one shapelet length."""
    x = make_stream(1)
    rng = np.random.RandomState(3)
    tail = rng.normal(0.0, 0.1, (120, 6))
    channel, shape = SHAPES["bump"]
    for at in (20, 20 + len(shape) - 1):   # 13 apart: within one hold
        tail[at:at + len(shape), channel] += shape
    return np.concatenate([x, tail])


def naive_early(distances, delta, length):
    """Loop twin: strict minima within ±look-ahead, then the forward hold."""
    d = np.minimum(distances, delta)
    a, hold = early_look_ahead(length), early_hold(length)
    kept, last = [], None
    for i in range(1, len(d) - 1):
        lo, hi = max(0, i - a), min(len(d), i + a + 1)
        others = np.delete(d[lo:hi], i - lo)
        if np.all(d[i] < others):
            if last is None or i - last >= hold:
                kept.append(i)
            last = i
    return np.array(kept, dtype=np.intp)


@pytest.mark.parametrize("seed", range(12))
@pytest.mark.parametrize("length", [3, 8, 17, 50])
def test_batch_rule_equals_naive_twin(seed, length):
    rng = np.random.RandomState(seed)
    d = np.abs(np.cumsum(rng.normal(0, 0.1, 300))) + rng.uniform(0, 0.2, 300)
    d[rng.randint(0, 300, 20)] = d.min()  # ties
    np.testing.assert_array_equal(detect_events(d, 0.6, length, "early"),
                                  naive_early(d, 0.6, length))


def test_hold_keeps_first_and_drops_followers():
    starts = np.array([10, 12, 30, 31, 60])
    np.testing.assert_array_equal(suppress_following(starts, 20), [10, 60])
    np.testing.assert_array_equal(suppress_following(starts, 18), [10, 30, 60])
    # the minima before the hold are those of the look-ahead neighbourhood
    d = np.array([1, .4, 1, 1, .2, 1, 1, 1, .3, 1, 1.])
    np.testing.assert_array_equal(relative_minima(d, 1), [1, 4, 8])
    np.testing.assert_array_equal(detect_events(d, 0.9, 4, "early"), [1, 8])


@pytest.mark.parametrize("chunking", ["one", "seven", "whole"])
def test_stream_equals_batch(early_detector, early_stream, chunking):
    n = len(early_stream)
    sizes = {"one": [1] * n, "seven": [7] * (n // 7) + ([n % 7] if n % 7 else []),
             "whole": [n]}[chunking]
    ref = batch(early_detector, early_stream)
    assert ref  # the stream holds events
    assert by_time(run(early_detector.stream(), early_stream, sizes)) == ref


def test_hold_drops_the_repeat_in_batch_and_stream(early_detector, early_stream):
    late = [e for e in batch(early_detector, early_stream)
            if e[0] == "bump" and e[1] > len(early_stream) / RATE - 120 / RATE]
    half = copy.deepcopy(early_detector).set_params(
        suppression_window="half_shapelet")
    late_half = [e for e in batch(half, early_stream)
                 if e[0] == "bump" and e[1] > len(early_stream) / RATE - 120 / RATE]
    assert len(late_half) == 2 and len(late) == 1
    assert late[0][1] <= late_half[0][1] + early_look_ahead(
        early_detector.shapelets_["bump"].length) / RATE


def test_confirmed_look_ahead_samples_after_the_match_ends(early_detector,
                                                         early_stream):
    online = early_detector.stream()
    times = np.arange(len(early_stream)) / RATE
    seen = 0
    for k, sample in enumerate(early_stream):
        for label, t, _, delay in online.update(sample, times[k]):
            s = early_detector.shapelets_[label]
            start = int(round(t * RATE - s.length / 2))   # t = middle of the match
            end = start + s.length - 1
            assert k == end + early_look_ahead(s.length)  # not earlier, not later
            assert delay == times[k] - t
            seen += 1
    assert seen == len(batch(early_detector, early_stream)) - len(online.flush())
    assert seen > 0
    assert online.max_delay_samples_ == {
        s.label: s.length - 1 + early_look_ahead(s.length)
        for s in early_detector.shapelets_.values()}


def test_early_is_sooner_than_the_thesis_rule(early_detector, early_stream):
    thesis = copy.deepcopy(early_detector).set_params(suppression_window="shapelet")
    for det in (early_detector, thesis):
        events = run(det.stream(), early_stream, [len(early_stream)])
        det.median_delay_ = float(np.median([e[3] for e in events]))
    assert early_detector.median_delay_ < thesis.median_delay_


# ------------------------------------------------------------- plan-based rejection


def test_plan_drops_a_disallowed_label_online_and_offline(early_detector,
                                                          early_stream):
    times = np.arange(len(early_stream)) / RATE
    every = batch(early_detector, early_stream)
    labels = sorted({e[0] for e in every})
    assert len(labels) >= 2
    cut = float(np.median([e[1] for e in every]))
    plan = [(0.0, set(labels[1:])), (cut, {labels[0]})]
    offline = early_detector.predict_events([early_stream], allowed=[plan])[0]
    expected = [e for e in every
                if (e[0] in labels[1:] if e[1] < cut else e[0] == labels[0])]
    assert offline == expected and len(offline) < len(every)
    # the stream told the same steps, at the moment the plan changes
    for sizes in ([1] * len(early_stream), [7] * (len(early_stream) // 7 + 1)):
        online = early_detector.stream().set_allowed(plan[0][1], since=0.0)
        out, pos, changed = [], 0, False
        for size in sizes:
            chunk = early_stream[pos:pos + size]
            if not len(chunk):
                break
            if not changed and times[pos + len(chunk) - 1] >= cut:
                online.set_allowed(plan[1][1], since=cut)
                changed = True
            out += online.update(chunk, times[pos:pos + len(chunk)])
            pos += len(chunk)
        out += online.flush()
        assert by_time(out) == offline


def test_plan_for_the_whole_episode_and_errors(early_detector, early_stream):
    every = batch(early_detector, early_stream)
    keep = {every[0][0]}
    got = early_detector.predict_events([early_stream], allowed=[keep])[0]
    assert got == [e for e in every if e[0] in keep]
    assert early_detector.predict_events([early_stream], allowed=[None])[0] == every
    with pytest.raises(ValueError, match="one per episode"):
        early_detector.predict_events([early_stream], allowed=[keep, keep])
    with pytest.raises(TypeError, match="one entry per episode"):
        early_detector.predict_events([early_stream], allowed=keep)
    with pytest.raises(ValueError, match="must increase"):
        early_detector.predict_events([early_stream],
                                      allowed=[[(1.0, keep), (0.5, None)]])
    online = early_detector.stream().set_allowed(keep, since=2.0)
    with pytest.raises(ValueError, match="later than"):
        online.set_allowed(None, since=1.0)
    with pytest.raises(TypeError, match="label strings"):
        online.set_allowed("bump")


# ------------------------------------------------------------- the early fit


def test_candidates_end_at_the_extremum_too():
    from skshapelet.learn._candidates import Sources, _length_candidates

    x = np.zeros((60, 1))
    x[30, 0] = 5.0
    src = Sources.pack([x], [[np.array([30])]])
    centred = _length_candidates(src, 10, 2, np.array([0.1]))
    both = _length_candidates(src, 10, 2, np.array([0.1]), anchors=(0.5, 1.0))
    assert centred.starts.tolist() == [25]
    assert sorted(both.starts.tolist()) == [21, 25]   # window 21..30 ends at it


def test_prefer_early_needs_shared_detections_and_near_equal_scores():
    from skshapelet.learn._early_choice import completion_lead, prefer_early

    ref = (np.array([0, 1, 2, 3]), np.zeros(4), np.array([10, 10, 10, 10]))
    soon = (np.array([0, 1, 2, 3]), np.zeros(4), np.array([4, 4, 4, 4]))
    elsewhere = (np.array([0, 1, 2, 3]), np.zeros(4), np.array([40, 40, 40, 1]))
    assert completion_lead(ref, soon, 12, 12, 1, 1) == (6.0, 1.0)
    lead, shared = completion_lead(ref, elsewhere, 12, 12, 1, 1)
    assert shared == 0.25 and lead == 9.0
    found = [ref, elsewhere, soon]
    assert prefer_early(found, np.array([0.9, 0.9, 0.9]), 0, [12] * 3, [1] * 3) == 2
    assert prefer_early(found, np.array([0.9, 0.9, 0.8]), 0, [12] * 3, [1] * 3) == 0
    # a later candidate is never preferred
    assert prefer_early([soon, ref], np.array([0.9, 0.9]), 0, [12] * 2, [1] * 2) == 0
