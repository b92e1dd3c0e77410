"""Synthetic contact events with a known structure, for precision studies.

The wiping simulator (:func:`make_wiping_episodes`) models one physical set-up.
This generator builds small task-frame force/torque episodes whose events have
the structures that make a shapelet detector report more than one detection
per event or fire at look-alike moments, so that detection rules can be
measured on them (``docs/precision.md``):

- ``"oscillating"``: a vibration/slip burst of 2.5-3.5 s at 2-3 Hz with a
  smooth envelope, longer than the longest shapelet, whose periods look
  alike (labelled at its middle);
- ``"double"``: a double contact, two impacts 0.3-0.5 s apart, labelled once;
- ``"ramp"``: a slow force ramp of 2.5-4 s to a plateau that is held,
  labelled at the ramp's middle;
- ``"lookalike"``: an impact that, in the episodes that hold it, is followed
  1-2 s later by a release of a similar shape (a smaller, wider pulse on the
  same channel) that is not an event of its own;
- ``"confound"``: an impact that is always accompanied, 2-3 s later, by an
  unlabelled push of another shape (weak labels cannot tell the two apart);
- ``"two_families"``: one event with two distinct shapes, each in about half
  of the episodes that hold it: a short sharp impact on ``fx`` or a slower
  push on ``fy`` and ``tz`` (a multi-modal event: no single shapelet covers
  both, see ``max_shapelets_per_label``).

Every episode holds each kind with probability ``p_event``, at a random time,
in random order; labels are the kind names.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from sklearn.utils import check_random_state

from ..core._params import check_generator
from ._shapes import pulse as _pulse

__all__ = ["make_contact_episodes", "CONTACT_KINDS"]

#: Task-frame channels of the generated episodes.
CHANNELS = ("fx", "fy", "fz", "tx", "ty", "tz")
#: The event kinds :func:`make_contact_episodes` can generate.
CONTACT_KINDS = ("oscillating", "double", "ramp", "lookalike", "confound",
                 "two_families")
#: Seconds reserved for one event (its shape and what follows it).
_SLOT = 6.0


def _event(kind, t, rng):
    """(channel offsets of shape (len(t), 6), labelled time) of one event at 0.

    ``t`` is time relative to the event's start; the labelled time is the
    contact itself (the first impact, the middle of a ramp, the impact of a
    look-alike pair, the middle of a burst).
    """
    x = np.zeros((t.size, len(CHANNELS)))
    amp = rng.uniform(0.8, 1.2)
    if kind == "oscillating":
        # a vibration/slip burst of 2.5-3.5 s at 2-3 Hz on fx and fz, labelled
        # at its start: its periods look alike
        dur = rng.uniform(2.5, 3.5)
        f = rng.uniform(2.0, 3.0)
        burst = np.where((t >= 0) & (t < dur), np.sin(2 * np.pi * f * t)
                         * np.sin(np.pi * t / dur) ** 2, 0.0)
        x[:, 0] += 2.5 * amp * burst
        x[:, 2] += 1.5 * amp * burst
        x[:, 4] += 0.3 * amp * burst
        return x, dur / 2
    if kind == "double":
        gap = rng.uniform(0.3, 0.5)
        for start in (0.0, gap):
            x[:, 0] -= 3.0 * amp * _pulse(t - start, 0.3)
            x[:, 3] -= 0.4 * amp * _pulse(t - start, 0.3)
        return x, 0.15
    if kind == "ramp":
        # a slow push that builds up over 2.5-4 s and is held; labelled at
        # the middle of the ramp
        dur = rng.uniform(2.5, 4.0)
        ramp = np.clip(t / dur, 0.0, 1.0)
        x[:, 1] += 3.0 * amp * ramp
        x[:, 5] += 0.3 * amp * ramp
        return x, dur / 2
    if kind == "lookalike":
        x[:, 2] -= 3.5 * amp * _pulse(t, 0.5)
        x[:, 4] += 0.4 * amp * _pulse(t, 0.5)
        later = rng.uniform(1.0, 2.0)
        x[:, 2] -= 2.5 * amp * _pulse(t - later, 0.8)  # the release, unlabelled
        return x, 0.25
    if kind == "confound":
        x[:, 0] += 3.0 * amp * _pulse(t, 0.3)
        later = rng.uniform(2.0, 3.0)
        x[:, 1] -= 3.0 * amp * _pulse(t - later, 0.6)  # the push, unlabelled
        x[:, 5] -= 0.3 * amp * _pulse(t - later, 0.6)
        return x, 0.15
    if kind == "two_families":
        if rng.rand() < 0.5:  # family 1: a short sharp impact on fx
            x[:, 0] -= 3.0 * amp * _pulse(t, 0.3)
            x[:, 4] -= 0.3 * amp * _pulse(t, 0.3)
            return x, 0.15
        # family 2: a slower push with a rebound on fy and tz
        x[:, 1] += 2.5 * amp * (_pulse(t, 0.8) - 0.5 * _pulse(t - 0.8, 0.6))
        x[:, 5] += 0.3 * amp * _pulse(t, 0.8)
        return x, 0.4
    raise ValueError(f"unknown contact kind {kind!r}; choose from {CONTACT_KINDS}")


def make_contact_episodes(
    n_episodes: int = 200,
    *,
    kinds=("oscillating", "double", "ramp", "lookalike"),
    p_event: float = 0.5,
    sampling_rate: float = 25.0,
    noise: float = 0.08,
    random_state=None,
):
    """Episodes with synthetic contact events of known structure and timed labels.

    Parameters
    ----------
    n_episodes : int, default=200
    kinds : sequence of str, default=("oscillating", "double", "ramp", "lookalike")
        Event kinds to generate (see :data:`CONTACT_KINDS` and the module
        docstring); each is also the label of its events.
    p_event : float, default=0.5
        Probability that an episode holds an event of each kind.
    sampling_rate : float, default=25.0
        Samples per second.
    noise : float, default=0.08
        Standard deviation of the white sensor noise on the forces (N); the
        torques get a tenth of it.
    random_state : int, RandomState instance or None, default=None

    Returns
    -------
    X : list of DataFrame
        Episodes with a time index in seconds and columns ``fx ... tz``, each
        ``6 s * len(kinds) + 4 s`` long.
    y : list of list of (str, float)
        The timed events of every episode, in time order.

    Examples
    --------
    >>> from skshapelet.datasets import make_contact_episodes
    >>> X, y = make_contact_episodes(4, kinds=("double",), p_event=1.0,
    ...                              random_state=0)
    >>> X[0].shape, [label for label, _ in y[0]]
    ((250, 6), ['double'])
    """
    rng = check_random_state(random_state)
    n_episodes, kinds = check_generator(n_episodes, kinds, CONTACT_KINDS,
                                        "contact kind", p_event)
    n = int(round((_SLOT * len(kinds) + 4.0) * sampling_rate))
    t = np.arange(n) / sampling_rate
    scale = np.array([1.0, 1.0, 1.0, 0.1, 0.1, 0.1])
    X, y = [], []
    for _ in range(n_episodes):
        x = rng.normal(0.0, noise, (n, len(CHANNELS))) * scale
        # slow drift of the contact force, as while wiping
        x[:, 2] += 0.3 * np.sin(2 * np.pi * t / rng.uniform(8.0, 15.0)
                                + rng.uniform(0, 2 * np.pi))
        events = []
        order = rng.permutation(len(kinds))
        for slot, k in enumerate(order):
            if rng.rand() >= p_event:
                continue
            start = 1.0 + slot * _SLOT + rng.uniform(0.0, 1.0)
            shape, at = _event(kinds[k], t - start, rng)
            x += shape
            events.append((kinds[k], float(start + at)))
        events.sort(key=lambda e: e[1])
        X.append(pd.DataFrame(x, index=pd.Index(t, name="time"),
                              columns=list(CHANNELS)))
        y.append(events)
    return X, y
