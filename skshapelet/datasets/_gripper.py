"""Synthetic pick-and-place episodes with labels a shapelet may not represent.

Real data sets hold labels that weak shapelet learning cannot represent, and
channels that are not forces or torques. This generator builds small
gripper episodes with one of each, so that the detector's own diagnosis
(``docs/will_it_work.md``) can be tested against a known answer. Every
episode is a grasp and a lift at 20 Hz on four channels:

- ``fz``: the wrist force along z (N, noise 0.1 N): the load of the lift;
- ``tactile_left``, ``tactile_right``: the pressure of the two finger pads
  (arbitrary units around 0.1 while holding, noise 0.003): not forces, though
  the name of one starts with t;
- ``tool_speed``: the end-effector speed (m/s, noise 0.002).

Event kinds (each episode holds each with probability ``p_event``):

- ``"slip"``: the object slips: a short pressure drop with a ripple on
  ``tactile_left`` (a few hundredths): learnable only with a noise floor on
  the tactile scale, not with the thesis's 0.08 N m torque floor;
- ``"collision"``: an impact of the tool, a 3 N pulse on ``fz``: an ordinary
  event;
- ``"empty_grasp"``: the gripper closes on nothing (an *absence* event): the
  pads stay quiet and the lift carries no load, so the episode lacks the
  grasp every other episode has; its motion (an approach of more than 2 s,
  a lift) is that of every episode, so nothing in it marks the label;
- ``"state_tag"``: a *software* event, a state-machine tag whose physical
  trace (the tool slows down) follows 0.5-3 s later at a varying delay, while
  the label holds the tag's time;
- ``"handover"``: two labels, ``"handover_start"`` and ``"handover_end"``,
  that always occur together (a pull on ``fz`` and a pad release 2.5-3 s
  later): weak labels cannot tell which shape belongs to which.

Labels are the kind names (two for ``"handover"``), with the labelled time.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from sklearn.utils import check_random_state

from ..core._params import check_generator
from ._shapes import pulse as _pulse
from ._shapes import smooth_step as _smooth_step

__all__ = ["make_gripper_episodes", "GRIPPER_KINDS"]

#: Channels of the generated episodes.
GRIPPER_CHANNELS = ("fz", "tactile_left", "tactile_right", "tool_speed")
#: The event kinds :func:`make_gripper_episodes` can generate.
GRIPPER_KINDS = ("slip", "collision", "empty_grasp", "state_tag", "handover")
#: Episode length (s).
_DURATION = 24.0


def make_gripper_episodes(
    n_episodes: int = 200,
    *,
    kinds=GRIPPER_KINDS,
    p_event: float = 0.5,
    sampling_rate: float = 20.0,
    random_state=None,
):
    """Pick-and-place episodes with learnable and unlearnable labels, timed.

    Parameters
    ----------
    n_episodes : int, default=200
    kinds : sequence of str, default=GRIPPER_KINDS
        Event kinds (see the module docstring).
    p_event : float, default=0.5
        Probability that an episode holds each kind.
    sampling_rate : float, default=20.0
    random_state : int, RandomState instance or None, default=None

    Returns
    -------
    X : list of DataFrame
        Episodes of 24 s with columns ``fz, tactile_left, tactile_right,
        tool_speed`` and a time index in seconds.
    y : list of list of (str, float)
        Timed events of every episode, in time order.

    Examples
    --------
    >>> from skshapelet.datasets import make_gripper_episodes
    >>> X, y = make_gripper_episodes(3, kinds=("collision",), p_event=1.0,
    ...                              random_state=0)
    >>> list(X[0].columns), [label for label, _ in y[0]]
    (['fz', 'tactile_left', 'tactile_right', 'tool_speed'], ['collision'])
    """
    rng = check_random_state(random_state)
    n_episodes, kinds = check_generator(n_episodes, kinds, GRIPPER_KINDS,
                                        "gripper event kind", p_event)
    n = int(round(_DURATION * sampling_rate))
    t = np.arange(n) / sampling_rate
    X, y = [], []
    for _ in range(n_episodes):
        has = {k: rng.rand() < p_event for k in kinds}
        x = np.zeros((n, 4))
        x[:, 0] = rng.normal(0, 0.1, n)
        x[:, 1:3] = rng.normal(0, 0.003, (n, 2))
        x[:, 3] = rng.normal(0, 0.002, n)
        events = []
        # approach (more than 2 s at about 0.2 m/s, the pads quiet), stop,
        # grasp, lift, carry, place
        start = rng.uniform(0.2, 0.5)
        grasp = rng.uniform(3.0, 3.8)
        lift = grasp + rng.uniform(0.8, 1.2)
        place = rng.uniform(21.5, 22.5)
        approach = (_smooth_step(t - start, 0.6)
                    * (1 - _smooth_step(t - grasp + 0.8, 0.6)))
        moving = _smooth_step(t - lift, 0.6) * (1 - _smooth_step(t - place, 0.6))
        x[:, 3] += 0.2 * (approach + moving)
        if not has.get("empty_grasp", False):
            hold = _smooth_step(t - grasp, 0.4) * (1 - _smooth_step(t - place, 0.4))
            x[:, 1] += 0.1 * hold
            x[:, 2] += 0.1 * hold
            load = _smooth_step(t - lift, 0.5) * (1 - _smooth_step(t - place, 0.5))
            x[:, 0] -= rng.uniform(2.0, 3.0) * load
        else:
            # the fingers close on nothing: no pressure, no load; the rest of
            # the motion is the same
            events.append(("empty_grasp", float(grasp)))
        # the other events in slots of the carrying phase, in random order
        slots = rng.permutation([5.5, 9.5, 13.5, 17.5])
        others = [k for k in ("slip", "collision", "state_tag", "handover")
                  if has.get(k, False)]
        for k, slot in zip(others, slots):
            at = float(slot + rng.uniform(0.0, 0.5))
            amp = rng.uniform(0.8, 1.2)
            if k == "slip":
                ripple = (np.sin(2 * np.pi * 4.0 * (t - at))
                          * _pulse(t - at, 0.8))
                x[:, 1] -= amp * (0.03 * _pulse(t - at, 0.8) + 0.01 * ripple)
                events.append(("slip", at + 0.4))
            elif k == "collision":
                x[:, 0] += 3.0 * amp * _pulse(t - at, 0.3)
                x[:, 3] -= 0.05 * amp * _pulse(t - at, 0.5)
                events.append(("collision", at + 0.15))
            elif k == "state_tag":
                # the tag is at ``at``; the tool slows down 0.5-3 s later
                later = at + rng.uniform(0.5, 3.0)
                x[:, 3] -= 0.15 * amp * _pulse(t - later, 1.0)
                events.append(("state_tag", at))
            else:  # handover: a pull, then the pads release
                x[:, 0] -= 2.0 * amp * _pulse(t - at, 0.6)
                gap = rng.uniform(2.5, 3.0)
                x[:, 2] -= 0.05 * amp * _pulse(t - at - gap, 0.5)
                events.append(("handover_start", at + 0.3))
                events.append(("handover_end", at + gap + 0.25))
        events.sort(key=lambda e: e[1])
        X.append(pd.DataFrame(x, index=pd.Index(t, name="time"),
                              columns=list(GRIPPER_CHANNELS)))
        y.append(events)
    return X, y
