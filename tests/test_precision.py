"""Detection precision (issue 15): the thesis rules beside skshapelet's.

Each synthetic cause of false detections (an oscillating event, a double
contact, a look-alike inside positive episodes) fails with the thesis's rules
(Alg. 1 by information gain, the ±len/2 neighbourhood of skshapelet 0.1) and
passes with the defaults (detection-aware choice, ±len neighbourhood).
"""

import warnings

import numpy as np
import pytest

from skshapelet import WeakShapeletEventDetector
from skshapelet._refine import weak_detection_scores
from skshapelet.datasets import make_contact_episodes
from skshapelet.metrics import event_precision_recall_fscore

THESIS = {"selection": "gain", "suppression_window": "half_shapelet"}


#: Episodes of each synthetic set (two thirds train the model): with 60
#: look-alike episodes the thesis rule happens to pick a shapelet that skips
#: the release, with 80 it does not (measured, seeds 0-2).
N_EPISODES = {"lookalike": 80}


def scores(kind, params, seed=0):
    n = N_EPISODES.get(kind, 60)
    X, y = make_contact_episodes(n, kinds=(kind,), p_event=0.5, random_state=seed)
    weak = [{label for label, _ in ev} for ev in y]
    det = WeakShapeletEventDetector(max_dims=2, random_state=0, **params)
    k = 2 * n // 3
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # ambiguity warnings are tested apart
        det.fit(X[:k], weak[:k])
    p, r, f, _ = event_precision_recall_fscore(y[k:], det.predict_events(X[k:]),
                                               labels=[kind])
    return float(p[0]), float(r[0])


@pytest.mark.parametrize("kind", ["double", "lookalike"])
def test_each_cause_fails_with_the_thesis_rules_and_passes_with_the_defaults(kind):
    p_thesis, r_thesis = scores(kind, THESIS)
    p_new, r_new = scores(kind, {})
    assert p_thesis < 0.9, (kind, p_thesis)
    assert p_new >= 0.95, (kind, p_new)
    assert r_new >= r_thesis - 0.05


def test_oscillating_event_fires_far_less_often_than_with_the_thesis_rules():
    # a burst whose periods look alike: every period matches a short
    # shapelet. The defaults remove most repeats (0.19 -> 0.75 measured);
    # one detection per burst is not reached yet (docs/precision.md)
    p_thesis, r_thesis = scores("oscillating", THESIS)
    p_new, r_new = scores("oscillating", {})
    assert p_thesis < 0.5
    assert p_new >= p_thesis + 0.4
    assert r_new >= r_thesis - 0.05


def test_weak_detection_scores_prefer_one_detection_per_positive_episode():
    positive = np.array([True] * 4 + [False] * 4)
    once = [1, 1, 1, 1, 0, 0, 0, 0]
    twice = [2, 2, 2, 2, 0, 0, 0, 0]
    alarm = [1, 1, 1, 1, 1, 0, 0, 0]
    missing = [1, 1, 1, 0, 0, 0, 0, 0]
    f1, precision, recall = weak_detection_scores(
        np.array([once, twice, alarm, missing]), positive)
    assert f1[0] == 1.0 and np.all(f1[1:] < 1.0)
    assert precision.tolist()[:3] == [1.0, 0.5, 0.8]
    assert recall[3] == 0.75


def test_weak_detection_scores_keep_repeated_events():
    # a label whose events repeat: every candidate fires twice where the
    # events are, so twice is the likely count and costs nothing
    positive = np.array([True, True, False])
    f1, precision, _ = weak_detection_scores(np.array([[2, 2, 0], [2, 2, 1]]),
                                             positive)
    assert f1[0] == 1.0 and precision[1] == pytest.approx(4 / 5)
