import warnings

import numpy as np
import pandas as pd
import pytest
from sklearn.base import clone
from sklearn.exceptions import NotFittedError
from sklearn.utils._param_validation import InvalidParameterError

from skshapelet import Shapelet, WeakShapeletEventDetector
from skshapelet.core._normalization import np_normalize

from ._synthetic import make_toy_events

FAST = dict(max_length=20, n_lengths=2, max_dims=2, random_state=0)


@pytest.fixture(scope="module")
def toy():
    return make_toy_events(40, seed=0)


@pytest.fixture(scope="module")
def fitted(toy):
    X, y = toy
    return WeakShapeletEventDetector(**FAST).fit(X, y)


def _same_model(a, b):
    """The same bits: what one computation gives on one machine (any n_jobs,
    any BLAS thread count; docs/reliability.md)."""
    assert list(a.classes_) == list(b.classes_)
    for lab in a.classes_:
        sa, sb = a.shapelets_[lab], b.shapelets_[lab]
        np.testing.assert_array_equal(sa.values, sb.values)
        assert (sa.channels, sa.delta, sa.info_gain, sa.quality, sa.source_episode,
                sa.source_start) == (sb.channels, sb.delta, sb.info_gain,
                                     sb.quality, sb.source_episode, sb.source_start)


#: Two computations of the same model whose float32 products differ in shape
#: (a screened search reuses the sample's distances, computed in other tiles):
#: the same shapelets and gain; delta and quality within DELTA_RTOL, because a
#: KDE threshold at a nearly tangent crossing of the two log-densities moves
#: like the square root of the distances' float32 rounding (measured up to
#: 1.1e-3 with OPENBLAS_CORETYPE=Haswell; docs/reliability.md).
DELTA_RTOL, GAIN_ATOL = 5e-3, 1e-6


def _close_model(a, b):
    assert list(a.classes_) == list(b.classes_)
    for lab in a.classes_:
        sa, sb = a.shapelets_[lab], b.shapelets_[lab]
        np.testing.assert_array_equal(sa.values, sb.values)
        assert (sa.channels, sa.source_episode, sa.source_start) == (
            sb.channels, sb.source_episode, sb.source_start)
        assert sa.info_gain == pytest.approx(sb.info_gain, abs=GAIN_ATOL)
        np.testing.assert_allclose([sa.delta, sa.quality], [sb.delta, sb.quality],
                                   rtol=DELTA_RTOL, atol=1e-6)


def test_learns_every_label_and_finds_the_events(toy, fitted):
    X, y = toy
    assert list(fitted.classes_) == ["bump", "step", "wave"]
    for lab, s in fitted.shapelets_.items():
        assert isinstance(s, Shapelet) and s.label == lab
        assert s.values.shape == (s.length, len(s.channels))
        assert 0 < s.delta < 2 and s.info_gain > 0.9
    # the shapelet of every label comes from its own channel
    assert "fx" in fitted.shapelets_["bump"].channels
    assert "fz" in fitted.shapelets_["step"].channels
    assert "ty" in fitted.shapelets_["wave"].channels
    X_test, y_test = make_toy_events(20, seed=1)
    from skshapelet.metrics import event_precision_recall_fscore

    p, r, f, _ = event_precision_recall_fscore(
        y_test, fitted.predict_events(X_test), average="macro")
    # KDE-delta sits close to the quiet episodes' distance of 1 here (thesis
    # Fig. 3.9 right), so a shifted half-match of the wave is reported too
    assert r == 1.0 and p > 0.8
    fixed = WeakShapeletEventDetector(threshold=0.2, **FAST).fit(X, y)
    assert fixed.score(X_test, y_test) > 0.95


def test_shapelets_come_from_the_true_events(toy, fitted):
    X, y = toy
    for lab, s in fitted.shapelets_.items():
        times = [t for label, t in y[s.source_episode] if label == lab]
        assert times, f"{lab} shapelet cut from an episode without the event"
        assert min(abs(t - s.source_time) for t in times) < 1.0


def test_predict_events_form(toy, fitted):
    X, _ = toy
    events = fitted.predict_events(X[:5])
    assert isinstance(events, np.ndarray) and events.dtype == object
    assert events.shape == (5,)
    for ev in events:
        assert isinstance(ev, list)
        assert [e[1] for e in ev] == sorted(e[1] for e in ev)
        for e in ev:
            assert isinstance(e[0], str) and isinstance(e[1], float)
            assert isinstance(e[2], float)
    assert list(fitted.predict(X[:5])) == list(events)
    labels = fitted.predict_labels(X[:5])
    assert all(lab == frozenset(e[0] for e in ev) for lab, ev in zip(labels, events))


def test_transform_and_feature_names(toy, fitted):
    X, y = toy
    Z = fitted.transform(X)
    assert Z.shape == (len(X), 3)
    assert list(fitted.get_feature_names_out()) == ["bmd_bump", "bmd_step", "bmd_wave"]
    has = np.array([any(lab == "bump" for lab, _ in ev) for ev in y])
    # the bump shapelet's feature separates the episodes (thesis Fig. 3.2)
    delta = fitted.shapelets_["bump"].delta
    assert np.all(Z[has, 0] < delta) and np.all(Z[~has, 0] >= delta)
    assert np.all((Z >= 0) & (Z <= 2))


def test_numpy_and_3d_input_match_dataframes(toy, fitted):
    X, _ = toy
    arrays = [x.to_numpy() for x in X[:6]]
    ev_df = fitted.predict_events(X[:6])
    ev_np = fitted.predict_events(arrays)
    ev_3d = fitted.predict_events(np.stack(arrays))
    assert list(ev_df) == list(ev_np) == list(ev_3d)


def test_fit_uses_only_the_label_sets(toy):
    X, y = toy
    sets = [{lab for lab, _ in ev} for ev in y]
    shifted = [[(lab, 0.0) for lab, _ in ev] for ev in y]
    a = WeakShapeletEventDetector(**FAST).fit(X, y)
    b = WeakShapeletEventDetector(**FAST).fit(X, sets)
    c = WeakShapeletEventDetector(**FAST).fit(X, shifted)
    _same_model(a, b)
    _same_model(a, c)


def test_deterministic(toy):
    # independence of n_jobs and BLAS threads, with the work really on two
    # workers: tests/test_reliability_determinism.py
    X, y = toy
    a = WeakShapeletEventDetector(**FAST).fit(X, y)
    b = WeakShapeletEventDetector(**FAST).fit(X, y)
    _same_model(a, b)
    assert list(a.predict_events(X)) == list(b.predict_events(X))


def test_channel_order_of_dataframes_does_not_matter(toy, fitted):
    X, y = toy
    reordered = [x[x.columns[::-1]] for x in X]
    _same_model(fitted, WeakShapeletEventDetector(**FAST).fit(reordered, y))
    assert list(fitted.predict_events(reordered[:5])) == list(
        fitted.predict_events(X[:5]))


@pytest.mark.parametrize("metric", ["euclidean", "manhattan", "angular"])
@pytest.mark.parametrize("threshold", ["kde", "max_ig", 0.2])
def test_every_metric_and_threshold_method(toy, metric, threshold):
    X, y = toy
    if metric == "angular" and threshold == 0.2:
        threshold = 0.05  # angular distances are about half the squared euclidean
    det = WeakShapeletEventDetector(metric, threshold=threshold, **FAST).fit(X, y)
    assert len(det.classes_) == 3
    X_test, y_test = make_toy_events(20, seed=2)
    assert det.score(X_test, y_test) > 0.8


def test_thesis_toy_example():
    """Thesis Fig. 3.1/3.2: four 1-D series, the shape unique to l1 wins."""
    rate = 25.0
    flat = np.zeros(60)
    common = np.r_[np.zeros(5), np.linspace(0, 1, 5), np.ones(5), np.zeros(5)]
    unique = np.r_[np.zeros(4), np.sin(np.linspace(0, 2 * np.pi, 12)), np.zeros(4)]
    rng = np.random.RandomState(0)

    def series(parts):
        x = flat.copy()
        for start, shape in parts:
            x[start:start + len(shape)] += shape
        return (x + rng.normal(0, 0.01, x.size))[:, None]

    X = [series([(10, common)]), series([(5, common), (35, unique)]),
         series([(30, unique), (5, common)]), series([(20, common)])]
    y = [set(), {"l1"}, {"l1"}, set()]
    X, y = X * 3, y * 3  # a few copies so that the KDE has points
    det = WeakShapeletEventDetector(max_length=20, n_lengths=1, sigma_min=0.05,
                                    random_state=0).fit(X, y)
    s = det.shapelets_["l1"]
    assert s.source_episode % 4 in (1, 2)
    start = 35 if s.source_episode % 4 == 1 else 30
    assert abs(s.source_start - start) <= 10
    events = det.predict_events(X[:4])
    assert [len(e) for e in events] == [0, 1, 1, 0]
    assert abs(events[1][0][1] - (35 + 10) / rate) < 0.5


def test_label_in_every_episode_is_skipped(toy):
    X, y = toy
    y2 = [list(ev) + [("always", 0.1)] for ev in y]
    with pytest.warns(UserWarning, match="'always' cannot be learned"):
        det = WeakShapeletEventDetector(**FAST).fit(X, y2)
    assert "always" not in det.classes_ and "always" in det.skipped_labels_


def test_short_episodes_are_skipped_with_a_warning(toy):
    X, y = toy
    X2 = list(X) + [X[0].iloc[:10]]
    y2 = list(y) + [[]]
    with pytest.warns(UserWarning, match="episode 40"):
        det = WeakShapeletEventDetector(**FAST).fit(X2, y2)
    assert det.predict_events([X[0].iloc[:5]])[0] == []
    assert np.all(det.transform([X[0].iloc[:5]]) == 2.0)


def test_no_episode_long_enough_raises(toy):
    X, y = toy
    with pytest.raises(ValueError, match="shorter than the longest shapelet"):
        WeakShapeletEventDetector(**FAST).fit([x.iloc[:5] for x in X],
                                              [{lab for lab, _ in ev} for ev in y])


def test_not_fitted_and_invalid_parameters(toy):
    X, y = toy
    with pytest.raises(NotFittedError):
        WeakShapeletEventDetector().predict_events(X)
    with pytest.raises(InvalidParameterError):
        WeakShapeletEventDetector(metric="cosine").fit(X, y)
    with pytest.raises(InvalidParameterError):
        WeakShapeletEventDetector(threshold=-1.0).fit(X, y)
    with pytest.raises(InvalidParameterError):
        WeakShapeletEventDetector(max_length=1).fit(X, y)


def test_predict_with_other_channels_raises(toy, fitted):
    X, _ = toy
    with pytest.raises(ValueError, match="episode 0 has channels"):
        fitted.predict_events([X[0].drop(columns="fx")])
    with pytest.raises(ValueError, match="episode 0 has 5 channels"):
        fitted.predict_events([X[0].to_numpy()[:, :5]])


def test_score_needs_timed_labels(toy, fitted):
    X, y = toy
    with pytest.raises(ValueError, match="timed form"):
        fitted.score(X, [{lab for lab, _ in ev} for ev in y])


@pytest.mark.parametrize("spec, expected", [
    (None, [0.4, 0.4, 0.4, 0.08, 0.08, 0.08]),
    ({"f": 0.3, "t": 0.05, "tz": 0.01}, [0.3, 0.3, 0.3, 0.05, 0.05, 0.01]),
    (0.2, [0.2] * 6),
    (np.arange(6) / 10, list(np.arange(6) / 10)),
])
def test_sigma_min_forms(toy, spec, expected):
    X, y = toy
    det = WeakShapeletEventDetector(sigma_min=spec, **FAST).fit(X, y)
    np.testing.assert_allclose(det.sigma_min_, expected)


def test_sigma_min_auto_estimates_the_noise_floor(toy):
    X, y = toy
    det = WeakShapeletEventDetector(sigma_min="auto", **FAST).fit(X, y)
    # force noise 0.05, torque noise 0.01 in the toy data
    assert np.all((det.sigma_min_[:3] > 0.05) & (det.sigma_min_[:3] < 0.3))
    assert np.all((det.sigma_min_[3:] > 0.01) & (det.sigma_min_[3:] < 0.06))
    assert len(det.classes_) == 3


def test_sigma_min_errors(toy):
    X, y = toy
    with pytest.raises(ValueError, match="no entry for channel"):
        WeakShapeletEventDetector(sigma_min={"f": 0.4}, **FAST).fit(X, y)
    with pytest.raises(ValueError, match="6 channels"):
        WeakShapeletEventDetector(sigma_min=[0.1, 0.2], **FAST).fit(X, y)


def test_given_normalizer_is_used(toy):
    from skshapelet import NpNormalizer

    X, y = toy
    det = WeakShapeletEventDetector(normalizer=NpNormalizer(2, sigma_min=0.3),
                                    **FAST).fit(X, y)
    np.testing.assert_allclose(det.sigma_min_, 0.3)
    with pytest.warns(UserWarning, match="Theorem 1"):
        WeakShapeletEventDetector(normalizer=NpNormalizer(1, sigma_min=0.3),
                                  **FAST).fit(X, y)


def test_n_candidates_shrink_at_every_stage(fitted):
    n = fitted.n_candidates_
    assert n["windows"] >= n["extrema"] >= n["nonzero"] >= n["clusters"] > 0


def test_clone_and_params_round_trip():
    det = WeakShapeletEventDetector("angular", threshold=0.1, sigma_min={"f": 0.2})
    params = det.get_params()
    other = clone(det)
    assert other.get_params() == params
    other.set_params(max_dims=2)
    assert other.max_dims == 2 and det.max_dims == 3


def test_stored_shapelet_is_normalised(fitted):
    for s in fitted.shapelets_.values():
        again = np_normalize(s.values[None], 2, 0.0)[0]
        nonzero = np.any(s.values != 0, axis=0)
        np.testing.assert_allclose(again[:, nonzero], s.values[:, nonzero],
                                   atol=1e-12)


def test_fit_does_not_keep_training_data(toy, fitted):
    for value in vars(fitted).values():
        assert not isinstance(value, (list, pd.DataFrame)) or len(value) < 10


def test_warning_free_fit_on_clean_data(toy, fitted):
    X, y = toy
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        det = WeakShapeletEventDetector(**FAST).fit(X, y)
    # and it learned every label (the same model as the module's)
    assert set(det.classes_) == {lab for ev in y for lab, _ in ev}
    _same_model(det, fitted)


# ---------------------------------------------------------------- screening
def test_stratified_sample_keeps_every_label_learnable():
    from skshapelet.learn._search import stratified_sample

    rng = np.random.RandomState(0)
    membership = rng.rand(4, 300) < np.array([[0.02], [0.3], [0.5], [0.97]])
    for size in (20, 64, 150):
        idx = stratified_sample(membership, size, np.random.RandomState(1), 8)
        assert np.all(np.diff(idx) > 0) and idx.size >= size
        sub = membership[:, idx]
        for row, sub_row in zip(membership, sub):
            rare, sub_rare = (row, sub_row) if row.sum() <= 150 else (~row, ~sub_row)
            need_rare = min(rare.sum(), max(8, size * rare.sum() // 300))
            assert sub_rare.sum() >= need_rare
            assert (~sub_rare).sum() >= min((~rare).sum(), max(8, size - need_rare))
        # the minimum per class only adds episodes to the rare class
        assert idx.size <= size + 8 * len(membership)
        np.testing.assert_array_equal(
            idx, stratified_sample(membership, size, np.random.RandomState(1), 8))
    np.testing.assert_array_equal(
        stratified_sample(membership, 300, np.random.RandomState(0)), np.arange(300))
    np.testing.assert_array_equal(
        stratified_sample(membership, None, np.random.RandomState(0)), np.arange(300))


def test_screening_with_room_for_every_centre_is_exhaustive(toy):
    X, y = toy
    exhaustive = WeakShapeletEventDetector(**FAST, screen_size=None).fit(X, y)
    screened = WeakShapeletEventDetector(**FAST, screen_size=8,
                                         screen_top_k=10**6).fit(X, y)
    _close_model(exhaustive, screened)
    assert screened.n_candidates_["screened"] == screened.n_candidates_["clusters"]
    # fewer episodes than screen_size: no screening at all
    _same_model(exhaustive, WeakShapeletEventDetector(**FAST).fit(X, y))


@pytest.mark.parametrize("threshold", ["kde", "max_ig", 0.2])
def test_screening_keeps_the_best_centres(toy, threshold):
    X, y = toy
    exhaustive = WeakShapeletEventDetector(**FAST, threshold=threshold,
                                           screen_size=None).fit(X, y)
    det = WeakShapeletEventDetector(**FAST, threshold=threshold, screen_size=12,
                                    screen_top_k=5).fit(X, y)
    counts = det.n_candidates_
    assert counts["screened"] <= 5 * 3 < counts["clusters"]
    assert list(det.classes_) == list(exhaustive.classes_)
    for lab, s in det.shapelets_.items():
        # the events are clear enough that the screened search finds a shapelet
        # as good as the exhaustive one
        assert s.info_gain >= exhaustive.shapelets_[lab].info_gain - 1e-9
    X_test, y_test = make_toy_events(20, seed=1)
    assert det.score(X_test, y_test) >= exhaustive.score(X_test, y_test) - 0.05


def test_screening_rounds(toy, monkeypatch):
    """The first round only narrows the field: on clear events one round and
    two rounds learn the same model, and two rounds stream three times."""
    import skshapelet.learn._search as learn

    X, y = toy
    params = dict(FAST, screen_size=12, screen_top_k=5, channel_search="exhaustive")
    calls = []
    stream = learn._stream_scores

    def spy(episodes, cand_groups, membership, cols, known, *args, **kwargs):
        calls.append((sum(len(c.values) for c in cand_groups), len(cols),
                      0 if known is None else len(known[0])))
        return stream(episodes, cand_groups, membership, cols, known, *args,
                      **kwargs)

    monkeypatch.setattr(learn, "_stream_scores", spy)
    two = WeakShapeletEventDetector(**params).fit(X, y)
    (n1, cols1, known1), (n2, cols2, known2), (n3, cols3, known3) = calls
    assert known1 == 0 and cols1 < cols2 and known2 == cols1
    assert n3 == two.n_candidates_["screened"] <= 5 * 3 <= n2 <= 4 * 5 * 3 < n1
    assert cols3 == len(X) and known3 == cols2
    calls.clear()
    monkeypatch.setattr(learn, "SCREEN_FIRST_ROUND", None)
    one = WeakShapeletEventDetector(**params).fit(X, y)
    assert len(calls) == 2 and calls[0][2] == 0
    _close_model(one, two)


def test_screening_sample_of_every_episode():
    """A screening sample that needs every episode (16 positives and negatives
    per label) leaves nothing for the final pass to compute: still exhaustive."""
    from skshapelet.learn._search import stratified_sample

    X, y = make_toy_events(30, seed=0)
    sets = [{lab for lab, _ in ev} for ev in y]
    labels = sorted(set().union(*sets))
    membership = np.array([[lab in s for s in sets] for lab in labels])
    assert stratified_sample(membership, 25, np.random.RandomState(0)).size == 30
    exhaustive = WeakShapeletEventDetector(**FAST, screen_size=None).fit(X, y)
    screened = WeakShapeletEventDetector(**FAST, screen_size=25,
                                         screen_top_k=10**6).fit(X, y)
    _close_model(exhaustive, screened)


def test_stream_scores_reuse_known_rows(toy):
    """Scores from rows computed in two parts equal those computed at once."""
    from skshapelet.learn._search import SearchSettings, _stream_scores, learn_shapelets

    X, y = toy
    det = WeakShapeletEventDetector(**FAST).fit(X, y)  # resolved parameters
    episodes = [v.to_numpy() for v in X]
    labels = sorted({lab for ev in y for lab, _ in ev})
    sets = [frozenset(lab for lab, _ in ev) for ev in y]
    membership = np.array([[lab in s for s in sets] for lab in labels])
    subsets = [(0,), (1,), (0, 1)]
    settings = SearchSettings(
        lengths=det.lengths_, subsets=subsets, p=2, sigma_min=det.sigma_min_,
        metric="euclidean", threshold=0.5, extrema_window=det.extrema_window,
        cluster_radius=det.cluster_radius_)
    groups = learn_shapelets(episodes, sets, labels, settings,
                             random_state=np.random.RandomState(0)).groups
    every = np.arange(len(episodes))
    whole, rows = _stream_scores(episodes, groups, membership, every, None,
                                 settings, keep_rows=True)
    part = np.array([1, 4, 5, 9])
    _, part_rows = _stream_scores(episodes, groups, membership, part, None,
                                  settings, keep_rows=True)
    # (float32 products over other tiles of windows: equal up to rounding)
    np.testing.assert_allclose(part_rows, rows[:, part], rtol=1e-5, atol=1e-6)
    again, rows2 = _stream_scores(episodes, groups, membership, every,
                                  (part, part_rows), settings, keep_rows=True)
    np.testing.assert_array_equal(rows2[:, part], part_rows)
    np.testing.assert_allclose(rows2, rows, rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(again.scores, whole.scores, atol=1e-5)
    np.testing.assert_array_equal(again.possible, whole.possible)


def test_screening_is_honest_and_deterministic(toy):
    # n_jobs: tests/test_reliability_determinism.py
    X, y = toy
    params = dict(FAST, screen_size=12, screen_top_k=5, max_source_episodes=20)
    a = WeakShapeletEventDetector(**params).fit(X, y)
    _same_model(a, WeakShapeletEventDetector(**params).fit(X, y))
    sets = [{lab for lab, _ in ev} for ev in y]
    shifted = [[(lab, 0.0) for lab, _ in ev] for ev in y]
    _same_model(a, WeakShapeletEventDetector(**params).fit(X, sets))
    _same_model(a, WeakShapeletEventDetector(**params).fit(X, shifted))


def test_max_source_episodes(toy):
    from skshapelet.learn._search import stratified_sample

    X, y = toy
    exhaustive = WeakShapeletEventDetector(**FAST, max_source_episodes=None).fit(X, y)
    _same_model(exhaustive, WeakShapeletEventDetector(
        **FAST, max_source_episodes=len(X)).fit(X, y))
    det = WeakShapeletEventDetector(**FAST, max_source_episodes=12).fit(X, y)
    assert det.n_candidates_["extrema"] < exhaustive.n_candidates_["extrema"]
    assert det.n_candidates_["windows"] == exhaustive.n_candidates_["windows"]
    assert list(det.classes_) == ["bump", "step", "wave"]
    # every shapelet is cut from one of the sampled episodes, which is the
    # sample drawn right after the clustering seeds
    rng = np.random.RandomState(0)
    rng.randint(np.iinfo(np.int32).max, size=len(det.lengths_) * 21)
    labels = sorted({lab for ev in y for lab, _ in ev})
    sets = [{lab for lab, _ in ev} for ev in y]
    membership = np.array([[lab in s for s in sets] for lab in labels])
    sources = set(stratified_sample(membership, 12, rng).tolist())
    assert {s.source_episode for s in det.shapelets_.values()} <= sources


def test_screening_parameters_are_validated(toy):
    X, y = toy
    for bad in (dict(screen_size=1), dict(screen_top_k=0),
                dict(max_source_episodes=0), dict(screen_size=2.5)):
        with pytest.raises(InvalidParameterError):
            WeakShapeletEventDetector(**FAST, **bad).fit(X, y)


@pytest.mark.parametrize("window", ["shapelet", "half_shapelet"])
def test_fit_time_detections_are_the_predicted_events(window):
    """The detections the fit-time choices count are those of predict_events.

    The fit-time choices (learn/_fit.py, learn/_refine.py) find Alg. 6's
    detections with the matrix-product form of the distance, predict_events
    with the pair form; both must give the same events at the same times.
    """
    from skshapelet.datasets import make_wiping_episodes
    from skshapelet.detect._minima import event_time
    from skshapelet.learn._refine import SampleWindows, detections_by_rule

    X, y = make_wiping_episodes(24, raw=False, random_state=3)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        det = WeakShapeletEventDetector(
            max_length=20, n_lengths=2, max_dims=2, suppression_window=window,
            random_state=0).fit(X, [{lab for lab, _ in ev} for ev in y])
    episodes = det.detection_input(X)
    sample = SampleWindows([v for v, _ in episodes], det.normalizer_.p,
                           det.normalizer_.sigma_min, det.metric)
    labels = list(det.classes_)
    specs = [(det.shapelets_[lab].values, det.shapelets_[lab].channel_indices,
              det.shapelets_[lab].delta) for lab in labels]
    found = detections_by_rule(sample, specs, (window,))[window]
    predicted = det.predict_events(X)
    n_events = 0
    for lab, (ep, dist, start) in zip(labels, found):
        s = det.shapelets_[lab]
        fit_time = sorted((int(e), float(event_time(episodes[e][1], int(st),
                                                     s.length)), float(d))
                          for e, st, d in zip(ep, start, dist))
        batch = sorted((e, t, d) for e, ev in enumerate(predicted)
                       for label, t, d in ev if label == lab)
        assert [x[:2] for x in fit_time] == [x[:2] for x in batch], lab
        # the product form's distance of a perfect match is the square root
        # of a rounding error (about 1e-8)
        np.testing.assert_allclose([x[2] for x in fit_time],
                                   [x[2] for x in batch], rtol=1e-9, atol=1e-7)
        n_events += len(batch)
    assert n_events > 20
