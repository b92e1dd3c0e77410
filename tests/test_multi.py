"""Several shapelets per label (issue 16 part 3, ``max_shapelets_per_label``).

A two-family event (``make_contact_episodes(kinds=("two_families",))``: a
sharp impact on fx in about half of its episodes, a slower push on fy/tz in
the others) is covered by two shapelets and not by one; the merged detections
of a label's shapelets are the same in batch and online on any chunking; the
model survives persistence, clone and old pickles.
"""

import pickle
import warnings

import joblib
import numpy as np
import pytest
from sklearn.base import clone

from skshapelet import WeakShapeletEventDetector
from skshapelet.datasets import make_contact_episodes
from skshapelet.detect._multi import (
    StreamMerger,
    cross_suppress,
    merge_found,
    merge_offsets,
)
from skshapelet.metrics import event_precision_recall_fscore

LABEL = "two_families"
PARAMS = dict(n_lengths=2, max_dims=1, random_state=0)


def _weak(y):
    return [{lab for lab, _ in ev} for ev in y]


@pytest.fixture(scope="module")
def data():
    X, y = make_contact_episodes(70, kinds=(LABEL, "double"), p_event=0.5,
                                 random_state=0)
    Xt, yt = make_contact_episodes(40, kinds=(LABEL, "double"), p_event=0.5,
                                   random_state=1)
    return X, y, Xt, yt


def _fit(X, y, k):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return WeakShapeletEventDetector(max_shapelets_per_label=k, **PARAMS).fit(
            X, _weak(y))


@pytest.fixture(scope="module")
def single(data):
    return _fit(data[0], data[1], 1)


@pytest.fixture(scope="module")
def multi(data):
    return _fit(data[0], data[1], 2)


def _recall(det, Xt, yt, label):
    p, r, f, _ = event_precision_recall_fscore(
        yt, list(det.predict_events(Xt)), dt_max=2.0, labels=[label], average=None)
    return float(p[0]), float(r[0])


# ------------------------------------------------------------------ learning


def test_two_families_need_two_shapelets(data, single, multi):
    _, _, Xt, yt = data
    assert len(single.shapelets_per_label_[LABEL]) == 1
    assert len(multi.shapelets_per_label_[LABEL]) == 2
    p1, r1 = _recall(single, Xt, yt, LABEL)
    p2, r2 = _recall(multi, Xt, yt, LABEL)
    assert r1 < 0.7            # one shapelet covers one family
    assert r2 >= 0.9 and p2 >= 0.9
    first, second = multi.shapelets_per_label_[LABEL]
    # the two families live on different channels
    assert set(first.channels).isdisjoint(second.channels)
    cover = multi.selection_report_[LABEL]["cover"][0]
    assert cover["kept"] and cover["weak_f1_with"] >= cover["weak_f1"] + 0.02
    assert cover["n_uncovered"] > 0


def test_first_shapelets_are_the_k1_model(data, single, multi):
    # k=1 is the thesis's model; k=2 only adds shapelets after it
    for lab in single.classes_:
        a, b = single.shapelets_[lab], multi.shapelets_[lab]
        assert np.array_equal(a.values, b.values) and a.delta == b.delta
        assert multi.shapelets_per_label_[lab][0] is multi.shapelets_[lab]
    # "double" keeps one shapelet: its detections do not change
    X = data[2]
    ev1 = [[e for e in ev if e[0] == "double"] for ev in single.predict_events(X)]
    ev2 = [[e for e in ev if e[0] == "double"] for ev in multi.predict_events(X)]
    assert ev1 == ev2
    assert len(multi.shapelets_per_label_["double"]) == 1


def test_k1_has_no_cover_search(single):
    assert all("cover" not in r for r in single.selection_report_.values())
    assert all(len(v) == 1 for v in single.shapelets_per_label_.values())


def test_extra_shapelet_needs_improvement(data):
    # a label every shapelet already covers gets no further shapelet
    X, y, _, _ = data
    det = _fit(X, [[e for e in ev if e[0] == "double"] for ev in y], 3)
    assert len(det.shapelets_per_label_["double"]) == 1
    assert det.selection_report_["double"]["cover"][0]["kept"] is False


def test_transform_has_one_column_per_shapelet(data, multi):
    X = data[2][:5]
    names = multi.get_feature_names_out()
    assert list(names) == ["bmd_double", f"bmd_{LABEL}", f"bmd_{LABEL}_2"]
    Z = multi.transform(X)
    assert Z.shape == (5, 3)
    first = multi.transform(X)[:, 1]
    assert np.array_equal(Z[:, 1], first)


@pytest.mark.parametrize("bad", [0, -1, 1.5, "2", None])
def test_bad_k_is_refused(data, bad):
    X, y = data[0][:10], data[1][:10]
    det = WeakShapeletEventDetector(max_shapelets_per_label=bad)
    with pytest.raises((ValueError, TypeError), match="max_shapelets_per_label"):
        det.fit(X, _weak(y))


def test_clone_and_get_params():
    det = WeakShapeletEventDetector(max_shapelets_per_label=3)
    assert det.get_params()["max_shapelets_per_label"] == 3
    assert clone(det).max_shapelets_per_label == 3
    assert WeakShapeletEventDetector().max_shapelets_per_label == 1


# -------------------------------------------------------------- persistence


def test_joblib_round_trip(tmp_path, data, multi):
    path = tmp_path / "m.joblib"
    joblib.dump(multi, path)
    loaded = joblib.load(path)
    assert [len(v) for v in loaded.shapelets_per_label_.values()] == [
        len(v) for v in multi.shapelets_per_label_.values()]
    assert list(loaded.predict_events(data[2])) == list(multi.predict_events(data[2]))


def test_skops_round_trip(tmp_path, data, multi):
    pytest.importorskip("skops.io")
    from skshapelet.core._persistence import load_model, save_model

    path = tmp_path / "m.skops"
    assert save_model(multi, path) == "skops"
    loaded = load_model(path)
    assert len(loaded.shapelets_per_label_[LABEL]) == 2
    assert list(loaded.predict_events(data[2])) == list(multi.predict_events(data[2]))


def test_pickle_of_an_earlier_version_loads(data, single):
    # a model saved before max_shapelets_per_label existed
    state = single.__getstate__()
    state.pop("shapelets_per_label_")
    state.pop("max_shapelets_per_label")
    old = WeakShapeletEventDetector.__new__(WeakShapeletEventDetector)
    old.__setstate__(state)
    loaded = pickle.loads(pickle.dumps(old))
    assert loaded.max_shapelets_per_label == 1
    assert set(loaded.shapelets_per_label_) == set(single.classes_)
    assert list(loaded.predict_events(data[2])) == list(single.predict_events(data[2]))


# ------------------------------------------------------------ stream == batch


def _stream(online, stream, sizes):
    events, at = [], 0
    for size in sizes:
        events += online.update(stream[at:at + size])
        at += size
        if at >= len(stream):
            break
    if at < len(stream):
        events += online.update(stream[at:])
    events += online.flush()
    return events


@pytest.mark.parametrize("chunking", ["samples", "random", "block", "whole"])
def test_stream_equals_batch_for_multi_shapelet_labels(data, multi, chunking):
    X = data[2]
    stream = np.concatenate([x.to_numpy() for x in X[:12]])
    batch = multi.predict_events([stream])[0]
    assert sum(e[0] == LABEL for e in batch) >= 4
    rng = np.random.RandomState(3)
    sizes = {"samples": [1] * len(stream),
             "random": rng.randint(1, 90, size=len(stream)),
             "block": [700] * len(stream),
             "whole": [len(stream)]}[chunking]
    online = multi.stream()
    events = _stream(online, stream, sizes)
    assert sorted(e[:3] for e in events) == sorted(batch)
    # every event is emitted no later than the label's announced delay
    rate = multi.sampling_rate_
    for label, _, _, delay in events:
        assert 0 <= delay <= (online.max_delay_samples_[label] + 1) / rate + 1e-9


def test_multi_label_delay_includes_the_merge(multi):
    online = multi.stream()
    one = [s.length - 1 + s.length for s in multi.shapelets_per_label_[LABEL]]
    assert online.max_delay_samples_[LABEL] > max(one)


# --------------------------------------------------------------- merge rule


def test_cross_suppress_rule():
    # conflicts only between different shapelets within 2 * max(order)
    keep = cross_suppress([40, 42, 200, 205], [0.5, 0.3, 0.9, 0.1],
                          [0, 1, 0, 0], [10, 8, 10, 10])
    assert keep.tolist() == [False, True, True, True]   # same rank: no conflict
    # the distance is 2 * max(order): 20 conflicts, 21 does not
    assert cross_suppress([0, 20], [0.5, 0.4], [0, 1], [10, 4]).tolist() == [
        False, True]
    assert cross_suppress([0, 21], [0.5, 0.4], [0, 1], [10, 4]).tolist() == [
        True, True]
    # local, not greedy: a suppressed detection still suppresses
    keep = cross_suppress([0, 15, 30], [0.3, 0.2, 0.1], [0, 1, 0], [8, 8, 8])
    assert keep.tolist() == [False, False, True]


def test_merge_found_per_episode():
    a = (np.array([0, 1]), np.array([0.2, 0.2]), np.array([10, 10]))
    b = (np.array([1]), np.array([0.1]), np.array([11]))
    ep, start, rank = merge_found([a, b], [8, 8], [0.5, 0.5], [8, 8])
    assert ep.tolist() == [0, 1] and rank.tolist() == [0, 1]


def test_stream_merger_equals_cross_suppress_on_random_detections():
    rng = np.random.RandomState(0)
    lengths, orders = [16, 33, 50], [16, 33, 50]
    deltas = [0.5, 0.6, 0.7]
    offsets = merge_offsets(lengths, orders)
    assert offsets.shape == (3,)
    for trial in range(30):
        n = 2000
        dets = []  # (rank, start, distance)
        for r, (length, order) in enumerate(zip(lengths, orders)):
            starts = np.sort(rng.choice(n - length, size=rng.randint(0, 40),
                                        replace=False))
            # Alg. 6 keeps one shapelet's detections more than order apart
            kept = []
            for s in starts:
                if not kept or s - kept[-1] > order:
                    kept.append(s)
            dists = rng.choice([0.1, 0.2, 0.3], size=len(kept)) * deltas[r]
            dets += [(r, int(s), float(d)) for s, d in zip(kept, dists)]
        members = {r: ("x", r, lengths[r], orders[r]) for r in range(3)}
        merger = StreamMerger(members, dict(enumerate(deltas)))
        # detections arrive when Alg. 6 confirms them: order + length after
        # their start
        confirm = sorted(dets, key=lambda d: d[1] + orders[d[0]] + lengths[d[0]])
        got, j = [], 0
        stop = n if trial % 2 else n // 2    # half the segments end early
        for seen in range(1, stop + 1):
            while j < len(confirm) and (confirm[j][1] + orders[confirm[j][0]]
                                        + lengths[confirm[j][0]]) == seen:
                r, s, d = confirm[j]
                merger.add(r, s, (r, s, d, 0.0))
                j += 1
            for (r, s, _, _), due in merger.release(seen):
                assert due <= seen
                got.append((r, s))
        got += [(e[0], e[1]) for e in merger.finish()]
        # the batch rule on the detections of the segment
        arrived = confirm[:j]
        ranks = [r for r, _, _ in arrived]
        keep = cross_suppress([2 * s + lengths[r] for r, s, _ in arrived],
                              [d / deltas[r] for r, _, d in arrived], ranks,
                              [orders[r] for r in ranks])
        assert sorted(got) == sorted((r, s) for (r, s, _), k in zip(arrived, keep)
                                     if k)
        assert len(got) == len(set(got))
