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
