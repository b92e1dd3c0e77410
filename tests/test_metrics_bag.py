"""Bag-level scores: label presence per episode (issue 19)."""

import numpy as np
import pytest
from sklearn.metrics import f1_score
from sklearn.preprocessing import MultiLabelBinarizer

from skshapelet.metrics import bag_precision_recall_fscore, bag_report


def random_bags(seed, n=40, labels="abcd"):
    rng = np.random.RandomState(seed)
    true = [{c for c in labels if rng.rand() < 0.4} for _ in range(n)]
    pred = [[(c, float(rng.uniform(0, 10))) for c in labels if rng.rand() < 0.4]
            for _ in range(n)]
    return true, pred


@pytest.mark.parametrize("seed", range(3))
def test_equals_sklearn_on_indicator_matrices(seed):
    true, pred = random_bags(seed)
    labels = sorted(set().union(*true, *[{e[0] for e in p} for p in pred]))
    mlb = MultiLabelBinarizer(classes=labels)
    t = mlb.fit_transform(true)
    p = mlb.transform([{e[0] for e in ev} for ev in pred])
    for average in (None, "macro", "micro", "weighted", "samples"):
        got = bag_precision_recall_fscore(true, pred, average=average)[2]
        ref = f1_score(t, p, average=average, zero_division=0)
        np.testing.assert_allclose(got, ref)


def test_times_and_repeats_do_not_matter():
    true = [[("a", 1.0), ("a", 9.0)], [("b", 2.0)]]
    pred = [[("a", 100.0)], [("b", -5.0), ("b", 7.0)]]
    p, r, f, s = bag_precision_recall_fscore(true, pred)
    assert p.tolist() == r.tolist() == f.tolist() == [1.0, 1.0]
    assert s.tolist() == [1, 1]


def test_labels_and_zero_division():
    true, pred = [{"a"}, set()], [set(), {"b"}]
    p, r, f, s = bag_precision_recall_fscore(true, pred, labels=["b", "a", "c"])
    assert p.tolist() == [0.0, 0.0, 0.0] and s.tolist() == [0, 1, 0]
    p, *_ = bag_precision_recall_fscore(true, pred, labels=["c"],
                                        zero_division=1.0)
    assert p.tolist() == [1.0]
    assert bag_precision_recall_fscore([set()], [set()], average="macro") == \
        (0.0, 0.0, 0.0, None)


def test_report():
    report = bag_report([{"a"}, {"a", "b"}], [{"a"}, {"c"}])
    assert report["label"].tolist() == ["a", "b", "macro avg"]   # y_true's labels
    assert report["#"].tolist() == [2, 1, 3]
    assert report["F1"].tolist() == [pytest.approx(2 / 3), 0.0, pytest.approx(1 / 3)]
    assert "macro avg" in str(report)


def test_errors():
    with pytest.raises(ValueError, match="y_true has 2 episodes but y_pred has 1"):
        bag_precision_recall_fscore([{"a"}, set()], [set()])
    with pytest.raises(ValueError, match="average must be one of"):
        bag_precision_recall_fscore([{"a"}], [{"a"}], average="binary")
    with pytest.raises(TypeError, match=r"y_pred\[0\] .*bare string"):
        bag_precision_recall_fscore([{"a"}], ["a"])
    with pytest.raises(TypeError, match="y_true must be a sequence"):
        bag_precision_recall_fscore("a", [{"a"}])
    with pytest.raises(ValueError, match="digits"):
        bag_report([{"a"}], [{"a"}], digits=-1)
