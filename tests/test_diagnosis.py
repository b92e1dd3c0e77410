"""Channels by identity, labels a shapelet cannot represent, the label report."""

import numpy as np
import pytest

from skshapelet import WeakShapeletEventDetector
from skshapelet.core._channels import force_torque_kind
from skshapelet.datasets import make_gripper_episodes
from skshapelet.metrics import event_precision_recall_fscore

FAST = dict(n_lengths=2, random_state=0)


@pytest.mark.parametrize("name, kind", [
    ("fx", "force"), ("FZ", "force"), ("force_x", "force"), ("Force.Y", "force"),
    ("f_z", "force"), ("left_fx", "force"), ("fx_right", "force"),
    ("wrench.force.x", "force"), ("ft1_fz", "force"), ("tz", "torque"),
    ("torque_z", "torque"), ("tau_y", "torque"), ("arm2_tx", "torque"),
    ("tactile_left", None), ("ft_torque_norm", None), ("temp", None),
    ("foot_acc", None), ("f", None), ("t", None), ("mx", None), ("fx_fy", None),
    ("force", None), (3, None),
])
def test_force_torque_kind_by_name(name, kind):
    assert force_torque_kind(name) == kind


def test_thesis_floors_only_for_force_torque_channels():
    # tactile_left starts with t: the prefix rule gave it 0.08, far above its
    # scale, and the slip on it could not be learned
    X, y = make_gripper_episodes(60, kinds=("slip", "collision"), random_state=0)
    Xt, yt = make_gripper_episodes(40, kinds=("slip", "collision"), random_state=1)
    det = WeakShapeletEventDetector(**FAST).fit(X, y)
    assert det.sigma_min_rule_ == {"fz": "force", "tactile_left": "auto",
                                   "tactile_right": "auto", "tool_speed": "auto"}
    assert det.sigma_min_[0] == 0.4
    assert np.all(det.sigma_min_[1:] < 0.02)
    p, r, f, _ = event_precision_recall_fscore(yt, det.predict_events(Xt))
    assert f.min() > 0.9


def test_sigma_min_rules_of_the_other_forms():
    X, y = make_gripper_episodes(30, kinds=("collision",), random_state=0)
    for spec, rule in [("auto", "auto"), (0.1, "given"),
                       ({"f": 0.4, "t": 0.01}, "given")]:
        det = WeakShapeletEventDetector(sigma_min=spec, **FAST).fit(X, y)
        assert set(det.sigma_min_rule_.values()) == {rule}


def test_gripper_generator_checks_its_arguments():
    with pytest.raises(ValueError, match="unknown gripper event kind 'wipe'"):
        make_gripper_episodes(2, kinds=("wipe",))
    with pytest.raises(ValueError, match="p_event"):
        make_gripper_episodes(2, p_event=1.5)
    X, y = make_gripper_episodes(4, kinds=("handover",), p_event=1.0,
                                 random_state=0)
    assert all([lab for lab, _ in ev] == ["handover_start", "handover_end"]
               for ev in y)


def _fit_warned(X, y, **params):
    import warnings

    from skshapelet.learn._diagnosis import UnreliableLabelWarning

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        det = WeakShapeletEventDetector(**{**FAST, **params}).fit(X, y)
    texts = [str(w.message) for w in caught
             if issubclass(w.category, UnreliableLabelWarning)]
    assert len(texts) <= 1  # one warning per fit
    return det, (texts[0] if texts else "")


def _bump_episodes(n, rng, p_lookalike):
    """'bump' in half the episodes; the same shape in some negatives."""
    bump = 3.0 * np.sin(np.linspace(0, np.pi, 12))
    X, y, fake = [], [], []
    for i in range(n):
        x = rng.normal(0, 0.05, (150, 2))
        ev = []
        if i % 2:
            at = rng.randint(10, 120)
            x[at:at + 12, 0] += bump
            ev.append(("bump", (at + 6) / 25.0))
        elif rng.rand() < p_lookalike:
            at = rng.randint(10, 120)
            x[at:at + 12, 0] += bump
            fake.append(i)
        X.append(x)
        y.append(ev)
    return X, y, fake


def test_quality_estimate_has_the_known_answer():
    # a look-alike in 40 % of the negative episodes: every fourth... detection
    # is false, so the precision is 1 / (1 + 0.4) = 0.71, the recall 1
    rng = np.random.RandomState(0)
    X, y, fake = _bump_episodes(200, rng, 0.4)
    det, text = _fit_warned(X, y, max_length=12, n_lengths=1, sigma_min=0.2)
    q = det.label_quality_["bump"]
    expected = 100 / (100 + len(fake))
    assert abs(q["precision"] - expected) < 0.08
    assert q["recall"] > 0.95
    assert abs(q["false_per_event"] - len(fake) / 100) < 0.1
    Xt, yt, _ = _bump_episodes(200, np.random.RandomState(1), 0.4)
    p, r, _, _ = event_precision_recall_fscore(yt, det.predict_events(Xt))
    assert abs(q["precision"] - p[0]) < 0.1
    assert text == ""  # above the floor: no warning
    report = det.label_report()
    assert report.loc["bump", "status"] == "ok"
    assert report.loc["bump", "est. precision"] == pytest.approx(q["precision"])


def test_absence_event_is_named_and_can_be_left_out():
    X, y = make_gripper_episodes(120, kinds=("collision", "empty_grasp"),
                                 random_state=0)
    det, text = _fit_warned(X, y)
    assert "'empty_grasp'" in text and "'collision'" not in text
    assert det.label_report().loc["empty_grasp", "status"] == "warning"
    assert det.label_quality_["collision"]["precision"] > 0.9
    dropped, _ = _fit_warned(X, y, unreliable_labels="drop")
    assert list(dropped.classes_) == ["collision"]
    assert "left out of prediction" in dropped.skipped_labels_["empty_grasp"]
    assert dropped.label_report().loc["empty_grasp", "status"] == "left out"
    assert all(lab == "collision" for ev in dropped.predict_events(X[:20])
               for lab, *_ in ev)


def test_software_event_has_a_wide_timing_spread():
    X, y = make_gripper_episodes(100, kinds=("collision", "state_tag"),
                                 random_state=0)
    det, text = _fit_warned(X, y)
    assert "'state_tag'" in text and "wide timing spread" in text
    assert "'collision'" not in text
    assert det.label_quality_["state_tag"]["timing_spread"] > 1.0
    assert det.label_quality_["collision"]["timing_spread"] < 0.3
    # weak labels carry no times: the spread cannot be told, the model is the same
    weak, _ = _fit_warned(X, [{lab for lab, _ in ev} for ev in y])
    assert np.isnan(weak.label_quality_["state_tag"]["timing_spread"])
    assert weak.shapelets_["state_tag"].delta == det.shapelets_["state_tag"].delta


def test_always_cooccurring_labels_are_named():
    X, y = make_gripper_episodes(100, kinds=("collision", "handover"),
                                 random_state=0)
    det, text = _fit_warned(X, y)
    assert "co-occurring label ('handover_end')" in text
    assert "co-occurring label ('handover_start')" in text
    assert "'collision'" not in text


def test_few_positive_episodes_are_named():
    X, y = make_gripper_episodes(40, kinds=("collision",), p_event=0.15,
                                 random_state=0)
    n_pos = sum(bool(ev) for ev in y)
    assert 2 <= n_pos < 10
    det, text = _fit_warned(X, y)
    assert f"few positive episodes ({n_pos})" in text
